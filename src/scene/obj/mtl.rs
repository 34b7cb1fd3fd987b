//! MTL files: checked line by line (so every error names its line), then handed to
//! tobj in a normalised form that tobj can neither panic on nor misread.
//!
//! tobj panics on a colour with two numbers and rejects trailing comments, the MTL
//! one-number grey form `Kd 0.5` and texture options; `Tr` and `Tf` arrive only as
//! strings in `unknown_param`. This pass reads those itself and rewrites each line
//! into the form tobj reads (one output line per input line, so line numbers hold).

use super::finite_number;
use crate::{Error, Result};
use glam::Vec3;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// What the MTL says beyond tobj's `Material`, per material in file order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Extra {
    pub name: String,
    /// `Tr`: transmission, used when `d` is absent.
    pub tr: Option<f32>,
    /// `Tf`: the filter colour O_t.
    pub tf: Option<Vec3>,
    /// `map_Kd`, resolved against the MTL's directory.
    pub kd_texture: Option<PathBuf>,
}

/// A parsed MTL: tobj's result and, index for index, the [`Extra`]s.
#[derive(Clone, Debug, Default)]
pub struct MtlLib {
    pub materials: Vec<tobj::Material>,
    pub names: HashMap<String, usize>,
    pub extras: Vec<Extra>,
}

impl MtlLib {
    /// Appends `other`'s materials; its names win, as in tobj's merge.
    pub fn append(&mut self, other: MtlLib) {
        let base = self.materials.len();
        self.names
            .extend(other.names.into_iter().map(|(k, i)| (k, i + base)));
        self.materials.extend(other.materials);
        self.extras.extend(other.extras);
    }
}

/// The statements whose arguments are numbers: a trailing `# comment` is dropped.
const COLOURS: &[&str] = &["Ka", "Kd", "Ks", "Ke", "Tf"];

pub fn parse(bytes: &[u8], path: &Path) -> Result<MtlLib> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let err = |line: usize, msg: String| Error::input(path, Some(line), msg);
    let mut out = String::with_capacity(bytes.len() + 64);
    let mut extras: Vec<Extra> = Vec::new();

    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_no = i + 1;
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        let line = std::str::from_utf8(raw).map_err(|_| err(line_no, "not UTF-8 text".into()))?;
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else {
            out.push('\n');
            continue;
        };
        if key.starts_with('#') {
            out.push('\n');
            continue;
        }
        // The arguments of number statements, with a trailing comment removed.
        let numbers_text = line.split('#').next().unwrap_or("");
        let args: Vec<&str> = numbers_text.split_whitespace().skip(1).collect();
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
        let current = extras.last_mut();

        let canonical: String = match key {
            "newmtl" => {
                if rest.is_empty() {
                    return Err(err(line_no, "newmtl: missing material name".into()));
                }
                extras.push(Extra {
                    name: rest.to_owned(),
                    ..Extra::default()
                });
                format!("newmtl {rest}")
            }
            k if COLOURS.contains(&k) => {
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
                if key == "Tf" {
                    if rgb.max_element() > 1.0 {
                        return Err(err(
                            line_no,
                            format!(
                                "Tf: components must be in [0, 1] (got {} {} {})",
                                rgb.x, rgb.y, rgb.z
                            ),
                        ));
                    }
                    if let Some(m) = current {
                        m.tf = Some(rgb);
                    }
                }
                format!("{key} {} {} {}", rgb.x, rgb.y, rgb.z)
            }
            "Ns" | "Ni" => format!("{key} {}", one(Some(0.0), false)?),
            "d" => {
                if args.first() == Some(&"-halo") {
                    return Err(err(line_no, "d: -halo is not supported".into()));
                }
                format!("d {}", one(None, true)?)
            }
            "Tr" => {
                let v = one(None, true)?;
                if let Some(m) = current {
                    m.tr = Some(v);
                }
                format!("Tr {v}")
            }
            "illum" => {
                let [s] = args[..] else {
                    return Err(err(
                        line_no,
                        format!("illum: expected one number, found {}", args.len()),
                    ));
                };
                match s.parse::<u8>() {
                    Ok(v) if v <= 10 => format!("illum {v}"),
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
                // Options (`-s 1 1 1 file.png`) precede the file name; a name without
                // options may contain spaces.
                let file = if rest.starts_with('-') {
                    rest.split_whitespace().last().unwrap_or("")
                } else {
                    rest
                };
                if file.is_empty() || file.starts_with('-') {
                    return Err(err(line_no, "map_Kd: missing file name".into()));
                }
                let resolved = dir.join(file);
                // A texture that cannot be read is lost, not the material (a warning).
                let readable = match std::fs::metadata(&resolved) {
                    Ok(m) if m.is_file() => Ok(()),
                    Ok(_) => Err("is not a file".to_string()),
                    Err(e) => Err(format!("cannot be read: {e}")),
                };
                match readable {
                    Ok(()) => {
                        if let Some(m) = current {
                            m.kd_texture = Some(resolved);
                        }
                    }
                    Err(why) => log::warn!(
                        "{}:{line_no}: map_Kd: \"{}\" {why}; the material keeps its kd alone",
                        path.display(),
                        resolved.display()
                    ),
                }
                format!("map_Kd {file}")
            }
            // tobj fails on the other maps without a file name; senka does not use them.
            k if k.starts_with("map_")
                || k == "bump"
                || k == "disp"
                || k == "decal"
                || k == "refl" =>
            {
                if rest.is_empty() {
                    String::new()
                } else {
                    line.to_owned()
                }
            }
            _ => line.to_owned(),
        };
        out.push_str(&canonical);
        out.push('\n');
    }

    let (materials, names) = tobj::load_mtl_buf(&mut std::io::Cursor::new(out.as_bytes()))
        .map_err(|e| {
            Error::input(
                path,
                None,
                format!("tobj could not read the normalised MTL: {e}"),
            )
        })?;
    if materials.len() != extras.len() {
        return Err(Error::input(
            path,
            None,
            format!(
                "tobj read {} materials, senka {}",
                materials.len(),
                extras.len()
            ),
        ));
    }
    Ok(MtlLib {
        materials,
        names: names.into_iter().collect(),
        extras,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(s: &str) -> Result<MtlLib> {
        parse(s.as_bytes(), Path::new("t.mtl"))
    }

    fn message(s: &str) -> String {
        parse_str(s).unwrap_err().to_string()
    }

    #[test]
    fn reads_what_tobj_reads_and_tr_tf_itself() {
        let lib = parse_str("# c\nnewmtl a\nKd 0.5\nKs 0.1 0.2 0.3 # comment\nTr 0.25\nTf 0.1 0.2 0.3\nillum 7\nnewmtl b\n").unwrap();
        assert_eq!(lib.materials.len(), 2);
        assert_eq!(lib.materials[0].diffuse, Some([0.5; 3]));
        assert_eq!(lib.materials[0].specular, Some([0.1, 0.2, 0.3]));
        assert_eq!(lib.materials[0].illumination_model, Some(7));
        assert_eq!(lib.extras[0].tr, Some(0.25));
        assert_eq!(lib.extras[0].tf, Some(Vec3::new(0.1, 0.2, 0.3)));
        assert_eq!(
            lib.extras[1],
            Extra {
                name: "b".into(),
                ..Extra::default()
            }
        );
        assert_eq!(lib.names["b"], 1);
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
        // A missing texture is a warning: the material loads without it.
        let lib = parse_str("newmtl a\nmap_Kd nowhere.png\n").unwrap();
        assert_eq!(lib.extras[0].kd_texture, None);
    }
}
