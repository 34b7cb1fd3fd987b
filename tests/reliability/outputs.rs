//! Issue 29, items 13-20: inputs that hung or were read without a bound (a FIFO given to
//! `compare`, the pipeline cache file), outputs that hung (a FIFO with no reader), could
//! not be standard output, left hidden files behind, overwrote an input, or were written
//! halfway (the gallery), and the viewer's screenshot name.

use super::{
    assert_fails, assert_ok, command, entries, mkfifo, s, scratch_dir, senka, senka_env, write,
    GOOD,
};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `senka args` with `env`, failing the test if it has not ended after `limit`.
fn within(limit: Duration, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = command(args);
    for (k, v) in env {
        c.env(k, v);
    }
    let mut child = c
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > limit {
            let _ = child.kill();
            panic!("senka {args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Item 13: the pipeline cache file is read as every input is. A link to /dev/zero there
/// reached 22.8 GB; a FIFO hung. Each is now ignored with a warning at once.
#[test]
fn a_pipeline_cache_that_is_a_device_or_fifo_is_ignored_at_once() {
    let dir = scratch_dir("pipeline_cache_inputs");
    let scene = write(&dir, "scene.toml", GOOD);
    let cache = dir.join("cache");
    let env = [("SENKA_PIPELINE_CACHE", s(&cache))];
    let out = dir.join("a.png");
    assert_ok(&within(
        Duration::from_secs(120),
        &["render", s(&scene), "--out", s(&out)],
        &env,
    ));
    let file = cache.join(
        entries(&cache)
            .into_iter()
            .find(|n| n.starts_with("pipelines-"))
            .unwrap(),
    );
    for what in ["a character device", "a FIFO"] {
        std::fs::remove_file(&file).unwrap();
        match what {
            "a FIFO" => mkfifo(&file),
            _ => std::os::unix::fs::symlink("/dev/zero", &file).unwrap(),
        }
        let o = within(
            Duration::from_secs(120),
            &["render", s(&scene), "--out", s(&out)],
            &env,
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("pipeline cache: ignoring") && err.contains(what),
            "{what}: {err}"
        );
    }
}

/// Item 14: `compare` with a FIFO as an input blocked forever; it is refused as `render`
/// refuses FIFOs, at once.
#[test]
fn compare_refuses_a_fifo_or_device_input_at_once() {
    let dir = scratch_dir("compare_fifo");
    let scene = write(&dir, "scene.toml", GOOD);
    let a = dir.join("a.png");
    assert_ok(&senka(&["render", s(&scene), "--out", s(&a)]));
    let f = dir.join("f.png");
    mkfifo(&f);
    let o = within(Duration::from_secs(30), &["compare", s(&a), s(&f)], &[]);
    assert_fails(
        &o,
        2,
        &["f.png: cannot be read: a FIFO, not a regular file"],
    );
    let o = within(
        Duration::from_secs(30),
        &["compare", "/dev/zero", s(&a)],
        &[],
    );
    assert_fails(&o, 2, &["/dev/zero: cannot be read: a character device"]);
}

/// Item 15: `--out` to a FIFO with no reader rendered and then blocked in open; now the
/// open does not wait: exit 1 naming it. With a reader it gets the PNG (the test above).
#[test]
fn a_fifo_with_no_reader_fails_at_once_naming_it() {
    let dir = scratch_dir("fifo_no_reader");
    let scene = write(&dir, "scene.toml", GOOD);
    let fifo = dir.join("out.png");
    mkfifo(&fifo);
    let o = within(
        Duration::from_secs(60),
        &["render", s(&scene), "--out", s(&fifo)],
        &[],
    );
    assert_fails(&o, 1, &["out.png: a FIFO with no reader"]);
}

fn is_png(bytes: &[u8], size: (u32, u32)) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "a PNG");
    let img = image::load_from_memory(bytes).unwrap();
    assert_eq!((img.width(), img.height()), size);
}

/// Item 16: `--out /dev/stdout` with standard output a pipe or a file was exit 2; it now
/// receives the PNG and nothing else (the path is not printed there).
#[test]
fn dev_stdout_receives_the_png_and_nothing_else() {
    let dir = scratch_dir("dev_stdout");
    let scene = write(&dir, "scene.toml", GOOD);
    for name in ["/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"] {
        // A pipe.
        let o = senka(&["render", s(&scene), "--out", name]);
        assert_ok(&o);
        is_png(&o.stdout, (32, 24));
        // A regular file.
        let file = dir.join("redirected.png");
        let f = std::fs::File::create(&file).unwrap();
        let o = command(&["render", s(&scene), "--out", name])
            .stdout(f)
            .output()
            .unwrap();
        assert_ok(&o);
        is_png(&std::fs::read(&file).unwrap(), (32, 24));
    }
    // compare's difference image: the report goes to stderr then.
    let a = dir.join("a.png");
    assert_ok(&senka(&["render", s(&scene), "--out", s(&a)]));
    let o = senka(&["compare", s(&a), s(&a), "--diff", "/dev/stdout"]);
    assert!(o.status.success());
    is_png(&o.stdout, (32, 24));
    assert!(String::from_utf8_lossy(&o.stderr).contains("within tolerance 1: 768 of 768"));
    assert_eq!(entries(&dir), ["a.png", "redirected.png", "scene.toml"]);
}

/// Item 17: the hidden temporary file was made at the output check, and a SIGKILL, SIGQUIT
/// or out-of-memory kill left it behind. It is now made only when writing, named with its
/// process, and the next run to the same output removes those whose process is gone.
#[test]
fn stale_temporary_files_of_ended_processes_are_removed() {
    let dir = scratch_dir("stale_temporaries");
    let scene = write(&dir, "scene.toml", GOOD);
    let ended = {
        let mut c = std::process::Command::new("true").spawn().unwrap();
        let pid = c.id();
        c.wait().unwrap();
        pid
    };
    let alive = std::process::id();
    write(&dir, &format!(".a.png.{ended}.x7Yq2a.tmp"), "half a PNG");
    write(
        &dir,
        &format!(".a.png.{alive}.Qw3rTy.tmp"),
        "another run, still writing",
    );
    write(
        &dir,
        &format!(".b.png.{ended}.AbCdEf.tmp"),
        "another output's",
    );
    let out = dir.join("a.png");
    assert_ok(&senka(&["render", s(&scene), "--out", s(&out)]));
    assert_eq!(
        entries(&dir),
        [
            format!(".a.png.{alive}.Qw3rTy.tmp"),
            format!(".b.png.{ended}.AbCdEf.tmp"),
            "a.png".into(),
            "scene.toml".into()
        ]
    );
    // A kill during the render (before the encode) leaves nothing at all.
    let mut child = command(&[
        "render",
        s(&scene),
        "--out",
        s(&dir.join("c.png")),
        "--width",
        "2048",
        "--height",
        "2048",
        "--backend",
        "reference",
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .unwrap();
    std::thread::sleep(Duration::from_millis(300));
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !entries(&dir).iter().any(|n| n.starts_with(".c.png")),
        "{:?}",
        entries(&dir)
    );
}

/// Item 18: an output that is one of the run's inputs, or another of its outputs, is bad
/// input (exit 2) before anything runs, and the input is left as it was.
#[test]
fn an_output_never_overwrites_an_input_or_another_output() {
    let dir = scratch_dir("output_is_input");
    let scene = write(&dir, "s.toml", GOOD);
    let a = dir.join("a.png");
    let b = dir.join("b.png");
    assert_ok(&senka(&["render", s(&scene), "--out", s(&a)]));
    assert_ok(&senka(&["render", s(&scene), "--out", s(&b)]));
    let before = std::fs::read(&a).unwrap();
    assert_fails(
        &senka(&["compare", s(&a), s(&b), "--diff", s(&a)]),
        2,
        &[
            "--diff is the input A",
            "an output never overwrites an input",
        ],
    );
    // Through another name of the same file.
    std::os::unix::fs::symlink(&a, dir.join("link.png")).unwrap();
    assert_fails(
        &senka(&["compare", s(&a), s(&b), "--diff", s(&dir.join("link.png"))]),
        2,
        &["--diff is the input A"],
    );
    assert_eq!(std::fs::read(&a).unwrap(), before);
    let text = std::fs::read(&scene).unwrap();
    assert_fails(
        &senka(&[
            "bench",
            "--scene",
            s(&scene),
            "--json",
            s(&scene),
            "--frames",
            "1",
        ]),
        2,
        &["--json is the input --scene"],
    );
    let f = dir.join("f.out");
    assert_fails(
        &senka(&[
            "bench",
            "--sweep",
            "lights",
            "--sizes",
            "1",
            "--frames",
            "1",
            "--csv",
            s(&f),
            "--json",
            s(&f),
            "--plot",
            s(&f),
        ]),
        2,
        &["is the --json file: give them different paths"],
    );
    assert_fails(
        &senka(&["render", s(&a), "--out", s(&a)]),
        2,
        &["--out is the input scene"],
    );
    assert_eq!(std::fs::read(&scene).unwrap(), text);
    assert_eq!(std::fs::read(&a).unwrap(), before);
    assert_eq!(entries(&dir), ["a.png", "b.png", "link.png", "s.toml"]);
}

/// Item 19: `gallery --out` a file or /dev/null was exit 1, and a directory where the
/// index goes failed only after 18 PNGs were written. Both are bad input, checked first.
#[test]
fn gallery_outputs_are_checked_before_anything_renders() {
    let dir = scratch_dir("gallery_out");
    let file = write(&dir, "file", "not a directory");
    assert_fails(
        &senka(&["gallery", "--out", s(&file)]),
        2,
        &["--out", "is a regular file"],
    );
    assert_fails(
        &senka(&["gallery", "--out", "/dev/null"]),
        2,
        &["is a character device"],
    );
    assert_fails(
        &senka(&["gallery", "--out", s(&file.join("sub"))]),
        2,
        &["is a file, not a directory"],
    );
    let out = dir.join("g");
    std::fs::create_dir_all(out.join("index.html")).unwrap();
    assert_fails(
        &senka(&["gallery", "--out", s(&out), "--width", "32"]),
        2,
        &["index.html is a directory; the gallery writes a file there"],
    );
    assert_eq!(entries(&out), ["index.html"], "nothing written");
}

/// Item 20: `view --screenshot v.jpg` wrote a PNG under a .jpg name; like `render --out`,
/// it is refused (before any window is opened).
#[test]
fn the_screenshot_is_a_png_by_name_too() {
    let dir = scratch_dir("screenshot_name");
    let scene = write(&dir, "scene.toml", GOOD);
    let o = senka_env(
        &[
            "view",
            s(&scene),
            "--frames",
            "1",
            "--screenshot",
            s(&dir.join("v.jpg")),
        ],
        &[("DISPLAY", ":987654"), ("WAYLAND_DISPLAY", "")],
    );
    assert_fails(&o, 2, &["--screenshot", "v.jpg: senka writes .png"]);
    let o = senka_env(
        &[
            "view",
            s(&scene),
            "--frames",
            "1",
            "--screenshot",
            s(&dir.join("v.pfm")),
        ],
        &[("DISPLAY", ":987654"), ("WAYLAND_DISPLAY", "")],
    );
    assert_fails(&o, 2, &["v.pfm: the screenshot is a .png"]);
    assert_eq!(entries(&dir), ["scene.toml"]);
}
