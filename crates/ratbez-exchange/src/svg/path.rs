//! SVG path data (`d`) to rational Bézier segments, exactly: lines, quadratics and cubics as polynomial
//! segments (smooth S/T reflect the previous control point), elliptical arcs as rational quadratics via the
//! centre parametrisation of SVG 1.1 Appendix F.6.5 (radii scaled up when too small, F.6.6). Coordinates
//! here are SVG user space (y down); each subpath becomes its own list of segments.

use std::f64::consts::PI;

use glam::{DVec2, DVec3};
use ratbez_core::curve::RationalBezier;

use crate::error::{ExchangeError, Result};
use crate::nurbs::Ellipse;

/// A subpath: its segments (consecutive, intervals [k, k + 1] per command; arcs by angle) and whether it
/// was closed by Z.
#[derive(Debug, Clone, PartialEq)]
pub struct Subpath {
    /// The segments in user space, z = 0.
    pub segments: Vec<RationalBezier>,
    /// Closed by `Z`.
    pub closed: bool,
}

struct Tokens<'a> {
    s: &'a [u8],
    i: usize,
}

impl Tokens<'_> {
    fn skip(&mut self) {
        while self.i < self.s.len() && (self.s[self.i].is_ascii_whitespace() || self.s[self.i] == b',') {
            self.i += 1;
        }
    }

    fn command(&mut self) -> Option<u8> {
        self.skip();
        let c = *self.s.get(self.i)?;
        if c.is_ascii_alphabetic() && c != b'e' && c != b'E' {
            self.i += 1;
            Some(c)
        } else {
            None
        }
    }

    fn at_number(&mut self) -> bool {
        self.skip();
        self.s.get(self.i).is_some_and(|c| c.is_ascii_digit() || matches!(c, b'-' | b'+' | b'.'))
    }

    fn number(&mut self) -> Result<f64> {
        self.skip();
        let start = self.i;
        if matches!(self.s.get(self.i), Some(b'-' | b'+')) {
            self.i += 1;
        }
        let mut dot = false;
        while let Some(&c) = self.s.get(self.i) {
            if c.is_ascii_digit() {
                self.i += 1;
            } else if c == b'.' && !dot {
                dot = true;
                self.i += 1;
            } else {
                break;
            }
        }
        if matches!(self.s.get(self.i), Some(b'e' | b'E')) {
            self.i += 1;
            if matches!(self.s.get(self.i), Some(b'-' | b'+')) {
                self.i += 1;
            }
            while self.s.get(self.i).is_some_and(u8::is_ascii_digit) {
                self.i += 1;
            }
        }
        let t = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
        t.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("'{}' at character {start} is not a number", t.escape_debug())))
    }

    /// An arc flag: one character 0 or 1 (flags may be written without separators).
    fn flag(&mut self) -> Result<bool> {
        self.skip();
        match self.s.get(self.i) {
            Some(b'0') => {
                self.i += 1;
                Ok(false)
            }
            Some(b'1') => {
                self.i += 1;
                Ok(true)
            }
            _ => Err(bad(format!("an arc flag (0 or 1) expected at character {}", self.i))),
        }
    }
}

fn bad(reason: String) -> ExchangeError {
    ExchangeError::entity("SVG path data", reason)
}

fn v3(p: DVec2) -> DVec3 {
    p.extend(0.0)
}

fn poly(points: &[DVec2], k: usize) -> Result<RationalBezier> {
    let n = points.len();
    RationalBezier::with_interval(points.iter().map(|p| v3(*p)).collect(), vec![1.0; n], [k as f64, k as f64 + 1.0])
        .map_err(|e| bad(e.to_string()))
}

/// The arc from `p0` to `p1` (SVG's endpoint form) as rational quadratics, or `None` when it degenerates
/// to nothing (equal end points) or a line (a zero radius, F.6.2).
pub fn arc(
    p0: DVec2,
    p1: DVec2,
    radii: DVec2,
    rotation_deg: f64,
    large: bool,
    sweep: bool,
) -> Result<Option<Vec<RationalBezier>>> {
    if p0 == p1 {
        return Ok(None);
    }
    let (mut rx, mut ry) = (radii.x.abs(), radii.y.abs());
    if rx == 0.0 || ry == 0.0 {
        return Ok(None);
    }
    let phi = rotation_deg.to_radians();
    let (c, s) = (phi.cos(), phi.sin());
    // F.6.5.1: p' = R(−φ)·(p0 − p1)/2.
    let h = (p0 - p1) * 0.5;
    let xp = DVec2::new(c * h.x + s * h.y, -s * h.x + c * h.y);
    // F.6.6: scale radii up so the ellipse reaches both ends.
    let lambda = (xp.x / rx).powi(2) + (xp.y / ry).powi(2);
    if lambda > 1.0 {
        rx *= lambda.sqrt();
        ry *= lambda.sqrt();
    }
    let num = (rx * ry).powi(2) - (rx * xp.y).powi(2) - (ry * xp.x).powi(2);
    let den = (rx * xp.y).powi(2) + (ry * xp.x).powi(2);
    let mut k = (num.max(0.0) / den).sqrt();
    if large == sweep {
        k = -k;
    }
    let cp = DVec2::new(k * rx * xp.y / ry, -k * ry * xp.x / rx);
    let m = (p0 + p1) * 0.5;
    let center = DVec2::new(c * cp.x - s * cp.y, s * cp.x + c * cp.y) + m;
    let angle = |u: DVec2| u.y.atan2(u.x);
    let t0 = angle(DVec2::new((xp.x - cp.x) / rx, (xp.y - cp.y) / ry));
    let mut dt = angle(DVec2::new((-xp.x - cp.x) / rx, (-xp.y - cp.y) / ry)) - t0;
    if sweep && dt < 0.0 {
        dt += 2.0 * PI;
    } else if !sweep && dt > 0.0 {
        dt -= 2.0 * PI;
    }
    let el = Ellipse { center: v3(center), x: DVec3::new(c, s, 0.0), y: DVec3::new(-s, c, 0.0), a: rx, b: ry };
    let mut segs = if dt > 0.0 {
        el.arc(t0, t0 + dt, "SVG arc")?
    } else {
        crate::pieces::reversed(&el.arc(t0 + dt, t0, "SVG arc")?)
    };
    // The ends exactly as the path gives them (the angles' cos/sin differ from them by rounding).
    fix_end(&mut segs, false, v3(p0));
    fix_end(&mut segs, true, v3(p1));
    Ok(Some(segs))
}

/// Set the first or (`last`) the last point of the run to `p`.
fn fix_end(segs: &mut [RationalBezier], last: bool, p: DVec3) {
    let k = if last { segs.len() - 1 } else { 0 };
    let s = &segs[k];
    let mut pts = s.points().to_vec();
    let i = if last { pts.len() - 1 } else { 0 };
    pts[i] = p;
    if let Ok(t) = RationalBezier::with_interval(pts, s.weights().to_vec(), s.interval()) {
        segs[k] = t;
    }
}

/// The next command letter, or the previous command again where numbers follow it (a moveto's repeated
/// pairs are linetos); `None` at the end of the data.
fn next_command(t: &mut Tokens, previous: Option<u8>) -> Result<Option<u8>> {
    if let Some(c) = t.command() {
        return Ok(Some(c));
    }
    if t.at_number() {
        return match previous {
            Some(b'M') => Ok(Some(b'L')),
            Some(b'm') => Ok(Some(b'l')),
            // Z takes no numbers: repeating it would consume nothing.
            Some(b'Z' | b'z') => Err(bad(format!("a number after Z at character {}", t.i))),
            Some(c) => Ok(Some(c)),
            None => Err(bad("path data must start with a moveto (M or m)".into())),
        };
    }
    t.skip();
    if t.i < t.s.len() {
        return Err(bad(format!("unexpected character '{}' at {}", (t.s[t.i] as char).escape_debug(), t.i)));
    }
    Ok(None)
}

/// The first control point of a smooth curveto (S after C or S, T after Q or T): the reflection of the last
/// control point of a curve of the same `kind` about the current point, else the current point.
fn reflected(last_ctrl: Option<(u8, DVec2)>, kind: u8, pos: DVec2) -> DVec2 {
    match last_ctrl {
        Some((k, q)) if k == kind => pos * 2.0 - q,
        _ => pos,
    }
}

/// Parse path data into subpaths.
pub fn parse_path(d: &str) -> Result<Vec<Subpath>> {
    let mut t = Tokens { s: d.as_bytes(), i: 0 };
    let mut out: Vec<Subpath> = Vec::new();
    let mut cur: Vec<RationalBezier> = Vec::new();
    let (mut pos, mut start) = (DVec2::ZERO, DVec2::ZERO);
    let mut last_ctrl: Option<(u8, DVec2)> = None;
    let mut cmd: Option<u8> = None;
    let flush = |cur: &mut Vec<RationalBezier>, out: &mut Vec<Subpath>, closed: bool| {
        if !cur.is_empty() {
            let segs = crate::pieces::chain_from(0.0, vec![std::mem::take(cur)]).unwrap_or_default();
            out.push(Subpath { segments: segs, closed });
        }
    };
    while let Some(c) = next_command(&mut t, cmd)? {
        if cmd.is_none() && !matches!(c, b'M' | b'm') {
            return Err(bad("path data must start with a moveto (M or m)".into()));
        }
        cmd = Some(c);
        let rel = c.is_ascii_lowercase();
        let base = if rel { pos } else { DVec2::ZERO };
        let pt = |t: &mut Tokens| -> Result<DVec2> { Ok(DVec2::new(t.number()?, t.number()?) + base) };
        let k = cur.len();
        let mut ctrl = None;
        match c.to_ascii_uppercase() {
            b'M' => {
                flush(&mut cur, &mut out, false);
                pos = pt(&mut t)?;
                start = pos;
            }
            b'L' | b'H' | b'V' => {
                let p = match c.to_ascii_uppercase() {
                    b'L' => pt(&mut t)?,
                    b'H' => DVec2::new(t.number()? + if rel { pos.x } else { 0.0 }, pos.y),
                    _ => DVec2::new(pos.x, t.number()? + if rel { pos.y } else { 0.0 }),
                };
                if p != pos {
                    cur.push(poly(&[pos, p], k)?);
                }
                pos = p;
            }
            b'C' | b'S' => {
                let c1 = if c.eq_ignore_ascii_case(&b'C') { pt(&mut t)? } else { reflected(last_ctrl, b'C', pos) };
                let (c2, p) = (pt(&mut t)?, pt(&mut t)?);
                cur.push(poly(&[pos, c1, c2, p], k)?);
                ctrl = Some((b'C', c2));
                pos = p;
            }
            b'Q' | b'T' => {
                let c1 = if c.eq_ignore_ascii_case(&b'Q') { pt(&mut t)? } else { reflected(last_ctrl, b'Q', pos) };
                let p = pt(&mut t)?;
                cur.push(poly(&[pos, c1, p], k)?);
                ctrl = Some((b'Q', c1));
                pos = p;
            }
            b'A' => {
                let radii = DVec2::new(t.number()?, t.number()?);
                let rot = t.number()?;
                let (large, sweep) = (t.flag()?, t.flag()?);
                let p = pt(&mut t)?;
                match arc(pos, p, radii, rot, large, sweep)? {
                    Some(segs) => cur.extend(segs),
                    None if p != pos => cur.push(poly(&[pos, p], k)?),
                    None => {}
                }
                pos = p;
            }
            b'Z' => {
                if pos != start {
                    cur.push(poly(&[pos, start], k)?);
                }
                pos = start;
                flush(&mut cur, &mut out, true);
            }
            other => return Err(bad(format!("unknown path command '{}'", (other as char).escape_debug()))),
        }
        last_ctrl = ctrl;
    }
    flush(&mut cur, &mut out, false);
    Ok(out)
}
