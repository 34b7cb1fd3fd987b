//! What a user in CI must be able to count on: bounded inputs (regular files only, size
//! limits checked before reading), output files written whole or not at all and never
//! over something that is not a regular file, exit statuses with one-line messages,
//! device choice and device errors, and byte-identical renders.
//!
//! The CLI runs here pin lavapipe (SENKA_DEVICE=llvmpipe) and turn validation on: any
//! validation message would be logged to stderr, which every test checks.

mod common;

// Issue 29's items, one module each under tests/reliability/.
#[path = "reliability/compare_mask.rs"]
mod compare_mask;
#[path = "reliability/far_keys.rs"]
mod far_keys;
#[path = "reliability/messages.rs"]
mod messages;
#[path = "reliability/outputs.rs"]
mod outputs;
#[path = "reliability/setup.rs"]
mod setup;
#[path = "reliability/textures.rs"]
mod textures;
#[path = "reliability/volume_light.rs"]
mod volume_light;

use glam::Vec3;
use senka::scene::ShadowTechnique;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_senka"));
    c.args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SENKA_DEVICE", "llvmpipe")
        .env("SENKA_VALIDATION", "1")
        .env_remove("SENKA_MAX_SCENE_BYTES")
        .env_remove("SENKA_MAX_MESH_BYTES")
        .env_remove("SENKA_MAX_MTL_BYTES")
        .stdin(Stdio::null());
    c
}

fn senka(args: &[&str]) -> Output {
    command(args).output().expect("run senka")
}

fn senka_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = command(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run senka")
}

/// A fresh, empty directory for one test.
fn scratch_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target/test-output/reliability")
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit `code` with exactly one line on stderr that contains every one of `expected`.
fn assert_fails(o: &Output, code: i32, expected: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(code), "exit status; stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    for e in expected {
        assert!(err.contains(e), "{err:?} should contain {e:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
    err
}

fn assert_ok(o: &Output) {
    assert!(o.status.success(), "{}", stderr(o));
    assert_eq!(stderr(o), "", "no warnings (validation is on)");
}

/// The entries of `dir`, by name, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(s(path)).unwrap();
    // SAFETY: a valid path; mkfifo only creates a node.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0, "mkfifo");
}

const GOOD: &str = r#"
[render]
width = 32
height = 24
[camera]
position = [0.0, 2.0, 4.0]
target = [0.0, 0.0, 0.0]
[[light]]
kind = "point"
position = [1.0, 3.0, 2.0]
shadow = "volume"
[[object]]
primitive = "sphere"
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

// ---- 1. Unbounded inputs -------------------------------------------------------------

#[test]
fn dev_zero_as_scene_mesh_or_mtllib_fails_at_once() {
    let dir = scratch_dir("dev_zero");
    let out = dir.join("never.png");
    let started = Instant::now();
    assert_fails(
        &senka(&["render", "/dev/zero", "--out", s(&out)]),
        2,
        &["/dev/zero: cannot read: a character device, not a regular file"],
    );
    let mesh = write(
        &dir,
        "mesh.toml",
        &format!("{GOOD}[[object]]\nmesh = \"/dev/zero\"\n"),
    );
    assert_fails(
        &senka(&["render", s(&mesh), "--out", s(&out)]),
        2,
        &[
            "mesh.toml:15: object[1].mesh: cannot read \"/dev/zero\": a character device, not a regular file",
        ],
    );
    write(
        &dir,
        "m.obj",
        "mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    let with_obj = write(
        &dir,
        "obj.toml",
        &format!("{GOOD}[[object]]\nmesh = \"m.obj\"\n"),
    );
    assert_fails(
        &senka(&["render", s(&with_obj), "--out", s(&out)]),
        2,
        &["m.obj:1: mtllib: cannot read \"/dev/zero\": a character device, not a regular file"],
    );
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{:?}",
        started.elapsed()
    );
    assert_eq!(entries(&dir), ["m.obj", "mesh.toml", "obj.toml"]);
}

#[test]
fn fifos_and_directories_are_refused_without_waiting() {
    let dir = scratch_dir("fifo_input");
    let fifo = dir.join("scene.fifo");
    mkfifo(&fifo);
    let out = dir.join("never.png");
    // Opening a FIFO for reading would wait for a writer forever: the check comes first.
    assert_fails(
        &senka(&["render", s(&fifo), "--out", s(&out)]),
        2,
        &["scene.fifo: cannot read: a FIFO, not a regular file"],
    );
    assert_fails(
        &senka(&["render", s(&dir), "--out", s(&out)]),
        2,
        &["cannot read: a directory, not a regular file"],
    );
    let mesh_dir = write(
        &dir,
        "dir.toml",
        &format!("{GOOD}[[object]]\nmesh = \".\"\n"),
    );
    assert_fails(
        &senka(&["render", s(&mesh_dir), "--out", s(&out)]),
        2,
        &[
            "dir.toml:15: object[1].mesh: cannot read",
            "a directory, not a regular file",
        ],
    );
    let trailing = format!("{}/", s(&dir.join("dir.toml")));
    assert_fails(
        &senka(&["render", &trailing, "--out", s(&out)]),
        2,
        &["cannot read: ends in '/'"],
    );
    let under_file = dir.join("dir.toml/scene.toml");
    assert_fails(
        &senka(&["render", s(&under_file), "--out", s(&out)]),
        2,
        &["dir.toml\" is a file, not a directory"],
    );
    assert!(!out.exists());
}

#[test]
fn size_limits_are_checked_from_the_metadata_and_can_be_raised() {
    let dir = scratch_dir("limits");
    let out = dir.join("a.png");
    let scene = write(&dir, "scene.toml", GOOD);
    let len = GOOD.len().to_string();
    let small = (GOOD.len() - 1).to_string();
    assert_fails(
        &senka_env(
            &["render", s(&scene), "--out", s(&out)],
            &[("SENKA_MAX_SCENE_BYTES", &small)],
        ),
        2,
        &[&format!(
            "scene.toml: cannot read: {len} bytes is more than the scene file limit of {small} bytes (set SENKA_MAX_SCENE_BYTES to raise it)"
        )],
    );
    assert_ok(&senka_env(
        &["render", s(&scene), "--out", s(&out)],
        &[("SENKA_MAX_SCENE_BYTES", &len)],
    ));
    assert_fails(
        &senka_env(
            &["render", s(&scene), "--out", s(&out)],
            &[("SENKA_MAX_SCENE_BYTES", "lots")],
        ),
        2,
        &["SENKA_MAX_SCENE_BYTES=\"lots\" is not a whole number of bytes"],
    );

    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    write(&dir, "tri.obj", obj);
    let with_mesh = write(
        &dir,
        "mesh.toml",
        &format!("{GOOD}[[object]]\nmesh = \"tri.obj\"\n"),
    );
    assert_fails(
        &senka_env(
            &["render", s(&with_mesh), "--out", s(&out)],
            &[("SENKA_MAX_MESH_BYTES", "10")],
        ),
        2,
        &[&format!("mesh.toml:15: object[1].mesh: cannot read \"{}\": {} bytes is more than the mesh file limit of 10 bytes (set SENKA_MAX_MESH_BYTES to raise it)", s(&dir.join("tri.obj")), obj.len())],
    );
    write(&dir, "m.mtl", "newmtl red\nKd 1 0 0\n");
    write(&dir, "m.obj", &format!("mtllib m.mtl\n{obj}"));
    let with_mtl = write(
        &dir,
        "mtl.toml",
        &format!("{GOOD}[[object]]\nmesh = \"m.obj\"\n"),
    );
    assert_fails(
        &senka_env(
            &["render", s(&with_mtl), "--out", s(&out)],
            &[("SENKA_MAX_MTL_BYTES", "5")],
        ),
        2,
        &[
            "m.obj:1: mtllib: cannot read",
            "more than the MTL file limit of 5 bytes",
        ],
    );
}

#[test]
fn a_huge_sparse_mesh_is_refused_before_it_is_read() {
    let dir = scratch_dir("sparse");
    let out = dir.join("a.png");
    // Over the default 2 GiB: refused from the metadata.
    let big = std::fs::File::create(dir.join("big.obj")).unwrap();
    big.set_len(3 << 30).unwrap();
    drop(big);
    // Under it: streamed, and the first line is binary (NUL bytes), so it stops there.
    let zeros = std::fs::File::create(dir.join("zeros.obj")).unwrap();
    zeros.set_len(1 << 30).unwrap();
    drop(zeros);
    let started = Instant::now();
    let scene = write(
        &dir,
        "big.toml",
        &format!("{GOOD}[[object]]\nmesh = \"big.obj\"\n"),
    );
    assert_fails(
        &senka(&["render", s(&scene), "--out", s(&out)]),
        2,
        &[&format!(
            "3221225472 bytes is more than the mesh file limit of {} bytes",
            2u64 << 30
        )],
    );
    let scene = write(
        &dir,
        "zeros.toml",
        &format!("{GOOD}[[object]]\nmesh = \"zeros.obj\"\n"),
    );
    assert_fails(
        &senka(&["render", s(&scene), "--out", s(&out)]),
        2,
        &["zeros.obj:1: a line longer than 1048576 bytes (binary data, not OBJ text?)"],
    );
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{:?}",
        started.elapsed()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn obj_files_are_streamed_and_nul_bytes_are_not_text() {
    let dir = scratch_dir("obj_stream");
    let path = dir.join("nul.obj");
    std::fs::write(&path, b"v 0 0 0\nv 1 0 0\x00\n").unwrap();
    assert_eq!(
        senka::scene::obj::load(&path).unwrap_err().to_string(),
        format!(
            "{}:2: binary data (a NUL byte), not OBJ text",
            path.display()
        )
    );
    // The same mesh from a stream as from the file.
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/torus.obj");
    let loaded = senka::scene::obj::load(&model).unwrap();
    let bytes = std::fs::read(&model).unwrap();
    let streamed = senka::scene::obj::read(std::io::BufReader::new(&bytes[..]), &model).unwrap();
    assert_eq!(loaded.triangle_count(), streamed.triangle_count());
    assert!(loaded.triangle_count() > 1000);
    assert_eq!(
        loaded.parts[0].mesh.positions,
        streamed.parts[0].mesh.positions
    );
}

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
        "[render]\nwidth = 4096\nheight = 4096\n[camera]\nposition = [0.0, 2.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n[ambient]\nintensity = 0.3\n[[object]]\nprimitive = \"sphere\"\n",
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
    // during the render leaves nothing): the signal lands during the encode of 48 MB of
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

// ---- 3. Exit statuses and messages ---------------------------------------------------

#[test]
fn an_overflowing_camera_is_bad_input_with_the_reason() {
    let scene = |p: &str, t: &str| {
        format!("[camera]\nposition = {p}\ntarget = {t}\n[[object]]\nprimitive = \"sphere\"\n")
    };
    let err = |text: &str| {
        senka::scene::parse(text, Path::new("cam.toml"))
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        err(&scene("[3e38, 0.0, 0.0]", "[-3e38, 0.0, 0.0]")),
        "cam.toml:3: camera.target: is 6.000e38 from camera.position: farther than 32-bit floats can take the view direction from (about 1.8e19); bring camera.position and camera.target closer"
    );
    // Far from the origin but finite and apart by less than f32 can hold: not "straight
    // above or below".
    let far = err(&scene("[2e19, 0.0, 0.0]", "[0.0, 0.0, 0.0]"));
    assert!(far.contains("is 2.000e19 from camera.position"), "{far}");
    assert!(!far.contains("straight"), "{far}");
    // Apart by less than f32 can hold, but so far from the origin that the projection of
    // the narrowest field of view overflows at the tallest image.
    let narrow =
        err("[camera]\nposition = [3e36, 3e36, 1.0]\ntarget = [3e36, 3e36, 0.0]\nfov_y_deg = 1\n");
    assert!(
        narrow.starts_with(
            "cam.toml:2: camera.position: the camera's view and projection overflow 32-bit floats at [3000000000000000000000000000000000000, 3000000000000000000000000000000000000, 1] (fov_y_deg 1"
        ) && narrow.ends_with("); bring the camera closer to the origin"),
        "{narrow}"
    );
    // A camera far out but representable still loads.
    let ok = senka::scene::parse(
        &scene("[1e6, 2.0, 0.0]", "[0.0, 0.0, 0.0]"),
        Path::new("c.toml"),
    );
    assert!(ok.is_ok(), "{ok:?}");
    assert_eq!(
        err(&scene("[0.0, 5.0, 0.0]", "[0.0, 0.0, 0.0]")),
        "cam.toml:3: camera.target: straight above or below the camera (give camera.up)"
    );
    // Through the CLI: exit 2.
    let dir = scratch_dir("camera");
    let path = write(
        &dir,
        "cam.toml",
        &scene("[3e38, 0.0, 0.0]", "[-3e38, 0.0, 0.0]"),
    );
    assert_fails(
        &senka(&["render", s(&path), "--out", s(&dir.join("a.png"))]),
        2,
        &["cam.toml:3: camera.target: is 6.000e38 from camera.position"],
    );
    assert_eq!(entries(&dir), ["cam.toml"]);
}

#[test]
fn bench_arguments_are_checked_before_anything_runs() {
    let o = senka(&["bench", "--frames", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--frames"), "{}", stderr(&o));
    for (list, expected) in [
        (
            "bogus",
            if cfg!(feature = "wgpu") {
                "--backends: unknown backend \"bogus\" (this build has ash, reference, wgpu, wgpu-dynamic-offsets)"
            } else {
                "--backends: unknown backend \"bogus\" (this build has ash, reference)"
            },
        ),
        (
            "ash,,reference",
            "--backends \"ash,,reference\": an empty entry",
        ),
        ("", "an empty entry"),
        ("ash,", "an empty entry"),
    ] {
        let o = senka(&["bench", "--backends", list, "--frames", "1"]);
        assert_fails(&o, 2, &[expected]);
        assert_eq!(String::from_utf8_lossy(&o.stdout), "", "nothing ran");
    }
    let dir = scratch_dir("bench");
    let json = dir.join("b.json");
    let o = senka(&[
        "bench",
        "--scene",
        s(&write(&dir, "s.toml", GOOD)),
        "--frames",
        "1",
        "--backends",
        "ash",
        "--json",
        s(&json),
    ]);
    assert_ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let ms = v["scenes"][0]["backends"]["ash"]["wall_ms"]["median"]
        .as_f64()
        .unwrap();
    assert!(ms.is_finite() && ms > 0.0, "{v}");
}

#[test]
fn a_ten_megabyte_string_is_not_echoed_whole() {
    let dir = scratch_dir("long_string");
    let long = "x".repeat(10 << 20);
    let path = write(
        &dir,
        "long.toml",
        &format!(
            "{}\n[[light]]\nkind = \"{long}\"\n",
            &GOOD[..GOOD.find("[[light]]").unwrap()]
        ),
    );
    let err = assert_fails(
        &senka(&["render", s(&path), "--out", s(&dir.join("a.png"))]),
        2,
        &[
            "long.toml:10: light[0].kind: unknown \"xxx",
            "…",
            "xxx\" (expected point, spot or directional)",
        ],
    );
    assert!(err.len() < 1200, "{} bytes", err.len());
    let mesh = write(
        &dir,
        "mesh.toml",
        &format!("{GOOD}[[object]]\nmesh = \"{long}\"\n"),
    );
    let err = assert_fails(
        &senka(&["render", s(&mesh), "--out", s(&dir.join("a.png"))]),
        2,
        &["mesh.toml:15: object[1].mesh: cannot read", "…"],
    );
    assert!(err.len() < 1200, "{} bytes", err.len());
}

#[test]
fn the_stencil_view_needs_a_volume_light() {
    let dir = scratch_dir("stencil_view");
    let out = dir.join("a.png");
    for (shadow, technique) in [("map", "map"), ("none", "none")] {
        let path = write(
            &dir,
            "s.toml",
            &GOOD.replace("shadow = \"volume\"", &format!("shadow = \"{shadow}\"")),
        );
        assert_fails(
            &senka(&["render", s(&path), "--out", s(&out), "--debug", "stencil"]),
            2,
            &[&format!("--debug stencil: light 0 has shadow = \"{technique}\"; the stencil view shows shadow-volume counts")],
        );
    }
    assert!(!out.exists());
    // --shadows volume makes it one.
    let path = write(
        &dir,
        "s.toml",
        &GOOD.replace("shadow = \"volume\"", "shadow = \"map\""),
    );
    assert_ok(&senka(&[
        "render",
        s(&path),
        "--out",
        s(&out),
        "--debug",
        "stencil",
        "--shadows",
        "volume",
    ]));
    assert_eq!(ShadowTechnique::Volume.to_string(), "volume");
}

// ---- 7. Device choice and device errors ----------------------------------------------

#[test]
fn device_names_and_indices_pick_the_device() {
    let o = senka(&["info", "--device", "0"]);
    assert_ok(&o);
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        text.contains("devices:") && text.contains("0: llvmpipe"),
        "{text}"
    );
    assert!(text.contains("(in use)"), "{text}");
    let o = senka(&["info", "--device", "LLVMPIPE"]);
    assert_ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("device:               llvmpipe"));
    for args in [
        vec!["info", "--device", "no-such-gpu"],
        vec!["info", "--device", "99"],
    ] {
        assert_fails(
            &senka(&args),
            2,
            &[
                "no Vulkan device matches",
                "(from --device or SENKA_DEVICE",
                "available: 0: llvmpipe",
            ],
        );
    }
    let dir = scratch_dir("device");
    let scene = write(&dir, "s.toml", GOOD);
    assert_fails(
        &senka_env(
            &["render", s(&scene), "--out", s(&dir.join("a.png"))],
            &[("SENKA_DEVICE", "no-such-gpu")],
        ),
        2,
        &["no Vulkan device matches \"no-such-gpu\""],
    );
    assert_fails(
        &senka(&[
            "bench",
            "--scene",
            s(&scene),
            "--frames",
            "1",
            "--device",
            "no-such-gpu",
        ]),
        2,
        &["no Vulkan device matches"],
    );
    assert_eq!(entries(&dir), ["s.toml"]);
}

#[test]
fn no_driver_and_no_validation_layer_say_what_to_install() {
    let o = senka_env(
        &["info"],
        &[
            ("VK_ICD_FILENAMES", "/nonexistent/icd.json"),
            ("VK_DRIVER_FILES", "/nonexistent/icd.json"),
        ],
    );
    assert_fails(
        &o,
        1,
        &[
            "no Vulkan device found",
            "apt-get install mesa-vulkan-drivers",
        ],
    );
    let o = senka_env(&["info"], &[("VK_LAYER_PATH", "/nonexistent")]);
    assert_fails(
        &o,
        1,
        &["VK_LAYER_KHRONOS_validation is not installed: `apt-get install vulkan-validationlayers`"],
    );
}

/// Two point lights with 8192^2 cube maps: 12 layers of 256 MiB, more than lavapipe's
/// 2 GiB heap.
const HUGE_ATLAS: &str = r#"
[render]
width = 16
height = 16
[camera]
position = [0.0, 2.0, 4.0]
target = [0.0, 0.0, 0.0]
[[light]]
kind = "point"
position = [1.0, 3.0, 2.0]
shadow = "map"
shadow_map_size = 8192
[[light]]
kind = "point"
position = [-1.0, 3.0, 2.0]
shadow = "map"
shadow_map_size = 8192
[[object]]
primitive = "sphere"
"#;

#[test]
fn an_allocation_larger_than_the_heap_says_what_was_asked_and_what_to_lower() {
    let dir = scratch_dir("oom");
    let scene = write(&dir, "s.toml", HUGE_ATLAS);
    let out = dir.join("a.png");
    assert_fails(
        &senka(&["render", s(&scene), "--out", s(&out)]),
        1,
        &[
            "GPU out of memory: allocation of 3072 MiB for \"shadow atlas\" is larger than the device's largest heap",
            "12 layers of 8192x8192 D32_SFLOAT; lower shadow_map_size or the number of lights with map/pcf shadows",
        ],
    );
    assert_eq!(entries(&dir), ["s.toml"], "nothing written");
    // The library reports the same typed error, with validation on and silent.
    let ctx = common::validating_context();
    let mut renderer = senka::render::Renderer::new(&ctx).unwrap();
    let parsed = senka::scene::parse(HUGE_ATLAS, &scene).unwrap();
    let e = renderer
        .render(&parsed, &Default::default())
        .err()
        .expect("too large");
    assert!(matches!(e, senka::Error::OutOfMemory(_)), "{e:?}");
    assert_eq!(ctx.take_validation_messages(), Vec::<String>::new());
    // And the renderer still renders afterwards.
    let small = senka::scene::parse(&HUGE_ATLAS.replace("8192", "64"), &scene).unwrap();
    assert_eq!(
        renderer.render(&small, &Default::default()).unwrap().width,
        16
    );
    assert_eq!(ctx.take_validation_messages(), Vec::<String>::new());
}

// ---- 6. Determinism ------------------------------------------------------------------

#[test]
fn the_same_scene_renders_to_the_same_bytes() {
    let mut scene = common::scenes::shadow_stage(96, true);
    scene.lights.push(common::scenes::stage_light(
        "point",
        ShadowTechnique::Volume,
    ));
    scene
        .lights
        .push(common::scenes::stage_light("spot", ShadowTechnique::Pcf));
    scene.lights.push(common::scenes::stage_light(
        "directional",
        ShadowTechnique::Map,
    ));
    scene.render.msaa = 4;
    scene.ambient = Vec3::splat(0.1);
    let a = common::render(&scene);
    let b = common::render(&scene);
    assert_eq!(a.pixels.len(), 96 * 96);
    assert!(
        a.pixels.iter().any(|p| *p != a.pixels[0]),
        "not a blank image"
    );
    let png = |o: &senka::render::RenderOutput| {
        senka::output::png_bytes(o.width, o.height, &o.pixels, false)
    };
    assert!(a.pixels == b.pixels, "two renders differ");
    assert_eq!(png(&a), png(&b));

    let dir = scratch_dir("determinism");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/shadow_volumes.toml");
    let (one, two) = (dir.join("1.png"), dir.join("2.png"));
    for out in [&one, &two] {
        assert_ok(&senka(&[
            "render",
            s(&path),
            "--out",
            s(out),
            "--width",
            "160",
            "--height",
            "120",
        ]));
    }
    let (x, y) = (std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap());
    assert!(x.len() > 1000);
    assert!(x == y, "two CLI renders differ");
}
