//! Names of the scene enums, shared by the scene file and the command line.
//!
//! This is the one table of the names a user can write. Every enum gets `NAMES` (in
//! declaration order), `ALL`, `name()`, [`Display`](std::fmt::Display) (the same name) and
//! [`FromStr`] whose error lists the valid names:
//! `unknown "sopt" (expected point, spot or directional)`. The error type is `String`, so
//! clap's `value_parser!` picks the `FromStr` parser for a field of these types
//! (`#[arg(long)] shading: Option<Shading>`); `NAMES` can feed `PossibleValuesParser`.

pub use super::LightKindName;
use super::{
    Brdf, Encoding, LightKind, PlanarStyle, Shading, ShadowTechnique, SortMode, Tonemap,
    Transparency, TransparencyOrder, VolumeMethod,
};
use std::str::FromStr;

/// `unknown "x" (expected a, b or c)`: the message every name parser returns.
pub fn unknown_name(got: &str, names: &[&str]) -> String {
    format!(
        "unknown \"{}\" (expected {})",
        got.escape_debug(),
        one_of(names)
    )
}

/// `a, b or c`.
pub fn one_of(names: &[&str]) -> String {
    match names {
        [] => String::new(),
        [one] => (*one).to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

macro_rules! names {
    ($ty:ident { $($variant:ident = $name:literal),+ $(,)? }) => {
        impl $ty {
            /// Every value, in the order of [`Self::NAMES`].
            #[allow(dead_code)] // not every enum here is public outside the crate
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];
            /// The names a user writes, in declaration order.
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            /// The name a user writes for this value (what `from_str` accepts).
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name,)+
                }
            }
        }

        impl FromStr for $ty {
            type Err = String;

            fn from_str(s: &str) -> Result<Self, String> {
                match s {
                    $($name => Ok($ty::$variant),)+
                    _ => Err(unknown_name(s, Self::NAMES)),
                }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

/// The scene file's `primitive` shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PrimitiveName {
    Plane,
    Cube,
    Sphere,
    Torus,
}

names!(Shading { Flat = "flat", Gouraud = "gouraud", Phong = "phong" });
names!(Brdf {
    Lambert = "lambert",
    Phong = "phong",
    BlinnPhong = "blinn-phong",
    CookTorrance = "cook-torrance",
    OrenNayar = "oren-nayar",
    TorranceSparrow = "torrance-sparrow",
});
names!(ShadowTechnique { None = "none", Planar = "planar", Map = "map", Pcf = "pcf", Pcss = "pcss", Volume = "volume" });
names!(Encoding { Srgb = "srgb", Linear = "linear" });
names!(Tonemap { Clamp = "clamp", Reinhard = "reinhard", Aces = "aces" });
names!(VolumeMethod { ZPass = "zpass", ZFail = "zfail", Auto = "auto" });
names!(TransparencyOrder { Sorted = "sorted", Exact = "exact" });
names!(SortMode { Object = "object", Triangles = "triangles" });
names!(PlanarStyle { Mask = "mask", Darken = "darken" });
names!(Transparency { Interpolated = "interpolated", Filtered = "filtered" });
names!(LightKindName { Point = "point", Spot = "spot", Directional = "directional" });
names!(PrimitiveName { Plane = "plane", Cube = "cube", Sphere = "sphere", Torus = "torus" });

impl LightKind {
    pub fn tag(&self) -> LightKindName {
        match self {
            LightKind::Point { .. } => LightKindName::Point,
            LightKind::Spot { .. } => LightKindName::Spot,
            LightKind::Directional { .. } => LightKindName::Directional,
        }
    }

    /// `point`, `spot` or `directional`.
    pub fn name(&self) -> &'static str {
        self.tag().name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `pairs` (written out from the documented names) parse to their values and print
    /// back, and are exactly the names the enum accepts: no documented name missing, no
    /// undocumented one. (Comparing `ALL` with `NAMES` could not fail: the macro makes both
    /// from one list.)
    fn documented<
        T: FromStr<Err = String> + Copy + PartialEq + std::fmt::Debug + std::fmt::Display,
    >(
        pairs: &[(&str, T)],
        all: &[T],
        names: &[&str],
        name: fn(T) -> &'static str,
    ) {
        assert_eq!(
            all.len(),
            pairs.len(),
            "ALL has every documented value once"
        );
        assert!(pairs.iter().all(|(_, v)| all.contains(v)), "{all:?}");
        for &(n, v) in pairs {
            assert_eq!(n.parse::<T>(), Ok(v), "{n:?}");
            assert_eq!(name(v), n);
            assert_eq!(v.to_string(), n);
            // Names are exact: no other case, no padding.
            for near in [n.to_uppercase(), format!(" {n}"), format!("{n} ")] {
                assert!(near.parse::<T>().is_err(), "{near:?} must be rejected");
            }
        }
        let mut want: Vec<&str> = pairs.iter().map(|p| p.0).collect();
        let mut got = names.to_vec();
        want.sort_unstable();
        got.sort_unstable();
        assert_eq!(got, want, "the accepted names are the documented ones");
    }

    #[test]
    fn the_documented_names_parse_to_their_values() {
        use Brdf as B;
        documented(
            &[
                ("flat", Shading::Flat),
                ("gouraud", Shading::Gouraud),
                ("phong", Shading::Phong),
            ],
            Shading::ALL,
            Shading::NAMES,
            Shading::name,
        );
        documented(
            &[
                ("lambert", B::Lambert),
                ("phong", B::Phong),
                ("blinn-phong", B::BlinnPhong),
                ("cook-torrance", B::CookTorrance),
                ("oren-nayar", B::OrenNayar),
                ("torrance-sparrow", B::TorranceSparrow),
            ],
            Brdf::ALL,
            Brdf::NAMES,
            Brdf::name,
        );
        documented(
            &[
                ("none", ShadowTechnique::None),
                ("planar", ShadowTechnique::Planar),
                ("map", ShadowTechnique::Map),
                ("pcf", ShadowTechnique::Pcf),
                ("volume", ShadowTechnique::Volume),
                ("pcss", ShadowTechnique::Pcss),
            ],
            ShadowTechnique::ALL,
            ShadowTechnique::NAMES,
            ShadowTechnique::name,
        );
        documented(
            &[("srgb", Encoding::Srgb), ("linear", Encoding::Linear)],
            Encoding::ALL,
            Encoding::NAMES,
            Encoding::name,
        );
        documented(
            &[
                ("clamp", Tonemap::Clamp),
                ("reinhard", Tonemap::Reinhard),
                ("aces", Tonemap::Aces),
            ],
            Tonemap::ALL,
            Tonemap::NAMES,
            Tonemap::name,
        );
        documented(
            &[
                ("zfail", VolumeMethod::ZFail),
                ("zpass", VolumeMethod::ZPass),
                ("auto", VolumeMethod::Auto),
            ],
            VolumeMethod::ALL,
            VolumeMethod::NAMES,
            VolumeMethod::name,
        );
        documented(
            &[
                ("sorted", TransparencyOrder::Sorted),
                ("exact", TransparencyOrder::Exact),
            ],
            TransparencyOrder::ALL,
            TransparencyOrder::NAMES,
            TransparencyOrder::name,
        );
        documented(
            &[
                ("object", SortMode::Object),
                ("triangles", SortMode::Triangles),
            ],
            SortMode::ALL,
            SortMode::NAMES,
            SortMode::name,
        );
        documented(
            &[("mask", PlanarStyle::Mask), ("darken", PlanarStyle::Darken)],
            PlanarStyle::ALL,
            PlanarStyle::NAMES,
            PlanarStyle::name,
        );
        documented(
            &[
                ("interpolated", Transparency::Interpolated),
                ("filtered", Transparency::Filtered),
            ],
            Transparency::ALL,
            Transparency::NAMES,
            Transparency::name,
        );
        documented(
            &[
                ("point", LightKindName::Point),
                ("spot", LightKindName::Spot),
                ("directional", LightKindName::Directional),
            ],
            LightKindName::ALL,
            LightKindName::NAMES,
            LightKindName::name,
        );
        documented(
            &[
                ("plane", PrimitiveName::Plane),
                ("cube", PrimitiveName::Cube),
                ("sphere", PrimitiveName::Sphere),
                ("torus", PrimitiveName::Torus),
            ],
            PrimitiveName::ALL,
            PrimitiveName::NAMES,
            PrimitiveName::name,
        );
    }

    #[test]
    fn errors_list_the_valid_names() {
        assert_eq!(
            "sopt".parse::<LightKindName>(),
            Err("unknown \"sopt\" (expected point, spot or directional)".to_string())
        );
        assert_eq!(
            "sRGB".parse::<Encoding>(),
            Err("unknown \"sRGB\" (expected srgb or linear)".to_string())
        );
        assert_eq!(
            "blinn".parse::<Brdf>().unwrap_err(),
            "unknown \"blinn\" (expected lambert, phong, blinn-phong, cook-torrance, oren-nayar or torrance-sparrow)"
        );
        assert_eq!(Brdf::BlinnPhong.to_string(), "blinn-phong");
        assert_eq!(
            LightKind::Directional {
                direction: glam::Vec3::Y
            }
            .name(),
            "directional"
        );
    }
}
