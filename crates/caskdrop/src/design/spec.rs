//! The design study as declared in the deck's optional `[design]` table (paper section 2, step
//! 6: "evaluate the effects of tolerances on crush properties and on package weight"): the
//! tolerance cases of the envelope and the distributions of the Monte Carlo study.

use super::rng::CounterRng;
use super::DesignError;
use serde::Serialize;

/// 0 degrees Celsius in kelvin.
pub const ZERO_CELSIUS: f64 = 273.15;

/// How per-zone crush-strength factors combine into tolerance cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ZoneCoupling {
    /// case k uses the k-th factor of every zone (all zones soft together, stiff together): the
    /// number of crush cases is the length of the factor lists
    Together,
    /// every zone takes each of its factors independently: the crush cases are the Cartesian
    /// product of the zones' factor lists
    Independent,
}

/// Crush-strength factors of one named zone (overriding the common list for that zone).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZoneFactors {
    /// zone name as in the deck (e.g. "E")
    pub zone: String,
    /// factors on the zone's nominal crush strength, e.g. [0.85, 1.0, 1.15]
    pub factors: Vec<f64>,
}

/// A probability distribution of one design variable (a factor, or an angle in degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "dist", rename_all = "lowercase")]
pub enum Distribution {
    /// always the same value (no scatter)
    Fixed {
        /// the value
        value: f64,
    },
    /// normal N(mean, sd^2) truncated to [min, max] (by rejection; sd = 0 gives the mean)
    Normal {
        /// mean
        mean: f64,
        /// standard deviation (>= 0)
        sd: f64,
        /// lower bound
        min: f64,
        /// upper bound
        max: f64,
    },
    /// uniform on [min, max]
    Uniform {
        /// lower bound
        min: f64,
        /// upper bound
        max: f64,
    },
}

impl Distribution {
    /// One draw. Normal: x = mean + sd sqrt(-2 ln u1) cos(2 pi u2) (Box-Muller), redrawn until
    /// min <= x <= max (at most 1000 tries, then clamped); uniform: x = min + (max - min) u.
    pub fn sample(&self, rng: &mut CounterRng) -> f64 {
        match *self {
            Distribution::Fixed { value } => value,
            Distribution::Normal { mean, sd, min, max } => {
                if sd == 0.0 {
                    return mean;
                }
                let mut x = mean;
                for _ in 0..1000 {
                    let u1 = rng.next_open01();
                    let u2 = rng.next_open01();
                    x = mean + sd * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                    if (min..=max).contains(&x) {
                        return x;
                    }
                }
                x.clamp(min, max)
            }
            Distribution::Uniform { min, max } => {
                if max == min {
                    return min;
                }
                min + (max - min) * rng.next_open01()
            }
        }
    }

    /// Smallest value a draw can take.
    pub fn lower(&self) -> f64 {
        match *self {
            Distribution::Fixed { value } => value,
            Distribution::Normal { mean, sd, min, .. } => {
                if sd == 0.0 {
                    mean
                } else {
                    min
                }
            }
            Distribution::Uniform { min, .. } => min,
        }
    }

    /// Largest value a draw can take.
    pub fn upper(&self) -> f64 {
        match *self {
            Distribution::Fixed { value } => value,
            Distribution::Normal { mean, sd, max, .. } => {
                if sd == 0.0 {
                    mean
                } else {
                    max
                }
            }
            Distribution::Uniform { max, .. } => max,
        }
    }

    /// Checks: finite parameters, sd >= 0, min <= max, and (normal) min <= mean <= max.
    pub fn validate(&self, what: &str) -> Result<(), DesignError> {
        let bad = |m: &str| Err(DesignError::Spec(format!("{what}: {m}")));
        match *self {
            Distribution::Fixed { value } if !value.is_finite() => bad("the value is not finite"),
            Distribution::Normal { mean, sd, min, max } => {
                if ![mean, sd, min, max].iter().all(|v| v.is_finite()) {
                    bad("parameters must be finite")
                } else if sd < 0.0 {
                    bad("the standard deviation must not be negative")
                } else if min > max || mean < min || mean > max {
                    bad("expected min <= mean <= max")
                } else {
                    Ok(())
                }
            }
            Distribution::Uniform { min, max } => {
                if !(min.is_finite() && max.is_finite()) || min > max {
                    bad("expected finite min <= max")
                } else {
                    Ok(())
                }
            }
            _ => Ok(()),
        }
    }
}

/// Distributions of the Monte Carlo study: a common factor on every zone's crush strength, a
/// factor on the package weight (mass and inertia together) and the drop angle (deg). The
/// temperature is the ambient one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MonteCarloSpec {
    /// factor on every zone's crush strength
    pub crush: Distribution,
    /// factor on the package mass and inertia
    pub weight: Distribution,
    /// drop angle, deg, within [0, 90]
    pub theta_deg: Distribution,
}

impl Default for MonteCarloSpec {
    fn default() -> Self {
        MonteCarloSpec {
            crush: Distribution::Normal {
                mean: 1.0,
                sd: 0.05,
                min: 0.9,
                max: 1.1,
            },
            weight: Distribution::Uniform {
                min: 0.95,
                max: 1.05,
            },
            theta_deg: Distribution::Uniform {
                min: 0.0,
                max: 90.0,
            },
        }
    }
}

/// The design study of a package: tolerance cases of the envelope and the Monte Carlo
/// distributions. Defaults (no `[design]` table): crush factors 0.9, 1.0, 1.1 on every zone
/// together; weight factors 0.95 and 1.05; temperatures -29 C, 21 C (ambient) and 38 C (the
/// 10 CFR 71 range, paper section 1: -20 F to 100 F).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignSpec {
    /// factors on every zone's crush strength (low, nominal, high, ...)
    pub crush_factors: Vec<f64>,
    /// per-zone factor lists overriding `crush_factors` for the named zones
    pub zone_factors: Vec<ZoneFactors>,
    /// how zone factors combine
    pub coupling: ZoneCoupling,
    /// factors on the package mass and transverse inertia (lighter and heavier bounding weights)
    pub weight_factors: Vec<f64>,
    /// temperatures of the cases (K), applied through each material's temperature factor
    pub temperatures: Vec<f64>,
    /// ambient temperature (K): the Monte Carlo study's and the nominal case's
    pub ambient: f64,
    /// Monte Carlo distributions
    pub monte_carlo: MonteCarloSpec,
}

impl Default for DesignSpec {
    fn default() -> Self {
        DesignSpec {
            crush_factors: vec![0.9, 1.0, 1.1],
            zone_factors: Vec::new(),
            coupling: ZoneCoupling::Together,
            weight_factors: vec![0.95, 1.05],
            temperatures: vec![
                ZERO_CELSIUS - 29.0,
                ZERO_CELSIUS + 21.0,
                ZERO_CELSIUS + 38.0,
            ],
            ambient: ZERO_CELSIUS + 21.0,
            monte_carlo: MonteCarloSpec::default(),
        }
    }
}

impl DesignSpec {
    /// Checks that do not need the package: non-empty lists of positive finite factors,
    /// temperatures above absolute zero, equal list lengths when zones vary together, valid
    /// distributions (weight and crush factors positive, angle within [0, 90] deg).
    pub fn validate(&self) -> Result<(), DesignError> {
        let factors = |v: &[f64], what: &str| -> Result<(), DesignError> {
            if v.is_empty() {
                return Err(DesignError::Spec(format!("{what}: the list is empty")));
            }
            if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return Err(DesignError::Spec(format!(
                    "{what}: factor {x} must be a positive number (a crush strength or a weight cannot be zero or negative)"
                )));
            }
            Ok(())
        };
        factors(&self.crush_factors, "design.crush_factors")?;
        factors(&self.weight_factors, "design.weight_factors")?;
        for z in &self.zone_factors {
            factors(&z.factors, &format!("design.zone_factors.{}", z.zone))?;
            if self.coupling == ZoneCoupling::Together
                && z.factors.len() != self.crush_factors.len()
            {
                return Err(DesignError::Spec(format!(
                    "design.zone_factors.{}: {} factors, but crush_factors has {}; with zones = \"together\" every list must have the same length (or use zones = \"independent\")",
                    z.zone,
                    z.factors.len(),
                    self.crush_factors.len()
                )));
            }
        }
        if self.temperatures.is_empty() {
            return Err(DesignError::Spec(
                "design.temperatures: the list is empty".into(),
            ));
        }
        if let Some(t) = self
            .temperatures
            .iter()
            .chain(std::iter::once(&self.ambient))
            .find(|t| !(t.is_finite() && **t > 0.0))
        {
            return Err(DesignError::Spec(format!(
                "design.temperatures: {t} K is not above absolute zero"
            )));
        }
        let mc = &self.monte_carlo;
        mc.crush.validate("design.monte_carlo.crush")?;
        mc.weight.validate("design.monte_carlo.weight")?;
        mc.theta_deg.validate("design.monte_carlo.theta")?;
        if mc.crush.lower() <= 0.0 || mc.weight.lower() <= 0.0 {
            return Err(DesignError::Spec(
                "design.monte_carlo: crush and weight factors must stay positive (raise min above 0)"
                    .into(),
            ));
        }
        if mc.theta_deg.lower() < 0.0 || mc.theta_deg.upper() > 90.0 {
            return Err(DesignError::Spec(
                "design.monte_carlo.theta: the drop angle must stay within [0, 90] deg".into(),
            ));
        }
        Ok(())
    }
}
