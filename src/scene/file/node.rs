//! A TOML document as a tree that remembers where every key and value came from, built
//! from toml_edit's parsed document (its public spans): every key and value has a byte
//! range, tables written as `[name]` and arrays of tables too; implicit tables (`render` in
//! `render.width = 800`) have none.

use std::ops::Range;
use toml_edit::{ImDocument, Item, Table, Value as Edit};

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

/// Parses a whole document; `Err` is toml_edit's error (syntax, duplicate keys) with its
/// span.
pub fn parse_document(text: &str) -> Result<Node, toml_edit::TomlError> {
    let doc = ImDocument::parse(text)?;
    Ok(table(doc.as_table()))
}

fn table(t: &Table) -> Node {
    let entries = t
        .iter()
        .map(|(name, item)| {
            let key = t.key(name).and_then(|k| k.span());
            (
                Key {
                    name: name.to_string(),
                    span: key,
                },
                self::item(item),
            )
        })
        .collect();
    Node {
        span: t.span(),
        value: Value::Table(entries),
    }
}

fn item(i: &Item) -> Node {
    match i {
        Item::Value(v) => value(v),
        Item::Table(t) => table(t),
        Item::ArrayOfTables(a) => Node {
            span: a.span(),
            value: Value::Array(a.iter().map(table).collect()),
        },
        // The parser makes no `None` items; an empty table stands for one.
        Item::None => Node {
            span: None,
            value: Value::Table(vec![]),
        },
    }
}

fn value(v: &Edit) -> Node {
    let value = match v {
        Edit::String(s) => Value::Str(s.value().clone()),
        Edit::Integer(n) => Value::Int(*n.value()),
        Edit::Float(f) => Value::Float(*f.value()),
        Edit::Boolean(b) => Value::Bool(*b.value()),
        Edit::Datetime(_) => Value::Datetime,
        Edit::Array(a) => Value::Array(a.iter().map(value).collect()),
        Edit::InlineTable(t) => Value::Table(
            t.iter()
                .map(|(name, v)| {
                    let span = t.key(name).and_then(|k| k.span());
                    (
                        Key {
                            name: name.to_string(),
                            span,
                        },
                        value(v),
                    )
                })
                .collect(),
        ),
    };
    Node {
        span: v.span(),
        value,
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
