//! The library's commands: one function per subcommand of the CLI, from a typed spec to a typed
//! output that carries everything a renderer needs (the renderers are in [`crate::report`]; the
//! CLI parses its arguments into a spec, calls one command, renders and writes).
//!
//! ```
//! use caskdrop::commands::{self, DeckSource, DropSpec};
//! let out = commands::drop(&DropSpec::new(DeckSource::Builtin, 90.0)).unwrap();
//! assert!(out.response.outcome.finished());
//! ```

use crate::accelerogram::{
    analyze, compare_with_prediction, read_csv, AccelReport, Accelerogram, AccelerogramError,
    CompareError, TestComparison,
};
pub use crate::accelerogram::{AnalysisOptions, FilterSpec, ImportOptions};
use crate::crush::{drop_angle, CrushCurve, CrushError, CrushSettings};
use crate::deck::{
    builtin_example, load_deck, parse_deck, parse_design, read_deck_text, DeckError,
    HISTAR100_NAME, HISTAR100_TOML,
};
use crate::deck::{strengths_deck, DeckEditError};
pub use crate::design::{check_step, DesignSpec, DesignVerdict};
use crate::dynamics::{Model, Response};
use crate::package::{End, Package};
use crate::pipeline::{run_drop, DropError, DropOptions};
pub use crate::sizing::{
    BoundList, Margins, Objective, SizingError, SizingResult, SizingSpec, SpecItem, StrengthWindow,
    TieList, VaryList,
};
use crate::validation::calibrated_deck;
use crate::validation::TestsFile;
use crate::validation::{default_fit, default_folds};
use crate::validation::{similitude_at, validate_at};

// the types the specs and outputs of the validation commands are made of
pub use crate::validation::AccelAt;
pub use crate::validation::{CalibrationReport, CalibrationSpec, Weights};
pub use crate::validation::{CrossReport, Folds};
pub use crate::validation::{ParamName, TieSpec};
pub use crate::validation::{Setting, ValidationError};
pub use crate::validation::{SimilitudeReport, ValidationReport};
use std::path::PathBuf;

/// Replica scales a command accepts (model / full size): lengths s, masses s^3, inertia s^5.
pub const SCALE_RANGE: (f64, f64) = (1e-3, 10.0);

/// Why a command cannot run.
#[derive(Debug, thiserror::Error)]
pub enum CommandError {
    /// the deck is unreadable or invalid
    #[error(transparent)]
    Deck(#[from] DeckError),
    /// the static model failed (angle, geometry)
    #[error(transparent)]
    Crush(#[from] CrushError),
    /// the drop could not be run
    #[error(transparent)]
    Drop(#[from] DropError),
    /// the accelerogram could not be read or analysed
    #[error(transparent)]
    Accelerogram(#[from] AccelerogramError),
    /// the record and the prediction cannot be compared
    #[error(transparent)]
    Compare(#[from] CompareError),
    /// the design study cannot run
    #[error(transparent)]
    Design(#[from] crate::design::DesignError),
    /// the validation or calibration cannot run
    #[error(transparent)]
    Validation(#[from] ValidationError),
    /// the sizing cannot run
    #[error(transparent)]
    Sizing(#[from] SizingError),
    /// the sized deck's text could not be written (the deck's writer, [`crate::deck::DeckEdit`])
    #[error(transparent)]
    DeckEdit(#[from] DeckEditError),
    /// a check of the command's own result failed (a bug: please report it)
    #[error("internal: {0}")]
    Internal(String),
    /// the replica scale is outside [`SCALE_RANGE`]
    #[error("replica scale {0}: expected a number in [0.001, 10] (model / full size, e.g. 0.25 for quarter scale)")]
    Scale(f64),
}

/// Where a deck comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum DeckSource {
    /// the built-in HI-STAR 100-like example
    Builtin,
    /// a TOML file (its tabulated curves relative to its folder)
    File(PathBuf),
    /// TOML text, reported under `name` (tabulated curve files relative to the working folder)
    Text {
        /// the deck
        text: String,
        /// the name its errors and outputs give it
        name: String,
    },
}

/// A deck read and checked: its package (SI), its `[design]` table, its text and the name it is
/// reported under.
#[derive(Debug, Clone)]
pub struct Deck {
    /// the package
    pub package: Package,
    /// the design study's declaration (`[design]`; its defaults when the deck has none)
    pub design: DesignSpec,
    /// the deck's text, as read
    pub text: String,
    /// the file, or the name given with the text
    pub name: String,
}

impl DeckSource {
    /// The whole deck: package, `[design]` table, text and name.
    pub fn read(&self) -> Result<Deck, DeckError> {
        let (text, name, dir) = match self {
            DeckSource::Builtin => (HISTAR100_TOML.to_string(), HISTAR100_NAME.to_string(), None),
            DeckSource::File(p) => (read_deck_text(p)?, p.display().to_string(), p.parent()),
            DeckSource::Text { text, name } => (text.clone(), name.clone(), None),
        };
        Ok(Deck {
            package: parse_deck(&text, &name, dir)?,
            design: parse_design(&text, &name)?,
            text,
            name,
        })
    }

    /// The deck's text, as read, and the name it is reported under.
    pub fn text(&self) -> Result<(String, String), DeckError> {
        Ok(match self {
            DeckSource::Builtin => (HISTAR100_TOML.to_string(), HISTAR100_NAME.to_string()),
            DeckSource::File(p) => (read_deck_text(p)?, p.display().to_string()),
            DeckSource::Text { text, name } => (text.clone(), name.clone()),
        })
    }

    /// The checked package (SI) and the name it is reported under.
    pub fn load(&self) -> Result<(Package, String), DeckError> {
        Ok(match self {
            DeckSource::Builtin => (builtin_example()?, HISTAR100_NAME.to_string()),
            DeckSource::File(p) => (load_deck(p)?, p.display().to_string()),
            DeckSource::Text { text, name } => (parse_deck(text, name, None)?, name.clone()),
        })
    }

    /// The package at replica scale `scale` ([`Package::scaled`]; 1 is the deck as written).
    pub fn load_scaled(&self, scale: f64) -> Result<(Package, String), CommandError> {
        let (lo, hi) = SCALE_RANGE;
        if !(scale.is_finite() && (lo..=hi).contains(&scale)) {
            return Err(CommandError::Scale(scale));
        }
        let (p, name) = self.load()?;
        Ok((if scale == 1.0 { p } else { p.scaled(scale) }, name))
    }
}

/// `check`: a deck and the scale of its replica.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckSpec {
    /// the deck
    pub deck: DeckSource,
    /// replica scale (1: as written)
    pub scale: f64,
}

/// `check`'s output: the checked package, whose derived quantities (mass, radius of gyration,
/// L/k, CG-over-corner angle, available crush) [`crate::report::fd::check_tables`] shows.
#[derive(Debug, Clone)]
pub struct CheckOutput {
    /// the package (SI)
    pub package: Package,
    /// the deck's name
    pub source: String,
}

/// Read and check a deck ([`CheckSpec`]).
pub fn check(spec: &CheckSpec) -> Result<CheckOutput, CommandError> {
    let (package, source) = spec.deck.load_scaled(spec.scale)?;
    Ok(CheckOutput { package, source })
}

/// `fd`: the static F-d curve of one limiter at a drop angle (paper section 4).
#[derive(Debug, Clone, PartialEq)]
pub struct FdSpec {
    /// the deck
    pub deck: DeckSource,
    /// drop angle, deg (0 side, 90 end)
    pub theta_deg: f64,
    /// replica scale
    pub scale: f64,
    /// which limiter
    pub limiter: End,
    /// crush increments from 0 to the available crush
    pub steps: usize,
}

/// `fd`'s output: the package and the curve ([`crate::report::fd::fd_table`] tabulates it).
#[derive(Debug, Clone)]
pub struct FdOutput {
    /// the package (at the spec's scale)
    pub package: Package,
    /// the deck's name
    pub source: String,
    /// the limiter
    pub limiter: End,
    /// the F-d curve with its history (crush at each interface, areas per zone, energy)
    pub curve: CrushCurve,
}

/// The static F-d curve ([`FdSpec`]).
pub fn fd(spec: &FdSpec) -> Result<FdOutput, CommandError> {
    let theta = drop_angle(spec.theta_deg)?;
    let (package, source) = spec.deck.load_scaled(spec.scale)?;
    let settings = CrushSettings {
        steps: spec.steps,
        ..CrushSettings::default()
    };
    let curve = CrushCurve::compute(
        &package.limiter(spec.limiter).geometry,
        &package.materials,
        theta,
        settings,
    )?;
    Ok(FdOutput {
        package,
        source,
        limiter: spec.limiter,
        curve,
    })
}

/// `drop`: a 9 m drop at an angle (paper section 6).
#[derive(Debug, Clone, PartialEq)]
pub struct DropSpec {
    /// the deck
    pub deck: DeckSource,
    /// drop angle, deg (the top limiter strikes first)
    pub theta_deg: f64,
    /// replica scale
    pub scale: f64,
    /// the model with its options, the integrator and the F-d tables' settings
    pub options: DropOptions,
}

impl DropSpec {
    /// A full-size drop of the deck at `theta_deg` with the default options (planar model, no
    /// friction).
    pub fn new(deck: DeckSource, theta_deg: f64) -> DropSpec {
        DropSpec {
            deck,
            theta_deg,
            scale: 1.0,
            options: DropOptions::default(),
        }
    }
}

/// `drop`'s output: the package and the response (impacts, histories, energy, events), which
/// [`crate::report::drop`] tabulates.
#[derive(Debug, Clone)]
pub struct DropOutput {
    /// the package (at the spec's scale)
    pub package: Package,
    /// the deck's name
    pub source: String,
    /// the drop angle, deg
    pub theta_deg: f64,
    /// the model run
    pub model: Model,
    /// the response
    pub response: Response,
}

impl DropOutput {
    /// The drop's verdict against the deck's acceptance: it finished, no limiter bottomed out
    /// and every impact's peak deceleration (contact force over weight at the CG) is within the
    /// limit (paper section 2, objectives i and iii). A drop that did not finish passes nothing.
    pub fn passed(&self) -> bool {
        let r = &self.response;
        let limit = self.package.acceptance.peak_g;
        r.outcome.finished()
            && r.impacts
                .iter()
                .all(|i| i.bottoming.is_none() && i.peak_g <= limit)
    }
}

/// Run one drop ([`DropSpec`]).
pub fn drop(spec: &DropSpec) -> Result<DropOutput, CommandError> {
    let (package, source) = spec.deck.load_scaled(spec.scale)?;
    let (response, _) = run_drop(&package, spec.theta_deg, &spec.options)?;
    Ok(DropOutput {
        package,
        source,
        theta_deg: spec.theta_deg,
        model: spec.options.model,
        response,
    })
}

/// `accel` (and the record half of `compare`): an accelerogram file, how to read it and how to
/// filter and scale it.
#[derive(Debug, Clone)]
pub struct AccelSpec {
    /// the CSV record
    pub record: PathBuf,
    /// units and sensor positions where the header does not give them
    pub import: ImportOptions,
    /// filter, scale, drop height, gravity
    pub analysis: AnalysisOptions,
}

/// `accel`'s output: the report (metrics as tested and at full size, velocity check, CG fit,
/// warnings) and the filtered record, which [`crate::report::accel`] shows and plots.
#[derive(Debug, Clone)]
pub struct AccelOutput {
    /// the analysis
    pub report: AccelReport,
    /// the channels filtered (and the CG fit), as tested
    pub filtered: Accelerogram,
}

/// Read, filter and analyse an accelerogram ([`AccelSpec`]).
pub fn accel(spec: &AccelSpec) -> Result<AccelOutput, CommandError> {
    let rec = read_csv(&spec.record, &spec.import)?;
    let (report, filtered) = analyze(&rec, &spec.analysis)?;
    Ok(AccelOutput { report, filtered })
}

/// `compare`: a record against the prediction of the same case.
#[derive(Debug, Clone)]
pub struct CompareSpec {
    /// the record and its analysis (its scale is the test article's)
    pub record: AccelSpec,
    /// the deck of the full-size package
    pub deck: DeckSource,
    /// the test's drop angle, deg
    pub theta_deg: f64,
    /// the channel compared (None: the CG fit when positions are known, else the first)
    pub channel: Option<String>,
    /// the model and its options
    pub options: DropOptions,
}

/// `compare`'s output: the full-size package, the drop of the article as tested and the
/// comparison (metrics, curve measure, both histories at full size), which
/// [`crate::report::compare`] shows and plots.
#[derive(Debug, Clone)]
pub struct CompareOutput {
    /// the full-size package of the deck
    pub package: Package,
    /// the drop angle, deg
    pub theta_deg: f64,
    /// the model run
    pub model: Model,
    /// the article's drop, as tested (the record's scale, the record's drop height if given,
    /// else the deck's)
    pub response: Response,
    /// measured against predicted
    pub comparison: TestComparison,
}

/// Compare a record with the prediction ([`CompareSpec`]): the replica at the record's scale
/// dropped from the record's height (the deck's when the spec gives none).
pub fn compare(spec: &CompareSpec) -> Result<CompareOutput, CommandError> {
    let rec = read_csv(&spec.record.record, &spec.record.import)?;
    let (full, _) = spec.deck.load()?;
    let mut opts = spec.record.analysis.clone();
    let mut tested = if opts.scale == 1.0 {
        full.clone()
    } else {
        full.scaled(opts.scale)
    };
    if let Some(h) = opts.drop_height {
        tested.drop_height = h;
    }
    opts.drop_height = Some(tested.drop_height);
    let (response, _) = run_drop(&tested, spec.theta_deg, &spec.options)?;
    let comparison = compare_with_prediction(&rec, &opts, spec.channel.as_deref(), &response)?;
    Ok(CompareOutput {
        package: full,
        theta_deg: spec.theta_deg,
        model: spec.options.model,
        response,
        comparison,
    })
}

/// A stage of a long command, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// the interpenetration areas and F-d curves, once per geometry (no count)
    Areas,
    /// the envelope's drops (the total is the most it may run)
    Envelope,
    /// the Monte Carlo samples
    MonteCarlo,
}

/// What a long command reports as it runs (every method does nothing by default).
pub trait Progress: Sync {
    /// A stage begins, with the amount of work it has (0 when unknown).
    fn begin(&self, _stage: Stage, _total: usize) {}
    /// `n` more units of the current stage are done.
    fn advance(&self, _n: usize) {}
    /// The current stage is over.
    fn end(&self) {}
}

/// No progress display.
pub struct Silent;

impl Progress for Silent {}

/// `design`: the design study of a deck (paper section 2, step 6).
#[derive(Debug, Clone)]
pub struct DesignRun {
    /// the deck (its package and `[design]` table)
    pub deck: DeckSource,
    /// sweep step of the drop angle, deg (must divide 90)
    pub theta_step_deg: f64,
    /// Monte Carlo samples, if any, and their seed
    pub monte_carlo: Option<(usize, u64)>,
    /// the model and its options
    pub options: DropOptions,
    /// the unit system of the verdict's texts
    pub units: crate::units::UnitSystem,
    /// also compute what the HTML report draws: the key-angle F-d curves (the governing drops
    /// are run anyway, for the attachment demand)
    pub report_data: bool,
}

/// `design`'s output: everything the design tables, the verdict and the HTML report show,
/// computed once.
#[derive(Debug, Clone)]
pub struct DesignOutput {
    /// the deck read
    pub deck: Deck,
    /// the study (cases, angles, cached curves)
    pub study: crate::design::Study,
    /// its envelope
    pub envelope: crate::design::Envelope,
    /// the governing drops with their histories and attachment demand
    pub governing: Vec<crate::design::GoverningRun>,
    /// the attachment demand by governing point
    pub attachment: Vec<(usize, Vec<crate::design::AttachmentDemand>)>,
    /// the verdict by criterion
    pub verdict: crate::design::DesignVerdict,
    /// the Monte Carlo study, if asked
    pub monte_carlo: Option<crate::design::McResult>,
    /// the key-angle F-d curves, if asked ([`DesignRun::report_data`])
    pub key_curves: Option<crate::design::KeyCurves>,
    /// envelope drops run (design points and the slapdown-critical search)
    pub drops_run: usize,
}

/// Run a design study ([`DesignRun`]), reporting progress to `progress`.
pub fn design(run: &DesignRun, progress: &dyn Progress) -> Result<DesignOutput, CommandError> {
    use crate::design::{
        attachment_of, check_step, check_study, design_verdict, governing_runs, key_curves, Study,
    };
    use std::sync::atomic::{AtomicUsize, Ordering};
    let deck = run.deck.read()?;
    check_step(run.theta_step_deg)?;
    check_study(&deck.package, &deck.design, run.theta_step_deg)?;
    progress.begin(Stage::Areas, 0);
    let study = Study::new(&deck.package, &deck.design, run.theta_step_deg, run.options)?;
    progress.end();
    progress.begin(Stage::Envelope, study.planned_drops());
    let drops = AtomicUsize::new(0);
    let envelope = study.envelope(&|n| {
        drops.fetch_add(n, Ordering::Relaxed);
        progress.advance(n)
    });
    progress.end();
    let monte_carlo = match run.monte_carlo {
        Some((n, seed)) => {
            progress.begin(Stage::MonteCarlo, n);
            let r = study.monte_carlo(n, seed, &|k| progress.advance(k))?;
            progress.end();
            Some(r)
        }
        None => None,
    };
    let governing = governing_runs(&study, &envelope)?;
    let attachment = attachment_of(&governing);
    let verdict = design_verdict(&study, &envelope, &attachment, run.units);
    let key_curves = if run.report_data {
        Some(key_curves(&study)?)
    } else {
        None
    };
    Ok(DesignOutput {
        deck,
        study,
        envelope,
        governing,
        attachment,
        verdict,
        monte_carlo,
        key_curves,
        drops_run: drops.into_inner(),
    })
}

/// Where the measured drop tests come from.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum TestsSource {
    /// Table 1 of the paper (the quarter-scale tests, built in)
    #[default]
    Builtin,
    /// a JSON file like `data/table1.json`
    File(PathBuf),
}

impl TestsSource {
    /// The tests file read and checked.
    pub fn read(&self) -> Result<TestsFile, ValidationError> {
        match self {
            TestsSource::Builtin => TestsFile::builtin(),
            TestsSource::File(p) => TestsFile::load(p),
        }
    }
}

/// `validate`: a deck against the measured drop tests (Table 1, paper section 5).
#[derive(Debug, Clone)]
pub struct ValidateSpec {
    /// the deck (the full-size package; the tests are run on its replica at the tests' scale)
    pub deck: DeckSource,
    /// the measured tests
    pub tests: TestsSource,
    /// the model and its options
    pub options: DropOptions,
    /// where the compared deceleration is read
    pub accel_at: AccelAt,
    /// also run every test at full size, against the replica scaled up (the effect of gravity)
    pub similitude: bool,
}

impl ValidateSpec {
    /// The built-in tests, the CG's deceleration, no similitude check.
    pub fn new(deck: DeckSource, options: DropOptions) -> ValidateSpec {
        ValidateSpec {
            deck,
            tests: TestsSource::Builtin,
            options,
            accel_at: AccelAt::Cg,
            similitude: false,
        }
    }
}

/// `validate`'s output: predicted against measured, case by case, and the similitude check if
/// asked ([`crate::report::validation`] renders them).
#[derive(Debug, Clone)]
pub struct ValidateOutput {
    /// the deck's name
    pub source: String,
    /// Table 1 side by side
    pub report: ValidationReport,
    /// full size against the replica scaled up, if asked
    pub similitude: Option<SimilitudeReport>,
}

/// Run the measured tests on a deck ([`ValidateSpec`]).
pub fn validate(spec: &ValidateSpec) -> Result<ValidateOutput, CommandError> {
    let (p, source) = spec.deck.load()?;
    let tests = spec.tests.read()?;
    let report = validate_at(&p, &tests, &spec.options, spec.accel_at)?;
    let similitude = if spec.similitude {
        Some(similitude_at(&p, &tests, &spec.options, spec.accel_at)?)
    } else {
        None
    };
    Ok(ValidateOutput {
        source,
        report,
        similitude,
    })
}

/// `validate` with cross-validation: the calibration fitted on each fold of the cases, the
/// held-out cases predicted.
#[derive(Debug, Clone)]
pub struct CrossSpec {
    /// the deck
    pub deck: DeckSource,
    /// the measured tests
    pub tests: TestsSource,
    /// the fitted cases of each fold (None: leave one case out, then A+C)
    pub folds: Option<Vec<Vec<String>>>,
    /// the calibration run on each fold; an empty `fit` fits every zone's crush strength and
    /// the rate constant b
    pub calibration: CalibrationSpec,
}

/// The cross-validation's output.
#[derive(Debug, Clone)]
pub struct CrossOutput {
    /// the deck's name
    pub source: String,
    /// the parameters fitted on each fold
    pub fit: Vec<ParamName>,
    /// every fold, fitted and held-out errors, and the leave-one-out summary
    pub report: CrossReport,
}

/// Cross-validate a deck's calibration ([`CrossSpec`]).
pub fn cross_validate(spec: &CrossSpec) -> Result<CrossOutput, CommandError> {
    let (p, source) = spec.deck.load()?;
    let tests = spec.tests.read()?;
    let folds = spec.folds.clone().unwrap_or_else(default_folds);
    let mut calibration = spec.calibration.clone();
    if calibration.fit.is_empty() {
        calibration.fit = default_fit(&p);
    }
    let report = crate::validation::cross_validate(&p, &tests, &calibration, &folds)?;
    Ok(CrossOutput {
        source,
        fit: calibration.fit,
        report,
    })
}

/// `calibrate`: fit deck parameters to the measured tests.
#[derive(Debug, Clone)]
pub struct CalibrateSpec {
    /// the deck whose parameters are fitted
    pub deck: DeckSource,
    /// the measured tests
    pub tests: TestsSource,
    /// what is fitted, to which cases, with which weights and model
    pub calibration: CalibrationSpec,
    /// write the calibrated deck's text: the lines of its header that say how it was made (the
    /// fitted values are added), and the folder it will be read from (relative curve files)
    pub write_deck: Option<DeckHeader>,
}

/// The provenance of a written deck: the header lines the caller gives (the command line,
/// how to check it), and the folder the deck will be read from.
#[derive(Debug, Clone, Default)]
pub struct DeckHeader {
    /// the header's first lines
    pub lines: Vec<String>,
    /// the folder the written deck's relative paths are read from (None: the working folder)
    pub dir: Option<PathBuf>,
}

/// `calibrate`'s output.
#[derive(Debug, Clone)]
pub struct CalibrateOutput {
    /// the deck's name
    pub source: String,
    /// the fit: values, intervals, residuals, sensitivities, Table 1 before and after
    pub report: CalibrationReport,
    /// why the fit is rejected (not converged, a parameter at a bound), if it is
    pub rejected: Option<String>,
    /// the calibrated deck (comments and layout kept, under its header), checked to parse
    /// back to the fitted values; None when not asked or the fit is rejected
    pub deck_text: Option<String>,
}

/// Fit a deck's parameters ([`CalibrateSpec`]).
pub fn calibrate(spec: &CalibrateSpec) -> Result<CalibrateOutput, CommandError> {
    let deck = spec.deck.read()?;
    let tests = spec.tests.read()?;
    let report = crate::validation::calibrate(&deck.package, &tests, &spec.calibration)?;
    let rejected = report.check().err().map(|e| e.to_string());
    let deck_text = match (&spec.write_deck, &rejected) {
        (Some(h), None) => Some(calibrated_text(&deck, &report, h)?),
        _ => None,
    };
    Ok(CalibrateOutput {
        source: deck.name,
        report,
        rejected,
        deck_text,
    })
}

/// The calibrated deck: the input's text with the fitted values under the header, parsed back
/// to check that it carries them.
fn calibrated_text(
    deck: &Deck,
    rep: &CalibrationReport,
    h: &DeckHeader,
) -> Result<String, CommandError> {
    let mut header = h.lines.clone();
    header.push("Fitted values (the rest of the deck is unchanged):".to_string());
    for q in &rep.params {
        header.push(format!(
            "  {} = {:.6} {} (start {:.6})",
            q.name, q.value, q.unit, q.initial
        ));
    }
    for (fo, le, r) in &rep.ties {
        header.push(format!("  {fo} tied to {le} (ratio {r:.6})"));
    }
    let text = calibrated_deck(&deck.text, &rep.values, &header)?;
    let back = parse_deck(&text, &deck.name, h.dir.as_deref())?;
    for (q, v) in &rep.values {
        let got = q.get(&back);
        if (got - v).abs() > 1e-5 * v.abs() {
            return Err(CommandError::Internal(format!(
                "the written deck has {} = {got}, the fit {v}",
                q.name
            )));
        }
    }
    Ok(text)
}

/// `size`: the zone crush strengths that pass every criterion of the design study.
#[derive(Debug, Clone)]
pub struct SizeSpec {
    /// the deck (its package and `[design]` table)
    pub deck: DeckSource,
    /// sweep step of the full study's drop angle, deg (must divide 90)
    pub theta_step_deg: f64,
    /// size on these sweep angles only, deg (None: every angle of the study)
    pub angles: Option<Vec<f64>>,
    /// the model and its options
    pub options: DropOptions,
    /// what varies, within which bounds and ties, with which margins, to what end; an empty
    /// `vary` varies every zone
    pub sizing: SizingSpec,
    /// write the sized deck's text (when the sizing is feasible) under this header
    pub write_deck: Option<DeckHeader>,
}

/// `size`'s output.
#[derive(Debug, Clone)]
pub struct SizeOutput {
    /// the deck's name
    pub source: String,
    /// the package as given
    pub package: Package,
    /// the sizing: strengths before and after, the envelope before and after, sensitivities,
    /// the binding criteria when infeasible
    pub result: SizingResult,
    /// the sized deck (comments kept, a header naming the result), checked to parse back to
    /// the sized strengths; None when not asked or infeasible
    pub deck_text: Option<String>,
    /// wall time of the areas and curves (computed once), s
    pub areas_seconds: f64,
    /// wall time in all, s
    pub total_seconds: f64,
}

/// Size a deck's crush strengths ([`SizeSpec`]); `progress` hears each round's news.
pub fn size(spec: &SizeSpec, progress: &(dyn Fn(&str) + Sync)) -> Result<SizeOutput, CommandError> {
    use crate::design::{check_step, check_study, Study};
    use crate::sizing::{zone_strengths, SizingError, SpecItem};
    let deck = spec.deck.read()?;
    let start = std::time::Instant::now();
    check_step(spec.theta_step_deg)?;
    check_study(&deck.package, &deck.design, spec.theta_step_deg)?;
    let mut study = Study::new(
        &deck.package,
        &deck.design,
        spec.theta_step_deg,
        spec.options,
    )?;
    if let Some(degs) = &spec.angles {
        study = study.only_angles(degs).map_err(|e| SizingError::Spec {
            item: SpecItem::Angles,
            message: e.to_string(),
        })?;
    }
    let areas_seconds = start.elapsed().as_secs_f64();
    let mut sizing = spec.sizing.clone();
    if sizing.vary.is_empty() {
        sizing.vary = zone_strengths(&deck.package)
            .into_iter()
            .map(|(z, _)| z)
            .collect();
    }
    let result = crate::sizing::size(&study, &sizing, progress)?;
    let total_seconds = start.elapsed().as_secs_f64();
    let deck_text = match &spec.write_deck {
        Some(h) if result.feasible => {
            Some(sized_deck_text(&deck.text, &deck.name, &study, &result, h)?)
        }
        _ => None,
    };
    Ok(SizeOutput {
        source: deck.name,
        package: deck.package,
        result,
        deck_text,
        areas_seconds,
        total_seconds,
    })
}

/// The sized deck: the deck's `text` (named `name`) with the sized strengths of `r` under a
/// header of `h`'s lines and the result (SI and US customary), parsed back (relative paths from
/// `h.dir`) to check that it carries them; `study` is the study `r` sized (its package may be
/// a replica: the deck is written as given, at full size).
pub fn sized_deck_text(
    text: &str,
    name: &str,
    study: &crate::design::Study,
    r: &SizingResult,
    h: &DeckHeader,
) -> Result<String, CommandError> {
    use crate::sizing::{with_strengths, zone_strengths};
    use crate::units::{Shown, UnitSystem};
    let a = &r.after;
    let at = |g: &Option<crate::sizing::GoverningDrop>| {
        g.as_ref().map_or("-".to_string(), |d| {
            format!(
                "{} deg, {}",
                crate::design::short_number(d.theta_deg),
                d.case_label
            )
        })
    };
    let mut header = h.lines.clone();
    header.push(format!("Sized from {name}: {}", r.objective.describe()));
    header.push(format!(
        "Full study at the sized strengths: peak g {:.2} g at {} (limit {:.1} g), deepest crush {:.1} % of the available at {}; design verdict {}",
        a.peak_g,
        at(&a.peak_g_at),
        study.package.acceptance.peak_g,
        100.0 * a.crush_ratio,
        at(&a.crush_at),
        if a.pass { "PASS" } else { "FAIL" }
    ));
    header.push("Sized values (the rest of the deck is unchanged):".to_string());
    for z in &r.zones {
        header.push(format!(
            "  zone.{} = {} = {} (was {} = {})",
            z.zone,
            UnitSystem::Us.show(Shown::Pressure, z.after),
            UnitSystem::Si.show(Shown::Pressure, z.after),
            UnitSystem::Us.show(Shown::Pressure, z.before),
            UnitSystem::Si.show(Shown::Pressure, z.before)
        ));
    }
    let text = strengths_deck(text, &r.strengths(), &header)?;
    let back = parse_deck(&text, name, h.dir.as_deref())?;
    // the deck as written is at scale 1; the study's package may be a replica
    let want = with_strengths(&back, &r.strengths());
    for ((z, got), (_, w)) in zone_strengths(&back).iter().zip(zone_strengths(&want)) {
        if (got - w).abs() > 1e-6 * w {
            return Err(CommandError::Internal(format!(
                "the written deck has zone {z} = {got} Pa, the sizing {w} Pa"
            )));
        }
    }
    Ok(text)
}

/// `report`: the design study with everything the self-contained HTML report shows.
#[derive(Debug, Clone)]
pub struct ReportRun {
    /// the design study (its key-angle curves are always computed)
    pub design: DesignRun,
}

/// `report`'s output: the design study, the validation against Table 1 and the strength
/// window, each computed once ([`crate::report::html::report_html`] renders them).
#[derive(Debug, Clone)]
pub struct ReportOutput {
    /// the design study with its key-angle curves and governing histories
    pub design: DesignOutput,
    /// Table 1 against this deck, or why there is none (the tests need the deck's geometry to
    /// fit their angles)
    pub validation: Result<ValidationReport, String>,
    /// the strength window: a common factor on every zone's strength, on the same study (the
    /// special angles and every 5 deg, each distinct case once)
    pub window: StrengthWindow,
}

/// Run the study, Table 1 and the strength window for the report ([`ReportRun`]).
pub fn report(run: &ReportRun, progress: &dyn Progress) -> Result<ReportOutput, CommandError> {
    let mut d = run.design.clone();
    d.report_data = true;
    let design = design(&d, progress)?;
    let validation = TestsFile::builtin()
        .and_then(|tests| {
            crate::validation::validate_with(&design.deck.package, &tests, &d.options)
        })
        .map_err(|e| e.to_string());
    let window = crate::sizing::strength_window(
        &design.study,
        &crate::sizing::default_factors(),
        crate::sizing::Margins::default(),
        5f64.max(design.study.theta_step_deg),
    )?;
    Ok(ReportOutput {
        design,
        validation,
        window,
    })
}
