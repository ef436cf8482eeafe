//! Sizing (the inverse of the design study; paper section 2, steps 1-6 iterated by hand there):
//! the zone crush strengths, within bounds and ties, for which every criterion of the deck's
//! acceptance passes over the whole design study (every sweep angle and special angle, every
//! tolerance case), with the margins asked for, optimising the chosen [`Objective`].
//!
//! The criteria as constraints (each >= 0 passes), x = the varied strengths:
//!
//! ```text
//!   c_g(x) = ((1 - m_g) g_limit - max peak g) / g_limit        (objective i, with margin m_g)
//!   c_c(x) = (1 - m_c) - max crush / available crush           (objective iii, with margin m_c)
//!   c_f(x) = - (drops that did not finish)
//! ```
//!
//! max over every drop and impact of the study. The optimiser is COBYLA (Powell 1994, the
//! `cobyla` crate): derivative free, with the constraints kept apart rather than lumped into a
//! penalty, on the logarithms of the strengths (so a step is a ratio). The max-margin objective
//! is put in epigraph form: maximise t subject to c_g >= t and c_c >= t.
//!
//! Cost: the interpenetration areas do not depend on the strengths, so they are computed once
//! (in [`Study::new`]); each evaluation rebuilds the F-d curves from them and runs the drops of
//! a working set (the special angles and a coarser grid, each distinct tolerance case once) on
//! all cores. The answer is then checked on the full study ([`Study::envelope`], as `caskdrop
//! design` runs it); where the full study governs at an angle the working set lacks, that angle
//! joins it and the optimisation resumes (at most [`MAX_ROUNDS`] rounds).

mod eval;
mod spec;
mod window;

pub use eval::{distinct_cases, with_strengths, zone_strengths, Criteria, Evaluator};
pub use spec::{
    BoundList, Margins, Objective, ParseError, Range, StrengthBound, Tie, TieList, VaryList,
};
pub use window::default_factors;
pub use window::{strength_window, StrengthWindow, WindowRow};

use crate::design::{DesignError, DesignPoint, Envelope, Study};
use crate::units::{Shown, UnitSystem};
use serde::Serialize;
use std::cell::RefCell;

/// Rounds of (optimise on the working set, verify on the full study) at most.
pub const MAX_ROUNDS: usize = 3;

/// Default bounds: the deck's strength divided and multiplied by this factor.
pub const DEFAULT_BOUND_FACTOR: f64 = 4.0;

/// Why a sizing cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SizingError {
    /// the declaration is inconsistent with the deck (an unknown zone, a tie to a zone not
    /// varied...)
    #[error("{message}")]
    Spec {
        /// which part of the declaration
        item: SpecItem,
        /// what is wrong
        message: String,
    },
    /// the strength factors of a window are not positive and ascending
    #[error("strength factors: {0}")]
    Factors(String),
    /// the study failed
    #[error(transparent)]
    Design(#[from] DesignError),
}

/// A part of the sizing's declaration (for the caller to say where the error came from).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum SpecItem {
    /// the zones varied
    Vary,
    /// the bounds
    Bounds,
    /// the ties
    Ties,
    /// the working set's angle step
    Step,
    /// the sweep angles sized on
    Angles,
}

fn spec_err(item: SpecItem, message: String) -> SizingError {
    SizingError::Spec { item, message }
}

/// The sizing's declaration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SizingSpec {
    /// the zones whose strengths vary
    pub vary: Vec<String>,
    /// bounds per zone (default: the deck's strength / 4 to x 4)
    pub bounds: Vec<StrengthBound>,
    /// ties p_c(zone) = ratio p_c(to); the tied zone follows, the other is free
    pub ties: Vec<Tie>,
    /// margins beyond the acceptance
    pub margins: Margins,
    /// what is optimised
    pub objective: Objective,
    /// evaluations of the working set per round, at most
    pub max_evaluations: usize,
    /// angle step of the working set (deg): sweep angles that are multiples of it, plus the
    /// special angles
    pub screen_step_deg: f64,
}

impl Default for SizingSpec {
    fn default() -> Self {
        SizingSpec {
            vary: Vec::new(),
            bounds: Vec::new(),
            ties: Vec::new(),
            margins: Margins::default(),
            objective: Objective::default(),
            max_evaluations: 60,
            screen_step_deg: 5.0,
        }
    }
}

/// One varied zone at the answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SizedZone {
    /// zone name
    pub zone: String,
    /// the deck's crush strength (Pa)
    pub before: f64,
    /// the sized crush strength (Pa)
    pub after: f64,
    /// the bounds applied (Pa)
    pub range: Range,
    /// tied to (zone, ratio) when it follows another zone
    pub tied_to: Option<(String, f64)>,
    /// "lower" or "upper" when it sits on a bound (within 0.1 %)
    pub at_bound: Option<String>,
}

/// Where a criterion governs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoverningDrop {
    /// drop angle (deg)
    pub theta_deg: f64,
    /// the tolerance case's index and label
    pub case: usize,
    /// the case's label
    pub case_label: String,
    /// the point's peak g
    pub peak_g: f64,
    /// crush of the deepest impact (m)
    pub crush: f64,
    /// available crush of that impact (m)
    pub available: f64,
    /// the limiter bottomed out
    pub bottoming: bool,
    /// "single impact", "side drop" or "slapdown"
    pub kind: String,
}

/// The envelope at one strength set, summarised for the criteria.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeSummary {
    /// highest CG peak g
    pub peak_g: f64,
    /// where
    pub peak_g_at: Option<GoverningDrop>,
    /// highest crush / available crush
    pub crush_ratio: f64,
    /// where
    pub crush_at: Option<GoverningDrop>,
    /// drops that bottom out
    pub bottoming: usize,
    /// drops that did not finish
    pub unfinished: usize,
    /// drops in the envelope
    pub drops: usize,
    /// g margin (1 - peak g / limit)
    pub g_margin: f64,
    /// crush margin (1 - crush / available)
    pub crush_margin: f64,
    /// the design envelope's verdict (`caskdrop design`: g limit, no bottoming, every drop
    /// finished; the margins are not part of it)
    pub pass: bool,
}

/// The deepest impact of a point: (crush, available).
fn deepest(p: &DesignPoint) -> (f64, f64) {
    p.primary
        .iter()
        .chain(p.secondary.iter())
        .chain(p.later.iter())
        .max_by(|a, b| (a.crush / a.available).total_cmp(&(b.crush / b.available)))
        .map_or((f64::NAN, f64::NAN), |i| (i.crush, i.available))
}

/// The available crush of a point's deepest impact.
fn deepest_available(p: &DesignPoint) -> Option<f64> {
    let (_, a) = deepest(p);
    a.is_finite().then_some(a)
}

fn governing_drop(s: &Study, p: &DesignPoint) -> GoverningDrop {
    let (crush, available) = deepest(p);
    GoverningDrop {
        theta_deg: p.theta_deg,
        case: p.case,
        case_label: s.cases[p.case].label.clone(),
        peak_g: p.peak_g,
        crush,
        available,
        bottoming: p.bottoming,
        kind: p.kind.clone(),
    }
}

impl EnvelopeSummary {
    /// The summary of an envelope of study `s`.
    pub fn of(s: &Study, e: &Envelope) -> EnvelopeSummary {
        Self::of_points(s, &e.points, e.limit_g, e.verdict.pass)
    }

    fn of_points(s: &Study, points: &[DesignPoint], limit_g: f64, pass: bool) -> Self {
        let c = Criteria::of(points);
        EnvelopeSummary {
            peak_g: c.peak_g,
            peak_g_at: c.peak_g_at.map(|i| governing_drop(s, &points[i])),
            crush_ratio: c.crush_ratio,
            crush_at: c.crush_at.map(|i| governing_drop(s, &points[i])),
            bottoming: c.bottoming,
            unfinished: c.unfinished,
            drops: c.drops,
            g_margin: 1.0 - c.peak_g / limit_g,
            crush_margin: 1.0 - c.crush_ratio,
            pass,
        }
    }
}

/// Sensitivity of the envelope to one free strength, on the working set: the change per +1 %
/// of the strength (and of the zones tied to it), by forward difference over +2 %.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// the free zone
    pub zone: String,
    /// d(max peak g) per +1 % strength (g)
    pub peak_g_per_pct: f64,
    /// d(max crush / available) per +1 % strength
    pub crush_ratio_per_pct: f64,
}

/// A criterion that binds where nothing passes.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Constraint {
    /// peak g over (1 - m_g) x limit
    PeakG,
    /// crush over (1 - m_c) x available, or bottoming
    Crush,
    /// a drop that did not finish
    Unfinished,
}

/// Why no strength set passes: one binding constraint at one drop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Binding {
    /// the constraint
    pub constraint: Constraint,
    /// the drop
    pub at: GoverningDrop,
    /// what is allowed: g for PeakG, m of crush for Crush
    pub allowed: f64,
    /// by how much it is exceeded: g over, or m of crush more than allowed
    pub excess: f64,
}

impl Binding {
    /// In words, in unit system `u`, e.g. "at 55 deg (crush x0.90, ...) the limiter needs
    /// 3.100 in more crush than it has at 60.00 g".
    pub fn describe(&self, u: UnitSystem) -> String {
        let a = &self.at;
        let th = crate::design::short_number(a.theta_deg);
        match self.constraint {
            Constraint::PeakG => format!(
                "at {th} deg ({}) the peak g is {:.2} g, {:.2} g over the {:.2} g allowed",
                a.case_label, a.peak_g, self.excess, self.allowed
            ),
            Constraint::Crush if a.bottoming && self.excess > 1e-4 => format!(
                "at {th} deg ({}) the limiter bottoms out: it needs about {} more crush than the {} it has, at {:.2} g (quasi-static energy balance at the drop angle{})",
                a.case_label,
                u.show(Shown::Length, self.excess),
                u.show(Shown::Length, a.available),
                a.peak_g,
                if self.allowed < a.available { ", crush margin included" } else { "" }
            ),
            Constraint::Crush if a.bottoming => format!(
                "at {th} deg ({}) the limiter bottoms out at {} of crush, at {:.2} g (the crush it lacked is not estimated: {})",
                a.case_label,
                u.show(Shown::Length, a.available),
                a.peak_g,
                if a.kind == "single impact" {
                    "the quasi-static energy balance at the drop angle absorbs the energy within the available crush; the dynamics does not"
                } else {
                    "in a slapdown or side drop the impact's share of the energy has no closed form"
                }
            ),
            Constraint::Crush => format!(
                "at {th} deg ({}) the limiter needs {} more crush than it has at {:.2} g (crush {}, {} allowed of {} available)",
                a.case_label,
                u.show(Shown::Length, self.excess),
                a.peak_g,
                u.show(Shown::Length, a.crush),
                u.show(Shown::Length, self.allowed),
                u.show(Shown::Length, a.available),
            ),
            Constraint::Unfinished => format!(
                "at {th} deg ({}) the drop did not finish",
                a.case_label
            ),
        }
    }
}

/// The answer of a sizing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SizingResult {
    /// the objective
    pub objective: Objective,
    /// the margins kept
    pub margins: Margins,
    /// every zone varied, with its strengths before and after
    pub zones: Vec<SizedZone>,
    /// the full study at the deck's strengths
    pub before: EnvelopeSummary,
    /// the full study at the sized strengths (or at the least infeasible set found)
    pub after: EnvelopeSummary,
    /// every criterion passes with its margin on the full study at `zones`' `after`
    pub feasible: bool,
    /// when not feasible: what binds where, by how much (the worst drops of each violated
    /// constraint, up to three angles each)
    pub bindings: Vec<Binding>,
    /// the sensitivities at the answer
    pub sensitivities: Vec<Sensitivity>,
    /// working-set evaluations run
    pub evaluations: usize,
    /// full-study envelopes run (the before, one per round)
    pub full_envelopes: usize,
    /// rounds of optimise-and-verify
    pub rounds: usize,
    /// drops in the final working set
    pub working_drops: usize,
    /// threads the drops ran on
    pub threads: usize,
    /// the full envelope at the answer
    #[serde(skip)]
    pub envelope: Envelope,
}

impl SizingResult {
    /// The sized strengths (zone, Pa) of every varied zone.
    pub fn strengths(&self) -> Vec<(String, f64)> {
        self.zones
            .iter()
            .map(|z| (z.zone.clone(), z.after))
            .collect()
    }
}

/// The sizing problem in the optimiser's variables: x_i = ln(p_i / p0_i) of each free zone.
struct Problem {
    /// free zones: (name, p0, range)
    free: Vec<(String, f64, Range)>,
    /// tied zones: (name, free index, ratio, p0, range)
    tied: Vec<(String, usize, f64, f64, Range)>,
}

impl Problem {
    fn new(s: &Study, spec: &SizingSpec) -> Result<Problem, SizingError> {
        let all = zone_strengths(&s.package);
        let names: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
        if spec.vary.is_empty() {
            return Err(spec_err(
                SpecItem::Vary,
                "no zone to vary; the package's zones are ".to_string() + &names.join(", "),
            ));
        }
        let p0 = |z: &str| -> Result<f64, SizingError> {
            let p = all
                .iter()
                .find(|(n, _)| n == z)
                .map(|(_, p)| *p)
                .ok_or_else(|| {
                    spec_err(
                        SpecItem::Vary,
                        format!(
                            "zone {z}: no such zone; the package's zones are {}",
                            names.join(", ")
                        ),
                    )
                })?;
            // one strength per zone: the deck edit writes it into every limiter
            for lim in &s.package.limiters {
                if let Some(q) = lim.geometry.zones.zones.iter().find(|q| q.name == z) {
                    if (q.crush_strength - p).abs() > 1e-9 * p {
                        return Err(spec_err(SpecItem::Vary, format!(
                            "zone {z}: the limiters declare different crush strengths ({p:.6e} and {:.6e} Pa); sizing sets one strength per zone",
                            q.crush_strength
                        )));
                    }
                }
            }
            Ok(p)
        };
        let range = |z: &str, p: f64| {
            spec.bounds.iter().find(|b| b.zone == z).map_or(
                Range {
                    lo: p / DEFAULT_BOUND_FACTOR,
                    hi: p * DEFAULT_BOUND_FACTOR,
                },
                |b| b.range,
            )
        };
        for b in &spec.bounds {
            if !spec.vary.contains(&b.zone) {
                return Err(spec_err(
                    SpecItem::Bounds,
                    format!(
                        "bound on zone {}: the zone is not varied (varied: {})",
                        b.zone,
                        spec.vary.join(", ")
                    ),
                ));
            }
        }
        for t in &spec.ties {
            for z in [&t.zone, &t.to] {
                if !spec.vary.contains(z) {
                    return Err(spec_err(
                        SpecItem::Ties,
                        format!(
                            "tie {}={}*{}: zone {z} is not varied (varied: {})",
                            t.zone,
                            t.ratio,
                            t.to,
                            spec.vary.join(", ")
                        ),
                    ));
                }
            }
            if spec.ties.iter().any(|u| u.zone == t.to) {
                return Err(spec_err(
                    SpecItem::Ties,
                    format!(
                        "tie {}={}: zone {} is itself tied; tie every zone to a free one",
                        t.zone, t.to, t.to
                    ),
                ));
            }
            if spec.ties.iter().filter(|u| u.zone == t.zone).count() > 1 {
                return Err(spec_err(
                    SpecItem::Ties,
                    format!("zone {} is tied twice", t.zone),
                ));
            }
        }
        let mut free = Vec::new();
        for z in &spec.vary {
            let p = p0(z)?;
            if !spec.ties.iter().any(|t| &t.zone == z) {
                free.push((z.clone(), p, range(z, p)));
            }
        }
        let mut tied = Vec::new();
        for t in &spec.ties {
            let p = p0(&t.zone)?;
            let fi = free
                .iter()
                .position(|(n, _, _)| *n == t.to)
                .ok_or_else(|| {
                    spec_err(SpecItem::Ties, format!("tie {}={}: not free", t.zone, t.to))
                })?;
            tied.push((t.zone.clone(), fi, t.ratio, p, range(&t.zone, p)));
        }
        let pb = Problem { free, tied };
        for (i, (z, _, _)) in pb.free.iter().enumerate() {
            let (lo, hi) = pb.bounds_pa(i);
            if lo >= hi {
                return Err(spec_err(SpecItem::Bounds, format!(
                    "zone {z}: its bounds and those of the zones tied to it leave no strength ({lo:.4e} Pa to {hi:.4e} Pa)"
                )));
            }
        }
        Ok(pb)
    }

    /// The free zone's bounds, narrowed by those of the zones tied to it (p_tied = ratio p).
    fn bounds_pa(&self, i: usize) -> (f64, f64) {
        let (_, _, r) = &self.free[i];
        let (mut lo, mut hi) = (r.lo, r.hi);
        for (_, fi, ratio, _, tr) in &self.tied {
            if *fi == i {
                lo = lo.max(tr.lo / ratio);
                hi = hi.min(tr.hi / ratio);
            }
        }
        (lo, hi)
    }

    /// Bounds of x (logarithms).
    fn x_bounds(&self) -> Vec<(f64, f64)> {
        (0..self.free.len())
            .map(|i| {
                let (lo, hi) = self.bounds_pa(i);
                let p0 = self.free[i].1;
                ((lo / p0).ln(), (hi / p0).ln())
            })
            .collect()
    }

    /// The start: the deck's strengths, clipped to the bounds.
    fn x0(&self) -> Vec<f64> {
        self.x_bounds()
            .iter()
            .map(|(lo, hi)| 0f64.clamp(*lo, *hi))
            .collect()
    }

    /// Every varied zone's strength at x (Pa).
    fn strengths(&self, x: &[f64]) -> Vec<(String, f64)> {
        let mut v: Vec<(String, f64)> = self
            .free
            .iter()
            .zip(x)
            .enumerate()
            .map(|(i, ((z, p0, _), xi))| {
                // exp(ln) may round past a bound by an ulp: clip
                let (lo, hi) = self.bounds_pa(i);
                (z.clone(), (p0 * xi.exp()).clamp(lo, hi))
            })
            .collect();
        for (z, fi, ratio, _, r) in &self.tied {
            let p = (v[*fi].1 * ratio).clamp(r.lo, r.hi);
            v.push((z.clone(), p));
        }
        v
    }
}

/// What one evaluation gives the optimiser.
#[derive(Debug, Clone, Copy)]
struct Slacks {
    g: f64,
    crush: f64,
    finished: f64,
    peak_g: f64,
    crush_ratio: f64,
}

fn slacks(c: &Criteria, limit_g: f64, m: &Margins) -> Slacks {
    let finite = |v: f64, bad: f64| if v.is_finite() { v } else { bad };
    Slacks {
        g: finite(c.g_slack(limit_g, m.g), -10.0),
        crush: finite(c.crush_slack(m.crush), -10.0),
        finished: -(c.unfinished as f64),
        peak_g: finite(c.peak_g, 10.0 * limit_g),
        crush_ratio: finite(c.crush_ratio, 10.0),
    }
}

/// Optimiser safety on the constraints: COBYLA ends within about its final step of an active
/// constraint, on either side; asking for this much more keeps the answer on the passing side.
const SAFETY: f64 = 2e-4;

/// One optimisation on the working set from x0; returns the best x and the evaluations run.
fn optimise(
    ev: &Evaluator,
    pb: &Problem,
    spec: &SizingSpec,
    x0: &[f64],
    first_error: &RefCell<Option<DesignError>>,
) -> (Vec<f64>, usize) {
    let limit = ev.study.package.acceptance.peak_g;
    let n = pb.free.len();
    let count = RefCell::new(0usize);
    let cache: RefCell<Vec<(Vec<f64>, Slacks)>> = RefCell::new(Vec::new());
    let eval = |x: &[f64]| -> Slacks {
        let xs = &x[..n];
        if let Some((_, s)) = cache.borrow().iter().find(|(k, _)| k.as_slice() == xs) {
            return *s;
        }
        *count.borrow_mut() += 1;
        let s = match ev.criteria(&pb.strengths(xs)) {
            Ok(c) => slacks(&c, limit, &spec.margins),
            Err(e) => {
                first_error.borrow_mut().get_or_insert(e);
                Slacks {
                    g: -10.0,
                    crush: -10.0,
                    finished: -1.0,
                    peak_g: 10.0 * limit,
                    crush_ratio: 10.0,
                }
            }
        };
        let mut c = cache.borrow_mut();
        if c.len() > 8 {
            c.remove(0);
        }
        c.push((xs.to_vec(), s));
        s
    };
    let mut bounds = pb.x_bounds();
    let mut start = x0.to_vec();
    let epigraph = spec.objective == Objective::MaxMargin;
    if epigraph {
        let s = eval(x0);
        bounds.push((-10.0, 1.0));
        start.push(s.g.min(s.crush).clamp(-10.0, 1.0));
    }
    let objective = |x: &[f64], _: &mut ()| -> f64 {
        let s = eval(x);
        match spec.objective {
            Objective::MaxMargin => -x[n],
            Objective::MinG => s.peak_g / limit,
            Objective::MaxCrushMargin => s.crush_ratio,
        }
    };
    let c_g = |x: &[f64], _: &mut ()| -> f64 {
        let s = eval(x);
        if epigraph {
            s.g - x[n]
        } else {
            s.g - SAFETY
        }
    };
    let c_c = |x: &[f64], _: &mut ()| -> f64 {
        let s = eval(x);
        if epigraph {
            s.crush - x[n]
        } else {
            s.crush - SAFETY
        }
    };
    let c_f = |x: &[f64], _: &mut ()| -> f64 { eval(x).finished };
    let cons: Vec<&dyn cobyla::Func<()>> = vec![&c_g, &c_c, &c_f];
    // first steps of 10 % in strength; stop when the steps are 2e-5 (0.002 % in strength)
    let stop = cobyla::StopTols {
        xtol_abs: vec![2e-5; start.len()],
        ..cobyla::StopTols::default()
    };
    let x = match cobyla::minimize(
        objective,
        &start,
        &bounds,
        &cons,
        (),
        spec.max_evaluations.max(n + 3),
        cobyla::RhoBeg::All(0.1),
        Some(stop),
    ) {
        Ok((_, x, _)) | Err((_, x, _)) => x,
    };
    let evals = *count.borrow();
    (x[..n].to_vec(), evals)
}

/// The full study's governing drops of a violated constraint, the worst at up to three angles.
fn bindings(s: &Study, e: &Envelope, m: &Margins) -> Vec<Binding> {
    let limit = e.limit_g;
    let mut out = Vec::new();
    let mut worst = |score: &dyn Fn(&DesignPoint) -> Option<f64>,
                     make: &dyn Fn(&DesignPoint, f64) -> Binding| {
        let mut v: Vec<(f64, &DesignPoint)> = e
            .points
            .iter()
            .filter_map(|p| score(p).filter(|x| *x > 0.0).map(|x| (x, p)))
            .collect();
        v.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut angles: Vec<f64> = Vec::new();
        for (x, p) in v {
            if angles.iter().any(|a| (a - p.theta_deg).abs() < 1e-9) {
                continue;
            }
            angles.push(p.theta_deg);
            out.push(make(p, x));
            if angles.len() == 3 {
                break;
            }
        }
    };
    let allowed_g = (1.0 - m.g) * limit;
    worst(
        &|p| (p.finished && p.peak_g.is_finite()).then_some(p.peak_g - allowed_g),
        &|p, x| Binding {
            constraint: Constraint::PeakG,
            at: governing_drop(s, p),
            allowed: allowed_g,
            excess: x,
        },
    );
    worst(
        &|p| {
            if !p.finished {
                return None;
            }
            let (crush, available) = deepest(p);
            let over = crush - (1.0 - m.crush) * available;
            // a bottoming drop binds even with no margin asked for, by the crush it lacked
            // where that is known
            if p.bottoming {
                Some(over.max(0.0) + eval::bottoming_deficit(s, p).unwrap_or(0.0))
                    .map(|x| x.max(1e-12))
            } else {
                over.is_finite().then_some(over)
            }
        },
        &|p, x| {
            let (_, available) = deepest(p);
            Binding {
                constraint: Constraint::Crush,
                at: governing_drop(s, p),
                allowed: (1.0 - m.crush) * available,
                excess: x,
            }
        },
    );
    worst(&|p| (!p.finished).then_some(1.0), &|p, x| Binding {
        constraint: Constraint::Unfinished,
        at: governing_drop(s, p),
        allowed: 0.0,
        excess: x,
    });
    out
}

/// The full study passes every criterion with the margins.
fn passes(c: &Criteria, limit_g: f64, m: &Margins) -> bool {
    c.unfinished == 0
        && c.bottoming == 0
        && c.g_slack(limit_g, m.g) >= 0.0
        && c.crush_slack(m.crush) >= 0.0
}

/// Size the zone strengths of `study`'s package: COBYLA on the working set, checked on the full
/// study, the working set grown by the full study's governing angles until they agree (see the
/// module documentation). `progress(evaluations)` is called after each working-set evaluation
/// batch and full envelope.
pub fn size(
    study: &Study,
    spec: &SizingSpec,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<SizingResult, SizingError> {
    if !(spec.screen_step_deg.is_finite() && spec.screen_step_deg > 0.0) {
        return Err(spec_err(
            SpecItem::Step,
            format!(
                "working-set angle step {} deg must be positive",
                spec.screen_step_deg
            ),
        ));
    }
    let pb = Problem::new(study, spec)?;
    let limit = study.package.acceptance.peak_g;
    progress("full study at the deck's strengths");
    let before_env = study.envelope(&|_| {});
    let before = EnvelopeSummary::of(study, &before_env);
    let mut ev = Evaluator::new(study, spec.screen_step_deg);
    for p in [before.peak_g_at.as_ref(), before.crush_at.as_ref()]
        .into_iter()
        .flatten()
    {
        ev.add_angle(p.theta_deg);
    }
    let first_error = RefCell::new(None);
    let mut x = pb.x0();
    let mut evaluations = 0;
    let mut full_envelopes = 1;
    let mut rounds = 0;
    let (sized, env) = loop {
        rounds += 1;
        progress(&format!(
            "round {rounds}: optimising on {} drops ({} angles x {} distinct cases)",
            ev.angles.len() * ev.cases.len(),
            ev.angles.len(),
            ev.cases.len()
        ));
        let (xr, n) = optimise(&ev, &pb, spec, &x, &first_error);
        evaluations += n;
        if let Some(e) = first_error.borrow_mut().take() {
            return Err(e.into());
        }
        x = xr;
        progress(&format!("round {rounds}: checking on the full study"));
        let sized = study.restrength(&with_strengths(&study.package, &pb.strengths(&x)))?;
        let env = sized.envelope(&|_| {});
        full_envelopes += 1;
        // the working set at x: does it see what the full study sees?
        let full = Criteria::of(&env.points);
        let mut grew = false;
        for i in [full.peak_g_at, full.crush_at].into_iter().flatten() {
            grew |= ev.add_angle(env.points[i].theta_deg);
        }
        if !grew || rounds >= MAX_ROUNDS {
            break (sized, env);
        }
    };
    let full = Criteria::of(&env.points);
    let feasible = passes(&full, limit, &spec.margins);
    let after = EnvelopeSummary::of(&sized, &env);
    // sensitivities on the working set: +2 % on each free strength (with its tied zones)
    let base = ev.criteria(&pb.strengths(&x))?;
    evaluations += 1;
    let h = 1.02f64.ln();
    let mut sensitivities = Vec::new();
    for (i, (z, _, _)) in pb.free.iter().enumerate() {
        let mut xp = x.clone();
        xp[i] += h;
        let c = ev.criteria(&pb.strengths(&xp))?;
        evaluations += 1;
        sensitivities.push(Sensitivity {
            zone: z.clone(),
            peak_g_per_pct: (c.peak_g - base.peak_g) / 2.0,
            crush_ratio_per_pct: (c.crush_ratio - base.crush_ratio) / 2.0,
        });
    }
    let strengths = pb.strengths(&x);
    let xb = pb.x_bounds();
    let zones = strengths
        .iter()
        .map(|(z, p)| {
            let (before_p, range, tied_to, fi) = match pb.free.iter().position(|(n, _, _)| n == z) {
                Some(i) => (pb.free[i].1, pb.free[i].2, None, Some(i)),
                None => {
                    let t = pb.tied.iter().find(|t| &t.0 == z);
                    match t {
                        Some((_, fi, ratio, p0, r)) => {
                            (*p0, *r, Some((pb.free[*fi].0.clone(), *ratio)), None)
                        }
                        None => (*p, Range { lo: *p, hi: *p }, None, None),
                    }
                }
            };
            let at_bound = fi.and_then(|i| {
                let (lo, hi) = xb[i];
                if x[i] - lo < 1e-3 {
                    Some("lower".to_string())
                } else if hi - x[i] < 1e-3 {
                    Some("upper".to_string())
                } else {
                    None
                }
            });
            SizedZone {
                zone: z.clone(),
                before: before_p,
                after: *p,
                range,
                tied_to,
                at_bound,
            }
        })
        .collect();
    Ok(SizingResult {
        objective: spec.objective,
        margins: spec.margins,
        zones,
        before,
        after,
        feasible,
        bindings: if feasible {
            Vec::new()
        } else {
            bindings(&sized, &env, &spec.margins)
        },
        sensitivities,
        evaluations,
        full_envelopes,
        rounds,
        working_drops: ev.angles.len() * ev.cases.len(),
        threads: rayon::current_num_threads(),
        envelope: env,
    })
}
