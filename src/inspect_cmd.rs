//! `senka inspect FILE` (docs/interface.md section 1, "senka inspect"): what a model file
//! holds, for placing it in a scene: its format, triangles, parts (OBJ models, glTF meshes
//! and nodes, a PLY's one), materials and textures, lights and cameras, its bounds (as its
//! nodes place it), whether each part is closed and which way it is wound, and which parts
//! had no normals.

use crate::stdout::outln;
use anyhow::Result;
use senka::geometry::{is_closed, signed_volume};
use senka::scene::model::{self, Model};
use std::path::PathBuf;

#[derive(clap::Args)]
pub(crate) struct InspectArgs {
    /// The model file: OBJ, glTF 2.0 (.gltf, .glb) or PLY, told by its content.
    file: PathBuf,
}

pub(crate) fn run(args: &InspectArgs) -> Result<()> {
    let format = model::format_of(&args.file)?;
    let m = model::load(&args.file)?;
    outln!("{}: {}", args.file.display(), format.name())?;
    report(&m)
}

fn v3(v: glam::Vec3) -> String {
    format!("[{:.4}, {:.4}, {:.4}]", v.x, v.y, v.z)
}

fn report(m: &Model) -> Result<()> {
    let vertices: usize = m.parts.iter().map(|p| p.mesh.positions.len()).sum();
    outln!("triangles: {} ({vertices} vertices)", m.triangle_count())?;
    let b = m.bounds();
    if !b.is_empty() {
        outln!(
            "bounds: min {} max {} size {} centre {}",
            v3(b.min),
            v3(b.max),
            v3(b.max - b.min),
            v3(b.center())
        )?;
    }
    outln!("parts: {}", m.parts.len())?;
    for (i, p) in m.parts.iter().enumerate() {
        let closed = is_closed(&p.mesh);
        let volume = signed_volume(&p.mesh);
        let winding = match (closed, volume < 0.0) {
            (false, _) => "open".to_string(),
            (true, false) => format!("closed, signed volume {volume:.4e} (wound outward)"),
            (true, true) => format!(
                "closed, signed volume {volume:.4e} (wound inward: use flip_winding = true)"
            ),
        };
        let node = match p.node.is_empty() {
            true => String::new(),
            false => format!(" node \"{}\"", p.node),
        };
        let normals = match p.generated_normals {
            true => "normals missing (generated)",
            false => "normals from the file",
        };
        outln!(
            "  [{i}] \"{}\"{node}: {} triangles, {} polygons, material {} \"{}\", {winding}, {normals}{}",
            p.name,
            p.mesh.triangle_count(),
            p.mesh.polygon_count(),
            p.material,
            m.materials[p.material].name,
            if p.mesh.uvs.is_empty() { "" } else { ", texture coordinates" },
        )?;
    }
    outln!("materials: {}", m.materials.len())?;
    for (i, mat) in m.materials.iter().enumerate() {
        let texture = match &mat.kd_texture {
            Some(t) => format!(
                ", kd texture {} ({}x{})",
                t.path.display(),
                t.width(),
                t.height()
            ),
            None => String::new(),
        };
        outln!(
            "  [{i}] \"{}\": {}, kd {}{}{}{texture}",
            mat.name,
            mat.brdf,
            v3(mat.kd),
            if mat.transmission > 0.0 {
                format!(", transmission {}", mat.transmission)
            } else {
                String::new()
            },
            if mat.emissive.max_element() > 0.0 {
                format!(", emissive {}", v3(mat.emissive))
            } else {
                String::new()
            },
        )?;
    }
    outln!("lights: {}", m.lights.len())?;
    for (i, l) in m.lights.iter().enumerate() {
        let at = l
            .position()
            .map_or_else(String::new, |p| format!(" at {}", v3(p)));
        outln!(
            "  [{i}] {}{at}, intensity {}",
            l.kind.name(),
            v3(l.intensity)
        )?;
    }
    outln!("cameras: {}", m.cameras.len())?;
    for (i, c) in m.cameras.iter().enumerate() {
        outln!(
            "  [{i}] \"{}\" at {} looking at {}, fov_y_deg {:.2}",
            c.name,
            v3(c.camera.position),
            v3(c.camera.target),
            c.camera.fov_y_deg
        )?;
    }
    Ok(())
}
