//! STEP export (AP214, AUTOMOTIVE_DESIGN): curves as rational B-splines in a wireframe representation,
//! surfaces as B-spline faces (ADVANCED_FACE bounded by the surface's four boundary curves) in a
//! shell-based surface model; one product whose shape representation relates both. Names are the
//! entities' name attributes. Lengths are millimetres.

use std::fmt::Write;

use glam::DVec3;
use ratbez_core::document::Document;

use super::part21::encode_string;
use crate::error::Result;
use crate::export::{curve_nurbs, document_surface_nurbs};
use crate::nurbs::{NurbsCurve, NurbsSurface};
use crate::pcurve::{edge_on_surface, OnSurface, FIT_TOL};
use ratbez_core::curve::RationalBezier;

/// A Part 21 writer: instance numbers in order.
struct Writer {
    out: String,
    next: u64,
    /// The parameter-space context of pcurves, written when the first is.
    uv_context: Option<u64>,
}

impl Writer {
    fn add(&mut self, body: impl AsRef<str>) -> u64 {
        let id = self.next;
        self.next += 1;
        let _ = writeln!(self.out, "#{id}={};", body.as_ref());
        id
    }

    fn point(&mut self, p: DVec3) -> u64 {
        self.point_in(p, 3)
    }

    /// A point of `dims` (2 or 3) coordinates.
    fn point_in(&mut self, p: DVec3, dims: usize) -> u64 {
        let id = self.next;
        self.next += 1;
        let _ = write!(self.out, "#{id}=CARTESIAN_POINT('',(");
        push_real(&mut self.out, p.x);
        self.out.push(',');
        push_real(&mut self.out, p.y);
        if dims == 3 {
            self.out.push(',');
            push_real(&mut self.out, p.z);
        }
        self.out.push_str("));\n");
        id
    }
}

/// Append [`real`]`(x)` to `out` without an allocation of its own.
pub fn push_real(out: &mut String, x: f64) {
    let start = out.len();
    let _ = write!(out, "{x:?}");
    let written = &out[start..];
    match written.find('e') {
        None => {
            if !written.contains('.') && !written.contains("inf") && !written.contains("NaN") {
                out.push('.');
            }
        }
        Some(k) => {
            let at = start + k;
            let exp = out[at + 1..].to_string();
            out.truncate(at);
            if !out[start..].contains('.') {
                out.push('.');
            }
            out.push('E');
            out.push_str(&exp);
        }
    }
}

/// A real as Part 21 writes it: the shortest decimal that reads back to the same f64, always with a
/// decimal point and an upper-case exponent.
pub fn real(x: f64) -> String {
    let mut s = String::with_capacity(24);
    push_real(&mut s, x);
    s
}

/// `(x,y,…)` of reals.
fn reals(items: &[f64]) -> String {
    let mut s = String::with_capacity(items.len() * 20 + 2);
    s.push('(');
    for (k, &x) in items.iter().enumerate() {
        if k > 0 {
            s.push(',');
        }
        push_real(&mut s, x);
    }
    s.push(')');
    s
}

fn list<T>(items: impl IntoIterator<Item = T>, f: impl Fn(T) -> String) -> String {
    let v: Vec<String> = items.into_iter().map(f).collect();
    format!("({})", v.join(","))
}

fn knot_lists(knots: &[f64]) -> (String, String) {
    let mut values: Vec<f64> = Vec::new();
    let mut mults: Vec<usize> = Vec::new();
    for &k in knots {
        if values.last() == Some(&k) {
            *mults.last_mut().expect("a value has a count") += 1;
        } else {
            values.push(k);
            mults.push(1);
        }
    }
    (list(mults, |m| m.to_string()), reals(&values))
}

impl Writer {
    fn curve(&mut self, name: &str, c: &NurbsCurve) -> u64 {
        self.curve_in(name, c, 3)
    }

    /// A B-spline curve of `dims`-coordinate poles (2: a pcurve in (u, v)).
    fn curve_in(&mut self, name: &str, c: &NurbsCurve, dims: usize) -> u64 {
        let poles: Vec<u64> = c.poles.iter().map(|p| self.point_in(*p, dims)).collect();
        let (mults, knots) = knot_lists(&c.knots);
        let pl = list(&poles, |r| format!("#{r}"));
        if c.weights.iter().all(|&w| w == 1.0) {
            return self.add(format!(
                "B_SPLINE_CURVE_WITH_KNOTS({},{},{pl},.UNSPECIFIED.,.F.,.F.,{mults},{knots},.UNSPECIFIED.)",
                encode_string(name),
                c.degree
            ));
        }
        self.add(format!(
            "(BOUNDED_CURVE() B_SPLINE_CURVE({},{pl},.UNSPECIFIED.,.F.,.F.) B_SPLINE_CURVE_WITH_KNOTS({mults},{knots},.UNSPECIFIED.) CURVE() GEOMETRIC_REPRESENTATION_ITEM() RATIONAL_B_SPLINE_CURVE({}) REPRESENTATION_ITEM({}))",
            c.degree,
            reals(&c.weights),
            encode_string(name)
        ))
    }

    fn surface(&mut self, name: &str, s: &NurbsSurface) -> u64 {
        let rows: Vec<Vec<u64>> = s.poles.iter().map(|r| r.iter().map(|p| self.point(*p)).collect()).collect();
        let net = list(&rows, |r| list(r, |x| format!("#{x}")));
        let (mu, ku) = knot_lists(&s.knots_u);
        let (mv, kv) = knot_lists(&s.knots_v);
        let w = list(&s.weights, |r| reals(r));
        self.add(format!(
            "(BOUNDED_SURFACE() B_SPLINE_SURFACE({},{},{net},.UNSPECIFIED.,.F.,.F.,.F.) B_SPLINE_SURFACE_WITH_KNOTS({mu},{mv},{ku},{kv},.UNSPECIFIED.) GEOMETRIC_REPRESENTATION_ITEM() RATIONAL_B_SPLINE_SURFACE({w}) REPRESENTATION_ITEM({}) SURFACE())",
            s.degree[0],
            s.degree[1],
            encode_string(name)
        ))
    }

    /// A face on `s` bounded by its four boundary curves (a collapsed boundary — a triangle's — is left out
    /// of the loop): u from 0 to 1 at v = 0, v at u = 1, then back along v = 1 and u = 0.
    fn face(&mut self, name: &str, s: &NurbsSurface, reversed: bool) -> u64 {
        let surf = self.surface(name, s);
        let (nu, nv) = (s.poles.len(), s.poles[0].len());
        let boundary = |side: usize| -> NurbsCurve {
            let (poles, weights, knots, degree): (Vec<DVec3>, Vec<f64>, Vec<f64>, usize) = match side {
                0 => (
                    (0..nu).map(|i| s.poles[i][0]).collect(),
                    (0..nu).map(|i| s.weights[i][0]).collect(),
                    s.knots_u.clone(),
                    s.degree[0],
                ),
                1 => (s.poles[nu - 1].clone(), s.weights[nu - 1].clone(), s.knots_v.clone(), s.degree[1]),
                2 => (
                    (0..nu).map(|i| s.poles[i][nv - 1]).collect(),
                    (0..nu).map(|i| s.weights[i][nv - 1]).collect(),
                    s.knots_u.clone(),
                    s.degree[0],
                ),
                _ => (s.poles[0].clone(), s.weights[0].clone(), s.knots_v.clone(), s.degree[1]),
            };
            NurbsCurve { degree, knots, poles, weights }
        };
        let corners = [s.poles[0][0], s.poles[nu - 1][0], s.poles[nu - 1][nv - 1], s.poles[0][nv - 1]];
        let vertices: Vec<u64> = corners
            .iter()
            .map(|&p| {
                let pt = self.point(p);
                self.add(format!("VERTEX_POINT('',#{pt})"))
            })
            .collect();
        let mut edges = Vec::new();
        for side in 0..4 {
            let c = boundary(side);
            if c.poles.iter().all(|p| *p == c.poles[0]) {
                continue;
            }
            let curve = self.curve("", &c);
            // Sides 0 and 1 run with the loop, sides 2 and 3 against it.
            let (a, b, along) = match side {
                0 => (0, 1, ".T."),
                1 => (1, 2, ".T."),
                2 => (3, 2, ".F."),
                _ => (0, 3, ".F."),
            };
            let edge = self.add(format!("EDGE_CURVE('',#{},#{},#{curve},.T.)", vertices[a], vertices[b]));
            edges.push(self.add(format!("ORIENTED_EDGE('',*,*,#{edge},{along})")));
        }
        let lp = self.add(format!("EDGE_LOOP('',{})", list(&edges, |e| format!("#{e}"))));
        // A reversed face (its outward normal −(Xu × Xv)) runs its loop the other way round and says that its
        // sense is not its surface's.
        let sense = if reversed { ".F." } else { ".T." };
        let bound = self.add(format!("FACE_OUTER_BOUND('',#{lp},{sense})"));
        self.add(format!("ADVANCED_FACE({},(#{bound}),#{surf},{sense})", encode_string(name)))
    }
}

/// The whole document as a STEP file, and what of it the file does not hold.
pub fn write_step(doc: &Document, file_name: &str) -> Result<(String, Vec<String>)> {
    let mut skipped = Vec::new();
    let mut w = Writer { out: String::new(), next: 1, uv_context: None };
    let mut out = String::from("ISO-10303-21;\nHEADER;\n");
    out.push_str("FILE_DESCRIPTION(('ratbez export: rational B-spline curves and surfaces'),'2;1');\n");
    let _ = writeln!(
        out,
        "FILE_NAME({},'',(''),(''),'ratbez {}','ratbez','');",
        encode_string(file_name),
        env!("CARGO_PKG_VERSION")
    );
    out.push_str("FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n");
    let app = w.add("APPLICATION_CONTEXT('core data for automotive mechanical design processes')");
    w.add(format!("APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#{app})"));
    let pc = w.add(format!("PRODUCT_CONTEXT('',#{app},'mechanical')"));
    let product = w.add(format!("PRODUCT('ratbez','ratbez','',(#{pc}))"));
    let pdf = w.add(format!("PRODUCT_DEFINITION_FORMATION('','',#{product})"));
    let pdc = w.add(format!("PRODUCT_DEFINITION_CONTEXT('part definition',#{app},'design')"));
    let pd = w.add(format!("PRODUCT_DEFINITION('design','',#{pdf},#{pdc})"));
    let pds = w.add(format!("PRODUCT_DEFINITION_SHAPE('','',#{pd})"));
    let mm = w.add("(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.))");
    let rad = w.add("(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))");
    let sr = w.add("(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())");
    let unc = w.add(format!(
        "UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#{mm},'distance_accuracy_value','confusion accuracy')"
    ));
    let ctx = w.add(format!(
        "(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{unc}))GLOBAL_UNIT_ASSIGNED_CONTEXT((#{mm},#{rad},#{sr}))REPRESENTATION_CONTEXT('',''))"
    ));
    let origin = w.point(DVec3::ZERO);
    let z = w.add("DIRECTION('',(0.,0.,1.))");
    let x = w.add("DIRECTION('',(1.,0.,0.))");
    let axis = w.add(format!("AXIS2_PLACEMENT_3D('',#{origin},#{z},#{x})"));
    let main = w.add(format!("SHAPE_REPRESENTATION('',(#{axis}),#{ctx})"));
    w.add(format!("SHAPE_DEFINITION_REPRESENTATION(#{pds},#{main})"));
    let mut parts = Vec::new();
    // Each layer's curves and faces, for a PRESENTATION_LAYER_ASSIGNMENT per layer.
    let mut layered: std::collections::BTreeMap<&str, Vec<u64>> = std::collections::BTreeMap::new();
    if !doc.curves.is_empty() {
        let mut items = Vec::new();
        for (i, c) in doc.curves.iter().enumerate() {
            items.push(w.curve(&c.name, &curve_nurbs(doc, i)?));
            if let Some(l) = &c.layer {
                layered.entry(l.as_str()).or_default().push(items[items.len() - 1]);
            }
        }
        let set = w.add(format!("GEOMETRIC_CURVE_SET('curves',{})", list(&items, |r| format!("#{r}"))));
        parts.push(w.add(format!("GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION('curves',(#{set}),#{ctx})")));
    }
    let mut shells = Vec::new();
    for (i, s) in doc.surfaces.iter().enumerate() {
        let mut faces = Vec::new();
        let nurbs = document_surface_nurbs(doc, i)?;
        if let (Some(trim), [(one, true)]) = (&s.trim, &nurbs[..]) {
            let edges = trim.edges(&ratbez_core::document::surface_path(i, s).field("trim"))?;
            faces.push(w.trimmed_face(&s.name, one, s.reversed, &edges)?);
        } else {
            if s.trim.is_some() {
                skipped.push(format!("surface {i} {:?}: its trim (its patches are not one B-spline surface)", s.name));
            }
            for (k, n) in nurbs.iter().enumerate() {
                let label = if n.1 { s.name.clone() } else { format!("{} patch {k}", s.name) };
                faces.push(w.face(&label, &n.0, s.reversed));
            }
        }
        if let Some(l) = &s.layer {
            layered.entry(l.as_str()).or_default().extend(&faces);
        }
        shells.push(w.add(format!("OPEN_SHELL({},{})", encode_string(&s.name), list(&faces, |f| format!("#{f}")))));
    }
    for (name, items) in &layered {
        w.add(format!(
            "PRESENTATION_LAYER_ASSIGNMENT({},'',{})",
            encode_string(name),
            list(items, |r| format!("#{r}"))
        ));
    }
    if !shells.is_empty() {
        let model = w.add(format!("SHELL_BASED_SURFACE_MODEL('surfaces',{})", list(&shells, |s| format!("#{s}"))));
        parts.push(w.add(format!("MANIFOLD_SURFACE_SHAPE_REPRESENTATION('surfaces',(#{axis},#{model}),#{ctx})")));
    }
    for p in parts {
        w.add(format!("SHAPE_REPRESENTATION_RELATIONSHIP('','',#{main},#{p})"));
    }
    out.push_str(&w.out);
    out.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
    Ok((out, skipped))
}

impl Writer {
    /// The context of pcurves: a 2-D parameter space.
    fn uv_context(&mut self) -> u64 {
        if let Some(c) = self.uv_context {
            return c;
        }
        let c = self.add(
            "(GEOMETRIC_REPRESENTATION_CONTEXT(2)PARAMETRIC_REPRESENTATION_CONTEXT()REPRESENTATION_CONTEXT('2D SPACE',''))",
        );
        self.uv_context = Some(c);
        c
    }

    /// A face on `s` bounded by its trim's loops: one edge per trim curve, each a SURFACE_CURVE of its 3-D
    /// curve on the surface as it is now (within [`FIT_TOL`] of the surface's size) and its pcurve (the trim
    /// curve as it is). A trim curve whose 3-D curve is a point (a side collapsed to a pole) is left out.
    fn trimmed_face(
        &mut self,
        name: &str,
        s: &NurbsSurface,
        reversed: bool,
        loops: &[Vec<Vec<RationalBezier>>],
    ) -> Result<u64> {
        let surface = s.to_bspline(&ratbez_core::ElementPath::element("trimmed surface"))?;
        let surf = self.surface(name, s);
        let size = OnSurface::new(&surface).size;
        let tol = FIT_TOL * size;
        let mut bounds = Vec::new();
        for edges in loops {
            // Each edge's 3-D curve; points (collapsed sides) dropped.
            let mut kept: Vec<(Vec<RationalBezier>, &Vec<RationalBezier>)> = Vec::with_capacity(edges.len());
            for e in edges {
                let c = edge_on_surface(&surface, e, tol)?;
                let p0 = c.first().map_or(DVec3::ZERO, |s| s.points()[0]);
                if c.iter().flat_map(|s| s.points()).any(|p| p.distance(p0) > tol) {
                    kept.push((c, e));
                }
            }
            if kept.is_empty() {
                continue;
            }
            let vertices: Vec<u64> = kept
                .iter()
                .map(|(c, _)| {
                    let pt = self.point(c[0].points()[0]);
                    self.add(format!("VERTEX_POINT('',#{pt})"))
                })
                .collect();
            let mut oriented = Vec::new();
            for (k, (c3, uv)) in kept.iter().enumerate() {
                let curve = self.curve("", &NurbsCurve::from_segments(c3)?);
                let pc = self.curve_in("", &NurbsCurve::from_segments(uv)?, 2);
                let ctx = self.uv_context();
                let rep = self.add(format!("DEFINITIONAL_REPRESENTATION('',(#{pc}),#{ctx})"));
                let pcurve = self.add(format!("PCURVE('',#{surf},#{rep})"));
                let sc = self.add(format!("SURFACE_CURVE('',#{curve},(#{pcurve}),.PCURVE_S1.)"));
                let (a, b) = (vertices[k], vertices[(k + 1) % vertices.len()]);
                let edge = self.add(format!("EDGE_CURVE('',#{a},#{b},#{sc},.T.)"));
                oriented.push(self.add(format!("ORIENTED_EDGE('',*,*,#{edge},.T.)")));
            }
            let lp = self.add(format!("EDGE_LOOP('',{})", list(&oriented, |e| format!("#{e}"))));
            bounds.push(self.add(format!("FACE_BOUND('',#{lp},.T.)")));
        }
        let sense = if reversed { ".F." } else { ".T." };
        Ok(self.add(format!(
            "ADVANCED_FACE({},{},#{surf},{sense})",
            encode_string(name),
            list(&bounds, |b| format!("#{b}"))
        )))
    }
}
