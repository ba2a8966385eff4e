//! Named settings of the criteria, instead of positional pairs.

/// The stiffness density α‖X''‖² + β‖X'''‖² (chapter 3; (6.1) for triangles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stiffness {
    /// Weight of the second derivative.
    pub alpha: f64,
    /// Weight of the third derivative.
    pub beta: f64,
}

/// The factors a0, a1 of the criterion's two evaluation points: the segment's ends (3.5) or the two
/// parameters a < b (3.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndFactors {
    /// Factor of the first point (u0, or a).
    pub a0: f64,
    /// Factor of the second point (u1, or b).
    pub a1: f64,
}

impl EndFactors {
    /// Both points count alike, a0 = a1 = ½ (the document's default).
    pub const EQUAL: EndFactors = EndFactors { a0: 0.5, a1: 0.5 };
}

/// The two local parameters 0 < a < b < 1 of the two-point form (Prop. 3.6, criterion (3.7)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoParameters {
    /// The first parameter.
    pub a: f64,
    /// The second parameter.
    pub b: f64,
    /// The two weights solved from w(a) = w(b) = 1; by default those whose abscissae i/n are closest to
    /// a and b (the remark after Prop. 3.7).
    pub eliminate: Option<[usize; 2]>,
}

impl TwoParameters {
    /// At a and b, eliminating the default weights.
    pub fn new(a: f64, b: f64) -> Self {
        TwoParameters { a, b, eliminate: None }
    }

    /// The same parameters, eliminating weights `i` and `j`.
    pub fn eliminating(self, [i, j]: [usize; 2]) -> Self {
        TwoParameters { eliminate: Some([i, j]), ..self }
    }
}
