//! ISO 10303-21 (the STEP "Part 21" clear-text encoding): instances `#id = NAME(params);` and complex
//! instances `#id = (A(params) B(params));` of the DATA section, with their parameters as values.
//! The HEADER is read only for its file schema.

use std::collections::HashMap;

use crate::error::{ExchangeError, Result};

/// One parameter value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `$`: not given.
    Null,
    /// `*`: derived.
    Derived,
    /// An integer or real.
    Number(f64),
    /// A string (the `''` escape undone; `\X2\` hex runs decoded).
    Str(String),
    /// `.NAME.`
    Enum(String),
    /// `#id`
    Ref(u64),
    /// `(a, b, …)`
    List(Vec<Value>),
    /// `NAME(value)`, a typed parameter such as `PARAMETER_VALUE(0.5)` (boxed: rare, and it keeps a
    /// value at 32 bytes).
    Typed(Box<(Name, Vec<Value>)>),
}

/// A keyword, shared by every instance that uses it (a file of 10⁵ points has one `CARTESIAN_POINT`).
pub type Name = std::rc::Rc<str>;

/// One instance of the DATA section.
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// The line it starts on (1-based).
    pub line: usize,
    /// Its parts: one `(NAME, params)` for a simple instance, several for a complex one.
    pub parts: Vec<(Name, Vec<Value>)>,
}

/// A hasher for instance numbers (small integers, no adversary to resist: a multiplicative mix is enough
/// and much faster than SipHash on 10⁵–10⁶ lookups).
#[derive(Debug, Clone, Copy, Default)]
pub struct IdHasher(u64);

impl std::hash::Hasher for IdHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ u64::from(b)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (x ^ (x >> 29)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

/// Maps keyed by instance number.
pub type IdMap<V> = HashMap<u64, V, std::hash::BuildHasherDefault<IdHasher>>;

/// A parsed file.
#[derive(Debug, Clone, Default)]
pub struct Exchange {
    /// The instances by id.
    pub instances: IdMap<Instance>,
    /// Their ids in file order.
    pub order: Vec<u64>,
    /// The first schema name of FILE_SCHEMA.
    pub schema: String,
}

struct Lexer<'a> {
    s: &'a [u8],
    i: usize,
    line: usize,
    names: HashMap<Box<[u8]>, Name>,
}

impl<'a> Lexer<'a> {
    fn err<T>(&self, reason: impl Into<String>) -> Result<T> {
        Err(ExchangeError::syntax("STEP", self.line, reason))
    }

    /// Skip white space and comments.
    fn skip(&mut self) -> Result<()> {
        loop {
            match self.s.get(self.i) {
                Some(b'\n') => {
                    self.line += 1;
                    self.i += 1;
                }
                Some(c) if c.is_ascii_whitespace() => self.i += 1,
                Some(b'/') if self.s.get(self.i + 1) == Some(&b'*') => {
                    let start = self.line;
                    self.i += 2;
                    loop {
                        match self.s.get(self.i) {
                            None => return Err(ExchangeError::syntax("STEP", start, "a comment is not closed")),
                            Some(b'*') if self.s.get(self.i + 1) == Some(&b'/') => {
                                self.i += 2;
                                break;
                            }
                            Some(b'\n') => {
                                self.line += 1;
                                self.i += 1;
                            }
                            _ => self.i += 1,
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    fn peek(&mut self) -> Result<Option<u8>> {
        self.skip()?;
        Ok(self.s.get(self.i).copied())
    }

    fn expect(&mut self, c: u8) -> Result<()> {
        match self.peek()? {
            Some(x) if x == c => {
                self.i += 1;
                Ok(())
            }
            Some(x) => self.err(format!("expected '{}', found '{}'", c as char, (x as char).escape_default())),
            None => self.err(format!("the file ends where '{}' was expected", c as char)),
        }
    }

    fn keyword(&mut self) -> Result<Name> {
        self.skip()?;
        let start = self.i;
        while self.s.get(self.i).is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_' || *c == b'-') {
            self.i += 1;
        }
        if start == self.i {
            return match self.s.get(self.i) {
                Some(c) => self.err(format!("expected a keyword, found '{}'", (*c as char).escape_default())),
                None => self.err("the file ends where a keyword was expected"),
            };
        }
        let raw = &self.s[start..self.i];
        if let Some(n) = self.names.get(raw) {
            return Ok(n.clone());
        }
        let name: Name = String::from_utf8_lossy(raw).to_ascii_uppercase().into();
        self.names.insert(raw.into(), name.clone());
        Ok(name)
    }

    fn number(&mut self) -> Result<f64> {
        let start = self.i;
        while self.s.get(self.i).is_some_and(|c| c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.' | b'E' | b'e')) {
            self.i += 1;
        }
        let t = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
        // Part 21 writes reals like `1.` and `1.E-07`, which Rust's parser takes as they are.
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => self.err(format!("the number {t} is not finite")),
            Err(_) => self.err(format!("'{t}' is not a number")),
        }
    }

    fn string(&mut self) -> Result<String> {
        let start_line = self.line;
        self.i += 1;
        let mut out = Vec::new();
        loop {
            match self.s.get(self.i) {
                None => return Err(ExchangeError::syntax("STEP", start_line, "a string is not closed")),
                Some(b'\'') if self.s.get(self.i + 1) == Some(&b'\'') => {
                    out.push(b'\'');
                    self.i += 2;
                }
                Some(b'\'') => {
                    self.i += 1;
                    break;
                }
                Some(&c) => {
                    if c == b'\n' {
                        self.line += 1;
                    }
                    out.push(c);
                    self.i += 1;
                }
            }
        }
        Ok(decode_string(&String::from_utf8_lossy(&out)))
    }

    fn value(&mut self, depth: usize) -> Result<Value> {
        if depth > 64 {
            return self.err("parameters nested deeper than 64 lists");
        }
        let Some(c) = self.peek()? else { return self.err("the file ends inside an instance") };
        Ok(match c {
            b'$' => {
                self.i += 1;
                Value::Null
            }
            b'*' => {
                self.i += 1;
                Value::Derived
            }
            b'\'' => Value::Str(self.string()?),
            b'"' => {
                self.i += 1;
                while self.s.get(self.i).is_some_and(|c| *c != b'"') {
                    self.i += 1;
                }
                self.expect(b'"')?;
                Value::Null
            }
            b'.' if self.s.get(self.i + 1).is_some_and(u8::is_ascii_alphabetic) => {
                self.i += 1;
                let name = self.keyword()?;
                self.expect(b'.')?;
                Value::Enum(name.to_string())
            }
            b'#' => {
                self.i += 1;
                Value::Ref(self.id()?)
            }
            b'(' => Value::List(self.list(depth + 1)?),
            c if c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.') => Value::Number(self.number()?),
            c if c.is_ascii_alphabetic() => {
                let name = self.keyword()?;
                Value::Typed(Box::new((name, self.list(depth + 1)?)))
            }
            c => return self.err(format!("unexpected character '{}'", (c as char).escape_default())),
        })
    }

    fn id(&mut self) -> Result<u64> {
        let start = self.i;
        while self.s.get(self.i).is_some_and(u8::is_ascii_digit) {
            self.i += 1;
        }
        match std::str::from_utf8(&self.s[start..self.i]).ok().and_then(|t| t.parse().ok()) {
            Some(id) => Ok(id),
            None => self.err("'#' is not followed by an instance number"),
        }
    }

    /// `( v, v, … )`
    fn list(&mut self, depth: usize) -> Result<Vec<Value>> {
        self.expect(b'(')?;
        let mut out = Vec::new();
        if self.peek()? == Some(b')') {
            self.i += 1;
            return Ok(out);
        }
        loop {
            out.push(self.value(depth)?);
            match self.peek()? {
                Some(b',') => self.i += 1,
                Some(b')') => {
                    self.i += 1;
                    return Ok(out);
                }
                Some(c) => {
                    return self.err(format!("expected ',' or ')' in a list, found '{}'", (c as char).escape_default()))
                }
                None => return self.err("the file ends inside a list"),
            }
        }
    }
}

/// Undo `\X2\…\X0\` (UCS-2 hex), `\X\hh` (one byte) and `\\`; other directives stay as they are.
pub fn decode_string(s: &str) -> String {
    if !s.contains('\\') {
        return s.to_string();
    }
    let mut out = String::new();
    let mut rest = s;
    while let Some(k) = rest.find('\\') {
        out.push_str(&rest[..k]);
        rest = &rest[k..];
        if let Some(body) = rest.strip_prefix("\\X2\\") {
            let end = body.find("\\X0\\").unwrap_or(body.len());
            let units: Vec<u16> =
                (0..end / 4).filter_map(|i| u16::from_str_radix(body.get(4 * i..4 * i + 4)?, 16).ok()).collect();
            out.push_str(&String::from_utf16_lossy(&units));
            rest = body.get(end + 4..).unwrap_or("");
        } else if let Some(body) = rest.strip_prefix("\\X\\") {
            match body.get(..2).and_then(|h| u8::from_str_radix(h, 16).ok()) {
                Some(b) => out.push(b as char),
                None => out.push_str("\\X\\"),
            }
            rest = body.get(2..).unwrap_or("");
        } else if let Some(body) = rest.strip_prefix("\\\\") {
            out.push('\\');
            rest = body;
        } else {
            out.push('\\');
            rest = &rest[1..];
        }
    }
    out.push_str(rest);
    out
}

/// Encode a string for Part 21: `'` doubled, `\` doubled, anything outside printable ASCII as `\X2\…\X0\`.
pub fn encode_string(s: &str) -> String {
    let mut out = String::from("'");
    for c in s.chars() {
        match c {
            '\'' => out.push_str("''"),
            '\\' => out.push_str("\\\\"),
            ' '..='~' => out.push(c),
            _ => {
                out.push_str("\\X2\\");
                for u in c.encode_utf16(&mut [0; 2]) {
                    out.push_str(&format!("{u:04X}"));
                }
                out.push_str("\\X0\\");
            }
        }
    }
    out.push('\'');
    out
}

/// Parse a whole Part 21 file.
pub fn parse(bytes: &[u8]) -> Result<Exchange> {
    if bytes.contains(&0) {
        return Err(ExchangeError::syntax("STEP", 1, "the file holds binary data (a NUL byte), not Part 21 text"));
    }
    let mut lx = Lexer { s: bytes, i: 0, line: 1, names: HashMap::new() };
    let magic = lx
        .keyword()
        .map_err(|_| ExchangeError::syntax("STEP", 1, "not a STEP file: it does not start with ISO-10303-21;"))?;
    if &*magic != "ISO-10303-21" {
        return lx.err(format!("not a STEP file: it starts with {magic}, not ISO-10303-21"));
    }
    lx.expect(b';')?;
    let mut ex = Exchange::default();
    loop {
        let section = lx.keyword()?;
        match &*section {
            "HEADER" => {
                lx.expect(b';')?;
                loop {
                    let k = lx.keyword()?;
                    if &*k == "ENDSEC" {
                        lx.expect(b';')?;
                        break;
                    }
                    let params = lx.list(1)?;
                    lx.expect(b';')?;
                    if &*k == "FILE_SCHEMA" {
                        if let Some(Value::List(l)) = params.first() {
                            if let Some(Value::Str(s)) = l.first() {
                                ex.schema = s.clone();
                            }
                        }
                    }
                }
            }
            "DATA" => {
                if lx.peek()? == Some(b'(') {
                    lx.list(1)?;
                }
                lx.expect(b';')?;
                data(&mut lx, &mut ex)?;
            }
            "END-ISO-10303-21" => {
                lx.expect(b';')?;
                return Ok(ex);
            }
            other => return lx.err(format!("unknown section {other}")),
        }
    }
}

fn data(lx: &mut Lexer, ex: &mut Exchange) -> Result<()> {
    loop {
        match lx.peek()? {
            Some(b'#') => {}
            Some(_) => {
                let k = lx.keyword()?;
                if &*k != "ENDSEC" {
                    return lx.err(format!("expected an instance or ENDSEC, found {k}"));
                }
                return lx.expect(b';');
            }
            None => return lx.err("the file ends inside the DATA section (truncated?)"),
        }
        lx.i += 1;
        let line = lx.line;
        let id = lx.id()?;
        lx.expect(b'=')?;
        let mut parts = Vec::new();
        if lx.peek()? == Some(b'(') {
            lx.i += 1;
            while lx.peek()? != Some(b')') {
                let name = lx.keyword()?;
                parts.push((name, lx.list(1)?));
            }
            lx.i += 1;
        } else {
            let name = lx.keyword()?;
            parts.push((name, lx.list(1)?));
        }
        lx.expect(b';')?;
        if ex.instances.insert(id, Instance { line, parts }).is_some() {
            return Err(ExchangeError::syntax("STEP", line, format!("instance #{id} is defined twice")));
        }
        ex.order.push(id);
    }
}
