//! Every tunable number of senka, with the reason it has the value it has.
//!
//! This file is plain Rust with no dependencies: `build.rs` includes it with `#[path]`
//! and hands [`glsl_macros`] to shaderc, so GLSL and Rust read the same constants and
//! cannot drift apart. The GPU interface (the codes of enums the shaders see) is in
//! `codes.rs`; facts of the Vulkan specification are in `spec.rs`.

/// Lights one frame can hold. They live in a uniform buffer that the lighting shader loops
/// over (no light count recompiles a shader); 128 x 96 bytes stays within the 16 KiB that
/// every Vulkan device (and wgpu's downlevel limits) offers for a uniform binding. A uniform
/// buffer, not a storage buffer: llvmpipe reads it per light as one scalar load, not a
/// gather per pixel.
pub const MAX_LIGHTS: u32 = 128;

/// Everitt-Kilgard epsilon of the infinite far-plane camera projection:
/// z_clip = (1 - eps) * (-z_view) - near, so a vertex at infinity (w = 0) lands at
/// depth 1 - eps, strictly in front of the cleared depth 1.0 (16 ULPs of a 24-bit or
/// float depth near 1), and far caps of shadow volumes are never clipped.
pub const INFINITE_PROJECTION_EPSILON: f32 = 1.0 / (1u32 << 20) as f32;

/// Bias added to the clip-space z of the w = 1 vertices of shadow volumes (near caps and
/// the near edges of walls), times the vertex's largest clip coordinate (`volume.vert`).
/// Near caps coincide with caster surfaces; pushing them slightly away from the camera
/// makes every tie count as depth fail (D3), which is what keeps lit surfaces lit. For a
/// vertex in view (|x|, |y|, |z| <= w) that is 8 ULPs of depth near 1: larger than the
/// rounding difference of a re-wound triangle, far smaller than any real gap. Scaled by the
/// clip coordinates rather than by w alone because the rasterizer's clipping rounds each
/// new corner by about 2^-24 of the clip coordinates it is interpolated from: a triangle
/// whose corners lie far outside the view (a 200 x 200 ground plane seen from 3 units up)
/// gets depths off by hundreds of ULPs, which a bias in depth alone did not cover (issue
/// 29: the plane was black under its own volume). The bias interpolates like the corners,
/// so every clipped corner gets at least 8 times its rounding.
pub const VOLUME_CAP_DEPTH_BIAS: f32 = 8.0 / (1u32 << 24) as f32;

/// D3 bounded extrusion (`geometry/volume/extrusion.rs`): the far plane lies this far
/// (relative to the receivers' bounding-box diagonal) beyond the farthest receiver, so no
/// rounding of the shader's world positions or of depth can put a far cap in front of a
/// receiver: at 1% of a 17-unit scene that is 0.17 units, hundreds of depth steps even 50
/// units from a 0.05 near plane, and the walls grow only 1% longer.
pub const VOLUME_FAR_PLANE_MARGIN: f32 = 0.01;
/// D3 bounded extrusion: a light whose shortest bounded extrusion is longer than this many
/// receiver diagonals keeps the infinite one. Such walls (rays nearly parallel to every
/// candidate plane) cover as much of the screen as infinite ones, and far vertices 2^8
/// diagonals out keep under 2^-15 of a diagonal of f32 precision, short of what the
/// margin above allows for.
pub const VOLUME_MAX_BOUNDED_EXTRUSION: f32 = 256.0;

/// Stencil bits are shared: the low bits hold shadow-volume counts (INCREMENT/
/// DECREMENT_AND_WRAP only wrap correctly in the low bits), the high bits are owned
/// by planar receivers and mirrors.
pub const STENCIL_VOLUME_COUNT_MASK: u32 = 0x3f;
/// Stencil bit marking receivers of planar projective shadows (D1).
pub const STENCIL_PLANAR_RECEIVER_BIT: u32 = 0x40;
/// D1: a planar light no higher above a receiver's plane than this (world units, or for a
/// directional light the cosine of its elevation) casts no shadow on it: `M` is singular
/// when the light is in the plane, and nearly so just off it (the reference's shadow rays
/// then graze the plane too).
pub const PLANAR_MIN_LIGHT_HEIGHT: f32 = 1e-4;
/// D1 with `planar_clip = false`: nothing marks the receiver's pixels, so the flattened
/// casters are depth-tested (LESS) against the scene like any object, as the lecture draws
/// them, and `planar_lift` lifts them toward the camera by a depth bias of this many
/// smallest depth steps plus the slope term below. A flattened caster lies in its
/// receiver's plane, so their depths differ only by interpolation rounding, a few steps
/// where the plane faces the camera; 16 covers that with margin and is still far below the
/// depth of anything standing on the plane.
pub const PLANAR_LIFT_DEPTH_BIAS_CONSTANT: f32 = -16.0;
/// The lift's slope term, times the plane's depth slope: where the plane is seen at a
/// grazing angle its depth changes fastest across a pixel, and so does the rounding.
pub const PLANAR_LIFT_DEPTH_BIAS_SLOPE: f32 = -2.0;
/// Stencil bit marking mirror surfaces (L1 reflections).
pub const STENCIL_MIRROR_BIT: u32 = 0x80;
/// T4 `transparency_order = "exact"`: the most layers depth peeling separates per pixel,
/// farthest first (fewer when the view has fewer transparent triangles). Each layer costs
/// two draws of the transparent surfaces and two full-screen passes; a pixel with more
/// layers composites the nearest ones in sorted order. Eight covers two intersecting
/// closed two-sided shapes seen through each other twice over.
pub const TRANSPARENCY_PEEL_LAYERS: u32 = 8;

/// The reference's environment integral (`reference/environment.rs`): strata per side
/// of each of its two sampling techniques (cosine and the model's specular lobe), so 2 x 48^2
/// directions a shading point. Against 160^2 strata (src/reference/tests/environment.rs) the
/// estimate is within 1.2% of max(value, 1/4) in the worst case measured (a rough lobe facing
/// mostly down, straddling a hemisphere light's horizon, where the radiance jumps) and within
/// 0.2% for light that varies smoothly; 32^2 was 2%.
pub const REFERENCE_ENVIRONMENT_STRATA: u32 = 48;

/// Cells across the reference's sampling density of a map (`reference/environment.rs`), at
/// most: 1024 x 512 finds a lamp of a degree, and a wider map is averaged in blocks (the
/// density need only be positive where the map is, not equal to it).
pub const REFERENCE_MAP_DISTRIBUTION_WIDTH: u32 = 1024;

/// The reference's sun disc: strata per side of its cone, 8^2 directions; the disc is small
/// enough that N.L and the lobes barely vary across it.
pub const REFERENCE_SUN_STRATA: u32 = 8;

/// Shadow-map constant depth bias, in units of the smallest resolvable depth step.
/// With the slope term below it removes acne on surfaces facing the light.
pub const SHADOW_MAP_DEPTH_BIAS_CONSTANT: f32 = 1.5;
/// Shadow-map slope-scaled bias: grows with the depth slope of the caster so that
/// grazing surfaces, whose depth changes by more than a texel across a texel, stay lit.
pub const SHADOW_MAP_DEPTH_BIAS_SLOPE: f32 = 1.75;
/// Normal offset of the lookup position, in shadow-map texels (world size of one texel
/// at the lookup point), scaled by sin(angle between N and L): moves the lookup off the
/// surface along its normal so grazing receivers do not self-shadow.
pub const SHADOW_MAP_NORMAL_OFFSET_TEXELS: f32 = 1.5;
/// `pcss`: the largest `angular_radius_deg` of a directional light. The reference samples
/// its disc as a disc one unit away of radius tan(angle), which stays a fair picture of
/// a cone up to 45 degrees (the sun is 0.27); wider is a sky, not a light.
pub const MAX_PCSS_ANGULAR_RADIUS_DEG: f32 = 45.0;
/// `pcss`, D2 with a light of size: taps of the blocker search (a Vogel disc, below), each
/// a gather of the 2x2 depths around it (4 samples a fetch). The search only estimates the
/// blockers' mean depth, so fewer taps than the filter suffice.
pub const PCSS_BLOCKER_TAPS: u32 = 8;
/// `pcss`: taps of the penumbra filter, each a gather of the four depth tests of the 2x2
/// texels around it, weighted alike (4 samples of the disc a fetch). 32 keep the banding of
/// a wide penumbra under the noise of the per-pixel rotation (mean error 0.021-0.028 against
/// the disc and cone truths, tests/shadow_pcss.rs, as with 32 bilinear taps; 16 gathers
/// gave 0.031-0.038).
pub const PCSS_FILTER_TAPS: u32 = 32;
/// `pcss` of a point or spot light: the blocker search covers blockers no nearer the
/// light than this fraction of the receiver's distance (the search's "near plane", which
/// PCSS needs: blockers right at the light would need the whole map searched). A third
/// finds every blocker of a box standing anywhere in the upper two thirds between a floor
/// and the light; its disc at the receiver is (1 / f - 1) = 2 light radii wide each side.
pub const PCSS_SEARCH_NEAR_FRACTION: f32 = 1.0 / 3.0;
/// `pcss`: the widest filter and search, in texels of the map (the radius): beyond it a
/// disc of 32 taps no longer samples the blockers' shape, only noise.
pub const PCSS_MAX_RADIUS_TEXELS: f32 = 96.0;
/// The reference's truth for `pcss`: shadow rays to N x N strata of the light's disc
/// (equal-area strata, each jittered by a fixed hash): the error of a straight edge
/// across the disc is at most the strata it crosses, about 2N of N^2, and in practice far
/// less (the jitter averages). 8 x 8 = 64 rays per pixel and pcss light.
pub const REFERENCE_PCSS_STRATA: u32 = 8;
/// The reference masks a `pcss` light's penumbra (the GPU only approximates it; the pcss
/// tests bound that error), and a margin around it: rays to a ring of this many light
/// radii find the pixels where PCSS's estimate may already differ from 0 or 1.
pub const REFERENCE_PCSS_MASK_MARGIN: f32 = 1.5;
/// Rays on that ring.
pub const REFERENCE_PCSS_MASK_RAYS: u32 = 16;
/// Near plane of the shadow-map projections of point and spot lights, as a fraction of
/// the distance to the farthest caster: keeps depth precision where the casters are.
pub const SHADOW_MAP_NEAR_FRACTION: f32 = 1.0 / 512.0;
/// Half-angle above which a spot light's map is a cube map: a single perspective map
/// wider than this spends most of its texels at the rim.
pub const SHADOW_MAP_SPOT_MAX_CUTOFF_DEG: f32 = 75.0;

/// A frame with stencilled lights (at one sample) lights them from a G-buffer once the scene
/// has at least this many triangles per output pixel; below it, drawing the scene again per
/// light (depth EQUAL) is cheaper on llvmpipe than writing 32 bytes a pixel of G-buffer and
/// reading them back per light. Measured (lights bench, 1-sample frames): the default
/// Cornell box (4k triangles at 640x480, 0.013 per pixel) is faster forward, the dragon
/// (202k at 1280x720, 0.22 per pixel) deferred.
pub const DEFERRED_MIN_TRIANGLES_PER_PIXEL: f64 = 0.05;

/// Lighting steps with up to this many lights get their count as a specialisation constant
/// and the driver writes their loop out (include/light_sum.glsl): llvmpipe loads a light
/// once for all lanes only at a constant address, and a loop variable makes every lane
/// gather it (16 lights on the lights bench: 1.02x the floor written out, 1.26x as a loop).
/// Larger steps loop at run time with one pipeline for all counts, so that a scene whose
/// light count changes does not build a pipeline (about 60-90 ms each) for every count.
pub const MAX_UNROLLED_LIGHTS: u32 = 32;

/// Lights with shadows a flat or Gouraud forward step evaluates before the fragment stage
/// (include/vertex_terms.glsl): each needs its own varying (its term is multiplied by its
/// visibility per pixel), twice for two-sided surfaces. 2 + 2 x (1 + 4) = 12 vec3 inputs
/// stay inside the 16 that Vulkan guarantees (maxFragmentInputComponents >= 64); steps with
/// more shadowed lights evaluate the corners per pixel. Lights without shadows share one.
pub const MAX_PER_VERTEX_LIGHTS: u32 = 4;

/// Smallest roughness the microfacet models accept (L11): below it GGX and Beckmann
/// are numerically a delta and their highlights alias to single pixels.
pub const MICROFACET_MIN_ROUGHNESS: f32 = 0.05;
/// Oren-Nayar qualitative model constants (docs/interface.md).
pub const OREN_NAYAR_A_DENOM: f32 = 0.33;
pub const OREN_NAYAR_B_SCALE: f32 = 0.45;
pub const OREN_NAYAR_B_DENOM: f32 = 0.09;

/// Positions closer than this are welded when building mesh adjacency, so split normals
/// or UVs do not open a closed mesh (relative to the mesh's bounding-box diagonal).
pub const WELD_EPSILON: f32 = 1e-5;
/// Normals generated for meshes without them are smoothed across edges whose dihedral
/// angle is below this, so boxes keep flat faces and scanned models stay smooth.
pub const CREASE_ANGLE_DEG: f32 = 45.0;

/// glTF's `KHR_lights_punctual` intensities (candela for point and spot lights, lux for
/// directional ones) times this are senka's `I_p` (docs/interface.md section 5): 1/pi makes
/// a white Lambertian surface lit head-on by 1 lux show 1/pi, its luminance in cd/m^2,
/// the value three.js and the Khronos sample viewer show at exposure 1, so a glTF scene
/// lit for them looks as it does there without an exposure setting.
pub const GLTF_LIGHT_SCALE: f32 = std::f32::consts::FRAC_1_PI;

/// The camera of a scene without `[camera]` (and of `senka render model.glb` where the
/// model has none) looks at the centre of every object's bounds from the front (+z), raised
/// by this angle so tops read as tops (docs/interface.md section 4.2).
pub const FRAME_ELEVATION_DEG: f32 = 20.0;
/// ... from the distance where the bounds' sphere just fits the narrower field of view,
/// times this, so the model does not touch the image's edge.
pub const FRAME_MARGIN: f32 = 1.1;
/// The key light of a model rendered without lights: a directional light of this
/// intensity travelling along `FRAME_KEY_LIGHT_DIRECTION` (from the upper left, in front),
/// plus `FRAME_AMBIENT` ambient: a readable image of any material, no shadows.
pub const FRAME_KEY_LIGHT: f32 = 1.0;
pub const FRAME_KEY_LIGHT_DIRECTION: [f32; 3] = [1.0, -1.5, -2.0];
pub const FRAME_AMBIENT: f32 = 0.1;

/// Offset of shadow-ray origins in the reference backend, relative to the scene's
/// bounding-box diagonal: enough to leave the surface in f32, far below any feature.
pub const REFERENCE_RAY_EPSILON: f32 = 1e-4;

/// The largest tessellation a primitive may ask for along one direction (`segments`,
/// `rings`); their product is bounded by `MAX_PRIMITIVE_TRIANGLES`.
pub const MAX_PRIMITIVE_SEGMENTS: u32 = 4096;
/// The most triangles a `sphere` or `torus` primitive may have (and `senka bench --sweep
/// triangles` ask for): 2^22, a 2048 x 1024 sphere. Rendering one peaks at 0.78 GB, 1.25 GB
/// under a shadow-volume light, in 12-19 s on lavapipe (docs/bench/limits.txt); 4096 x 4096
/// (33.5 million triangles) peaked at 5.6 GB in 87 s, a torus of it under a volume light
/// beyond 7.9 GB, and a 16-million-triangle sweep at 2.8 GB. Memory grows by about 170
/// bytes a triangle (270 with shadow volumes); a larger mesh is an OBJ's job.
pub const MAX_PRIMITIVE_TRIANGLES: u32 = 1 << 22;
/// The largest side of a `primitive = "plane"` (`size`): a ground plane of 10 km in metres.
/// Its two triangles are clipped by the rasterizer, which rounds depth by about 2^-24 of
/// their corners' coordinates: up to this size shadow volumes and the reference agree at
/// every light height (tests/reliability/volume_light.rs); beyond about 2e5 one column of
/// the image goes wrong from a camera 0.2 above it, and at 2e6 the shading too.
pub const MAX_PLANE_SIZE: f32 = 1e4;
/// The narrowest `camera.fov_y_deg`. The shadow tests take the polygon's plane from the
/// world positions of neighbouring pixels (the facing-away rule, D2/D3); at 1 degree a
/// pixel of the largest image (16384 rows) still spans 16 float steps of a position as far
/// from the origin as from the camera. Narrower, the plane loses its direction: at 1e-4
/// degrees lit surfaces of a 64-pixel image came out shadowed, at 1e-8 a quarter of it
/// black, and the reference's rays through neighbouring pixels became the same ray.
pub const MIN_FOV_Y_DEG: f32 = 1.0;
/// The farthest a point or spot light may be from the origin. Lighting squares the
/// distance to the light (L7's d^2, the vectors of every BRDF), which overflows 32-bit
/// floats beyond about 1.8e19: a light at [1e19, 4e19, 2e19] lit nothing in either
/// backend. 1e15 leaves d^2 six orders of magnitude of headroom; a light that far acts as
/// a directional one, which is the key to use for the sun.
pub const MAX_LIGHT_DISTANCE: f32 = 1e15;
/// The largest render width and height: Vulkan guarantees maxImageDimension2D >= 4096 and
/// every current desktop driver (lavapipe included) gives 16384.
pub const MAX_RENDER_SIZE: u32 = 16384;
/// The widest PCF kernel: a wider one is a slide show, not a shadow (and a GPU timeout).
pub const MAX_PCF_KERNEL: u32 = 63;

/// Most cascades of a directional light's shadow map: four slices take a view from a metre
/// to kilometres at about one texel a pixel at 1024^2; more cost a layer and a draw of the
/// casters each for little gain (the figures of every engine that ships them).
pub const MAX_CASCADES: u32 = 4;

/// Where two cascades meet, visibility blends from one to the next over this share of the
/// nearer cascade's map's half-width (measured from its rim), so the step in resolution
/// leaves no seam; a tenth keeps most of each map at its own resolution.
pub const CASCADE_BLEND_BAND: f32 = 0.1;

/// The costly parts of a shadow-map lookup, as bits of a step's `VARIANT_MAP_FEATURES`
/// (shaders-glsl/include/variant.glsl): a pipeline compiles in only those its lights use,
/// since llvmpipe runs every branch it keeps for every pixel, taken or not. Measured on
/// assets/scenes/shadow_maps.toml (map, pcf and a pcf cube map at 800x600), lighting with
/// all three kept took 3-4x as long as with none; its cube map still needs the seams, which
/// cost it 1.8x (lighting 380 ms against 210 ms without them, 175 ms before seams and pcss).
/// Some light is `pcss` (include/pcss.glsl).
pub const MAP_PCSS: u32 = 1;
/// Some directional light has more than one cascade (geometry/cascades.rs).
pub const MAP_CASCADES: u32 = 2;
/// Some pcf or pcss light reads a cube map, whose kernel crosses face seams.
pub const MAP_CUBE_SEAMS: u32 = 4;

/// Which of a pipeline's surfaces have a kd texture, its `VARIANT_TEXTURES`
/// (shaders-glsl/include/kd_texture.glsl): none (the lookup compiled out), all (no flag
/// read), or some (each pixel reads its material's flag). A forward variant draws one draw
/// group, so it is never "some": lavapipe inlines a uniform that a branch reads and then
/// compiles the shader again for every draw whose uniform block moves (its uniform
/// inlining), and this flag was such a uniform. Measured: the first frame of
/// bench/many_objects.toml (4,096 draws) took 5.9 s of GPU time and 3.2 GB with the flag
/// read, 0.17 s and 0.2 GB without. (`VARIANT_ONE_SIDED` does the same for the two-sided
/// flag of Gouraud's vertex stage, include/vertex_terms.glsl.)
pub const TEXTURES_NONE: u32 = 0;
pub const TEXTURES_ALL: u32 = 1;
pub const TEXTURES_SOME: u32 = 2;

/// The split scheme's default lambda (`cascade_lambda`): mostly logarithmic (texels spread
/// like perspective spreads pixels), a quarter uniform so the far slices are not too thin.
pub const CASCADE_LAMBDA: f32 = 0.75;
/// How far a vertex normal may stray from the first for a mesh to count as a plane (the
/// meshes that can be mirrors and planar-shadow receivers): far below any modelled curve,
/// far above what an exporter's rounding leaves.
pub const PLANE_NORMAL_EPSILON: f32 = 1e-4;
/// How far off its plane a vertex of a plane mesh may lie, relative to the bounding-box
/// diagonal: the same reasoning as [`PLANE_NORMAL_EPSILON`].
pub const PLANE_FLATNESS_EPSILON: f32 = 1e-4;
/// How close (in cosine, N.L and relative distance) to a cone, terminator or range
/// threshold a flat or Gouraud evaluation point must lie to count as undecidable in f32.
pub const REFERENCE_FRAGILE_TOLERANCE: f32 = 1e-4;
/// Linear intensity below one 8-bit code of either encoding (sRGB's steepest step near
/// black is 1 / (255 * 12.92) = 3e-4): a threshold whose two sides differ by less than
/// this changes no pixel.
pub const REFERENCE_FRAGILE_JUMP: f32 = 1e-4;
/// How far onto the lit side of a threshold (in cosine and N.L) the jump is measured:
/// its limit at the threshold, not the value a tolerance away.
pub const REFERENCE_LIT_SIDE: f32 = 1e-6;
/// Bins per axis of the SAH sweep.
pub const BVH_BINS: usize = 16;
/// Most triangles a leaf holds unless its centroids cannot be told apart.
pub const BVH_MAX_LEAF: usize = 8;
/// Below this depth SAH chooses the splits; deeper nodes split at the median.
pub const BVH_SAH_MAX_DEPTH: usize = 48;
/// Traversal stack size: BVH_SAH_MAX_DEPTH plus at most 32 median levels (2^32 triangles).
pub const BVH_STACK: usize = 96;

/// The GPU's sRGB curve (shaders-glsl/include/encode.glsl): coefficients c0..c5 of the
/// degree-5 minimax polynomial in t = c^(1/4) for 1.055 c^(1/2.4) - 0.055 on
/// [0.0031308, 1], max error 0.0017 of an 8-bit code (f32 evaluation). The CPU (and the
/// reference backend) evaluate the exact curve.
pub const SRGB_POLYNOMIAL: [f32; 6] = [
    -0.061_340_198,
    0.162_026_18,
    1.255_404_4,
    -0.577_482_3,
    0.289_532_5,
    -0.068_147_175,
];

/// `(name, value)` pairs that build.rs defines for every shader, besides the codes of
/// `codes.rs`.
pub fn glsl_macros() -> Vec<(&'static str, String)> {
    let f = |v: f32| format!("{v:?}");
    let u = |v: u32| format!("{v}u");
    vec![
        ("MAX_LIGHTS", u(MAX_LIGHTS)),
        // A plain integer: it sizes varying arrays and their locations.
        ("MAX_PER_VERTEX_LIGHTS", MAX_PER_VERTEX_LIGHTS.to_string()),
        (
            "INFINITE_PROJECTION_EPSILON",
            f(INFINITE_PROJECTION_EPSILON),
        ),
        ("VOLUME_CAP_DEPTH_BIAS", f(VOLUME_CAP_DEPTH_BIAS)),
        (
            "SHADOW_MAP_NORMAL_OFFSET_TEXELS",
            f(SHADOW_MAP_NORMAL_OFFSET_TEXELS),
        ),
        ("CASCADE_BLEND_BAND", f(CASCADE_BLEND_BAND)),
        ("MAP_PCSS", u(MAP_PCSS)),
        ("MAP_CASCADES", u(MAP_CASCADES)),
        ("MAP_CUBE_SEAMS", u(MAP_CUBE_SEAMS)),
        ("TEXTURES_NONE", u(TEXTURES_NONE)),
        ("TEXTURES_ALL", u(TEXTURES_ALL)),
        ("TEXTURES_SOME", u(TEXTURES_SOME)),
        // Plain integers: they bound loops.
        ("PCSS_BLOCKER_TAPS", PCSS_BLOCKER_TAPS.to_string()),
        ("PCSS_FILTER_TAPS", PCSS_FILTER_TAPS.to_string()),
        ("PCSS_SEARCH_NEAR_FRACTION", f(PCSS_SEARCH_NEAR_FRACTION)),
        ("PCSS_MAX_RADIUS_TEXELS", f(PCSS_MAX_RADIUS_TEXELS)),
        ("MICROFACET_MIN_ROUGHNESS", f(MICROFACET_MIN_ROUGHNESS)),
        // Plain integers: they index the environment buffer.
        ("ENVIRONMENT_ROW", ENVIRONMENT_ROW.to_string()),
        ("OREN_NAYAR_A_DENOM", f(OREN_NAYAR_A_DENOM)),
        ("OREN_NAYAR_B_SCALE", f(OREN_NAYAR_B_SCALE)),
        ("OREN_NAYAR_B_DENOM", f(OREN_NAYAR_B_DENOM)),
        ("SRGB_C0", f(SRGB_POLYNOMIAL[0])),
        ("SRGB_C1", f(SRGB_POLYNOMIAL[1])),
        ("SRGB_C2", f(SRGB_POLYNOMIAL[2])),
        ("SRGB_C3", f(SRGB_POLYNOMIAL[3])),
        ("SRGB_C4", f(SRGB_POLYNOMIAL[4])),
        ("SRGB_C5", f(SRGB_POLYNOMIAL[5])),
    ]
}

// ---------------------------------------------------------------------------------------
// Input limits. Every input file is read only if it is a regular file no larger than its
// limit, checked from its metadata before a byte is read (`src/files.rs`); each limit can
// be raised by the environment variable named with it.

/// Largest scene file, in bytes (`SENKA_MAX_SCENE_BYTES`). Hand-written scenes are a few
/// KiB and a generated one with thousands of objects and lights well under 1 MiB; 16 MiB
/// keeps a wrong path (a log, a disk image) from being parsed as TOML, which holds the
/// text and its tree (about 10x the file) in memory.
pub const MAX_SCENE_BYTES: u64 = 16 << 20;
/// Most TOML values a scene file may hold (keys and array elements), counted before it is
/// parsed (`scene/file/source.rs`): the parsed tree keeps some 230 bytes a value, so this
/// bounds it near 230 MB whatever the file holds, where 16 MiB of `foo = [0, 0, ...]` took
/// 1.3 GB. The many_objects bench scene (4,096 cubes) counts about 106,000.
pub const MAX_SCENE_VALUES: usize = 1_000_000;

/// Largest OBJ file, in bytes (`SENKA_MAX_MESH_BYTES`). OBJ is streamed line by line, so
/// the file is never held whole, but loading peaks at about 1 byte of memory per byte of
/// OBJ (README, "Inputs, outputs and devices"): 2 GiB of OBJ, some 30 million triangles,
/// peaks near 2 GB and already holds more than lavapipe's 2 GiB device heap takes.
pub const MAX_MESH_BYTES: u64 = 2 << 30;

/// Largest MTL file, in bytes (`SENKA_MAX_MTL_BYTES`): an MTL of 16 MiB holds some
/// 100,000 materials, far more than any model uses.
pub const MAX_MTL_BYTES: u64 = 16 << 20;

/// Largest texture file (`map_Kd`, a material's `kd_texture`), in bytes
/// (`SENKA_MAX_TEXTURE_BYTES`): a 64 MiB PNG is far beyond any model's colour map.
pub const MAX_TEXTURE_BYTES: u64 = 64 << 20;

/// Largest texture side, in texels: the decoded image and its mip chain (4/3 of it, 4 bytes
/// a texel) stay under 350 MiB, and every Vulkan device samples 8192^2 images. Loading one
/// peaks at that plus its file (`scene/texture/decode.rs` widens in place, the mips are
/// built a row at a time): docs/bench/textures.sh.
pub const MAX_TEXTURE_SIDE: u32 = 8192;

/// Most bytes the decoded textures of a scene may hold together, mip levels included
/// (`SENKA_MAX_TEXTURE_TOTAL_BYTES`): three textures of the largest side, or 48 of 4096^2.
/// Materials naming the same file share one (`Texture::load_shared`). The GPU backends
/// hold each texture again on the device (lavapipe: in host memory) while it is uploaded,
/// so a render peaks near 2-3 times this; lavapipe's device heap is 2 GiB.
pub const MAX_TEXTURE_TOTAL_BYTES: u64 = 1 << 30;

/// Largest image `senka compare` reads, in bytes (`SENKA_MAX_IMAGE_BYTES`): the largest
/// PNG senka writes, 16384 x 16384 RGB that does not compress, is 805 MB.
pub const MAX_IMAGE_BYTES: u64 = 1 << 30;

/// Largest `[render] exposure`, in EV either way: 2^32 takes a radiance of 1e-9 to a
/// visible value and 2^-32 a sun of 1e9 below one code, and 2^+-32 times any finite scene
/// value stays a finite f32.
pub const MAX_EXPOSURE_EV: f32 = 32.0;

/// The environment's specular levels (`environment/prefilter.rs`): roughness 0, 0.1, ..,
/// 1, linear between them. Between two levels the GPU mixes a sharper and a blurrier image
/// of the lobe: against the reference on tests/environment_gpu.rs's sphere grids, steps of
/// 0.2 gave a mean of 0.69/255 (sky) and 1.44/255 (map), steps of 0.1 0.58 and 1.35.
pub const ENVIRONMENT_LEVELS: usize = 11;

/// View angles per material row of the GPU's environment term (plan/environment.rs): each
/// material's diffuse weight and specular albedo under white light, by sqrt(N.V) uniform in
/// [0, 1] and linear between (a uniform grid in N.V put too few nodes near grazing, where
/// the microfacet albedo bends most; the same spacing as the energy tables').
pub const ENVIRONMENT_ROW: u32 = 32;

/// Texels across the environment's sharpest specular level (and the source every kind is
/// drawn at before prefiltering): 512 x 256, 0.7 degrees a texel, under the blur of the
/// smallest roughness (0.05, alpha 0.0025) seen on a curved surface at the test sizes.
pub const ENVIRONMENT_SPECULAR_WIDTH: u32 = 512;

/// Half vectors per texel of a specular level: with each sample reading the source pyramid
/// at its own footprint, 128 Hammersley points give no visible noise at any roughness.
pub const ENVIRONMENT_PREFILTER_SAMPLES: u32 = 128;

/// Texels across the irradiance map (64 x 32): E(n) / pi is smooth (a clamped-cosine blur),
/// so bilinear between 5.6-degree texels is within 0.1% of the exact integral.
pub const ENVIRONMENT_IRRADIANCE_WIDTH: u32 = 64;

/// Texels across the source the irradiance integrates (128 x 64 of the pyramid): the
/// box filter keeps the source's energy, and the cosine does not resolve finer detail.
pub const ENVIRONMENT_IRRADIANCE_SOURCE_WIDTH: u32 = 128;

/// Most texels of the map the GPU backends draw behind the scene (`background =
/// "environment"`, plan/environment.rs), 16 bytes each: 2048 x 1024, 32 MiB, a quarter of
/// lavapipe's 128 MiB storage-buffer range, 0.18 degrees a texel (a 1280-pixel-wide view of
/// 60 degrees magnifies it). A larger map is halved (the prefilter's solid-angle-weighted
/// box filter) until it fits, and is then a softer image than the reference's.
pub const ENVIRONMENT_BACKGROUND_MAX_TEXELS: u64 = 2048 * 1024;

/// Largest environment map file (`[environment] file`), in bytes
/// (`SENKA_MAX_ENVIRONMENT_MAP_BYTES`): a 4096x2048 float EXR is about 100 MiB uncompressed.
pub const MAX_ENVIRONMENT_MAP_BYTES: u64 = 256 << 20;

/// Largest environment map side, in texels: 8192 x 4096 resolves the sun (0.5 degrees is 11
/// texels at 8192 across), far more than the prefiltered levels the GPU reads keep.
pub const MAX_ENVIRONMENT_MAP_SIDE: u32 = 8192;

/// Most texels of an environment map: 8192 x 4096, 32M texels, held as 12-byte linear RGB
/// (384 MiB) while the prefiltered levels are made; the decoder gets 32 bytes a texel.
pub const MAX_ENVIRONMENT_MAP_TEXELS: u64 = 8192 * 4096;

/// Longest line of an OBJ file, in bytes: a polygon of some 60,000 corners. A longer
/// "line" is binary data or a file without newlines, refused before it fills memory.
pub const MAX_OBJ_LINE_BYTES: usize = 1 << 20;

/// Faces tobj reads as one model, at most: it holds a model's faces (104 bytes each, a
/// quad's worth of 24-byte corner indices) until the model ends, so a run of faces longer
/// than this reaches it in pieces (joined again exactly, `scene::obj`), which keeps
/// loading near 1 byte of memory per byte of OBJ. 65,536 faces hold some 7 MB; fewer
/// would repeat more of each piece's border vertices.
pub const OBJ_CHUNK_FACES: usize = 1 << 16;

/// Longest error message printed, in characters (file name and message each): a 10 MB
/// string value in a scene is shown by its start and end around an ellipsis.
pub const MAX_MESSAGE_CHARS: usize = 400;

// `senka bench` (src/bench/).

/// Untimed frames per backend before the timed ones: the first frame builds the pipelines
/// and the scene's upload (hundreds of ms on lavapipe), the second is the first with
/// everything cached, whose allocator and driver caches are still cold.
pub const BENCH_WARMUP_FRAMES: usize = 2;

/// Timed frames of the CPU reference at most: one 1280x720 frame of the dragon takes it
/// seconds, and its time varies little from frame to frame (no caches to warm but the BVH
/// it builds each frame).
pub const BENCH_REFERENCE_FRAMES: usize = 3;

/// Bootstrap resamples of the paired frames for the wall ratio's 95% interval: at 2,000
/// the 2.5% and 97.5% quantiles move by well under 1% of the ratio from seed to seed,
/// and the resampling costs milliseconds beside the frames themselves.
pub const BENCH_BOOTSTRAP_RESAMPLES: usize = 2_000;

/// The bootstrap's seed, fixed so that a file's interval can be recomputed from its frames.
pub const BENCH_BOOTSTRAP_SEED: u64 = 0x5e4b_a0b0_07c1_0095;

/// Largest pipeline cache file read back (`vk/pipeline_cache.rs`), in bytes: every pipeline
/// senka builds for a whole gallery takes a few MiB in a GPU driver's cache, so a bigger file
/// is not ours or is damaged, and reading it would cost more time than it saves.
pub const MAX_PIPELINE_CACHE_BYTES: u64 = 256 << 20;

/// Threads that build a frame's missing lighting pipelines at once (`render/pipelines.rs`),
/// at most the machine's cores: each costs the driver 50-90 ms of one core on lavapipe, and
/// the default scene's first frame needs four. More threads than that gain nothing.
pub const PIPELINE_BUILD_THREADS: usize = 4;
