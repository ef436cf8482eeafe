//! `caskdrop accel`: read a drop-test accelerogram, filter it, print pulse metrics per channel
//! (as tested and at full size), optionally write JSON and an SVG overlay plot.

use std::path::PathBuf;

use crate::output::{self, status, FileOut, Plan};
use crate::{args, Outcome};
use anyhow::Result;
use caskdrop::commands::{
    self, AccelOutput, AccelSpec, AnalysisOptions, CommandError, FilterSpec, ImportOptions,
};
use caskdrop::report::accel::{accel_json, accel_svg, accel_text};
use caskdrop::report::table::{sha256_hex, utc_now};
use caskdrop::UnitSystem;

/// The record and how to read, filter and scale it (shared by `accel` and `compare`).
#[derive(Debug, Clone, clap::Args)]
pub struct RecordArgs {
    /// Accelerogram CSV: a time column then one column per channel, units in the header
    /// (`time [ms], A1 [g], A2 [m/s2]`) or by --time-unit / --accel-unit
    pub file: PathBuf,
    /// Filter: cfc60, cfc180, cfc600, cfc1000, butter:ORDER:CUTOFF_HZ, or none
    #[arg(long, default_value = "none", value_parser = |s: &str| s.parse::<FilterSpec>())]
    pub filter: FilterSpec,
    /// Length scale of the test article, model / full size, 0.001 to 10 (0.25 or 1/4 for quarter
    /// scale)
    #[arg(long, default_value = "1", value_parser = args::scale_ratio)]
    pub scale: f64,
    /// Drop height, e.g. "9 m" or "30 ft": checks the velocity change against sqrt(2 g h)
    #[arg(long, value_parser = args::height)]
    pub height: Option<f64>,
    /// Unit of the time column when the header has none (s, ms, us)
    #[arg(long)]
    pub time_unit: Option<String>,
    /// Unit of the channels when the header has none (g, m/s2, ft/s2)
    #[arg(long)]
    pub accel_unit: Option<String>,
    /// Sensor axial position from the CG, NAME=POSITION (e.g. A1="+60 in"); repeatable
    #[arg(long = "position", value_name = "NAME=POSITION", value_parser = args::position)]
    pub positions: Vec<(String, f64)>,
    /// Subtract g from the deceleration in the integrals (sensors along the vertical)
    #[arg(long)]
    pub subtract_g: bool,
}

impl RecordArgs {
    /// The library's spec of the record: file, import and analysis options.
    pub fn spec(&self) -> AccelSpec {
        AccelSpec {
            record: self.file.clone(),
            import: ImportOptions {
                time_unit: self.time_unit.clone(),
                accel_unit: self.accel_unit.clone(),
                positions: self.positions.clone(),
            },
            analysis: AnalysisOptions {
                filter: self.filter,
                scale: self.scale,
                drop_height: self.height,
                subtract_gravity: self.subtract_g,
            },
        }
    }
}

/// A command's error, with the flags that give a record's units when the record has none (the
/// library names the column; the CLI its flags).
pub fn with_unit_flags(e: CommandError) -> anyhow::Error {
    let text = e.to_string();
    if matches!(e, CommandError::Accelerogram(_) | CommandError::Compare(_))
        && text.contains("no unit: ")
    {
        anyhow::anyhow!("{text} (--time-unit for the time column, --accel-unit for the channels)")
    } else {
        anyhow::Error::new(e)
    }
}

/// Arguments of `caskdrop accel`.
#[derive(Debug, Clone, clap::Args)]
pub struct AccelArgs {
    #[command(flatten)]
    pub record: RecordArgs,
    /// Design limit for the full-size peak, e.g. "60 g" (flagged in the table, drawn in the plot)
    #[arg(long, value_parser = args::limit)]
    pub limit: Option<f64>,
    /// Write the report as JSON (SI units) to this file (- for stdout: the table then goes to
    /// stderr)
    #[arg(long, value_parser = output::file_arg())]
    pub json: Option<FileOut>,
    /// Write an SVG plot of the filtered channels (full size) to this file (- for stdout)
    #[arg(long, value_parser = output::file_arg())]
    pub svg: Option<FileOut>,
}

/// Run `caskdrop accel`.
pub fn run(args: &AccelArgs, u: UnitSystem) -> Result<Outcome> {
    let text = Plan::default()
        .input("record", Some(&args.record.file))
        .file("--json", args.json.as_ref())
        .file("--svg", args.svg.as_ref())
        .check()?;
    let limit = args.limit;
    let AccelOutput { report, filtered } =
        commands::accel(&args.record.spec()).map_err(with_unit_flags)?;
    if let Some(o) = &args.json {
        let doc = accel_json(&report, record_metadata(&args.record.file, u));
        o.write(serde_json::to_string_pretty(&doc)?.as_bytes())?;
    }
    if let Some(o) = &args.svg {
        o.write(accel_svg(&report, &filtered, limit)?.as_bytes())?;
    }
    write!(text, "{}", accel_text(&report, limit, u))?;
    for (what, o) in [("JSON", &args.json), ("SVG", &args.svg)] {
        if let Some(FileOut::File(p)) = o {
            status(&format!("{what} written to {}", p.display()));
        }
    }
    Ok(Outcome::Done)
}

/// The metadata of a record's analysis: caskdrop's version, the command, the record (in place of
/// a deck) and its SHA-256, the units.
pub fn record_metadata(file: &std::path::Path, u: UnitSystem) -> serde_json::Value {
    let text = std::fs::read(file).unwrap_or_default();
    serde_json::json!({
        "caskdrop_version": env!("CARGO_PKG_VERSION"),
        "command": crate::command_line(),
        "record": file.display().to_string(),
        "record_sha256": sha256_hex(&text),
        "units": u.to_string(),
        "date_utc": utc_now(),
    })
}
