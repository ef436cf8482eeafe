//! Cross-validation (issue 13): the calibration of [`super::calibrate`] fitted on a subset of
//! the drop tests and judged on the tests it was not fitted to.
//!
//! A fold fits the parameters on its cases (the same fit, weights, starts and solver as
//! `calibrate`) and then runs every case of Table 1 with the fitted deck: the errors of the
//! cases it was not fitted to are predictive, the others fitted. The default folds are
//! leave-one-out over the five cases (A, B, C, D1, D2; D1 and D2 are the two impacts of one
//! slapdown drop, so leaving one out still fits the other) and the paper's own question, A + C
//! (the end and the side drop) -> B, D1, D2. The leave-one-out summary takes each case's error
//! from the fold that held it out:
//!
//! ```text
//!   LOO mean |e|_q = 1/n sum_cases |e_q(case | fitted on the others)|
//! ```

use super::calibrate::{calibrate, CalibrationSpec, FittedParam};
use super::report::{CaseResult, Quantity};
use super::tests_file::{TestsFile, TABLE1_IDS};
use super::ValidationError;
use crate::package::Package;
use serde::Serialize;

/// The deceleration convention, on every table with a deceleration.
/// The default fitted parameters of a cross-validation: every zone's crush strength and each
/// material's dynamic slope b (strengths and the dynamic multiplier fitted, lock-up from the
/// material data), e.g. `zone.E, zone.K, zone.S, dynamic.b`.
pub fn default_fit(p: &Package) -> Vec<super::params::ParamName> {
    let mut names: Vec<String> = Vec::new();
    for l in &p.limiters {
        for z in &l.geometry.zones.zones {
            let n = format!("zone.{}", z.name);
            if !names.contains(&n) {
                names.push(n);
            }
        }
    }
    names.push("dynamic.b".into());
    // zone names are deck names (no spaces, commas or '='), so each is a parameter name
    names.iter().filter_map(|n| n.parse().ok()).collect()
}

/// The default folds: leave each Table 1 case out, then A + C (fitted) -> B, D1, D2.
pub fn default_folds() -> Vec<Vec<String>> {
    let mut folds: Vec<Vec<String>> = TABLE1_IDS
        .iter()
        .map(|out| {
            TABLE1_IDS
                .iter()
                .filter(|id| *id != out)
                .map(|s| s.to_string())
                .collect()
        })
        .collect();
    folds.push(vec!["A".into(), "C".into()]);
    folds
}

/// The folds of a cross-validation: the fitted cases of each fold (`A+C,A+B+C`), read by
/// [`parse_folds`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Folds(pub Vec<Vec<String>>);

impl std::str::FromStr for Folds {
    type Err = ValidationError;
    fn from_str(s: &str) -> Result<Folds, ValidationError> {
        parse_folds(s).map(Folds)
    }
}

/// Parse folds written `A+C,A+B+C` (the fitted cases of each fold joined by `+`, folds by `,`):
/// each a non-empty subset of Table 1's ids, named once, not all of them (a fold must hold a
/// case out).
pub fn parse_folds(text: &str) -> Result<Vec<Vec<String>>, ValidationError> {
    let bad = |v: &str, why: String| ValidationError::BadOption {
        setting: super::Setting::Folds,
        value: v.to_string(),
        expected: why,
    };
    let mut folds = Vec::new();
    for f in text.split(',').map(str::trim).filter(|f| !f.is_empty()) {
        let ids: Vec<String> = f.split('+').map(|s| s.trim().to_string()).collect();
        for (i, id) in ids.iter().enumerate() {
            if !TABLE1_IDS.contains(&id.as_str()) {
                return Err(bad(
                    f,
                    format!(
                        "case '{id}' is not one of Table 1's {}; write a fold as its fitted cases joined by '+', e.g. A+C",
                        TABLE1_IDS.join(", ")
                    ),
                ));
            }
            if ids[..i].contains(id) {
                return Err(bad(f, format!("case {id} named twice in one fold")));
            }
        }
        if ids.len() == TABLE1_IDS.len() {
            return Err(bad(
                f,
                "a fold fitted on every case predicts none; leave at least one case out".into(),
            ));
        }
        folds.push(ids);
    }
    if folds.is_empty() {
        return Err(bad(text, "at least one fold, e.g. A+C or A+B+C,A+C".into()));
    }
    Ok(folds)
}

/// One fold: what it was fitted on, the fitted values, and every case run with them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FoldResult {
    /// fitted case ids
    pub fitted: Vec<String>,
    /// held-out case ids
    pub held_out: Vec<String>,
    /// fitted parameters (None when the fit failed)
    pub params: Vec<FittedParam>,
    /// why the fit is not to be trusted or failed: did not converge, on a bound, or the error
    /// (None: converged inside its bounds)
    pub problem: Option<String>,
    /// every Table 1 case run with the fitted deck (empty when the fit failed)
    pub cases: Vec<CaseResult>,
    /// the calibration's warnings (values outside their physical range, values the fitted
    /// cases do not determine)
    pub warnings: Vec<String>,
}

impl FoldResult {
    /// The fold's label, e.g. `A+C -> B, D1, D2`.
    pub fn label(&self) -> String {
        format!("{} -> {}", self.fitted.join("+"), self.held_out.join(", "))
    }
    /// Mean over the cases of `ids` of their mean |error| (%) in quantity `q` (None when no
    /// case of them ran).
    pub fn mean_abs(&self, ids: &[String], q: Quantity) -> Option<f64> {
        let per: Vec<f64> = self
            .cases
            .iter()
            .filter(|c| ids.contains(&c.id))
            .filter_map(|c| case_mae(c, q))
            .collect();
        (!per.is_empty()).then(|| per.iter().sum::<f64>() / per.len() as f64)
    }
}

/// Mean |error| (%) of one case in one quantity over its readings (None when the run failed).
fn case_mae(c: &CaseResult, q: Quantity) -> Option<f64> {
    let e = c.caskdrop_errors(q);
    (!e.is_empty()).then(|| e.iter().map(|x| x.abs()).sum::<f64>() / e.len() as f64)
}

/// The leave-one-out summary of one quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LooSummary {
    /// the quantity
    pub quantity: Quantity,
    /// mean over cases of |error| when the case was held out (%)
    pub predictive: Option<f64>,
    /// number of cases in it
    pub predictive_cases: usize,
    /// mean over the leave-one-out folds of the fitted cases' mean |error| (%)
    pub fitted: Option<f64>,
    /// the paper's mean |error| over the same cases (%)
    pub paper: Option<f64>,
}

/// A cross-validation: the folds and, when every case was held out once by a leave-one-out
/// fold, the leave-one-out summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossReport {
    /// package name
    pub package: String,
    /// strain measure of the deck
    pub strain: crate::crush::StrainMeasure,
    /// fitted parameter names
    pub fit: Vec<String>,
    /// the folds in the order given
    pub folds: Vec<FoldResult>,
    /// leave-one-out summary per quantity (empty when the folds hold no leave-one-out set)
    pub loo: Vec<LooSummary>,
}

/// Fit `spec` (its `cases` ignored) on each fold of `folds` and run every Table 1 case of
/// `tests` with each fit. A fold whose fit fails is reported with its error, not dropped.
pub fn cross_validate(
    full: &Package,
    tests: &TestsFile,
    spec: &CalibrationSpec,
    folds: &[Vec<String>],
) -> Result<CrossReport, ValidationError> {
    // the parameters and the cases must resolve before hours of fitting
    let all: Vec<&str> = TABLE1_IDS.to_vec();
    super::runner::plan_cases(full, tests, &all)?;
    let mut out = Vec::new();
    for fitted in folds {
        let held_out: Vec<String> = TABLE1_IDS
            .iter()
            .filter(|id| !fitted.iter().any(|f| f == *id))
            .map(|s| s.to_string())
            .collect();
        let s = CalibrationSpec {
            cases: fitted.clone(),
            ..spec.clone()
        };
        let fold = match calibrate(full, tests, &s) {
            Ok(rep) => FoldResult {
                fitted: fitted.clone(),
                held_out,
                problem: rep.check().err().map(|e| e.to_string()),
                params: rep.params,
                cases: rep.after.cases,
                warnings: rep.warnings,
            },
            Err(e @ ValidationError::UnknownParameter { .. })
            | Err(e @ ValidationError::BadParameter { .. })
            | Err(e @ ValidationError::BadOption { .. })
            | Err(e @ ValidationError::BadWeights { .. }) => return Err(e),
            Err(e) => FoldResult {
                fitted: fitted.clone(),
                held_out,
                params: Vec::new(),
                problem: Some(e.to_string()),
                cases: Vec::new(),
                warnings: Vec::new(),
            },
        };
        out.push(fold);
    }
    let loo = loo_summary(&out);
    Ok(CrossReport {
        package: full.name.clone(),
        strain: full.limiters[0].geometry.strain,
        fit: spec.fit.iter().map(|n| n.to_string()).collect(),
        folds: out,
        loo,
    })
}

/// The leave-one-out summary: for every Table 1 case the fold that holds out that case alone;
/// empty unless each case has one.
pub fn loo_summary(folds: &[FoldResult]) -> Vec<LooSummary> {
    let loo: Vec<(&str, &FoldResult)> = TABLE1_IDS
        .iter()
        .filter_map(|id| {
            folds
                .iter()
                .find(|f| f.held_out.len() == 1 && f.held_out[0] == *id)
                .map(|f| (*id, f))
        })
        .collect();
    if loo.len() != TABLE1_IDS.len() {
        return Vec::new();
    }
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    Quantity::ALL
        .iter()
        .map(|&q| {
            let pred: Vec<f64> = loo
                .iter()
                .filter_map(|(id, f)| f.cases.iter().find(|c| c.id == *id))
                .filter_map(|c| case_mae(c, q))
                .collect();
            let fit: Vec<f64> = loo
                .iter()
                .filter_map(|(_, f)| f.mean_abs(&f.fitted, q))
                .collect();
            let paper: Vec<f64> = loo
                .iter()
                .filter_map(|(id, f)| f.cases.iter().find(|c| c.id == *id))
                .filter_map(|c| {
                    let e = c.paper_errors(q);
                    (!e.is_empty()).then(|| e.iter().map(|x| x.abs()).sum::<f64>() / e.len() as f64)
                })
                .collect();
            LooSummary {
                quantity: q,
                predictive: mean(&pred),
                predictive_cases: pred.len(),
                fitted: mean(&fit),
                paper: mean(&paper),
            }
        })
        .collect()
}

impl CrossReport {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_folds_are_leave_one_out_and_a_plus_c() {
        let f = default_folds();
        assert_eq!(f.len(), 6);
        for (i, id) in TABLE1_IDS.iter().enumerate() {
            assert_eq!(f[i].len(), 4);
            assert!(!f[i].iter().any(|x| x == id));
        }
        assert_eq!(f[5], vec!["A".to_string(), "C".to_string()]);
    }

    #[test]
    fn folds_parse_and_refuse_what_predicts_nothing() {
        assert_eq!(
            parse_folds("A+C, A+B+C").unwrap(),
            vec![vec!["A", "C"], vec!["A", "B", "C"]]
                .into_iter()
                .map(|v| v.into_iter().map(String::from).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        );
        for bad in ["A+E", "A+A", "A+B+C+D1+D2", ""] {
            let e = parse_folds(bad).expect_err(bad).to_string();
            assert!(e.contains("folds"), "{bad}: {e}");
        }
    }
}
