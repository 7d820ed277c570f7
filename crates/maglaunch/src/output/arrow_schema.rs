//! The Arrow schema of a table, as Parquet readers of the Arrow family (pyarrow, pandas,
//! polars, the Arrow C++ reader behind MATLAB's `parquetread`) look for it: the file
//! metadata key `ARROW:schema`, holding the base64 of an encapsulated Arrow IPC `Schema`
//! message. It carries what plain Parquet cannot: each field's own key-value metadata, here
//! its `unit`.
//!
//! The message is a flatbuffer written field by field after Arrow's `Schema.fbs` and
//! `Message.fbs` (format version V5): `Message { version = V5, header = Schema { fields } }`,
//! each `Field { name, nullable, type, custom_metadata = [unit] }` with the type `Int(64,
//! signed)`, `FloatingPoint(DOUBLE)` or `Utf8`; framed as `0xFFFFFFFF`, the little-endian
//! length (padded to 8 bytes), the flatbuffer. Slot numbers are the fields' order in the
//! `.fbs` tables (the `voffset` of slot `i` is `4 + 2 i`).

use flatbuffers::{FlatBufferBuilder, WIPOffset};

const METADATA_V5: i16 = 4;
const HEADER_SCHEMA: u8 = 1;
const TYPE_INT: u8 = 2;
const TYPE_FLOATING_POINT: u8 = 3;
const TYPE_UTF8: u8 = 5;
const PRECISION_DOUBLE: i16 = 2;

/// The Arrow type of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldType {
    /// Signed 64-bit integers, never null.
    Int64,
    /// 64-bit floats, nullable.
    Float64,
    /// UTF-8 text, nullable.
    Utf8,
}

/// One field of the schema: its name, type and declared unit (none for a column that is not
/// a quantity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldSpec<'a> {
    pub name: &'a str,
    pub ty: FieldType,
    pub unit: Option<&'a str>,
}

const fn slot(i: u16) -> u16 {
    4 + 2 * i
}

fn key_value<'a>(
    fbb: &mut FlatBufferBuilder<'a>,
    key: &str,
    value: &str,
) -> WIPOffset<flatbuffers::TableFinishedWIPOffset> {
    let (k, v) = (fbb.create_string(key), fbb.create_string(value));
    let t = fbb.start_table();
    fbb.push_slot_always(slot(0), k);
    fbb.push_slot_always(slot(1), v);
    fbb.end_table(t)
}

/// The type table of a column and its union tag.
fn field_type(
    fbb: &mut FlatBufferBuilder<'_>,
    ty: FieldType,
) -> (u8, WIPOffset<flatbuffers::TableFinishedWIPOffset>) {
    let t = fbb.start_table();
    let tag = match ty {
        FieldType::Int64 => {
            fbb.push_slot::<i32>(slot(0), 64, 0);
            fbb.push_slot::<bool>(slot(1), true, false);
            TYPE_INT
        }
        FieldType::Float64 => {
            fbb.push_slot::<i16>(slot(0), PRECISION_DOUBLE, 0);
            TYPE_FLOATING_POINT
        }
        FieldType::Utf8 => TYPE_UTF8,
    };
    (tag, fbb.end_table(t))
}

/// The encapsulated IPC message of a schema of `specs`.
pub fn schema_message(specs: &[FieldSpec<'_>]) -> Vec<u8> {
    let mut fbb = FlatBufferBuilder::new();
    let mut fields = Vec::with_capacity(specs.len());
    for c in specs {
        let name = fbb.create_string(c.name);
        let (tag, ty) = field_type(&mut fbb, c.ty);
        let meta: Vec<_> = c.unit.iter().map(|u| key_value(&mut fbb, "unit", u)).collect();
        let meta = fbb.create_vector(&meta);
        let children = fbb.create_vector::<WIPOffset<flatbuffers::TableFinishedWIPOffset>>(&[]);
        let f = fbb.start_table();
        fbb.push_slot_always(slot(0), name);
        fbb.push_slot::<bool>(slot(1), c.ty != FieldType::Int64, false);
        fbb.push_slot::<u8>(slot(2), tag, 0);
        fbb.push_slot_always(slot(3), ty);
        fbb.push_slot_always(slot(5), children);
        fbb.push_slot_always(slot(6), meta);
        fields.push(fbb.end_table(f));
    }
    let fields = fbb.create_vector(&fields);
    let schema = fbb.start_table();
    fbb.push_slot_always(slot(1), fields);
    let schema = fbb.end_table(schema);
    let message = fbb.start_table();
    fbb.push_slot::<i16>(slot(0), METADATA_V5, 0);
    fbb.push_slot::<u8>(slot(1), HEADER_SCHEMA, 0);
    fbb.push_slot_always(slot(2), schema);
    let message = fbb.end_table(message);
    fbb.finish(message, None);
    let body = fbb.finished_data();
    let padded = body.len().div_ceil(8) * 8;
    let mut out = Vec::with_capacity(8 + padded);
    out.extend_from_slice(&0xFFFF_FFFFu32.to_le_bytes());
    out.extend_from_slice(&(padded as i32).to_le_bytes());
    out.extend_from_slice(body);
    out.resize(8 + padded, 0);
    out
}

/// Standard base64 with padding (RFC 4648), as Arrow writes `ARROW:schema`.
pub fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                s.push(ABC[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xval_base64_matches_rfc_4648_vectors() {
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
    }

    #[test]
    fn regress_schema_message_is_framed_and_names_every_field_and_unit() {
        let m = schema_message(&[
            FieldSpec { name: "run", ty: FieldType::Int64, unit: None },
            FieldSpec { name: "cart_x_m", ty: FieldType::Float64, unit: Some("m") },
        ]);
        assert_eq!(&m[..4], &[0xFF; 4]);
        let len = i32::from_le_bytes(m[4..8].try_into().unwrap()) as usize;
        assert_eq!((m.len(), len % 8), (8 + len, 0));
        let text = String::from_utf8_lossy(&m);
        for needle in ["run", "cart_x_m", "unit"] {
            assert!(text.contains(needle), "{needle}");
        }
        // The flatbuffer's root: the Message table, whose version slot holds V5 (4).
        let root = u32::from_le_bytes(m[8..12].try_into().unwrap()) as usize + 8;
        let vtable =
            (root as i64 - i64::from(i32::from_le_bytes(m[root..root + 4].try_into().unwrap()))) as usize;
        let version_at = u16::from_le_bytes(m[vtable + 4..vtable + 6].try_into().unwrap()) as usize;
        assert_eq!(
            i16::from_le_bytes(m[root + version_at..root + version_at + 2].try_into().unwrap()),
            METADATA_V5
        );
    }
}
