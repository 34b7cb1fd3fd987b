//! One value of the scene file, read as the type a key needs (numbers, whole numbers,
//! booleans, strings, names, vectors, colours, directions) and checked against its
//! range; every error names the value's key path and line.

use super::node::{Node, Value};
use super::source::{line_of, Cx};
use super::table::Tab;
use crate::{Error, Result};
use glam::Vec3;
use std::fmt::Display;
use std::str::FromStr;

/// One value being read.
pub(super) struct Field<'a> {
    pub(super) cx: &'a Cx<'a>,
    pub(super) path: String,
    pub(super) line: usize,
    pub(super) node: &'a Node,
}

impl<'a> Field<'a> {
    pub(super) fn err(&self, message: impl Display) -> Error {
        self.cx.err(self.line, &self.path, message)
    }

    pub(super) fn expected(&self, what: &str) -> Error {
        self.err(format!("expected {what}, found {}", self.node.value.kind()))
    }

    fn element(&self, i: usize, node: &'a Node) -> Field<'a> {
        Field {
            cx: self.cx,
            path: format!("{}[{i}]", self.path),
            line: line_of(self.cx, &node.span, self.line),
            node,
        }
    }

    pub(super) fn f32(&self) -> Result<f32> {
        let v = match self.node.value {
            Value::Int(i) => i as f64,
            Value::Float(f) => f,
            _ => return Err(self.expected("a number")),
        };
        let f = v as f32;
        if !f.is_finite() {
            return Err(self.err(format!("expected a finite number, found {v}")));
        }
        Ok(f)
    }

    pub(super) fn u32(&self) -> Result<u32> {
        match self.node.value {
            Value::Int(i) if i < 0 => {
                Err(self.err(format!("expected a whole number >= 0, found {i}")))
            }
            Value::Int(i) => u32::try_from(i).map_err(|_| self.err(format!("{i} is too large"))),
            _ => Err(self.expected("a whole number")),
        }
    }

    pub(super) fn bool(&self) -> Result<bool> {
        match self.node.value {
            Value::Bool(b) => Ok(b),
            _ => Err(self.expected("true or false")),
        }
    }

    pub(super) fn str(&self) -> Result<&'a str> {
        match &self.node.value {
            Value::Str(s) => Ok(s),
            _ => Err(self.expected("a string")),
        }
    }

    pub(super) fn name<T: FromStr<Err = String>>(&self) -> Result<T> {
        self.str()?.parse().map_err(|e: String| self.err(e))
    }

    pub(super) fn floats<const N: usize>(&self) -> Result<[f32; N]> {
        let what = format!("an array of {N} numbers");
        let Value::Array(items) = &self.node.value else {
            return Err(self.expected(&what));
        };
        if items.len() != N {
            return Err(self.err(format!("expected {what}, found {} elements", items.len())));
        }
        let mut out = [0.0; N];
        for (i, (o, item)) in out.iter_mut().zip(items).enumerate() {
            *o = self.element(i, item).f32()?;
        }
        Ok(out)
    }

    pub(super) fn vec3(&self) -> Result<Vec3> {
        self.floats::<3>().map(Vec3::from_array)
    }

    /// A colour: [r, g, b] or one number for grey.
    pub(super) fn colour(&self) -> Result<Vec3> {
        match self.node.value {
            Value::Int(_) | Value::Float(_) => self.f32().map(Vec3::splat),
            Value::Array(_) => self.vec3(),
            _ => Err(self.expected("[r, g, b] or a number")),
        }
    }

    pub(super) fn direction(&self) -> Result<Vec3> {
        let v = self.vec3()?;
        let n = v.normalize_or_zero();
        if n == Vec3::ZERO || !n.is_finite() {
            return Err(self.err("zero-length vector (a direction is needed)"));
        }
        Ok(n)
    }

    /// Checks `ok(v)`; the error says "must be {rule} (got v)".
    pub(super) fn check<T: Display + Copy>(&self, v: T, ok: bool, rule: impl Display) -> Result<T> {
        if ok {
            Ok(v)
        } else {
            Err(self.err(format!("must be {rule} (got {v})")))
        }
    }
}

/// `t.key` checked by `ok` ("must be {rule}"), or `default` where it is absent.
pub(super) fn tab_f32(
    t: &Tab,
    key: &str,
    default: f32,
    ok: impl Fn(f32) -> bool,
    rule: &str,
) -> Result<f32> {
    match t.get(key) {
        Some(f) => {
            let v = f.f32()?;
            f.check(v, ok(v), rule)
        }
        None => Ok(default),
    }
}

/// `t.key` as a whole number checked by `ok`, or `default` where it is absent.
pub(super) fn tab_u32(
    t: &Tab,
    key: &str,
    default: u32,
    ok: impl Fn(u32) -> bool,
    rule: &str,
) -> Result<u32> {
    match t.get(key) {
        Some(f) => {
            let v = f.u32()?;
            f.check(v, ok(v), rule)
        }
        None => Ok(default),
    }
}
