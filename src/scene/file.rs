//! Scene files (TOML, INTERFACE.md) to a validated [`Scene`].
//!
//! Every error is an [`Error::Input`] naming the scene file and the 1-based line, with a
//! message that starts with the key path: `scene.toml:12: light[1].kind: unknown "sopt"
//! (expected point, spot or directional)`. Array indices in key paths count from 0, as
//! `--debug-light` does. Unknown keys are errors (with a "did you mean"). A key of
//! INTERFACE.md that does not apply to the kind of light or shape it is on (`cutoff_deg`
//! on a point light, `segments` on a cube) is checked like any other and then unused:
//! the INTERFACE.md example lists every light key on one point light. Mesh files are
//! read relative to the scene file.

mod node;

use super::names::{one_of, unknown_name, LightKindName, PrimitiveName};
use super::{obj, Attenuation, Camera, Light, LightKind, Material, Object, RenderSettings, Scene};
use crate::config::MAX_LIGHTS;
use crate::geometry::{primitives, Mesh};
use crate::{Error, Result};
use glam::{Mat4, Vec2, Vec3};
use node::{Key, Node, Value};
use std::collections::HashMap;
use std::fmt::Display;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Arc;

/// Reads and validates the scene file at `path`; meshes are resolved relative to it.
/// A file that cannot be read is bad input (exit status 2), like one that does not parse.
pub fn load(path: &Path) -> Result<Scene> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::input(path, None, format!("cannot read: {e}")))?;
    parse(&text, path)
}

/// Parses scene TOML as if read from `path` (which names it in errors and anchors relative paths).
pub fn parse(text: &str, path: &Path) -> Result<Scene> {
    let cx = Cx::new(text, path);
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
    Loader {
        cx: &cx,
        meshes: HashMap::new(),
        objs: HashMap::new(),
    }
    .scene(&doc)
}

/// The largest render size, and the largest tessellation a primitive may ask for.
const MAX_SIZE: u32 = 16384;
const MAX_SEGMENTS: u32 = 4096;
/// The widest PCF kernel: a wider one is a slide show, not a shadow (and a GPU timeout).
const MAX_PCF_KERNEL: u32 = 63;

const ROOT_KEYS: &[&str] = &["render", "camera", "ambient", "light", "material", "object"];
const RENDER_KEYS: &[&str] = &[
    "width",
    "height",
    "shading",
    "background",
    "msaa",
    "encoding",
    "tonemap",
    "shadow_volume_method",
    "transparency_order",
    "planar_style",
];
const CAMERA_KEYS: &[&str] = &["position", "target", "up", "fov_y_deg", "near", "far"];
const AMBIENT_KEYS: &[&str] = &["intensity"];
const LIGHT_KEYS: &[&str] = &[
    "kind",
    "position",
    "direction",
    "intensity",
    "attenuation",
    "cutoff_deg",
    "inner_deg",
    "range",
    "shadow",
    "shadow_map_size",
    "pcf_kernel",
];
const ATTENUATION_KEYS: &[&str] = &["c1", "c2", "c3"];
const MATERIAL_KEYS: &[&str] = &[
    "name",
    "brdf",
    "ka",
    "kd",
    "ks",
    "shininess",
    "roughness",
    "f0",
    "transmission",
    "filter",
    "transparency",
    "ior",
    "emissive",
    "two_sided",
    "mirror",
];
const OBJECT_KEYS: &[&str] = &[
    "mesh",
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
];

/// The scene file: its name for errors, its directory for relative paths, its lines.
struct Cx<'a> {
    file: &'a Path,
    dir: PathBuf,
    line_starts: Vec<usize>,
}

impl<'a> Cx<'a> {
    fn new(text: &str, file: &'a Path) -> Cx<'a> {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Cx {
            file,
            dir: file.parent().map(Path::to_path_buf).unwrap_or_default(),
            line_starts,
        }
    }

    /// 1-based line of a byte offset.
    fn line(&self, offset: usize) -> usize {
        self.line_starts.partition_point(|&s| s <= offset)
    }

    fn err(&self, line: usize, path: &str, message: impl Display) -> Error {
        Error::input(self.file, Some(line), format!("{path}: {message}"))
    }
}

/// A table being read: its key path, the line errors about it point at, its entries.
struct Tab<'a> {
    cx: &'a Cx<'a>,
    path: String,
    line: usize,
    entries: &'a [(Key, Node)],
}

/// One value being read.
struct Field<'a> {
    cx: &'a Cx<'a>,
    path: String,
    line: usize,
    node: &'a Node,
}

fn line_of(cx: &Cx, span: &Option<std::ops::Range<usize>>, fallback: usize) -> usize {
    span.as_ref().map_or(fallback, |s| cx.line(s.start))
}

/// Edit distance, for "did you mean".
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

impl<'a> Tab<'a> {
    /// `node` as a table whose keys must be among `allowed`.
    fn new(
        cx: &'a Cx<'a>,
        path: String,
        node: &'a Node,
        fallback_line: usize,
        allowed: &[&str],
    ) -> Result<Tab<'a>> {
        let line = line_of(cx, &node.span, fallback_line);
        let Value::Table(entries) = &node.value else {
            return Err(cx.err(
                line,
                &path,
                format!("expected a table, found {}", node.value.kind()),
            ));
        };
        let tab = Tab {
            cx,
            path,
            line,
            entries,
        };
        for (key, _) in entries {
            if !allowed.contains(&key.name.as_str()) {
                let near = allowed
                    .iter()
                    .copied()
                    .filter(|a| distance(a, &key.name) <= 2)
                    .min_by_key(|a| distance(a, &key.name));
                let hint = match near {
                    Some(n) => format!("did you mean {n}?"),
                    None => format!("expected {}", one_of(allowed)),
                };
                return Err(cx.err(
                    line_of(cx, &key.span, tab.line),
                    &tab.child(&key.name),
                    format!("unknown key ({hint})"),
                ));
            }
        }
        Ok(tab)
    }

    fn child(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    fn get(&self, key: &str) -> Option<Field<'a>> {
        self.entries
            .iter()
            .find(|(k, _)| k.name == key)
            .map(|(k, v)| {
                let key_line = line_of(self.cx, &k.span, self.line);
                Field {
                    cx: self.cx,
                    path: self.child(key),
                    line: line_of(self.cx, &v.span, key_line),
                    node: v,
                }
            })
    }

    fn required(&self, key: &str, what: &str) -> Result<Field<'a>> {
        self.get(key).ok_or_else(|| self.missing(key, what))
    }

    /// `{path}.{key}: missing ({what})`, at the table's line.
    fn missing(&self, key: &str, what: &str) -> Error {
        self.cx
            .err(self.line, &self.child(key), format!("missing ({what})"))
    }

    fn sub(&self, key: &str, allowed: &[&str]) -> Result<Option<Tab<'a>>> {
        self.get(key)
            .map(|f| Tab::new(self.cx, f.path, f.node, f.line, allowed))
            .transpose()
    }

    /// `[[key]]`: the array of tables under `key`.
    fn array_of_tables(&self, key: &str, allowed: &[&str]) -> Result<Vec<Tab<'a>>> {
        let Some(f) = self.get(key) else {
            return Ok(Vec::new());
        };
        let Value::Array(items) = &f.node.value else {
            return Err(f.err(format!(
                "expected [[{key}]] tables, found {}",
                f.node.value.kind()
            )));
        };
        items
            .iter()
            .enumerate()
            .map(|(i, item)| Tab::new(self.cx, format!("{key}[{i}]"), item, f.line, allowed))
            .collect()
    }

    fn err(&self, message: impl Display) -> Error {
        self.cx.err(self.line, &self.path, message)
    }

    // Optional values of each type.
    fn f32(&self, key: &str) -> Result<Option<f32>> {
        self.get(key).map(|f| f.f32()).transpose()
    }
    fn bool(&self, key: &str) -> Result<Option<bool>> {
        self.get(key).map(|f| f.bool()).transpose()
    }
    fn vec3(&self, key: &str) -> Result<Option<Vec3>> {
        self.get(key).map(|f| f.vec3()).transpose()
    }
    fn colour(&self, key: &str) -> Result<Option<Vec3>> {
        self.get(key).map(|f| f.colour()).transpose()
    }
    fn name<T: FromStr<Err = String>>(&self, key: &str) -> Result<Option<T>> {
        self.get(key).map(|f| f.name()).transpose()
    }
    /// A unit direction (normalised here; zero length is an error).
    fn direction(&self, key: &str) -> Result<Option<Vec3>> {
        self.get(key).map(|f| f.direction()).transpose()
    }
}

impl<'a> Field<'a> {
    fn err(&self, message: impl Display) -> Error {
        self.cx.err(self.line, &self.path, message)
    }

    fn expected(&self, what: &str) -> Error {
        self.err(format!("expected {what}, found {}", self.node.value.kind()))
    }

    fn element(&self, i: usize, node: &'a Node) -> Field<'a> {
        Field {
            cx: self.cx,
            path: format!("{}[{i}]", self.path),
            line: line_of(self.cx, &node.span, self.line),
            node,
        }
    }

    fn f32(&self) -> Result<f32> {
        let v = match self.node.value {
            Value::Int(i) => i as f64,
            Value::Float(f) => f,
            _ => return Err(self.expected("a number")),
        };
        let f = v as f32;
        if !f.is_finite() {
            return Err(self.err(format!("expected a finite number, found {v}")));
        }
        Ok(f)
    }

    fn u32(&self) -> Result<u32> {
        match self.node.value {
            Value::Int(i) if i < 0 => {
                Err(self.err(format!("expected a whole number >= 0, found {i}")))
            }
            Value::Int(i) => u32::try_from(i).map_err(|_| self.err(format!("{i} is too large"))),
            _ => Err(self.expected("a whole number")),
        }
    }

    fn bool(&self) -> Result<bool> {
        match self.node.value {
            Value::Bool(b) => Ok(b),
            _ => Err(self.expected("true or false")),
        }
    }

    fn str(&self) -> Result<&'a str> {
        match &self.node.value {
            Value::Str(s) => Ok(s),
            _ => Err(self.expected("a string")),
        }
    }

    fn name<T: FromStr<Err = String>>(&self) -> Result<T> {
        self.str()?.parse().map_err(|e: String| self.err(e))
    }

    fn floats<const N: usize>(&self) -> Result<[f32; N]> {
        let what = format!("an array of {N} numbers");
        let Value::Array(items) = &self.node.value else {
            return Err(self.expected(&what));
        };
        if items.len() != N {
            return Err(self.err(format!("expected {what}, found {} elements", items.len())));
        }
        let mut out = [0.0; N];
        for (i, (o, item)) in out.iter_mut().zip(items).enumerate() {
            *o = self.element(i, item).f32()?;
        }
        Ok(out)
    }

    fn vec3(&self) -> Result<Vec3> {
        self.floats::<3>().map(Vec3::from_array)
    }

    /// A colour: [r, g, b] or one number for grey.
    fn colour(&self) -> Result<Vec3> {
        match self.node.value {
            Value::Int(_) | Value::Float(_) => self.f32().map(Vec3::splat),
            Value::Array(_) => self.vec3(),
            _ => Err(self.expected("[r, g, b] or a number")),
        }
    }

    fn direction(&self) -> Result<Vec3> {
        let v = self.vec3()?;
        let n = v.normalize_or_zero();
        if n == Vec3::ZERO || !n.is_finite() {
            return Err(self.err("zero-length vector (a direction is needed)"));
        }
        Ok(n)
    }

    /// Checks `ok(v)`; the error says "must be {rule} (got v)".
    fn check<T: Display + Copy>(&self, v: T, ok: bool, rule: impl Display) -> Result<T> {
        if ok {
            Ok(v)
        } else {
            Err(self.err(format!("must be {rule} (got {v})")))
        }
    }
}

fn tab_f32(t: &Tab, key: &str, default: f32, ok: impl Fn(f32) -> bool, rule: &str) -> Result<f32> {
    match t.get(key) {
        Some(f) => {
            let v = f.f32()?;
            f.check(v, ok(v), rule)
        }
        None => Ok(default),
    }
}

fn tab_u32(t: &Tab, key: &str, default: u32, ok: impl Fn(u32) -> bool, rule: &str) -> Result<u32> {
    match t.get(key) {
        Some(f) => {
            let v = f.u32()?;
            f.check(v, ok(v), rule)
        }
        None => Ok(default),
    }
}

/// Meshes shared between objects: primitives by their parameters, OBJs by file.
struct Loader<'a> {
    cx: &'a Cx<'a>,
    meshes: HashMap<(PrimitiveName, [u32; 4]), Arc<Mesh>>,
    /// An OBJ's parts and, per OBJ material, its index in `Scene::materials` once used.
    objs: HashMap<PathBuf, (obj::ObjFile, Vec<Option<usize>>)>,
}

impl Loader<'_> {
    fn scene(mut self, doc: &Node) -> Result<Scene> {
        let cx = self.cx;
        let root = Tab::new(cx, String::new(), doc, 1, ROOT_KEYS)?;
        let render = match root.sub("render", RENDER_KEYS)? {
            Some(t) => render(&t)?,
            None => RenderSettings::default(),
        };
        let camera = match root.sub("camera", CAMERA_KEYS)? {
            Some(t) => camera(&t)?,
            None => {
                return Err(cx.err(
                    1,
                    "camera",
                    "missing (a [camera] table with position and target is required)",
                ))
            }
        };
        let ambient = match root.sub("ambient", AMBIENT_KEYS)? {
            Some(t) => t.colour("intensity")?.unwrap_or(Vec3::ZERO),
            None => Vec3::ZERO,
        };
        let mut lights = Vec::new();
        for t in root.array_of_tables("light", LIGHT_KEYS)? {
            if lights.len() == MAX_LIGHTS as usize {
                return Err(t.err(format!("too many lights (at most {MAX_LIGHTS})")));
            }
            lights.push(light(&t)?);
        }
        let mut materials: Vec<Material> = Vec::new();
        let mut material_lines: HashMap<String, usize> = HashMap::new();
        for (i, t) in root
            .array_of_tables("material", MATERIAL_KEYS)?
            .iter()
            .enumerate()
        {
            let m = material(t, i)?;
            if let Some(&line) = material_lines.get(&m.name) {
                // An unnamed material is called material[i], which a user may have taken.
                let message = format!("material \"{}\" is already defined on line {line}", m.name);
                return Err(match t.get("name") {
                    Some(f) => f.err(message),
                    None => t.err(message),
                });
            }
            material_lines.insert(m.name.clone(), t.get("name").map_or(t.line, |f| f.line));
            materials.push(m);
        }
        let declared = materials.len();
        let mut scene = Scene {
            render,
            camera,
            ambient,
            lights,
            materials,
            objects: Vec::new(),
        };
        for (i, t) in root
            .array_of_tables("object", OBJECT_KEYS)?
            .iter()
            .enumerate()
        {
            self.object(&mut scene, declared, t, i)?;
        }
        Ok(scene)
    }

    /// Adds the objects of one `[[object]]`: one, or one per part of its OBJ.
    fn object(&mut self, scene: &mut Scene, declared: usize, t: &Tab, index: usize) -> Result<()> {
        let name = format!("object[{index}]");
        // The scene material the object names, if any.
        let named = match t.get("material") {
            Some(f) => {
                let want = f.str()?;
                match scene.materials[..declared]
                    .iter()
                    .position(|m| m.name == want)
                {
                    Some(i) => Some(i),
                    None => {
                        let defined: Vec<&str> = scene.materials[..declared]
                            .iter()
                            .map(|m| m.name.as_str())
                            .collect();
                        let hint = if defined.is_empty() {
                            "no [[material]] is defined".to_string()
                        } else {
                            format!("defined: {}", defined.join(", "))
                        };
                        return Err(f.err(format!(
                            "unknown material \"{}\" ({hint})",
                            want.escape_debug()
                        )));
                    }
                }
            }
            None => None,
        };
        let model = model_matrix(t)?;
        let shading = t.name("shading")?;
        let casts = t.bool("casts_shadows")?;
        let receives = t.get("receives_planar_shadows");
        let receives_value = receives
            .as_ref()
            .map(|f| f.bool())
            .transpose()?
            .unwrap_or(false);

        // Read (and checked) whatever the shape; each primitive uses its own.
        let shape = Shape::read(t)?;
        // (mesh, material, is a plane, part name)
        let mut parts: Vec<(Arc<Mesh>, usize, bool, String)> = Vec::new();
        match (t.get("mesh"), t.get("primitive")) {
            (Some(_), Some(p)) => {
                return Err(p.err("an object has a mesh or a primitive, not both"))
            }
            (None, None) => return Err(t.err("missing mesh or primitive (one is required)")),
            (None, Some(p)) => {
                let kind: PrimitiveName = p.name()?;
                let (mesh, plane) = self.primitive(kind, &shape)?;
                let material = named.unwrap_or_else(|| default_material(scene, declared));
                parts.push((mesh, material, plane, name.clone()));
            }
            (Some(m), None) => {
                let file = self.cx.dir.join(m.str()?);
                let key = file.canonicalize().unwrap_or_else(|_| file.clone());
                if !self.objs.contains_key(&key) {
                    let bytes = std::fs::read(&file)
                        .map_err(|e| m.err(format!("cannot read \"{}\": {e}", file.display())))?;
                    let loaded = obj::parse(&bytes, &file)?;
                    if loaded.parts.is_empty() {
                        return Err(m.err(format!("\"{}\" has no faces", file.display())));
                    }
                    let n = loaded.materials.len();
                    self.objs.insert(key.clone(), (loaded, vec![None; n]));
                }
                let (loaded, mapped) = self.objs.get_mut(&key).expect("inserted above");
                for part in &loaded.parts {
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
            });
        }
        Ok(())
    }

    /// The primitive's mesh (shared between objects with the same parameters) and
    /// whether it is a plane.
    fn primitive(&mut self, kind: PrimitiveName, shape: &Shape) -> Result<(Arc<Mesh>, bool)> {
        let params: [f32; 4] = match kind {
            PrimitiveName::Plane => [shape.size.x, shape.size.y, 0.0, 0.0],
            PrimitiveName::Cube => [0.0; 4],
            PrimitiveName::Sphere => [shape.segments as f32, shape.rings as f32, 0.0, 0.0],
            PrimitiveName::Torus => [
                shape.segments as f32,
                shape.rings as f32,
                shape.major_radius,
                shape.minor_radius,
            ],
        };
        let mesh = self
            .meshes
            .entry((kind, params.map(f32::to_bits)))
            .or_insert_with(|| {
                Arc::new(match kind {
                    PrimitiveName::Plane => primitives::plane(Vec2::new(params[0], params[1])),
                    PrimitiveName::Cube => primitives::cube(),
                    PrimitiveName::Sphere => primitives::sphere(params[0] as u32, params[1] as u32),
                    PrimitiveName::Torus => {
                        primitives::torus(params[2], params[3], params[0] as u32, params[1] as u32)
                    }
                })
            })
            .clone();
        Ok((mesh, kind == PrimitiveName::Plane))
    }
}

/// The parameters of the primitives, with their defaults.
struct Shape {
    /// plane: [sx, sz].
    size: Vec2,
    /// sphere, torus.
    segments: u32,
    rings: u32,
    /// torus.
    major_radius: f32,
    minor_radius: f32,
}

impl Shape {
    fn read(t: &Tab) -> Result<Shape> {
        let count = |key: &str, default: u32, min: u32| {
            tab_u32(
                t,
                key,
                default,
                |v| (min..=MAX_SEGMENTS).contains(&v),
                &format!("in {min}..={MAX_SEGMENTS}"),
            )
        };
        let size = match t.get("size") {
            Some(f) => {
                let s = Vec2::from_array(f.floats::<2>()?);
                if s.min_element() <= 0.0 {
                    return Err(f.err(format!("must be two sizes > 0 (got [{}, {}])", s.x, s.y)));
                }
                s
            }
            None => Vec2::ONE,
        };
        Ok(Shape {
            size,
            segments: count("segments", 64, 3)?,
            rings: count("rings", 32, 2)?,
            major_radius: tab_f32(t, "major_radius", 1.0, |v| v > 0.0, "> 0")?,
            minor_radius: tab_f32(t, "minor_radius", 0.25, |v| v > 0.0, "> 0")?,
        })
    }
}

/// The material of objects that name none: the scene's `default` if it defines one,
/// else the INTERFACE.md defaults (added once).
fn default_material(scene: &mut Scene, declared: usize) -> usize {
    if let Some(i) = scene.materials[..declared]
        .iter()
        .position(|m| m.name == "default")
    {
        return i;
    }
    if let Some(i) = scene.materials[declared..].iter().position(|m| {
        m.name == "default"
            && *m
                == Material {
                    name: "default".into(),
                    ..Material::default()
                }
    }) {
        return declared + i;
    }
    scene.materials.push(Material {
        name: "default".into(),
        ..Material::default()
    });
    scene.materials.len() - 1
}

fn render(t: &Tab) -> Result<RenderSettings> {
    let d = RenderSettings::default();
    let size_rule = format!("in 1..={MAX_SIZE}");
    Ok(RenderSettings {
        width: tab_u32(
            t,
            "width",
            d.width,
            |v| (1..=MAX_SIZE).contains(&v),
            &size_rule,
        )?,
        height: tab_u32(
            t,
            "height",
            d.height,
            |v| (1..=MAX_SIZE).contains(&v),
            &size_rule,
        )?,
        shading: t.name("shading")?.unwrap_or(d.shading),
        background: t.colour("background")?.unwrap_or(d.background),
        msaa: tab_u32(t, "msaa", d.msaa, |v| v == 1 || v == 4, "1 or 4")?,
        encoding: t.name("encoding")?.unwrap_or(d.encoding),
        tonemap: t.name("tonemap")?.unwrap_or(d.tonemap),
        shadow_volume_method: t
            .name("shadow_volume_method")?
            .unwrap_or(d.shadow_volume_method),
        transparency_order: t
            .name("transparency_order")?
            .unwrap_or(d.transparency_order),
        planar_style: t.name("planar_style")?.unwrap_or(d.planar_style),
    })
}

fn camera(t: &Tab) -> Result<Camera> {
    let position = t
        .required("position", "the camera's position is required")?
        .vec3()?;
    let target_field = t.required("target", "the point the camera looks at is required")?;
    let target = target_field.vec3()?;
    if position == target {
        return Err(
            target_field.err("equals camera.position (the camera needs a direction to look in)")
        );
    }
    let up = t.direction("up")?.unwrap_or(Vec3::Y);
    if (target - position).normalize().cross(up).length() < 1e-6 {
        return Err(t.get("up").map_or_else(
            || target_field.err("straight above or below the camera (give camera.up)"),
            |f| f.err("parallel to the view direction"),
        ));
    }
    let fov_y_deg = tab_f32(
        t,
        "fov_y_deg",
        45.0,
        |v| v > 0.0 && v < 180.0,
        "in (0, 180)",
    )?;
    let near = tab_f32(t, "near", 0.05, |v| v > 0.0, "> 0")?;
    let far = match t.get("far") {
        Some(f) => {
            let v = f.f32()?;
            Some(f.check(v, v > near, format_args!("> near ({near})"))?)
        }
        None => None,
    };
    Ok(Camera {
        position,
        target,
        up,
        fov_y_deg,
        near,
        far,
    })
}

fn light(t: &Tab) -> Result<Light> {
    let kind: LightKindName = t.required("kind", "point, spot or directional")?.name()?;
    // Every key is read and checked whatever the kind (the INTERFACE.md example lists
    // them all on one point light); the kind decides which are used.
    let position = t.vec3("position")?.unwrap_or(Vec3::ZERO);
    let direction = t.direction("direction")?.unwrap_or(Vec3::NEG_Y);
    let cutoff_deg = match t.get("cutoff_deg") {
        Some(f) => {
            let v = f.f32()?;
            Some(f.check(v, v > 0.0 && v < 90.0, "in (0, 90)")?)
        }
        None => None,
    };
    let inner_deg = match t.get("inner_deg") {
        Some(f) => {
            let v = f.f32()?;
            f.check(v, v >= 0.0, ">= 0")?;
            if let Some(c) = cutoff_deg {
                f.check(v, v <= c, format_args!("<= cutoff_deg ({c})"))?;
            }
            Some(v)
        }
        None => None,
    };
    let kind = match kind {
        LightKindName::Point => LightKind::Point { position },
        LightKindName::Spot => {
            let cutoff_deg = match cutoff_deg {
                Some(c) => c,
                None => {
                    return Err(
                        t.missing("cutoff_deg", "a spot light's cone half-angle is required")
                    )
                }
            };
            LightKind::Spot {
                position,
                direction,
                cutoff_deg,
                inner_deg: inner_deg.unwrap_or(cutoff_deg),
            }
        }
        LightKindName::Directional => LightKind::Directional { direction },
    };
    let mut light = Light::new(kind);
    light.intensity = t.colour("intensity")?.unwrap_or(light.intensity);
    if let Some(f) = t.get("attenuation") {
        light.attenuation = attenuation(&f)?;
    }
    if let Some(f) = t.get("range") {
        let v = f.f32()?;
        light.range = Some(f.check(v, v > 0.0, "> 0")?);
    }
    light.shadow = t.name("shadow")?.unwrap_or(light.shadow);
    light.shadow_map_size = tab_u32(
        t,
        "shadow_map_size",
        light.shadow_map_size,
        |v| (16..=8192).contains(&v),
        "in 16..=8192",
    )?;
    light.pcf_kernel = tab_u32(
        t,
        "pcf_kernel",
        light.pcf_kernel,
        |v| v % 2 == 1 && v <= MAX_PCF_KERNEL,
        &format!("an odd number of texels in 1..={MAX_PCF_KERNEL}"),
    )?;
    Ok(light)
}

fn attenuation(f: &Field) -> Result<Attenuation> {
    const FORMS: &[&str] = &["inverse-square", "none", "a table { c1, c2, c3 }"];
    match &f.node.value {
        Value::Str(s) => match s.as_str() {
            "none" => Ok(Attenuation::None),
            "inverse-square" => Ok(Attenuation::InverseSquare),
            other => Err(f.err(unknown_name(other, FORMS))),
        },
        Value::Table(_) => {
            let t = Tab::new(f.cx, f.path.clone(), f.node, f.line, ATTENUATION_KEYS)?;
            let c = |k: &str| t.f32(k).map(|v| v.unwrap_or(0.0));
            let (c1, c2, c3) = (c("c1")?, c("c2")?, c("c3")?);
            // c1 + c2 d + c3 d^2 > 0 for every d >= 0: positive at 0, not falling
            // forever, and a minimum (if any at d > 0) above 0.
            let positive =
                c1 > 0.0 && c3 >= 0.0 && (c2 >= 0.0 || (c3 > 0.0 && c2 * c2 < 4.0 * c1 * c3));
            if !positive {
                return Err(f.err(format!("c1 + c2 d + c3 d^2 must be > 0 for every distance d >= 0 (got c1 = {c1}, c2 = {c2}, c3 = {c3})")));
            }
            Ok(Attenuation::Heuristic { c1, c2, c3 })
        }
        _ => Err(f.err(format!(
            "expected \"inverse-square\", \"none\" or a table {{ c1, c2, c3 }}, found {}",
            f.node.value.kind()
        ))),
    }
}

fn material(t: &Tab, index: usize) -> Result<Material> {
    let d = Material::default();
    let name = match t.get("name") {
        Some(f) => {
            let s = f.str()?;
            if s.is_empty() {
                return Err(f.err("must not be empty"));
            }
            s.to_string()
        }
        None => format!("material[{index}]"),
    };
    let kd = t.colour("kd")?.unwrap_or(d.kd);
    Ok(Material {
        name,
        brdf: t.name("brdf")?.unwrap_or(d.brdf),
        ka: t.colour("ka")?.unwrap_or(kd),
        kd,
        ks: t.colour("ks")?.unwrap_or(d.ks),
        shininess: tab_f32(t, "shininess", d.shininess, |v| v > 0.0, "> 0")?,
        roughness: tab_f32(
            t,
            "roughness",
            d.roughness,
            |v| (0.0..=1.0).contains(&v),
            "in [0, 1]",
        )?,
        f0: t.colour("f0")?.unwrap_or(d.f0),
        transmission: tab_f32(
            t,
            "transmission",
            d.transmission,
            |v| (0.0..=1.0).contains(&v),
            "in [0, 1]",
        )?,
        filter: t.colour("filter")?.unwrap_or(d.filter),
        transparency: t.name("transparency")?.unwrap_or(d.transparency),
        ior: tab_f32(t, "ior", d.ior, |v| v > 0.0, "> 0")?,
        emissive: t.colour("emissive")?.unwrap_or(d.emissive),
        two_sided: t.bool("two_sided")?.unwrap_or(d.two_sided),
        mirror: t.bool("mirror")?.unwrap_or(d.mirror),
        kd_texture: None,
    })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(text: &str) -> Result<Scene> {
        parse(text, Path::new("scene.toml"))
    }

    fn message(text: &str) -> String {
        parse_str(text).unwrap_err().to_string()
    }

    const CAMERA: &str = "[camera]\nposition = [0, 2, 6]\ntarget = [0, 0.5, 0]\n";

    #[test]
    fn a_minimal_scene_takes_the_defaults() {
        let s = parse_str(CAMERA).unwrap();
        assert_eq!(s.render, RenderSettings::default());
        assert_eq!(s.camera.fov_y_deg, 45.0);
        assert!(s.lights.is_empty() && s.objects.is_empty() && s.materials.is_empty());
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

    #[test]
    fn attenuation_positivity() {
        let ok = |c1: f32, c2: f32, c3: f32| {
            let text = format!("{CAMERA}[[light]]\nkind = \"point\"\nattenuation = {{ c1 = {c1:?}, c2 = {c2:?}, c3 = {c3:?} }}\n");
            parse_str(&text).is_ok()
        };
        assert!(ok(1.0, 0.0, 0.0));
        assert!(ok(1.0, -1.0, 1.0)); // minimum 0.75 at d = 0.5
        assert!(!ok(1.0, -2.0, 1.0)); // (1 - d)^2 reaches 0
        assert!(!ok(0.0, 1.0, 0.0));
        assert!(!ok(1.0, -0.1, 0.0));
        assert!(!ok(1.0, 0.0, -0.1));
        assert!(!ok(0.0, 0.0, 0.0));
    }

    #[test]
    fn distance_counts_edits() {
        assert_eq!(distance("widht", "width"), 2);
        assert_eq!(distance("kind", "kind"), 0);
        assert_eq!(distance("", "abc"), 3);
    }
}
