//! `caskdrop`: the command-line tool over the caskdrop library. It parses arguments, calls one
//! library function per subcommand and prints or writes what comes back.

use anyhow::{bail, Context, Result};
use caskdrop::crush::{drop_angle, CrushCurve, CrushSettings};
use caskdrop::deck::{builtin_example, load_deck, HISTAR100_NAME};
use caskdrop::dynamics::{Friction, Model};
use caskdrop::package::{End, Package};
use caskdrop::pipeline::{run_drop, DropOptions};
use caskdrop::report::drop::drop_table;
use caskdrop::report::fd::{check_tables, fd_table};
use caskdrop::units::UnitSystem;
use clap::{Parser, Subcommand, ValueEnum};
use std::path::{Path, PathBuf};

mod accel;
mod compare;
mod design;
mod validate;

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
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
    },
    /// Static force-crush curve of a limiter at a drop angle (paper section 4)
    Fd {
        /// input deck (TOML); the built-in example when omitted
        deck: Option<PathBuf>,
        /// drop angle: angle of the package axis with the target, deg (0 = side, 90 = end)
        #[arg(long, allow_hyphen_values = true)]
        theta: f64,
        /// replica scale (e.g. 0.125 for the paper's 1/8-scale static tests)
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
        /// which limiter
        #[arg(long, value_enum, default_value = "top")]
        limiter: Which,
        /// write every point of the curve to this CSV file
        #[arg(long)]
        csv: Option<PathBuf>,
        /// print every n-th point (the CSV has all)
        #[arg(long, default_value_t = 20)]
        every: usize,
        /// crush increments from 0 to the available crush
        #[arg(long, default_value_t = 400)]
        steps: usize,
    },
    /// Simulate a 9 m drop at an angle: single impact or slapdown (paper section 6)
    Drop {
        /// input deck (TOML); the built-in example when omitted
        deck: Option<PathBuf>,
        /// drop angle: angle of the package axis with the target, deg (0 = side, 90 = end);
        /// the top limiter strikes first
        #[arg(long, allow_hyphen_values = true)]
        theta: f64,
        /// replica scale (e.g. 0.25 for the paper's quarter-scale drop tests)
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
        #[command(flatten)]
        model: ModelFlags,
        /// write the time history (history.csv) and the summary (summary.csv, summary.json) here
        #[arg(long)]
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
    /// pivot) or mu=0.3 (Coulomb); default none
    #[arg(long)]
    pub friction: Option<String>,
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
                    bail!("--paper-spin applies to --model paper only (the planar model turns the package by itself)");
                }
                let friction = match &self.friction {
                    Some(f) => parse_friction(f)?,
                    None => Friction::None,
                };
                Ok(Model::Planar { friction })
            }
            ModelArg::Paper => {
                if let Some(f) = &self.friction {
                    bail!("--friction {f} applies to --model planar only (the paper model assumes a pivot that does not slide)");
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

fn parse_friction(s: &str) -> Result<Friction> {
    match s {
        "none" => Ok(Friction::None),
        "stick" => Ok(Friction::Stick),
        _ => match s.strip_prefix("mu=").map(str::parse::<f64>) {
            Some(Ok(mu)) if mu.is_finite() && mu >= 0.0 => Ok(Friction::Coulomb(mu)),
            _ => bail!("--friction {s}: expected none, stick or mu=VALUE with a coefficient >= 0 (e.g. mu=0.3)"),
        },
    }
}

fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(cli) {
        eprintln!("error: {e:#}");
        std::process::exit(2);
    }
}

fn load(deck: &Option<PathBuf>, scale: f64) -> Result<(Package, String)> {
    if !(scale.is_finite() && scale > 0.0) {
        bail!("--scale {scale}: expected a positive number (e.g. 0.25 for a quarter-scale model)");
    }
    let (p, name) = match deck {
        Some(path) => (load_deck(path)?, path.display().to_string()),
        None => (builtin_example()?, HISTAR100_NAME.to_string()),
    };
    Ok((if scale == 1.0 { p } else { p.scaled(scale) }, name))
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

fn run(cli: Cli) -> Result<()> {
    let u: UnitSystem = cli.units.into();
    match cli.command {
        Command::Accel(a) => accel::run(&a)?,
        Command::Compare(a) => compare::run(&a, u)?,
        Command::Validate(a) => validate::run_validate(&a)?,
        Command::Calibrate(a) => validate::run_calibrate(&a)?,
        Command::Design(a) => design::run_design(&a, u)?,
        Command::Report(a) => {
            let cmd: Vec<String> = std::env::args().collect();
            design::run_report(&a, u, &cmd.join(" "))?
        }
        Command::Check { deck, scale } => {
            let (p, name) = load(&deck, scale)?;
            for t in check_tables(&p, &name, u) {
                println!("{}", t.to_text());
            }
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
            let th = drop_angle(theta)?;
            let (p, _) = load(&deck, scale)?;
            let end = match limiter {
                Which::Top => End::Top,
                Which::Bottom => End::Bottom,
            };
            let settings = CrushSettings {
                steps,
                ..CrushSettings::default()
            };
            let c = CrushCurve::compute(&p.limiter(end).geometry, &p.materials, th, settings)?;
            let t = fd_table(&p, end, &c, u, every);
            println!("{}", t.to_text());
            if let Some(path) = csv {
                write(&path, &fd_table(&p, end, &c, u, 1).to_csv())?;
                println!("wrote {}", path.display());
            }
        }
        Command::Drop {
            deck,
            theta,
            scale,
            model,
            out,
        } => {
            let m = model.model()?;
            let (p, _) = load(&deck, scale)?;
            let o = DropOptions {
                model: m,
                ..DropOptions::default()
            };
            let (r, _) = run_drop(&p, theta, &o)?;
            let what = caskdrop::validation::report::model_text(&m);
            let t = drop_table(&p, theta, &r, u, &what);
            println!("{}", t.to_text());
            if let Some(dir) = out {
                std::fs::create_dir_all(&dir)
                    .with_context(|| format!("cannot create {}", dir.display()))?;
                let hist = dir.join("history.csv");
                let file = std::fs::File::create(&hist)
                    .with_context(|| format!("cannot write {}", hist.display()))?;
                r.to_csv(std::io::BufWriter::new(file))
                    .with_context(|| format!("cannot write {}", hist.display()))?;
                write(&dir.join("summary.csv"), &t.to_csv())?;
                write(
                    &dir.join("summary.json"),
                    &serde_json::to_string_pretty(&serde_json::json!({
                        "theta_deg": theta,
                        "model": m,
                        "outcome": r.outcome,
                        "impacts": r.impacts,
                        "energy": r.energy,
                        "events": r.events,
                        "warnings": r.warnings,
                    }))?,
                )?;
                println!("wrote {}, summary.csv, summary.json", hist.display());
            }
        }
    }
    Ok(())
}
