//! The columns of a row of `records.csv` or `table2.csv`: a struct's fields in order, with those of
//! a `#[serde(flatten)]`ed field (a record's [`crate::Outcome`]) in its place. serde hands a
//! struct with a flattened field to the serializer as a map, which the csv crate does not write,
//! so [`to_csv`](super::to_csv) takes each row apart here into named cells, formatted as the csv
//! crate formats them.

use serde::ser::{self, Impossible, Serialize};
use std::fmt;

/// Why a value is not a row of named cells (a sequence, or a struct inside a field that is not
/// flattened).
#[derive(Debug)]
pub(crate) struct ColumnError(String);

impl fmt::Display for ColumnError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ColumnError {}

impl ser::Error for ColumnError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        ColumnError(msg.to_string())
    }
}

/// The named cells of a struct (or map) in the order serde gives them.
pub(crate) fn columns<T: Serialize + ?Sized>(
    row: &T,
) -> Result<Vec<(String, String)>, ColumnError> {
    match row.serialize(Value)? {
        Node::Fields(fields) => Ok(fields),
        Node::Cell(_) => Err(ColumnError("a row must be a struct".into())),
    }
}

/// What a value serialized to: one cell's text, or the named cells of a struct or map.
enum Node {
    Cell(String),
    Fields(Vec<(String, String)>),
}

/// Serializes a value to a [`Node`].
struct Value;

/// The fields of a struct or map being collected; `key` is a map's key waiting for its value.
struct Fields {
    fields: Vec<(String, String)>,
    key: Option<String>,
}

impl Fields {
    fn push(&mut self, name: String, value: &(impl Serialize + ?Sized)) -> Result<(), ColumnError> {
        match value.serialize(Value)? {
            Node::Cell(cell) => {
                self.fields.push((name, cell));
                Ok(())
            }
            Node::Fields(_) => Err(ColumnError(format!(
                "`{name}` holds a struct: a column holds one value (flatten the struct's fields)"
            ))),
        }
    }
}

fn cell(text: impl ToString) -> Result<Node, ColumnError> {
    Ok(Node::Cell(text.to_string()))
}

fn unsupported(what: &str) -> ColumnError {
    ColumnError(format!("a column cannot hold {what}"))
}

impl ser::Serializer for Value {
    type Ok = Node;
    type Error = ColumnError;
    type SerializeSeq = Impossible<Node, ColumnError>;
    type SerializeTuple = Impossible<Node, ColumnError>;
    type SerializeTupleStruct = Impossible<Node, ColumnError>;
    type SerializeTupleVariant = Impossible<Node, ColumnError>;
    type SerializeMap = Fields;
    type SerializeStruct = Fields;
    type SerializeStructVariant = Impossible<Node, ColumnError>;

    fn serialize_bool(self, v: bool) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_i8(self, v: i8) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_i16(self, v: i16) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_i32(self, v: i32) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_i64(self, v: i64) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_i128(self, v: i128) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_u8(self, v: u8) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_u16(self, v: u16) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_u32(self, v: u32) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_u64(self, v: u64) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_u128(self, v: u128) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_f32(self, v: f32) -> Result<Node, ColumnError> {
        cell(ryu::Buffer::new().format(v))
    }
    fn serialize_f64(self, v: f64) -> Result<Node, ColumnError> {
        cell(ryu::Buffer::new().format(v))
    }
    fn serialize_char(self, v: char) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_str(self, v: &str) -> Result<Node, ColumnError> {
        cell(v)
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<Node, ColumnError> {
        Err(unsupported("bytes"))
    }
    fn serialize_none(self) -> Result<Node, ColumnError> {
        cell("")
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<Node, ColumnError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<Node, ColumnError> {
        cell("")
    }
    fn serialize_unit_struct(self, name: &'static str) -> Result<Node, ColumnError> {
        cell(name)
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<Node, ColumnError> {
        cell(variant)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<Node, ColumnError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Node, ColumnError> {
        Err(unsupported("an enum variant with data"))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, ColumnError> {
        Err(unsupported("a sequence"))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, ColumnError> {
        Err(unsupported("a tuple"))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, ColumnError> {
        Err(unsupported("a tuple struct"))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, ColumnError> {
        Err(unsupported("an enum variant with data"))
    }
    fn serialize_map(self, len: Option<usize>) -> Result<Fields, ColumnError> {
        Ok(Fields {
            fields: Vec::with_capacity(len.unwrap_or(0)),
            key: None,
        })
    }
    fn serialize_struct(self, _: &'static str, len: usize) -> Result<Fields, ColumnError> {
        self.serialize_map(Some(len))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, ColumnError> {
        Err(unsupported("an enum variant with data"))
    }
}

impl ser::SerializeStruct for Fields {
    type Ok = Node;
    type Error = ColumnError;

    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), ColumnError> {
        self.push(key.to_string(), value)
    }

    fn end(self) -> Result<Node, ColumnError> {
        Ok(Node::Fields(self.fields))
    }
}

impl ser::SerializeMap for Fields {
    type Ok = Node;
    type Error = ColumnError;

    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), ColumnError> {
        match key.serialize(Value)? {
            Node::Cell(name) => {
                self.key = Some(name);
                Ok(())
            }
            Node::Fields(_) => Err(unsupported("a struct as a name")),
        }
    }

    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), ColumnError> {
        let name = self
            .key
            .take()
            .ok_or_else(|| ColumnError("a map's value without its key".into()))?;
        self.push(name, value)
    }

    fn end(self) -> Result<Node, ColumnError> {
        Ok(Node::Fields(self.fields))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize)]
    struct Inner {
        b: f64,
        c: Option<u32>,
    }

    #[derive(Serialize)]
    struct Row {
        a: &'static str,
        #[serde(flatten)]
        inner: Inner,
        d: f64,
    }

    #[test]
    fn a_flattened_struct_gives_its_columns_in_its_place() {
        let row = Row {
            a: "x",
            inner: Inner { b: 1e-15, c: None },
            d: f64::NAN,
        };
        let cols = columns(&row).unwrap();
        let names: Vec<&str> = cols.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["a", "b", "c", "d"]);
        let texts: Vec<&str> = cols.iter().map(|(_, c)| c.as_str()).collect();
        assert_eq!(texts, ["x", "1e-15", "", "NaN"]);
    }

    #[test]
    fn a_struct_in_a_column_or_a_sequence_is_refused() {
        #[derive(Serialize)]
        struct Nested {
            inner: Inner,
        }
        let nested = Nested {
            inner: Inner { b: 1.0, c: Some(2) },
        };
        assert!(
            columns(&nested)
                .unwrap_err()
                .to_string()
                .contains("`inner`")
        );
        assert!(columns(&vec![1, 2]).is_err());
        assert!(columns(&3.0).is_err());
    }

    #[test]
    fn rows_are_written_as_the_csv_crate_writes_their_flat_equivalent() {
        #[derive(Serialize)]
        struct Plain {
            method: crate::Method,
            text: &'static str,
            flag: bool,
            count: u32,
            index: usize,
            offset: i64,
            missing: Option<f64>,
            present: Option<u32>,
        }
        #[derive(Serialize)]
        struct Row {
            #[serde(flatten)]
            plain: Plain,
            tiny: f64,
            third: f64,
            whole: f64,
            nan: f64,
            infinite: f64,
        }
        let plain = |method| Plain {
            method,
            text: "a, \"quoted\" text",
            flag: true,
            count: 7,
            index: 12,
            offset: -3,
            missing: None,
            present: Some(4),
        };
        #[derive(Serialize)]
        struct Flat {
            method: crate::Method,
            text: &'static str,
            flag: bool,
            count: u32,
            index: usize,
            offset: i64,
            missing: Option<f64>,
            present: Option<u32>,
            tiny: f64,
            third: f64,
            whole: f64,
            nan: f64,
            infinite: f64,
        }
        let rows = [crate::Method::PSC_ANN, crate::Method::Conventional].map(|method| Row {
            plain: plain(method),
            tiny: 1e-15,
            third: -1.0 / 3.0,
            whole: 20.0,
            nan: f64::NAN,
            infinite: f64::NEG_INFINITY,
        });
        let flat = rows.each_ref().map(|r| Flat {
            method: r.plain.method,
            text: r.plain.text,
            flag: r.plain.flag,
            count: r.plain.count,
            index: r.plain.index,
            offset: r.plain.offset,
            missing: r.plain.missing,
            present: r.plain.present,
            tiny: r.tiny,
            third: r.third,
            whole: r.whole,
            nan: r.nan,
            infinite: r.infinite,
        });
        let mut writer = csv::Writer::from_writer(Vec::new());
        for row in &flat {
            writer.serialize(row).unwrap();
        }
        let expected = String::from_utf8(writer.into_inner().unwrap()).unwrap();
        assert_eq!(super::super::to_csv(&rows).unwrap(), expected);
        assert_eq!(super::super::to_csv(&flat).unwrap(), expected);
    }
}
