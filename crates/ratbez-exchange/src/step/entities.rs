//! Typed access to the instances of a parsed Part 21 file: attributes by position, references followed,
//! every failure naming the instance (`#12 B_SPLINE_CURVE_WITH_KNOTS: …`).

use glam::DVec3;

use super::part21::{Exchange, Instance, Value};
use crate::error::{ExchangeError, Result};

/// A view of one instance.
#[derive(Clone, Copy)]
pub struct Entity<'a> {
    /// Its id.
    pub id: u64,
    /// The instance.
    pub inst: &'a Instance,
}

impl<'a> Entity<'a> {
    /// `#id NAME` (the first part's name; a complex instance names its parts joined by `+`).
    pub fn label(&self) -> String {
        let names: Vec<&str> = self.inst.parts.iter().map(|(n, _)| &**n).collect();
        format!("#{} {}", self.id, names.join("+"))
    }

    /// The error for this instance.
    pub fn err(&self, reason: impl Into<String>) -> ExchangeError {
        ExchangeError::entity(format!("{} (line {})", self.label(), self.inst.line), reason)
    }

    /// Whether a simple instance is `name` or a complex one has a part `name`.
    pub fn is(&self, name: &str) -> bool {
        self.inst.parts.iter().any(|(n, _)| &**n == name)
    }

    /// The simple instance's name (the first part's for a complex one).
    pub fn name(&self) -> &'a str {
        self.inst.parts.first().map_or("", |(n, _)| &**n)
    }

    /// The parameters of part `name` (or of the simple instance).
    pub fn part(&self, name: &str) -> Result<&'a [Value]> {
        self.inst
            .parts
            .iter()
            .find(|(n, _)| &**n == name)
            .map(|(_, p)| p.as_slice())
            .ok_or_else(|| self.err(format!("no {name} part")))
    }

    /// Parameter `k` of part `name`.
    pub fn arg(&self, name: &str, k: usize) -> Result<&'a Value> {
        self.part(name)?.get(k).ok_or_else(|| self.err(format!("{name} has no attribute {}", k + 1)))
    }

    /// The `name` attribute (a string, or empty).
    pub fn label_attr(&self) -> String {
        self.inst
            .parts
            .iter()
            .find_map(|(_, p)| match p.first() {
                Some(Value::Str(s)) => Some(s.clone()),
                _ => None,
            })
            .unwrap_or_default()
    }

    /// Attribute `k` of `name` as a number.
    pub fn number(&self, name: &str, k: usize) -> Result<f64> {
        self.as_number(self.arg(name, k)?, &format!("attribute {} of {name}", k + 1))
    }

    /// A value as a number (typed measures such as `LENGTH_MEASURE(2.)` unwrapped).
    pub fn as_number(&self, v: &Value, what: &str) -> Result<f64> {
        match v {
            Value::Number(x) => Ok(*x),
            Value::Typed(t) if t.1.len() == 1 => self.as_number(&t.1[0], what),
            other => Err(self.err(format!("{what} should be a number, found {}", describe(other)))),
        }
    }

    /// Attribute `k` of `name` as a non-negative integer.
    pub fn count(&self, name: &str, k: usize) -> Result<usize> {
        let x = self.number(name, k)?;
        if x.fract() != 0.0 || !(0.0..=1e9).contains(&x) {
            return Err(self.err(format!("attribute {} of {name} should be a count, found {x}", k + 1)));
        }
        Ok(x as usize)
    }

    /// Attribute `k` of `name` as a list.
    pub fn list(&self, name: &str, k: usize) -> Result<&'a [Value]> {
        match self.arg(name, k)? {
            Value::List(l) => Ok(l),
            other => {
                Err(self.err(format!("attribute {} of {name} should be a list, found {}", k + 1, describe(other))))
            }
        }
    }

    /// Attribute `k` of `name` as a list of numbers.
    pub fn numbers(&self, name: &str, k: usize) -> Result<Vec<f64>> {
        self.list(name, k)?
            .iter()
            .map(|v| self.as_number(v, &format!("an entry of attribute {} of {name}", k + 1)))
            .collect()
    }

    /// Attribute `k` of `name` as a reference.
    pub fn reference(&self, name: &str, k: usize) -> Result<u64> {
        as_ref(self.arg(name, k)?)
            .ok_or_else(|| self.err(format!("attribute {} of {name} should be a reference", k + 1)))
    }

    /// Attribute `k` of `name` as a list of references.
    pub fn references(&self, name: &str, k: usize) -> Result<Vec<u64>> {
        self.list(name, k)?
            .iter()
            .map(|v| as_ref(v).ok_or_else(|| self.err(format!("attribute {} of {name} should hold references", k + 1))))
            .collect()
    }

    /// Attribute `k` of `name` as `.T.`/`.F.`.
    pub fn boolean(&self, name: &str, k: usize) -> Result<bool> {
        match self.arg(name, k)? {
            Value::Enum(e) if e == "T" => Ok(true),
            Value::Enum(e) if e == "F" => Ok(false),
            other => {
                Err(self.err(format!("attribute {} of {name} should be .T. or .F., found {}", k + 1, describe(other))))
            }
        }
    }
}

fn as_ref(v: &Value) -> Option<u64> {
    match v {
        Value::Ref(r) => Some(*r),
        _ => None,
    }
}

/// A value in words, for messages.
pub fn describe(v: &Value) -> String {
    match v {
        Value::Null => "$".into(),
        Value::Derived => "*".into(),
        Value::Number(x) => format!("the number {x}"),
        Value::Str(s) => format!("the string {s:?}"),
        Value::Enum(e) => format!(".{e}."),
        Value::Ref(r) => format!("#{r}"),
        Value::List(l) => format!("a list of {}", l.len()),
        Value::Typed(t) => format!("{}(…)", t.0),
    }
}

/// Instances by id, with the length and angle units of the file.
pub struct Model<'a> {
    /// The parsed file.
    pub ex: &'a Exchange,
    /// Millimetres per length unit of the file.
    pub length: f64,
    /// Radians per angle unit of the file.
    pub angle: f64,
}

impl<'a> Model<'a> {
    /// Instance `id`, or an error naming `from`, the instance that refers to it.
    pub fn get(&self, id: u64, from: &Entity) -> Result<Entity<'a>> {
        self.ex
            .instances
            .get(&id)
            .map(|inst| Entity { id, inst })
            .ok_or_else(|| from.err(format!("refers to #{id}, which the file does not define")))
    }

    /// A CARTESIAN_POINT, in millimetres.
    pub fn point(&self, id: u64, from: &Entity) -> Result<DVec3> {
        let e = self.get(id, from)?;
        if !e.is("CARTESIAN_POINT") {
            return Err(from.err(format!("#{id} should be a CARTESIAN_POINT, found {}", e.name())));
        }
        Ok(coordinates(&e, &e.numbers("CARTESIAN_POINT", 1)?)? * self.length)
    }

    /// A DIRECTION, normalised.
    pub fn direction(&self, id: u64, from: &Entity) -> Result<DVec3> {
        let e = self.get(id, from)?;
        if !e.is("DIRECTION") {
            return Err(from.err(format!("#{id} should be a DIRECTION, found {}", e.name())));
        }
        let d = coordinates(&e, &e.numbers("DIRECTION", 1)?)?;
        d.try_normalize().ok_or_else(|| e.err("a direction of length 0"))
    }

    /// An AXIS2_PLACEMENT_3D as (origin, x, y): x is the reference direction made perpendicular to the
    /// axis (default axis z, default reference x).
    pub fn placement(&self, id: u64, from: &Entity) -> Result<(DVec3, DVec3, DVec3)> {
        let e = self.get(id, from)?;
        let name = e.name();
        if name != "AXIS2_PLACEMENT_3D" && name != "AXIS2_PLACEMENT_2D" {
            return Err(from.err(format!("#{id} should be an AXIS2_PLACEMENT_3D, found {name}")));
        }
        let origin = self.point(e.reference(name, 1)?, &e)?;
        let opt = |k: usize| -> Result<Option<DVec3>> {
            match e.part(name)?.get(k) {
                Some(Value::Ref(r)) => self.direction(*r, &e).map(Some),
                _ => Ok(None),
            }
        };
        let (z, r) = if name == "AXIS2_PLACEMENT_2D" { (Some(DVec3::Z), opt(2)?) } else { (opt(2)?, opt(3)?) };
        let z = z.unwrap_or(DVec3::Z);
        let r = r.unwrap_or_else(|| if z.x.abs() < 0.9 { DVec3::X } else { DVec3::Y });
        let x = (r - z * r.dot(z))
            .try_normalize()
            .ok_or_else(|| e.err("the reference direction is parallel to the axis"))?;
        Ok((origin, x, z.cross(x)))
    }
}

/// (x, y[, z]) as a point.
fn coordinates(e: &Entity, c: &[f64]) -> Result<DVec3> {
    match c {
        [x, y] => Ok(DVec3::new(*x, *y, 0.0)),
        [x, y, z] => Ok(DVec3::new(*x, *y, *z)),
        _ => Err(e.err(format!("{} coordinates (2 or 3 expected)", c.len()))),
    }
}
