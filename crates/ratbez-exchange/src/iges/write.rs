//! IGES export: each curve as one entity 126, each surface as entity 128 (one per grid, or per patch when
//! a grid's weights cannot be shared), names as the 8-character entity label and in full as a Name property
//! (406 form 15). Millimetres (unit flag 2).

use ratbez_core::document::Document;

use crate::error::Result;
use crate::export::{curve_nurbs, document_surface_nurbs};
use crate::nurbs::{NurbsCurve, NurbsSurface};
use crate::pcurve::{edge_on_surface, OnSurface, FIT_TOL};
use crate::step::real;
use ratbez_core::curve::RationalBezier;

/// Records of one section, 72 columns of data each.
struct Section {
    letter: char,
    lines: Vec<String>,
}

impl Section {
    fn push(&mut self, body: &str) {
        let n = self.lines.len() + 1;
        self.lines.push(format!("{body:<72}{}{n:>7}", self.letter));
    }
}

/// Hollerith form of a string. IGES text is ASCII: other characters are written as STEP writes them
/// (`\X2\00A7\X0\`), which the reader decodes.
fn hollerith(s: &str) -> String {
    let t = crate::step::part21::encode_string(s);
    let t = &t[1..t.len() - 1];
    // encode_string doubles quotes for Part 21; IGES strings need no escaping of them.
    let t = t.replace("''", "'");
    format!("{}H{t}", t.len())
}

/// An IGES real: shortest round-trip decimal with a point.
fn num(x: f64) -> String {
    real(x)
}

struct Writer {
    d: Section,
    p: Section,
}

impl Writer {
    /// Add an entity with its parameters; returns its DE number.
    fn entity(&mut self, kind: u32, form: u32, params: &[String], label: &str, status: &str) -> usize {
        let de = self.d.lines.len() + 1;
        let first = self.p.lines.len() + 1;
        // Whole tokens per 64-column record, the DE pointer in columns 65-72.
        let mut tokens: Vec<String> = std::iter::once(kind.to_string()).chain(params.iter().cloned()).collect();
        if let Some(last) = tokens.last_mut() {
            last.push(';');
        }
        let n = tokens.len();
        let mut line = String::new();
        for (k, t) in tokens.into_iter().enumerate() {
            let t = if k + 1 < n { format!("{t},") } else { t };
            if !line.is_empty() && line.len() + t.len() > 64 {
                self.p.push(&format!("{line:<64}{de:>8}"));
                line.clear();
            }
            // A token longer than a record (a long Hollerith name) is split across records.
            let mut t = t.as_str();
            while t.len() > 64 {
                let cut = (0..=64).rev().find(|&i| t.is_char_boundary(i)).unwrap_or(0);
                self.p.push(&format!("{:<64}{de:>8}", &t[..cut]));
                t = &t[cut..];
            }
            line.push_str(t);
        }
        if !line.is_empty() {
            self.p.push(&format!("{line:<64}{de:>8}"));
        }
        let count = self.p.lines.len() + 1 - first;
        let label: String = label.chars().filter(|c| (' '..='~').contains(c)).take(8).collect();
        let f = |v: &str| format!("{v:>8}");
        self.d.push(
            &[f(&kind.to_string()), f(&first.to_string()), f("0"), f("0"), f("0"), f("0"), f("0"), f("0"), f(status)]
                .concat(),
        );
        self.d.push(
            &[
                f(&kind.to_string()),
                f("0"),
                f("0"),
                f(&count.to_string()),
                f(&form.to_string()),
                f(""),
                f(""),
                f(&label),
                f("0"),
            ]
            .concat(),
        );
        de
    }

    fn name(&mut self, name: &str) -> usize {
        self.entity(406, 15, &["1".into(), hollerith(name)], "NAME", "00000200")
    }

    fn curve(&mut self, name: &str, c: &NurbsCurve) -> usize {
        let prop = self.name(name);
        self.curve_entity(c, name, "00000000", Some(prop))
    }

    /// A 126 with the directory entry status `status` and, if any, a name property.
    fn curve_entity(&mut self, c: &NurbsCurve, label: &str, status: &str, prop: Option<usize>) -> usize {
        let n = c.poles.len();
        let polynomial = c.weights.iter().all(|&w| w == c.weights[0]);
        let mut v = vec![
            (n - 1).to_string(),
            c.degree.to_string(),
            "0".into(),
            "0".into(),
            u8::from(polynomial).to_string(),
            "0".into(),
        ];
        v.extend(c.knots.iter().map(|&k| num(k)));
        v.extend(c.weights.iter().map(|&w| num(w)));
        for p in &c.poles {
            v.extend([num(p.x), num(p.y), num(p.z)]);
        }
        let [a, b] = c.domain();
        // The unit normal of a planar curve (PROP1 = 0 here: ignored, but the fields are part of the entity).
        v.extend([num(a), num(b), "0.".into(), "0.".into(), "0.".into()]);
        // The back pointers: no associativities, one property (the name) or none.
        match prop {
            Some(p) => v.extend(["0".into(), "1".into(), p.to_string()]),
            None => v.extend(["0".into(), "0".into()]),
        }
        self.entity(126, 0, &v, label, status)
    }

    fn surface(&mut self, name: &str, s: &NurbsSurface) -> usize {
        self.surface_entity(name, s, "00000000")
    }

    fn surface_entity(&mut self, name: &str, s: &NurbsSurface, status: &str) -> usize {
        let prop = self.name(name);
        let (nu, nv) = (s.poles.len(), s.poles[0].len());
        let polynomial = s.weights.iter().flatten().all(|&w| w == s.weights[0][0]);
        let mut v = vec![(nu - 1).to_string(), (nv - 1).to_string(), s.degree[0].to_string(), s.degree[1].to_string()];
        v.extend(["0", "0", if polynomial { "1" } else { "0" }, "0", "0"].map(String::from));
        v.extend(s.knots_u.iter().map(|&k| num(k)));
        v.extend(s.knots_v.iter().map(|&k| num(k)));
        // u fastest.
        for j in 0..nv {
            for i in 0..nu {
                v.push(num(s.weights[i][j]));
            }
        }
        for j in 0..nv {
            for i in 0..nu {
                let p = s.poles[i][j];
                v.extend([num(p.x), num(p.y), num(p.z)]);
            }
        }
        let (u0, u1) = (s.knots_u[s.degree[0]], s.knots_u[nu]);
        let (v0, v1) = (s.knots_v[s.degree[1]], s.knots_v[nv]);
        v.extend([num(u0), num(u1), num(v0), num(v1)]);
        v.extend(["0".into(), "1".into(), prop.to_string()]);
        self.entity(128, 0, &v, name, status)
    }
}

/// Directory entry status of an entity that is part of another (physically dependent), and of a
/// parameter-space curve among those (use flag 05).
const DEPENDENT: &str = "00010000";
const PARAMETRIC: &str = "00010500";

impl Writer {
    /// A trimmed surface (144) on `s`: the loop of the largest area in (u, v) its outer boundary, the others
    /// its inner ones; each a 142 curve on the surface with its parameter-space curve (a 102 of one 126 per
    /// trim curve, preferred) and its model-space curve (the same on the surface as it is now, within
    /// [`FIT_TOL`] of its size).
    fn trimmed_surface(&mut self, name: &str, s: &NurbsSurface, loops: &[Vec<Vec<RationalBezier>>]) -> Result<usize> {
        let surface = s.to_bspline(&ratbez_core::ElementPath::element("trimmed surface"))?;
        let tol = FIT_TOL * OnSurface::new(&surface).size;
        let sp = self.surface_entity(name, s, DEPENDENT);
        let area = |l: &Vec<Vec<RationalBezier>>| {
            let pts: Vec<glam::DVec2> = l.iter().flatten().map(|s| s.points()[0].truncate()).collect();
            let n = pts.len();
            (0..n).map(|i| pts[i].perp_dot(pts[(i + 1) % n])).sum::<f64>().abs()
        };
        let outer = (0..loops.len()).max_by(|&a, &b| area(&loops[a]).total_cmp(&area(&loops[b]))).unwrap_or(0);
        let mut inner = Vec::new();
        let mut outer_de = 0;
        for (k, l) in loops.iter().enumerate() {
            let uv: Vec<usize> = l
                .iter()
                .map(|c| Ok(self.curve_entity(&NurbsCurve::from_segments(c)?, "", PARAMETRIC, None)))
                .collect::<Result<_>>()?;
            let model: Vec<usize> = l
                .iter()
                .map(|c| {
                    let c3 = NurbsCurve::from_segments(&edge_on_surface(&surface, c, tol)?)?;
                    Ok(self.curve_entity(&c3, "", DEPENDENT, None))
                })
                .collect::<Result<_>>()?;
            let composite = |w: &mut Writer, members: &[usize], status: &str| {
                let mut v = vec![members.len().to_string()];
                v.extend(members.iter().map(usize::to_string));
                w.entity(102, 0, &v, "", status)
            };
            let (b, c) = (composite(self, &uv, PARAMETRIC), composite(self, &model, DEPENDENT));
            let params = ["0".to_string(), sp.to_string(), b.to_string(), c.to_string(), "1".into()];
            let cos = self.entity(142, 0, &params, "", DEPENDENT);
            if k == outer {
                outer_de = cos;
            } else {
                inner.push(cos);
            }
        }
        let mut v = vec![sp.to_string(), "1".into(), inner.len().to_string(), outer_de.to_string()];
        v.extend(inner.iter().map(usize::to_string));
        Ok(self.entity(144, 0, &v, name, "00000000"))
    }
}

/// The whole document as an IGES 5.3 file, and what of it the file does not hold.
pub fn write_iges(doc: &Document, file_name: &str) -> Result<(String, Vec<String>)> {
    let mut skipped = Vec::new();
    let mut w = Writer { d: Section { letter: 'D', lines: Vec::new() }, p: Section { letter: 'P', lines: Vec::new() } };
    for (i, c) in doc.curves.iter().enumerate() {
        w.curve(&c.name, &curve_nurbs(doc, i)?);
    }
    for (i, s) in doc.surfaces.iter().enumerate() {
        let nurbs = document_surface_nurbs(doc, i)?;
        if let (Some(trim), [(one, true)]) = (&s.trim, &nurbs[..]) {
            let edges = trim.edges(&ratbez_core::document::surface_path(i, s).field("trim"))?;
            w.trimmed_surface(&s.name, one, &edges)?;
            continue;
        }
        if s.trim.is_some() {
            skipped.push(format!("surface {i} {:?}: its trim (its patches are not one B-spline surface)", s.name));
        }
        for (k, (n, whole)) in nurbs.iter().enumerate() {
            let name = if *whole { s.name.clone() } else { format!("{} patch {k}", s.name) };
            w.surface(&name, n);
        }
    }
    let mut start = Section { letter: 'S', lines: Vec::new() };
    start.push("ratbez export: rational B-spline curves (126) and surfaces (128)");
    let g = [
        "1H,".to_string(),
        "1H;".into(),
        hollerith("ratbez"),
        hollerith(&file_name.chars().take(50).collect::<String>()),
        hollerith("ratbez"),
        hollerith(env!("CARGO_PKG_VERSION")),
        "32".into(),
        "308".into(),
        "15".into(),
        "308".into(),
        "15".into(),
        hollerith("ratbez"),
        "1.".into(),
        "2".into(),
        "2HMM".into(),
        "1".into(),
        "0.01".into(),
        "15H20261215.000000".into(),
        "1.E-07".into(),
        "0.".into(),
        "0H".into(),
        "0H".into(),
        "11".into(),
        "0".into(),
    ];
    let mut global = Section { letter: 'G', lines: Vec::new() };
    let mut line = String::new();
    let n = g.len();
    for (k, t) in g.into_iter().enumerate() {
        let t = format!("{t}{}", if k + 1 < n { ',' } else { ';' });
        if line.len() + t.len() > 72 {
            global.push(&line);
            line.clear();
        }
        line.push_str(&t);
    }
    global.push(&line);
    let mut out = String::new();
    for s in [&start, &global, &w.d, &w.p] {
        for l in &s.lines {
            out.push_str(l);
            out.push('\n');
        }
    }
    let t =
        format!("S{:>7}G{:>7}D{:>7}P{:>7}", start.lines.len(), global.lines.len(), w.d.lines.len(), w.p.lines.len());
    out.push_str(&format!("{t:<72}T{:>7}\n", 1));
    Ok((out, skipped))
}
