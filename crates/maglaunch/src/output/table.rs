//! The runs table of a batch (one row per run: its index, its inputs, then its metrics) and
//! its two file forms, `runs.csv` and `runs.parquet`.
//!
//! Columns are typed: the run index (64-bit integer, never missing), numbers (64-bit floats;
//! a missing value, e.g. the separation time of a run that never separated, is an empty CSV
//! cell and a Parquet null, never a NaN) and text (status, event names, choices). Units are
//! in the column names (`sep_airspeed_m_s`), as in `timeseries.csv`. Parquet files are
//! written with Snappy compression (pure Rust), one row group, a fixed `created_by` and the
//! batch's description in the file's key-value metadata, so that the same table always
//! gives the same bytes: a merged sharded run is bit-identical to an unsharded one. The file
//! also carries its Arrow schema (`arrow_schema`), so that Arrow readers (pandas, polars,
//! MATLAB) see each column's unit in its field metadata.

use super::arrow_schema::{base64, schema_message, FieldSpec, FieldType};
use parquet::basic::{Compression, LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::record::Field;
use parquet::schema::types::Type;
use std::io::{self, Write};
use std::sync::Arc;

/// The metadata key of a table's units: a JSON map from column name to unit, the one place
/// a column's unit is declared (a column it does not name is not a quantity).
pub const UNITS_KEY: &str = "maglaunch.units";

/// The [`UNITS_KEY`] metadata entry declaring each named column's unit.
pub fn units_entry<'a>(units: impl IntoIterator<Item = (String, &'a str)>) -> (String, String) {
    let map: serde_json::Map<String, serde_json::Value> =
        units.into_iter().map(|(c, u)| (c, u.into())).collect();
    (UNITS_KEY.to_owned(), serde_json::Value::Object(map).to_string())
}

/// The file metadata key of the Arrow schema (written on every write, dropped on reading).
const ARROW_SCHEMA: &str = "ARROW:schema";

/// One column's values.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    Int(Vec<i64>),
    Float(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
}

impl Values {
    pub fn len(&self) -> usize {
        match self {
            Values::Int(v) => v.len(),
            Values::Float(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// An empty column of the same type.
    fn empty_like(&self) -> Self {
        match self {
            Values::Int(_) => Values::Int(Vec::new()),
            Values::Float(_) => Values::Float(Vec::new()),
            Values::Text(_) => Values::Text(Vec::new()),
        }
    }

    /// Appends row `i` of `other` (a column of the same type).
    fn push_from(&mut self, other: &Values, i: usize) {
        match (self, other) {
            (Values::Int(a), Values::Int(b)) => a.push(b[i]),
            (Values::Float(a), Values::Float(b)) => a.push(b[i]),
            (Values::Text(a), Values::Text(b)) => a.push(b[i].clone()),
            _ => unreachable!("columns are appended to columns of their own type"),
        }
    }

    /// The numbers of a float column (`None` for other types).
    pub fn floats(&self) -> Option<&[Option<f64>]> {
        match self {
            Values::Float(v) => Some(v),
            _ => None,
        }
    }

    /// The numbers of a float or whole-number column (`None` for text).
    pub fn numbers(&self) -> Option<Vec<Option<f64>>> {
        match self {
            Values::Float(v) => Some(v.clone()),
            Values::Int(v) => Some(v.iter().map(|x| Some(*x as f64)).collect()),
            Values::Text(_) => None,
        }
    }

    fn cell(&self, i: usize, num: &mut zmij::Buffer) -> String {
        match self {
            Values::Int(v) => v[i].to_string(),
            Values::Float(v) => {
                v[i].map_or_else(String::new, |x| crate::output::format_number(num, x).to_owned())
            }
            Values::Text(v) => v[i].clone().unwrap_or_default(),
        }
    }
}

/// A named column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub values: Values,
}

/// A table of equally long columns, with a description (key-value pairs) of what made it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub columns: Vec<Column>,
    pub metadata: Vec<(String, String)>,
}

#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error(transparent)]
    Io(#[from] io::Error),
    #[error("parquet: {0}")]
    Parquet(#[from] parquet::errors::ParquetError),
    #[error("csv: {0}")]
    Csv(#[from] csv::Error),
    #[error("{0}")]
    Shape(String),
}

impl Table {
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    pub fn column(&self, name: &str) -> Option<&Values> {
        self.columns.iter().find(|c| c.name == name).map(|c| &c.values)
    }

    pub fn meta(&self, key: &str) -> Option<&str> {
        self.metadata.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// The rows at `order` (indices into this table), in that order.
    pub fn take(&self, order: &[usize]) -> Table {
        let columns = self
            .columns
            .iter()
            .map(|c| {
                let mut values = c.values.empty_like();
                for &i in order {
                    values.push_from(&c.values, i);
                }
                Column { name: c.name.clone(), values }
            })
            .collect();
        Table { columns, metadata: self.metadata.clone() }
    }

    /// `other`'s rows after this table's (same columns, same types, in the same order).
    pub fn append(&mut self, other: &Table) -> Result<(), TableError> {
        let names = |t: &Table| t.columns.iter().map(|c| c.name.clone()).collect::<Vec<_>>();
        if names(self) != names(other) {
            return Err(TableError::Shape(format!(
                "the tables' columns differ: {:?} and {:?}",
                names(self),
                names(other)
            )));
        }
        for (a, b) in self.columns.iter_mut().zip(&other.columns) {
            if std::mem::discriminant(&a.values) != std::mem::discriminant(&b.values) {
                return Err(TableError::Shape(format!("column {} has different types", a.name)));
            }
            for i in 0..b.values.len() {
                a.values.push_from(&b.values, i);
            }
        }
        Ok(())
    }

    /// The table as CSV: a header of column names, then one line per row.
    pub fn write_csv(&self, out: &mut dyn Write) -> Result<(), TableError> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(self.columns.iter().map(|c| c.name.as_str()))?;
        let mut num = zmij::Buffer::new();
        for i in 0..self.rows() {
            w.write_record(self.columns.iter().map(|c| c.values.cell(i, &mut num)))?;
        }
        w.flush()?;
        Ok(())
    }

    /// The table as one Parquet file (Snappy, one row group).
    pub fn to_parquet(&self) -> Result<Vec<u8>, TableError> {
        let fields = self.columns.iter().map(|c| parquet_field(c).map(Arc::new)).collect::<Result<_, _>>()?;
        let schema = Type::group_type_builder("runs").with_fields(fields).build()?;
        let mut metadata: Vec<KeyValue> = self
            .metadata
            .iter()
            .filter(|(k, _)| k != ARROW_SCHEMA)
            .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
            .collect();
        metadata.push(KeyValue::new(ARROW_SCHEMA.to_owned(), self.arrow_schema()));
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_created_by(format!("maglaunch {}", env!("CARGO_PKG_VERSION")))
            .set_key_value_metadata(Some(metadata))
            .build();
        let mut writer = SerializedFileWriter::new(Vec::new(), Arc::new(schema), Arc::new(props))?;
        let mut group = writer.next_row_group()?;
        let mut columns = self.columns.iter();
        while let Some(mut w) = group.next_column()? {
            let column =
                columns.next().ok_or_else(|| TableError::Shape("schema and columns differ".into()))?;
            write_values(&mut w, &column.values)?;
            w.close()?;
        }
        group.close()?;
        Ok(writer.into_inner()?)
    }

    /// The declared units ([`UNITS_KEY`]), by column name.
    pub fn units(&self) -> std::collections::BTreeMap<String, String> {
        self.meta(UNITS_KEY).and_then(|u| serde_json::from_str(u).ok()).unwrap_or_default()
    }

    /// The Arrow schema (base64), each field's `unit` the declared one ([`UNITS_KEY`]).
    fn arrow_schema(&self) -> String {
        let units = self.units();
        let specs: Vec<FieldSpec<'_>> = self
            .columns
            .iter()
            .map(|c| FieldSpec {
                name: &c.name,
                ty: match c.values {
                    Values::Int(_) => FieldType::Int64,
                    Values::Float(_) => FieldType::Float64,
                    Values::Text(_) => FieldType::Utf8,
                },
                unit: units.get(&c.name).map(String::as_str),
            })
            .collect();
        base64(&schema_message(&specs))
    }

    /// Reads a table that [`to_parquet`](Self::to_parquet) wrote.
    pub fn read_parquet(bytes: Vec<u8>) -> Result<Table, TableError> {
        let reader = SerializedFileReader::new(bytes::Bytes::from(bytes))?;
        let meta = reader.metadata().file_metadata();
        let metadata = meta
            .key_value_metadata()
            .map(|kv| {
                kv.iter()
                    .filter(|k| k.key != ARROW_SCHEMA)
                    .map(|k| (k.key.clone(), k.value.clone().unwrap_or_default()))
                    .collect()
            })
            .unwrap_or_default();
        let mut columns: Vec<Column> = meta
            .schema_descr()
            .columns()
            .iter()
            .map(|c| {
                let values = match c.physical_type() {
                    PhysicalType::INT64 => Ok(Values::Int(Vec::new())),
                    PhysicalType::DOUBLE => Ok(Values::Float(Vec::new())),
                    PhysicalType::BYTE_ARRAY => Ok(Values::Text(Vec::new())),
                    other => Err(TableError::Shape(format!("column {} has type {other}", c.name()))),
                }?;
                Ok(Column { name: c.name().to_owned(), values })
            })
            .collect::<Result<_, TableError>>()?;
        for row in reader.get_row_iter(None)? {
            for (column, (_, field)) in columns.iter_mut().zip(row?.get_column_iter()) {
                push_field(&mut column.values, field)?;
            }
        }
        Ok(Table { columns, metadata })
    }
}

fn parquet_field(c: &Column) -> Result<Type, TableError> {
    let (physical, repetition, logical) = match c.values {
        Values::Int(_) => (PhysicalType::INT64, Repetition::REQUIRED, None),
        Values::Float(_) => (PhysicalType::DOUBLE, Repetition::OPTIONAL, None),
        Values::Text(_) => (PhysicalType::BYTE_ARRAY, Repetition::OPTIONAL, Some(LogicalType::String)),
    };
    Ok(Type::primitive_type_builder(&c.name, physical)
        .with_repetition(repetition)
        .with_logical_type(logical)
        .build()?)
}

/// Definition levels of an optional column (1 present, 0 null) and its present values.
fn present<T: Clone>(values: &[Option<T>]) -> (Vec<i16>, Vec<T>) {
    let levels = values.iter().map(|v| i16::from(v.is_some())).collect();
    (levels, values.iter().flatten().cloned().collect())
}

fn write_values(
    w: &mut parquet::file::writer::SerializedColumnWriter<'_>,
    values: &Values,
) -> Result<(), TableError> {
    match values {
        Values::Int(v) => {
            w.typed::<Int64Type>().write_batch(v, None, None)?;
        }
        Values::Float(v) => {
            let (levels, present) = present(v);
            w.typed::<DoubleType>().write_batch(&present, Some(&levels), None)?;
        }
        Values::Text(v) => {
            let (levels, present) = present(v);
            let bytes: Vec<ByteArray> =
                present.into_iter().map(|s| ByteArray::from(s.into_bytes())).collect();
            w.typed::<ByteArrayType>().write_batch(&bytes, Some(&levels), None)?;
        }
    }
    Ok(())
}

fn push_field(values: &mut Values, field: &Field) -> Result<(), TableError> {
    match (values, field) {
        (Values::Int(v), Field::Long(x)) => v.push(*x),
        (Values::Float(v), Field::Double(x)) => v.push(Some(*x)),
        (Values::Float(v), Field::Null) => v.push(None),
        (Values::Text(v), Field::Str(s)) => v.push(Some(s.clone())),
        (Values::Text(v), Field::Null) => v.push(None),
        (_, other) => return Err(TableError::Shape(format!("unexpected cell {other}"))),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        Table {
            columns: vec![
                Column { name: "run".into(), values: Values::Int(vec![0, 1, 2]) },
                Column { name: "x_m".into(), values: Values::Float(vec![Some(0.1), None, Some(-2.5e-300)]) },
                Column {
                    name: "status".into(),
                    values: Values::Text(vec![Some("completed".into()), None, Some("a,\"b\"".into())]),
                },
            ],
            metadata: vec![("maglaunch.kind".into(), "test".into())],
        }
    }

    #[test]
    fn regress_parquet_round_trip_keeps_nulls_bits_and_metadata() {
        let t = sample();
        let bytes = t.to_parquet().unwrap();
        assert_eq!(&bytes[..4], b"PAR1");
        let back = Table::read_parquet(bytes.clone()).unwrap();
        assert_eq!(back, t);
        // The same table gives the same bytes.
        assert_eq!(back.to_parquet().unwrap(), bytes);
    }

    #[test]
    fn regress_csv_has_empty_cells_for_missing_values_and_quotes_text() {
        let mut out = Vec::new();
        sample().write_csv(&mut out).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "run,x_m,status\n0,0.1,completed\n1,,\n2,-2.5e-300,\"a,\"\"b\"\"\"\n"
        );
    }

    #[test]
    fn analytic_take_and_append_keep_rows_together() {
        let t = sample();
        let mut a = t.take(&[2]);
        a.append(&t.take(&[0, 1])).unwrap();
        assert_eq!(a.column("run"), Some(&Values::Int(vec![2, 0, 1])));
        assert_eq!(a.column("x_m"), Some(&Values::Float(vec![Some(-2.5e-300), Some(0.1), None])));
        let mut other = t.clone();
        other.columns.pop();
        assert!(a.append(&other).is_err());
    }
}
