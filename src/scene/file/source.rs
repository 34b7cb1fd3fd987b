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
