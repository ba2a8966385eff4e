//! Typed access to an IGES file's entities: parameters as numbers and pointers, pointers followed,
//! transformations applied; every failure names the entity and its line.

use glam::{DMat3, DVec3};

use super::file::{Entry, IgesFile, Param};
use crate::error::{ExchangeError, Result};

/// A file being read, with its length unit.
pub(super) struct Reader<'a> {
    pub(super) file: &'a IgesFile,
    pub(super) scale: f64,
}

pub(super) fn label(e: &Entry) -> String {
    format!("IGES entity {} (form {}) at D{}", e.kind, e.form, e.de)
}

pub(super) fn err(e: &Entry, reason: impl Into<String>) -> ExchangeError {
    ExchangeError::entity(format!("{} (line {})", label(e), e.line), reason)
}

pub(super) fn num(e: &Entry, k: usize) -> Result<f64> {
    match e.params.get(k) {
        Some(Param::Number(x)) => Ok(*x),
        Some(Param::Default) => Ok(0.0),
        Some(Param::Text(t)) => Err(err(e, format!("parameter {} is the string {t:?}, not a number", k + 1))),
        None => Err(err(e, format!("parameter {} is missing (the entity has {})", k + 1, e.params.len()))),
    }
}

pub(super) fn int(e: &Entry, k: usize) -> Result<usize> {
    let x = num(e, k)?;
    if x.fract() != 0.0 || !(0.0..=1e8).contains(&x) {
        return Err(err(e, format!("parameter {} should be a count or pointer, found {x}", k + 1)));
    }
    Ok(x as usize)
}

/// The entity has at least `count` parameters (checked before anything is allocated for them).
pub(super) fn need(e: &Entry, count: usize) -> Result<()> {
    if e.params.len() < count {
        return Err(err(e, format!("{} parameters where its counts need {count}", e.params.len())));
    }
    Ok(())
}

impl Reader<'_> {
    pub(super) fn entry(&self, de: usize, from: &Entry) -> Result<&Entry> {
        self.file.at(de).ok_or_else(|| err(from, format!("points to D{de}, which is not an entity of the file")))
    }

    /// The entity's transformation (124 chain) as (matrix, translation), identity if none.
    pub(super) fn transform(&self, e: &Entry, depth: usize) -> Result<(DMat3, DVec3)> {
        if e.transform == 0 {
            return Ok((DMat3::IDENTITY, DVec3::ZERO));
        }
        if depth > 16 {
            return Err(err(e, "transformation matrices nested deeper than 16 (a cycle?)"));
        }
        let t = self.entry(e.transform, e)?;
        if t.kind != 124 {
            return Err(err(
                e,
                format!("its transformation field points to entity {} at D{}, not a 124", t.kind, t.de),
            ));
        }
        let v: Vec<f64> = (0..12).map(|k| num(t, k)).collect::<Result<_>>()?;
        let m =
            DMat3::from_cols(DVec3::new(v[0], v[4], v[8]), DVec3::new(v[1], v[5], v[9]), DVec3::new(v[2], v[6], v[10]));
        let (outer, shift) = self.transform(t, depth + 1)?;
        Ok((outer * m, outer * DVec3::new(v[3], v[7], v[11]) + shift))
    }

    pub(super) fn place(&self, e: &Entry, p: DVec3) -> Result<DVec3> {
        let (m, t) = self.transform(e, 0)?;
        Ok((m * p + t) * self.scale)
    }
}
