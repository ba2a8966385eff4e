//! IGES B-rep faces: a 510 face on a 128 surface, its 508 loops as the surface's trim, as STEP faces are
//! read. Each edge's curve in (u, v) is the loop's parameter-space curve for it, cut where the surface at it
//! meets the edge's vertices (502); where the loop has none, or it misses the vertices, the 504 edge's
//! model-space curve is inverted onto the surface. A face's sense comes from its 514 shell.

use std::collections::{HashMap, HashSet};

use glam::DVec3;
use ratbez_core::curve::RationalBezier;
use ratbez_core::document::TrimDoc;

use super::entries::{int, label, num, Reader};
use super::file::{Entry, IgesFile};
use crate::build::Builder;
use crate::error::Result;
use crate::pcurve::{between, bridge_poles, fit, OnSurface, PCURVE_TOL, VERTEX_TOL};
use crate::pieces::reversed;

/// What the B-rep entities consume (a face's surface and loops, the loops' edge lists and curves, the
/// vertex lists: not imported on their own), and which faces their shells list reversed.
pub(super) fn parts(file: &IgesFile) -> (HashSet<usize>, HashMap<usize, bool>) {
    let (mut parts, mut reversed) = (HashSet::new(), HashMap::new());
    for e in &file.entries {
        let ints = |from: usize, count: usize, step: usize| -> Vec<usize> {
            (0..count).filter_map(|k| int(e, from + k * step).ok()).collect()
        };
        match e.kind {
            514 => {
                let n = int(e, 0).unwrap_or(0);
                for k in 0..n {
                    if let (Ok(face), Ok(of)) = (int(e, 1 + 2 * k), int(e, 2 + 2 * k)) {
                        reversed.insert(face, of == 0);
                    }
                }
            }
            510 => {
                parts.extend(int(e, 0).ok());
                parts.extend(ints(3, int(e, 1).unwrap_or(0), 1));
            }
            508 => parts.extend(loop_edges(e).into_iter().flat_map(|x| std::iter::once(x.list).chain(x.pcurve))),
            504 => {
                let n = int(e, 0).unwrap_or(0);
                parts.extend(ints(1, n, 5).into_iter().chain(ints(2, n, 5)).chain(ints(4, n, 5)));
            }
            _ => {}
        }
    }
    (parts, reversed)
}

/// An edge's curve in (u, v) and the file's name for the edge.
type TaggedEdge = (Vec<RationalBezier>, Option<String>);

/// One edge use of a 508 loop.
struct LoopEdge {
    /// TYPE 1: a vertex (a collapsed side), no curve.
    vertex: bool,
    /// The 504 edge list (or 502 vertex list) and the index in it (from 1).
    list: usize,
    index: usize,
    /// The loop runs along the edge's curve.
    along: bool,
    /// The first parameter-space curve given for it, if any.
    pcurve: Option<usize>,
}

/// A 508's edge uses (as far as they can be read).
fn loop_edges(e: &Entry) -> Vec<LoopEdge> {
    let mut out = Vec::new();
    let mut k = 1;
    for _ in 0..int(e, 0).unwrap_or(0) {
        let (Ok(ty), Ok(list), Ok(index), Ok(of), Ok(kc)) =
            (int(e, k), int(e, k + 1), int(e, k + 2), int(e, k + 3), int(e, k + 4))
        else {
            break;
        };
        let pcurve = (kc > 0).then(|| int(e, k + 6).ok()).flatten().filter(|&d| d > 0);
        out.push(LoopEdge { vertex: ty == 1, list, index, along: of == 1, pcurve });
        k += 5 + 2 * kc;
    }
    out
}

/// A 510 face: its 128 surface added to the document, bounded by its loops (or named in the report where
/// they cannot be kept).
pub(super) fn read_face(r: &Reader, b: &mut Builder, e: &Entry, name: String, reversed: bool) -> Result<()> {
    let s = r.entry(int(e, 0)?, e)?;
    if s.kind != 128 {
        b.skip(label(e), format!("a B-rep face on entity {} (B-spline surfaces, 128, are read)", s.kind));
        return Ok(());
    }
    let n = r.nurbs_surface(s)?;
    b.nurbs_surface(name, &n, reversed, &label(s))?;
    b.bound_last_surface(label(e), &n, |on| {
        let (mut loops, mut computed) = (Vec::new(), 0);
        for k in 0..int(e, 1).map_err(|x| x.to_string())? {
            let lp = int(e, 3 + k).and_then(|d| r.entry(d, e)).map_err(|x| x.to_string())?;
            let (l, c) = face_loop(r, lp, on).map_err(|why| format!("{}: {why}", label(lp)))?;
            loops.push(l);
            computed += c;
        }
        let segments: Vec<Vec<Vec<RationalBezier>>> =
            loops.iter().map(|l: &Vec<TaggedEdge>| l.iter().map(|e| e.0.clone()).collect()).collect();
        let mut trim = TrimDoc::from_edges(&segments);
        for (l, tagged) in trim.loops.iter_mut().zip(&loops) {
            for (c, e) in l.iter_mut().zip(tagged) {
                c.edge.clone_from(&e.1);
            }
        }
        Ok((trim, computed))
    });
    Ok(())
}

/// A 508 loop's edges in (u, v), in the loop's order and sense, and how many were computed.
fn face_loop(r: &Reader, lp: &Entry, on: &OnSurface) -> std::result::Result<(Vec<TaggedEdge>, usize), String> {
    let s = |e: crate::error::ExchangeError| e.to_string();
    let image = |p: DVec3| on.point(p.truncate());
    // Parameter-space coordinates are parameters, not lengths: no unit.
    let uv = Reader { file: r.file, scale: 1.0 };
    let (mut edges, mut computed) = (Vec::new(), 0);
    for use_ in loop_edges(lp).into_iter().filter(|u| !u.vertex) {
        let list = r.entry(use_.list, lp).map_err(s)?;
        let at = 1 + 5 * (use_.index.max(1) - 1);
        let curve = r.entry(int(list, at).map_err(s)?, list).map_err(s)?;
        let ends = [vertex(r, list, at + 1).map_err(s)?, vertex(r, list, at + 3).map_err(s)?];
        let from_file = use_.pcurve.and_then(|pc| {
            let segs = uv.curve(uv.entry(pc, lp).ok()?, 0).ok()?;
            between(&segs, &image, ends, PCURVE_TOL * on.size).ok()
        });
        let piece = match from_file {
            Some(p) => p,
            None => {
                computed += 1;
                let segs = r.curve(curve, 0).map_err(s)?;
                fit(on, &between(&segs, &|p| p, ends, VERTEX_TOL * on.size)?)?
            }
        };
        // The edge as the file names it (its edge list and index): faces that share it name the same one.
        let id = Some(format!("D{}.{}", use_.list, use_.index));
        edges.push((if use_.along { piece } else { reversed(&piece) }, id));
    }
    if edges.is_empty() {
        return Err("a loop of no edges".into());
    }
    Ok((bridge_poles(edges, on), computed))
}

/// The vertex that parameters `at` (the 502 list) and `at + 1` (the index from 1) of an edge list name.
fn vertex(r: &Reader, list: &Entry, at: usize) -> Result<DVec3> {
    let v = r.entry(int(list, at)?, list)?;
    let i = 1 + 3 * (int(list, at + 1)?.max(1) - 1);
    r.place(v, DVec3::new(num(v, i)?, num(v, i + 1)?, num(v, i + 2)?))
}
