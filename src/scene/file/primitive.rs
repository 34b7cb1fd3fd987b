//! `primitive = "plane" | "cube" | "sphere" | "torus"`: the shape parameters with their
//! defaults and ranges, and one mesh per distinct set of parameters.

use super::field::{tab_f32, tab_u32};
use super::table::Tab;
use super::Loader;
use crate::config::{MAX_PLANE_SIZE, MAX_PRIMITIVE_SEGMENTS, MAX_PRIMITIVE_TRIANGLES};
use crate::geometry::{primitives, Mesh};
use crate::scene::names::PrimitiveName;
use crate::Result;
use glam::Vec2;
use std::sync::Arc;

/// The parameters of the primitives, with their defaults.
pub(super) struct Shape {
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
    pub(super) fn read(t: &Tab) -> Result<Shape> {
        let count = |key: &str, default: u32, min: u32| {
            tab_u32(
                t,
                key,
                default,
                |v| (min..=MAX_PRIMITIVE_SEGMENTS).contains(&v),
                &format!("in {min}..={MAX_PRIMITIVE_SEGMENTS}"),
            )
        };
        let size = match t.get("size") {
            Some(f) => {
                let s = Vec2::from_array(f.floats::<2>()?);
                if s.min_element() <= 0.0 || s.max_element() > MAX_PLANE_SIZE {
                    return Err(f.err(format!(
                        "must be two sizes in (0, {MAX_PLANE_SIZE}] (got [{}, {}]; larger planes \
                         lose the depth precision shadows need)",
                        s.x, s.y
                    )));
                }
                s
            }
            None => Vec2::ONE,
        };
        let (segments, rings) = (count("segments", 64, 3)?, count("rings", 32, 2)?);
        // The triangles of the shape the table asks for (`config::MAX_PRIMITIVE_TRIANGLES`):
        // a sphere's rings - 1 bands of 2 triangles a segment, a torus's rings.
        let kind = t
            .get("primitive")
            .map(|f| f.name::<PrimitiveName>())
            .transpose()?;
        let bands = match kind {
            Some(PrimitiveName::Sphere) => rings as u64 - 1,
            Some(PrimitiveName::Torus) => rings as u64,
            _ => 0,
        };
        let triangles = 2 * segments as u64 * bands;
        if triangles > MAX_PRIMITIVE_TRIANGLES as u64 {
            let f = t
                .get("segments")
                .or_else(|| t.get("rings"))
                .expect("one of them is past its default");
            return Err(f.err(format!(
                "{segments} segments x {rings} rings make {triangles} triangles; a primitive may \
                 have at most {MAX_PRIMITIVE_TRIANGLES} (a 2048 x 1024 sphere; config.rs \
                 MAX_PRIMITIVE_TRIANGLES: memory grows by about 170 bytes a triangle)"
            )));
        }
        Ok(Shape {
            size,
            segments,
            rings,
            major_radius: tab_f32(t, "major_radius", 1.0, |v| v > 0.0, "> 0")?,
            minor_radius: tab_f32(t, "minor_radius", 0.25, |v| v > 0.0, "> 0")?,
        })
    }
}

impl Loader<'_> {
    /// The primitive's mesh (shared between objects with the same parameters) and
    /// whether it is a plane.
    pub(super) fn primitive(
        &mut self,
        kind: PrimitiveName,
        shape: &Shape,
    ) -> Result<(Arc<Mesh>, bool)> {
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
