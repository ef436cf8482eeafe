//! `caskdrop validate` and `caskdrop calibrate`: argument parsing and output only; the work is
//! `caskdrop::validation`.

use crate::output::{self, status, FileOut, OutDir, Plan, Printer};
use crate::{ModelFlags, Outcome};
use anyhow::{bail, Context, Result};
use caskdrop::deck::{parse_deck, HISTAR100_NAME, HISTAR100_TOML};
use caskdrop::package::Package;
use caskdrop::pipeline::DropOptions;
use caskdrop::units::UnitSystem;
use caskdrop::validation::calibrate::{calibrate, CalibrationSpec, Weights};
use caskdrop::validation::cross::{cross_validate, default_fit, default_folds, parse_folds};
use caskdrop::validation::deck_edit::calibrated_deck;
use caskdrop::validation::params::{ParamName, TieSpec};
use caskdrop::validation::report::{similitude_units, validate_at};
use caskdrop::validation::runner::AccelAt;
use caskdrop::validation::tests_file::TestsFile;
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
    #[arg(long, requires = "cross")]
    folds: Option<String>,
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

fn load_deck_text(deck: &Option<PathBuf>) -> Result<(Package, String, String)> {
    match deck {
        Some(path) => {
            let src = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            let name = path.display().to_string();
            let p = parse_deck(&src, &name, path.parent())?;
            Ok((p, src, name))
        }
        None => Ok((
            parse_deck(HISTAR100_TOML, HISTAR100_NAME, None)?,
            HISTAR100_TOML.to_string(),
            HISTAR100_NAME.to_string(),
        )),
    }
}

fn load_tests(tests: &Option<PathBuf>) -> Result<TestsFile> {
    Ok(match tests {
        Some(p) => TestsFile::load(p)?,
        None => TestsFile::builtin()?,
    })
}

/// Run `caskdrop validate`.
pub fn run_validate(a: &ValidateArgs, u: UnitSystem) -> Result<Outcome> {
    Plan::default()
        .input("deck", a.deck.as_deref())
        .input("--tests", a.tests.as_deref())
        .folder("--out", a.out.as_deref())
        .check()?;
    let (p, _, _) = load_deck_text(&a.deck)?;
    let tests = load_tests(&a.tests)?;
    if a.cross {
        return run_cross(a, &p, &tests, u);
    }
    let dir = a.out.as_deref().map(OutDir::prepare).transpose()?;
    let o = DropOptions {
        model: a.opts.model.model()?,
        ..DropOptions::default()
    };
    let rep = validate_at(&p, &tests, &o, a.opts.accel_at.into())?;
    let t = rep.table(u);
    let band = rep.band_table();
    let sim = if a.similitude {
        Some(similitude_units(&p, &tests, &o, a.opts.accel_at.into(), u)?)
    } else {
        None
    };
    if let Some(dir) = dir {
        let meta = crate::metadata(
            a.deck.as_deref(),
            &caskdrop::report::model_text(&o.model),
            u,
        )?;
        dir.write("validation.csv", t.to_csv_with(Some(&meta)).as_bytes())?;
        let mut md = t.to_markdown();
        md.push('\n');
        md.push_str(&rep.summary_table().to_markdown());
        if let Some(b) = &band {
            md.push('\n');
            md.push_str(&b.to_markdown());
            dir.write("band.csv", b.to_csv_with(Some(&meta)).as_bytes())?;
        }
        let mut json = serde_json::json!({
            "metadata": meta,
            "units": "Table 1's: deceleration g (contact force over weight), crush in, duration ms; errors %",
            "validation": rep,
            "table": t.to_json_with(None),
        });
        if let Some((rows, st)) = &sim {
            md.push('\n');
            md.push_str(&st.to_markdown());
            dir.write("similitude.csv", st.to_csv_with(Some(&meta)).as_bytes())?;
            json["similitude"] = serde_json::to_value(rows)?;
        }
        dir.write("validation.md", md.as_bytes())?;
        dir.write(
            "validation.json",
            serde_json::to_string_pretty(&json)?.as_bytes(),
        )?;
        dir.commit()?;
    }
    writeln!(Printer::Stdout, "{}", t.to_text())?;
    if let Some(b) = &band {
        writeln!(Printer::Stdout, "{}", b.to_text())?;
    }
    if let Some((_, st)) = &sim {
        writeln!(Printer::Stdout, "{}", st.to_text())?;
    }
    if let Some(d) = &a.out {
        status(&format!(
            "wrote {}: validation.csv, validation.json, validation.md{}{}",
            d.display(),
            if band.is_some() { ", band.csv" } else { "" },
            if sim.is_some() {
                ", similitude.csv"
            } else {
                ""
            }
        ));
    }
    Ok(Outcome::Done)
}

/// Run `caskdrop validate --cross`.
fn run_cross(a: &ValidateArgs, p: &Package, tests: &TestsFile, u: UnitSystem) -> Result<Outcome> {
    if a.similitude {
        bail!("--similitude and --cross are separate runs; give one of them");
    }
    let folds = match &a.folds {
        Some(f) => parse_folds(f).context("--folds")?,
        None => default_folds(),
    };
    let fit = if a.fit.is_empty() {
        default_fit(p)
    } else {
        a.fit.clone()
    };
    let spec = CalibrationSpec {
        fit,
        weights: a.weights,
        model: a.opts.model.model()?,
        accel_at: a.opts.accel_at.into(),
        scatter: a.scatter,
        starts: a.starts.clone(),
        ..CalibrationSpec::default()
    };
    let dir = a.out.as_deref().map(OutDir::prepare).transpose()?;
    status(&format!(
        "cross-validation: {} fold{}, each a calibration of {}",
        folds.len(),
        if folds.len() == 1 { "" } else { "s" },
        spec.fit
            .iter()
            .map(|n| n.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ));
    let rep = cross_validate(p, tests, &spec, &folds)?;
    let tables = rep.tables();
    if let Some(dir) = dir {
        let meta = crate::metadata(
            a.deck.as_deref(),
            &caskdrop::report::model_text(&spec.model),
            u,
        )?;
        dir.write(
            "cross_folds.csv",
            tables[0].to_csv_with(Some(&meta)).as_bytes(),
        )?;
        dir.write(
            "cross_cases.csv",
            rep.cases_table().to_csv_with(Some(&meta)).as_bytes(),
        )?;
        if let Some(t) = rep.loo_table() {
            dir.write("cross_loo.csv", t.to_csv_with(Some(&meta)).as_bytes())?;
        }
        let md: Vec<String> = tables.iter().map(|t| t.to_markdown()).collect();
        dir.write("cross.md", md.join("\n").as_bytes())?;
        dir.write(
            "cross.json",
            serde_json::to_string_pretty(&serde_json::json!({
                "metadata": meta,
                "units": "Table 1's: deceleration g (contact force over weight), crush in, duration ms; errors %",
                "cross_validation": rep,
                "tables": tables.iter().map(|t| t.to_json_with(None)).collect::<Vec<_>>(),
            }))?
            .as_bytes(),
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
    let (p, src, name) = load_deck_text(&Some(a.deck.clone()))?;
    let tests = load_tests(&a.tests)?;
    let report_dir = a.report.as_deref().map(OutDir::prepare).transpose()?;
    let spec = CalibrationSpec {
        fit: a.fit.clone(),
        ties: a.tie.clone(),
        weights: a.weights,
        cases: a.cases.clone(),
        model: a.opts.model.model()?,
        accel_at: a.opts.accel_at.into(),
        ..CalibrationSpec::default()
    };
    let rep = calibrate(&p, &tests, &spec)?;
    let tables = [
        rep.params_table(u),
        rep.residuals_table(u),
        rep.sensitivity_table(),
        rep.before.table_titled("Table 1 before calibration", u),
        rep.after.table_titled("Table 1 after calibration", u),
    ];
    if let Some(dir) = report_dir {
        let md: Vec<String> = tables.iter().map(|t| t.to_markdown()).collect();
        dir.write("calibration.md", md.join("\n").as_bytes())?;
        dir.write(
            "calibration.json",
            serde_json::to_string_pretty(&serde_json::json!({
                "metadata": crate::metadata(
                    Some(&a.deck),
                    &caskdrop::report::model_text(&a.opts.model.model()?),
                    u,
                )?,
                "units": "fitted values in each parameter's own unit (psi for crush strengths, s/m for dynamic.b); Table 1's: deceleration g (contact force over weight), crush in, duration ms",
                "calibration": rep,
                "tables": tables.iter().map(|t| t.to_json_with(None)).collect::<Vec<_>>(),
            }))?
            .as_bytes(),
        )?;
        dir.commit()?;
    }
    for w in &rep.warnings {
        status(&format!("warning: {w}"));
    }
    let rejected = rep.check().err();
    if let (Some(out), None) = (&a.out, &rejected) {
        let text = deck_text(a, &rep, &src, &name, out)?;
        out.write(text.as_bytes())?;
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
    if let Some(e) = rejected {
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

/// The calibrated deck: the input's text with the fitted values and a header saying how it was
/// made; checked to parse back to the fitted values.
fn deck_text(
    a: &CalibrateArgs,
    rep: &caskdrop::validation::calibrate::CalibrationReport,
    src: &str,
    name: &str,
    out: &FileOut,
) -> Result<String> {
    let cmd: Vec<String> = std::env::args()
        .enumerate()
        .map(|(i, s)| if i == 0 { "caskdrop".to_string() } else { s })
        .collect();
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
    let mut header = vec![
        format!("Calibrated from {name} by: {}", cmd.join(" ")),
        format!(
            "Fitted with the {}; compare with: caskdrop validate {shown} {extra}",
            caskdrop::report::model_text(&a.opts.model.model()?),
        ),
        "Fitted values (the rest of the deck is unchanged):".to_string(),
    ];
    for q in &rep.params {
        header.push(format!(
            "  {} = {:.6} {} (start {:.6})",
            q.name, q.value, q.unit, q.initial
        ));
    }
    for (fo, le, r) in &rep.ties {
        header.push(format!("  {fo} tied to {le} (ratio {r:.6})"));
    }
    let text = calibrated_deck(src, &rep.values, &header)?;
    // the written deck must parse and carry the fitted values (relative paths in it are read
    // from the folder it is written to, or the input deck's for stdout)
    let base = out.path().unwrap_or(&a.deck);
    let back = parse_deck(&text, &shown, base.parent())?;
    for (q, v) in &rep.values {
        let got = q.get(&back);
        if (got - v).abs() > 1e-5 * v.abs() {
            bail!(
                "internal: the written deck has {} = {got}, the fit {v}",
                q.name
            );
        }
    }
    Ok(text)
}
