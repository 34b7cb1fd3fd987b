//! Shadow-volume geometry (D3) built on the CPU from mesh adjacency, drawn by the
//! renderer with depth-fail two-sided stencil: back faces INCREMENT_AND_WRAP and front
//! faces DECREMENT_AND_WRAP on depth fail, shadow where the count is not 0.
//!
//! # Buffers
//! [`VolumeMesh::vertices`] is a static vertex buffer per mesh: the `n` welded positions
//! in object space with w = 1, then the same `n` positions with w = 0. The vertex shader
//! replaces a w = 0 vertex by the homogeneous direction away from the light:
//! `(p - light_pos, 0)` for point and spot lights, `(light_travel_direction, 0)` for
//! directional ones, or, where the frame bounds the volumes, by the point where that
//! direction meets the light's far plane (`extrusion.rs`, [`VolumeMesh::extract_as`]). Per light and frame [`VolumeMesh::extract`] writes only a u32
//! triangle list into a caller-owned `Vec<u32>`, which is cleared and reused (no
//! allocation once it has grown to the largest volume). Index `i < n` is welded vertex
//! `i` on the mesh, index `n + i` the same vertex at infinity.
//!
//! Every emitted triangle is wound counter-clockwise seen from outside its volume, so
//! camera-facing volume faces are front faces, and the depth-fail count at a point is
//! the winding number of the volume surface around it.
//!
//! # One formula for both rules
//! Every caster triangle `t` that takes part is used *oriented toward the light*
//! (`t' = t` when it faces the light, `t'` = `t` with two corners swapped when it faces
//! away) and contributes the closed, outward-wound boundary of its prism, the region
//! swept by `t'` from the mesh to infinity away from the light:
//!
//! - near cap: `t'` itself, at w = 1 (its outside is toward the light);
//! - far cap: `t'` reversed, at w = 0;
//! - for every edge `u -> v` of `t'` a wall quad `(v, u, u∞)`, `(v, u∞, v∞)`.
//!
//! Walls of neighbouring prisms cancel, so per undirected edge `[v0, v1]` only the net
//! number `m` of participating `t'` running `v0 -> v1` minus those running `v1 -> v0`
//! is drawn: `|m|` wall quads, wound by the sign of `m`. With `f(t)` = +1 (takes part,
//! `t' = t`), -1 (takes part reversed) or 0 (does not take part), and `s(t)` = ±1 the
//! direction of `t` along `[v0, v1]`, `m = sum s(t) * f(t)` over the edge's triangles.
//! The drawn surface is the boundary of the sum of the prisms, closed and outward for
//! *any* choice of participating triangles; the two rules only choose `f`:
//!
//! - **Closed rule** (components that are closed oriented surfaces: no boundary edge,
//!   and every edge *balanced*, run by as many triangles one way as the other; the
//!   manifold case, exactly two opposite triangles per edge, is the classic silhouette
//!   volume as in Doom 3 BFG): only the triangles facing *away* from the light take part
//!   (`f = -1`), so `m` is minus the signed sum over the edge's away-facing uses: ±1 on
//!   manifold silhouette edges (one away-facing, one not), 0 where all the triangles of
//!   an edge face the same way; both caps come from the away-facing triangles; the
//!   count is the number of away-facing triangles between the point and the light (1
//!   behind a convex occluder or a two-sided sheet).
//! - **General rule** (components with a boundary edge or an unbalanced edge: an
//!   orientation flip, or a non-manifold edge run more often one way): every triangle
//!   takes part, oriented toward the light (`f = sign`), walls `|m|` times, caps from
//!   every triangle. The count is the number of surfaces between the point and the
//!   light (2 behind a closed part, 1 behind a single sheet), and a boundary edge gets
//!   its wall, so holes do not leak light.
//!
//! The rule is picked per connected component (triangles joined by shared welded
//! edges), so a mesh that combines a closed solid and an open sheet uses the cheap rule
//! for the solid; [`VolumeMesh::rule`] reports `Closed`, `General` or `Mixed`. The
//! counts of both rules are never negative, so they cannot cancel each other.
//!
//! # Why away-facing triangles suffice on a closed component
//! For any choice of `f` the count at a point `P` is the number of participating
//! triangles that the segment from `P` to the light crosses (a prism holds exactly the
//! points whose shadow ray crosses its triangle). Under the closed rule that is the
//! number of *away-facing* triangles crossed, so the rule is right wherever "an
//! away-facing triangle is crossed" and "a triangle is crossed" agree. On a component
//! whose every edge is balanced the triangles form a 2-cycle (the directed uses of each
//! edge cancel), so its winding number `w(x)` is well defined: 0 far away, +1 across a
//! triangle from its front (the side its winding's normal points to) to its back,
//! summed over coincident triangles. Along the segment from the light `L` to `P` a
//! light-facing triangle is crossed front to back (+1) and an away-facing one back to
//! front (-1); which side of a triangle's plane the light is on does not depend on
//! where the plane is crossed, so facing judged at the centroid holds for every
//! crossing. Hence `w(P) - w(L)` = (light-facing crossed) - (away-facing crossed). For
//! a light and a point outside the solid (`w = 0`, the assumption the classic rule has
//! always made: the light and the camera-visible points are outside) the two numbers
//! are equal, so the count is half the triangles crossed, and not 0 exactly when the
//! segment is blocked. Nothing here needs two triangles per edge, only the balance of
//! every edge, which is why balanced non-manifold components (the Stanford dragons:
//! edges with 4-8 triangles, duplicate pairs of opposite windings) use this rule.
//! Inside the solid (`w(P) != w(L)`) the count can be 0 behind surfaces, as for any
//! closed mesh with this rule; the general rule's components are unaffected (their
//! counts add, and are never negative).
//!
//! Two cases deserve a word:
//! - A duplicate pair of opposite windings (a two-sided sheet, or a zero-thickness fin
//!   on a solid) is balanced, and exactly one of the two faces away from a light that
//!   is not in their plane, so behind the pair the count is 1 (the general rule
//!   counts 2). The planes are computed so that the two are bitwise opposite (corners
//!   rotated to start at the smallest welded index, the centroid summed in index
//!   order), so rounding can never make both or neither of them face away. Seen from
//!   the light's side, the away-facing twin's near cap lies exactly on the lit,
//!   visible twin; the cap depth bias of `volume.vert` makes that tie a depth fail,
//!   as for every cap of the general rule, so the lit side stays lit.
//! - Exactly edge-on triangles (the plane holds the point light, or is parallel to the
//!   directional light) are crossed by no shadow ray except in their own plane, so
//!   leaving them out (`f = 0`, as if lit-side) changes no count; the walls of their
//!   edges come from the other triangles' `m`, and the surface stays closed.
//!
//! A triangle faces the light when `dot(n, light_pos - p) > 0` (directional:
//! `dot(n, -travel_direction) > 0`), `n` its face normal by winding, `p` its centroid.
//! Exactly edge-on triangles (the dot is 0), zero-area triangles and triangles collapsed
//! by welding take part in neither rule (for the closed rule "not away-facing" is all
//! that matters, so an edge-on triangle simply counts as lit-side). Each triangle is
//! classified once per light and every edge reads that one classification, so rounding
//! near edge-on triangles can never open a volume.
//!
//! # Directional lights
//! All w = 0 vertices of a directional light become the same point at infinity, so far
//! caps collapse to that point and the second triangle of every wall quad is empty:
//! for directional lights `extract` emits no far caps and one triangle `(v, u, u∞)` per
//! wall. This relies on the vertex shader mapping every w = 0 vertex to exactly
//! `(light_travel_direction, 0)`. Extruded to a finite plane instead (`extrusion.rs`,
//! `extract_as` with `bounded`), the far vertices are apart again and a directional
//! volume has whole quads and far caps like a point light's.

use super::adjacency::{Adjacency, EdgeKind, EdgeStats};
use super::{Aabb, Mesh};
use glam::Vec3;
use std::sync::{Mutex, TryLockError};

mod emit;
mod extrusion;
mod zpass;
use emit::FarCaps;
pub use extrusion::{extrude, far_plane, volume_misses_views, Extrusion};
pub use zpass::camera_may_be_in_volume;

#[cfg(test)]
mod tests;

/// A light as the volume extraction sees it, in the mesh's object space (or world
/// space for [`camera_may_be_in_volume`]). Spot lights are point lights here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VolumeLight {
    /// Light position.
    Point(Vec3),
    /// Direction the light travels in (from the light toward the scene); need not be unit.
    Directional(Vec3),
}

/// Which construction a mesh's volumes use (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VolumeRule {
    /// Every component is closed: silhouette walls, caps from away-facing triangles.
    Closed,
    /// No component is closed: every triangle's prism, walls |m| times.
    General,
    /// Some components are closed, some are not; each uses its own rule.
    Mixed,
}

impl std::fmt::Display for VolumeRule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            VolumeRule::Closed => "closed",
            VolumeRule::General => "general",
            VolumeRule::Mixed => "mixed",
        })
    }
}

/// What one [`VolumeMesh::extract`] call produced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExtractStats {
    /// Edges that got at least one wall (`m != 0`).
    pub silhouette_edges: usize,
    /// Wall quads (sum of `|m|`); each is 2 triangles, 1 for a directional light.
    pub wall_quads: usize,
    /// Near plus far cap triangles.
    pub cap_triangles: usize,
    /// Triangles in the index list (`indices.len() / 3`).
    pub volume_triangles: usize,
}

/// The per-mesh data of shadow-volume extraction: the static vertex buffer and the
/// edge map flattened for the per-light loop.
///
/// Per light, [`extract`](Self::extract) needs one classification per triangle (an
/// `i8`). That scratch buffer lives inside, behind a `Mutex`, so `extract` takes
/// `&self` and a `VolumeMesh` is `Send + Sync`. Calls for different lights on one mesh
/// from several threads at once do not wait for each other: a call that finds the
/// scratch buffer in use allocates its own for that call.
#[derive(Debug)]
pub struct VolumeMesh {
    vertices: Vec<[f32; 4]>,
    welded: u32,
    /// Welded corners per triangle.
    tris: Vec<[u32; 3]>,
    /// Triangle planes `dot(n, x) + w` in struct-of-arrays form, `n` unit, all zero for
    /// triangles that never take part (degenerate, zero area).
    plane_x: Vec<f32>,
    plane_y: Vec<f32>,
    plane_z: Vec<f32>,
    plane_w: Vec<f32>,
    /// 1 for triangles of components that use the general rule, 0 for closed ones
    /// (closed: every edge of the component balanced, see the module documentation).
    general: Vec<i8>,
    /// Manifold edges: the two triangles, and the corners in the direction the first
    /// triangle runs them (the second runs them backwards).
    pair_tris: Vec<[u32; 2]>,
    pair_verts: Vec<[u32; 2]>,
    /// All other edges (boundary, inconsistent, non-manifold, balanced or not): corners
    /// `v0 < v1`, and
    /// uses `other_uses[other_start[e]..other_start[e + 1]]` as `triangle << 1 | (sign < 0)`.
    other_verts: Vec<[u32; 2]>,
    other_start: Vec<u32>,
    other_uses: Vec<u32>,
    stats: EdgeStats,
    rule: VolumeRule,
    casters: usize,
    bounds: Aabb,
    /// The welded vertex nearest the bounds' centre: its far vertex is the apex of the
    /// bounded far caps' fan (`Extrusion`).
    apex: u32,
    scratch: Mutex<Vec<i8>>,
}

/// The plane `(n, w)` of a triangle (`dot(n, x) + w = 0`, `n` unit by winding, through
/// the centroid), computed so that the same corners in the opposite winding give
/// bitwise `(-n, -w)`: the corners are rotated to start at the smallest index (the
/// opposite winding is then `(a, c, b)` for `(a, b, c)`, and the cross product of the
/// swapped edges is the exact negation), and the centroid is summed in index order.
/// Every later step (normalising, the dot products of `classify`) is odd in `n` and
/// `w` under round-to-nearest, so a duplicate pair of opposite windings always gets
/// opposite signs, or 0 for both.
fn plane(tri: [u32; 3], pos: &[Vec3]) -> (Vec3, f32) {
    let r = (0..3).min_by_key(|&k| tri[k]).unwrap_or(0);
    let [a, b, c] = [0, 1, 2].map(|k| pos[tri[(r + k) % 3] as usize]);
    let normal = (b - a).cross(c - a).normalize_or_zero();
    let mut sorted = tri;
    sorted.sort_unstable();
    let [p, q, s] = sorted.map(|i| pos[i as usize]);
    (normal, -normal.dot((p + q + s) / 3.0))
}

impl VolumeMesh {
    /// Welds `mesh`, builds its adjacency, picks the rule per component and keeps the
    /// vertex buffer. Cost is O(T log T) once per mesh; nothing is hashed per frame.
    pub fn new(mesh: &Mesh) -> VolumeMesh {
        VolumeMesh::from_adjacency(&Adjacency::new(mesh))
    }

    pub fn from_adjacency(adj: &Adjacency) -> VolumeMesh {
        let pos = adj.positions();
        let n = pos.len();
        let mut vertices = Vec::with_capacity(2 * n);
        vertices.extend(pos.iter().map(|p| [p.x, p.y, p.z, 1.0]));
        vertices.extend(pos.iter().map(|p| [p.x, p.y, p.z, 0.0]));

        let t_count = adj.triangles().len();
        let closed = adj.closed_components();
        let mut tris = Vec::with_capacity(t_count);
        let (mut px, mut py, mut pz, mut pw) = (
            Vec::with_capacity(t_count),
            Vec::with_capacity(t_count),
            Vec::with_capacity(t_count),
            Vec::with_capacity(t_count),
        );
        let mut general = Vec::with_capacity(t_count);
        let mut casters = 0;
        let (mut closed_tris, mut general_tris) = (0usize, 0usize);
        for (t, &tri) in adj.triangles().iter().enumerate() {
            let takes_part = !adj.is_degenerate(t) && !adj.is_zero_area(t);
            let (mut normal, mut w) = (Vec3::ZERO, 0.0);
            if takes_part {
                (normal, w) = plane(tri, pos);
                if normal != Vec3::ZERO {
                    casters += 1;
                    if closed[t] {
                        closed_tris += 1;
                    } else {
                        general_tris += 1;
                    }
                }
            }
            tris.push(if adj.is_degenerate(t) { [0; 3] } else { tri });
            px.push(normal.x);
            py.push(normal.y);
            pz.push(normal.z);
            pw.push(w);
            general.push((!closed[t]) as i8);
        }
        let rule = match (closed_tris, general_tris) {
            (_, 0) => VolumeRule::Closed,
            (0, _) => VolumeRule::General,
            _ => VolumeRule::Mixed,
        };

        let mut pair_tris = Vec::new();
        let mut pair_verts = Vec::new();
        let mut other_verts = Vec::new();
        let mut other_start = vec![0u32];
        let mut other_uses = Vec::new();
        for e in 0..adj.edge_count() {
            let uses = adj.edge_uses(e);
            let [v0, v1] = adj.edge(e);
            if adj.edge_kind(e) == EdgeKind::Manifold {
                let (first, second) = if uses[0].sign > 0 {
                    (uses[0], uses[1])
                } else {
                    (uses[1], uses[0])
                };
                pair_tris.push([first.triangle, second.triangle]);
                pair_verts.push([v0, v1]);
            } else {
                other_verts.push([v0, v1]);
                other_uses.extend(uses.iter().map(|u| (u.triangle << 1) | (u.sign < 0) as u32));
                other_start.push(other_uses.len() as u32);
            }
        }
        VolumeMesh {
            vertices,
            welded: n as u32,
            tris,
            plane_x: px,
            plane_y: py,
            plane_z: pz,
            plane_w: pw,
            general,
            pair_tris,
            pair_verts,
            other_verts,
            other_start,
            other_uses,
            stats: adj.stats(),
            rule,
            casters,
            bounds: Aabb::from_points(pos.iter().copied()),
            apex: {
                let centre = Aabb::from_points(pos.iter().copied()).center();
                (0..n)
                    .min_by(|&a, &b| {
                        let d = |i: usize| pos[i].distance_squared(centre);
                        d(a).total_cmp(&d(b))
                    })
                    .unwrap_or(0) as u32
            },
            scratch: Mutex::new(Vec::new()),
        }
    }

    /// The static vertex buffer: welded positions with w = 1, then with w = 0.
    pub fn vertices(&self) -> &[[f32; 4]] {
        &self.vertices
    }

    /// Number of welded positions: index `i` and `i + welded_vertex_count()` are the
    /// same point on the mesh and at infinity.
    pub fn welded_vertex_count(&self) -> u32 {
        self.welded
    }

    pub fn edge_stats(&self) -> EdgeStats {
        self.stats
    }

    pub fn rule(&self) -> VolumeRule {
        self.rule
    }

    /// Bounds of the welded positions in object space.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Triangles that can cast (not degenerate, not zero area).
    pub fn caster_triangles(&self) -> usize {
        self.casters
    }

    /// The naive volume size, every caster triangle extruded as its own closed prism
    /// (3 wall quads + 2 caps = 8 triangles): the yardstick for the extracted size.
    pub fn baseline_triangles(&self) -> usize {
        8 * self.casters
    }

    /// An upper bound of `indices.len()` for any light (for sizing a GPU buffer once).
    pub fn max_indices(&self) -> usize {
        // Caps: at most 2 triangles per triangle. Walls: |m| <= 2 on a manifold edge
        // (both triangles oriented the same way along it), <= 1 per use elsewhere.
        // A quad and its far caps' fan triangle: 9 indices.
        let quads = 2 * self.pair_tris.len() + self.other_uses.len();
        6 * self.tris.len() + 9 * quads
    }

    /// Writes the volume for `light` (object space) into `out` as a triangle list
    /// (`out` is cleared first; its capacity is reused), extruded to infinity.
    pub fn extract(&self, light: VolumeLight, out: &mut Vec<u32>) -> ExtractStats {
        self.extract_as(light, Extrusion::INFINITE, out)
    }

    /// [`Self::extract`] for the extrusion `how` (`extrusion.rs`).
    pub fn extract_as(
        &self,
        light: VolumeLight,
        how: Extrusion,
        out: &mut Vec<u32>,
    ) -> ExtractStats {
        let mut own;
        let mut guard = match self.scratch.try_lock() {
            Ok(g) => Some(g),
            Err(TryLockError::Poisoned(p)) => Some(p.into_inner()),
            Err(TryLockError::WouldBlock) => None,
        };
        let facing: &mut Vec<i8> = match guard.as_deref_mut() {
            Some(v) => v,
            None => {
                own = Vec::new();
                &mut own
            }
        };
        self.classify(light, facing);
        // A bounded directional volume's far vertices differ (they no longer meet in one
        // point at infinity), so it needs whole wall quads and far caps like a point light's.
        let quads = how.bounded || matches!(light, VolumeLight::Point(_));
        let far = match (quads && how.far_caps, how.bounded) {
            (false, _) => FarCaps::None,
            (true, false) => FarCaps::Triangles,
            (true, true) => FarCaps::Fan,
        };
        self.emit(facing, quads, far, out)
    }

    /// `facing[t]` = f(t) of the module documentation: +1 facing the light and taking
    /// part as is, -1 taking part reversed, 0 not taking part.
    fn classify(&self, light: VolumeLight, facing: &mut Vec<i8>) {
        let t_count = self.tris.len();
        facing.clear();
        facing.resize(t_count, 0);
        let (nx, ny, nz, nw, g) = (
            &self.plane_x[..],
            &self.plane_y[..],
            &self.plane_z[..],
            &self.plane_w[..],
            &self.general[..],
        );
        let f = &mut facing[..t_count];
        let (nx, ny, nz, nw, g) = (
            &nx[..t_count],
            &ny[..t_count],
            &nz[..t_count],
            &nw[..t_count],
            &g[..t_count],
        );
        // Closed-rule triangles: -1 when away-facing, else 0. General: the sign.
        let sign = |d: f32, general: i8| ((d > 0.0) as i8 & general) - (d < 0.0) as i8;
        match light {
            VolumeLight::Point(l) => {
                for t in 0..t_count {
                    let d = nx[t] * l.x + ny[t] * l.y + nz[t] * l.z + nw[t];
                    f[t] = sign(d, g[t]);
                }
            }
            VolumeLight::Directional(dir) => {
                let l = -dir;
                for t in 0..t_count {
                    let d = nx[t] * l.x + ny[t] * l.y + nz[t] * l.z;
                    f[t] = sign(d, g[t]);
                }
            }
        }
    }
}
