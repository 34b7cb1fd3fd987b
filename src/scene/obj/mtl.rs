//! MTL files, read line by line so that every error names its line: each `newmtl` block
//! as written, which [`super::map_material`] maps to senka's model (docs/interface.md
//! "MTL mapping").
//!
//! A colour may be one number (grey) and a statement may end in a `# comment`, as exporters
//! write them; `map_Kd` options are refused; maps other than `map_Kd` are not used.

use super::finite_number;
use crate::{Error, Result};
use glam::Vec3;
use std::path::{Path, PathBuf};

/// One `newmtl` block; what it leaves out stays `None`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MtlMaterial {
    pub name: String,
    pub ka: Option<Vec3>,
    pub kd: Option<Vec3>,
    pub ks: Option<Vec3>,
    pub ke: Option<Vec3>,
    pub ns: Option<f32>,
    pub ni: Option<f32>,
    /// `d`: opacity, which wins over `Tr` wherever it is in the block.
    pub d: Option<f32>,
    /// `Tr`: transmission.
    pub tr: Option<f32>,
    /// `Tf`: the filter colour O_t.
    pub tf: Option<Vec3>,
    pub illum: Option<u8>,
    /// `map_Kd`, resolved against the MTL's directory.
    pub kd_texture: Option<PathBuf>,
}

/// The materials of an MTL file in file order (a name given twice is two materials; the
/// later one is the one `usemtl` finds).
pub fn parse(bytes: &[u8], path: &Path) -> Result<Vec<MtlMaterial>> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let err = |line: usize, msg: String| Error::input(path, Some(line), msg);
    let mut materials: Vec<MtlMaterial> = Vec::new();

    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_no = i + 1;
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        let line = std::str::from_utf8(raw).map_err(|_| err(line_no, "not UTF-8 text".into()))?;
        let Some(key) = line.split_whitespace().next() else {
            continue;
        };
        // The arguments of number statements, with a trailing comment removed.
        let args: Vec<&str> = line
            .split('#')
            .next()
            .unwrap_or("")
            .split_whitespace()
            .skip(1)
            .collect();
        let rest = line.trim_start()[key.len()..].trim();
        let number = |s: &str| finite_number(path, line_no, key, s);
        let one = |min_exclusive: Option<f32>, unit: bool| -> Result<f32> {
            let [s] = args[..] else {
                return Err(err(
                    line_no,
                    format!("{key}: expected one number, found {}", args.len()),
                ));
            };
            let v = number(s)?;
            if let Some(min) = min_exclusive {
                if v <= min {
                    return Err(err(line_no, format!("{key}: must be > {min} (got {v})")));
                }
            }
            if unit && !(0.0..=1.0).contains(&v) {
                return Err(err(line_no, format!("{key}: must be in [0, 1] (got {v})")));
            }
            Ok(v)
        };
        // Statements before the first `newmtl` belong to no material and are dropped.
        let mut scratch = MtlMaterial::default();
        let m = materials.last_mut().unwrap_or(&mut scratch);

        match key {
            k if k.starts_with('#') => {}
            "newmtl" => {
                if rest.is_empty() {
                    return Err(err(line_no, "newmtl: missing material name".into()));
                }
                materials.push(MtlMaterial {
                    name: rest.to_owned(),
                    ..MtlMaterial::default()
                });
            }
            "Ka" | "Kd" | "Ks" | "Ke" | "Tf" => {
                if matches!(args.first(), Some(&"spectral") | Some(&"xyz")) {
                    return Err(err(
                        line_no,
                        format!("{key}: {} colours are not supported (use r g b)", args[0]),
                    ));
                }
                let rgb = match args[..] {
                    [g] => Vec3::splat(number(g)?),
                    [r, g, b] => Vec3::new(number(r)?, number(g)?, number(b)?),
                    _ => {
                        return Err(err(
                            line_no,
                            format!(
                                "{key}: expected 3 numbers (r g b) or 1, found {}",
                                args.len()
                            ),
                        ))
                    }
                };
                if rgb.min_element() < 0.0 {
                    return Err(err(
                        line_no,
                        format!(
                            "{key}: components must be >= 0 (got {} {} {})",
                            rgb.x, rgb.y, rgb.z
                        ),
                    ));
                }
                if key == "Tf" && rgb.max_element() > 1.0 {
                    return Err(err(
                        line_no,
                        format!(
                            "Tf: components must be in [0, 1] (got {} {} {})",
                            rgb.x, rgb.y, rgb.z
                        ),
                    ));
                }
                *match key {
                    "Ka" => &mut m.ka,
                    "Kd" => &mut m.kd,
                    "Ks" => &mut m.ks,
                    "Ke" => &mut m.ke,
                    _ => &mut m.tf,
                } = Some(rgb);
            }
            "Ns" => m.ns = Some(one(Some(0.0), false)?),
            "Ni" => m.ni = Some(one(Some(0.0), false)?),
            "d" => {
                if args.first() == Some(&"-halo") {
                    return Err(err(line_no, "d: -halo is not supported".into()));
                }
                m.d = Some(one(None, true)?);
            }
            "Tr" => m.tr = Some(one(None, true)?),
            "illum" => {
                let [s] = args[..] else {
                    return Err(err(
                        line_no,
                        format!("illum: expected one number, found {}", args.len()),
                    ));
                };
                match s.parse::<u8>() {
                    Ok(v) if v <= 10 => m.illum = Some(v),
                    _ => {
                        return Err(err(
                            line_no,
                            format!(
                                "illum: expected a model from 0 to 10, found \"{}\"",
                                s.escape_debug()
                            ),
                        ))
                    }
                }
            }
            "map_Kd" => {
                // docs/interface.md section 5: options (`-s 2 2 1 file.png`) would change
                // how the texture is applied, so they are refused, not ignored.
                if let Some(option) = rest
                    .split_whitespace()
                    .next()
                    .filter(|w| w.starts_with('-'))
                {
                    return Err(err(
                        line_no,
                        format!(
                            "map_Kd: the option {option} is not supported (name the file alone)"
                        ),
                    ));
                }
                let file = rest;
                if file.is_empty() {
                    return Err(err(line_no, "map_Kd: missing file name".into()));
                }
                let resolved = dir.join(file);
                // A texture that cannot be read is lost, not the material (a warning).
                match std::fs::metadata(&resolved) {
                    Ok(meta) if meta.is_file() => m.kd_texture = Some(resolved),
                    Ok(_) => warn_texture(path, line_no, &resolved, "is not a file"),
                    Err(e) => {
                        warn_texture(path, line_no, &resolved, &format!("cannot be read: {e}"))
                    }
                }
            }
            // Other maps, and statements senka does not use.
            _ => {}
        }
    }
    Ok(materials)
}

fn warn_texture(path: &Path, line_no: usize, texture: &Path, why: &str) {
    log::warn!(
        "{}:{line_no}: map_Kd: \"{}\" {why}; the material keeps its kd alone",
        path.display(),
        texture.display()
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(s: &str) -> Result<Vec<MtlMaterial>> {
        parse(s.as_bytes(), Path::new("t.mtl"))
    }

    fn message(s: &str) -> String {
        parse_str(s).unwrap_err().to_string()
    }

    #[test]
    fn reads_each_block_as_written() {
        let lib = parse_str("# c\nKd 1 1 1\nnewmtl a\nKd 0.5\nKs 0.1 0.2 0.3 # comment\nTr 0.25\nTf 0.1 0.2 0.3\nillum 7\nnewmtl b\n").unwrap();
        assert_eq!(lib.len(), 2);
        assert_eq!(lib[0].kd, Some(Vec3::splat(0.5)));
        assert_eq!(lib[0].ks, Some(Vec3::new(0.1, 0.2, 0.3)));
        assert_eq!(lib[0].illum, Some(7));
        assert_eq!(lib[0].tr, Some(0.25));
        assert_eq!(lib[0].tf, Some(Vec3::new(0.1, 0.2, 0.3)));
        assert_eq!(
            lib[1],
            MtlMaterial {
                name: "b".into(),
                ..MtlMaterial::default()
            }
        );
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(
            message("newmtl a\nKd 0.5 0.5\n"),
            "t.mtl:2: Kd: expected 3 numbers (r g b) or 1, found 2"
        );
        assert_eq!(
            message("newmtl a\n\nNs zero\n"),
            "t.mtl:3: Ns: \"zero\" is not a number"
        );
        assert_eq!(
            message("newmtl a\nNs 0\n"),
            "t.mtl:2: Ns: must be > 0 (got 0)"
        );
        assert_eq!(
            message("newmtl a\nd 1.5\n"),
            "t.mtl:2: d: must be in [0, 1] (got 1.5)"
        );
        assert_eq!(
            message("newmtl a\nKd nan 0 0\n"),
            "t.mtl:2: Kd: \"nan\" is not a finite number"
        );
        assert_eq!(
            message("newmtl\n"),
            "t.mtl:1: newmtl: missing material name"
        );
        assert_eq!(
            message("newmtl a\nillum 12\n"),
            "t.mtl:2: illum: expected a model from 0 to 10, found \"12\""
        );
        assert_eq!(
            message("newmtl a\nmap_Kd -s 2 2 1 t.png\n"),
            "t.mtl:2: map_Kd: the option -s is not supported (name the file alone)"
        );
        // A missing texture is a warning: the material loads without it.
        let lib = parse_str("newmtl a\nmap_Kd nowhere.png\n").unwrap();
        assert_eq!(lib[0].kd_texture, None);
    }
}
