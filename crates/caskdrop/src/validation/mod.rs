//! Validation against drop tests and calibration of deck parameters (paper section 6, Table 1).
//!
//! Its files are private; what they offer is re-exported here:
//! * the tests file ([`TestsFile`]): the measured (and the paper's predicted) results of the
//!   quarter-scale 9 m drop tests, read from a JSON file such as `data/table1.json` (embedded as
//!   [`TABLE1_JSON`]);
//! * the runner ([`Runner`]): runs each test on the replica *as tested* (`Package::scaled(s)`,
//!   same drop height) and scales the results to full size (deceleration x s, crush / s,
//!   duration / s);
//! * the comparison ([`validate`], [`ValidationReport`], [`similitude`]): Table 1 side by side
//!   (caskdrop, the paper, measured, errors) and the full scale run directly against the
//!   scaled-up replica; `crate::report::validation` renders them;
//! * the calibration ([`calibrate`], [`ParamName`], [`cross_validate`]): a bounded
//!   Levenberg-Marquardt fit (private; its settings [`LmOptions`]) of named deck parameters to
//!   the measurements, and the calibrated deck written back with its comments
//!   ([`calibrated_deck`], by the deck's writer, [`crate::deck::DeckEdit`]).
//!
//! ```no_run
//! use caskdrop::validation::{validate, TestsFile};
//! let package = caskdrop::deck::builtin_example().unwrap();
//! let tests = TestsFile::builtin().unwrap();
//! let model = caskdrop::dynamics::Model::Paper { carry_spin: false };
//! let report = validate(&package, &tests, model).unwrap();
//! let table = caskdrop::report::validation::validation_table(&report, caskdrop::UnitSystem::Us);
//! println!("{}", table.to_text());
//! ```

mod calibrate;
mod cross;
mod deck_edit;
mod lm;
mod params;
mod report;
mod runner;
mod tests_file;

pub use calibrate::{
    apply, calibrate, fit_warnings, halton, residuals, sensitivity, start_points,
    CalibrationReport, CalibrationSpec, FittedParam, LmSummary, ResidualRow, Sensitivity,
    StartOutcome, Weights, PIN_ELASTICITY,
};
pub use cross::{
    cross_validate, default_fit, default_folds, loo_summary, parse_folds, CrossReport, FoldResult,
    Folds, LooSummary,
};
pub use deck_edit::calibrated_deck;
/// The solver's settings (the solver itself, a bounded Levenberg-Marquardt, is private).
pub use lm::LmOptions;
pub use params::{known_names, parse_tie, resolve, Param, ParamName, Target, Tie, TieSpec};
pub use report::{
    mean_abs_error, percent_error, similitude, similitude_at, similitude_with, summarize, validate,
    validate_at, validate_with, CaseResult, DecelBand, ErrorSummary, Quantity, SimilitudeReport,
    SimilitudeRow, ValidationReport,
};
pub use runner::{
    plan_cases, scale_up, AccelAt, PlannedCase, Prediction, Runner, CGOC_ANGLE_TOLERANCE_DEG,
};
pub use tests_file::{
    CaseKind, Quantities, Readings, TestCase, TestsFile, DEFAULT_TEST_SCALE, TABLE1_IDS,
    TABLE1_JSON, TABLE1_NAME,
};

use crate::crush::CrushError;
use serde::Serialize;

/// A setting of a validation or calibration run, as named in its errors (the CLI maps each to
/// its flag: the library never names a flag).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Setting {
    /// the parameters fitted ([`params::ParamName`])
    Fit,
    /// a tie between two parameters ([`params::TieSpec`])
    Tie,
    /// the quantity weights of the cost ([`calibrate::Weights`])
    Weights,
    /// where the compared deceleration is read ([`runner::AccelAt`])
    AccelAt,
    /// the starting factors of a fit
    Starts,
    /// the folds of a cross-validation ([`cross::parse_folds`])
    Folds,
}

impl std::fmt::Display for Setting {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(match self {
            Setting::Fit => "fitted parameters",
            Setting::Tie => "tie",
            Setting::Weights => "quantity weights",
            Setting::AccelAt => "deceleration reading point",
            Setting::Starts => "starting factors",
            Setting::Folds => "cross-validation folds",
        })
    }
}

/// Why a validation or a calibration could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValidationError {
    /// The tests file is not valid JSON of the expected shape.
    #[error("tests file {file}: {message}")]
    TestsFile {
        /// the file (or the built-in table's name)
        file: String,
        /// what is wrong
        message: String,
    },
    /// A case the run needs is not in the tests file.
    #[error("tests file {file}: case {id} ({what}) is missing; expected the cases {expected}")]
    MissingCase {
        /// the file
        file: String,
        /// the missing case's id
        id: String,
        /// what the case is
        what: String,
        /// the ids expected
        expected: String,
    },
    /// A case's drop angle does not fit the deck (e.g. a CG-over-corner test at an angle where
    /// the deck's CG is not over the corner, or a slapdown at a single-impact angle).
    #[error("case {id}: drop angle {theta_deg} deg does not fit the deck: {reason}")]
    AngleMismatch {
        /// case id
        id: String,
        /// the file's angle
        theta_deg: f64,
        /// why
        reason: String,
    },
    /// A parameter name is not one the calibration knows.
    #[error("unknown parameter '{name}': {hint}")]
    UnknownParameter {
        /// the name given
        name: String,
        /// the names that exist
        hint: String,
    },
    /// A parameter exists but cannot be fitted on this deck (e.g. a tabulated law).
    #[error("parameter '{name}': {reason}")]
    BadParameter {
        /// the parameter
        name: String,
        /// why
        reason: String,
    },
    /// A setting of the run (fitted parameters, ties, weights, ...) is malformed or
    /// inconsistent; the message names the setting, never a command-line flag (the CLI adds its
    /// flag name, see [`Setting`]).
    #[error("{setting} '{value}': {expected}")]
    BadOption {
        /// the setting
        setting: Setting,
        /// its value
        value: String,
        /// what was expected
        expected: String,
    },
    /// The static model failed for the deck.
    #[error(transparent)]
    Crush(#[from] CrushError),
    /// A drop failed at the starting point of a fit.
    #[error("case {id}: the drop failed: {message}")]
    DropFailed {
        /// case id
        id: String,
        /// the error
        message: String,
    },
    /// The fit did not converge.
    #[error("the fit did not converge after {iterations} iterations ({evaluations} model evaluations): {reason}; weighted cost {cost:.4e}")]
    NotConverged {
        /// iterations done
        iterations: usize,
        /// model evaluations
        evaluations: usize,
        /// why it stopped
        reason: String,
        /// final cost 1/2 sum r^2
        cost: f64,
    },
    /// A fitted parameter ended on its bound: the data push it out of its physical range.
    #[error("parameter {name} hit its {side} bound {bound} {unit} (fitted {value} {unit}): the measurements push it outside the range the fit allows; fix it or fit other parameters")]
    AtBound {
        /// the parameter
        name: String,
        /// "lower" or "upper"
        side: &'static str,
        /// the bound (display unit)
        bound: String,
        /// the fitted value (display unit)
        value: String,
        /// display unit
        unit: String,
    },
    /// The quantity weights of a calibration leave nothing to fit: all zero (every set of
    /// parameters then costs 0, and the first start "converges" wherever it is), or a weight that
    /// is negative or not finite.
    #[error("calibration weights decel {}, crush {}, duration {}: {reason}", .weights.decel, .weights.crush, .weights.duration)]
    BadWeights {
        /// the weights given
        weights: calibrate::Weights,
        /// what is wrong and what is expected
        reason: String,
    },
    /// The deck text could not be edited.
    #[error("cannot edit the deck: {0}")]
    DeckEdit(String),
}
