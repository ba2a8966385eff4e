//! Typed locations of elements in a document, carried by errors and reports.
//!
//! An [`ElementPath`] displays exactly as a person reads it in a message — `curves[0] "wing".segments[2]
//! .weights[1]` — but is built from steps, so code that knows *where* something is passes the place, not
//! a string it formatted.

use std::fmt;

/// One step of an [`ElementPath`].
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum PathStep {
    /// An element with no place in a document (made by a plain constructor): shown as its kind —
    /// `segment`, `curve`, `patch`, `triangle`, `grid`, `fairing`.
    Element(&'static str),
    /// `curves[index] "name"`.
    Curve {
        /// Index in the document's `curves`.
        index: usize,
        /// The curve's name (shown quoted, escaped).
        name: String,
    },
    /// `surfaces[index] "name"`.
    Surface {
        /// Index in the document's `surfaces`.
        index: usize,
        /// The surface's name (shown quoted, escaped).
        name: String,
    },
    /// `.field`: a named field (`segments`, `points`, `weights`, `interval`, `fairing`, `alpha`, …).
    Field(&'static str),
    /// `[k]`: an entry of the array the previous step names.
    Index(usize),
}

/// Where an element sits: a curve or surface of a document, and the steps below it.
///
/// ```
/// use ratbez_core::ElementPath;
/// let p = ElementPath::curve(0, "wing").segment(2).weight(1);
/// assert_eq!(p.to_string(), r#"curves[0] "wing".segments[2].weights[1]"#);
/// assert_eq!(ElementPath::element("segment").point(3).to_string(), "segment.points[3]");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct ElementPath {
    steps: Vec<PathStep>,
}

impl ElementPath {
    /// An element outside any document, shown as `kind` (`segment`, `patch`, …).
    pub fn element(kind: &'static str) -> Self {
        ElementPath { steps: vec![PathStep::Element(kind)] }
    }

    /// `curves[index] "name"`.
    pub fn curve(index: usize, name: &str) -> Self {
        ElementPath { steps: vec![PathStep::Curve { index, name: name.to_string() }] }
    }

    /// `surfaces[index] "name"`.
    pub fn surface(index: usize, name: &str) -> Self {
        ElementPath { steps: vec![PathStep::Surface { index, name: name.to_string() }] }
    }

    /// This path followed by `step`.
    pub fn then(&self, step: PathStep) -> Self {
        // One allocation (a clone then a push grew the clone's exact-size buffer: two per segment path).
        let mut steps = Vec::with_capacity(self.steps.len() + 1);
        steps.extend(self.steps.iter().cloned());
        steps.push(step);
        ElementPath { steps }
    }

    /// `.name`.
    pub fn field(&self, name: &'static str) -> Self {
        self.then(PathStep::Field(name))
    }

    /// `[k]`.
    pub fn index(&self, k: usize) -> Self {
        self.then(PathStep::Index(k))
    }

    /// `.name[k]`.
    pub fn entry(&self, name: &'static str, k: usize) -> Self {
        self.field(name).index(k)
    }

    /// `.segments[j]`.
    pub fn segment(&self, j: usize) -> Self {
        self.entry("segments", j)
    }

    /// `.patches[k]`.
    pub fn patch(&self, k: usize) -> Self {
        self.entry("patches", k)
    }

    /// `.points[k]`.
    pub fn point(&self, k: usize) -> Self {
        self.entry("points", k)
    }

    /// `.weights[k]`.
    pub fn weight(&self, k: usize) -> Self {
        self.entry("weights", k)
    }

    /// The steps, outermost first.
    pub fn steps(&self) -> &[PathStep] {
        &self.steps
    }

    /// True when this path begins with every step of `prefix`.
    pub fn starts_with(&self, prefix: &ElementPath) -> bool {
        self.steps.starts_with(&prefix.steps)
    }

    /// This path placed under `outer`: a plain constructor's kind (`segment`, `patch`, …) stands for the
    /// element itself and is replaced by `outer`; a path already under `outer` is kept; anything else is
    /// appended to `outer`.
    pub fn under(self, outer: &ElementPath) -> ElementPath {
        if self.starts_with(outer) {
            return self;
        }
        let rest = match self.steps.first() {
            Some(PathStep::Element(_)) => &self.steps[1..],
            _ => &self.steps[..],
        };
        let mut steps = outer.steps.clone();
        steps.extend_from_slice(rest);
        ElementPath { steps }
    }
}

impl fmt::Display for ElementPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, step) in self.steps.iter().enumerate() {
            match step {
                PathStep::Element(kind) => write!(f, "{}{kind}", if i == 0 { "" } else { "." })?,
                // `{:?}` escapes quotes and control characters, so a name cannot fake terminal output.
                PathStep::Curve { index, name } => write!(f, "curves[{index}] {name:?}")?,
                PathStep::Surface { index, name } => write!(f, "surfaces[{index}] {name:?}")?,
                PathStep::Field(name) => write!(f, "{}{name}", if i == 0 { "" } else { "." })?,
                PathStep::Index(k) => write!(f, "[{k}]")?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displays_as_messages_always_did() {
        let c = ElementPath::curve(1, "a\"b\n");
        assert_eq!(c.segment(0).field("interval").to_string(), r#"curves[1] "a\"b\n".segments[0].interval"#);
        let s = ElementPath::surface(0, "s").patch(2).point(1).index(3);
        assert_eq!(s.to_string(), r#"surfaces[0] "s".patches[2].points[1][3]"#);
    }

    #[test]
    fn under_replaces_the_generic_kind_and_keeps_a_located_path() {
        let outer = ElementPath::curve(0, "c").segment(2);
        let inner = ElementPath::element("segment").weight(1);
        assert_eq!(inner.under(&outer), outer.weight(1));
        assert_eq!(outer.weight(1).under(&outer), outer.weight(1));
        assert_eq!(ElementPath::default().under(&outer), outer);
    }
}
