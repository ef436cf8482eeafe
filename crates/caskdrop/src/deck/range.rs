//! The physically sensible ranges of deck values (SI), each stated and justified in
//! docs/deck.md, "Ranges".

use crate::units::G0;

/// A range (SI) that a deck value must lie in, beyond its sign: values outside it are typing
/// errors (a unit or an exponent gone wrong) or make derived quantities overflow. Each is stated
/// and justified in docs/deck.md, "Ranges".
pub(super) struct Range {
    /// lower bound (SI)
    pub(super) lo: f64,
    /// whether the lower bound itself is allowed
    pub(super) lo_closed: bool,
    /// upper bound (SI), included
    pub(super) hi: f64,
    /// the range as shown, e.g. "from 0.1 kg to 2000 t"
    pub(super) text: &'static str,
    /// why
    pub(super) why: &'static str,
}

/// The package mass M.
pub(super) const PACKAGE_MASS: Range = Range {
    lo: 0.1,
    lo_closed: true,
    hi: 2.0e6,
    text: "from 0.1 kg to 2000 t",
    why: "a package, or a scale model of one, weighs more than 0.1 kg; the heaviest packages shipped, whole reactor pressure vessels, weigh about 1000 t",
};
/// The mass of one of `package.inertia_parts`.
pub(super) const PART_MASS: Range = Range {
    lo: 0.0,
    lo_closed: false,
    hi: 2.0e6,
    text: "above 0 and at most 2000 t",
    why: "a part is not heavier than the heaviest package",
};
/// A position along the axis or a radius.
pub(super) const COORDINATE: Range = Range {
    lo: -100.0,
    lo_closed: true,
    hi: 100.0,
    text: "within 100 m of the datum, or of the axis",
    why: "no transport package comes near 100 m: the largest are some 15 m long and 6 m across",
};
/// The smallest length and largest radius of a profile.
pub(super) const MIN_SIZE: f64 = 1e-3;
/// The drop height h.
pub(super) const DROP_HEIGHT: Range = Range {
    lo: 1e-3,
    lo_closed: true,
    hi: 1000.0,
    text: "from 1 mm to 1 km",
    why: "the regulatory drops are 0.3 m to 9 m, 10 CFR 71.71 and 71.73; 1 km gives 140 m/s, above any impact test",
};
/// The acceptance limit on the peak deceleration.
pub(super) const PEAK_G: Range = Range {
    lo: G0,
    lo_closed: false,
    hi: 1e4 * G0,
    text: "above 1 g and at most 10000 g",
    why: "a limit at or below 1 g can never be met, as the target alone holds the package up with 1 g; limits are some 50 g to a few hundred g",
};
/// A zone's crush strength p_c.
pub(super) const CRUSH_STRENGTH: Range = Range {
    lo: 1e3,
    lo_closed: true,
    hi: 1e9,
    text: "from 1 kPa to 1 GPa",
    why: "from below the softest crushable foams, some 10 kPa, to far above the strongest crush materials, dense honeycomb and wood at tens of MPa",
};
/// An attachment capacity or a force of a user F-d curve.
pub(super) const FORCE: Range = Range {
    lo: 0.0,
    lo_closed: true,
    hi: 1e12,
    text: "at most 1e12 N = 2.2e8 kip",
    why: "the force that stops 2000 t at 50000 g",
};
/// A temperature (K).
pub(super) const TEMPERATURE: Range = Range {
    lo: 0.0,
    lo_closed: false,
    hi: 2000.0,
    text: "above absolute zero, 0 K = -273.15 C, and at most 2000 K",
    why: "no limiter material is solid above 2000 K: steel melts near 1800 K",
};
/// A crush velocity of a dynamic multiplier table.
pub(super) const VELOCITY: Range = Range {
    lo: 0.0,
    lo_closed: true,
    hi: 1000.0,
    text: "from 0 to 1000 m/s",
    why: "far above any impact speed: a 1 km drop gives 140 m/s",
};
/// The largest dynamic multiplier z; also the bound on z = a + b v at the impact speed.
pub(super) const Z_MAX: f64 = 100.0;

/// `x` with 5 significant digits: plain between 0.001 and 1e6, else with an exponent.
pub(super) fn short(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) || !x.is_finite() {
        return format!("{x:.4e}");
    }
    let digits = (4 - x.abs().log10().floor() as i64).max(0) as usize;
    let t = format!("{x:.digits$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

impl Range {
    pub(super) fn contains(&self, x: f64) -> bool {
        x.is_finite() && (x > self.lo || (self.lo_closed && x == self.lo)) && x <= self.hi
    }
}
