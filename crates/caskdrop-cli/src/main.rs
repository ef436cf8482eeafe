//! `caskdrop`: the command-line tool over the caskdrop library. It parses arguments, calls one
//! library function per subcommand and prints or writes what comes back: data on stdout, status
//! and progress on stderr, files through [`output`] (atomic, never over an input).
//!
//! Exit codes: 0 ran (PASS or no verdict), 1 ran and a verdict is FAIL (or a drop did not finish,
//! or a calibration is rejected), 2 usage or input error, 3 an output could not be written.

use anyhow::Result;
use caskdrop::commands::{self, CheckSpec, DeckSource, DropSpec, FdSpec};
use caskdrop::report::drop::{
    accelerogram_csv, drop_json, drop_table, history_csv, ACCELEROGRAM_RATE_HZ,
};
use caskdrop::report::fd::{check_tables, fd_table};
use caskdrop::report::table::Metadata;
use caskdrop::{DropOptions, End, Friction, FrictionSpec, Model, UnitSystem};
use clap::{Parser, Subcommand, ValueEnum};
use output::{status, FileOut, OutDir, Plan, Printer};
use std::path::PathBuf;

mod accel;
mod args;
mod compare;
mod design;
mod flags;
mod output;
mod size;
mod validate;

/// Exit code: the run finished and a verdict is FAIL (see the README, "Exit codes").
const EXIT_FAIL: i32 = 1;
/// Exit code: a usage or input error (clap's own usage errors exit 2 too).
const EXIT_INPUT: i32 = 2;
/// Exit code: an output (a file or stdout) could not be written.
const EXIT_OUTPUT: i32 = 3;

/// How a command that ran ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// PASS, or no verdict (exit 0)
    Done,
    /// a verdict is FAIL, a drop did not finish or a calibration is rejected (exit 1)
    Fail,
}

#[derive(Parser)]
#[command(
    name = "caskdrop",
    version,
    about = "Impact-limiter crush and 9 m drop prediction for transport packages (interpenetration F-d model)",
    long_about = "caskdrop predicts how a transport package with crushable honeycomb impact limiters responds to the regulatory 9 m drop onto an unyielding target, by the interpenetration force-crush model of Singh, Soler and Bullard (HI-STAR 100). Without a DECK every command uses the built-in HI-STAR 100-like example (geometry inferred)."
)]
struct Cli {
    /// Units of every printed table: us (in, lb, kip, psi) or si (mm, kg, kN, MPa)
    #[arg(long, global = true, value_enum, default_value = "us")]
    units: Units,
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum Units {
    Us,
    Si,
}

impl From<Units> for UnitSystem {
    fn from(u: Units) -> Self {
        match u {
            Units::Us => UnitSystem::Us,
            Units::Si => UnitSystem::Si,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum Which {
    Top,
    Bottom,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a deck and print its derived quantities (mass, radius of gyration, L/k,
    /// CG-over-corner angle, available crush at 0, 15, CGOC and 90 deg)
    Check {
        /// input deck (TOML); the built-in example when omitted
        deck: Option<PathBuf>,
        /// build the replica at this scale (lengths s, masses s^3, inertia s^5)
        #[arg(long, default_value = "1", value_parser = args::scale)]
        scale: f64,
    },
    /// Static force-crush curve of a limiter at a drop angle (paper section 4)
    Fd {
        /// input deck (TOML); the built-in example when omitted
        deck: Option<PathBuf>,
        /// drop angle: angle of the package axis with the target, deg (0 = side, 90 = end)
        #[arg(long, allow_hyphen_values = true, value_parser = args::theta)]
        theta: f64,
        /// replica scale (e.g. 0.125 for the paper's 1/8-scale static tests)
        #[arg(long, default_value = "1", value_parser = args::scale)]
        scale: f64,
        /// which limiter
        #[arg(long, value_enum, default_value = "top")]
        limiter: Which,
        /// write every point of the curve to this CSV file (- for stdout: the table then goes to
        /// stderr)
        #[arg(long, value_parser = output::file_arg())]
        csv: Option<FileOut>,
        /// print every n-th point, 1 to 100000 (the CSV has all)
        #[arg(long, default_value = "20", value_parser = args::every)]
        every: usize,
        /// crush increments from 0 to the available crush, 2 to 100000
        #[arg(long, default_value = "400", value_parser = args::steps)]
        steps: usize,
    },
    /// Simulate a 9 m drop at an angle: single impact or slapdown (paper section 6)
    Drop {
        /// input deck (TOML); the built-in example when omitted
        deck: Option<PathBuf>,
        /// drop angle: angle of the package axis with the target, deg (0 = side, 90 = end);
        /// the top limiter strikes first
        #[arg(long, allow_hyphen_values = true, value_parser = args::theta)]
        theta: f64,
        /// replica scale (e.g. 0.25 for the paper's quarter-scale drop tests)
        #[arg(long, default_value = "1", value_parser = args::scale)]
        scale: f64,
        #[command(flatten)]
        model: ModelFlags,
        /// write the time history (history.csv) and the summary (summary.csv, summary.json) to
        /// this folder (replaced as a whole)
        #[arg(long, value_parser = output::dir_arg())]
        out: Option<PathBuf>,
    },
    /// Analyse a drop-test accelerogram: filter, pulse metrics, scale-up to full size
    Accel(accel::AccelArgs),
    /// Compare a drop-test accelerogram with the prediction for the same case: metrics side by
    /// side with errors, Sprague-Geers curve errors, SVG overlay
    Compare(compare::CompareArgs),
    /// Run the drop tests of Table 1 on the test article and compare with the measurements and
    /// the paper's predictions (paper section 6)
    Validate(validate::ValidateArgs),
    /// Fit deck parameters (zone crush strengths, dynamic multiplier, lock-up strain) to measured
    /// drop tests by least squares and write the calibrated deck
    Calibrate(validate::CalibrateArgs),
    /// Design envelope: drops over 0..90 deg for every tolerance case (crush strength, weight,
    /// temperature), governing cases, verdict, attachment demand, optional Monte Carlo
    Design(design::DesignArgs),
    /// Self-contained HTML report of the design study (inline SVG plots, tables as CSV/JSON)
    Report(design::ReportArgs),
    /// Size the zone crush strengths: the strengths (within bounds, ties allowed) for which every
    /// criterion passes over the whole design study with the margins asked for, optimising the
    /// objective; writes the sized deck, or says why nothing passes
    Size(size::SizeArgs),
}

/// The dynamic model, as every command takes it (`--model planar|paper`).
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ModelArg {
    /// the planar rigid-body model (3 degrees of freedom, every angle, to rest)
    Planar,
    /// the paper's three-step model (section 6)
    Paper,
}

impl ModelArg {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelArg::Paper => "paper",
            ModelArg::Planar => "planar",
        }
    }
}

/// The model flags every simulating command takes; each model's options travel with it.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelFlags {
    /// dynamic model: planar (3-DOF rigid body, every angle, run to rest; the default) or
    /// paper (the three-step model of section 6)
    #[arg(long, value_enum, default_value = "planar")]
    pub model: ModelArg,
    /// planar model: friction at the target: none, stick (no slip while loaded, as the paper's
    /// pivot) or mu=0.3 (Coulomb, 0 to 5); default none
    #[arg(long, value_parser = |s: &str| s.parse::<FrictionSpec>())]
    pub friction: Option<FrictionSpec>,
    /// paper model: step 1 also turns the package and step 2 starts with the spin it gave,
    /// instead of the paper's literal zero angular velocity
    #[arg(long)]
    pub paper_spin: bool,
}

impl ModelFlags {
    /// The model with its options; an option of the other model is an error.
    pub fn model(&self) -> Result<Model> {
        match self.model {
            ModelArg::Planar => {
                if self.paper_spin {
                    anyhow::bail!("--paper-spin applies to --model paper only (the planar model turns the package by itself)");
                }
                Ok(Model::Planar {
                    friction: self.friction.map_or(Friction::None, |f| f.0),
                })
            }
            ModelArg::Paper => {
                if let Some(f) = &self.friction {
                    anyhow::bail!("--friction {f} applies to --model planar only (the paper model assumes a pivot that does not slide)");
                }
                Ok(Model::Paper {
                    carry_spin: self.paper_spin,
                })
            }
        }
    }

    /// The flags as text, to repeat on another command line.
    pub fn text(&self) -> String {
        let mut t = format!("--model {}", self.model.name());
        if let Some(f) = &self.friction {
            t.push_str(&format!(" --friction {f}"));
        }
        if self.paper_spin {
            t.push_str(" --paper-spin");
        }
        t
    }
}

fn main() {
    let cli = Cli::parse();
    let code = match run(cli).and_then(|o| Printer::Stdout.flush().map(|()| o)) {
        Ok(Outcome::Done) => 0,
        Ok(Outcome::Fail) => EXIT_FAIL,
        Err(e) => {
            status(&format!("error: {}", flags::message(&e)));
            if output::is_output_failure(&e) {
                EXIT_OUTPUT
            } else {
                EXIT_INPUT
            }
        }
    };
    std::process::exit(code);
}

/// The deck's text and the name it is reported under (the file, or the built-in example).
pub fn deck_source(deck: Option<&std::path::Path>) -> Result<(String, String)> {
    Ok(source(&deck.map(std::path::Path::to_path_buf)).text()?)
}

/// The command line as run, with the program named `caskdrop`.
pub fn command_line() -> String {
    std::env::args()
        .enumerate()
        .map(|(i, s)| {
            if i == 0 {
                "caskdrop".to_string()
            } else if s.contains([' ', '"', '\'']) {
                format!("'{s}'")
            } else {
                s
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The metadata every output file of this run carries: version, deck and its SHA-256, command,
/// model, units, date.
pub fn metadata(deck: Option<&std::path::Path>, model: &str, u: UnitSystem) -> Result<Metadata> {
    let (text, name) = deck_source(deck)?;
    Ok(Metadata::new(&name, &text, &command_line(), model, u).dated_now())
}

/// The deck a command reads: the file given, else the built-in example.
fn source(deck: &Option<PathBuf>) -> DeckSource {
    deck.clone().map_or(DeckSource::Builtin, DeckSource::File)
}

fn run(cli: Cli) -> Result<Outcome> {
    let u: UnitSystem = cli.units.into();
    match cli.command {
        Command::Accel(a) => accel::run(&a, u),
        Command::Compare(a) => compare::run(&a, u),
        Command::Validate(a) => validate::run_validate(&a, u),
        Command::Calibrate(a) => validate::run_calibrate(&a, u),
        Command::Design(a) => design::run_design(&a, u),
        Command::Report(a) => design::run_report(&a, u, &command_line()),
        Command::Size(a) => size::run_size(&a, u, &command_line()),
        Command::Check { deck, scale } => {
            let out = commands::check(&CheckSpec {
                deck: source(&deck),
                scale,
            })?;
            for t in check_tables(&out.package, &out.source, u) {
                writeln!(Printer::Stdout, "{}", t.to_text())?;
            }
            Ok(Outcome::Done)
        }
        Command::Fd {
            deck,
            theta,
            scale,
            limiter,
            csv,
            every,
            steps,
        } => {
            let text = Plan::default()
                .input("deck", deck.as_deref())
                .file("--csv", csv.as_ref())
                .check()?;
            let limiter = match limiter {
                Which::Top => End::Top,
                Which::Bottom => End::Bottom,
            };
            let out = commands::fd(&FdSpec {
                deck: source(&deck),
                theta_deg: theta,
                scale,
                limiter,
                steps,
            })?;
            let (p, c) = (&out.package, &out.curve);
            if let Some(o) = &csv {
                let meta = metadata(deck.as_deref(), "static (no dynamics)", u)?;
                o.write(
                    fd_table(p, limiter, c, u, 1)
                        .to_csv_with(Some(&meta))
                        .as_bytes(),
                )?;
            }
            writeln!(text, "{}", fd_table(p, limiter, c, u, every).to_text())?;
            if let Some(FileOut::File(path)) = &csv {
                status(&format!("wrote {}", path.display()));
            }
            Ok(Outcome::Done)
        }
        Command::Drop {
            deck,
            theta,
            scale,
            model,
            out,
        } => {
            let m = model.model()?;
            Plan::default()
                .input("deck", deck.as_deref())
                .folder("--out", out.as_deref())
                .check()?;
            let dir = out.as_deref().map(OutDir::prepare).transpose()?;
            let run = commands::drop(&DropSpec {
                deck: source(&deck),
                theta_deg: theta,
                scale,
                options: DropOptions {
                    model: m,
                    ..DropOptions::default()
                },
            })?;
            let (p, r) = (&run.package, &run.response);
            let what = caskdrop::report::model_text(&m);
            let t = drop_table(p, theta, r, u, &what);
            if let Some(dir) = dir {
                let meta = metadata(deck.as_deref(), &what, u)?;
                dir.write("history.csv", history_csv(r).as_bytes())?;
                dir.write(
                    "accelerogram.csv",
                    accelerogram_csv(p, r, ACCELEROGRAM_RATE_HZ).as_bytes(),
                )?;
                dir.write("summary.csv", t.to_csv_with(Some(&meta)).as_bytes())?;
                dir.write(
                    "summary.json",
                    serde_json::to_string_pretty(&drop_json(p, theta, &m, r, &t, &meta))?
                        .as_bytes(),
                )?;
                dir.commit()?;
            }
            writeln!(Printer::Stdout, "{}", t.to_text())?;
            if let Some(out) = &out {
                status(&format!(
                    "wrote {}: history.csv (SI), accelerogram.csv (readings at the CG and the ends, for caskdrop accel), summary.csv, summary.json",
                    out.display()
                ));
            }
            // the verdict: bottoming or a peak over the limit; a run cut by the time limit did
            // not finish
            Ok(if run.passed() {
                Outcome::Done
            } else {
                Outcome::Fail
            })
        }
    }
}
