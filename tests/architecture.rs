//! The shape of the code, checked: no import cycle between the modules of any crate, no function over
//! 100 lines outside tests, no function that takes an element's location as a string (`what: &str`), and
//! nothing in the editor that fails only in the browser.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const CRATES: [&str; 6] = [
    "src",
    "crates/ratbez-core/src",
    "crates/ratbez-opt/src",
    "crates/ratbez-exchange/src",
    "crates/ratbez-editor/src",
    "python/src",
];
const MAX_FUNCTION_LINES: usize = 100;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a file (`a/b.rs` and `a/b/mod.rs` are `a::b`; `lib.rs`, `main.rs` the root).
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|c| c.to_string_lossy().into_owned()).collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib" | "main")) {
        parts.pop();
    }
    parts
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Every `crate::…`, `super::…`, `self::…` path in `text` (comments removed), with `use a::{b, c}` groups
/// expanded one level.
fn paths(text: &str) -> Vec<Vec<String>> {
    let code: String = text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
    let chars: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts = ["crate::", "super::", "self::"].iter().any(|k| code_at(&chars, i, k));
        if !starts || (i > 0 && is_ident(chars[i - 1])) {
            i += 1;
            continue;
        }
        let mut segs = Vec::new();
        let mut j = i;
        loop {
            let s = j;
            while j < chars.len() && is_ident(chars[j]) {
                j += 1;
            }
            segs.push(chars[s..j].iter().collect::<String>());
            if code_at(&chars, j, "::") && j + 2 < chars.len() && is_ident(chars[j + 2]) {
                j += 2;
            } else {
                break;
            }
        }
        if code_at(&chars, j, "::{") {
            let end = chars[j..].iter().position(|c| *c == '}').map_or(chars.len(), |k| j + k);
            let body: String = chars[j + 3..end].iter().collect();
            for item in body.split(',') {
                let item = item.trim().split(" as ").next().unwrap_or("").trim();
                if !item.is_empty() {
                    let mut p = segs.clone();
                    p.extend(item.split("::").map(str::to_string));
                    out.push(p);
                }
            }
        }
        out.push(segs);
        i = j.max(i + 1);
    }
    out
}

fn code_at(chars: &[char], i: usize, s: &str) -> bool {
    s.chars().enumerate().all(|(k, c)| chars.get(i + k) == Some(&c))
}

/// The module graph of a crate: module → the modules it imports (not its own submodules or ancestors).
fn graph(src: &Path) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: BTreeMap<Vec<String>, String> =
        files.iter().map(|f| (module_of(src, f), std::fs::read_to_string(f).unwrap())).collect();
    let mut g = BTreeMap::new();
    for (m, text) in &modules {
        let mut deps = BTreeSet::new();
        for p in paths(text) {
            let mut target: Vec<String> = Vec::new();
            let mut rest = p.as_slice();
            if rest[0] == "crate" {
                rest = &rest[1..];
            } else {
                target = m.clone();
                while let Some(first) = rest.first().filter(|s| *s == "super" || *s == "self") {
                    if first == "super" {
                        target.pop();
                    }
                    rest = &rest[1..];
                }
            }
            target.extend(rest.iter().cloned());
            while !target.is_empty() && !modules.contains_key(&target) {
                target.pop();
            }
            if !(target.starts_with(m) || m.starts_with(&target)) {
                deps.insert(target);
            }
        }
        g.insert(m.clone(), deps);
    }
    g
}

fn find_cycle(g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Option<Vec<Vec<String>>> {
    fn visit(
        m: &Vec<String>,
        g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
    ) -> Option<Vec<Vec<String>>> {
        state.insert(m.clone(), 1);
        stack.push(m.clone());
        for t in g.get(m).into_iter().flatten() {
            match state.get(t) {
                Some(1) => {
                    let k = stack.iter().position(|s| s == t).unwrap();
                    let mut c = stack[k..].to_vec();
                    c.push(t.clone());
                    return Some(c);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(t, g, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(m.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in g.keys() {
        if !state.contains_key(m) {
            if let Some(c) = visit(m, g, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn no_module_imports_a_module_that_imports_it_back() {
    for c in CRATES {
        let g = graph(&root().join(c));
        if let Some(cycle) = find_cycle(&g) {
            let shown: Vec<String> =
                cycle.iter().map(|m| if m.is_empty() { "crate".into() } else { m.join("::") }).collect();
            panic!("{c}: import cycle {}", shown.join(" -> "));
        }
    }
}

#[test]
fn the_cycle_check_sees_a_cycle() {
    // Its own test: two modules naming each other are a cycle; a module and its submodule are not.
    let dir = std::env::temp_dir().join(format!("ratbez-arch-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("a")).unwrap();
    std::fs::write(dir.join("lib.rs"), "mod a; mod b;").unwrap();
    std::fs::write(dir.join("a/mod.rs"), "mod c; use crate::b::X; use self::c::Y;").unwrap();
    std::fs::write(dir.join("a/c.rs"), "use super::Z;").unwrap();
    std::fs::write(dir.join("b.rs"), "use crate::{a::c::Y, x};").unwrap();
    assert!(find_cycle(&graph(&dir)).is_none());
    std::fs::write(dir.join("b.rs"), "// crate::a::Z in a comment\nuse crate::{a::Z};").unwrap();
    assert!(find_cycle(&graph(&dir)).is_some());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The functions of a source file outside its tests, as (name, first line, length in lines): from the line
/// of `fn` to the line of the brace that closes its body. Braces in strings, characters and comments are
/// skipped; a `#[cfg(test)]` item (the tests module) is left out, as is everything after it.
fn functions(text: &str) -> Vec<(String, usize, usize)> {
    let mut out = Vec::new();
    let lines: Vec<&str> = text.lines().collect();
    let end = lines.iter().position(|l| l.trim_start().starts_with("#[cfg(test)]")).unwrap_or(lines.len());
    let code: Vec<String> = lines[..end].iter().map(|l| without_literals(l)).collect();
    for (i, line) in code.iter().enumerate() {
        let Some(name) = fn_name(line) else { continue };
        let (mut depth, mut opened) = (0i64, false);
        for (j, l) in code.iter().enumerate().skip(i) {
            for c in l.chars() {
                match c {
                    '{' => (depth, opened) = (depth + 1, true),
                    '}' => depth -= 1,
                    ';' if !opened && depth == 0 => break,
                    _ => {}
                }
            }
            if !opened && l.contains(';') && depth == 0 {
                break; // a declaration without a body (a trait method)
            }
            if opened && depth == 0 {
                out.push((name.clone(), i + 1, j - i + 1));
                break;
            }
        }
    }
    out
}

/// The name of the function a line declares, if it declares one.
fn fn_name(line: &str) -> Option<String> {
    let t = line.trim_start();
    let rest = t.split_once("fn ").filter(|(before, _)| {
        before.split_whitespace().all(|w| {
            matches!(w, "pub" | "pub(crate)" | "pub(super)" | "const" | "async" | "unsafe" | "extern" | "\"C\"")
        })
    })?;
    let name: String = rest.1.chars().take_while(|c| is_ident(*c)).collect();
    (!name.is_empty()).then_some(name)
}

/// A line without its comment, string and character literals (their braces are not the code's).
fn without_literals(line: &str) -> String {
    let mut out = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '/' if chars.peek() == Some(&'/') => break,
            '"' => {
                while let Some(d) = chars.next() {
                    match d {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
            }
            '\'' if chars.peek() == Some(&'\\') => {
                // An escaped character literal ('\'', '\n', '\u{7b}'): up to its closing quote.
                chars.next();
                chars.next();
                for d in chars.by_ref() {
                    if d == '\'' {
                        break;
                    }
                }
            }
            '\'' if chars.clone().nth(1) == Some('\'') => {
                // A character literal ('{'); otherwise it is a lifetime ('a) and the line goes on.
                chars.next();
                chars.next();
            }
            _ => out.push(c),
        }
    }
    out
}

#[test]
fn no_function_is_longer_than_100_lines() {
    let mut long = Vec::new();
    for c in CRATES {
        let mut files = Vec::new();
        rust_files(&root().join(c), &mut files);
        for f in files {
            if f.file_name().is_some_and(|n| n == "tests.rs") {
                continue;
            }
            for (name, line, n) in functions(&std::fs::read_to_string(&f).unwrap()) {
                if n > MAX_FUNCTION_LINES {
                    long.push(format!("{}:{line} {name} ({n} lines)", f.strip_prefix(root()).unwrap().display()));
                }
            }
        }
    }
    assert!(long.is_empty(), "functions over {MAX_FUNCTION_LINES} lines: {}", long.join(", "));
}

#[test]
fn the_function_length_check_measures_functions() {
    let text = "fn short() {\n    let s = \"}}\";\n}\n\npub(crate) fn three(x: u8)\n    -> u8 {\n    let c = '{'; let q = '\\'';\n    x\n}\ntrait T {\n    fn decl(&self);\n    fn body(&self) { }\n}\n#[cfg(test)]\nmod tests {\n    fn hidden() {}\n}\n";
    let found = functions(text);
    let names: Vec<(&str, usize, usize)> = found.iter().map(|(n, a, b)| (n.as_str(), *a, *b)).collect();
    assert_eq!(names, [("short", 1, 3), ("three", 5, 5), ("body", 12, 1)]);
}

#[test]
fn no_function_takes_a_location_as_a_string() {
    // The exchange crate's `what: &str` names an entity of the foreign file (`#12=B_SPLINE_CURVE…`, a DXF
    // handle), which has no place in a document yet.
    for c in CRATES.iter().filter(|c| !c.contains("ratbez-exchange")) {
        let mut files = Vec::new();
        rust_files(&root().join(c), &mut files);
        for f in files {
            let text = std::fs::read_to_string(&f).unwrap();
            assert!(!text.contains("what: &str"), "{}: an element's place is an ElementPath", f.display());
        }
    }
}

#[test]
fn the_editor_uses_nothing_that_panics_in_the_browser() {
    // On wasm32-unknown-unknown `std::time::Instant::now()` and `SystemTime::now()` panic and threads cannot
    // be spawned; the page runs the editor's code as it is, so only the desktop's own file dialogs
    // (`app/native.rs`, not compiled for the web) may use them. `web_time::Instant` is std's on the desktop.
    let src = root().join("crates/ratbez-editor/src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    for f in files.iter().filter(|f| !f.ends_with("app/native.rs")) {
        let text = std::fs::read_to_string(f).unwrap();
        for banned in ["std::time::Instant", "time::{Duration, Instant}", "SystemTime", "std::thread::spawn"] {
            assert!(!text.contains(banned), "{}: {banned} fails in the browser", f.display());
        }
    }
}
