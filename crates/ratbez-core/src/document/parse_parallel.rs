//! A large document's parse on rayon's pool. One pass over the bytes (strings and nesting only, no
//! numbers) finds the segments of every curve; the document without them — a few hundred bytes — is parsed
//! as usual, and the segments, most of the bytes, are parsed on the pool. The result is the [`Document`]
//! the plain parse gives; anything this path does not take — any error at all, a layout it does not
//! recognise — is left to the plain parse, whose message names the element.
//!
//! The segments are most of a large document's parse, so they are what goes on the pool. Keeping them as
//! `serde_json::value::RawValue` instead of scanning would check every number once more, which costs about
//! what the pool saves.

use super::{Document, SegmentDoc};

/// Segments in a document from which the parse goes on the pool (below, the plain parse is as fast).
pub const PARALLEL_PARSE_SEGMENTS: usize = 4096;

/// The document in `bytes` parsed on the pool, or `None` where the plain parse should do it: a pool of one
/// thread, a document of fewer than [`PARALLEL_PARSE_SEGMENTS`] segments (or under 64 bytes a segment
/// of that), or any error.
pub(super) fn parse(bytes: &[u8]) -> Option<Document> {
    if rayon::current_num_threads() < 2 || bytes.len() < PARALLEL_PARSE_SEGMENTS * 64 {
        return None;
    }
    let found = scan(bytes)?;
    if found.iter().map(|c| c.segments.len()).sum::<usize>() < PARALLEL_PARSE_SEGMENTS {
        return None;
    }
    // The document with every `"segments"` array emptied.
    let mut shell = Vec::with_capacity(4096);
    let mut at = 0;
    for c in &found {
        shell.extend_from_slice(&bytes[at..=c.open]);
        at = c.close;
    }
    shell.extend_from_slice(&bytes[at..]);
    let mut doc: Document = serde_json::from_slice(&shell).ok()?;
    if doc.curves.len() != found.len() || doc.curves.iter().any(|c| !c.segments.is_empty()) {
        return None;
    }
    for (curve, c) in doc.curves.iter_mut().zip(&found) {
        let r = &c.segments;
        curve.segments =
            crate::parallel::in_order(r.len(), |i| serde_json::from_slice::<SegmentDoc>(&bytes[r[i].0..r[i].1]))
                .ok()?;
    }
    Some(doc)
}

/// Where curve k's `"segments"` array is: its brackets' offsets and each element's byte range.
struct FoundSegments {
    open: usize,
    close: usize,
    segments: Vec<(usize, usize)>,
}

/// The bytes that open or close a string or a container.
const STRUCTURAL: [bool; 256] = {
    let mut t = [false; 256];
    t[b'"' as usize] = true;
    t[b'[' as usize] = true;
    t[b']' as usize] = true;
    t[b'{' as usize] = true;
    t[b'}' as usize] = true;
    t
};

/// The `"segments"` arrays of `{"curves": [{…}, …]}`, one per curve in order, or `None` where the layout is
/// not that of a document (the plain parse then says why) or a curve has none.
fn scan(b: &[u8]) -> Option<Vec<FoundSegments>> {
    // What each open container is, from the root: the root object, `curves`, a curve, its `segments`.
    #[derive(Clone, Copy, PartialEq)]
    enum Role {
        Root,
        Curves,
        Curve,
        Segments,
        Other,
    }
    let mut stack: Vec<Role> = Vec::with_capacity(16);
    let mut found = Vec::new();
    let mut last_key: (usize, usize) = (0, 0);
    // In a `segments` array: what came last, `[` (None), an element (Some(true)) or a comma (Some(false));
    // the separators are checked here because they are cut out of what serde sees.
    let mut after_element: Option<bool> = None;
    let mut i = 0;
    while i < b.len() {
        // Within a segment (most of the bytes: numbers, commas, spaces) only strings and brackets matter.
        if stack.last() == Some(&Role::Other) {
            i += b[i..].iter().position(|&c| STRUCTURAL[c as usize]).unwrap_or(b.len() - i);
            if i == b.len() {
                break;
            }
        }
        match b[i] {
            // A string element of `segments` (not a segment): the plain parse refuses it.
            b'"' if stack.last() == Some(&Role::Segments) => return None,
            b'"' => {
                let start = i + 1;
                i += 1;
                while b.get(i)? != &b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                last_key = (start, i);
            }
            open @ (b'{' | b'[') => {
                let key = &b[last_key.0..last_key.1];
                let role = match (stack.last(), open) {
                    (None, b'{') => Role::Root,
                    (Some(Role::Root), b'[') if key == b"curves" => Role::Curves,
                    (Some(Role::Curves), b'{') => Role::Curve,
                    (Some(Role::Curve), b'[') if key == b"segments" => {
                        found.push(FoundSegments { open: i, close: 0, segments: Vec::new() });
                        after_element = None;
                        Role::Segments
                    }
                    (Some(Role::Segments), _) => {
                        if after_element == Some(true) {
                            return None;
                        }
                        after_element = Some(true);
                        found.last_mut()?.segments.push((i, 0));
                        Role::Other
                    }
                    (None, _) => return None,
                    _ => Role::Other,
                };
                stack.push(role);
                last_key = (0, 0);
            }
            b'}' | b']' => {
                let role = stack.pop()?;
                if role == Role::Segments {
                    if after_element == Some(false) {
                        return None;
                    }
                    found.last_mut()?.close = i;
                } else if stack.last() == Some(&Role::Segments) {
                    found.last_mut()?.segments.last_mut()?.1 = i + 1;
                }
                last_key = (0, 0);
            }
            b',' if stack.last() == Some(&Role::Segments) => {
                if after_element != Some(true) {
                    return None;
                }
                after_element = Some(false);
            }
            // A scalar element of `segments` (not a segment): the plain parse refuses it.
            c if stack.last() == Some(&Role::Segments) && !c.is_ascii_whitespace() && c != b',' => return None,
            _ => {}
        }
        i += 1;
    }
    let curves = found.len();
    (stack.is_empty() && curves > 0).then_some(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A document of one curve of `n` quadratic segments, segment 7 with `extra` after its fields.
    fn chain(n: usize, extra: &str) -> String {
        let seg = |i: usize| {
            let x = i as f64;
            let more = if i == 7 { extra } else { "" };
            format!(
                r#"{{"points": [[{x}, 0.0], [{}, 1e-3], [{}, 0.0]], "weights": [1.0, 0.7, 1.0]{more}}}"#,
                x + 0.5,
                x + 1.0
            )
        };
        let segs: Vec<String> = (0..n).map(seg).collect();
        format!(
            r#"{{"ratbez": 1, "curves": [{{"name": "a \"quoted\" chain", "segments": [{}], "fairing": {{"criterion": "stiffness"}}}}], "surfaces": []}}"#,
            segs.join(", ")
        )
    }

    fn pool() -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap()
    }

    #[test]
    fn gives_the_document_the_plain_parse_gives() {
        let text = chain(PARALLEL_PARSE_SEGMENTS + 10, r#", "interval": [7.0, 8.5]"#);
        let plain: Document = serde_json::from_str(&text).unwrap();
        let parallel = pool().install(|| parse(text.as_bytes())).expect("taken by the parallel path");
        assert_eq!(parallel, plain);
        assert_eq!(parallel.curves[0].segments[7].interval, Some([7.0, 8.5]));
        // Several curves, written in ratbez's own layout.
        let mut three = plain.clone();
        let mut short = plain.curves[0].clone();
        short.segments.truncate(3);
        short.name = "short".into();
        three.curves.insert(0, short);
        three.curves.push(plain.curves[0].clone());
        let text = super::super::json_format::to_string(&three).unwrap();
        assert_eq!(pool().install(|| parse(text.as_bytes())), Some(three));
    }

    #[test]
    fn strings_with_brackets_quotes_and_the_word_segments_do_not_confuse_the_scan() {
        let text = chain(PARALLEL_PARSE_SEGMENTS + 10, "").replacen(
            r#""a \"quoted\" chain""#,
            r#""a \"segments\": [{]} \\""#,
            1,
        );
        let plain: Document = serde_json::from_str(&text).unwrap();
        assert_eq!(plain.curves[0].name, r#"a "segments": [{]} \"#);
        assert_eq!(pool().install(|| parse(text.as_bytes())), Some(plain));
    }

    #[test]
    fn leaves_small_documents_one_thread_and_every_error_to_the_plain_parse() {
        let big = chain(PARALLEL_PARSE_SEGMENTS + 10, "");
        assert!(pool().install(|| parse(chain(100, "").as_bytes())).is_none());
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        assert!(one.install(|| parse(big.as_bytes())).is_none());
        for bad in [r#", "colour": 3"#, r#", "weights": [1.0]"#, r#", "interval": "x""#] {
            let text = chain(PARALLEL_PARSE_SEGMENTS + 10, bad);
            assert!(pool().install(|| parse(text.as_bytes())).is_none(), "{bad}");
            // …where the plain parse refuses it, naming the element.
            let e = Document::from_json(&text).unwrap_err().to_string();
            assert!(e.contains("segments[7]"), "{bad}: {e}");
        }
        // Elements that are not segments, and separators serde never sees on this path (cut out with the
        // segments): a double comma, a missing one, a trailing one.
        let broken = [
            (r#"}, "oops", {"weights": [1.0]"#, "segments[8]"),
            (r#"}, 3, {"weights": [1.0]"#, "segments[8]"),
            (r#"}, , {"weights": [1.0]"#, "segments"),
            (r#"} {"weights": [1.0]"#, "segments"),
        ];
        for (bad, at) in broken {
            let text = chain(PARALLEL_PARSE_SEGMENTS + 10, bad);
            assert!(pool().install(|| parse(text.as_bytes())).is_none(), "{bad}");
            let e = Document::from_json(&text).unwrap_err().to_string();
            assert!(e.contains(at), "{bad}: {e}");
        }
        let trailing = big.replacen("]}], \"fairing\"", "]},], \"fairing\"", 1);
        assert_ne!(trailing, big);
        assert!(Document::from_json(&trailing).is_err());
        assert!(pool().install(|| parse(trailing.as_bytes())).is_none());
        let unknown_top = big.replacen(r#""surfaces": []"#, r#""surfaces": [], "layers": []"#, 1);
        assert!(pool().install(|| parse(unknown_top.as_bytes())).is_none());
    }
}
