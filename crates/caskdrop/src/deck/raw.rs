//! The deck as written: the serde types of its tables, each value with its span in the text
//! (for the located errors), before any unit is converted or any check made.

use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

pub(super) type S = Spanned<String>;
pub(super) type F = Spanned<f64>;
/// A list written in the deck, each element as written (checked for its count and types by the
/// reader, so that a point or a row with a third element is an error, not silently cut short).
pub(super) type Row = Spanned<Vec<Spanned<toml::Value>>>;
/// A profile: a list of `[s, r]` points.
pub(super) type Profile = Spanned<Vec<Row>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDeck {
    pub(super) package: Spanned<RawPackage>,
    pub(super) acceptance: Spanned<RawAcceptance>,
    pub(super) overpack: Spanned<RawSolid>,
    pub(super) materials: BTreeMap<String, Spanned<RawMaterial>>,
    pub(super) limiters: RawLimiters,
    #[serde(default)]
    pub(super) crush: Option<Spanned<RawCrush>>,
    /// read by `design::design_spec` (after the rest, so that its errors come in file order)
    #[serde(default, rename = "design")]
    pub(super) _design: Option<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPackage {
    pub(super) name: S,
    #[serde(default)]
    pub(super) geometry_inferred: bool,
    pub(super) mass: S,
    pub(super) cg: S,
    pub(super) inertia: Option<S>,
    #[serde(default)]
    pub(super) inertia_parts: Vec<Spanned<RawInertiaPart>>,
    pub(super) drop_height: S,
}

/// `[crush]`: options of the static crush model.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCrush {
    pub(super) strain: Option<S>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawInertiaPart {
    pub(super) name: S,
    pub(super) mass: S,
    pub(super) radius: S,
    pub(super) x_min: S,
    pub(super) x_max: S,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAcceptance {
    pub(super) peak_g: S,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSolid {
    pub(super) profile: Profile,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMaterial {
    pub(super) preset: Option<S>,
    pub(super) elastic_strain: Option<F>,
    pub(super) lockup_strain: Option<F>,
    pub(super) lockup_stiffness: Option<F>,
    pub(super) coupon: Option<S>,
    pub(super) transverse_ratio: F,
    pub(super) dynamic: Spanned<RawDynamic>,
    #[serde(default)]
    pub(super) temperature: Vec<Row>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDynamic {
    pub(super) a: Option<F>,
    pub(super) b: Option<S>,
    pub(super) constant: Option<F>,
    pub(super) table: Option<Spanned<Vec<Row>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLimiters {
    // optional here so that a missing one is reported as `limiters.bottom` (the TOML reader
    // would locate it in the sibling table and name it `limiters.top.bottom`)
    pub(super) top: Option<Spanned<RawLimiter>>,
    pub(super) bottom: Option<Spanned<RawLimiter>>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLimiter {
    pub(super) same_as: Option<S>,
    pub(super) mass: Option<S>,
    pub(super) centroid: Option<S>,
    pub(super) unloading_stiffness: Option<S>,
    pub(super) envelope: Option<Profile>,
    pub(super) backbone: Option<Vec<Profile>>,
    pub(super) zones: Option<Vec<Spanned<RawZone>>>,
    pub(super) fd_curve: Option<S>,
    pub(super) fd_material: Option<S>,
    pub(super) attachment: Option<Spanned<RawAttachment>>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAttachment {
    pub(super) axial: S,
    pub(super) transverse: S,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct RawZone {
    pub(super) name: S,
    pub(super) material: S,
    pub(super) cells: S,
    pub(super) crush_strength: S,
    pub(super) lockup_strain: Option<F>,
    pub(super) rest: Option<Spanned<bool>>,
    pub(super) regions: Option<Spanned<Vec<Spanned<RawRegion>>>>,
}

impl RawZone {
    /// The regions as written (none when the key is absent).
    pub(super) fn regions(&self) -> &[Spanned<RawRegion>] {
        self.regions.as_ref().map_or(&[], |r| r.get_ref())
    }
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRegion {
    pub(super) s_min: Option<S>,
    pub(super) s_max: Option<S>,
    pub(super) r_min: Option<S>,
    pub(super) r_max: Option<S>,
}
