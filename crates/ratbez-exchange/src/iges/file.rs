//! The IGES 5.3 fixed-format file: 80-column records in the Start, Global, Directory Entry, Parameter Data
//! and Terminate sections; Hollerith strings (`5Hhello`); reals with `E` or `D` exponents.

use crate::error::{ExchangeError, Result};

/// One entity: its directory entry and its parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Sequence number of its first D line (the number other entities point to).
    pub de: usize,
    /// Entity type number (126, 128, …).
    pub kind: i64,
    /// Form number.
    pub form: i64,
    /// DE of its transformation matrix (124), 0 for none.
    pub transform: usize,
    /// The 8-character entity label (trimmed).
    pub label: String,
    /// Its parameters after the type number.
    pub params: Vec<Param>,
    /// File line of its first parameter record.
    pub line: usize,
}

/// A parameter: a number, a string, or empty (default).
#[derive(Debug, Clone, PartialEq)]
pub enum Param {
    /// An integer or real (integers are exact in f64 here).
    Number(f64),
    /// A Hollerith string.
    Text(String),
    /// An empty field (the default value).
    Default,
}

/// A parsed file.
#[derive(Debug, Clone, Default)]
pub struct IgesFile {
    /// Global section, parameter by parameter.
    pub global: Vec<Param>,
    /// Entities in directory order.
    pub entries: Vec<Entry>,
}

impl IgesFile {
    /// The entity whose DE sequence number is `de`.
    pub fn at(&self, de: usize) -> Option<&Entry> {
        // DE numbers are 1, 3, 5, … in directory order.
        if de == 0 || de.is_multiple_of(2) {
            return None;
        }
        self.entries.get((de - 1) / 2).filter(|e| e.de == de)
    }
}

fn syntax(line: usize, reason: impl Into<String>) -> ExchangeError {
    ExchangeError::syntax("IGES", line, reason)
}

/// Split parameter text at `delim`, ending at `end`; Hollerith strings are taken whole.
pub fn split_params(text: &str, delim: char, end: char, line: usize) -> Result<Vec<Param>> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    loop {
        while i < chars.len() && chars[i] == ' ' {
            i += 1;
        }
        let start = i;
        while i < chars.len() && chars[i].is_ascii_digit() {
            i += 1;
        }
        if i > start && i < chars.len() && chars[i] == 'H' {
            let n: usize =
                chars[start..i].iter().collect::<String>().parse().map_err(|_| syntax(line, "a bad string length"))?;
            let body = chars
                .get(i + 1..i + 1 + n)
                .ok_or_else(|| syntax(line, format!("a string of {n} characters runs past the section")))?;
            out.push(Param::Text(crate::step::part21::decode_string(&body.iter().collect::<String>())));
            i += 1 + n;
            while i < chars.len() && chars[i] == ' ' {
                i += 1;
            }
        } else {
            while i < chars.len() && chars[i] != delim && chars[i] != end {
                i += 1;
            }
            let field: String = chars[start..i].iter().collect::<String>().trim().to_string();
            out.push(if field.is_empty() {
                Param::Default
            } else {
                Param::Number(
                    number(&field)
                        .ok_or_else(|| syntax(line, format!("'{}' is not a number", field.escape_debug())))?,
                )
            });
        }
        match chars.get(i) {
            Some(c) if *c == delim => i += 1,
            Some(c) if *c == end => return Ok(out),
            Some(c) => {
                return Err(syntax(line, format!("expected '{delim}' or '{end}', found '{}'", c.escape_debug())))
            }
            None => return Err(syntax(line, format!("the parameters end without '{end}' (truncated?)"))),
        }
    }
}

/// An IGES number: `12`, `-1.5`, `1.E-07`, `2.5D0`.
fn number(s: &str) -> Option<f64> {
    let t = s.replace(['D', 'd'], "E");
    let t = if t.ends_with('.') { format!("{t}0") } else { t.replace(".E", ".0E") };
    t.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Parse the sections of a fixed-format IGES file.
pub fn parse(bytes: &[u8]) -> Result<IgesFile> {
    if bytes.contains(&0) {
        return Err(syntax(1, "the file holds binary data (a NUL byte); binary and compressed IGES are not read"));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| syntax(1, format!("not text: {e}")))?;
    let mut global = String::new();
    let mut dlines: Vec<(usize, &str)> = Vec::new();
    let mut plines: Vec<(usize, &str)> = Vec::new();
    let mut terminated = false;
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let raw = raw.trim_end_matches('\r');
        if raw.trim().is_empty() {
            continue;
        }
        if raw.len() < 73 || !raw.is_char_boundary(72) || !raw.is_char_boundary(73) {
            return Err(syntax(
                line,
                format!("a record of {} columns (IGES records have 80, the section letter in column 73)", raw.len()),
            ));
        }
        match &raw[72..73] {
            "S" => {}
            "G" => global.push_str(&raw[..72]),
            "D" => dlines.push((line, raw)),
            "P" => plines.push((line, raw)),
            "T" => terminated = true,
            other => {
                return Err(syntax(
                    line,
                    format!(
                        "unknown section letter '{}' in column 73 (compressed IGES is not read)",
                        other.escape_debug()
                    ),
                ))
            }
        }
    }
    if !terminated {
        return Err(syntax(text.lines().count(), "no Terminate section (the file is truncated?)"));
    }
    let (delim, end) = delimiters(&global);
    let global = if global.trim().is_empty() { Vec::new() } else { split_params(&global, delim, end, 1)? };
    if !dlines.len().is_multiple_of(2) {
        return Err(syntax(
            dlines.last().map_or(1, |d| d.0),
            "the directory has an odd number of lines (each entity has two)",
        ));
    }
    let mut entries = Vec::with_capacity(dlines.len() / 2);
    for (k, pair) in dlines.chunks(2).enumerate() {
        let (line, a) = pair[0];
        let b = pair[1].1;
        fn field(s: &str, i: usize) -> &str {
            s.get(8 * i..8 * i + 8).unwrap_or("").trim()
        }
        let int = |s: &str, i: usize| -> Result<i64> {
            let f = field(s, i);
            if f.is_empty() {
                return Ok(0);
            }
            f.parse::<i64>().map_err(|_| syntax(line, format!("directory field {} is '{f}', not an integer", i + 1)))
        };
        let de = 2 * k + 1;
        let kind = int(a, 0)?;
        let pstart = int(a, 1)?;
        let transform = int(a, 6)?;
        let pcount = int(b, 3)?;
        let form = int(b, 4)?;
        let label = field(b, 7).to_string();
        if pstart < 1 || pcount < 1 || (pstart + pcount - 1) as usize > plines.len() {
            return Err(ExchangeError::entity(
                format!("IGES entity {kind} at D{de}"),
                format!("its parameters (lines {pstart}..{}) are not in the file", pstart + pcount - 1),
            ));
        }
        let mut body = String::new();
        let mut pline = 0;
        for (l, raw) in &plines[(pstart - 1) as usize..(pstart + pcount - 1) as usize] {
            if pline == 0 {
                pline = *l;
            }
            body.push_str(raw.get(..64).unwrap_or(&raw[..raw.len().min(64)]));
        }
        let mut params = split_params(&body, delim, end, pline)?;
        match params.first() {
            Some(Param::Number(t)) if *t as i64 == kind => {
                params.remove(0);
            }
            _ => {
                return Err(ExchangeError::entity(
                    format!("IGES entity {kind} at D{de}"),
                    "its parameter data does not start with its type number",
                ))
            }
        }
        entries.push(Entry { de, kind, form, transform: transform.max(0) as usize, label, params, line: pline });
    }
    Ok(IgesFile { global, entries })
}

/// The parameter and record delimiters of the global section (default `,` and `;`).
fn delimiters(global: &str) -> (char, char) {
    let g = global.trim_start();
    let take = |s: &str| -> Option<(char, usize)> {
        let s2 = s.strip_prefix("1H")?;
        Some((s2.chars().next()?, 3))
    };
    let (delim, used) = match take(g) {
        Some((c, n)) => (c, n + 1),
        None => (',', 1),
    };
    let rest = g.get(used..).unwrap_or("");
    let end = take(rest).map_or(';', |(c, _)| c);
    (delim, end)
}
