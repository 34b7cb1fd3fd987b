//! `[[material]]`: the lecture's material parameters with the docs/interface.md defaults,
//! unique names, the `default` material of objects that name none, and the lookup of
//! the material an object names.

use super::field::{tab_f32, Field};
use super::table::Tab;
use crate::scene::{Material, Scene, Texture};
use crate::Result;
use glam::Vec3;
use std::collections::HashMap;
use std::sync::Arc;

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
    "kd_texture",
];

/// The `[[material]]` tables; names are unique (an unnamed one is `material[i]`).
/// `warnings` gets one line per coefficient the lecture would not allow (see
/// [`coefficient`]).
pub(super) fn materials(root: &Tab, warnings: &mut Vec<String>) -> Result<Vec<Material>> {
    let mut materials: Vec<Material> = Vec::new();
    let mut material_lines: HashMap<String, usize> = HashMap::new();
    for (i, t) in root
        .array_of_tables("material", MATERIAL_KEYS)?
        .iter()
        .enumerate()
    {
        let m = material(t, i, warnings)?;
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
    Ok(materials)
}

/// A reflection coefficient (`ka`, `kd`, `ks`): the lecture defines k_a, k_d and k_s in
/// [0, 1]. Outside it the value is loaded as given (a user may overdrive a colour on
/// purpose) with a warning naming the file, line and key, e.g.
/// `scene.toml:7: material[0].kd: outside [0, 1] (got [1.2, 0.5, 0.5]): the lecture defines
/// k_d in [0, 1]; loaded as given`.
fn coefficient(t: &Tab, key: &str, warnings: &mut Vec<String>) -> Result<Option<Vec3>> {
    let Some(f) = t.get(key) else {
        return Ok(None);
    };
    let v = f.colour()?;
    if v.min_element() < 0.0 || v.max_element() > 1.0 {
        let symbol = format!("k_{}", &key[1..]);
        warnings.push(
            f.err(format!(
                "outside [0, 1] (got {v}): the lecture defines {symbol} in [0, 1]; loaded as given"
            ))
            .to_string(),
        );
    }
    Ok(Some(v))
}

fn material(t: &Tab, index: usize, warnings: &mut Vec<String>) -> Result<Material> {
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
    let ka = coefficient(t, "ka", warnings)?;
    let kd = coefficient(t, "kd", warnings)?.unwrap_or(d.kd);
    let ks = coefficient(t, "ks", warnings)?.unwrap_or(d.ks);
    Ok(Material {
        name,
        brdf: t.name("brdf")?.unwrap_or(d.brdf),
        ka: ka.unwrap_or(kd),
        kd,
        ks,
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
        kd_texture: texture(t)?,
        // glTF's alpha modes come from glTF files alone.
        ..d
    })
}

/// `kd_texture = "file.png"`, relative to the scene file. Unlike an MTL's `map_Kd` (a
/// warning: the model is someone else's), a texture the scene itself names must load.
fn texture(t: &Tab) -> Result<Option<Arc<Texture>>> {
    let Some(f) = t.get("kd_texture") else {
        return Ok(None);
    };
    let path = t.cx.dir.join(f.str()?);
    match Texture::load_shared(&path) {
        Ok(texture) => Ok(Some(texture)),
        Err(why) => Err(f.err(format!("\"{}\" {why}", path.display()))),
    }
}

/// The material of objects that name none: the scene's `default` if it defines one,
/// else the docs/interface.md defaults (added once).
pub(super) fn default_material(scene: &mut Scene, declared: usize) -> usize {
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

/// The index of the material an object's `material = "name"` names among the
/// `declared` `[[material]]`s (OBJ materials cannot be named).
pub(super) fn named(declared: &[Material], f: &Field) -> Result<usize> {
    let want = f.str()?;
    match declared.iter().position(|m| m.name == want) {
        Some(i) => Ok(i),
        None => {
            let defined: Vec<&str> = declared.iter().map(|m| m.name.as_str()).collect();
            let hint = if defined.is_empty() {
                "no [[material]] is defined".to_string()
            } else {
                format!("defined: {}", defined.join(", "))
            };
            Err(f.err(format!(
                "unknown material \"{}\" ({hint})",
                want.escape_debug()
            )))
        }
    }
}
