//! The deck's writer: new values put into a deck's text with `toml_edit`, keeping its comments
//! and layout, under a comment header that says what produced it. With the reader, this is the
//! one place that knows where in the text a value lives (`[[limiters.END.zones]]` tables by
//! `name`, `[materials.NAME]` and its `dynamic` table); calibration and sizing say which value
//! to set, in SI.
//!
//! ```
//! use caskdrop::deck::{parse_deck, DeckEdit, HISTAR100_START_TOML};
//! use caskdrop::units::PSI;
//! let mut edit = DeckEdit::new(HISTAR100_START_TOML).unwrap();
//! edit.set_zone_strength("E", 1500.0 * PSI).unwrap();
//! let text = edit.finish(&["made by an example".to_string()]);
//! assert!(text.starts_with("# made by an example\n#\n"));
//! let p = parse_deck(&text, "edited.toml", None).unwrap();
//! let e = p.limiters[0].geometry.zones.zones.iter().find(|z| z.name == "E").unwrap();
//! assert!((e.crush_strength / PSI - 1500.0).abs() < 1e-6);
//! ```

use crate::units::PSI;
use toml_edit::{DocumentMut, Item, Table, Value};

/// A deck text that could not be edited: it is not TOML, or it lacks the table or zone a value
/// goes into.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot edit the deck: {reason}")]
pub struct DeckEditError {
    /// what is missing or wrong in the text
    pub reason: String,
}

fn edit_err(reason: String) -> DeckEditError {
    DeckEditError { reason }
}

/// `v` with `digits` significant digits, as a plain decimal (no exponent), trailing zeros kept
/// to that precision.
pub fn significant(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i64;
    let decimals = (digits as i64 - 1 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

/// A pressure `pa` (Pa) in the unit of the value it replaces (psi, ksi, MPa, kPa or Pa; psi
/// otherwise), with 7 significant digits, e.g. `"1234.568 psi"`.
pub fn pressure_text(pa: f64, original: Option<&str>) -> String {
    let unit = original
        .and_then(|s| s.split_whitespace().last())
        .unwrap_or("psi");
    let (u, factor) = match unit {
        "ksi" => ("ksi", 1000.0 * PSI),
        "MPa" => ("MPa", 1e6),
        "kPa" => ("kPa", 1e3),
        "Pa" => ("Pa", 1.0),
        _ => ("psi", PSI),
    };
    format!("{} {u}", significant(pa / factor, 7))
}

/// A plain number written with 6 significant digits (a strain, a stiffness, a multiplier).
fn plain(v: f64) -> Value {
    Value::from(significant(v, 6).parse::<f64>().unwrap_or(v))
}

/// Replace `slot` by `new`, keeping the slot's decor (its comments and spacing).
fn set_keep_decor(slot: &mut Value, new: Value) {
    let decor = slot.decor().clone();
    *slot = new;
    *slot.decor_mut() = decor;
}

/// Set `key` of a table-like item to `new`, keeping its decor (comments); insert it if absent.
/// `what` names the table in the error when the item is not a table.
fn set_in(item: &mut Item, key: &str, new: Value, what: &str) -> Result<(), DeckEditError> {
    let t = item
        .as_table_like_mut()
        .ok_or_else(|| edit_err(format!("{what} is not a table")))?;
    match t.get_mut(key).and_then(Item::as_value_mut) {
        Some(v) => set_keep_decor(v, new),
        None => {
            t.insert(key, Item::Value(new));
        }
    }
    Ok(())
}

/// Set `key` of a zone table to `new`, keeping its decor; insert it if absent.
fn set_in_zone(z: &mut Table, key: &str, new: Value) {
    match z.get_mut(key).and_then(Item::as_value_mut) {
        Some(slot) => set_keep_decor(slot, new),
        None => {
            z.insert(key, Item::Value(new));
        }
    }
}

/// An edit of a deck's text: values set one by one (each in every limiter that declares the
/// zone, or in the material's table), then [`DeckEdit::finish`] gives the new text. Comments
/// and layout are kept; a value replaced keeps its comment.
#[derive(Debug, Clone)]
pub struct DeckEdit {
    doc: DocumentMut,
}

impl DeckEdit {
    /// Start editing deck text `text`; an error when it is not TOML.
    pub fn new(text: &str) -> Result<DeckEdit, DeckEditError> {
        let doc = text
            .parse()
            .map_err(|e: toml_edit::TomlError| edit_err(e.to_string()))?;
        Ok(DeckEdit { doc })
    }

    /// Every zone table of every limiter (`[[limiters.END.zones]]`).
    fn zones(&mut self) -> Result<Vec<&mut Table>, DeckEditError> {
        let lims = self
            .doc
            .get_mut("limiters")
            .and_then(Item::as_table_like_mut)
            .ok_or_else(|| edit_err("no [limiters] table".into()))?;
        let mut out = Vec::new();
        for (_, lim) in lims.iter_mut() {
            if let Some(zones) = lim.get_mut("zones").and_then(Item::as_array_of_tables_mut) {
                out.extend(zones.iter_mut());
            }
        }
        Ok(out)
    }

    /// The zone tables named `zone`, in every limiter that declares it (a `same_as` limiter
    /// follows its model and declares none); an error when none does.
    fn zones_named(&mut self, zone: &str) -> Result<Vec<&mut Table>, DeckEditError> {
        let found: Vec<&mut Table> = self
            .zones()?
            .into_iter()
            .filter(|z| z.get("name").and_then(Item::as_str) == Some(zone))
            .collect();
        if found.is_empty() {
            return Err(edit_err(format!("no zone named {zone} in the deck text")));
        }
        Ok(found)
    }

    /// The `[materials.NAME]` table of material `material`.
    fn material(&mut self, material: &str) -> Result<&mut Item, DeckEditError> {
        self.doc
            .get_mut("materials")
            .and_then(|t| t.get_mut(material))
            .ok_or_else(|| edit_err(format!("no [materials.{material}] in the deck text")))
    }

    /// The `dynamic` table of material `material`.
    fn dynamic(&mut self, material: &str) -> Result<&mut Item, DeckEditError> {
        self.material(material)?
            .get_mut("dynamic")
            .ok_or_else(|| edit_err(format!("materials.{material} has no dynamic")))
    }

    /// Set the crush strength p_c of zone `zone` to `pa` (Pa) in every limiter that declares
    /// it, written in the unit of the value it replaces ([`pressure_text`]).
    pub fn set_zone_strength(&mut self, zone: &str, pa: f64) -> Result<&mut Self, DeckEditError> {
        for z in self.zones_named(zone)? {
            let orig = z
                .get("crush_strength")
                .and_then(Item::as_str)
                .map(String::from);
            let text = pressure_text(pa, orig.as_deref());
            set_in_zone(z, "crush_strength", Value::from(text));
        }
        Ok(self)
    }

    /// Set the lock-up strain eps_L of zone `zone` alone (its `lockup_strain` override, which
    /// gives the zone its own copy of its material) in every limiter that declares it.
    pub fn set_zone_lockup_strain(
        &mut self,
        zone: &str,
        eps: f64,
    ) -> Result<&mut Self, DeckEditError> {
        for z in self.zones_named(zone)? {
            set_in_zone(z, "lockup_strain", plain(eps));
        }
        Ok(self)
    }

    /// Set the lock-up strain eps_L of material `material`'s analytic pressure law (section 3).
    pub fn set_lockup_strain(
        &mut self,
        material: &str,
        eps: f64,
    ) -> Result<&mut Self, DeckEditError> {
        let what = format!("materials.{material}");
        set_in(self.material(material)?, "lockup_strain", plain(eps), &what)?;
        Ok(self)
    }

    /// Set the lock-up stiffness k of material `material`'s analytic pressure law,
    /// p = p_c [1 + k ((eps - eps_L) / (1 - eps_L))^2] past lock-up.
    pub fn set_lockup_stiffness(
        &mut self,
        material: &str,
        k: f64,
    ) -> Result<&mut Self, DeckEditError> {
        let what = format!("materials.{material}");
        set_in(
            self.material(material)?,
            "lockup_stiffness",
            plain(k),
            &what,
        )?;
        Ok(self)
    }

    /// Set the intercept a of material `material`'s dynamic multiplier z = a + b v (section 6).
    pub fn set_dynamic_a(&mut self, material: &str, a: f64) -> Result<&mut Self, DeckEditError> {
        let what = format!("materials.{material}.dynamic");
        set_in(self.dynamic(material)?, "a", plain(a), &what)?;
        Ok(self)
    }

    /// Set the slope b (s/m) of material `material`'s dynamic multiplier z = a + b v, written
    /// in s/m with 6 significant digits.
    pub fn set_dynamic_b(&mut self, material: &str, b: f64) -> Result<&mut Self, DeckEditError> {
        let what = format!("materials.{material}.dynamic");
        let text = Value::from(format!("{} s/m", significant(b, 6)));
        set_in(self.dynamic(material)?, "b", text, &what)?;
        Ok(self)
    }

    /// The edited text with `header` lines (without the `# `) as a comment at its top, then
    /// `#`; the text alone when `header` is empty.
    pub fn finish(self, header: &[String]) -> String {
        let mut out = String::new();
        for h in header {
            out.push_str("# ");
            out.push_str(h);
            out.push('\n');
        }
        if !header.is_empty() {
            out.push_str("#\n");
        }
        out.push_str(&self.doc.to_string());
        out
    }
}

/// Deck `src` with new zone crush strengths (zone name, Pa) and `header` lines at its top: what
/// the sizing writes; comments and layout kept.
pub fn strengths_deck(
    src: &str,
    strengths: &[(String, f64)],
    header: &[String],
) -> Result<String, DeckEditError> {
    let mut edit = DeckEdit::new(src)?;
    for (name, pa) in strengths {
        edit.set_zone_strength(name, *pa)?;
    }
    Ok(edit.finish(header))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_replaced_value_keeps_its_unit_and_comment() {
        let src = "[[limiters.top.zones]]\nname = \"E\"\ncrush_strength = \"10 MPa\" # as tested\n";
        let mut e = DeckEdit::new(src).unwrap();
        e.set_zone_strength("E", 12.5e6).unwrap();
        let out = e.finish(&[]);
        assert_eq!(
            out,
            "[[limiters.top.zones]]\nname = \"E\"\ncrush_strength = \"12.50000 MPa\" # as tested\n"
        );
    }

    #[test]
    fn a_missing_zone_or_material_is_an_error_naming_it() {
        let src = "[limiters.top]\n[[limiters.top.zones]]\nname = \"E\"\n[materials.al]\n";
        let mut e = DeckEdit::new(src).unwrap();
        let err = e.set_zone_strength("K", 1e6).unwrap_err();
        assert_eq!(
            err.to_string(),
            "cannot edit the deck: no zone named K in the deck text"
        );
        // (toml_edit reads an absent key of a table as an empty item, not as absent)
        let err = e.set_dynamic_b("al", 0.01).unwrap_err();
        assert_eq!(
            err.to_string(),
            "cannot edit the deck: materials.al.dynamic is not a table"
        );
        let err = e.set_lockup_strain("cu", 0.6).unwrap_err();
        assert_eq!(
            err.to_string(),
            "cannot edit the deck: materials.cu is not a table"
        );
        let mut e = DeckEdit::new("[limiters.top]\n").unwrap();
        let err = e.set_lockup_strain("cu", 0.6).unwrap_err();
        assert_eq!(
            err.to_string(),
            "cannot edit the deck: no [materials.cu] in the deck text"
        );
    }

    #[test]
    fn the_header_is_a_comment_block_at_the_top() {
        let e = DeckEdit::new("a = 1\n").unwrap();
        assert_eq!(
            e.finish(&["one".into(), "two".into()]),
            "# one\n# two\n#\na = 1\n"
        );
    }
}
