//! Where in the scene file: byte offsets to 1-based lines, and errors that name the
//! file, the line and the key path.

use crate::Error;
use std::fmt::Display;
use std::path::{Path, PathBuf};

/// The scene file: its name for errors, its directory for relative paths, its lines.
pub(super) struct Cx<'a> {
    file: &'a Path,
    pub(super) dir: PathBuf,
    line_starts: Vec<usize>,
}

impl<'a> Cx<'a> {
    pub(super) fn new(text: &str, file: &'a Path) -> Cx<'a> {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Cx {
            file,
            dir: file.parent().map(Path::to_path_buf).unwrap_or_default(),
            line_starts,
        }
    }

    /// 1-based line of a byte offset.
    pub(super) fn line(&self, offset: usize) -> usize {
        self.line_starts.partition_point(|&s| s <= offset)
    }

    pub(super) fn err(&self, line: usize, path: &str, message: impl Display) -> Error {
        Error::input(self.file, Some(line), format!("{path}: {message}"))
    }
}

/// The line of `span`, or `fallback` where the parser gave none.
pub(super) fn line_of(cx: &Cx, span: &Option<std::ops::Range<usize>>, fallback: usize) -> usize {
    span.as_ref().map_or(fallback, |s| cx.line(s.start))
}

/// The byte offset at which the text has more than `max` TOML values (a key's `=`, an
/// array's `[` or `,`), outside strings and comments; `None` when it has at most `max`.
/// The TOML tree keeps some 230 bytes a value with its spans and formatting: a 16 MiB file
/// of `foo = [0, 0, ...]`, 5.6 million values, took 1.3 GB to parse before its unknown key
/// could be refused. A pass over the bytes counts them first (`config::MAX_SCENE_VALUES`).
pub(super) fn too_many_values(text: &str, max: usize) -> Option<usize> {
    let b = text.as_bytes();
    let mut count = 0usize;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            q @ (b'"' | b'\'') => {
                let multi = b[i..].starts_with(if q == b'"' { b"\"\"\"" } else { b"'''" });
                i += if multi { 3 } else { 1 };
                while i < b.len() {
                    if q == b'"' && b[i] == b'\\' {
                        i += 2;
                        continue;
                    }
                    if b[i] == q {
                        if !multi {
                            break;
                        }
                        if b[i..].starts_with(&[q, q, q]) {
                            // A closing run may be up to five quotes (two belong to the string).
                            i += 3;
                            while i < b.len() && b[i] == q {
                                i += 1;
                            }
                            i -= 1;
                            break;
                        }
                    }
                    if !multi && b[i] == b'\n' {
                        break;
                    }
                    i += 1;
                }
            }
            b'=' | b',' | b'[' => {
                count += 1;
                if count > max {
                    return Some(i);
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::too_many_values;

    #[test]
    fn values_are_counted_outside_strings_and_comments() {
        let text = "a = [1, 2, 3] # x = [4, 5]\nb = \"=,[\" \nc = '''\n=,[\n'''\nd = \"\"\"q\\\"=\"\"\"\"\ne = 1\n";
        // a= [ , , | b= | c= | d= | e=  -> 8
        assert_eq!(too_many_values(text, 8), None);
        assert_eq!(too_many_values(text, 7), text.find("e =").map(|i| i + 2));
        assert_eq!(too_many_values("x = [0, 0, 0]", 3), Some(9));
    }
}
