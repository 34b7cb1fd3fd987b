//! Scene files (TOML, docs/interface.md) to a validated [`Scene`].
//!
//! Every error is an [`Error::Input`] naming the scene file and the 1-based line, with a
//! message that starts with the key path: `scene.toml:12: light[1].kind: unknown "sopt"
//! (expected point, spot or directional)`. Array indices in key paths count from 0, as
//! `--debug-light` does. Unknown keys are errors (with a "did you mean"). A key of
//! docs/interface.md that does not apply to the kind of light or shape it is on (`cutoff_deg`
//! on a point light, `segments` on a cube) is checked like any other and then unused:
//! the docs/interface.md example lists every light key on one point light. Mesh files are
//! read relative to the scene file.
//!
//! How a file becomes a [`Scene`]: `node` parses the TOML into a tree that keeps every
//! key's byte span; `source` turns spans into lines and errors; `table` and `field` read
//! tables and values with their key paths, types and ranges. `Loader::scene` (below)
//! then reads the sections in a fixed order, each in the module named after it: `settings`
//! (`[render]`, `[camera]`, `[ambient]`), `light`, `material`, and `object`, which
//! builds meshes through `primitive` or reads OBJ files through `scene::obj`.

mod environment;
mod field;
pub mod frame;
mod light;
mod material;
mod node;
mod object;
mod place;
mod primitive;
mod settings;
mod source;
mod table;

use super::model::{self, Model};
use super::names::PrimitiveName;
use super::{Material, Scene};
use crate::config::MAX_SCENE_VALUES;
use crate::geometry::Mesh;
use crate::{Error, Result};
use node::Node;
use source::Cx;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use table::Tab;

/// Reads and validates the scene file at `path`; meshes are resolved relative to it.
/// A file that cannot be read is bad input (exit status 2), like one that does not parse.
/// Only a regular file within the scene limit is read (`config::MAX_SCENE_BYTES`).
///
/// A model file (glTF, GLB, PLY, OBJ: told by its content, whatever its name, and `.toml`
/// always a scene) is a scene of its own ([`frame::model_scene`]).
pub fn load(path: &Path) -> Result<Scene> {
    let is_toml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if !is_toml {
        if let Ok((file, _)) = crate::files::open(path, &crate::files::MESH) {
            use std::io::Read;
            let mut head = Vec::new();
            let _ = file.take(4096).read_to_end(&mut head);
            let model = match model::sniff(&head) {
                Ok(model::Format::Obj) => !frame::looks_like_toml(&head),
                Ok(_) | Err(_) => true,
            };
            if model {
                return Ok(frame::model_scene(model::load(path)?));
            }
        }
    }
    let bytes = crate::files::read(path, &crate::files::SCENE)
        .map_err(|e| Error::input(path, None, format!("cannot read: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let before = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        Error::input(path, Some(line), "not UTF-8 text")
    })?;
    parse(&text, path)
}

/// Parses scene TOML as if read from `path` (which names it in errors and anchors relative paths).
pub fn parse(text: &str, path: &Path) -> Result<Scene> {
    let cx = Cx::new(text, path);
    if let Some(at) = source::too_many_values(text, MAX_SCENE_VALUES) {
        return Err(Error::input(
            path,
            Some(cx.line(at)),
            format!(
                "more than {MAX_SCENE_VALUES} values (keys and array elements): no scene needs \
                 that many, and parsing them would take some 230 bytes each (config.rs \
                 MAX_SCENE_VALUES)"
            ),
        ));
    }
    let doc = node::parse_document(text).map_err(|e| {
        let line = e.span().map_or(1, |s| cx.line(s.start));
        let message: Vec<&str> = e
            .message()
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        Error::input(path, Some(line), format!("TOML: {}", message.join("; ")))
    })?;
    let mut loader = Loader {
        cx: &cx,
        meshes: HashMap::new(),
        models: HashMap::new(),
        warnings: Vec::new(),
    };
    let scene = loader.scene(&doc)?;
    // Only a scene that loads warns: a file that fails shows its one error line alone.
    for w in &loader.warnings {
        log::warn!("{w}");
    }
    Ok(scene)
}

const ROOT_KEYS: &[&str] = &[
    "render",
    "camera",
    "ambient",
    "environment",
    "light",
    "material",
    "object",
    "import",
];

/// Meshes shared between objects: primitives by their parameters, model files by file.
struct Loader<'a> {
    cx: &'a Cx<'a>,
    meshes: HashMap<(PrimitiveName, [u32; 4]), Arc<Mesh>>,
    /// A model file's parts and, per material of it, its index in `Scene::materials` once
    /// used.
    models: HashMap<PathBuf, (Model, Vec<Option<usize>>)>,
    /// One line each (`file:line: key: message`), logged once the scene has loaded.
    warnings: Vec<String>,
}

impl Loader<'_> {
    fn scene(&mut self, doc: &Node) -> Result<Scene> {
        let root = Tab::new(self.cx, String::new(), doc, 1, ROOT_KEYS)?;
        let render = settings::render(&root)?;
        // Without [camera], one that frames the objects (once they are read).
        let given = root.get("camera").is_some();
        let camera = match given {
            true => settings::camera(&root)?,
            false => crate::scene::Camera::looking_at(glam::Vec3::Z, glam::Vec3::ZERO),
        };
        let ambient = settings::ambient(&root)?;
        let environment = environment::environment(&root, &mut self.warnings)?;
        if render.background_environment && environment.is_none() {
            let t = root.sub("render", settings::RENDER_KEYS)?;
            let line = t.and_then(|t| t.get("background")).map_or(1, |f| f.line);
            return Err(self.cx.err(
                line,
                "render.background",
                "\"environment\" needs an [environment] table",
            ));
        }
        let lights = light::lights(&root)?;
        let materials: Vec<Material> = material::materials(&root, &mut self.warnings)?;
        let declared = materials.len();
        let mut scene = Scene {
            render,
            camera,
            ambient,
            environment,
            lights,
            materials,
            objects: Vec::new(),
        };
        self.objects(&mut scene, declared, &root)?;
        let imported = self.imports(&mut scene, declared, &root)?;
        if !given {
            match imported {
                Some(c) => {
                    let sized = root.get("render").is_some_and(|r| {
                        matches!(&r.node.value, node::Value::Table(t) if t.iter().any(|(k, _)| k.name == "width" || k.name == "height"))
                    });
                    if let (Some(a), false) = (c.aspect, sized) {
                        let w = scene.render.width as f32;
                        scene.render.height = ((w / a).round() as u32).clamp(1, 16384);
                    }
                    scene.camera = c.camera;
                }
                // Nothing to frame: the [camera] table is needed after all.
                None if scene.objects.is_empty() => settings::camera(&root).map(|_| ())?,
                None => scene.camera = frame::framing(scene.bounds(), scene.aspect()),
            }
        }
        self.check_light(&scene);
        Ok(scene)
    }
}

impl Loader<'_> {
    /// The warning for a scene that can only be black: no light, no ambient, no emission.
    fn check_light(&mut self, scene: &Scene) {
        let emits = scene
            .objects
            .iter()
            .any(|o| scene.materials[o.material].emissive.max_element() > 0.0);
        if scene.lights.is_empty()
            && scene.ambient.max_element() <= 0.0
            && !emits
            && !scene.objects.is_empty()
        {
            self.warnings.push(self.cx.err(1, "scene", "no light, no ambient and no emissive material: the image will be the background alone; add a [[light]] or an [ambient] intensity").to_string());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{
        Encoding, PlanarStyle, RenderSettings, Shading, Tonemap, TransparencyOrder, VolumeMethod,
    };
    use glam::Vec3;

    pub(super) fn parse_str(text: &str) -> Result<Scene> {
        parse(text, Path::new("scene.toml"))
    }

    fn message(text: &str) -> String {
        parse_str(text).unwrap_err().to_string()
    }

    pub(super) const CAMERA: &str = "[camera]\nposition = [0, 2, 6]\ntarget = [0, 0.5, 0]\n";

    /// The documented defaults, written out (not `RenderSettings::default()`, which is what
    /// the loader falls back to and so would agree with any value it held), with no
    /// `[render]` table and with an empty one (the two paths through `settings::render`).
    #[test]
    fn a_minimal_scene_takes_the_defaults() {
        let documented = RenderSettings {
            width: 640,
            height: 480,
            shading: Shading::Phong,
            background: Vec3::ZERO,
            msaa: 1,
            encoding: Encoding::Srgb,
            tonemap: Tonemap::Clamp,
            shadow_volume_method: VolumeMethod::ZFail,
            transparency_order: TransparencyOrder::Sorted,
            planar_style: PlanarStyle::Mask,
            planar_darken: 0.0,
            planar_clip: true,
            planar_lift: true,
            refraction: false,
            exposure: 0.0,
            background_environment: false,
        };
        for text in [CAMERA.to_string(), format!("[render]\n{CAMERA}")] {
            let s = parse_str(&text).unwrap();
            assert_eq!(s.render, documented, "{text}");
            assert_eq!(
                (s.camera.up, s.camera.fov_y_deg, s.camera.near, s.camera.far),
                (Vec3::Y, 45.0, 0.05, None)
            );
            assert_eq!(s.ambient, Vec3::ZERO);
            assert!(s.lights.is_empty() && s.objects.is_empty() && s.materials.is_empty());
        }
        // One key given, the others stay documented.
        let s = parse_str(&format!("[render]\nwidth = 32\n{CAMERA}")).unwrap();
        assert_eq!(
            s.render,
            RenderSettings {
                width: 32,
                ..documented
            }
        );
    }

    #[test]
    fn errors_point_at_the_line_and_key() {
        assert_eq!(
            message(&format!("{CAMERA}\n[[light]]\nkind = \"sopt\"\n")),
            "scene.toml:6: light[0].kind: unknown \"sopt\" (expected point, spot or directional)"
        );
        assert_eq!(
            message(&format!("[render]\nwidht = 3\n{CAMERA}")),
            "scene.toml:2: render.widht: unknown key (did you mean width?)"
        );
        assert_eq!(
            message("[camera\n"),
            "scene.toml:1: TOML: invalid table header; expected `.`, `]`"
        );
        assert_eq!(
            message(""),
            "scene.toml:1: camera: missing (a [camera] table with position and target is required)"
        );
    }
}
