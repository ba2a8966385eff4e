//! The units of a STEP file: each representation context's length and plane angle units
//! (GLOBAL_UNIT_ASSIGNED_CONTEXT, through SI prefixes and CONVERSION_BASED_UNIT chains such as an INCH
//! defined on a MILLI METRE), and which context each instance's coordinates are in: an instance reached from
//! the items of a representation is in that representation's context.

use super::entities::Entity;
use super::part21::{Exchange, IdMap, Value};

/// The units of one representation context.
#[derive(Debug, Clone, PartialEq)]
pub struct ContextUnits {
    /// The context, as the file names it (`#12 REPRESENTATION_CONTEXT '3D'`); empty for the default of a
    /// file that declares no units.
    pub context: String,
    /// The length unit, in words (`inch`, `millimetre`).
    pub length_name: String,
    /// Millimetres per length unit.
    pub length: f64,
    /// Radians per plane angle unit.
    pub angle: f64,
}

impl ContextUnits {
    /// Millimetres and radians: what a file without units is taken to be in.
    fn default_units() -> Self {
        ContextUnits { context: String::new(), length_name: "millimetre".into(), length: 1.0, angle: 1.0 }
    }
}

/// The contexts of a file with their units, and each instance's context.
pub struct FileUnits {
    /// Every context that assigns units, in file order (at least one: the default where none does).
    pub contexts: Vec<ContextUnits>,
    /// The context (an index into `contexts`) of each instance reached from a representation's items.
    of_instance: IdMap<usize>,
}

impl FileUnits {
    /// The units of `id`'s coordinates: its representation's context, else the file's first.
    pub fn of(&self, id: u64) -> &ContextUnits {
        &self.contexts[self.of_instance.get(&id).copied().unwrap_or(0)]
    }

    /// Read the units of every context of `ex` and the context of every instance.
    pub fn read(ex: &Exchange) -> FileUnits {
        let mut contexts = Vec::new();
        let mut index: IdMap<usize> = IdMap::default();
        for id in &ex.order {
            let e = Entity { id: *id, inst: &ex.instances[id] };
            if let Some(units) = context_units(ex, &e) {
                index.insert(*id, contexts.len());
                contexts.push(units);
            }
        }
        if contexts.is_empty() {
            contexts.push(ContextUnits::default_units());
        }
        // Which context an instance is in matters only where the contexts' units differ; the walk over the
        // whole file is then worth its cost.
        let uniform = contexts.iter().all(|c| (c.length, c.angle) == (contexts[0].length, contexts[0].angle));
        let of_instance = if uniform { IdMap::default() } else { assign(ex, &index) };
        FileUnits { contexts, of_instance }
    }
}

/// The units a context assigns, if it is a GLOBAL_UNIT_ASSIGNED_CONTEXT.
fn context_units(ex: &Exchange, e: &Entity) -> Option<ContextUnits> {
    // Asked of every instance: the test comes first, as a failed lookup builds its error message.
    if !e.is("GLOBAL_UNIT_ASSIGNED_CONTEXT") {
        return None;
    }
    let units = e.references("GLOBAL_UNIT_ASSIGNED_CONTEXT", 0).ok()?;
    // Named by its id and its REPRESENTATION_CONTEXT identifier ('3D Context with UNIT and UNCERTAINTY').
    let identifier = match e.part("REPRESENTATION_CONTEXT").ok().and_then(|p| p.first()) {
        Some(Value::Str(s)) if !s.is_empty() => format!(" '{s}'"),
        _ => String::new(),
    };
    let context = format!("#{} REPRESENTATION_CONTEXT{identifier}", e.id);
    let mut out = ContextUnits { context, ..ContextUnits::default_units() };
    for r in units {
        let Some(inst) = ex.instances.get(&r) else { continue };
        let u = Entity { id: r, inst };
        if u.is("LENGTH_UNIT") {
            if let Some((length, name)) = length_factor(ex, &u, 0) {
                (out.length, out.length_name) = (length, name);
            }
        } else if u.is("PLANE_ANGLE_UNIT") {
            if let Some(angle) = angle_factor(ex, &u, 0) {
                out.angle = angle;
            }
        }
    }
    Some(out)
}

/// Millimetres per length unit `e` and its name: an SI metre with its prefix, or a conversion-based unit
/// (a LENGTH_MEASURE_WITH_UNIT of another length unit, to any depth below 8).
fn length_factor(ex: &Exchange, e: &Entity, depth: usize) -> Option<(f64, String)> {
    if e.is("SI_UNIT") {
        let prefix = match e.part("SI_UNIT").ok()?.first() {
            Some(Value::Enum(p)) => p.clone(),
            _ => String::new(),
        };
        let f = match prefix.as_str() {
            "" => 1000.0,
            "MILLI" => 1.0,
            "CENTI" => 10.0,
            "DECI" => 100.0,
            "MICRO" => 1e-3,
            "NANO" => 1e-6,
            "DECA" => 1e4,
            "HECTO" => 1e5,
            "KILO" => 1e6,
            _ => return None,
        };
        return Some((f, format!("{}metre", prefix.to_lowercase())));
    }
    let (value, base) = conversion(ex, e, depth)?;
    let name = match e.part("CONVERSION_BASED_UNIT").ok()?.first() {
        Some(Value::Str(s)) => s.to_lowercase(),
        _ => String::new(),
    };
    let (f, _) = length_factor(ex, &base, depth + 1)?;
    Some((value * f, name))
}

/// Radians per plane angle unit `e`: the SI radian, or a conversion-based unit such as DEGREE.
fn angle_factor(ex: &Exchange, e: &Entity, depth: usize) -> Option<f64> {
    if e.is("SI_UNIT") {
        return Some(1.0);
    }
    let (value, base) = conversion(ex, e, depth)?;
    Some(value * angle_factor(ex, &base, depth + 1)?)
}

/// A CONVERSION_BASED_UNIT's factor and the unit it is written in (its measure with unit).
fn conversion<'a>(ex: &'a Exchange, e: &Entity, depth: usize) -> Option<(f64, Entity<'a>)> {
    if depth >= 8 || !e.is("CONVERSION_BASED_UNIT") {
        return None;
    }
    let r = e.reference("CONVERSION_BASED_UNIT", 1).ok()?;
    let m = Entity { id: r, inst: ex.instances.get(&r)? };
    let value = m.number(m.name(), 0).ok()?;
    let base = m.reference(m.name(), 1).ok()?;
    let value = if value.is_finite() && value > 0.0 { value } else { return None };
    Some((value, Entity { id: base, inst: ex.instances.get(&base)? }))
}

/// The context of every instance reached from a representation's items (in file order: the first
/// representation that reaches an instance gives it its context). The walk does not enter another
/// representation (a mapped item's), which has a context of its own.
fn assign(ex: &Exchange, contexts: &IdMap<usize>) -> IdMap<usize> {
    let mut out: IdMap<usize> = IdMap::default();
    let mut stack = Vec::new();
    for id in &ex.order {
        let e = Entity { id: *id, inst: &ex.instances[id] };
        let name = e.name();
        if !name.ends_with("REPRESENTATION") || e.inst.parts.len() != 1 {
            continue;
        }
        let Some(&context) = e.reference(name, 2).ok().and_then(|c| contexts.get(&c)) else { continue };
        stack.extend(e.references(name, 1).unwrap_or_default());
        while let Some(r) = stack.pop() {
            let Some(inst) = ex.instances.get(&r) else { continue };
            if out.contains_key(&r) {
                continue;
            }
            out.insert(r, context);
            let reached = Entity { id: r, inst };
            if reached.name().ends_with("REPRESENTATION") {
                continue;
            }
            for (_, params) in &inst.parts {
                params.iter().for_each(|v| push_refs(v, &mut stack));
            }
        }
    }
    out
}

/// Every instance `v` refers to, at any depth of its lists and typed values, onto `out`.
pub(super) fn push_refs(v: &Value, out: &mut Vec<u64>) {
    match v {
        Value::Ref(r) => out.push(*r),
        Value::List(l) => l.iter().for_each(|x| push_refs(x, out)),
        Value::Typed(t) => t.1.iter().for_each(|x| push_refs(x, out)),
        _ => {}
    }
}
