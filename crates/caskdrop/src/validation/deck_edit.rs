//! The calibrated deck: fitted parameters written into the deck text by the deck's writer
//! ([`crate::deck::DeckEdit`], which alone knows where in the text each value lives), under a
//! comment that names the command that produced it.

use super::params::{Param, Target};
use super::ValidationError;
use crate::deck::{DeckEdit, DeckEditError};

impl From<DeckEditError> for ValidationError {
    fn from(e: DeckEditError) -> ValidationError {
        ValidationError::DeckEdit(e.reason)
    }
}

/// The material a material parameter (`MATERIAL.KEY`, canonical as [`super::params::resolve`]
/// names it) belongs to.
fn material_of(q: &Param) -> Result<&str, ValidationError> {
    let key = match q.target {
        Target::LockupStrain(_) => ".lockup_strain",
        Target::LockupStiffness(_) => ".lockup_stiffness",
        Target::DynamicA(_) => ".dynamic.a",
        _ => ".dynamic.b",
    };
    q.name
        .rsplit_once(key)
        .map(|(m, _)| m)
        .ok_or_else(|| ValidationError::DeckEdit(format!("parameter {} names no material", q.name)))
}

/// Write parameter `q` = `v` (SI, as fitted) into `edit`: a zone's strength or lock-up strain
/// in every limiter that declares the zone (a `same_as` limiter follows its model), a
/// material's lock-up strain, lock-up stiffness or dynamic a, b in its table.
pub fn write_param(edit: &mut DeckEdit, q: &Param, v: f64) -> Result<(), ValidationError> {
    match &q.target {
        Target::ZoneStrength(zone) => edit.set_zone_strength(zone, v)?,
        Target::ZoneLockupStrain(zone) => edit.set_zone_lockup_strain(zone, v)?,
        Target::LockupStrain(_) => edit.set_lockup_strain(material_of(q)?, v)?,
        Target::LockupStiffness(_) => edit.set_lockup_stiffness(material_of(q)?, v)?,
        Target::DynamicA(_) => edit.set_dynamic_a(material_of(q)?, v)?,
        Target::DynamicB(_) => edit.set_dynamic_b(material_of(q)?, v)?,
    };
    Ok(())
}

/// Edit the zone-strength, zone lock-up strain (a zone's `lockup_strain` override),
/// dynamic-multiplier and lock-up (strain, stiffness) values of `values` (SI, as fitted) into deck
/// `src`, and put `header` lines (without the `# `) as a comment at its top. The
/// values go into every limiter that declares the zone (a `same_as` limiter follows its model).
pub fn calibrated_deck(
    src: &str,
    values: &[(Param, f64)],
    header: &[String],
) -> Result<String, ValidationError> {
    let mut edit = DeckEdit::new(src)?;
    for (q, v) in values {
        write_param(&mut edit, q, *v)?;
    }
    Ok(edit.finish(header))
}
