//! Table 1 side by side (paper section 6): caskdrop's prediction, the paper's prediction and the
//! measurement of each test, with the errors
//!
//! ```text
//!   e = (predicted - measured) / measured x 100 %,
//! ```
//!
//! the mean absolute error per quantity, and the similitude table.

use super::runner::{plan_cases, AccelAt, PlannedCase, Prediction, Runner};
use super::tests_file::{CaseKind, Quantities, TestsFile, TABLE1_IDS};
use super::ValidationError;
use crate::dynamics::Model;
use crate::package::inferred_note;
use crate::package::Package;
use crate::pipeline::DropOptions;
use serde::Serialize;

/// Relative error in percent, e = (predicted - measured) / measured x 100.
pub fn percent_error(predicted: f64, measured: f64) -> f64 {
    (predicted - measured) / measured * 100.0
}

/// Mean of |e| over several readings of one quantity (each reading weighs equally).
pub fn mean_abs_error(predicted: f64, readings: &[f64]) -> f64 {
    if readings.is_empty() {
        return f64::NAN;
    }
    readings
        .iter()
        .map(|&m| percent_error(predicted, m).abs())
        .sum::<f64>()
        / readings.len() as f64
}

/// The three quantities of Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// peak deceleration (g)
    Decel,
    /// crush (in)
    Crush,
    /// impact duration (ms)
    Duration,
}

impl Quantity {
    /// All three, in Table 1's order.
    pub const ALL: [Quantity; 3] = [Quantity::Decel, Quantity::Crush, Quantity::Duration];

    /// Label with unit.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::Decel => "deceleration [g]",
            Quantity::Crush => "crush [in]",
            Quantity::Duration => "duration [ms]",
        }
    }

    /// Short name (as in the quantity weights `decel=1,crush=1,duration=0.5`).
    pub fn key(self) -> &'static str {
        match self {
            Quantity::Decel => "decel",
            Quantity::Crush => "crush",
            Quantity::Duration => "duration",
        }
    }

    /// The measured readings of this quantity.
    pub fn readings(self, q: &Quantities) -> Vec<f64> {
        match self {
            Quantity::Decel => vec![q.decel_g],
            Quantity::Crush => vec![q.crush_in],
            Quantity::Duration => q.duration_ms.values(),
        }
    }

    /// The predicted value of this quantity.
    pub fn of(self, p: &Prediction) -> f64 {
        match self {
            Quantity::Decel => p.decel_g,
            Quantity::Crush => p.crush_in,
            Quantity::Duration => p.duration_ms,
        }
    }

    /// The paper's predicted value (its first reading).
    pub fn of_paper(self, q: &Quantities) -> f64 {
        self.readings(q).first().copied().unwrap_or(f64::NAN)
    }
}

/// One case of the validation: caskdrop's prediction (or why it failed), the paper's, measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    /// id (A, B, C, D1, D2)
    pub id: String,
    /// description
    pub name: String,
    /// kind
    pub kind: CaseKind,
    /// angle the drop was run at (deg)
    pub theta_deg: f64,
    /// caskdrop's full-size prediction, None when the run failed
    pub caskdrop: Option<Prediction>,
    /// why the run failed
    pub failure: Option<String>,
    /// the paper's prediction
    pub paper: Option<Quantities>,
    /// the measurement
    pub measured: Quantities,
    /// only the external crush was measured and is compared
    pub external_crush: bool,
}

impl CaseResult {
    /// Build from a planned case and its prediction.
    pub fn new(c: &PlannedCase, pred: Result<Prediction, String>) -> CaseResult {
        let (caskdrop, failure) = match pred {
            Ok(p) => (Some(p), None),
            Err(e) => (None, Some(e)),
        };
        CaseResult {
            id: c.test.id.clone(),
            name: c.test.name.clone(),
            kind: c.kind,
            theta_deg: c.theta.to_degrees(),
            caskdrop,
            failure,
            paper: c.test.predicted.clone(),
            measured: c.test.measured.clone(),
            external_crush: c.test.external_crush(),
        }
    }

    /// caskdrop's errors (%) against each reading of quantity `q` (empty when the run failed).
    pub fn caskdrop_errors(&self, q: Quantity) -> Vec<f64> {
        match &self.caskdrop {
            Some(p) => q
                .readings(&self.measured)
                .iter()
                .map(|&m| percent_error(q.of(p), m))
                .collect(),
            None => Vec::new(),
        }
    }

    /// The paper's errors (%) against each reading of `q` (empty when it gives no prediction).
    pub fn paper_errors(&self, q: Quantity) -> Vec<f64> {
        match &self.paper {
            Some(p) => q
                .readings(&self.measured)
                .iter()
                .map(|&m| percent_error(q.of_paper(p), m))
                .collect(),
            None => Vec::new(),
        }
    }
}

/// Where a measured slapdown deceleration lies against the band of caskdrop's decelerations
/// between the CG and the struck end (the paper does not say where its accelerometers were).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DecelBand {
    /// case id (D1, D2)
    pub id: String,
    /// caskdrop's peak deceleration at the CG (g, full size): contact force over weight
    pub cg_g: f64,
    /// caskdrop's peak deceleration at the struck end (g, full size)
    pub end_g: f64,
    /// the measurement (g)
    pub measured_g: f64,
    /// "inside", "below" or "above"
    pub verdict: &'static str,
    /// distance of the measurement outside the band, relative to the nearer edge (%), 0 inside:
    /// (measured - edge) / edge x 100
    pub outside_percent: f64,
}

impl DecelBand {
    /// The band [min, max] of the CG's and the struck end's decelerations against `measured`.
    pub fn new(id: &str, cg_g: f64, end_g: f64, measured_g: f64) -> DecelBand {
        let (lo, hi) = (cg_g.min(end_g), cg_g.max(end_g));
        let (verdict, outside_percent) = if measured_g < lo {
            ("below", percent_error(measured_g, lo))
        } else if measured_g > hi {
            ("above", percent_error(measured_g, hi))
        } else {
            ("inside", 0.0)
        };
        DecelBand {
            id: id.into(),
            cg_g,
            end_g,
            measured_g,
            verdict,
            outside_percent,
        }
    }
}

impl CaseResult {
    /// The slapdown band of this case (None for a single impact or a failed run).
    pub fn band(&self) -> Option<DecelBand> {
        let slap = matches!(
            self.kind,
            CaseKind::SlapdownPrimary | CaseKind::SlapdownSecondary
        );
        let p = self.caskdrop.as_ref().filter(|_| slap)?;
        Some(DecelBand::new(
            &self.id,
            p.decel_cg_g,
            p.decel_end_g,
            self.measured.decel_g,
        ))
    }
}

/// Mean absolute error of one quantity over the cases, for caskdrop and for the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorSummary {
    /// the quantity
    pub quantity: Quantity,
    /// caskdrop: mean over cases of the mean |e| over readings (%)
    pub caskdrop_mae: f64,
    /// number of cases caskdrop's mean is over (failed runs are left out, and said so)
    pub caskdrop_cases: usize,
    /// the paper: the same (%)
    pub paper_mae: f64,
    /// number of cases the paper's mean is over
    pub paper_cases: usize,
}

/// Mean over cases of (mean over readings of |e|), for caskdrop and the paper.
pub fn summarize(cases: &[CaseResult]) -> Vec<ErrorSummary> {
    let mean = |v: &[f64]| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let per_case = |e: Vec<f64>| -> Option<f64> {
        (!e.is_empty()).then(|| e.iter().map(|x| x.abs()).sum::<f64>() / e.len() as f64)
    };
    Quantity::ALL
        .iter()
        .map(|&q| {
            let ours: Vec<f64> = cases
                .iter()
                .filter_map(|c| per_case(c.caskdrop_errors(q)))
                .collect();
            let paper: Vec<f64> = cases
                .iter()
                .filter_map(|c| per_case(c.paper_errors(q)))
                .collect();
            ErrorSummary {
                quantity: q,
                caskdrop_mae: mean(&ours),
                caskdrop_cases: ours.len(),
                paper_mae: mean(&paper),
                paper_cases: paper.len(),
            }
        })
        .collect()
}

/// The validation: every case and the error summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidationReport {
    /// package name
    pub package: String,
    /// the package's inferred-geometry note, if any
    pub inferred: Option<String>,
    /// where the measurements come from
    pub source: String,
    /// test-article scale
    pub scale: f64,
    /// the dynamic model with its options
    pub model: Model,
    /// where the compared deceleration is read
    pub accel_at: AccelAt,
    /// the cases
    pub cases: Vec<CaseResult>,
    /// mean absolute errors
    pub summary: Vec<ErrorSummary>,
}

impl ValidationReport {
    /// Assemble a report from planned cases and their predictions.
    pub fn new(
        p: &Package,
        tests: &TestsFile,
        scale: f64,
        model: Model,
        cases: &[PlannedCase],
        preds: Vec<Result<Prediction, String>>,
    ) -> ValidationReport {
        let cases: Vec<CaseResult> = cases
            .iter()
            .zip(preds)
            .map(|(c, r)| CaseResult::new(c, r))
            .collect();
        ValidationReport {
            package: p.name.clone(),
            inferred: inferred_note(p),
            source: tests.source.clone(),
            scale,
            model,
            accel_at: AccelAt::Cg,
            summary: summarize(&cases),
            cases,
        }
    }
}

/// Run Table 1 (cases A, B, C, D1, D2 of `tests`) on the replica of `full` at the file's test
/// scale (0.25 by default), scale the results up and compare.
pub fn validate(
    full: &Package,
    tests: &TestsFile,
    model: Model,
) -> Result<ValidationReport, ValidationError> {
    let o = DropOptions {
        model,
        ..DropOptions::default()
    };
    validate_with(full, tests, &o)
}

/// [`validate`] with every drop option given (model, friction at the target, tolerances).
pub fn validate_with(
    full: &Package,
    tests: &TestsFile,
    o: &DropOptions,
) -> Result<ValidationReport, ValidationError> {
    validate_at(full, tests, o, AccelAt::Cg)
}

/// [`validate_with`], the compared deceleration read where `at` says.
pub fn validate_at(
    full: &Package,
    tests: &TestsFile,
    o: &DropOptions,
    at: AccelAt,
) -> Result<ValidationReport, ValidationError> {
    let cases = plan_cases(full, tests, &TABLE1_IDS)?;
    let s = tests.test_scale();
    let runner = Runner::with_options(full, cases.clone(), s, *o)?.reading_at(at);
    let preds = runner.predict_base();
    let mut r = ValidationReport::new(full, tests, s, o.model, &cases, preds);
    r.accel_at = at;
    Ok(r)
}

/// One row of the similitude check: a case and quantity, run at full size and at the test scale
/// scaled up.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimilitudeRow {
    /// case id
    pub id: String,
    /// the kind of test ("end drop", "slapdown" ...)
    pub test: String,
    /// quantity
    pub quantity: Quantity,
    /// full-size package run directly
    pub full_scale: Option<f64>,
    /// the replica run as tested, scaled up
    pub replica_scaled_up: Option<f64>,
    /// (replica scaled up - full scale) / full scale x 100: the effect of gravity, which does
    /// not scale (it is 1 g at both sizes, i.e. 1 g x s full-size equivalent at the replica)
    pub difference_percent: Option<f64>,
}

/// The similitude check of a package: every Table 1 case run at full size directly and at the
/// test scale s, scaled up (accelerations x s, crush / s, durations / s).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimilitudeReport {
    /// the package's name
    pub package: String,
    /// the test scale s
    pub scale: f64,
    /// the model
    pub model: Model,
    /// a case and quantity per row
    pub rows: Vec<SimilitudeRow>,
    /// the "geometry inferred" note of the package, if any
    pub inferred: Option<String>,
}

/// Full size run directly against the replica at scale s scaled up (paper section 5: the tests
/// were quarter scale). Without gravity during the event the two agree exactly; the difference
/// is the gravity effect.
pub fn similitude(
    full: &Package,
    tests: &TestsFile,
    model: Model,
) -> Result<SimilitudeReport, ValidationError> {
    let o = DropOptions {
        model,
        ..DropOptions::default()
    };
    similitude_with(full, tests, &o)
}

/// [`similitude`] with every drop option given.
pub fn similitude_with(
    full: &Package,
    tests: &TestsFile,
    o: &DropOptions,
) -> Result<SimilitudeReport, ValidationError> {
    similitude_at(full, tests, o, AccelAt::Cg)
}

/// [`similitude_with`], the deceleration read where `at` says.
pub fn similitude_at(
    full: &Package,
    tests: &TestsFile,
    o: &DropOptions,
    at: AccelAt,
) -> Result<SimilitudeReport, ValidationError> {
    let cases = plan_cases(full, tests, &TABLE1_IDS)?;
    let s = tests.test_scale();
    let rep = Runner::with_options(full, cases.clone(), s, *o)?
        .reading_at(at)
        .predict_base();
    let fs = Runner::with_options(full, cases.clone(), 1.0, *o)?
        .reading_at(at)
        .predict_base();
    let mut rows = Vec::new();
    for ((c, r), fl) in cases.iter().zip(&rep).zip(&fs) {
        for q in Quantity::ALL {
            let a = fl.as_ref().ok().map(|p| q.of(p));
            let b = r.as_ref().ok().map(|p| q.of(p));
            let d = match (a, b) {
                (Some(a), Some(b)) => Some(percent_error(b, a)),
                _ => None,
            };
            rows.push(SimilitudeRow {
                id: c.test.id.clone(),
                test: c.kind.describe().to_string(),
                quantity: q,
                full_scale: a,
                replica_scaled_up: b,
                difference_percent: d,
            });
        }
    }
    Ok(SimilitudeReport {
        package: full.name.clone(),
        scale: s,
        model: o.model,
        rows,
        inferred: inferred_note(full),
    })
}
