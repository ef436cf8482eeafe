//! The design envelope (paper section 2, design objectives i and iii; section 6 step 6): drops at
//! every angle of a sweep for every tolerance case, on all cores, with the interpenetration areas
//! computed once per geometry and the F-d curves once per strength set.

use super::cases::{apply_case, nominal_case, tolerance_cases, ToleranceCase};
use super::problems::{group_problems, ProblemGroup};
use super::spec::DesignSpec;
use super::DesignError;
use crate::dynamics::{ImpactKind, ImpactSummary, Limiter, Response, ResponseKind, Warning};
use crate::package::{End, Package};
use crate::pipeline::{
    run_with_tables, single_impact_angle, DropError, DropOptions, PackageAreas, PackageTables,
};
use rayon::prelude::*;
use serde::Serialize;

/// Smallest sweep step accepted (deg).
pub const MIN_STEP_DEG: f64 = 0.01;

/// One angle of the sweep, with what makes it special (if anything).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepAngle {
    /// drop angle theta (deg): angle of the package axis with the target
    pub deg: f64,
    /// "side", "slapdown test", "single-impact boundary", "CG over corner", "end",
    /// "slapdown-critical", or empty for a plain grid angle
    pub label: String,
}

/// Checks the sweep step: finite, at least `MIN_STEP_DEG`, at most 90 deg and dividing 90 deg
/// into a whole number of steps (n = 90 / step within 1e-6 of an integer).
pub fn check_step(step_deg: f64) -> Result<usize, DesignError> {
    let bad = |reason: String| DesignError::Step {
        step: step_deg,
        reason,
    };
    if !step_deg.is_finite() || step_deg <= 0.0 {
        return Err(bad("the step must be a positive number of degrees".into()));
    }
    if step_deg < MIN_STEP_DEG {
        return Err(bad(format!(
            "expected a step in [{MIN_STEP_DEG}, 90] deg (a smaller step would sweep over 9000 angles per case)"
        )));
    }
    if step_deg > 90.0 {
        return Err(bad(format!(
            "expected a step in [{MIN_STEP_DEG}, 90] deg (the sweep covers 0..90 deg)"
        )));
    }
    let n = 90.0 / step_deg;
    if (n - n.round()).abs() > 1e-6 * n.max(1.0) {
        // the nearest steps on either side that divide 90 deg and have at most three decimals
        let max_n = (90.0 / MIN_STEP_DEG).round() as usize;
        let larger = (1..=n.floor() as usize).rev().find_map(short_step);
        let smaller = (n.ceil() as usize..=max_n).find_map(short_step);
        let hint: Vec<String> = [smaller, larger]
            .iter()
            .flatten()
            .map(|x| x.to_string())
            .collect();
        return Err(bad(format!(
            "90 deg is not a whole number of steps of {step_deg} deg ({n:.3}); use e.g. {} deg",
            hint.join(" or ")
        )));
    }
    Ok(n.round() as usize)
}

/// The step 90 / `n` deg when it has at most three decimals (it then divides 90 deg exactly as
/// written).
fn short_step(n: usize) -> Option<f64> {
    let step = 90.0 / n as f64;
    let r = (step * 1000.0).round() / 1000.0;
    ((r * n as f64 - 90.0).abs() < 1e-9).then_some(r)
}

/// The sweep angles: 0, step, ..., 90 deg, plus the exact special angles of the package: side
/// (0), the paper's slapdown test (15 deg, section 5 test D), the single-impact boundary (the
/// smallest angle with the CG over the contact, section 2), the CG-over-corner angle, the upper
/// end of the CG-over-contact range, and the end drop (90). Sorted, duplicates merged.
pub fn sweep_angles(p: &Package, step_deg: f64) -> Result<Vec<SweepAngle>, DesignError> {
    let n = check_step(step_deg)?;
    let c = p.cg_over_corner(End::Top);
    let mut v: Vec<SweepAngle> = (0..=n)
        .map(|i| SweepAngle {
            deg: 90.0 * i as f64 / n as f64,
            label: String::new(),
        })
        .collect();
    let specials = [
        (0.0, "side"),
        (15.0, "slapdown test"),
        (
            single_impact_angle(p).to_degrees(),
            "single-impact boundary",
        ),
        (c.theta.to_degrees(), "CG over corner"),
        (c.theta_max.to_degrees(), "CG over contact (upper edge)"),
        (90.0, "end"),
    ];
    for (deg, label) in specials {
        add_angle(&mut v, deg, label);
    }
    Ok(v)
}

/// Insert an angle (or label an existing one within 1e-6 deg), keeping the list sorted.
fn add_angle(v: &mut Vec<SweepAngle>, deg: f64, label: &str) {
    if !(0.0..=90.0).contains(&deg) {
        return;
    }
    if let Some(a) = v.iter_mut().find(|a| (a.deg - deg).abs() < 1e-6) {
        if !a.label.split(", ").any(|l| l == label) {
            if !a.label.is_empty() {
                a.label.push_str(", ");
            }
            a.label.push_str(label);
        }
        return;
    }
    let at = v.partition_point(|a| a.deg < deg);
    v.insert(
        at,
        SweepAngle {
            deg,
            label: label.to_string(),
        },
    );
}

/// F-d tables of one strength set: the grid (own angles lo..90 deg at the table step) and exact
/// single-curve tables at single-impact sweep angles off the grid.
#[derive(Debug, Clone)]
pub struct CaseTables {
    /// curves on the grid
    pub grid: PackageTables,
    /// (theta rad, curves at exactly theta)
    pub exact: Vec<(f64, PackageTables)>,
}

impl CaseTables {
    /// The tables for a drop at `theta` (rad): the exact one when there is one within 1e-9 rad
    /// (angles computed from the geometry, such as the CG-over-corner angle, differ from their
    /// decimal values by rounding), else the grid.
    pub fn for_angle(&self, theta: f64) -> &PackageTables {
        self.exact
            .iter()
            .find(|(t, _)| (t - theta).abs() < 1e-9)
            .map_or(&self.grid, |(_, t)| t)
    }
}

/// Interpenetration areas cached once per geometry (the costly, strength-independent part).
#[derive(Debug, Clone)]
struct AreaCache {
    grid: PackageAreas,
    exact: Vec<(f64, PackageAreas)>,
}

impl AreaCache {
    fn tables(&self, p: &Package) -> Result<CaseTables, DesignError> {
        Ok(CaseTables {
            grid: self.grid.tables(p)?,
            exact: self
                .exact
                .iter()
                .map(|(t, a)| Ok((*t, a.tables(p)?)))
                .collect::<Result<Vec<_>, DesignError>>()?,
        })
    }
}

/// Result of one impact of one drop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ImpactResult {
    /// "top", "bottom" or "both"
    pub limiter: String,
    /// peak rigid-body deceleration at the CG (g)
    pub peak_g: f64,
    /// maximum total crush d = d_ext + d_int (m)
    pub crush: f64,
    /// external interface crush at the maximum (m)
    pub crush_ext: f64,
    /// internal interface crush at the maximum (m)
    pub crush_int: f64,
    /// available crush at the limiter's own angle at contact (m)
    pub available: f64,
    /// crush margin = available - crush (m); negative or zero means the overpack meets the target
    pub margin: f64,
    /// impact duration (s)
    pub duration: f64,
    /// crush at which the limiter bottomed out (m), if it did (design objective iii fails)
    pub bottoming: Option<f64>,
}

/// One drop of the envelope: one tolerance case at one angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignPoint {
    /// index into [`Study::cases`]
    pub case: usize,
    /// drop angle (deg)
    pub theta_deg: f64,
    /// what is special about the angle (empty for a plain grid angle)
    pub angle_label: String,
    /// "single impact", "side drop" or "slapdown"
    pub kind: String,
    /// the primary impact (the only one of a single impact)
    pub primary: Option<ImpactResult>,
    /// the secondary impact of a slapdown
    pub secondary: Option<ImpactResult>,
    /// later impacts (rebounds, reloads; in a side drop the second limiter's primary)
    pub later: Vec<ImpactResult>,
    /// max over the impacts of the CG peak g
    pub peak_g: f64,
    /// max over the impacts of crush / available crush
    pub crush_ratio: f64,
    /// min over the impacts of available - crush (m)
    pub min_margin: f64,
    /// a limiter bottomed out
    pub bottoming: bool,
    /// that bottoming came after the limiter forgot a crushed face (the model keeps one per
    /// limiter, [`crate::dynamics::Warning::BottomingAfterForgottenFace`]): it is the model's and
    /// not confirmed; still counted as bottoming (a fail), and said so
    pub bottoming_unconfirmed: bool,
    /// the drop could not be computed, or did not finish (counted as not passing, never
    /// skipped)
    pub error: Option<String>,
    /// the run finished (false: did not finish, neither pass nor fail of the criteria)
    pub finished: bool,
    /// peak g within the limit, no bottoming, no error
    pub pass: bool,
}

impl ImpactResult {
    /// The design view of one impact: crush against the available crush at the limiter's own
    /// angle of its maximum crush, the smallest margin at the instantaneous angle during the
    /// impact, bottoming from the dynamics.
    pub fn from_summary(s: &ImpactSummary) -> ImpactResult {
        ImpactResult {
            limiter: format!("{:?}", s.limiter).to_lowercase(),
            peak_g: s.peak_g,
            crush: s.max_crush,
            crush_ext: s.max_crush_ext,
            crush_int: s.max_crush_int,
            available: s.available_at_max,
            margin: s.crush_margin,
            duration: s.duration,
            bottoming: s.bottoming.map(|b| b.crush),
        }
    }
}

impl DesignPoint {
    /// A point from a drop's response: for each impact the available crush at the limiter's own
    /// angle of its maximum crush and the smallest crush margin at the instantaneous angle,
    /// bottoming from the dynamics; peak g (contact force over weight at the CG) against the
    /// acceptance limit (paper section 2, objectives i and iii). A run that did not finish
    /// neither passes nor fails the criteria: it is recorded as did-not-finish (and so is not a
    /// pass).
    pub fn from_response(
        case: usize,
        angle: &SweepAngle,
        r: &Response,
        limit_g: f64,
    ) -> DesignPoint {
        let primary = r.primary().map(ImpactResult::from_summary);
        let secondary = r.secondary().map(ImpactResult::from_summary);
        let later: Vec<ImpactResult> = r
            .impacts
            .iter()
            .skip(1)
            .filter(|i| i.kind != ImpactKind::Secondary)
            .map(ImpactResult::from_summary)
            .collect();
        let all: Vec<&ImpactResult> = primary
            .iter()
            .chain(secondary.iter())
            .chain(later.iter())
            .collect();
        let peak_g = all
            .iter()
            .map(|i| i.peak_g)
            .fold(f64::NEG_INFINITY, f64::max);
        let crush_ratio = all
            .iter()
            .map(|i| i.crush / i.available)
            .fold(f64::NEG_INFINITY, f64::max);
        let min_margin = all.iter().map(|i| i.margin).fold(f64::INFINITY, f64::min);
        let bottoming = all.iter().any(|i| i.bottoming.is_some());
        let kind = match r.kind {
            ResponseKind::SingleImpact
                if r.impacts.first().map(|i| i.limiter) == Some(Limiter::Both) =>
            {
                "side drop"
            }
            ResponseKind::SingleImpact => "single impact",
            ResponseKind::PaperSlapdown => "slapdown",
            ResponseKind::Planar if secondary.is_some() => "slapdown",
            ResponseKind::Planar if r.impacts.len() > 1 && angle.deg == 0.0 => "side drop",
            ResponseKind::Planar => "single impact",
        };
        let finished = r.outcome.finished();
        DesignPoint {
            case,
            theta_deg: angle.deg,
            angle_label: angle.label.clone(),
            kind: kind.into(),
            pass: finished && peak_g <= limit_g && !bottoming && !all.is_empty(),
            primary,
            secondary,
            later,
            peak_g,
            crush_ratio,
            min_margin,
            bottoming,
            bottoming_unconfirmed: bottoming
                && r.warnings
                    .iter()
                    .any(|w| matches!(w, Warning::BottomingAfterForgottenFace { .. })),
            error: if finished {
                None
            } else {
                Some(format!("did not finish: {:?}", r.outcome))
            },
            finished,
        }
    }

    /// A point whose drop failed: recorded with its error, and failing.
    pub fn failed(case: usize, angle: &SweepAngle, error: String) -> DesignPoint {
        DesignPoint {
            case,
            theta_deg: angle.deg,
            angle_label: angle.label.clone(),
            kind: "error".into(),
            primary: None,
            secondary: None,
            later: Vec::new(),
            peak_g: f64::NAN,
            crush_ratio: f64::NAN,
            min_margin: f64::NAN,
            bottoming: false,
            bottoming_unconfirmed: false,
            error: Some(error),
            finished: false,
            pass: false,
        }
    }
}

/// A design criterion for which a governing case is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// highest CG peak deceleration over all impacts (objective i)
    PeakG,
    /// highest primary-impact peak deceleration
    PeakGPrimary,
    /// highest secondary-impact peak deceleration (slapdown)
    PeakGSecondary,
    /// deepest crush relative to the available crush (objective iii)
    CrushRatio,
    /// least crush margin, available - crush (objective iii)
    CrushMargin,
}

impl Criterion {
    /// All criteria, in report order.
    pub const ALL: [Criterion; 5] = [
        Criterion::PeakG,
        Criterion::PeakGPrimary,
        Criterion::PeakGSecondary,
        Criterion::CrushRatio,
        Criterion::CrushMargin,
    ];

    /// Human name.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::PeakG => "highest peak g (CG)",
            Criterion::PeakGPrimary => "highest primary peak g",
            Criterion::PeakGSecondary => "highest secondary peak g",
            Criterion::CrushRatio => "deepest crush / available",
            Criterion::CrushMargin => "least crush margin",
        }
    }

    /// The value of a point for this criterion, signed so that larger governs (the margin is
    /// negated); None when the point has no such value.
    pub fn score(self, p: &DesignPoint) -> Option<f64> {
        let v = match self {
            Criterion::PeakG => Some(p.peak_g),
            Criterion::PeakGPrimary => p.primary.as_ref().map(|i| i.peak_g),
            Criterion::PeakGSecondary => p.secondary.as_ref().map(|i| i.peak_g),
            Criterion::CrushRatio => Some(p.crush_ratio),
            Criterion::CrushMargin => Some(-p.min_margin),
        };
        v.filter(|x| x.is_finite())
    }
}

/// The governing point of a criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Governing {
    /// the criterion
    pub criterion: Criterion,
    /// index into [`Envelope::points`]
    pub point: usize,
    /// the governing value (g, ratio, or margin in m)
    pub value: f64,
}

/// Index of the point with the largest score (the first one on ties).
pub fn governing_point(points: &[DesignPoint], c: Criterion) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (i, p) in points.iter().enumerate() {
        if let Some(s) = c.score(p) {
            if best.is_none_or(|(_, b)| s > b) {
                best = Some((i, s));
            }
        }
    }
    best
}

/// Pass/fail of the whole envelope against the deck's acceptance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// every point passes
    pub pass: bool,
    /// what fails, one line per cause (the lines of [`Verdict::problems`])
    pub failures: Vec<String>,
    /// the problems grouped by cause, each once with its points, angles and cases
    pub problems: Vec<ProblemGroup>,
}

/// The design envelope: every point, the governing case per criterion and the verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Envelope {
    /// peak deceleration limit (g)
    pub limit_g: f64,
    /// the slapdown-critical angle (deg): where the secondary impact's peak g is highest, refined
    /// by golden-section search around the grid maximum; None without slapdowns
    pub slapdown_critical_deg: Option<f64>,
    /// every drop, case-major
    pub points: Vec<DesignPoint>,
    /// governing point per criterion
    pub governing: Vec<Governing>,
    /// pass/fail
    pub verdict: Verdict,
}

/// A design study of one package: its tolerance cases, sweep angles and cached curves.
#[derive(Debug, Clone)]
pub struct Study {
    /// the nominal package
    pub package: Package,
    /// the study's declaration
    pub spec: DesignSpec,
    /// drop options (model, friction, tolerance, F-d table step, resolution)
    pub options: DropOptions,
    /// sweep step (deg)
    pub theta_step_deg: f64,
    /// tolerance cases
    pub cases: Vec<ToleranceCase>,
    /// sweep angles
    pub angles: Vec<SweepAngle>,
    /// shared between a study and its re-specified or re-strengthened copies
    areas: std::sync::Arc<AreaCache>,
    sets: Vec<CaseTables>,
    nominal: CaseTables,
}

/// The F-d tables of every strength set (one package per set: weight does not change the
/// curves), built in parallel from the cached areas; sets whose zones have the same strengths
/// (a temperature factor of 1 makes the temperatures coincide) are built once and shared.
fn strength_sets(
    p: &Package,
    areas: &AreaCache,
    cases: &[ToleranceCase],
) -> Result<Vec<CaseTables>, DesignError> {
    let mut set_cases: Vec<&ToleranceCase> = Vec::new();
    for c in cases {
        if c.strength_set == set_cases.len() {
            set_cases.push(c);
        }
    }
    // each set's strengths, zone by zone in every limiter, and the first set with the same
    let strengths = set_cases
        .iter()
        .map(|c| {
            let q = apply_case(p, c)?;
            let key: Vec<u64> = q
                .limiters
                .iter()
                .flat_map(|l| {
                    l.geometry
                        .zones
                        .zones
                        .iter()
                        .map(|z| z.crush_strength.to_bits())
                })
                .collect();
            Ok((q, key))
        })
        .collect::<Result<Vec<_>, DesignError>>()?;
    let first: Vec<usize> = strengths
        .iter()
        .map(|(_, k)| strengths.iter().position(|(_, j)| j == k).unwrap_or(0))
        .collect();
    let built: Vec<Option<CaseTables>> = strengths
        .par_iter()
        .enumerate()
        .map(|(i, (q, _))| {
            if first[i] == i {
                areas.tables(q).map(Some)
            } else {
                Ok(None)
            }
        })
        .collect::<Result<Vec<_>, DesignError>>()?;
    // first[i] <= i is always a set that was built
    (0..built.len())
        .map(|i| {
            built[first[i]].clone().ok_or_else(|| {
                DesignError::Spec(format!("internal: strength set {i} was not built"))
            })
        })
        .collect()
}

/// Everything that can be checked before any computation: the spec, the step, the cases.
pub fn check_study(
    p: &Package,
    spec: &DesignSpec,
    theta_step_deg: f64,
) -> Result<(Vec<ToleranceCase>, Vec<SweepAngle>), DesignError> {
    let angles = sweep_angles(p, theta_step_deg)?;
    let cases = tolerance_cases(p, spec)?;
    Ok((cases, angles))
}

impl Study {
    /// Check everything, then compute the interpenetration areas once (own angles from
    /// -(single-impact angle + 5 deg) to 90 deg at the F-d table step, plus exact single-curve
    /// areas at single-impact sweep angles off that grid) and the F-d curves of every strength
    /// set (curves only: the areas are reused).
    pub fn new(
        p: &Package,
        spec: &DesignSpec,
        theta_step_deg: f64,
        options: DropOptions,
    ) -> Result<Study, DesignError> {
        let (cases, angles) = check_study(p, spec, theta_step_deg)?;
        let step = options.table_step;
        if !(step.is_finite() && step > 0.0) {
            return Err(DesignError::Spec(format!(
                "F-d table step {step} rad must be positive"
            )));
        }
        let single = single_impact_angle(p);
        // the grid: whole multiples of the step from below -(single + 5 deg) up to 90 deg (the
        // planar model: from -90 deg, it can turn the package any way)
        let half = std::f64::consts::FRAC_PI_2;
        let planar = matches!(options.model, crate::dynamics::Model::Planar { .. });
        let lo_needed = if planar {
            -half
        } else {
            -(single + 5f64.to_radians()).min(half)
        };
        let k_lo = (lo_needed / step).floor();
        let lo = (k_lo * step).max(-half);
        let hi = half;
        let grid = PackageAreas::build(p, lo, hi, step, options.settings)?;
        let on_grid = |th: f64| grid.top.thetas.iter().any(|g| (g - th).abs() < 1e-9);
        let exact_angles: Vec<f64> = angles
            .iter()
            .map(|a| a.deg.to_radians())
            // exact single curves serve the paper model's single impacts only: the planar model
            // needs the whole grid at every angle
            .filter(|&th| !planar && th >= single && !on_grid(th))
            .collect();
        let exact = exact_angles
            .par_iter()
            .map(|&th| Ok((th, PackageAreas::build(p, th, th, step, options.settings)?)))
            .collect::<Result<Vec<_>, DesignError>>()?;
        let areas = std::sync::Arc::new(AreaCache { grid, exact });
        let sets = strength_sets(p, &areas, &cases)?;
        let nominal = areas.tables(&apply_case(p, &nominal_case(p, spec))?)?;
        Ok(Study {
            package: p.clone(),
            spec: spec.clone(),
            options,
            theta_step_deg,
            cases,
            angles,
            areas,
            sets,
            nominal,
        })
    }

    /// The same package and sweep with another declaration: the cached interpenetration areas
    /// are reused, only the F-d curves of the new strength sets are built.
    pub fn respec(&self, spec: &DesignSpec) -> Result<Study, DesignError> {
        let cases = tolerance_cases(&self.package, spec)?;
        let sets = strength_sets(&self.package, &self.areas, &cases)?;
        let nominal = self.areas.tables(&apply_case(
            &self.package,
            &nominal_case(&self.package, spec),
        )?)?;
        Ok(Study {
            spec: spec.clone(),
            cases,
            sets,
            nominal,
            ..self.clone()
        })
    }

    /// The same geometry, sweep and tolerance cases with other nominal zone crush strengths:
    /// `package` must differ from the study's only in its zones' crush strengths (the sizing's
    /// use); the cached interpenetration areas are reused and only the F-d curves are rebuilt,
    /// F = sum p_c,zone A_zone (paper section 4), so no area is computed again.
    pub fn restrength(&self, package: &Package) -> Result<Study, DesignError> {
        let sets = strength_sets(package, &self.areas, &self.cases)?;
        let nominal = self
            .areas
            .tables(&apply_case(package, &nominal_case(package, &self.spec))?)?;
        // field by field: `..self.clone()` would copy the old curves only to drop them
        Ok(Study {
            package: package.clone(),
            spec: self.spec.clone(),
            options: self.options,
            theta_step_deg: self.theta_step_deg,
            cases: self.cases.clone(),
            angles: self.angles.clone(),
            areas: self.areas.clone(),
            sets,
            nominal,
        })
    }

    /// The same study on some of its sweep angles only (deg, each within 1e-6 deg of one of
    /// [`Study::angles`]), e.g. to size a design at one angle; an error names an angle that is
    /// not one of the sweep's.
    pub fn only_angles(&self, degs: &[f64]) -> Result<Study, DesignError> {
        let mut angles = Vec::new();
        for &d in degs {
            let a = self
                .angles
                .iter()
                .find(|a| (a.deg - d).abs() < 1e-6)
                .ok_or_else(|| {
                    DesignError::Spec(format!(
                        "{d} deg: not a sweep angle of the study (0 to 90 deg by {} deg, and the special angles)",
                        self.theta_step_deg
                    ))
                })?;
            if !angles.contains(a) {
                angles.push(a.clone());
            }
        }
        angles.sort_by(|a, b| a.deg.total_cmp(&b.deg));
        Ok(Study {
            angles,
            ..self.clone()
        })
    }

    /// The design points of the given (case index, angle) pairs, on all cores, in the order
    /// given; a drop that fails is a failing point ([`DesignPoint::failed`]), as in
    /// [`Study::envelope`].
    pub fn points(&self, jobs: &[(usize, SweepAngle)]) -> Vec<DesignPoint> {
        jobs.par_iter().map(|(c, a)| self.point(*c, a)).collect()
    }

    /// The F-d tables of a case (cached for the study's cases and the nominal case; built from
    /// the cached areas otherwise).
    pub fn tables(
        &self,
        case: &ToleranceCase,
    ) -> Result<std::borrow::Cow<'_, CaseTables>, DesignError> {
        let same = |c: &ToleranceCase| {
            c.zone_factors == case.zone_factors && c.temperature == case.temperature
        };
        if let (Some(t), Some(first)) = (
            self.sets.get(case.strength_set),
            self.cases
                .iter()
                .find(|c| c.strength_set == case.strength_set),
        ) {
            if same(first) {
                return Ok(std::borrow::Cow::Borrowed(t));
            }
        }
        if same(&nominal_case(&self.package, &self.spec)) {
            return Ok(std::borrow::Cow::Borrowed(&self.nominal));
        }
        Ok(std::borrow::Cow::Owned(
            self.areas.tables(&apply_case(&self.package, case)?)?,
        ))
    }

    /// The nominal case's tables (all factors 1, ambient).
    pub fn nominal_tables(&self) -> &CaseTables {
        &self.nominal
    }

    /// One drop of a case at `theta_deg` (deg, in [0, 90]) with the cached curves: the package
    /// of the case ([`apply_case`]) through [`run_with_tables`].
    pub fn run(
        &self,
        case: &ToleranceCase,
        theta_deg: f64,
    ) -> Result<(Response, PackageTables), DesignError> {
        let theta = crate::crush::drop_angle(theta_deg).map_err(DropError::from)?;
        let p = apply_case(&self.package, case)?;
        let t = self.tables(case)?;
        let tables = t.for_angle(theta).clone();
        let r = run_with_tables(&p, theta, &tables, &self.options)?;
        Ok((r, tables))
    }

    fn point(&self, ci: usize, angle: &SweepAngle) -> DesignPoint {
        let case = &self.cases[ci];
        let limit = self.package.acceptance.peak_g;
        let theta = angle.deg.to_radians();
        let result = apply_case(&self.package, case)
            .map_err(|e| e.to_string())
            .and_then(|p| {
                let t = self.sets[case.strength_set].for_angle(theta);
                run_with_tables(&p, theta, t, &self.options)
                    .map(|r| DesignPoint::from_response(ci, angle, &r, limit))
                    .map_err(|e| e.to_string())
            });
        result.unwrap_or_else(|msg| DesignPoint::failed(ci, angle, msg))
    }

    /// Number of drops [`Study::envelope`] runs (for a progress bar): cases x angles, plus the
    /// slapdown-critical refinement (at most `GOLDEN_STEPS` drops and one per case).
    pub fn planned_drops(&self) -> usize {
        self.cases.len() * (self.angles.len() + 1) + GOLDEN_STEPS
    }

    /// Run the envelope on all cores: every case at every sweep angle, then the slapdown-critical
    /// angle (maximum secondary peak g, refined by golden-section search within one step of the
    /// grid maximum, on the case that has it) for every case; the governing point per criterion;
    /// the verdict. `progress(n)` is called as drops complete (n drops at a time).
    pub fn envelope(&self, progress: &(dyn Fn(usize) + Sync)) -> Envelope {
        let jobs: Vec<(usize, usize)> = (0..self.cases.len())
            .flat_map(|c| (0..self.angles.len()).map(move |a| (c, a)))
            .collect();
        let mut points: Vec<DesignPoint> = jobs
            .par_iter()
            .map(|&(c, a)| {
                let p = self.point(c, &self.angles[a]);
                progress(1);
                p
            })
            .collect();
        let critical = self.refine_slapdown(&points, progress);
        if let Some(deg) = critical {
            let angle = SweepAngle {
                deg,
                label: "slapdown-critical".into(),
            };
            let extra: Vec<DesignPoint> = (0..self.cases.len())
                .into_par_iter()
                .map(|c| {
                    let p = self.point(c, &angle);
                    progress(1);
                    p
                })
                .collect();
            points.extend(extra);
        }
        let limit_g = self.package.acceptance.peak_g;
        let governing = Criterion::ALL
            .iter()
            .filter_map(|&c| {
                governing_point(&points, c).map(|(i, s)| Governing {
                    criterion: c,
                    point: i,
                    value: if c == Criterion::CrushMargin { -s } else { s },
                })
            })
            .collect();
        let verdict = verdict(&points, &self.cases, limit_g, self.theta_step_deg);
        Envelope {
            limit_g,
            slapdown_critical_deg: critical,
            points,
            governing,
            verdict,
        }
    }

    /// Golden-section search of the secondary peak g over [theta_g - step, theta_g + step]
    /// (clipped to the slapdown range) around the grid point theta_g with the highest secondary
    /// peak g, on that point's case.
    fn refine_slapdown(
        &self,
        points: &[DesignPoint],
        progress: &(dyn Fn(usize) + Sync),
    ) -> Option<f64> {
        let (i, _) = governing_point(points, Criterion::PeakGSecondary)?;
        let best = &points[i];
        let single = single_impact_angle(&self.package).to_degrees();
        let lo = (best.theta_deg - self.theta_step_deg).max(1e-3);
        let hi = (best.theta_deg + self.theta_step_deg).min(single - 1e-3);
        if hi <= lo {
            return Some(best.theta_deg);
        }
        let case = &self.cases[best.case];
        let f = |deg: f64| -> f64 {
            progress(1);
            self.run(case, deg)
                .ok()
                .and_then(|(r, _)| r.secondary().map(|s| s.peak_g))
                .unwrap_or(f64::NEG_INFINITY)
        };
        let (x, fx) = golden_max(f, lo, hi, GOLDEN_STEPS);
        Some(
            if fx
                > best
                    .secondary
                    .as_ref()
                    .map_or(f64::NEG_INFINITY, |s| s.peak_g)
            {
                x
            } else {
                best.theta_deg
            },
        )
    }
}

/// Evaluations of the golden-section refinement of the slapdown-critical angle.
pub const GOLDEN_STEPS: usize = 14;

/// Golden-section search for a maximum of f on [a, b] with `n` evaluations: the bracket shrinks
/// by 1/phi = 0.618 per evaluation (phi = (1 + sqrt 5) / 2). Returns the best point evaluated.
pub fn golden_max(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> (f64, f64) {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (a, b);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    let mut best = if fc >= fd { (c, fc) } else { (d, fd) };
    for _ in 2..n {
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
            if fc > best.1 {
                best = (c, fc);
            }
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
            if fd > best.1 {
                best = (d, fd);
            }
        }
    }
    best
}

/// The verdict: fail on any point over the g limit, any bottoming and any drop that could not
/// be computed or did not finish; the problems grouped by cause ([`group_problems`]), each once
/// with its angle ranges (`step_deg` is the sweep step that joins angles into ranges) and case
/// count.
pub fn verdict(
    points: &[DesignPoint],
    cases: &[ToleranceCase],
    limit_g: f64,
    step_deg: f64,
) -> Verdict {
    let problems = group_problems(points, cases, limit_g, step_deg);
    let mut failures = Vec::new();
    for g in &problems {
        let mut line = g.line(points.len(), cases.len());
        if let Some((v, i)) = g.worst {
            let w = &points[i];
            match g.cause {
                super::problems::Cause::OverLimit => line.push_str(&format!(
                    "; limit {limit_g:.1} g, worst {v:.2} g at theta = {} deg ({})",
                    super::problems::short_number(w.theta_deg),
                    cases[w.case].label
                )),
                _ => {
                    let _ = v;
                    line.push_str(&format!(
                        "; deepest at theta = {} deg ({})",
                        super::problems::short_number(w.theta_deg),
                        cases[w.case].label
                    ))
                }
            }
        }
        failures.push(line);
    }
    Verdict {
        pass: failures.is_empty(),
        failures,
        problems,
    }
}
