//! A table of the scene file: its key path (`light[1].attenuation`), the line its errors
//! point at, unknown keys rejected with a "did you mean", and its entries read as
//! [`Field`]s.

use super::field::Field;
use super::node::{Key, Node, Value};
use super::source::{line_of, Cx};
use crate::scene::names::one_of;
use crate::{Error, Result};
use glam::Vec3;
use std::fmt::Display;
use std::str::FromStr;

/// A table being read: its key path, the line errors about it point at, its entries.
pub(super) struct Tab<'a> {
    pub(super) cx: &'a Cx<'a>,
    path: String,
    pub(super) line: usize,
    entries: &'a [(Key, Node)],
}

impl<'a> Tab<'a> {
    /// `node` as a table whose keys must be among `allowed`.
    pub(super) fn new(
        cx: &'a Cx<'a>,
        path: String,
        node: &'a Node,
        fallback_line: usize,
        allowed: &[&str],
    ) -> Result<Tab<'a>> {
        let line = line_of(cx, &node.span, fallback_line);
        let Value::Table(entries) = &node.value else {
            return Err(cx.err(
                line,
                &path,
                format!("expected a table, found {}", node.value.kind()),
            ));
        };
        let tab = Tab {
            cx,
            path,
            line,
            entries,
        };
        for (key, _) in entries {
            if !allowed.contains(&key.name.as_str()) {
                let near = allowed
                    .iter()
                    .copied()
                    .filter(|a| distance(a, &key.name) <= 2)
                    .min_by_key(|a| distance(a, &key.name));
                let hint = match near {
                    Some(n) => format!("did you mean {n}?"),
                    None => format!("expected {}", one_of(allowed)),
                };
                return Err(cx.err(
                    line_of(cx, &key.span, tab.line),
                    &tab.child(&key.name),
                    format!("unknown key ({hint})"),
                ));
            }
        }
        Ok(tab)
    }

    fn child(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    pub(super) fn get(&self, key: &str) -> Option<Field<'a>> {
        self.entries
            .iter()
            .find(|(k, _)| k.name == key)
            .map(|(k, v)| {
                let key_line = line_of(self.cx, &k.span, self.line);
                Field {
                    cx: self.cx,
                    path: self.child(key),
                    line: line_of(self.cx, &v.span, key_line),
                    node: v,
                }
            })
    }

    pub(super) fn required(&self, key: &str, what: &str) -> Result<Field<'a>> {
        self.get(key).ok_or_else(|| self.missing(key, what))
    }

    /// `{path}.{key}: missing ({what})`, at the table's line.
    pub(super) fn missing(&self, key: &str, what: &str) -> Error {
        self.cx
            .err(self.line, &self.child(key), format!("missing ({what})"))
    }

    pub(super) fn sub(&self, key: &str, allowed: &[&str]) -> Result<Option<Tab<'a>>> {
        self.get(key)
            .map(|f| Tab::new(self.cx, f.path, f.node, f.line, allowed))
            .transpose()
    }

    /// `[[key]]`: the array of tables under `key`.
    pub(super) fn array_of_tables(&self, key: &str, allowed: &[&str]) -> Result<Vec<Tab<'a>>> {
        let Some(f) = self.get(key) else {
            return Ok(Vec::new());
        };
        let Value::Array(items) = &f.node.value else {
            return Err(f.err(format!(
                "expected [[{key}]] tables, found {}",
                f.node.value.kind()
            )));
        };
        items
            .iter()
            .enumerate()
            .map(|(i, item)| Tab::new(self.cx, format!("{key}[{i}]"), item, f.line, allowed))
            .collect()
    }

    pub(super) fn err(&self, message: impl Display) -> Error {
        self.cx.err(self.line, &self.path, message)
    }

    // Optional values of each type.
    pub(super) fn f32(&self, key: &str) -> Result<Option<f32>> {
        self.get(key).map(|f| f.f32()).transpose()
    }
    pub(super) fn bool(&self, key: &str) -> Result<Option<bool>> {
        self.get(key).map(|f| f.bool()).transpose()
    }
    pub(super) fn vec3(&self, key: &str) -> Result<Option<Vec3>> {
        self.get(key).map(|f| f.vec3()).transpose()
    }
    pub(super) fn colour(&self, key: &str) -> Result<Option<Vec3>> {
        self.get(key).map(|f| f.colour()).transpose()
    }
    pub(super) fn name<T: FromStr<Err = String>>(&self, key: &str) -> Result<Option<T>> {
        self.get(key).map(|f| f.name()).transpose()
    }
    /// A unit direction (normalised here; zero length is an error).
    pub(super) fn direction(&self, key: &str) -> Result<Option<Vec3>> {
        self.get(key).map(|f| f.direction()).transpose()
    }
}

/// Edit distance, for "did you mean".
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_counts_edits() {
        assert_eq!(distance("widht", "width"), 2);
        assert_eq!(distance("kind", "kind"), 0);
        assert_eq!(distance("", "abc"), 3);
    }
}
