//! `[[object]]`: a primitive or the parts of an OBJ file (all of them, or those `parts`
//! names), placed by its model matrix, with its material, shading and shadow switches.
//! OBJ files are read once per scene, however many objects load them.

use super::field::Field;
use super::material;
use super::node::Value;
use super::primitive::Shape;
use super::source::line_of;
use super::table::Tab;
use super::Loader;
use crate::geometry::Mesh;
use crate::scene::names::PrimitiveName;
use crate::scene::{obj, Object, Scene};
use crate::Result;
use glam::{Mat4, Vec3};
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
    "translate",
    "rotate_deg",
    "scale",
    "material",
    "shading",
    "casts_shadows",
    "receives_planar_shadows",
    "sort",
];

impl Loader<'_> {
    /// The `[[object]]` tables, added to `scene` after its `declared` materials.
    pub(super) fn objects(&mut self, scene: &mut Scene, declared: usize, root: &Tab) -> Result<()> {
        for (i, t) in root
            .array_of_tables("object", OBJECT_KEYS)?
            .iter()
            .enumerate()
        {
            self.object(scene, declared, t, i)?;
        }
        Ok(())
    }

    /// Adds the objects of one `[[object]]`: one, or one per part of its OBJ.
    fn object(&mut self, scene: &mut Scene, declared: usize, t: &Tab, index: usize) -> Result<()> {
        let name = format!("object[{index}]");
        // The scene material the object names, if any.
        let named = t
            .get("material")
            .map(|f| material::named(&scene.materials[..declared], &f))
            .transpose()?;
        let model = model_matrix(t)?;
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
        // (mesh, material, is a plane, part name)
        let mut parts: Vec<(Arc<Mesh>, usize, bool, String)> = Vec::new();
        match (t.get("mesh"), t.get("primitive")) {
            (Some(_), Some(p)) => {
                return Err(p.err("an object has a mesh or a primitive, not both"))
            }
            (None, None) => return Err(t.err("missing mesh or primitive (one is required)")),
            (None, Some(p)) => {
                let kind: PrimitiveName = p.name()?;
                if let Some((f, _)) = &selected {
                    return Err(f.err("only a mesh has parts (a primitive is one shape)"));
                }
                let (mesh, plane) = self.primitive(kind, &shape)?;
                let material = named.unwrap_or_else(|| material::default_material(scene, declared));
                parts.push((mesh, material, plane, name.clone()));
            }
            (Some(m), None) => {
                let file = self.cx.dir.join(m.str()?);
                let key = file.canonicalize().unwrap_or_else(|_| file.clone());
                if !self.objs.contains_key(&key) {
                    let reader = obj::open(&file)
                        .map_err(|e| m.err(format!("cannot read \"{}\": {e}", file.display())))?;
                    let loaded = obj::read(reader, &file)?;
                    if loaded.parts.is_empty() {
                        return Err(m.err(format!("\"{}\" has no faces", file.display())));
                    }
                    let n = loaded.materials.len();
                    self.objs.insert(key.clone(), (loaded, vec![None; n]));
                }
                let (loaded, mapped) = self.objs.get_mut(&key).expect("inserted above");
                if let Some((f, names)) = &selected {
                    check_part_names(f, names, loaded, &file)?;
                }
                let chosen = |p: &&obj::Part| {
                    selected
                        .as_ref()
                        .is_none_or(|(_, names)| names.contains(&p.name.as_str()))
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
                    parts.push((
                        part.mesh.clone(),
                        material,
                        part.is_plane,
                        format!("{name}/{}", part.name),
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
        for (mesh, material, plane, part_name) in parts {
            let casts_shadows = casts.unwrap_or(scene.materials[material].transmission <= 0.0);
            scene.objects.push(Object {
                name: part_name,
                mesh,
                model,
                material,
                shading,
                casts_shadows,
                receives_planar_shadows: receives_value && plane,
                sort,
            });
        }
        Ok(())
    }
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
fn check_part_names(f: &Field, names: &[&str], loaded: &obj::ObjFile, file: &Path) -> Result<()> {
    let Some(missing) = names
        .iter()
        .find(|n| !loaded.parts.iter().any(|p| p.name == **n))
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

/// M = T * Rz * Ry * Rx * S, rotations in degrees.
fn model_matrix(t: &Tab) -> Result<Mat4> {
    let translate = t.vec3("translate")?.unwrap_or(Vec3::ZERO);
    let rotate = t.vec3("rotate_deg")?.unwrap_or(Vec3::ZERO);
    let scale = match t.get("scale") {
        Some(f) => {
            let s = match f.node.value {
                Value::Array(_) => f.vec3()?,
                Value::Int(_) | Value::Float(_) => Vec3::splat(f.f32()?),
                _ => return Err(f.expected("a number or [x, y, z]")),
            };
            if s.cmpeq(Vec3::ZERO).any() {
                return Err(f.err("must not be 0 (a flattened object has no normals)"));
            }
            s
        }
        None => Vec3::ONE,
    };
    Ok(Mat4::from_translation(translate)
        * Mat4::from_rotation_z(rotate.z.to_radians())
        * Mat4::from_rotation_y(rotate.y.to_radians())
        * Mat4::from_rotation_x(rotate.x.to_radians())
        * Mat4::from_scale(scale))
}
