//! Inputs read with a bound: regular files only, size limits checked from the metadata.

use super::*;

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
