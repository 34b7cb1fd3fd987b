//! `[[object]]`: a primitive or the parts of a model file (OBJ, glTF 2.0 or PLY: all of
//! them, or those `parts` names by part or node name), placed by its model matrix
//! (`place`), with its material, shading and shadow switches; and `[[import]]`, which
//! brings a glTF's lights and cameras too. Model files are read once per scene, however
//! many objects load them.

use super::field::Field;
use super::material;
use super::node::Value;
use super::place::{flipped, Placement, PLACEMENT_KEYS};
use super::primitive::Shape;
use super::source::line_of;
use super::table::Tab;
use super::Loader;
use crate::geometry::Mesh;
use crate::scene::model::{self, Model};
use crate::scene::names::PrimitiveName;
use crate::scene::{Camera, Object, Scene};
use crate::Result;
use glam::Mat4;
use std::path::Path;
use std::sync::Arc;

const OBJECT_KEYS: &[&str] = &[
    "mesh",
    "parts",
    "primitive",
    "size",
    "segments",
    "rings",
    "major_radius",
    "minor_radius",
    "material",
    "shading",
    "casts_shadows",
    "receives_planar_shadows",
    "sort",
];

const IMPORT_KEYS: &[&str] = &[
    "gltf",
    "parts",
    "lights",
    "camera",
    "material",
    "shading",
    "casts_shadows",
    "sort",
];

/// The keys of a table that are not placement keys, then the placement keys.
fn keys(own: &[&'static str]) -> Vec<&'static str> {
    own.iter().chain(PLACEMENT_KEYS).copied().collect()
}

/// One part of what an object draws: mesh, material, whether it is a plane, name, and
/// where its node puts it in the object.
type Drawn = (Arc<Mesh>, usize, bool, String, Mat4);

impl Loader<'_> {
    /// The `[[object]]` tables, added to `scene` after its `declared` materials.
    pub(super) fn objects(&mut self, scene: &mut Scene, declared: usize, root: &Tab) -> Result<()> {
        for (i, t) in root
            .array_of_tables("object", &keys(OBJECT_KEYS))?
            .iter()
            .enumerate()
        {
            self.object(scene, declared, t, &format!("object[{i}]"), "mesh")?;
        }
        Ok(())
    }

    /// The `[[import]]` tables: their files' parts as objects, their lights added to the
    /// scene's, and the first import's first camera (unless `camera = false`), returned for
    /// a scene without `[camera]`.
    pub(super) fn imports(
        &mut self,
        scene: &mut Scene,
        declared: usize,
        root: &Tab,
    ) -> Result<Option<model::ModelCamera>> {
        let mut camera = None;
        for (i, t) in root
            .array_of_tables("import", &keys(IMPORT_KEYS))?
            .iter()
            .enumerate()
        {
            let (key, m) = self.object(scene, declared, t, &format!("import[{i}]"), "gltf")?;
            let loaded = &self.models[&key].0;
            if t.bool("lights")?.unwrap_or(true) {
                for l in &loaded.lights {
                    scene.lights.push(placed_light(l, m));
                }
            }
            if t.bool("camera")?.unwrap_or(true) && camera.is_none() {
                camera = loaded.cameras.first().map(|c| model::ModelCamera {
                    camera: Camera {
                        position: m.transform_point3(c.camera.position),
                        target: m.transform_point3(c.camera.target),
                        up: m.transform_vector3(c.camera.up).normalize_or(c.camera.up),
                        ..c.camera
                    },
                    ..c.clone()
                });
            }
        }
        Ok(camera)
    }

    /// Adds the objects of one table: one, or one per part of its model file (read from the
    /// path at `file_key`). Returns the file's key in `models` (empty for a primitive) and
    /// the object's matrix.
    fn object(
        &mut self,
        scene: &mut Scene,
        declared: usize,
        t: &Tab,
        name: &str,
        file_key: &str,
    ) -> Result<(std::path::PathBuf, Mat4)> {
        // The scene material the object names, if any.
        let named = t
            .get("material")
            .map(|f| material::named(&scene.materials[..declared], &f))
            .transpose()?;
        let placement = Placement::read(t)?;
        let shading = t.name("shading")?;
        let casts = t.bool("casts_shadows")?;
        let sort = t.name("sort")?.unwrap_or_default();
        let receives = t.get("receives_planar_shadows");
        let receives_value = receives
            .as_ref()
            .map(|f| f.bool())
            .transpose()?
            .unwrap_or(false);

        // Read (and checked) whatever the shape; each primitive uses its own.
        let shape = Shape::read(t)?;
        let selected = t
            .get("parts")
            .map(|f| part_names(&f).map(|names| (f, names)))
            .transpose()?;
        let mut parts: Vec<Drawn> = Vec::new();
        let mut key = std::path::PathBuf::new();
        match (t.get(file_key), t.get("primitive")) {
            (Some(_), Some(p)) => {
                return Err(p.err("an object has a mesh or a primitive, not both"))
            }
            (None, None) if file_key == "mesh" => {
                return Err(t.err("missing mesh or primitive (one is required)"))
            }
            (None, None) => return Err(t.missing(file_key, "the model file to import")),
            (None, Some(p)) => {
                let kind: PrimitiveName = p.name()?;
                if let Some((f, _)) = &selected {
                    return Err(f.err("only a mesh has parts (a primitive is one shape)"));
                }
                let (mesh, plane) = self.primitive(kind, &shape)?;
                let material = named.unwrap_or_else(|| material::default_material(scene, declared));
                parts.push((mesh, material, plane, name.to_owned(), Mat4::IDENTITY));
            }
            (Some(m), None) => {
                let file = self.cx.dir.join(m.str()?);
                key = file.canonicalize().unwrap_or_else(|_| file.clone());
                if !self.models.contains_key(&key) {
                    crate::files::open(&file, &crate::files::MESH)
                        .map_err(|e| m.err(format!("cannot read \"{}\": {e}", file.display())))?;
                    let loaded = model::load(&file)?;
                    if loaded.parts.is_empty() {
                        return Err(m.err(format!("\"{}\" has no faces", file.display())));
                    }
                    let n = loaded.materials.len();
                    self.models.insert(key.clone(), (loaded, vec![None; n]));
                }
                let (loaded, mapped) = self.models.get_mut(&key).expect("inserted above");
                if let Some((f, names)) = &selected {
                    check_part_names(f, names, loaded, &file)?;
                }
                let chosen = |p: &&model::Part| {
                    selected.as_ref().is_none_or(|(_, names)| {
                        names.contains(&p.name.as_str()) || names.contains(&p.node.as_str())
                    })
                };
                for part in loaded.parts.iter().filter(chosen) {
                    let material = match named {
                        Some(i) => i,
                        None => *mapped[part.material].get_or_insert_with(|| {
                            scene
                                .materials
                                .push(loaded.materials[part.material].clone());
                            scene.materials.len() - 1
                        }),
                    };
                    let shown = match part.node.is_empty() || part.node == part.name {
                        true => part.name.clone(),
                        false => format!("{}/{}", part.node, part.name),
                    };
                    parts.push((
                        part.mesh.clone(),
                        material,
                        part.is_plane,
                        format!("{name}/{shown}"),
                        part.transform,
                    ));
                }
            }
        }
        if receives_value {
            let f = receives.as_ref().expect("read above");
            if !parts.iter().any(|p| p.2) {
                return Err(f.err("only planes receive planar shadows, and this object has none"));
            }
        }
        if placement.flip_winding {
            for p in &mut parts {
                p.0 = Arc::new(flipped(&p.0));
            }
        }
        let placed: Vec<(&Mesh, Mat4)> = parts.iter().map(|p| (&*p.0, p.4)).collect();
        let model = placement.matrix(&placed).map_err(|line| {
            self.cx.err(
                line,
                &format!("{name}.fit"),
                "the object has no extent to fit",
            )
        })?;
        for (mesh, material, plane, part_name, node) in parts {
            let casts_shadows = casts.unwrap_or(!scene.materials[material].is_transparent());
            if !scene.materials[material].two_sided {
                self.check_winding(t, &part_name, &mesh);
            }
            scene.objects.push(Object {
                name: part_name,
                mesh,
                model: model * node,
                material,
                shading,
                casts_shadows,
                receives_planar_shadows: receives_value && plane,
                sort,
            });
        }
        Ok((key, model))
    }

    /// The warning for a closed mesh wound inward, once per object part.
    fn check_winding(&mut self, t: &Tab, name: &str, mesh: &Mesh) {
        if let Some(volume) = crate::geometry::inward_volume(mesh) {
            self.warnings.push(t.err(format!(
                "{name} is a closed mesh wound inward (signed volume {volume:.3e}), so its outside faces are culled and it looks black or missing; set flip_winding = true (or two_sided = true on its material)"
            )).to_string());
        }
    }
}

/// A light of an imported file, placed by the import's matrix.
fn placed_light(l: &crate::scene::Light, m: Mat4) -> crate::scene::Light {
    use crate::scene::LightKind;
    let mut out = *l;
    let dir = |d: glam::Vec3| m.transform_vector3(d).normalize_or(d);
    out.kind = match l.kind {
        LightKind::Point { position } => LightKind::Point {
            position: m.transform_point3(position),
        },
        LightKind::Spot {
            position,
            direction,
            cutoff_deg,
            inner_deg,
        } => LightKind::Spot {
            position: m.transform_point3(position),
            direction: dir(direction),
            cutoff_deg,
            inner_deg,
        },
        LightKind::Directional { direction } => LightKind::Directional {
            direction: dir(direction),
        },
    };
    out
}

/// `parts`: the part names as written, at least one, none twice.
fn part_names<'a>(f: &Field<'a>) -> Result<Vec<&'a str>> {
    let Value::Array(items) = &f.node.value else {
        return Err(f.expected("an array of part names"));
    };
    if items.is_empty() {
        return Err(f.err(
            "empty (name at least one part of the mesh, or leave parts out to load all of them)",
        ));
    }
    let mut names: Vec<&'a str> = Vec::with_capacity(items.len());
    for (i, node) in items.iter().enumerate() {
        let element = Field {
            cx: f.cx,
            path: format!("{}[{i}]", f.path),
            line: line_of(f.cx, &node.span, f.line),
            node,
        };
        let name = element.str()?;
        if names.contains(&name) {
            return Err(element.err(format!("part \"{name}\" is listed twice")));
        }
        names.push(name);
    }
    Ok(names)
}

/// Every name in `parts` is a part of the OBJ at `file`; the error lists those it has.
fn check_part_names(f: &Field, names: &[&str], loaded: &Model, file: &Path) -> Result<()> {
    let Some(missing) = names
        .iter()
        .find(|n| !loaded.parts.iter().any(|p| p.name == **n || p.node == **n))
    else {
        return Ok(());
    };
    // A name can be several parts (one per material); list it once.
    let mut have: Vec<&str> = Vec::new();
    for p in &loaded.parts {
        if !have.contains(&p.name.as_str()) {
            have.push(&p.name);
        }
    }
    let shown = file.file_name().map_or_else(
        || file.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    Err(f.err(format!(
        "no part \"{missing}\" in {shown} (it has {})",
        have.join(", ")
    )))
}
