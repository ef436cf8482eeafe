//! The crush material and its laws: the honeycomb pressure-strain law p = f(p_c, eps) (paper
//! section 3, here), the off-axis reduction of uniaxial honeycomb (`off_axis`), the dynamic
//! (rate) multiplier z(v) (paper section 6, `rate`) and the temperature factor on crush
//! strength (here).

mod off_axis;
pub(crate) mod rate;

pub use crate::geometry::CellDirection;
pub use rate::DynamicLaw;
pub use rate::{DynamicMultiplier, MultiplierError};
use serde::Serialize;

/// Shape of the pressure-strain curve of a crush material.
///
/// The paper (section 3) fits all coupons by one relation p = f(p_c, eps): an initial near-linear
/// rise, a plateau at the crush strength p_c, and a steep rise once the strain passes about
/// 60-70 % (lock-up). [`PressureLaw::Analytic`] implements
///
/// ```text
///   p = p_c eps / eps_e                                for eps <= eps_e       (elastic rise)
///   p = p_c                                            for eps_e < eps <= eps_L (plateau)
///   p = p_c [1 + k ((eps - eps_L) / (1 - eps_L))^2]    for eps > eps_L         (lock-up)
/// ```
///
/// with eps_e the strain at which the plateau is reached, eps_L the lock-up strain and k the
/// lock-up stiffness (p = (1 + k) p_c at full compaction, eps = 1). [`PressureLaw::Table`] is a
/// coupon curve p/p_c against eps, linearly interpolated (and extrapolated past its last point
/// with its last slope).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum PressureLaw {
    /// The analytic elastic-plateau-lock-up law.
    Analytic {
        /// strain at the end of the elastic rise, eps_e (0 < eps_e < eps_L)
        elastic_strain: f64,
        /// lock-up strain eps_L (paper: 0.6-0.7)
        lockup_strain: f64,
        /// lock-up stiffness k (dimensionless, > 0)
        lockup_stiffness: f64,
    },
    /// Tabulated coupon curve: strain (increasing, from 0) and p/p_c at each strain.
    Table {
        /// strains, strictly increasing, first 0
        strain: Vec<f64>,
        /// pressure over crush strength at each strain (non-decreasing)
        ratio: Vec<f64>,
    },
}

impl PressureLaw {
    /// Dimensionless pressure p / p_c at strain `eps` (eps < 0 gives 0).
    pub fn ratio(&self, eps: f64) -> f64 {
        if eps <= 0.0 {
            return 0.0;
        }
        match self {
            PressureLaw::Analytic {
                elastic_strain,
                lockup_strain,
                lockup_stiffness,
            } => {
                if eps <= *elastic_strain {
                    eps / elastic_strain
                } else if eps <= *lockup_strain {
                    1.0
                } else {
                    let x = (eps - lockup_strain) / (1.0 - lockup_strain);
                    1.0 + lockup_stiffness * x * x
                }
            }
            PressureLaw::Table { strain, ratio } => interp_extrapolate(strain, ratio, eps),
        }
    }

    /// Strain at which lock-up begins (for reports): eps_L, or for a table the first strain where
    /// the curve exceeds 1.5 p_c after its plateau (1.0 when it never does).
    pub fn lockup_strain(&self) -> f64 {
        match self {
            PressureLaw::Analytic { lockup_strain, .. } => *lockup_strain,
            PressureLaw::Table { strain, ratio } => strain
                .iter()
                .zip(ratio)
                .skip_while(|(_, &r)| r < 1.0)
                .find(|(_, &r)| r > 1.5)
                .map(|(&e, _)| e)
                .unwrap_or(1.0),
        }
    }
}

/// Linear interpolation in a strictly increasing table, extrapolating past the last point with the
/// last segment's slope and clamping below the first point.
pub fn interp_extrapolate(x: &[f64], y: &[f64], at: f64) -> f64 {
    let n = x.len();
    if n == 0 {
        return 0.0;
    }
    if n == 1 || at <= x[0] {
        return y[0];
    }
    let i = match x.binary_search_by(|v| v.total_cmp(&at)) {
        Ok(i) => return y[i],
        Err(i) => i.min(n - 1),
    };
    let (x0, x1, y0, y1) = (x[i - 1], x[i], y[i - 1], y[i]);
    y0 + (y1 - y0) * (at - x0) / (x1 - x0)
}

/// A crush material: pressure law shape, off-axis behaviour, dynamic multiplier parameters and
/// temperature factor on crush strength.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Material {
    /// name as in the deck
    pub name: String,
    /// pressure-strain law shape
    pub law: PressureLaw,
    /// transverse crush strength over axial crush strength, rho (uniaxial honeycomb)
    pub transverse_ratio: f64,
    /// dynamic multiplier z(v) on the static resistance (paper section 6)
    pub dynamic: DynamicLaw,
    /// temperature factor on crush strength: (temperature K, factor), increasing temperature;
    /// empty means 1 at every temperature
    pub temperature_factor: Vec<(f64, f64)>,
    /// the material preset the deck named (`preset = "..."`), whose data filled what the deck
    /// left out
    pub preset: Option<&'static MaterialPreset>,
}

/// Published material data a deck's material can start from (`preset = "NAME"`): the lock-up
/// (densification) strain measured on coupons, its physical range and the sources. The crush
/// strength is not here: it depends on the foil gauge and cell size of the core bought, and the
/// deck gives it per zone.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MaterialPreset {
    /// the preset's name in the deck
    pub name: &'static str,
    /// what material it is
    pub description: &'static str,
    /// lock-up strain eps_L of the analytic law: the densification strain of the coupon tests
    pub lockup_strain: f64,
    /// the range of eps_L the sources support (a fitted value outside it is not the material)
    pub lockup_range: (f64, f64),
    /// largest rise of the crush strength with impact speed the sources report, as z - 1 at the
    /// drop's impact speed (a fitted dynamic multiplier above 1 + this is not the material)
    pub dynamic_rise_max: f64,
    /// where the numbers come from
    pub source: &'static str,
}

/// The shipped presets.
pub const PRESETS: [MaterialPreset; 1] = [MaterialPreset {
    name: "al5052-honeycomb",
    description: "aluminium honeycomb (5052 alloy foil), crushed along the cells",
    lockup_strain: 0.75,
    lockup_range: (0.60, 0.75),
    dynamic_rise_max: 0.19,
    source: "densification strain 0.75: out-of-plane compression of aluminium honeycomb core, \"the final densification occurs always at the same strain level (around 75%)\" from room temperature to 300 C (Metals 2024, 14(5), 544, University of Rome Tor Vergata, doi:10.3390/met14050544); lower end of the range 0.60: the paper (Singh, Soler and Bullard, section 3, lock-up at 60-70 % strain); rise with impact speed up to 19 %: drop-hammer and split-Hopkinson tests of aluminium honeycomb raised the plateau stress by 10 to 19 % on average over quasi-static (Ciepielewski, Gieleta and Miedzinska, Materials 2022, 15(5), 1793, doi:10.3390/ma15051793)",
}];

/// The preset named `name`, if any.
pub fn preset(name: &str) -> Option<&'static MaterialPreset> {
    PRESETS.iter().find(|p| p.name == name)
}

impl Material {
    /// Crush strength factor at temperature `t_kelvin` (linear interpolation, clamped at the ends
    /// of the table; 1 when the deck gives no table).
    pub fn temperature_factor_at(&self, t_kelvin: f64) -> f64 {
        if self.temperature_factor.is_empty() {
            return 1.0;
        }
        let (x, y): (Vec<f64>, Vec<f64>) = self.temperature_factor.iter().copied().unzip();
        let last = x.len() - 1;
        interp_extrapolate(&x, &y, t_kelvin.min(x[last]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn law() -> PressureLaw {
        PressureLaw::Analytic {
            elastic_strain: 0.02,
            lockup_strain: 0.65,
            lockup_stiffness: 20.0,
        }
    }

    #[test]
    fn analytic_law_has_rise_plateau_and_lockup() {
        let l = law();
        assert_relative_eq!(l.ratio(0.01), 0.5);
        assert_relative_eq!(l.ratio(0.02), 1.0);
        assert_relative_eq!(l.ratio(0.3), 1.0);
        assert_relative_eq!(l.ratio(0.65), 1.0);
        // halfway from lock-up to full compaction: 1 + 20 * 0.25 = 6
        assert_relative_eq!(l.ratio(0.825), 6.0, max_relative = 1e-12);
        assert_relative_eq!(l.ratio(1.0), 21.0, max_relative = 1e-12);
        assert_eq!(l.ratio(-0.1), 0.0);
        // monotone
        let mut prev = 0.0;
        for i in 0..=1000 {
            let r = l.ratio(i as f64 / 1000.0);
            assert!(r >= prev);
            prev = r;
        }
    }

    #[test]
    fn table_law_interpolates() {
        let t = PressureLaw::Table {
            strain: vec![0.0, 0.02, 0.7, 0.8],
            ratio: vec![0.0, 1.0, 1.0, 3.0],
        };
        assert_relative_eq!(t.ratio(0.01), 0.5);
        assert_relative_eq!(t.ratio(0.75), 2.0);
        assert_relative_eq!(t.ratio(0.9), 5.0, max_relative = 1e-12); // last slope extrapolated
        assert_relative_eq!(t.lockup_strain(), 0.8);
    }

    #[test]
    fn off_axis_factor_limits() {
        assert_relative_eq!(CellDirection::Axial.off_axis_factor(1.0, 0.1), 1.0);
        assert_relative_eq!(CellDirection::Axial.off_axis_factor(0.0, 0.1), 0.1);
        let c45 = std::f64::consts::FRAC_1_SQRT_2;
        assert_relative_eq!(
            CellDirection::Radial.off_axis_factor(c45, 0.1),
            0.55,
            max_relative = 1e-12
        );
        assert_relative_eq!(CellDirection::CrossCore.off_axis_factor(0.0, 0.1), 1.0);
    }
}
