//! Geometry engine: solids of revolution, interpenetration areas, CG-over-corner angle and
//! available crush (paper sections 2 and 4).

mod footprint;
mod solid;
mod support_hull;
mod zones;

pub use footprint::{
    interpenetration, strain_columns, InterfaceAreas, Interpenetration, Resolution, StrainColumn,
    StrainColumns,
};
pub use solid::ProfileError;
pub use solid::{Orientation, RigidCore, SolidOfRevolution};
pub use support_hull::SupportHull;
pub use zones::{CellDirection, HoneycombZone, Region, ZoneMap};

/// The crushable part of one limiter in its own frame (s outward along the axis): envelope,
/// rigid core (backbone and overpack, cut to the envelope's axial range) and honeycomb zones.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LimiterGeometry {
    /// outer envelope of the limiter
    pub envelope: SolidOfRevolution,
    /// rigid backbone and overpack over the limiter
    pub core: RigidCore,
    /// honeycomb zones
    pub zones: ZoneMap,
    /// strain measure of the pressure law (the crush model's choice, `[crush] strain`)
    pub strain: StrainMeasure,
}

/// Which thickness and which crush make the strain of the pressure law p_z(eps) (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum StrainMeasure {
    /// eps = (d_ext + d_int) / T(theta) at both interfaces
    #[default]
    Total,
    /// eps_i = d_i / T(theta) at each interface
    PerInterface,
    /// each footprint column's own crush over its own honeycomb thickness
    Local,
}

impl StrainMeasure {
    /// Every measure, in the order of the docs.
    pub const ALL: [StrainMeasure; 3] = [
        StrainMeasure::Total,
        StrainMeasure::PerInterface,
        StrainMeasure::Local,
    ];
    /// The deck's word for it.
    pub fn text(self) -> &'static str {
        match self {
            StrainMeasure::Total => "total",
            StrainMeasure::PerInterface => "per-interface",
            StrainMeasure::Local => "local",
        }
    }
    /// The measure named `s` (the deck's word), or None.
    pub fn parse(s: &str) -> Option<StrainMeasure> {
        StrainMeasure::ALL.into_iter().find(|m| m.text() == s)
    }
    /// The definition, for table notes.
    pub fn definition(self) -> &'static str {
        match self {
            StrainMeasure::Total => "strain eps = (d_ext + d_int) / T at both interfaces (T: available crush)",
            StrainMeasure::PerInterface => "strain eps_i = d_i / T at each interface (T: available crush)",
            StrainMeasure::Local => "strain per footprint column eps_c = (crush of the column at both interfaces) / (its own honeycomb thickness between envelope and rigid core)",
        }
    }
}
