//! A model file a user brings (OBJ, glTF 2.0, PLY), read into one shape whatever its
//! format: parts (a mesh, its material, where its node places it), materials, and the
//! lights and cameras a glTF carries. The format is told from the content, not the
//! extension, and a mesh format senka does not read is named (`model.obj: an FBX file;
//! senka reads OBJ, glTF 2.0 and PLY`).

use super::{obj, Camera, Light, Material};
use crate::geometry::{Aabb, Mesh};
use crate::{Error, Result};
use glam::Mat4;
use std::path::Path;
use std::sync::Arc;

/// A loaded model file.
#[derive(Clone, Debug, Default)]
pub struct Model {
    pub parts: Vec<Part>,
    pub materials: Vec<Material>,
    /// glTF's `KHR_lights_punctual` lights, placed by their nodes (docs/interface.md
    /// section 5, "glTF").
    pub lights: Vec<Light>,
    /// glTF's perspective cameras, placed by their nodes, in node order.
    pub cameras: Vec<ModelCamera>,
}

/// One mesh with one material: an OBJ model's faces of one material, a glTF primitive,
/// a PLY file's faces.
#[derive(Clone, Debug)]
pub struct Part {
    /// The OBJ model's name (`unnamed_object` where it has none), the glTF mesh's name
    /// (`mesh[i]` where it has none), the PLY file's stem.
    pub name: String,
    /// The glTF node that places it (its name, `node[i]` where it has none); empty for OBJ
    /// and PLY. `parts` selects by either name.
    pub node: String,
    pub mesh: Arc<Mesh>,
    /// Index into [`Model::materials`].
    pub material: usize,
    /// See [`obj::is_plane`].
    pub is_plane: bool,
    /// Where the part's node puts it in the model's space (glTF's composed node matrices;
    /// the identity for OBJ and PLY).
    pub transform: Mat4,
    /// The file gave no usable normals for some of its vertices: they were made (crease
    /// normals for OBJ and PLY, flat ones for glTF).
    pub generated_normals: bool,
}

/// A glTF camera: where it is, and the aspect ratio it asks for, if any.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelCamera {
    pub name: String,
    pub camera: Camera,
    pub aspect: Option<f32>,
}

impl Model {
    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.triangle_count()).sum()
    }

    /// The model-space bounds of its parts, each placed by its node.
    pub fn bounds(&self) -> Aabb {
        self.parts.iter().fold(Aabb::EMPTY, |b, p| {
            b.union(p.mesh.bounds().transformed(&p.transform))
        })
    }
}

/// The formats senka reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Obj,
    Gltf,
    Ply,
}

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Obj => "OBJ",
            Format::Gltf => "glTF 2.0",
            Format::Ply => "PLY",
        }
    }
}

/// What the first bytes of a file say it is: a format senka reads, or `Err` with the name
/// of one it does not (FBX, STL, COLLADA, ...). Anything unrecognised is taken for OBJ
/// text, whose loader names the line that is not.
pub fn sniff(head: &[u8]) -> std::result::Result<Format, &'static str> {
    let text = |s: &str| head.starts_with(s.as_bytes());
    let trimmed: &[u8] = {
        let start = head
            .iter()
            .position(|b| !b.is_ascii_whitespace())
            .unwrap_or(head.len());
        &head[start..]
    };
    let lower = String::from_utf8_lossy(&head[..head.len().min(512)]).to_ascii_lowercase();
    if text("glTF") || trimmed.starts_with(b"{") {
        return Ok(Format::Gltf);
    }
    if text("ply\n") || text("ply\r\n") || text("ply ") {
        return Ok(Format::Ply);
    }
    let other = if text("Kaydara FBX Binary") || text("; FBX") {
        "an FBX file"
    } else if text("BLENDER") {
        "a Blender file"
    } else if trimmed.starts_with(b"<") && lower.contains("collada") {
        "a COLLADA file"
    } else if trimmed.starts_with(b"<") {
        "an XML file"
    } else if text("solid ") && lower.contains("facet") {
        "an STL file"
    } else if text("PXR-USDC") || text("#usda") {
        "a USD file"
    } else if head.starts_with(b"\x89PNG") || head.starts_with(&[0xff, 0xd8, 0xff]) {
        "an image"
    } else if head.starts_with(&[0x4d, 0x4d]) && head.len() > 6 && head[6] == 0x02 {
        "a 3DS file"
    } else if text("PK\x03\x04") {
        "a ZIP archive (a USDZ or 3MF?)"
    } else if head.starts_with(&[0x1f, 0x8b]) {
        "a gzip-compressed file"
    } else if text("OFF") && head.get(3).is_some_and(|b| b.is_ascii_whitespace()) {
        "an OFF file"
    } else {
        return Ok(Format::Obj);
    };
    Err(other)
}

/// The first bytes of a regular file within the mesh limit.
fn head_of(path: &Path) -> std::result::Result<Vec<u8>, String> {
    use std::io::Read;
    let (file, _) = crate::files::open(path, &crate::files::MESH)?;
    let mut head = Vec::with_capacity(512);
    file.take(512)
        .read_to_end(&mut head)
        .map_err(|e| crate::files::describe(path, &e))?;
    Ok(head)
}

/// The format of the model file at `path`, from its content; bad input naming the file
/// when it is one senka does not read.
pub fn format_of(path: &Path) -> Result<Format> {
    let head = head_of(path).map_err(|e| Error::input(path, None, format!("cannot read: {e}")))?;
    sniff(&head).map_err(|what| {
        Error::input(
            path,
            None,
            format!("{what}; senka reads OBJ, glTF 2.0 and PLY"),
        )
    })
}

/// Reads the model file at `path`, whatever its format (told by its content).
pub fn load(path: &Path) -> Result<Model> {
    match format_of(path)? {
        Format::Obj => obj::load(path),
        Format::Gltf => super::gltf::load(path),
        Format::Ply => super::ply::load(path),
    }
}

/// Once each: the messages a loader gives about what it approximates or leaves out,
/// logged as warnings naming the file.
#[derive(Default)]
pub(crate) struct Notes {
    said: Vec<String>,
}

impl Notes {
    pub(crate) fn once(&mut self, path: &Path, what: impl Into<String>) {
        let what = what.into();
        if !self.said.contains(&what) {
            log::warn!("{}: {what}", path.display());
            self.said.push(what);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_are_told_from_their_content() {
        assert_eq!(sniff(b"glTF\x02\0\0\0"), Ok(Format::Gltf));
        assert_eq!(sniff(b"  \n{\"asset\": {}}"), Ok(Format::Gltf));
        assert_eq!(sniff(b"ply\nformat ascii 1.0\n"), Ok(Format::Ply));
        assert_eq!(sniff(b"# OBJ\nv 0 0 0\n"), Ok(Format::Obj));
        assert_eq!(sniff(b"v 0 0 0\n"), Ok(Format::Obj));
        assert_eq!(sniff(b"Kaydara FBX Binary  \0"), Err("an FBX file"));
        assert_eq!(sniff(b"; FBX 7.4.0 project file"), Err("an FBX file"));
        assert_eq!(
            sniff(b"solid cube\n  facet normal 0 0 1\n"),
            Err("an STL file")
        );
        assert_eq!(
            sniff(b"<?xml version=\"1.0\"?>\n<COLLADA xmlns="),
            Err("a COLLADA file")
        );
        assert_eq!(sniff(b"\x89PNG\r\n\x1a\n"), Err("an image"));
    }
}
