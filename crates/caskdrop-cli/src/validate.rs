//! `caskdrop validate` and `caskdrop calibrate`: argument parsing and output only; the work is
//! `caskdrop::validation`.

use crate::output::{self, status, FileOut, OutDir, Plan, Printer};
use crate::{ModelFlags, Outcome};
use anyhow::{bail, Result};
use caskdrop::commands::{
    self, AccelAt, CalibrateSpec, CalibrationSpec, CrossSpec, DeckHeader, DeckSource, Folds,
    ParamName, TestsSource, TieSpec, ValidateSpec, Weights,
};
use caskdrop::report::calibration::{calibration_json, calibration_tables};
use caskdrop::report::model_text;
use caskdrop::report::validation::{
    band_table, cross_cases_table, cross_folds_table, cross_json, cross_loo_table, cross_tables,
    similitude_table, validation_json, validation_markdown, validation_table,
};
use caskdrop::{DropOptions, Model, UnitSystem};
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// Where the compared deceleration is read.
#[derive(Clone, Copy, ValueEnum)]
pub enum AccelAtArg {
    /// the CG
    Cg,
    /// the end of the limiter crushing in the impact
    ImpactEnd,
}

impl From<AccelAtArg> for AccelAt {
    fn from(a: AccelAtArg) -> Self {
        match a {
            AccelAtArg::Cg => AccelAt::Cg,
            AccelAtArg::ImpactEnd => AccelAt::ImpactEnd,
        }
    }
}

/// `caskdrop validate`.
#[derive(Args)]
pub struct ValidateArgs {
    /// input deck (TOML); the built-in example when omitted
    deck: Option<PathBuf>,
    /// measured tests (JSON like data/table1.json); the built-in Table 1 when omitted
    #[arg(long)]
    tests: Option<PathBuf>,
    #[command(flatten)]
    opts: ModelOpts,
    /// also run every test at full size and compare with the scaled-up test article
    #[arg(long)]
    similitude: bool,
    /// cross-validate: fit --fit on each fold of --folds (as calibrate does) and print the
    /// errors of the held-out cases beside the fitted ones
    #[arg(long)]
    cross: bool,
    /// with --cross: the fitted cases of each fold, '+'-joined, folds comma-separated (default:
    /// leave one case out, then A+C)
    #[arg(long, requires = "cross", value_parser = |s: &str| s.parse::<Folds>())]
    folds: Option<Folds>,
    /// with --cross: parameters fitted on each fold (default: every zone's crush strength and
    /// dynamic.b)
    #[arg(long, value_delimiter = ',', requires = "cross", value_parser = |s: &str| s.parse::<ParamName>())]
    fit: Vec<ParamName>,
    /// with --cross: weights of the quantities in the cost (each >= 0)
    #[arg(long, default_value = "decel=1,crush=1,duration=0.5", value_parser = Weights::parse, requires = "cross")]
    weights: Weights,
    /// with --cross: starting points of each fold's fit, as factors on the deck values,
    /// comma-separated (calibrate uses 1,0.8,1.25 and 6 scattered points; one start keeps a
    /// six-fold cross-validation to minutes)
    #[arg(long, value_delimiter = ',', default_value = "1", requires = "cross")]
    starts: Vec<f64>,
    /// with --cross: further starting points of each fold's fit scattered over deck / 2 ..
    /// deck x 2
    #[arg(long, default_value_t = 0, requires = "cross")]
    scatter: usize,
    /// write validation.csv, validation.json and validation.md to this folder (replaced as a
    /// whole)
    #[arg(long, value_parser = output::dir_arg())]
    out: Option<PathBuf>,
}

/// The model options shared by `validate` and `calibrate`.
#[derive(Args)]
pub struct ModelOpts {
    #[command(flatten)]
    model: ModelFlags,
    /// where the compared peak deceleration is read: cg (the CG) or impact-end (the end of the
    /// limiter crushing in that impact; equal to the CG's without rotation)
    #[arg(long, value_enum, default_value = "cg")]
    accel_at: AccelAtArg,
}

/// `caskdrop calibrate`.
#[derive(Args)]
pub struct CalibrateArgs {
    /// input deck (TOML) whose parameters are fitted
    deck: PathBuf,
    /// measured tests (JSON like data/table1.json); the built-in Table 1 when omitted
    #[arg(long)]
    tests: Option<PathBuf>,
    /// parameters to fit, comma-separated: zone.E, zone.K, zone.S (zone crush strengths, both
    /// limiters), zone.E.lockup_strain (one zone's own lock-up strain), dynamic.a, dynamic.b (or
    /// MATERIAL.dynamic.b), lockup_strain, lockup_stiffness
    #[arg(long, value_delimiter = ',', required = true, value_parser = |s: &str| s.parse::<ParamName>())]
    fit: Vec<ParamName>,
    /// cases fitted, comma-separated (default: all of Table 1, A,B,C,D1,D2)
    #[arg(long, value_delimiter = ',')]
    cases: Vec<String>,
    /// weights of the quantities in the cost (each >= 0)
    #[arg(long, default_value = "decel=1,crush=1,duration=0.5", value_parser = |s: &str| s.parse::<Weights>())]
    weights: Weights,
    /// tie a parameter to another: K=S makes zone K follow zone S (keeping their start ratio);
    /// repeatable
    #[arg(long, value_parser = |s: &str| s.parse::<TieSpec>())]
    tie: Vec<TieSpec>,
    #[command(flatten)]
    opts: ModelOpts,
    /// write the calibrated deck to this file, comments and layout kept (- for stdout: the tables
    /// then go to stderr)
    #[arg(long, value_parser = output::file_arg())]
    out: Option<FileOut>,
    /// write the report tables (calibration.md, calibration.json) to this folder (replaced as a
    /// whole)
    #[arg(long, value_parser = output::dir_arg())]
    report: Option<PathBuf>,
}

/// The deck a command reads: the file given, else the built-in example.
fn deck_of(deck: &Option<PathBuf>) -> DeckSource {
    deck.clone().map_or(DeckSource::Builtin, DeckSource::File)
}

/// The tests a command reads: the file given, else Table 1.
fn tests_of(tests: &Option<PathBuf>) -> TestsSource {
    tests
        .clone()
        .map_or(TestsSource::Builtin, TestsSource::File)
}

/// Run `caskdrop validate`.
pub fn run_validate(a: &ValidateArgs, u: UnitSystem) -> Result<Outcome> {
    Plan::default()
        .input("deck", a.deck.as_deref())
        .input("--tests", a.tests.as_deref())
        .folder("--out", a.out.as_deref())
        .check()?;
    if a.cross {
        return run_cross(a, u);
    }
    let dir = a.out.as_deref().map(OutDir::prepare).transpose()?;
    let spec = ValidateSpec {
        deck: deck_of(&a.deck),
        tests: tests_of(&a.tests),
        options: DropOptions {
            model: a.opts.model.model()?,
            ..DropOptions::default()
        },
        accel_at: a.opts.accel_at.into(),
        similitude: a.similitude,
    };
    let out = commands::validate(&spec)?;
    let (rep, sim) = (&out.report, out.similitude.as_ref());
    let t = validation_table(rep, u);
    let band = band_table(rep);
    let st = sim.map(|s| similitude_table(s, u));
    if let Some(dir) = dir {
        let meta = crate::metadata(a.deck.as_deref(), &model_text(&spec.options.model), u)?;
        dir.write("validation.csv", t.to_csv_with(Some(&meta)).as_bytes())?;
        if let Some(b) = &band {
            dir.write("band.csv", b.to_csv_with(Some(&meta)).as_bytes())?;
        }
        if let Some(st) = &st {
            dir.write("similitude.csv", st.to_csv_with(Some(&meta)).as_bytes())?;
        }
        dir.write("validation.md", validation_markdown(rep, sim, u).as_bytes())?;
        dir.write(
            "validation.json",
            serde_json::to_string_pretty(&validation_json(rep, sim, u, &meta))?.as_bytes(),
        )?;
        dir.commit()?;
    }
    for t in std::iter::once(&t).chain(&band).chain(&st) {
        writeln!(Printer::Stdout, "{}", t.to_text())?;
    }
    if let Some(d) = &a.out {
        status(&format!(
            "wrote {}: validation.csv, validation.json, validation.md{}{}",
            d.display(),
            if band.is_some() { ", band.csv" } else { "" },
            if st.is_some() { ", similitude.csv" } else { "" }
        ));
    }
    Ok(Outcome::Done)
}

/// Run `caskdrop validate --cross`.
fn run_cross(a: &ValidateArgs, u: UnitSystem) -> Result<Outcome> {
    if a.similitude {
        bail!("--similitude and --cross are separate runs; give one of them");
    }
    let spec = CrossSpec {
        deck: deck_of(&a.deck),
        tests: tests_of(&a.tests),
        folds: a.folds.clone().map(|f| f.0),
        calibration: CalibrationSpec {
            fit: a.fit.clone(),
            weights: a.weights,
            model: a.opts.model.model()?,
            accel_at: a.opts.accel_at.into(),
            scatter: a.scatter,
            starts: a.starts.clone(),
            ..CalibrationSpec::default()
        },
    };
    let dir = a.out.as_deref().map(OutDir::prepare).transpose()?;
    let n = spec.folds.as_ref().map_or(6, Vec::len);
    status(&format!(
        "cross-validation: {n} fold{}, each a calibration of {}",
        if n == 1 { "" } else { "s" },
        if a.fit.is_empty() {
            "every zone's crush strength and dynamic.b".to_string()
        } else {
            a.fit
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        }
    ));
    let out = commands::cross_validate(&spec)?;
    let tables = cross_tables(&out.report);
    if let Some(dir) = dir {
        let meta = crate::metadata(a.deck.as_deref(), &model_text(&spec.calibration.model), u)?;
        dir.write(
            "cross_folds.csv",
            cross_folds_table(&out.report)
                .to_csv_with(Some(&meta))
                .as_bytes(),
        )?;
        dir.write(
            "cross_cases.csv",
            cross_cases_table(&out.report)
                .to_csv_with(Some(&meta))
                .as_bytes(),
        )?;
        if let Some(t) = cross_loo_table(&out.report) {
            dir.write("cross_loo.csv", t.to_csv_with(Some(&meta)).as_bytes())?;
        }
        let md: Vec<String> = tables.iter().map(|t| t.to_markdown()).collect();
        dir.write("cross.md", md.join("\n").as_bytes())?;
        dir.write(
            "cross.json",
            serde_json::to_string_pretty(&cross_json(&out.report, &meta))?.as_bytes(),
        )?;
        dir.commit()?;
    }
    for t in &tables {
        writeln!(Printer::Stdout, "{}", t.to_text())?;
    }
    if let Some(d) = &a.out {
        status(&format!(
            "wrote {}: cross_folds.csv, cross_cases.csv, cross_loo.csv, cross.md, cross.json",
            d.display()
        ));
    }
    Ok(Outcome::Done)
}

/// Run `caskdrop calibrate`.
pub fn run_calibrate(a: &CalibrateArgs, u: UnitSystem) -> Result<Outcome> {
    let text_out = Plan::default()
        .input("deck", Some(&a.deck))
        .input("--tests", a.tests.as_deref())
        .file("--out", a.out.as_ref())
        .folder("--report", a.report.as_deref())
        .check()?;
    let report_dir = a.report.as_deref().map(OutDir::prepare).transpose()?;
    let model = a.opts.model.model()?;
    let spec = CalibrateSpec {
        deck: DeckSource::File(a.deck.clone()),
        tests: tests_of(&a.tests),
        calibration: CalibrationSpec {
            fit: a.fit.clone(),
            ties: a.tie.clone(),
            weights: a.weights,
            cases: a.cases.clone(),
            model,
            accel_at: a.opts.accel_at.into(),
            ..CalibrationSpec::default()
        },
        write_deck: a.out.as_ref().map(|out| header(a, out, &model)),
    };
    let out = commands::calibrate(&spec)?;
    let tables = calibration_tables(&out.report, u);
    if let Some(dir) = report_dir {
        let meta = crate::metadata(Some(&a.deck), &model_text(&model), u)?;
        let md: Vec<String> = tables.iter().map(|t| t.to_markdown()).collect();
        dir.write("calibration.md", md.join("\n").as_bytes())?;
        dir.write(
            "calibration.json",
            serde_json::to_string_pretty(&calibration_json(&out.report, u, &meta))?.as_bytes(),
        )?;
        dir.commit()?;
    }
    for w in &out.report.warnings {
        status(&format!("warning: {w}"));
    }
    if let (Some(o), Some(text)) = (&a.out, &out.deck_text) {
        o.write(text.as_bytes())?;
    }
    for t in &tables {
        writeln!(text_out, "{}", t.to_text())?;
    }
    if let Some(d) = &a.report {
        status(&format!(
            "wrote {}: calibration.md, calibration.json",
            d.display()
        ));
    }
    if let Some(e) = &out.rejected {
        status(&format!(
            "FAIL: calibration rejected: {e}{}",
            if a.out.is_some() {
                "; the calibrated deck is not written"
            } else {
                ""
            }
        ));
        return Ok(Outcome::Fail);
    }
    if let Some(FileOut::File(path)) = &a.out {
        status(&format!("wrote {}", path.display()));
    }
    Ok(Outcome::Done)
}

/// The calibrated deck's provenance: the command that made it and how to check it; the library
/// adds the fitted values and checks that the deck parses back to them (relative paths in it
/// are read from the folder it is written to, or the input deck's for stdout).
fn header(a: &CalibrateArgs, out: &FileOut, model: &Model) -> DeckHeader {
    let extra = format!(
        "{}{}",
        a.opts.model.text(),
        match a.opts.accel_at {
            AccelAtArg::Cg => "",
            AccelAtArg::ImpactEnd => " --accel-at impact-end",
        }
    );
    let shown = match out {
        FileOut::File(p) => p.display().to_string(),
        FileOut::Stdout => "CALIBRATED.toml".to_string(),
    };
    let base = out.path().unwrap_or(&a.deck);
    DeckHeader {
        lines: vec![
            format!(
                "Calibrated from {} by: {}",
                a.deck.display(),
                crate::command_line()
            ),
            format!(
                "Fitted with the {}; compare with: caskdrop validate {shown} {extra}",
                model_text(model),
            ),
        ],
        dir: base.parent().map(std::path::Path::to_path_buf),
    }
}
