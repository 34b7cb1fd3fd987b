//! The one table of GPU codes: every enum the shaders see, with the integer each value has
//! on the GPU. Rust reads the code with `gpu_code()`; `build.rs` includes this file with
//! `#[path]` and defines one GLSL macro per value from the same table (`BRDF_BLINN_PHONG`,
//! `LIGHT_SPOT`, ...), so shaders and Rust cannot disagree on a meaning.
//!
//! Plain Rust with no dependencies (build.rs compiles it on its own). The user-facing names
//! of these enums (`"blinn-phong"`) are in `scene/names.rs`.

/// Defines each enum with explicit discriminants (its GPU codes), `ALL`, `gpu_code()`, and
/// the GLSL macros of the table. `as "PREFIX"` names the macros: `PREFIX_VARIANT` in
/// SCREAMING_SNAKE_CASE. `absent = N` gives `Option::<Enum>::None` a code of its own
/// (`PREFIX_NONE`), for enums the frame uses optionally.
macro_rules! gpu_codes {
    ($(
        $(#[$meta:meta])*
        pub enum $name:ident as $prefix:literal $(absent = $absent:literal)? {
            $($(#[$vmeta:meta])* $variant:ident = $code:literal),+ $(,)?
        }
    )+) => {
        $(
            $(#[$meta])*
            #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
            pub enum $name {
                $($(#[$vmeta])* $variant = $code),+
            }

            impl $name {
                /// The code of this value in the shaders.
                pub const fn gpu_code(self) -> u32 {
                    self as u32
                }

                $(
                    /// The code of `None` where the value is optional.
                    pub const ABSENT_CODE: u32 = $absent;

                    /// The GPU code of an optional value.
                    pub fn code_of(value: Option<$name>) -> u32 {
                        value.map_or(Self::ABSENT_CODE, Self::gpu_code)
                    }
                )?
            }
        )+

        /// `(macro name, value)` for every code of the table, e.g. `("BRDF_PHONG", "1u")`.
        pub fn glsl_macros() -> Vec<(String, String)> {
            let mut out = vec![];
            $(
                $(out.push((format!("{}_NONE", $prefix), format!("{}u", $absent as u32)));)?
                $(out.push((
                    format!("{}_{}", $prefix, screaming_snake(stringify!($variant))),
                    format!("{}u", $code as u32),
                ));)+
                out.push((
                    format!("{}_ALL_BITS", $prefix),
                    format!("{}u", 0u32 $(| 1u32 << $code)+),
                ));
            )+
            out
        }
    };
}

/// `BlinnPhong` -> `BLINN_PHONG`.
fn screaming_snake(camel: &str) -> String {
    let mut out = String::new();
    for (i, c) in camel.chars().enumerate() {
        if c.is_ascii_uppercase() && i > 0 {
            out.push('_');
        }
        out.push(c.to_ascii_uppercase());
    }
    out
}

gpu_codes! {
    /// S1-S3.
    #[derive(Default)]
    pub enum Shading as "SHADING" {
        /// S1: once per polygon, at its centroid, with its plane's normal.
        Flat = 0,
        /// S2: per vertex with vertex normals, colour interpolated.
        Gouraud = 1,
        /// S3: normal interpolated and renormalised, lighting per pixel.
        #[default]
        Phong = 2,
    }

    /// The reflection models: L2, L8/L9, L10 in the lecture's convention and L11's
    /// physically based ones (docs/interface.md "Lighting, exactly").
    #[derive(Default)]
    pub enum Brdf as "BRDF" {
        Lambert = 0,
        #[default]
        Phong = 1,
        BlinnPhong = 2,
        CookTorrance = 3,
        OrenNayar = 4,
        TorranceSparrow = 5,
    }

    /// The kind of a light source without its parameters (L4-L5).
    pub enum LightKindName as "LIGHT" {
        Point = 0,
        Spot = 1,
        Directional = 2,
    }

    /// How f_att depends on the distance d (L6, L7); the GPU reads c1, c2, c3 beside it.
    pub enum AttenuationMode as "ATTENUATION" {
        /// f_att = 1.
        None = 0,
        /// L6: 1 / d^2, not clamped.
        InverseSquare = 1,
        /// L7: min(1 / (c1 + c2 d + c3 d^2), 1).
        Heuristic = 2,
    }

    #[derive(Default)]
    pub enum ShadowTechnique as "SHADOW" {
        #[default]
        None = 0,
        /// D1: projective shadows onto receiver planes.
        Planar = 1,
        /// D2: one binary shadow-map test.
        Map = 2,
        /// D2: the test averaged over a `pcf_kernel`^2 neighbourhood.
        Pcf = 3,
        /// D3: depth-fail stencil shadow volumes.
        Volume = 4,
        /// D2 with the light's size: percentage-closer soft shadows (blocker search, then
        /// a filter as wide as the penumbra by similar triangles).
        Pcss = 5,
    }

    #[derive(Default)]
    pub enum Encoding as "ENCODING" {
        #[default]
        Srgb = 0,
        Linear = 1,
    }

    #[derive(Default)]
    pub enum Tonemap as "TONEMAP" {
        #[default]
        Clamp = 0,
        Reinhard = 1,
        Aces = 2,
    }

    /// `background = "environment"`: how the GPU evaluates what a ray leaving the scene
    /// sees (the background section of `plan/environment.rs`); absent: no such background.
    pub enum Backdrop as "BACKDROP" absent = 0 {
        /// uniform, hemisphere and sky: `horizon + (zenith - horizon) (w . up)` above the
        /// horizon, `ground` below, and a sun disc.
        Gradient = 1,
        /// An equirectangular map, bilinear, as the reference reads it.
        Map = 2,
    }

    /// Diagnostic images instead of the lit image (`--debug`); absent: the lit image.
    pub enum DebugView as "DEBUG" absent = 0 {
        /// min(64 * count, 255) grey: the shadow-volume stencil count of one light.
        Stencil = 1,
        /// round(255 * (n * 0.5 + 0.5)).
        Normals = 2,
        /// 255 lit, 0 shadowed, PCF values between, for one light.
        ShadowMask = 3,
        /// The cascade a directional light's shadow lookup reads, for one light: red, green,
        /// blue, yellow for cascades 0-3, black where none covers the point.
        Cascades = 4,
        /// round(255 * clamp(E)): what the environment light adds to the surface seen,
        /// linear, unexposed; no ambient, emissive or other light (0 where none is seen).
        Environment = 5,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn macros_name_every_value_once_with_its_code() {
        let macros = glsl_macros();
        let get = |name: &str| {
            let hits: Vec<_> = macros.iter().filter(|(n, _)| n == name).collect();
            assert_eq!(hits.len(), 1, "{name}");
            hits[0].1.clone()
        };
        assert_eq!(get("BRDF_BLINN_PHONG"), "2u");
        assert_eq!(get("BRDF_TORRANCE_SPARROW"), "5u");
        assert_eq!(get("LIGHT_DIRECTIONAL"), "2u");
        assert_eq!(get("ATTENUATION_INVERSE_SQUARE"), "1u");
        assert_eq!(get("SHADOW_PCF"), "3u");
        assert_eq!(get("DEBUG_NONE"), "0u");
        assert_eq!(get("DEBUG_SHADOW_MASK"), "3u");
        assert_eq!(get("SHADING_ALL_BITS"), "7u");
        assert_eq!(Brdf::OrenNayar.gpu_code(), 4);
        assert_eq!(DebugView::code_of(None), 0);
        assert_eq!(DebugView::code_of(Some(DebugView::Normals)), 2);
        let mut names: Vec<_> = macros.iter().map(|(n, _)| n).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), macros.len(), "no macro defined twice");
    }
}
