//! The layout ratbez writes JSON in: indented like `serde_json::to_string_pretty` (two spaces), except that an
//! array of numbers, strings, booleans or nulls stays on one line (`"weights": [1.0, 0.8, 1.0]`, a point as
//! `[0.0, 1.5, 2.0]`). A faired document is then half the size of its pretty-printed form, reads as rows of
//! points, and is serialised in about half the time.

use std::io::{self, Write};

use serde::Serialize;
use serde_json::ser::{CompactFormatter, Formatter, Serializer};

/// `value` as JSON in the layout above.
pub fn to_string<T: Serialize + ?Sized>(value: &T) -> serde_json::Result<String> {
    to_string_with_capacity(value, 4096)
}

/// [`to_string`] into a string of capacity `bytes` to begin with: a large value given an upper estimate of
/// its size is written without the string growing by doubling, each doubling a copy into fresh memory.
/// Capacity never written costs no memory (its pages are not touched).
pub fn to_string_with_capacity<T: Serialize + ?Sized>(value: &T, bytes: usize) -> serde_json::Result<String> {
    let mut out = Vec::with_capacity(bytes);
    to_writer(&mut out, value)?;
    // serde_json writes only valid UTF-8 (strings are escaped or copied from `str`).
    Ok(String::from_utf8(out).expect("serde_json writes UTF-8"))
}

/// `value` as JSON in the layout above, written to `w` as it is serialised.
pub fn to_writer<W: Write + ?Sized, T: Serialize + ?Sized>(w: &mut W, value: &T) -> serde_json::Result<()> {
    value.serialize(&mut Serializer::with_formatter(w, RowsFormatter::default()))
}

/// An array's layout so far: whether one of its elements was an array or an object (then every element
/// is on a line of its own, and so is the closing bracket).
struct ArrayFrame {
    nested: bool,
}

/// The formatter: the separator before an array's element is held back until the element shows whether it
/// is a scalar (written inline after `, `) or a container (written on a new line).
#[derive(Default)]
struct RowsFormatter {
    depth: usize,
    arrays: Vec<ArrayFrame>,
    /// `Some(first)` between an array's `begin_array_value` and its value's first byte.
    pending: Option<bool>,
    /// Whether the object being written has a key yet.
    object_has_key: Vec<bool>,
}

impl RowsFormatter {
    fn newline<W: ?Sized + Write>(&self, w: &mut W, depth: usize) -> io::Result<()> {
        w.write_all(b"\n")?;
        for _ in 0..depth {
            w.write_all(b"  ")?;
        }
        Ok(())
    }

    /// Before a scalar: the held-back separator, inline.
    fn scalar<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        match self.pending.take() {
            Some(false) => w.write_all(b", "),
            _ => Ok(()),
        }
    }

    /// Before an array or object: the held-back separator, then a new line (the enclosing array is nested).
    fn container<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        if let Some(first) = self.pending.take() {
            if !first {
                w.write_all(b",")?;
            }
            if let Some(a) = self.arrays.last_mut() {
                a.nested = true;
            }
            self.newline(w, self.depth)?;
        }
        Ok(())
    }
}

macro_rules! scalars {
    ($($name:ident: $t:ty),*) => {$(
        fn $name<W: ?Sized + Write>(&mut self, w: &mut W, value: $t) -> io::Result<()> {
            self.scalar(w)?;
            CompactFormatter.$name(w, value)
        }
    )*};
}

impl Formatter for RowsFormatter {
    scalars!(write_bool: bool, write_i8: i8, write_i16: i16, write_i32: i32, write_i64: i64, write_i128: i128,
        write_u8: u8, write_u16: u16, write_u32: u32, write_u64: u64, write_u128: u128, write_f32: f32,
        write_f64: f64, write_number_str: &str, write_raw_fragment: &str);

    fn write_null<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.scalar(w)?;
        w.write_all(b"null")
    }

    fn begin_string<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.scalar(w)?;
        w.write_all(b"\"")
    }

    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.container(w)?;
        self.depth += 1;
        self.arrays.push(ArrayFrame { nested: false });
        w.write_all(b"[")
    }

    fn begin_array_value<W: ?Sized + Write>(&mut self, _w: &mut W, first: bool) -> io::Result<()> {
        self.pending = Some(first);
        Ok(())
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _w: &mut W) -> io::Result<()> {
        Ok(())
    }

    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.depth -= 1;
        let frame = self.arrays.pop().expect("end_array follows begin_array");
        if frame.nested {
            self.newline(w, self.depth)?;
        }
        w.write_all(b"]")
    }

    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.container(w)?;
        self.depth += 1;
        self.object_has_key.push(false);
        w.write_all(b"{")
    }

    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        if let Some(k) = self.object_has_key.last_mut() {
            *k = true;
        }
        if !first {
            w.write_all(b",")?;
        }
        self.newline(w, self.depth)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }

    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.depth -= 1;
        if self.object_has_key.pop().unwrap_or(false) {
            self.newline(w, self.depth)?;
        }
        w.write_all(b"}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn arrays_of_scalars_stay_on_one_line_and_the_rest_is_indented_as_pretty_json() {
        let v = json!({
            "a": [1.0, 2.5],
            "b": [[0.0, 1.0], [2.0, -3.0]],
            "c": [],
            "d": {},
            "e": [{"x": null, "y": ["s", true]}],
            "f": "text"
        });
        let expected = r#"{
  "a": [1.0, 2.5],
  "b": [
    [0.0, 1.0],
    [2.0, -3.0]
  ],
  "c": [],
  "d": {},
  "e": [
    {
      "x": null,
      "y": ["s", true]
    }
  ],
  "f": "text"
}"#;
        assert_eq!(to_string(&v).unwrap(), expected);
    }

    #[test]
    fn what_it_writes_reads_back_as_the_same_value() {
        let v = json!({"k": [[1e-300, 2.0], [3.5, {"n": [1, 2, [3, [4]]]}]], "s": "a\"b\\n", "z": [[], [[]]]});
        let text = to_string(&v).unwrap();
        assert_eq!(serde_json::from_str::<serde_json::Value>(&text).unwrap(), v);
        // Without newlines the layout is the compact one, up to the spaces after commas and colons.
        let flat: String =
            text.split('\n').map(str::trim_start).collect::<String>().replace(", ", ",").replace(": ", ":");
        assert_eq!(flat, serde_json::to_string(&v).unwrap());
    }
}
