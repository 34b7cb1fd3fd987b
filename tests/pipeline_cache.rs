//! The pipeline cache on disk (src/vk/pipeline_cache.rs): the header check and where the
//! cache lives (plain Rust), and on the device with the validation layer on: a second
//! renderer starts from the file the first wrote and draws the same image; a file written
//! for another device, or a directory that cannot be written, is no error. Every test names
//! its own temporary directory (never the user's cache, and no process-wide variable).

use crate::common;

use senka::render::{RenderOptions, RenderOutput, Renderer};
use senka::scene::{Overrides, Scene};
use senka::vk::{
    check_header, CacheIdentity, Context, ContextOptions, PipelineCacheDir, HEADER_BYTES,
    PIPELINE_CACHE_ENV,
};
use std::ffi::OsString;
use std::path::{Path, PathBuf};

const ID: CacheIdentity = CacheIdentity {
    vendor_id: 0x10de,
    device_id: 0x2684,
    uuid: [7; 16],
};

/// A VkPipelineCacheHeaderVersionOne as the specification lays it out, then `body`.
fn header(size: u32, version: u32, id: &CacheIdentity, body: &[u8]) -> Vec<u8> {
    let mut d = vec![];
    for w in [size, version, id.vendor_id, id.device_id] {
        d.extend_from_slice(&w.to_le_bytes());
    }
    d.extend_from_slice(&id.uuid);
    d.extend_from_slice(body);
    d
}

#[test]
fn the_header_must_name_this_device_and_driver() {
    let good = header(32, 1, &ID, b"driver data");
    assert_eq!(check_header(&good, &ID), Ok(()));
    assert_eq!(check_header(&good[..32], &ID), Ok(()), "a header alone");
    assert_eq!(HEADER_BYTES, 32);

    let refused = |data: &[u8], what: &str| {
        let e = check_header(data, &ID).expect_err(what);
        assert!(!e.is_empty(), "{what}");
        e
    };
    assert!(refused(&good[..31], "one byte short").contains("31 bytes"));
    refused(&[], "empty");
    refused(&header(16, 1, &ID, &[]), "header size below 32");
    refused(&header(64, 1, &ID, &[0; 8]), "header size beyond the file");
    assert!(refused(&header(32, 2, &ID, &[]), "version 2").contains("version 2"));
    let other = |f: &dyn Fn(&mut CacheIdentity)| {
        let mut id = ID;
        f(&mut id);
        header(32, 1, &id, &[])
    };
    assert!(refused(&other(&|i| i.vendor_id = 0x1002), "vendor").contains("1002:2684"));
    refused(&other(&|i| i.device_id += 1), "device");
    assert!(refused(&other(&|i| i.uuid[15] ^= 1), "uuid").contains("pipelineCacheUUID"));
}

#[test]
fn the_cache_directory_follows_the_environment() {
    let env = |pairs: &'static [(&'static str, &'static str)]| {
        move |name: &str| {
            pairs
                .iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| OsString::from(v))
        }
    };
    let at = |p: &str| PipelineCacheDir::At(PathBuf::from(p));
    const VARS: &[(&str, &str)] = &[
        (PIPELINE_CACHE_ENV, "/tmp/mine"),
        ("XDG_CACHE_HOME", "/x"),
        ("HOME", "/h"),
    ];
    assert_eq!(PipelineCacheDir::from_vars(env(VARS)), at("/tmp/mine"));
    assert_eq!(PipelineCacheDir::from_vars(env(&VARS[1..])), at("/x/senka"));
    assert_eq!(
        PipelineCacheDir::from_vars(env(&VARS[2..])),
        at("/h/.cache/senka")
    );
    for off in ["off", "0", ""] {
        let vars: &'static [_] = match off {
            "off" => &[(PIPELINE_CACHE_ENV, "off"), ("HOME", "/h")],
            "0" => &[(PIPELINE_CACHE_ENV, "0"), ("HOME", "/h")],
            _ => &[(PIPELINE_CACHE_ENV, ""), ("HOME", "/h")],
        };
        assert_eq!(
            PipelineCacheDir::from_vars(env(vars)),
            PipelineCacheDir::Off,
            "{off:?}"
        );
    }
    // A relative XDG_CACHE_HOME is ignored (the XDG base directory specification).
    let relative = env(&[("XDG_CACHE_HOME", "rel"), ("HOME", "/h")]);
    assert_eq!(PipelineCacheDir::from_vars(relative), at("/h/.cache/senka"));
    assert_eq!(PipelineCacheDir::from_vars(env(&[])), PipelineCacheDir::Off);
    assert_eq!(PipelineCacheDir::default(), PipelineCacheDir::Off);
}

/// A validating context (lavapipe) whose pipeline cache is kept in `dir`.
fn context(dir: &Path) -> Context {
    common::enable_sync_validation();
    Context::new(&ContextOptions {
        validation: true,
        device: Some("llvmpipe".into()),
        pipeline_cache: PipelineCacheDir::At(dir.to_path_buf()),
        ..ContextOptions::default()
    })
    .unwrap_or_else(|e| panic!("GPU tests need lavapipe and the validation layer: {e}"))
}

/// The default scene, small: a stencilled light, an unshadowed one, two BRDFs (four lit
/// pipelines).
fn scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml");
    let mut s = senka::scene::load(&path).expect("default scene");
    s.apply(&Overrides {
        width: Some(96),
        height: Some(72),
        ..Overrides::default()
    });
    s
}

/// Renders `scene` with a renderer of its own, dropped (the cache written) before returning,
/// and then the context; fails on any validation message, at destruction too.
fn render_and_drop(ctx: Context, scene: &Scene) -> RenderOutput {
    let log = ctx.validation_log().expect("validation is on");
    let out = {
        let mut r = Renderer::new(&ctx).expect("renderer");
        let out = r.render(scene, &RenderOptions::default()).expect("render");
        common::assert_no_messages(ctx.take_validation_messages(), "render");
        out
    };
    assert!(ctx.destroy().is_ok(), "nothing else holds the device");
    common::assert_no_messages(log.take(), "destroying the device");
    out
}

#[test]
fn a_second_renderer_starts_from_the_file_the_first_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene();

    let first = context(dir.path());
    let file = first.pipeline_cache_file().expect("a cache file");
    assert!(file.starts_with(dir.path()), "{}", file.display());
    assert_eq!(
        first.pipeline_cache_loaded_bytes(),
        0,
        "nothing to start from"
    );
    assert!(!file.exists());
    let identity = first.pipeline_cache_identity();
    let a = render_and_drop(first, &scene);

    let written = std::fs::read(&file).expect("the first renderer wrote its cache");
    assert!(written.len() >= HEADER_BYTES, "{} bytes", written.len());
    assert_eq!(check_header(&written, &identity), Ok(()));
    let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(leftovers.len(), 1, "no temporary file left: {leftovers:?}");

    let second = context(dir.path());
    assert_eq!(second.pipeline_cache_loaded_bytes(), written.len());
    let b = render_and_drop(second, &scene);
    assert_eq!((a.width, a.height), (96, 72));
    assert!(a.pixels.iter().any(|p| p[0] > 40), "the scene is lit");
    assert!(
        a.pixels == b.pixels,
        "the same image from the cached pipelines"
    );
}

#[test]
fn a_file_from_another_device_is_ignored_and_replaced() {
    let dir = tempfile::tempdir().unwrap();
    // No pipeline made: this context writes nothing, it only names the file and the device.
    let probe = context(dir.path());
    let (file, identity) = (
        probe.pipeline_cache_file().unwrap(),
        probe.pipeline_cache_identity(),
    );
    drop(probe);
    assert!(
        !file.exists(),
        "a context that made no pipeline writes nothing"
    );
    let mut foreign = identity;
    foreign.uuid[0] ^= 0xff;
    std::fs::write(&file, header(32, 1, &foreign, &[1; 64])).unwrap();

    let ctx = context(dir.path());
    assert_eq!(
        ctx.pipeline_cache_loaded_bytes(),
        0,
        "the foreign file is not used"
    );
    let out = render_and_drop(ctx, &scene());
    assert_eq!(out.pixels.len(), 96 * 72);
    let rewritten = std::fs::read(&file).unwrap();
    assert_eq!(
        check_header(&rewritten, &identity),
        Ok(()),
        "replaced by this device's"
    );
}

#[test]
fn a_directory_that_cannot_be_made_is_no_error() {
    // A directory below a regular file can be neither read nor created.
    let blocker = tempfile::NamedTempFile::new().unwrap();
    let dir = blocker.path().join("senka");
    let ctx = context(&dir);
    assert_eq!(ctx.pipeline_cache_loaded_bytes(), 0);
    let out = render_and_drop(ctx, &scene());
    assert!(
        out.pixels.iter().any(|p| p[0] > 40),
        "rendered all the same"
    );
    assert!(!dir.exists());
}
