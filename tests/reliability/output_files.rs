//! Output files written whole or not at all, never over what is not a regular file.

use super::*;

// ---- 2. Output files -----------------------------------------------------------------

#[test]
fn dev_null_and_fifos_are_written_as_streams_and_stay_what_they_are() {
    let dir = scratch_dir("stream_out");
    let scene = write(&dir, "scene.toml", GOOD);
    assert_ok(&senka(&["render", s(&scene), "--out", "/dev/null"]));
    {
        use std::os::unix::fs::FileTypeExt;
        let t = std::fs::metadata("/dev/null").unwrap().file_type();
        assert!(t.is_char_device(), "/dev/null is still a device");
    }
    let fifo = dir.join("out.fifo");
    mkfifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    assert_ok(&senka(&["render", s(&scene), "--out", s(&fifo)]));
    let bytes = reader.join().unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let img = image::load_from_memory(&bytes).unwrap();
    assert_eq!((img.width(), img.height()), (32, 24));
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    assert_eq!(entries(&dir), ["out.fifo", "scene.toml"]);
}

#[test]
fn a_symlink_out_replaces_the_file_it_points_to_and_stays_a_link() {
    let dir = scratch_dir("symlink_out");
    let scene = write(&dir, "scene.toml", GOOD);
    let real = write(&dir, "real.png", "old");
    let link = dir.join("link.png");
    std::os::unix::fs::symlink("real.png", &link).unwrap();
    assert_ok(&senka(&["render", s(&scene), "--out", s(&link)]));
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(senka::output::read_png(&real).unwrap().0, 32);
    let dangling = dir.join("dangling.png");
    std::os::unix::fs::symlink("nowhere/x.png", &dangling).unwrap();
    assert_fails(
        &senka(&["render", s(&scene), "--out", s(&dangling)]),
        2,
        &["--out is a symbolic link to nothing (\"nowhere/x.png\")"],
    );
    assert_eq!(
        entries(&dir),
        ["dangling.png", "link.png", "real.png", "scene.toml"]
    );
}

#[test]
fn bad_output_paths_are_refused_before_rendering() {
    let dir = scratch_dir("bad_out");
    let scene = write(&dir, "scene.toml", GOOD);
    let file = write(&dir, "file", "x");
    std::fs::create_dir(dir.join("sub")).unwrap();
    let parent_is_a_file = format!("--out: \"{}\" is a file, not a directory", s(&file));
    let cases: Vec<(String, &str)> = vec![
        (
            format!("{}/", s(&dir.join("new"))),
            "--out ends in '/': it needs a file name, not a directory",
        ),
        (
            s(&dir.join("sub")).to_string(),
            "--out is a directory; it must be a regular file, a new path, a character device or a FIFO",
        ),
        (
            s(&file.join("a.png")).to_string(),
            &parent_is_a_file,
        ),
        (
            s(&file.join("deeper/a.png")).to_string(),
            &parent_is_a_file,
        ),
    ];
    for (out, expected) in &cases {
        assert_fails(&senka(&["render", s(&scene), "--out", out]), 2, &[expected]);
    }
    // The scene is never read when the output is bad: a bad scene reports the output.
    assert_fails(
        &senka(&["render", "/dev/zero", "--out", s(&dir.join("sub"))]),
        2,
        &["--out is a directory"],
    );
    // --stats: the same checks, and not the --out file under another spelling.
    let out = dir.join("a.png");
    let same = format!("{}/./a.png", s(&dir));
    assert_fails(
        &senka(&["render", s(&scene), "--out", s(&out), "--stats", &same]),
        2,
        &["is the --out file: give them different paths"],
    );
    assert_fails(
        &senka(&[
            "render",
            s(&scene),
            "--out",
            s(&out),
            "--stats",
            s(&file.join("stats.json")),
        ]),
        2,
        &["--stats", "is a file, not a directory"],
    );
    assert!(!out.exists(), "a failing --stats leaves no PNG");
    assert_eq!(entries(&dir), ["file", "scene.toml", "sub"]);
    assert!(entries(&dir.join("sub")).is_empty());
}

#[test]
fn a_write_error_is_exit_1_with_the_os_error_once() {
    let dir = scratch_dir("dev_full");
    let scene = write(&dir, "scene.toml", GOOD);
    let err = assert_fails(
        &senka(&["render", s(&scene), "--out", "/dev/full"]),
        1,
        &["senka: /dev/full: No space left on device (os error 28)"],
    );
    assert_eq!(err.matches("os error").count(), 1, "{err}");
}

#[test]
fn outputs_get_the_usual_permissions_and_no_temporary_file_stays() {
    let dir = scratch_dir("perms");
    let scene = write(&dir, "scene.toml", GOOD);
    let out = dir.join("a.png");
    let stats = dir.join("a.json");
    assert_ok(&senka(&[
        "render",
        s(&scene),
        "--out",
        s(&out),
        "--stats",
        s(&stats),
    ]));
    use std::os::unix::fs::PermissionsExt;
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    // What any new file gets here (0666 less the umask), not a temporary file's 0600.
    assert_eq!(mode(&out), mode(&scene));
    assert_eq!(mode(&stats), mode(&scene));
    assert_eq!(entries(&dir), ["a.json", "a.png", "scene.toml"]);
    // Missing directories on the way are created.
    let nested = dir.join("x/y/b.png");
    assert_ok(&senka(&["render", s(&scene), "--out", s(&nested)]));
    assert_eq!(entries(&dir.join("x/y")), ["b.png"]);
}

#[test]
fn concurrent_renders_to_one_out_each_rename_a_whole_png() {
    let dir = scratch_dir("concurrent");
    let out = dir.join("shared.png");
    let sizes = [16u32, 24, 32, 40, 48, 56];
    let children: Vec<_> = sizes
        .iter()
        .map(|w| {
            let scene = write(&dir, &format!("s{w}.toml"), GOOD);
            command(&[
                "render",
                s(&scene),
                "--out",
                s(&out),
                "--width",
                &w.to_string(),
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
        })
        .collect();
    for c in children {
        assert_ok(&c.wait_with_output().unwrap());
    }
    let (w, h, _) = senka::output::read_png(&out).unwrap();
    assert!(sizes.contains(&w) && h == 24, "{w}x{h}");
    let left: Vec<String> = entries(&dir)
        .into_iter()
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

/// Starts a large render, waits until its temporary PNG exists (the encode is running),
/// sends `signal` and returns how the process ended.
fn interrupt_while_writing(dir: &Path, signal: i32) -> std::process::ExitStatus {
    let scene = write(
        dir,
        "big.toml",
        // The camera looks away from the sphere: every ray misses it at once, so the time
        // goes to the encode (12 MB of pixels) the signal must land in, not to the render.
        "[render]\nwidth = 2048\nheight = 2048\n[camera]\nposition = [0.0, 2.0, 4.0]\ntarget = [0.0, 2.0, 8.0]\n[ambient]\nintensity = 0.3\n[[object]]\nprimitive = \"sphere\"\n",
    );
    let out = dir.join("big.png");
    let mut child = command(&[
        "render",
        s(&scene),
        "--out",
        s(&out),
        "--backend",
        "reference",
    ])
    .env_remove("SENKA_VALIDATION")
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .unwrap();
    let started = Instant::now();
    let temp = loop {
        if let Some(t) = entries(dir).into_iter().find(|n| n.ends_with(".tmp")) {
            break t;
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no temporary file"
        );
        std::thread::sleep(Duration::from_millis(2));
    };
    assert!(
        temp.starts_with(&format!(".big.png.{}.", child.id())),
        "named with its process: {temp}"
    );
    // The temporary file is made when the encode starts (not at the check, so a kill
    // during the render leaves nothing): the signal lands during the encode of 12 MB of
    // pixels, and nothing may stay.
    // SAFETY: signalling a child this test started.
    assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
    let status = child.wait().unwrap();
    assert!(!out.exists(), "no output after the signal");
    assert_eq!(entries(dir), ["big.toml"], "temporary file removed");
    status
}

#[test]
fn sigint_and_sigterm_remove_the_temporary_file() {
    use std::os::unix::process::ExitStatusExt;
    for (name, signal) in [("sigterm", libc::SIGTERM), ("sigint", libc::SIGINT)] {
        let dir = scratch_dir(name);
        let status = interrupt_while_writing(&dir, signal);
        assert_eq!(status.signal(), Some(signal), "{name}: {status:?}");
    }
}
