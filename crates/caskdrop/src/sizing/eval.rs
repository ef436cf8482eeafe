//! The envelope at new zone crush strengths, cheaply: the study's interpenetration areas are
//! reused ([`Study::restrength`]: only the F-d curves F = sum p_c A are rebuilt), tolerance cases
//! that are the same package are run once, and the drops of a working set of angles run on all
//! cores.

use crate::design::zone_names;
use crate::design::{DesignError, DesignPoint, Study, SweepAngle};
use crate::package::Package;
use serde::Serialize;

/// The package with zone crush strengths set by name (Pa) in every limiter that has the zone.
pub fn with_strengths(p: &Package, strengths: &[(String, f64)]) -> Package {
    let mut q = p.clone();
    for lim in q.limiters.iter_mut() {
        for z in lim.geometry.zones.zones.iter_mut() {
            if let Some((_, s)) = strengths.iter().find(|(n, _)| *n == z.name) {
                z.crush_strength = *s;
            }
        }
    }
    q
}

/// The crush strength of each zone of the package (top limiter order; Pa).
pub fn zone_strengths(p: &Package) -> Vec<(String, f64)> {
    zone_names(p)
        .into_iter()
        .zip(p.limiters[0].geometry.zones.zones.iter())
        .map(|(n, z)| (n, z.crush_strength))
        .collect()
}

/// The tolerance cases that are distinct packages: two cases with the same effective factor on
/// every zone (zone factor x the material's temperature factor) and the same weight factor give
/// the same drops, so one stands for both. Returns the index of one case of each.
pub fn distinct_cases(s: &Study) -> Vec<usize> {
    let key = |ci: usize| -> Vec<u64> {
        let c = &s.cases[ci];
        let zones = &s.package.limiters[0].geometry.zones.zones;
        let mut k: Vec<u64> = zones
            .iter()
            .enumerate()
            .map(|(i, z)| {
                let ft = s
                    .package
                    .materials
                    .get(z.material)
                    .map_or(1.0, |m| m.temperature_factor_at(c.temperature));
                (c.zone_factors.get(i).copied().unwrap_or(1.0) * ft).to_bits()
            })
            .collect();
        k.push(c.weight_factor.to_bits());
        k
    };
    let mut seen: Vec<Vec<u64>> = Vec::new();
    let mut out = Vec::new();
    for ci in 0..s.cases.len() {
        let k = key(ci);
        if !seen.contains(&k) {
            seen.push(k);
            out.push(ci);
        }
    }
    out
}

/// The crush a bottoming single impact would have needed beyond the available crush d_a, by a
/// quasi-static energy balance at the drop angle theta (the package does not turn in a single
/// impact, paper section 6): the work of the static F-d curve up to d_a falls short of the
/// potential energy lost, M g (h + d_a), by
///
/// ```text
///   dE = M g (h + d_a) - integral_0^d_a F(theta, d) dd        (trapezoidal rule, 400 steps)
/// ```
///
/// and the curve's mean force over the crush, W / d_a (the plateau, for a flat curve), less the
/// weight, absorbs it over dd = dE / (W / d_a - M g). None for a drop that does not bottom out,
/// for a slapdown or side drop (the primary impact's share of the energy is not known in closed
/// form), or when the estimate is not positive (the static balance finds the energy absorbed
/// within d_a: the dynamics, not the static curve, makes it bottom out).
pub fn bottoming_deficit(s: &Study, p: &DesignPoint) -> Option<f64> {
    use crate::dynamics::LimiterModel;
    if !p.bottoming || p.kind != "single impact" {
        return None;
    }
    let theta = p.theta_deg.to_radians();
    let case = s.cases.get(p.case)?;
    let pkg = crate::design::apply_case(&s.package, case).ok()?;
    let t = s.tables(case).ok()?;
    let table = &t.for_angle(theta).top;
    let da = table.available_crush(theta);
    let n = 400;
    let f = |d: f64| table.static_force(theta, d);
    let work: f64 = (0..n)
        .map(|i| {
            let (a, b) = (da * i as f64 / n as f64, da * (i + 1) as f64 / n as f64);
            0.5 * (f(a) + f(b)) * (b - a)
        })
        .sum();
    let w = pkg.mass * crate::units::G0;
    let de = w * (pkg.drop_height + da) - work;
    let plateau = work / da - w;
    (de > 0.0 && plateau > 0.0).then(|| de / plateau)
}

/// What the criteria see of a set of drops.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Criteria {
    /// highest CG peak g over the drops (contact force / weight)
    pub peak_g: f64,
    /// index of the drop with it
    pub peak_g_at: Option<usize>,
    /// highest crush / available crush over the impacts (at least 1 where a limiter bottoms out)
    pub crush_ratio: f64,
    /// index of the drop with it
    pub crush_at: Option<usize>,
    /// drops that bottom out
    pub bottoming: usize,
    /// drops that did not finish or failed
    pub unfinished: usize,
    /// drops
    pub drops: usize,
}

impl Criteria {
    /// From design points: the maxima of peak g and crush ratio over the finished drops.
    pub fn of(points: &[DesignPoint]) -> Criteria {
        Self::of_with(points, &|_| None)
    }

    /// As [`Criteria::of`], a bottoming drop's crush ratio taken as 1 + deficit / available when
    /// `deficit` gives the crush it lacked (`bottoming_deficit`): the optimiser then sees how
    /// far from passing it is, not a flat 1.
    pub fn of_with(
        points: &[DesignPoint],
        deficit: &dyn Fn(&DesignPoint) -> Option<f64>,
    ) -> Criteria {
        let mut c = Criteria {
            peak_g: f64::NEG_INFINITY,
            peak_g_at: None,
            crush_ratio: f64::NEG_INFINITY,
            crush_at: None,
            bottoming: 0,
            unfinished: 0,
            drops: points.len(),
        };
        for (i, p) in points.iter().enumerate() {
            if !p.finished {
                c.unfinished += 1;
                continue;
            }
            if p.peak_g.is_finite() && p.peak_g > c.peak_g {
                c.peak_g = p.peak_g;
                c.peak_g_at = Some(i);
            }
            let r = if p.bottoming {
                let extra = deficit(p)
                    .zip(super::deepest_available(p))
                    .map_or(0.0, |(d, a)| d / a);
                p.crush_ratio.max(1.0) + extra
            } else {
                p.crush_ratio
            };
            if r.is_finite() && r > c.crush_ratio {
                c.crush_ratio = r;
                c.crush_at = Some(i);
            }
            if p.bottoming {
                c.bottoming += 1;
            }
        }
        c
    }

    /// The g slack as a fraction of the limit: ((1 - m_g) limit - peak g) / limit (>= 0 passes).
    pub fn g_slack(&self, limit_g: f64, margin_g: f64) -> f64 {
        ((1.0 - margin_g) * limit_g - self.peak_g) / limit_g
    }

    /// The crush slack: (1 - m_c) - crush / available (>= 0 passes; a bottoming drop fails
    /// whatever the margin, by at least 1e-3).
    pub fn crush_slack(&self, margin_crush: f64) -> f64 {
        let s = (1.0 - margin_crush) - self.crush_ratio;
        if self.bottoming > 0 {
            s.min(-1e-3)
        } else {
            s
        }
    }
}

/// A study and a working set of (case, angle) drops evaluated at any strengths.
pub struct Evaluator<'a> {
    /// the study (areas computed once)
    pub study: &'a Study,
    /// distinct tolerance cases
    pub cases: Vec<usize>,
    /// working angles
    pub angles: Vec<SweepAngle>,
}

impl<'a> Evaluator<'a> {
    /// The working set: every sweep angle that is a multiple of `screen_step_deg` or special
    /// (labelled), for each distinct case.
    pub fn new(study: &'a Study, screen_step_deg: f64) -> Evaluator<'a> {
        let angles = study
            .angles
            .iter()
            .filter(|a| {
                let k = a.deg / screen_step_deg;
                !a.label.is_empty() || (k - k.round()).abs() < 1e-9
            })
            .cloned()
            .collect();
        Evaluator {
            study,
            cases: distinct_cases(study),
            angles,
        }
    }

    /// Add an angle to the working set (its label "governing" when new).
    pub fn add_angle(&mut self, deg: f64) -> bool {
        if self.angles.iter().any(|a| (a.deg - deg).abs() < 1e-9) {
            return false;
        }
        let at = self.angles.partition_point(|a| a.deg < deg);
        self.angles.insert(
            at,
            SweepAngle {
                deg,
                label: "governing".into(),
            },
        );
        true
    }

    /// The (case, angle) jobs of the working set.
    pub fn jobs(&self) -> Vec<(usize, SweepAngle)> {
        self.cases
            .iter()
            .flat_map(|&c| self.angles.iter().map(move |a| (c, a.clone())))
            .collect()
    }

    /// The working set's criteria at these nominal zone strengths (bottoming drops with their
    /// crush deficit, `bottoming_deficit`).
    pub fn criteria(&self, strengths: &[(String, f64)]) -> Result<Criteria, DesignError> {
        let s = self
            .study
            .restrength(&with_strengths(&self.study.package, strengths))?;
        let pts = s.points(&self.jobs());
        Ok(Criteria::of_with(&pts, &|p| bottoming_deficit(&s, p)))
    }
}
