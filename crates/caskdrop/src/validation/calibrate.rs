//! Least-squares calibration of named deck parameters to measured drop tests (paper section 6:
//! the paper tuned its dynamic multiplier on the same four tests).
//!
//! The fit minimises, over the parameters p (as x = ln p, within bounds),
//!
//! ```text
//!   C = 1/2 sum_cases sum_q sum_readings (w_q / n_readings) ((y_q(p) - m) / m)^2
//! ```
//!
//! with y_q the full-size prediction of quantity q (peak deceleration, crush, duration), m each
//! measured reading and w_q the quantity's weight (two readings of one quantity weigh as one: the
//! fit then aims at their mean). The 95 % linearised confidence interval of ln p_j is
//! +-1.96 sqrt(s^2 (J^T J)^-1_jj), s^2 = 2 C / (m - n) for m residuals and n parameters.

use super::lm::{inverse, levenberg_marquardt, normal_equations, LmOptions, LmResult};
use super::params::{parse_tie, resolve, Param, ParamName, Tie, TieSpec};
use super::report::{Quantity, ValidationReport};
use super::runner::{plan_cases, AccelAt, PlannedCase, Prediction, Runner};
use super::tests_file::{TestsFile, TABLE1_IDS};
use super::{Setting, ValidationError};
use crate::deck::significant;
use crate::dynamics::Model;
use crate::package::Package;
use crate::pipeline::DropOptions;

/// The deceleration convention, on every table with a deceleration.
use serde::Serialize;

/// Weights of the three quantities in the cost.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Weights {
    /// peak deceleration
    pub decel: f64,
    /// crush
    pub crush: f64,
    /// duration
    pub duration: f64,
}

impl Default for Weights {
    /// decel 1, crush 1, duration 0.5 (durations are the least sharply defined measurement).
    fn default() -> Self {
        Weights {
            decel: 1.0,
            crush: 1.0,
            duration: 0.5,
        }
    }
}

impl std::str::FromStr for Weights {
    type Err = ValidationError;

    /// [`Weights::parse`].
    fn from_str(text: &str) -> Result<Weights, ValidationError> {
        Weights::parse(text)
    }
}

impl Weights {
    /// Parse `decel=1,crush=1,duration=0.5` (any subset; the rest keep their defaults), then
    /// [`Weights::validate`] (the [`std::str::FromStr`] of [`Weights`]).
    pub fn parse(text: &str) -> Result<Weights, ValidationError> {
        let mut w = Weights::default();
        for part in text.split(',').filter(|s| !s.trim().is_empty()) {
            let bad = || ValidationError::BadOption {
                setting: Setting::Weights,
                value: text.into(),
                expected: "expected decel=W,crush=W,duration=W with weights >= 0".into(),
            };
            let (k, v) = part.split_once('=').ok_or_else(bad)?;
            let v: f64 = v.trim().parse().map_err(|_| bad())?;
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad());
            }
            match k.trim() {
                "decel" => w.decel = v,
                "crush" => w.crush = v,
                "duration" => w.duration = v,
                _ => return Err(bad()),
            }
        }
        w.validate()?;
        Ok(w)
    }

    /// Every weight finite and >= 0, and at least one above 0: with all three at 0 the cost is 0
    /// for any parameters, and a fit would "converge" on nothing.
    pub fn validate(&self) -> Result<(), ValidationError> {
        let all = [
            ("decel", self.decel),
            ("crush", self.crush),
            ("duration", self.duration),
        ];
        if let Some((name, _)) = all.iter().find(|(_, w)| !(w.is_finite() && *w >= 0.0)) {
            return Err(ValidationError::BadWeights {
                weights: *self,
                reason: format!("the {name} weight must be a finite number >= 0"),
            });
        }
        if all.iter().all(|(_, w)| *w == 0.0) {
            return Err(ValidationError::BadWeights {
                weights: *self,
                reason: "every weight is 0, so the cost is 0 whatever the parameters and there is nothing to fit; give at least one quantity a weight above 0 (the defaults are decel 1, crush 1, duration 0.5)".into(),
            });
        }
        Ok(())
    }

    /// The weight of quantity `q`.
    pub fn of(&self, q: Quantity) -> f64 {
        match q {
            Quantity::Decel => self.decel,
            Quantity::Crush => self.crush,
            Quantity::Duration => self.duration,
        }
    }
}

/// What to fit and to what.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationSpec {
    /// parameter names (see [`super::params::resolve`])
    pub fit: Vec<ParamName>,
    /// ties `FOLLOWER=LEADER`
    pub ties: Vec<TieSpec>,
    /// quantity weights
    pub weights: Weights,
    /// case ids fitted (empty: all of Table 1)
    pub cases: Vec<String>,
    /// the dynamic model with its options
    pub model: Model,
    /// where the compared deceleration is read
    pub accel_at: AccelAt,
    /// solver settings
    pub lm: LmOptions,
    /// starting points: every parameter's deck value times each of these factors; the fit
    /// with the lowest cost wins (the cost is not convex: e.g. the end-drop peak deceleration
    /// falls, then rises, as the end-core strength grows, because lock-up governs the peak of a
    /// weak core)
    pub starts: Vec<f64>,
    /// further starting points scattered over [deck / 2, deck x 2] in every parameter (a Halton
    /// sequence in ln p, deterministic)
    pub scatter: usize,
}

impl Default for CalibrationSpec {
    fn default() -> Self {
        CalibrationSpec {
            fit: Vec::new(),
            ties: Vec::new(),
            weights: Weights::default(),
            cases: Vec::new(),
            model: Model::default(),
            accel_at: AccelAt::Cg,
            lm: LmOptions::default(),
            starts: vec![1.0, 0.8, 1.25],
            scatter: 6,
        }
    }
}

/// One fitted parameter (display units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FittedParam {
    /// canonical name
    pub name: String,
    /// display unit
    pub unit: String,
    /// starting value
    pub initial: f64,
    /// fitted value
    pub value: f64,
    /// 95 % linearised confidence interval (None when there are no more residuals than
    /// parameters or J^T J is singular)
    pub ci95: Option<(f64, f64)>,
    /// bounds
    pub bounds: (f64, f64),
    /// "lower" or "upper" when the value is on a bound
    pub at_bound: Option<&'static str>,
}

/// A residual of the fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResidualRow {
    /// case id
    pub id: String,
    /// quantity
    pub quantity: Quantity,
    /// full-size prediction
    pub predicted: f64,
    /// measured reading
    pub measured: f64,
    /// (predicted - measured) / measured x 100
    pub error_percent: f64,
    /// weight in the cost (w_q / readings)
    pub weight: f64,
}

/// Elasticities d ln y / d ln p of each case's quantities to parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// parameter names (columns)
    pub params: Vec<String>,
    /// rows: (case id, quantity, elasticity per parameter)
    pub rows: Vec<(String, Quantity, Vec<f64>)>,
}

/// The outcome of a calibration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibrationReport {
    /// the fitted parameters
    pub params: Vec<FittedParam>,
    /// the ties (follower, leader, ratio)
    pub ties: Vec<(String, String, f64)>,
    /// the fitted values (SI) of every parameter set, followers included, for the deck
    #[serde(skip)]
    pub values: Vec<(Param, f64)>,
    /// case ids fitted
    pub cases: Vec<String>,
    /// weights
    pub weights: Weights,
    /// residuals at the solution
    pub residuals: Vec<ResidualRow>,
    /// elasticities at the solution (fitted parameters, every zone, the lock-up strains)
    pub sensitivity: Sensitivity,
    /// solver result (iterations, evaluations, cost, convergence) of the best start
    pub solver: LmSummary,
    /// every start: (label: factor on the deck values or scatter point, final cost, converged)
    pub starts: Vec<StartOutcome>,
    /// Table 1 before the fit (all of Table 1 when the file has it, else the fitted cases)
    pub before: ValidationReport,
    /// Table 1 after the fit
    pub after: ValidationReport,
    /// the calibrated package (full size)
    #[serde(skip)]
    pub package: Package,
    /// fitted values outside their physical range, or not determined by the fitted cases
    /// (95 % interval wider than the value), each with the case that would pin it
    pub warnings: Vec<String>,
}

/// The physical range of a parameter from the material data (display unit), with its source,
/// or None when no source gives one (crush strengths depend on the core bought).
fn physical_range(full: &Package, q: &Param) -> Option<((f64, f64), String)> {
    use super::params::Target;
    let v0 = (2.0 * crate::units::G0 * full.drop_height).sqrt();
    let mat = |i: usize| full.materials.get(i);
    match &q.target {
        Target::LockupStrain(i) => Some(lockup_range(mat(*i)?)),
        Target::ZoneLockupStrain(zone) => {
            let z = full.limiters[0]
                .geometry
                .zones
                .zones
                .iter()
                .find(|z| &z.name == zone)?;
            Some(lockup_range(mat(z.material)?))
        }
        Target::DynamicB(i) | Target::DynamicA(i) => {
            let m = mat(*i)?;
            let pr = m.preset?;
            let (a, b) = match m.dynamic {
                crate::material::DynamicLaw::Linear { a, b } => (a, b),
                _ => return None,
            };
            // z(V0) = a + b V0 within 1 .. 1 + rise: the parameter's range with the other held
            let rise = pr.dynamic_rise_max;
            let range = match q.target {
                Target::DynamicB(_) => (((1.0 - a) / v0).max(0.0), (1.0 + rise - a) / v0),
                _ => (1.0 - b * v0, 1.0 + rise - b * v0),
            };
            Some((
                range,
                format!(
                    "z = a + b v at the impact speed {v0:.2} m/s between 1 and {:.2} (preset {}: {})",
                    1.0 + rise,
                    pr.name,
                    "drop-hammer and split-Hopkinson tests, Materials 2022, 15(5), 1793"
                ),
            ))
        }
        _ => None,
    }
}

/// eps_L's range: the material preset's, else the paper's 60-70 % (section 3).
fn lockup_range(m: &crate::material::Material) -> ((f64, f64), String) {
    match m.preset {
        Some(p) => (
            p.lockup_range,
            format!(
                "preset {}: the paper's 60 % to the coupons' densification at {:.0} %",
                p.name,
                100.0 * p.lockup_strain
            ),
        ),
        None => (
            (0.60, 0.70),
            "the paper, section 3: lock-up at 60-70 % strain".into(),
        ),
    }
}

/// Smallest elasticity |d ln y / d ln p| of a case's prediction for the case to pin a parameter.
pub const PIN_ELASTICITY: f64 = 0.05;

/// The warnings of a fit: a value outside its physical range, or an interval wider than the
/// value (the fitted cases do not determine it); with `pin` (the case of Table 1 not fitted
/// whose predictions move most with each parameter, and the elasticity) when known.
pub fn fit_warnings(
    full: &Package,
    params: &[Param],
    fitted: &[FittedParam],
    cases: &[String],
    pin: &dyn Fn(usize) -> Option<(String, Quantity, f64)>,
) -> Vec<String> {
    let mut out = Vec::new();
    for (j, (q, f)) in params.iter().zip(fitted).enumerate() {
        if let Some(((lo, hi), src)) = physical_range(full, q) {
            if f.value < lo || f.value > hi {
                out.push(format!(
                    "{} = {} {} is outside its physical range {} .. {} {} ({src})",
                    q.name,
                    significant(f.value, 4),
                    f.unit,
                    significant(lo, 3),
                    significant(hi, 3),
                    f.unit
                ));
            }
        }
        let wide = match f.ci95 {
            Some((a, b)) => b - a > f.value.abs(),
            None => true,
        };
        if wide {
            let ci = f.ci95.map_or(
                "no interval (as many residuals as parameters, or a singular J^T J)".to_string(),
                |(a, b)| {
                    format!(
                        "95 % interval {} .. {} {} wider than the value",
                        significant(a, 3),
                        significant(b, 3),
                        f.unit
                    )
                },
            );
            let hint = match pin(j) {
                Some((id, qn, e)) if e.abs() >= PIN_ELASTICITY => format!(
                    "; case {id} would pin it (1 % more of it moves {id}'s {} by {:.2} %)",
                    qn.key(),
                    e
                ),
                Some((id, qn, e)) => format!(
                    "; no case of the tests outside the fit would pin it either (the most sensitive, {id}'s {}, moves by {:.3} % for 1 % of it)",
                    qn.key(),
                    e
                ),
                None => String::new(),
            };
            out.push(format!(
                "{} = {} {}: {ci}: not identifiable from cases {}{hint}",
                q.name,
                significant(f.value, 4),
                f.unit,
                cases.join(", ")
            ));
        }
    }
    out
}

/// The solver's result without the matrices.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LmSummary {
    /// converged
    pub converged: bool,
    /// which test, or why it stopped
    pub reason: String,
    /// iterations
    pub iterations: usize,
    /// model evaluations (each: every fitted case's drops)
    pub evaluations: usize,
    /// cost at the start
    pub initial_cost: f64,
    /// cost at the end
    pub cost: f64,
}

impl From<&LmResult> for LmSummary {
    fn from(r: &LmResult) -> Self {
        LmSummary {
            converged: r.converged,
            reason: r.reason.clone(),
            iterations: r.iterations,
            evaluations: r.evaluations,
            initial_cost: r.initial_cost,
            cost: r.cost,
        }
    }
}

/// The replica (or package) with the fitted values `x` (ln of the values) and the ties applied.
pub fn apply(base: &Package, params: &[Param], ties: &[Tie], x: &[f64]) -> Package {
    let mut p = base.clone();
    for (q, &xi) in params.iter().zip(x) {
        q.set(&mut p, xi.exp());
    }
    for t in ties {
        let v = t.leader.get(&p) * t.ratio;
        t.follower.set(&mut p, v);
    }
    p
}

/// Weighted relative residuals sqrt(w_q / n) (y - m) / m of `preds` against `cases`, in case,
/// quantity, reading order; the first failed case is an error.
pub fn residuals(
    cases: &[PlannedCase],
    preds: &[Result<Prediction, String>],
    w: &Weights,
) -> Result<Vec<f64>, ValidationError> {
    let mut r = Vec::new();
    for (c, p) in cases.iter().zip(preds) {
        let p = p.as_ref().map_err(|e| ValidationError::DropFailed {
            id: c.test.id.clone(),
            message: e.clone(),
        })?;
        for q in Quantity::ALL {
            let ms = q.readings(&c.test.measured);
            let k = (w.of(q) / ms.len() as f64).sqrt();
            for m in ms {
                r.push(k * (q.of(p) - m) / m);
            }
        }
    }
    Ok(r)
}

/// Elasticities d ln y / d ln p (forward difference, relative step `h`) of every case quantity
/// to each of `params`, at replica `p`.
pub fn sensitivity(
    runner: &Runner,
    p: &Package,
    params: &[Param],
    h: f64,
) -> Result<Sensitivity, ValidationError> {
    let base = runner.predict(p);
    let mut cols = Vec::new();
    for q in params {
        let mut pp = p.clone();
        let v = q.get(p);
        let step = if v * (1.0 + h) > q.upper { -h } else { h };
        q.set(&mut pp, v * (1.0 + step));
        cols.push((runner.predict(&pp), (1.0 + step).ln()));
    }
    let mut rows = Vec::new();
    for (i, c) in runner.cases.iter().enumerate() {
        for q in Quantity::ALL {
            let e = cols
                .iter()
                .map(|(pr, dl)| match (&base[i], &pr[i]) {
                    (Ok(a), Ok(b)) => (q.of(b) / q.of(a)).ln() / dl,
                    _ => f64::NAN,
                })
                .collect();
            rows.push((c.test.id.clone(), q, e));
        }
    }
    Ok(Sensitivity {
        params: params.iter().map(|q| q.name.clone()).collect(),
        rows,
    })
}

fn report_cases(tests: &TestsFile, fitted: &[String]) -> Vec<String> {
    if TABLE1_IDS
        .iter()
        .all(|id| tests.cases.iter().any(|c| &c.id == id))
    {
        TABLE1_IDS.iter().map(|s| s.to_string()).collect()
    } else {
        fitted.to_vec()
    }
}

/// Resolve the fitted parameters and the ties, refusing a parameter named twice or one both
/// fitted and tied.
fn resolve_all(
    full: &Package,
    spec: &CalibrationSpec,
) -> Result<(Vec<Param>, Vec<Tie>), ValidationError> {
    if spec.fit.is_empty() {
        return Err(ValidationError::BadOption {
            setting: Setting::Fit,
            value: String::new(),
            expected: "name at least one parameter, e.g. zone.E, zone.S, dynamic.b".into(),
        });
    }
    let params = spec
        .fit
        .iter()
        .map(|n| resolve(full, n.as_str()))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, a) in params.iter().enumerate() {
        if params[..i].iter().any(|b| b.name == a.name) {
            return Err(ValidationError::BadOption {
                setting: Setting::Fit,
                value: a.name.clone(),
                expected: "each parameter once".into(),
            });
        }
    }
    let ties = spec
        .ties
        .iter()
        .map(|t| parse_tie(full, t))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(t) = ties
        .iter()
        .find(|t| params.iter().any(|q| q.name == t.follower.name))
    {
        return Err(ValidationError::BadOption {
            setting: Setting::Tie,
            value: format!("{}={}", t.follower.name, t.leader.name),
            expected: format!(
                "{} is tied, so it cannot also be fitted; drop it from the fitted parameters",
                t.follower.name
            ),
        });
    }
    for q in &params {
        if !(q.get(full).is_finite() && q.get(full) > 0.0) {
            return Err(ValidationError::BadParameter {
                name: q.name.clone(),
                reason: "its starting value must be positive".into(),
            });
        }
    }
    Ok((params, ties))
}

/// Starting points in ln p: x0 + ln(m) for each factor m, then `scatter` Halton points
/// x0 + (2 u - 1) ln 2 (deck / 2 .. deck x 2), each with a label.
pub fn start_points(x0: &[f64], factors: &[f64], scatter: usize) -> Vec<(String, Vec<f64>)> {
    let mut points: Vec<(String, Vec<f64>)> = factors
        .iter()
        .map(|m| (format!("x{m}"), x0.iter().map(|x| x + m.ln()).collect()))
        .collect();
    for k in 1..=scatter {
        points.push((
            format!("scatter {k}"),
            x0.iter()
                .enumerate()
                .map(|(j, x)| {
                    let u = halton(k, PRIMES[j % PRIMES.len()]);
                    x + (2.0 * u - 1.0) * std::f64::consts::LN_2
                })
                .collect(),
        ));
    }
    points
}

/// One start's (label, final cost, converged).
pub type StartOutcome = (String, f64, bool);

/// Run the solver from every start and keep the lowest cost; every start's (label, cost,
/// converged). An error only when every start failed.
fn best_of<E>(
    eval: impl Fn(&[f64]) -> Result<Vec<f64>, E> + Copy,
    points: Vec<(String, Vec<f64>)>,
    lo: &[f64],
    hi: &[f64],
    o: &LmOptions,
) -> Result<(Option<LmResult>, Vec<StartOutcome>), E> {
    let mut best: Option<LmResult> = None;
    let mut first_err = None;
    let mut starts = Vec::new();
    for (label, xs) in points {
        match levenberg_marquardt(eval, &xs, lo, hi, o) {
            Ok(r) => {
                starts.push((label, r.cost, r.converged));
                if best.as_ref().is_none_or(|b| r.cost < b.cost) {
                    best = Some(r);
                }
            }
            Err(e) => {
                starts.push((label, f64::NAN, false));
                first_err.get_or_insert(e);
            }
        }
    }
    match (best, first_err) {
        (None, Some(e)) => Err(e),
        (b, _) => Ok((b, starts)),
    }
}

/// Fitted values, 95 % linearised intervals ln p_j +- 1.96 sqrt(s^2 (J^T J)^-1_jj) with
/// s^2 = 2 C / (m - n), and bound flags.
fn fitted_params(
    params: &[Param],
    sol: &LmResult,
    x0: &[f64],
    lo: &[f64],
    hi: &[f64],
) -> Vec<FittedParam> {
    let (m, n) = (sol.residuals.len(), params.len());
    let (jtj, _) = normal_equations(&sol.jacobian, &sol.residuals);
    let cov = (m > n)
        .then(|| inverse(&jtj))
        .flatten()
        .map(|inv| (inv, 2.0 * sol.cost / (m - n) as f64));
    params
        .iter()
        .enumerate()
        .map(|(j, q)| {
            let v = sol.x[j].exp();
            let at_bound = if sol.x[j] <= lo[j] + 1e-9 {
                Some("lower")
            } else if sol.x[j] >= hi[j] - 1e-9 {
                Some("upper")
            } else {
                None
            };
            FittedParam {
                name: q.name.clone(),
                unit: q.unit().0.into(),
                initial: q.display(x0[j].exp()),
                value: q.display(v),
                ci95: cov.as_ref().and_then(|(inv, s2)| {
                    let sd = (s2 * inv[j][j]).sqrt();
                    sd.is_finite().then(|| {
                        (
                            q.display(v * (-1.96 * sd).exp()),
                            q.display(v * (1.96 * sd).exp()),
                        )
                    })
                }),
                bounds: (q.display(q.lower), q.display(q.upper)),
                at_bound,
            }
        })
        .collect()
}

/// Residual rows (per case, quantity and reading) of `preds` against the cases.
fn residual_rows(
    cases: &[PlannedCase],
    preds: &[Result<Prediction, String>],
    w: &Weights,
) -> Vec<ResidualRow> {
    let mut rows = Vec::new();
    for (c, p) in cases.iter().zip(preds) {
        let Ok(p) = p else { continue };
        for q in Quantity::ALL {
            let ms = q.readings(&c.test.measured);
            let wq = w.of(q) / ms.len() as f64;
            for mv in ms {
                rows.push(ResidualRow {
                    id: c.test.id.clone(),
                    quantity: q,
                    predicted: q.of(p),
                    measured: mv,
                    error_percent: (q.of(p) - mv) / mv * 100.0,
                    weight: wq,
                });
            }
        }
    }
    rows
}

/// The fitted parameters, then every zone strength and each material's lock-up strain not
/// already among them (for the sensitivity table).
fn sensitivity_params(full: &Package, params: &[Param]) -> Vec<Param> {
    let mut out = params.to_vec();
    let zones = full.limiters[0]
        .geometry
        .zones
        .zones
        .iter()
        .map(|z| format!("zone.{}", z.name));
    let locks = full
        .materials
        .iter()
        .filter(|m| !m.name.contains('@'))
        .map(|m| format!("{}.lockup_strain", m.name));
    for e in zones.chain(locks) {
        if let Ok(q) = resolve(full, &e) {
            if !out.iter().any(|x| x.name == q.name) {
                out.push(q);
            }
        }
    }
    out
}

/// Fit `spec.fit` of deck `full` to the cases `spec.cases` of `tests` (run at the file's test
/// scale, compared full size). Returns the report even when the fit did not converge or a
/// parameter ended on a bound; [`CalibrationReport::check`] turns those into errors.
pub fn calibrate(
    full: &Package,
    tests: &TestsFile,
    spec: &CalibrationSpec,
) -> Result<CalibrationReport, ValidationError> {
    spec.weights.validate()?;
    if let Some(m) = spec.starts.iter().find(|m| !(m.is_finite() && **m > 0.0)) {
        return Err(ValidationError::BadOption {
            setting: Setting::Starts,
            value: m.to_string(),
            expected: "starting factors on the deck values must be finite and above 0".into(),
        });
    }
    let (params, ties) = resolve_all(full, spec)?;
    let ids: Vec<String> = if spec.cases.is_empty() {
        TABLE1_IDS.iter().map(|s| s.to_string()).collect()
    } else {
        spec.cases.clone()
    };
    let id_refs: Vec<&str> = ids.iter().map(String::as_str).collect();
    let cases = plan_cases(full, tests, &id_refs)?;
    let s = tests.test_scale();
    let opts = DropOptions {
        model: spec.model,
        ..DropOptions::default()
    };
    let runner = Runner::with_options(full, cases, s, opts)?.reading_at(spec.accel_at);
    let x0: Vec<f64> = params.iter().map(|q| q.get(full).ln()).collect();
    let lo: Vec<f64> = params.iter().map(|q| q.lower.ln()).collect();
    let hi: Vec<f64> = params.iter().map(|q| q.upper.ln()).collect();
    let eval = |x: &[f64]| -> Result<Vec<f64>, ValidationError> {
        let p = apply(&runner.package, &params, &ties, x);
        residuals(&runner.cases, &runner.predict(&p), &spec.weights)
    };
    let points = start_points(&x0, &spec.starts, spec.scatter);
    let (sol, starts) = best_of(eval, points, &lo, &hi, &spec.lm)?;
    let sol = sol.ok_or_else(|| ValidationError::BadOption {
        setting: Setting::Starts,
        value: String::new(),
        expected: "at least one starting point".into(),
    })?;
    let fitted = fitted_params(&params, &sol, &x0, &lo, &hi);
    let fitted_replica = apply(&runner.package, &params, &ties, &sol.x);
    let rows = residual_rows(
        &runner.cases,
        &runner.predict(&fitted_replica),
        &spec.weights,
    );
    let sens = sensitivity(
        &runner,
        &fitted_replica,
        &sensitivity_params(full, &params),
        1e-2,
    )?;

    let full_fitted = apply(full, &params, &ties, &sol.x);
    let mut values: Vec<(Param, f64)> = params
        .iter()
        .map(|q| (q.clone(), q.get(&full_fitted)))
        .collect();
    values.extend(
        ties.iter()
            .map(|t| (t.follower.clone(), t.follower.get(&full_fitted))),
    );
    let rep_ids = report_cases(tests, &ids);
    let rep_runner = if rep_ids == ids {
        None
    } else {
        let refs: Vec<&str> = rep_ids.iter().map(String::as_str).collect();
        plan_cases(full, tests, &refs)
            .ok()
            .map(|c| Runner::with_options(full, c, s, opts).map(|r| r.reading_at(spec.accel_at)))
            .transpose()?
    };
    let rr = rep_runner.as_ref().unwrap_or(&runner);
    // which case not fitted would pin a parameter the fit leaves loose: the one whose
    // prediction moves most with it (elasticities over all cases, only when needed)
    let loose = fitted
        .iter()
        .any(|f| f.ci95.is_none_or(|(a, b)| b - a > f.value.abs()));
    let pins: Option<Sensitivity> = if loose && rep_runner.is_some() {
        let fr = apply(&rr.package, &params, &ties, &sol.x);
        sensitivity(rr, &fr, &params, 1e-2).ok()
    } else {
        None
    };
    let pin = |j: usize| -> Option<(String, Quantity, f64)> {
        let s = pins.as_ref()?;
        s.rows
            .iter()
            .filter(|(id, _, _)| !ids.contains(id))
            .filter(|(_, _, e)| e[j].is_finite())
            .max_by(|a, b| a.2[j].abs().total_cmp(&b.2[j].abs()))
            .map(|(id, q, e)| (id.clone(), *q, e[j]))
    };
    let warnings = fit_warnings(full, &params, &fitted, &ids, &pin);
    let mut before =
        ValidationReport::new(full, tests, s, spec.model, &rr.cases, rr.predict_base());
    before.accel_at = spec.accel_at;
    let mut after = ValidationReport::new(
        &full_fitted,
        tests,
        s,
        spec.model,
        &rr.cases,
        rr.predict(&apply(&rr.package, &params, &ties, &sol.x)),
    );
    after.accel_at = spec.accel_at;
    Ok(CalibrationReport {
        params: fitted,
        ties: ties
            .iter()
            .map(|t| (t.follower.name.clone(), t.leader.name.clone(), t.ratio))
            .collect(),
        values,
        cases: ids,
        weights: spec.weights,
        residuals: rows,
        sensitivity: sens,
        solver: LmSummary::from(&sol),
        starts,
        before,
        after,
        package: full_fitted,
        warnings,
    })
}

const PRIMES: [usize; 8] = [2, 3, 5, 7, 11, 13, 17, 19];

/// The k-th element (k >= 1) of the van der Corput sequence in base `b`: the digits of k in
/// base b mirrored about the radix point, in (0, 1). One base per dimension gives the Halton
/// sequence.
pub fn halton(mut k: usize, b: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= b as f64;
        r += f * (k % b) as f64;
        k /= b;
    }
    r
}

impl CalibrationReport {
    /// The errors a calibration can end in after running: not converged, or a parameter on its
    /// bound.
    pub fn check(&self) -> Result<(), ValidationError> {
        if !self.solver.converged {
            return Err(ValidationError::NotConverged {
                iterations: self.solver.iterations,
                evaluations: self.solver.evaluations,
                reason: self.solver.reason.clone(),
                cost: self.solver.cost,
            });
        }
        if let Some(q) = self.params.iter().find(|q| q.at_bound.is_some()) {
            let lower = q.at_bound == Some("lower");
            return Err(ValidationError::AtBound {
                name: q.name.clone(),
                side: if lower { "lower" } else { "upper" },
                bound: significant(if lower { q.bounds.0 } else { q.bounds.1 }, 6),
                value: significant(q.value, 6),
                unit: q.unit.clone(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod warning_tests {
    use super::*;
    use crate::validation::params::resolve;

    fn fitted(q: &Param, p: &Package, value: f64, ci: Option<(f64, f64)>) -> FittedParam {
        FittedParam {
            name: q.name.clone(),
            unit: q.unit().0.into(),
            initial: q.display(q.get(p)),
            value,
            ci95: ci,
            bounds: (q.display(q.lower), q.display(q.upper)),
            at_bound: None,
        }
    }

    #[test]
    fn a_lockup_strain_outside_the_papers_range_and_a_loose_strength_are_said() {
        let p = crate::deck::builtin_example().unwrap();
        let lock = resolve(&p, "lockup_strain").unwrap();
        let e = resolve(&p, "zone.E").unwrap();
        let params = vec![lock.clone(), e.clone()];
        let f = vec![
            // the shipped calibrated deck's 0.91 (no preset: the paper's 60-70 %)
            fitted(&lock, &p, 0.9125, Some((0.9, 0.92))),
            // interval 241 .. 10111 psi around 1562 psi: wider than the value
            fitted(&e, &p, 1562.4, Some((241.41, 10111.0))),
        ];
        let cases = vec!["A".to_string(), "C".to_string()];
        let pin = |j: usize| (j == 1).then(|| ("B".to_string(), Quantity::Decel, 0.62));
        let w = fit_warnings(&p, &params, &f, &cases, &pin);
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[0].contains("outside its physical range 0.6") && w[0].contains("paper"),
            "{}",
            w[0]
        );
        assert!(
            w[1].contains("not identifiable from cases A, C")
                && w[1].contains("case B would pin it")
        );
        // inside the range with a tight interval: nothing to say
        let ok = vec![
            fitted(&lock, &p, 0.65, Some((0.6, 0.7))),
            fitted(&e, &p, 1562.4, Some((1400.0, 1700.0))),
        ];
        assert!(fit_warnings(&p, &params, &ok, &cases, &pin).is_empty());
    }
}
