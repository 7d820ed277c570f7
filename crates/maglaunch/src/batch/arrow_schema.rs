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

use super::table::{Table, Values};
use flatbuffers::{FlatBufferBuilder, WIPOffset};

const METADATA_V5: i16 = 4;
const HEADER_SCHEMA: u8 = 1;
const TYPE_INT: u8 = 2;
const TYPE_FLOATING_POINT: u8 = 3;
const TYPE_UTF8: u8 = 5;
const PRECISION_DOUBLE: i16 = 2;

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
    values: &Values,
) -> (u8, WIPOffset<flatbuffers::TableFinishedWIPOffset>) {
    let t = fbb.start_table();
    let tag = match values {
        Values::Int(_) => {
            fbb.push_slot::<i32>(slot(0), 64, 0);
            fbb.push_slot::<bool>(slot(1), true, false);
            TYPE_INT
        }
        Values::Float(_) => {
            fbb.push_slot::<i16>(slot(0), PRECISION_DOUBLE, 0);
            TYPE_FLOATING_POINT
        }
        Values::Text(_) => TYPE_UTF8,
    };
    (tag, fbb.end_table(t))
}

/// The encapsulated IPC message of `table`'s schema; `unit(name)` gives a column's unit.
pub fn schema_message(table: &Table, unit: impl Fn(&str) -> Option<String>) -> Vec<u8> {
    let mut fbb = FlatBufferBuilder::new();
    let mut fields = Vec::with_capacity(table.columns.len());
    for c in &table.columns {
        let name = fbb.create_string(&c.name);
        let (tag, ty) = field_type(&mut fbb, &c.values);
        let meta: Vec<_> = unit(&c.name).iter().map(|u| key_value(&mut fbb, "unit", u)).collect();
        let meta = fbb.create_vector(&meta);
        let children = fbb.create_vector::<WIPOffset<flatbuffers::TableFinishedWIPOffset>>(&[]);
        let f = fbb.start_table();
        fbb.push_slot_always(slot(0), name);
        fbb.push_slot::<bool>(slot(1), !matches!(c.values, Values::Int(_)), false);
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

/// The unit a column's name ends in (`cart_vx_m_s` -> `m/s`), for names that follow the
/// project's convention; `None` when the name ends in no known unit.
pub fn unit_from_name(name: &str) -> Option<&'static str> {
    const SUFFIXES: [(&str, &str); 14] = [
        ("_m_s2", "m/s^2"),
        ("_rad_s", "rad/s"),
        ("_deg_s", "deg/s"),
        ("_m_s", "m/s"),
        ("_n_m", "N m"),
        ("_kg_m2", "kg m^2"),
        ("_m2", "m^2"),
        ("_kg", "kg"),
        ("_rad", "rad"),
        ("_deg", "deg"),
        ("_n", "N"),
        ("_g", "g"),
        ("_s", "s"),
        ("_m", "m"),
    ];
    let last = name.rsplit('.').next().unwrap_or(name);
    SUFFIXES.iter().find(|(suffix, _)| last.ends_with(suffix)).map(|(_, unit)| *unit)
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
    use crate::batch::table::Column;

    #[test]
    fn analytic_units_follow_the_name_suffixes() {
        assert_eq!(unit_from_name("cart_vx_m_s"), Some("m/s"));
        assert_eq!(unit_from_name("cart_ax_m_s2"), Some("m/s^2"));
        assert_eq!(unit_from_name("motor.thrust_profile.0.thrust_n"), Some("N"));
        assert_eq!(unit_from_name("peak_accel_g"), Some("g"));
        assert_eq!(unit_from_name("cart.com.x_m"), Some("m"));
        assert_eq!(unit_from_name("status"), None);
        assert_eq!(unit_from_name("sep_airspeed_over_stall"), None);
    }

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
        let t = Table {
            columns: vec![
                Column { name: "run".into(), values: Values::Int(vec![0]) },
                Column { name: "cart_x_m".into(), values: Values::Float(vec![Some(1.0)]) },
            ],
            metadata: vec![],
        };
        let m = schema_message(&t, |n| n.ends_with("_m").then(|| "m".to_owned()));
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
