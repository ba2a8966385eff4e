//! STEP curve entities as rational Bézier segments, in the entity's own parameter.

use glam::DVec3;
use ratbez_core::curve::RationalBezier;

use super::entities::{describe, Entity, Model};
use super::part21::Value;
use crate::error::Result;
use crate::nurbs::{ccw_end, line, Ellipse, NurbsCurve};
use crate::pieces::{chain, cut, reversed};

/// Entities read as curves.
pub const CURVE_ENTITIES: &[&str] = &[
    "B_SPLINE_CURVE_WITH_KNOTS",
    "B_SPLINE_CURVE",
    "BEZIER_CURVE",
    "UNIFORM_CURVE",
    "QUASI_UNIFORM_CURVE",
    "LINE",
    "CIRCLE",
    "ELLIPSE",
    "POLYLINE",
    "TRIMMED_CURVE",
    "COMPOSITE_CURVE",
    "SURFACE_CURVE",
    "SEAM_CURVE",
    "BOUNDED_CURVE",
];

/// Curve entities ratbez cannot represent exactly (named in the skipped list).
pub const UNSUPPORTED_CURVES: &[&str] =
    &["OFFSET_CURVE_3D", "OFFSET_CURVE_2D", "HYPERBOLA", "PARABOLA", "CLOTHOID", "PCURVE"];

/// The STEP entities that are one B-spline curve.
const BSPLINE_CURVES: [&str; 5] =
    ["B_SPLINE_CURVE", "B_SPLINE_CURVE_WITH_KNOTS", "BEZIER_CURVE", "UNIFORM_CURVE", "QUASI_UNIFORM_CURVE"];

impl Model<'_> {
    /// Curve entity `e` as the B-spline it is, or `None` when it is not one: a B-spline entity, or a
    /// TRIMMED_CURVE of one over its whole domain in its own sense (as OpenCASCADE writes every B-spline).
    pub fn bspline_entity(&self, e: &Entity) -> Option<Result<NurbsCurve>> {
        if BSPLINE_CURVES.iter().any(|n| e.is(n)) {
            return Some(self.bspline(e));
        }
        if e.name() != "TRIMMED_CURVE" {
            return None;
        }
        let basis = self.get(e.reference("TRIMMED_CURVE", 1).ok()?, e).ok()?;
        if !BSPLINE_CURVES.iter().any(|n| basis.is(n)) || !e.boolean("TRIMMED_CURVE", 4).ok()? {
            return None;
        }
        let t1 = self.trim(e, &basis, e.list("TRIMMED_CURVE", 2).ok()?).ok()?;
        let t2 = self.trim(e, &basis, e.list("TRIMMED_CURVE", 3).ok()?).ok()?;
        let c = self.bspline(&basis).ok()?;
        c.validate(&e.label()).ok()?;
        let [a, b] = c.domain();
        let tol = 1e-12 * (b - a);
        ((t1 - a).abs() <= tol && (t2 - b).abs() <= tol).then_some(Ok(c))
    }

    /// The segments of curve entity `e` (their intervals the entity's parameter).
    pub fn curve(&self, e: &Entity) -> Result<Vec<RationalBezier>> {
        if let Some(c) = self.bspline_entity(e) {
            return c?.to_segments(&e.label());
        }
        match e.name() {
            "LINE" => Err(e.err("an unbounded LINE (only a TRIMMED_CURVE of a line has an end)")),
            "CIRCLE" | "ELLIPSE" => {
                let el = self.ellipse(e)?;
                el.arc(0.0, 2.0 * std::f64::consts::PI, &e.label())
            }
            "POLYLINE" => {
                let pts =
                    e.references("POLYLINE", 1)?.into_iter().map(|r| self.point(r, e)).collect::<Result<Vec<_>>>()?;
                if pts.len() < 2 {
                    return Err(e.err("a polyline of fewer than 2 points"));
                }
                (0..pts.len() - 1).map(|i| line(pts[i], pts[i + 1], [i as f64, i as f64 + 1.0], &e.label())).collect()
            }
            "TRIMMED_CURVE" => self.trimmed(e),
            "COMPOSITE_CURVE" => self.composite(e),
            "SURFACE_CURVE" | "SEAM_CURVE" => {
                let c = self.get(e.reference(e.name(), 1)?, e)?;
                self.curve(&c)
            }
            other => Err(e.err(format!("{other} is not a curve ratbez reads"))),
        }
    }

    /// A composite curve: its segments in order, each reversed where its sense is false. A segment on an
    /// unbounded LINE is the line's piece between the neighbouring segments' ends, as OpenCASCADE bounds it.
    fn composite(&self, e: &Entity) -> Result<Vec<RationalBezier>> {
        let mut parts: Vec<Option<Vec<RationalBezier>>> = Vec::new();
        for r in e.references("COMPOSITE_CURVE", 1)? {
            let seg = self.get(r, e)?;
            let name = seg.name();
            if name != "COMPOSITE_CURVE_SEGMENT" && name != "REPARAMETRISED_COMPOSITE_CURVE_SEGMENT" {
                return Err(e.err(format!("#{r} should be a COMPOSITE_CURVE_SEGMENT, found {name}")));
            }
            let same = seg.boolean(name, 1)?;
            let parent = self.get(seg.reference(name, 2)?, &seg)?;
            if parent.name() == "LINE" {
                parts.push(None);
                continue;
            }
            let s = self.curve(&parent)?;
            parts.push(Some(if same { s } else { reversed(&s) }));
        }
        let n = parts.len();
        let end_of = |k: usize, last: bool| -> Option<DVec3> {
            let segs = parts.get(k)?.as_ref()?;
            let s = if last { segs.last()? } else { segs.first()? };
            Some(if last { s.points()[s.degree()] } else { s.points()[0] })
        };
        let mut filled = Vec::with_capacity(n);
        for (k, part) in parts.iter().enumerate() {
            match part {
                Some(s) => filled.push(s.clone()),
                None => {
                    let (a, b) = match (k.checked_sub(1).and_then(|p| end_of(p, true)), end_of(k + 1, false)) {
                        (Some(a), Some(b)) if a != b => (a, b),
                        _ => {
                            return Err(e.err(
                                "a segment on an unbounded LINE without two distinct neighbouring segment ends to \
                                 bound it",
                            ))
                        }
                    };
                    filled.push(vec![line(a, b, [0.0, a.distance(b)], &e.label())?]);
                }
            }
        }
        chain(filled).ok_or_else(|| e.err("a composite curve of no segments"))
    }

    /// A B-spline curve entity, simple or complex (with RATIONAL_B_SPLINE_CURVE), Bézier or uniform.
    fn bspline(&self, e: &Entity) -> Result<NurbsCurve> {
        let base = if e.is("B_SPLINE_CURVE") { "B_SPLINE_CURVE" } else { e.name() };
        // A simple instance carries all attributes in one list; a complex one splits them by supertype.
        let simple = e.inst.parts.len() == 1;
        let off = usize::from(simple);
        let degree = e.count(base, off)?;
        let poles = e.references(base, off + 1)?.into_iter().map(|r| self.point(r, e)).collect::<Result<Vec<_>>>()?;
        let n = poles.len();
        let knots = if e.is("B_SPLINE_CURVE_WITH_KNOTS") {
            let k = if simple { 6 } else { 0 };
            let mults = e.numbers("B_SPLINE_CURVE_WITH_KNOTS", k)?;
            let values = e.numbers("B_SPLINE_CURVE_WITH_KNOTS", k + 1)?;
            expand_knots(e, &mults, &values)?
        } else if e.is("BEZIER_CURVE") {
            [vec![0.0; n], vec![1.0; n]].concat()
        } else if e.is("UNIFORM_CURVE") {
            (0..n + degree + 1).map(|i| i as f64 - degree as f64).collect()
        } else if e.is("QUASI_UNIFORM_CURVE") {
            let spans = n.saturating_sub(degree) as f64;
            (0..n + degree + 1).map(|i| (i as f64 - degree as f64).clamp(0.0, spans)).collect()
        } else {
            return Err(e.err(
                "a B-spline curve without knots (no B_SPLINE_CURVE_WITH_KNOTS, BEZIER_CURVE or UNIFORM_CURVE part)",
            ));
        };
        let weights =
            if e.is("RATIONAL_B_SPLINE_CURVE") { e.numbers("RATIONAL_B_SPLINE_CURVE", 0)? } else { vec![1.0; n] };
        let c = NurbsCurve { degree, knots, poles, weights };
        c.validate(&e.label())?;
        Ok(c)
    }

    /// A CIRCLE or ELLIPSE.
    fn ellipse(&self, e: &Entity) -> Result<Ellipse> {
        let name = e.name();
        let (center, x, y) = self.placement(e.reference(name, 1)?, e)?;
        let a = e.number(name, 2)? * self.length;
        let b = if name == "ELLIPSE" { e.number(name, 3)? * self.length } else { a };
        if !(a > 0.0 && b > 0.0) {
            return Err(e.err(format!("radii must be > 0, got {a}, {b}")));
        }
        Ok(Ellipse { center, x, y, a, b })
    }

    /// TRIMMED_CURVE(name, basis, trim1, trim2, sense, preference): the basis between the two trims, each a
    /// PARAMETER_VALUE or a point on the basis (lines and conics); `sense` .F. runs it backwards.
    fn trimmed(&self, e: &Entity) -> Result<Vec<RationalBezier>> {
        let basis = self.get(e.reference("TRIMMED_CURVE", 1)?, e)?;
        let t1 = self.trim(e, &basis, e.list("TRIMMED_CURVE", 2)?)?;
        let t2 = self.trim(e, &basis, e.list("TRIMMED_CURVE", 3)?)?;
        let sense = e.boolean("TRIMMED_CURVE", 4)?;
        let (lo, hi) = if sense { (t1, t2) } else { (t2, t1) };
        let segs = match basis.name() {
            "LINE" => {
                let (p, d) = self.line(&basis)?;
                if hi <= lo {
                    return Err(e.err(format!("trims {t1}, {t2} give an empty piece of the line")));
                }
                vec![line(p + lo * d, p + hi * d, [lo, hi], &e.label())?]
            }
            "CIRCLE" | "ELLIPSE" => {
                let el = self.ellipse(&basis)?;
                el.arc(lo, ccw_end(lo, hi), &e.label())?
            }
            _ => {
                let segs = self.curve(&basis)?;
                cut(&segs, lo, hi)
                    .ok_or_else(|| e.err(format!("the trims {t1}, {t2} leave nothing of the basis curve")))?
            }
        };
        Ok(if sense { segs } else { reversed(&segs) })
    }

    /// A trim select list: PARAMETER_VALUE preferred, else a point projected on a line or conic.
    fn trim(&self, e: &Entity, basis: &Entity, list: &[Value]) -> Result<f64> {
        for v in list {
            if let Value::Typed(t) = v {
                let (n, inner) = &**t;
                if &**n == "PARAMETER_VALUE" && inner.len() == 1 {
                    let t = e.as_number(&inner[0], "a PARAMETER_VALUE")?;
                    return Ok(if matches!(basis.name(), "CIRCLE" | "ELLIPSE") { t * self.angle } else { t });
                }
            }
        }
        let Some(Value::Ref(r)) = list.iter().find(|v| matches!(v, Value::Ref(_))) else {
            return Err(e.err(format!(
                "a trim with neither a parameter nor a point: {}",
                list.iter().map(describe).collect::<Vec<_>>().join(", ")
            )));
        };
        let p = self.point(*r, e)?;
        match basis.name() {
            "LINE" => {
                let (o, d) = self.line(basis)?;
                Ok((p - o).dot(d) / d.length_squared())
            }
            "CIRCLE" | "ELLIPSE" => {
                let el = self.ellipse(basis)?;
                let q = p - el.center;
                Ok((q.dot(el.y) / el.b).atan2(q.dot(el.x) / el.a))
            }
            other => Err(e.err(format!("a trim of a {other} by a point only (ratbez needs its PARAMETER_VALUE)"))),
        }
    }

    /// LINE(name, point, VECTOR(name, direction, magnitude)) as (point, velocity).
    pub(super) fn line(&self, e: &Entity) -> Result<(DVec3, DVec3)> {
        let p = self.point(e.reference("LINE", 1)?, e)?;
        let v = self.get(e.reference("LINE", 2)?, e)?;
        if v.name() != "VECTOR" {
            return Err(e.err(format!("the line's direction should be a VECTOR, found {}", v.name())));
        }
        let d = self.direction(v.reference("VECTOR", 1)?, &v)?;
        Ok((p, d * v.number("VECTOR", 2)? * self.length))
    }
}

/// Knot values repeated by their multiplicities.
fn expand_knots(e: &Entity, mults: &[f64], values: &[f64]) -> Result<Vec<f64>> {
    if mults.len() != values.len() {
        return Err(e.err(format!("{} knot multiplicities for {} knots", mults.len(), values.len())));
    }
    // Their sum is the knot count, which the curve's pole count bounds: refuse absurd ones before expanding.
    let total: f64 = mults.iter().sum();
    if total.is_nan() || total > 1e6 {
        return Err(e.err(format!("the knot multiplicities add up to {total}, more than a curve of ratbez can have")));
    }
    let mut out = Vec::new();
    for (k, (&m, &v)) in mults.iter().zip(values).enumerate() {
        if m.fract() != 0.0 || !(1.0..=1e6).contains(&m) {
            return Err(e.err(format!("knot multiplicity {k} is {m}")));
        }
        out.extend(std::iter::repeat_n(v, m as usize));
    }
    Ok(out)
}
