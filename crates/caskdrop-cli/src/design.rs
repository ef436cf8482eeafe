//! `caskdrop design` (the design envelope, governing cases, attachment demand, Monte Carlo) and
//! `caskdrop report` (the self-contained HTML report): argument parsing, progress bars and
//! output files only; the work is in `caskdrop::design` and `caskdrop::report`.

use crate::{args, ModelArg};
use anyhow::{Context, Result};
use caskdrop::deck::{builtin_design, builtin_example, load_deck, load_design, HISTAR100_NAME};
use caskdrop::design::tables::{
    attachment_table, governing_table, monte_carlo_tables, points_table, tolerance_table,
};
use caskdrop::design::{check_step, governing_attachment, DesignSpec, Envelope, McResult, Study};
use caskdrop::package::Package;
use caskdrop::pipeline::DropOptions;
use caskdrop::report::html::{report_html, ReportInput};
use caskdrop::report::Table;
use caskdrop::units::UnitSystem;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// The study options shared by `caskdrop design` and `caskdrop report`.
#[derive(Args)]
pub struct StudyArgs {
    /// sweep step of the drop angle, deg, 0.01 to 90 (must divide 90)
    #[arg(long, default_value = "1", allow_hyphen_values = true, value_parser = args::theta_step)]
    pub theta_step: f64,
    /// also run a Monte Carlo study of this many drops, 1 to 1000000 (distributions from the
    /// deck's [design.monte_carlo] table)
    #[arg(long, value_parser = args::samples)]
    pub samples: Option<usize>,
    /// seed of the Monte Carlo study (same seed, same result, on any number of threads)
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// slapdown model: paper (three-step, section 6) or planar (3-DOF rigid body)
    #[arg(long, value_enum, default_value = "paper")]
    pub model: ModelArg,
}

/// Arguments of `caskdrop design`.
#[derive(Args)]
pub struct DesignArgs {
    /// input deck (TOML); the built-in example when omitted
    pub deck: Option<PathBuf>,
    /// write every table (CSV and JSON) and envelope.json here
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub study: StudyArgs,
}

/// Arguments of `caskdrop report`.
#[derive(Args)]
pub struct ReportArgs {
    /// input deck (TOML); the built-in example when omitted
    pub deck: Option<PathBuf>,
    /// output folder: report.html, every table as CSV and JSON, every plot as SVG
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub study: StudyArgs,
}

fn load(deck: &Option<PathBuf>) -> Result<(Package, DesignSpec, String)> {
    Ok(match deck {
        Some(path) => (
            load_deck(path)?,
            load_design(path)?,
            path.display().to_string(),
        ),
        None => (
            builtin_example()?,
            builtin_design()?,
            HISTAR100_NAME.to_string(),
        ),
    })
}

/// Create the folder and prove it is writable, before any work.
fn prepare_out(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    let probe = dir.join(".caskdrop-write-test");
    std::fs::write(&probe, b"")
        .with_context(|| format!("the output folder {} is not writable", dir.display()))?;
    std::fs::remove_file(&probe).ok();
    Ok(())
}

fn bar(total: usize, what: &str) -> ProgressBar {
    let pb = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    pb.set_style(
        ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} {per_sec} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

fn options(model: ModelArg) -> DropOptions {
    DropOptions {
        model: model.into(),
        ..DropOptions::default()
    }
}

/// Validate, build the study (areas once), run the envelope and, if asked, the Monte Carlo.
fn compute(
    p: &Package,
    spec: &DesignSpec,
    a: &StudyArgs,
) -> Result<(Study, Envelope, Option<McResult>)> {
    let (step, samples, seed, model) = (a.theta_step, a.samples, a.seed, a.model);
    check_step(step)?;
    caskdrop::design::study::check_study(p, spec, step)?;
    let spin = if std::io::stderr().is_terminal() {
        ProgressBar::new_spinner()
    } else {
        ProgressBar::hidden()
    };
    spin.set_message("interpenetration areas and F-d curves (once per geometry)");
    spin.enable_steady_tick(std::time::Duration::from_millis(120));
    let study = Study::new(p, spec, step, options(model))?;
    spin.finish_and_clear();
    let pb = bar(study.planned_drops(), "envelope");
    let env = study.envelope(&|n| pb.inc(n as u64));
    pb.finish_and_clear();
    let mc = match samples {
        Some(n) => {
            let pb = bar(n, "Monte Carlo");
            let r = study.monte_carlo(n, seed, &|k| pb.inc(k as u64))?;
            pb.finish_and_clear();
            Some(r)
        }
        None => None,
    };
    Ok((study, env, mc))
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// Write a table as NAME.csv and NAME.json.
fn write_table(dir: &Path, name: &str, t: &Table) -> Result<()> {
    write(&dir.join(format!("{name}.csv")), &t.to_csv())?;
    write(
        &dir.join(format!("{name}.json")),
        &serde_json::to_string_pretty(t)?,
    )
}

/// `caskdrop design`.
pub fn run_design(a: &DesignArgs, u: UnitSystem) -> Result<()> {
    let (p, spec, _) = load(&a.deck)?;
    check_step(a.study.theta_step)?;
    if let Some(dir) = &a.out {
        prepare_out(dir)?;
    }
    let (study, env, mc) = compute(&p, &spec, &a.study)?;
    let gov = governing_table(&study, &env, u);
    let tol = tolerance_table(&study, &env, u);
    println!("{}", gov.to_text());
    println!("{}", tol.to_text());
    let att = governing_attachment(&study, &env)?;
    let att_t = attachment_table(&study, &att, u);
    println!("{}", att_t.to_text());
    let mc_t = mc.as_ref().map(|r| monte_carlo_tables(&study, r, u));
    for t in mc_t.iter().flatten() {
        println!("{}", t.to_text());
    }
    println!(
        "VERDICT: {} ({} drops)",
        if env.verdict.pass { "PASS" } else { "FAIL" },
        env.points.len()
    );
    if let Some(dir) = &a.out {
        write_table(dir, "points", &points_table(&study, &env, u))?;
        write_table(dir, "governing", &gov)?;
        write_table(dir, "tolerance", &tol)?;
        write_table(dir, "attachment", &att_t)?;
        if let (Some(ts), Some(r)) = (&mc_t, &mc) {
            write_table(dir, "monte_carlo", &ts[0])?;
            write_table(dir, "exceedance", &ts[1])?;
            write(
                &dir.join("monte_carlo_samples.json"),
                &serde_json::to_string(&r.samples)?,
            )?;
        }
        write(&dir.join("envelope.json"), &serde_json::to_string(&env)?)?;
        println!(
            "wrote {}: points, governing, tolerance, attachment{} (.csv, .json), envelope.json (SI)",
            dir.display(),
            if mc.is_some() { ", monte_carlo, exceedance" } else { "" }
        );
    }
    Ok(())
}

/// `caskdrop report`.
pub fn run_report(a: &ReportArgs, u: UnitSystem, command: &str) -> Result<()> {
    let (p, spec, source) = load(&a.deck)?;
    check_step(a.study.theta_step)?;
    prepare_out(&a.out)?;
    let (study, env, mc) = compute(&p, &spec, &a.study)?;
    let att = governing_attachment(&study, &env)?;
    // Table 1 of the paper against this deck (it needs the deck's geometry to fit the tests'
    // angles; otherwise the report says why it has no validation table)
    let validation = caskdrop::validation::tests_file::TestsFile::builtin()
        .and_then(|tests| {
            caskdrop::validation::report::validate_with(&p, &tests, &options(a.study.model))
        })
        .map(|r| vec![r.table()]);
    if let Err(e) = &validation {
        eprintln!("note: no validation table in the report: {e}");
    }
    let input = ReportInput {
        study: &study,
        envelope: &env,
        attachment: &att,
        monte_carlo: mc.as_ref(),
        validation: validation.as_ref().ok().map(Vec::as_slice),
        source: &source,
        command,
        version: env!("CARGO_PKG_VERSION"),
        units: u,
    };
    let report = report_html(&input)?;
    write(&a.out.join("report.html"), &report.html)?;
    for (name, t) in &report.tables {
        write_table(&a.out, name, t)?;
    }
    for (name, svg) in &report.plots {
        write(&a.out.join(format!("{name}.svg")), svg)?;
    }
    write(&a.out.join("envelope.json"), &serde_json::to_string(&env)?)?;
    println!(
        "VERDICT: {} ({} drops); wrote {}: report.html, {} tables (.csv, .json), {} plots (.svg)",
        if env.verdict.pass { "PASS" } else { "FAIL" },
        env.points.len(),
        a.out.display(),
        report.tables.len(),
        report.plots.len()
    );
    Ok(())
}
