//! `caskdrop validate` and `caskdrop calibrate`: argument parsing and output only; the work is
//! `caskdrop::validation`.

use crate::args::{self, FrictionArg};
use crate::output::{self, status, Printer};
use crate::{ModelArg, Outcome};
use anyhow::{bail, Context, Result};
use caskdrop::deck::{parse_deck, HISTAR100_NAME, HISTAR100_TOML};
use caskdrop::package::Package;
use caskdrop::pipeline::DropOptions;
use caskdrop::validation::calibrate::{calibrate, CalibrationSpec, Weights};
use caskdrop::validation::deck_edit::calibrated_deck;
use caskdrop::validation::report::{similitude_at, validate_at};
use caskdrop::validation::runner::AccelAt;
use caskdrop::validation::tests_file::TestsFile;
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};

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
    /// write validation.csv, validation.json and validation.md here
    #[arg(long)]
    out: Option<PathBuf>,
}

/// The model options shared by `validate` and `calibrate`.
#[derive(Args)]
pub struct ModelOpts {
    /// slapdown model: paper (three-step, section 6) or planar (3-DOF rigid body)
    #[arg(long, value_enum, default_value = "paper")]
    model: ModelArg,
    /// friction at the target (planar model): none, stick (no-slip pivot, as the paper) or mu=0.3
    /// (0 to 5)
    #[arg(long, default_value = "none", value_parser = args::friction)]
    friction: FrictionArg,
    /// paper model: carry the primary impact's angular impulse into the rotation step (instead of
    /// the paper's literal d(phi)/dt = 0 at the start of step 2)
    #[arg(long)]
    paper_spin: bool,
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
    #[arg(long, value_delimiter = ',', required = true)]
    fit: Vec<String>,
    /// cases fitted, comma-separated (default: all of Table 1, A,B,C,D1,D2)
    #[arg(long, value_delimiter = ',')]
    cases: Vec<String>,
    /// weights of the quantities in the cost (each >= 0)
    #[arg(long, default_value = "decel=1,crush=1,duration=0.5", value_parser = Weights::parse)]
    weights: Weights,
    /// tie a parameter to another: K=S makes zone K follow zone S (keeping their start ratio);
    /// repeatable
    #[arg(long)]
    tie: Vec<String>,
    #[command(flatten)]
    opts: ModelOpts,
    /// write the calibrated deck here (comments and layout kept)
    #[arg(long)]
    out: Option<PathBuf>,
    /// write the report tables (calibration.md, calibration.json) here
    #[arg(long)]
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

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| output::failed(path.display(), e))
}

/// Run `caskdrop validate`.
pub fn run_validate(a: &ValidateArgs) -> Result<Outcome> {
    let (p, _, _) = load_deck_text(&a.deck)?;
    let tests = load_tests(&a.tests)?;
    let o = DropOptions {
        model: a.opts.model.into(),
        friction: a.opts.friction.0,
        paper_carry_spin: a.opts.paper_spin,
        ..DropOptions::default()
    };
    let rep = validate_at(&p, &tests, &o, a.opts.accel_at.into())?;
    let t = rep.table();
    let sim = if a.similitude {
        Some(similitude_at(&p, &tests, &o, a.opts.accel_at.into())?)
    } else {
        None
    };
    writeln!(Printer::Stdout, "{}", t.to_text())?;
    if let Some((_, st)) = &sim {
        writeln!(Printer::Stdout, "{}", st.to_text())?;
    }
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).map_err(|e| output::not_created(dir, e))?;
        write(&dir.join("validation.csv"), &t.to_csv())?;
        let mut md = t.to_markdown();
        md.push('\n');
        md.push_str(&rep.summary_table().to_markdown());
        let mut json = serde_json::json!({ "validation": rep });
        if let Some((rows, st)) = &sim {
            md.push('\n');
            md.push_str(&st.to_markdown());
            write(&dir.join("similitude.csv"), &st.to_csv())?;
            json["similitude"] = serde_json::to_value(rows)?;
        }
        write(&dir.join("validation.md"), &md)?;
        write(
            &dir.join("validation.json"),
            &serde_json::to_string_pretty(&json)?,
        )?;
        let d = dir;
        status(&format!(
            "wrote {}: validation.csv, validation.json, validation.md{}",
            d.display(),
            if sim.is_some() {
                ", similitude.csv"
            } else {
                ""
            }
        ));
    }
    Ok(Outcome::Done)
}

/// Run `caskdrop calibrate`.
pub fn run_calibrate(a: &CalibrateArgs) -> Result<Outcome> {
    let (p, src, name) = load_deck_text(&Some(a.deck.clone()))?;
    let tests = load_tests(&a.tests)?;
    let spec = CalibrationSpec {
        fit: a.fit.clone(),
        ties: a.tie.clone(),
        weights: a.weights,
        cases: a.cases.clone(),
        model: a.opts.model.into(),
        friction: a.opts.friction.0,
        paper_carry_spin: a.opts.paper_spin,
        accel_at: a.opts.accel_at.into(),
        ..CalibrationSpec::default()
    };
    let rep = calibrate(&p, &tests, &spec)?;
    let tables = [
        rep.params_table(),
        rep.residuals_table(),
        rep.sensitivity_table(),
        rep.before.table_titled("Table 1 before calibration"),
        rep.after.table_titled("Table 1 after calibration"),
    ];
    for t in &tables {
        writeln!(Printer::Stdout, "{}", t.to_text())?;
    }
    if let Some(dir) = &a.report {
        std::fs::create_dir_all(dir).map_err(|e| output::not_created(dir, e))?;
        let md: Vec<String> = tables.iter().map(|t| t.to_markdown()).collect();
        write(&dir.join("calibration.md"), &md.join("\n"))?;
        write(
            &dir.join("calibration.json"),
            &serde_json::to_string_pretty(&rep)?,
        )?;
        status(&format!(
            "wrote {}: calibration.md, calibration.json",
            dir.display()
        ));
    }
    let rejected = rep.check().err();
    if let (Some(out), None) = (&a.out, &rejected) {
        let text = deck_text(a, &rep, &src, &name, out)?;
        write(out, &text)?;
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
    if let Some(path) = &a.out {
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
    out: &Path,
) -> Result<String> {
    let cmd: Vec<String> = std::env::args()
        .enumerate()
        .map(|(i, s)| if i == 0 { "caskdrop".to_string() } else { s })
        .collect();
    let extra = format!(
        "{}{}",
        if a.opts.paper_spin {
            " --paper-spin"
        } else {
            ""
        },
        match a.opts.accel_at {
            AccelAtArg::Cg => "",
            AccelAtArg::ImpactEnd => " --accel-at impact-end",
        }
    );
    let shown = out.display().to_string();
    let mut header = vec![
        format!("Calibrated from {name} by: {}", cmd.join(" ")),
        format!(
            "Fitted with the {m} slapdown model, friction {f}{extra}; compare with: caskdrop validate {shown} --model {m} --friction {f}{extra}",
            f = a.opts.friction,
            m = a.opts.model.name()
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
    // the written deck must parse and carry the fitted values
    let back = parse_deck(&text, &shown, out.parent())?;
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
