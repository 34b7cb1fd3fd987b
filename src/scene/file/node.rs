//! A TOML document as a tree that remembers where every key and value came from.
//!
//! `toml::Spanned<T>` fails on values the parser has no span for (implicit tables such as
//! `render` in `render.width = 800`), so this module speaks the `Spanned` protocol of
//! toml 0.8 itself and falls back to "no span" instead of failing. The names below are
//! `serde_spanned::__unstable` of serde_spanned 0.6 (toml 0.8); `tests::spans_are_seen`
//! fails if they ever change.

use serde::de::{self, Deserialize, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::ops::Range;

const SPANNED_NAME: &str = "$__serde_spanned_private_Spanned";
const SPANNED_START: &str = "$__serde_spanned_private_start";
const SPANNED_END: &str = "$__serde_spanned_private_end";
const SPANNED_VALUE: &str = "$__serde_spanned_private_value";
const SPANNED_FIELDS: &[&str] = &[SPANNED_START, SPANNED_END, SPANNED_VALUE];
/// toml_datetime's marker key: a datetime arrives as a one-entry map.
const DATETIME_KEY: &str = "$__toml_private_datetime";

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Byte range in the document; `None` where the parser has none (implicit tables).
    pub span: Option<Range<usize>>,
    pub value: Value,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
    Datetime,
    Array(Vec<Node>),
    /// In document order.
    Table(Vec<(Key, Node)>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    pub name: String,
    pub span: Option<Range<usize>>,
}

impl Value {
    /// "a string", "an integer", ... for error messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Str(_) => "a string",
            Value::Int(_) => "an integer",
            Value::Float(_) => "a float",
            Value::Bool(_) => "a boolean",
            Value::Datetime => "a date-time",
            Value::Array(_) => "an array",
            Value::Table(_) => "a table",
        }
    }
}

/// Parses a whole document; `Err` is toml's error (syntax, duplicate keys) with its span.
pub fn parse_document(text: &str) -> Result<Node, toml::de::Error> {
    toml::from_str(text)
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Node, D::Error> {
        d.deserialize_struct(SPANNED_NAME, SPANNED_FIELDS, NodeVisitor { spanned: true })
    }
}

/// A value inside the `Spanned` protocol: must not ask for a span again.
struct Bare(Node);

impl<'de> Deserialize<'de> for Bare {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Bare, D::Error> {
        d.deserialize_any(NodeVisitor { spanned: false }).map(Bare)
    }
}

struct NodeVisitor {
    spanned: bool,
}

fn bare(value: Value) -> Node {
    Node { span: None, value }
}

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = Node;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a TOML value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Node, E> {
        Ok(bare(Value::Bool(v)))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Node, E> {
        Ok(bare(Value::Int(v)))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Node, E> {
        i64::try_from(v)
            .map(|v| bare(Value::Int(v)))
            .map_err(|_| E::custom("integer out of range"))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Node, E> {
        Ok(bare(Value::Float(v)))
    }
    fn visit_str<E>(self, v: &str) -> Result<Node, E> {
        Ok(bare(Value::Str(v.to_owned())))
    }
    fn visit_string<E>(self, v: String) -> Result<Node, E> {
        Ok(bare(Value::Str(v)))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element::<Node>()? {
            items.push(item);
        }
        Ok(bare(Value::Array(items)))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
        let Some(first) = map.next_key::<Key>()? else {
            return Ok(bare(Value::Table(Vec::new())));
        };
        if self.spanned && first.name == SPANNED_START {
            let start: usize = map.next_value()?;
            let _: Option<Key> = map.next_key()?;
            let end: usize = map.next_value()?;
            let _: Option<Key> = map.next_key()?;
            let Bare(mut node) = map.next_value()?;
            node.span = Some(start..end);
            return Ok(node);
        }
        if first.name == DATETIME_KEY {
            let _: IgnoredAny = map.next_value()?;
            return Ok(bare(Value::Datetime));
        }
        let mut entries = vec![(first, map.next_value::<Node>()?)];
        while let Some(key) = map.next_key::<Key>()? {
            let value = map.next_value::<Node>()?;
            entries.push((key, value));
        }
        Ok(bare(Value::Table(entries)))
    }
}

impl<'de> Deserialize<'de> for Key {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Key, D::Error> {
        d.deserialize_struct(SPANNED_NAME, SPANNED_FIELDS, KeyVisitor)
    }
}

struct KeyVisitor;

impl<'de> Visitor<'de> for KeyVisitor {
    type Value = Key;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a TOML key")
    }

    fn visit_str<E>(self, v: &str) -> Result<Key, E> {
        Ok(Key {
            name: v.to_owned(),
            span: None,
        })
    }
    fn visit_string<E>(self, v: String) -> Result<Key, E> {
        Ok(Key {
            name: v,
            span: None,
        })
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Key, A::Error> {
        let _: Option<String> = map.next_key()?;
        let start: usize = map.next_value()?;
        let _: Option<String> = map.next_key()?;
        let end: usize = map.next_value()?;
        let _: Option<String> = map.next_key()?;
        let name: String = map.next_value()?;
        Ok(Key {
            name,
            span: Some(start..end),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(n: &Node) -> &[(Key, Node)] {
        match &n.value {
            Value::Table(t) => t,
            v => panic!("not a table: {v:?}"),
        }
    }

    #[test]
    fn spans_are_seen() {
        let text = "[render]\nwidth = 800\n\n[[light]]\nkind = \"spot\"\n";
        let doc = parse_document(text).unwrap();
        let root = table(&doc);
        assert_eq!(root[0].0.name, "render");
        let render = table(&root[0].1);
        let (k, v) = &render[0];
        assert_eq!(&text[k.span.clone().unwrap()], "width");
        assert_eq!(&text[v.span.clone().unwrap()], "800");
        assert_eq!(v.value, Value::Int(800));
        let Value::Array(lights) = &root[1].1.value else {
            panic!()
        };
        let (k, v) = &table(&lights[0])[0];
        assert_eq!(&text[k.span.clone().unwrap()], "kind");
        assert_eq!(v.value, Value::Str("spot".into()));
    }

    #[test]
    fn implicit_tables_and_datetimes_do_not_fail() {
        let doc = parse_document("render.width = 3\nwhen = 1979-05-27\n").unwrap();
        let root = table(&doc);
        assert_eq!(table(&root[0].1)[0].1.value, Value::Int(3));
        assert_eq!(root[1].1.value, Value::Datetime);
    }
}
