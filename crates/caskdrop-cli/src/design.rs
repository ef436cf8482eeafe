//! `caskdrop design` (the design envelope, governing cases, attachment demand, Monte Carlo) and
//! `caskdrop report` (the self-contained HTML report): argument parsing, progress bars and
//! output files only; the work is in `caskdrop::design` and `caskdrop::report`.

use crate::output::{status, OutDir, Plan, Printer};
use crate::{args, output, ModelFlags, Outcome};
use anyhow::Result;
use caskdrop::commands::{
    self, DeckSource, DesignOutput, DesignRun, DesignVerdict, Progress, ReportRun, Stage,
};
use caskdrop::report::design::{
    design_tables, envelope_json, monte_carlo_samples_json, verdict_line,
};
use caskdrop::report::html::{report_html, ReportInput};
use caskdrop::report::table::Metadata;
use caskdrop::{DropOptions, Table, UnitSystem};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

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
    #[command(flatten)]
    pub model: ModelFlags,
}

/// Arguments of `caskdrop design`.
#[derive(Args)]
pub struct DesignArgs {
    /// input deck (TOML); the built-in example when omitted
    pub deck: Option<PathBuf>,
    /// write every table (CSV and JSON) and envelope.json to this folder (replaced as a whole)
    #[arg(long, value_parser = output::dir_arg())]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub study: StudyArgs,
}

/// Arguments of `caskdrop report`.
#[derive(Args)]
pub struct ReportArgs {
    /// input deck (TOML); the built-in example when omitted
    pub deck: Option<PathBuf>,
    /// output folder (replaced as a whole): report.html, every table as CSV and JSON, every plot
    /// as SVG
    #[arg(long, value_parser = output::dir_arg())]
    pub out: PathBuf,
    #[command(flatten)]
    pub study: StudyArgs,
}

/// A progress bar on stderr when it is a terminal, counting `what` ("drops", "samples").
fn bar(total: usize, msg: &str, what: &str) -> ProgressBar {
    let pb = if std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    let template = format!("{{msg:>12}} [{{bar:40}}] {{pos}}/{{len}} {what}, {{rate}} eta {{eta}}");
    pb.set_style(
        ProgressStyle::with_template(&template)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .with_key("rate", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.0}/s", s.per_sec());
            })
            .progress_chars("=> "),
    );
    pb.set_message(msg.to_string());
    pb
}

fn options(model: &ModelFlags) -> Result<DropOptions> {
    Ok(DropOptions {
        model: model.model()?,
        ..DropOptions::default()
    })
}

/// The progress of a design study on stderr: a spinner while the curves are computed, a bar per
/// stage with a count (hidden when stderr is not a terminal).
#[derive(Default)]
struct Bars {
    current: std::sync::Mutex<Option<ProgressBar>>,
}

impl Progress for Bars {
    fn begin(&self, stage: Stage, total: usize) {
        let pb = match stage {
            Stage::Areas => {
                let spin = if std::io::stderr().is_terminal() {
                    ProgressBar::new_spinner()
                } else {
                    ProgressBar::hidden()
                };
                spin.set_message("interpenetration areas and F-d curves (once per geometry)");
                spin.enable_steady_tick(std::time::Duration::from_millis(120));
                spin
            }
            // the total is the most drops the envelope may run: the design points plus the
            // golden-section search for the slapdown-critical angle
            Stage::Envelope => bar(total, "envelope", "drops"),
            Stage::MonteCarlo => bar(total, "Monte Carlo", "samples"),
        };
        if let Ok(mut c) = self.current.lock() {
            *c = Some(pb);
        }
    }

    fn advance(&self, n: usize) {
        if let Ok(c) = self.current.lock() {
            if let Some(pb) = c.as_ref() {
                pb.inc(n as u64);
            }
        }
    }

    fn end(&self) {
        if let Ok(mut c) = self.current.lock() {
            if let Some(pb) = c.take() {
                pb.finish_and_clear();
            }
        }
    }
}

/// The design study the arguments ask for.
fn design_run(
    deck: &Option<PathBuf>,
    a: &StudyArgs,
    u: UnitSystem,
    report_data: bool,
) -> Result<DesignRun> {
    Ok(DesignRun {
        deck: deck.clone().map_or(DeckSource::Builtin, DeckSource::File),
        theta_step_deg: a.theta_step,
        monte_carlo: a.samples.map(|n| (n, a.seed)),
        options: options(&a.model)?,
        units: u,
        report_data,
    })
}

/// Run the study through the library's command (one call), with progress bars.
fn compute(
    deck: &Option<PathBuf>,
    a: &StudyArgs,
    u: UnitSystem,
    report_data: bool,
) -> Result<DesignOutput> {
    Ok(commands::design(
        &design_run(deck, a, u, report_data)?,
        &Bars::default(),
    )?)
}

/// The tables `caskdrop design` prints (it writes them all).
const PRINTED: [&str; 6] = [
    "verdict",
    "governing",
    "tolerance",
    "attachment",
    "monte_carlo",
    "exceedance",
];

/// envelope.json of a study's output.
fn envelope_json_of(c: &DesignOutput, meta: &Metadata) -> Result<String> {
    Ok(serde_json::to_string(&envelope_json(
        &c.study,
        &c.envelope,
        &c.verdict,
        &c.attachment,
        meta,
    ))?)
}

/// Write a table as NAME.csv and NAME.json, both with the run's metadata.
fn write_table(dir: &OutDir, name: &str, t: &Table, meta: &Metadata) -> Result<()> {
    dir.write(&format!("{name}.csv"), t.to_csv_with(Some(meta)).as_bytes())?;
    dir.write(
        &format!("{name}.json"),
        t.to_json_text(Some(meta)).as_bytes(),
    )
}

fn outcome(v: &DesignVerdict) -> Outcome {
    if v.pass {
        Outcome::Done
    } else {
        Outcome::Fail
    }
}

/// `caskdrop design`.
pub fn run_design(a: &DesignArgs, u: UnitSystem) -> Result<Outcome> {
    Plan::default()
        .input("deck", a.deck.as_deref())
        .folder("--out", a.out.as_deref())
        .check()?;
    let meta = crate::metadata(
        a.deck.as_deref(),
        &caskdrop::report::model_text(&a.study.model.model()?),
        u,
    )?;
    let dir = a.out.as_deref().map(OutDir::prepare).transpose()?;
    let c = compute(&a.deck, &a.study, u, false)?;
    let (study, env) = (&c.study, &c.envelope);
    let tables = design_tables(
        study,
        env,
        &c.attachment,
        &c.verdict,
        c.monte_carlo.as_ref(),
        u,
    );
    if let Some(dir) = dir {
        for (name, t) in &tables {
            write_table(&dir, name, t, &meta)?;
        }
        if let Some(r) = &c.monte_carlo {
            dir.write(
                "monte_carlo_samples.json",
                serde_json::to_string(&monte_carlo_samples_json(r, &meta))?.as_bytes(),
            )?;
        }
        dir.write("envelope.json", envelope_json_of(&c, &meta)?.as_bytes())?;
        dir.commit()?;
    }
    let out = Printer::Stdout;
    for (name, t) in &tables {
        if PRINTED.contains(&name.as_str()) {
            writeln!(out, "{}", t.to_text())?;
        }
    }
    writeln!(
        out,
        "{}",
        verdict_line(&c.verdict, env.points.len(), c.drops_run)
    )?;
    if let Some(d) = &a.out {
        status(&format!(
            "wrote {}: verdict, cases, points, problems, governing, tolerance, attachment{} (.csv, .json), envelope.json (SI)",
            d.display(),
            if c.monte_carlo.is_some() {
                ", monte_carlo, exceedance"
            } else {
                ""
            }
        ));
    }
    Ok(outcome(&c.verdict))
}

/// `caskdrop report`.
pub fn run_report(a: &ReportArgs, u: UnitSystem, command: &str) -> Result<Outcome> {
    Plan::default()
        .input("deck", a.deck.as_deref())
        .folder("--out", Some(&a.out))
        .check()?;
    let meta = crate::metadata(
        a.deck.as_deref(),
        &caskdrop::report::model_text(&a.study.model.model()?),
        u,
    )?;
    let dir = OutDir::prepare(&a.out)?;
    // the study, its governing drops, the key-angle curves, Table 1 against this deck and the
    // strength window, each computed once
    let run = ReportRun {
        design: design_run(&a.deck, &a.study, u, true)?,
    };
    let r = commands::report(&run, &Bars::default())?;
    let c = &r.design;
    let key = c
        .key_curves
        .as_ref()
        .ok_or_else(|| anyhow::anyhow!("internal: the report command returned no key curves"))?;
    if let Err(e) = &r.validation {
        status(&format!("note: no validation table in the report: {e}"));
    }
    let input = ReportInput {
        study: &c.study,
        envelope: &c.envelope,
        attachment: &c.attachment,
        key_curves: key,
        governing_runs: &c.governing,
        monte_carlo: c.monte_carlo.as_ref(),
        validation: r.validation.as_ref().ok(),
        source: &c.deck.name,
        command,
        version: env!("CARGO_PKG_VERSION"),
        units: u,
        verdict: &c.verdict,
        metadata: &meta,
        deck_text: &c.deck.text,
        window: Some(&r.window),
    };
    let report = report_html(&input)?;
    dir.write("report.html", report.html.as_bytes())?;
    for (name, t) in &report.tables {
        write_table(&dir, name, t, &meta)?;
    }
    for (name, svg) in &report.plots {
        dir.write(&format!("{name}.svg"), svg.as_bytes())?;
    }
    dir.write("envelope.json", envelope_json_of(c, &meta)?.as_bytes())?;
    dir.commit()?;
    writeln!(
        Printer::Stdout,
        "{}",
        verdict_line(&c.verdict, c.envelope.points.len(), c.drops_run)
    )?;
    status(&format!(
        "wrote {}: report.html, {} tables (.csv, .json), {} plots (.svg)",
        a.out.display(),
        report.tables.len(),
        report.plots.len()
    ));
    Ok(outcome(&c.verdict))
}
