//! `caskdrop compare`: a drop-test accelerogram against caskdrop's prediction for the same case,
//! metrics side by side with their errors, a curve-shape measure and an SVG overlay.

use std::path::PathBuf;

use crate::accel::{with_unit_flags, RecordArgs};
use crate::args;
use crate::output::{self, status, FileOut, Plan};
use crate::Outcome;
use anyhow::Result;
use caskdrop::commands::{self, CompareSpec, DeckSource};
use caskdrop::report::compare::{compare_json, compare_output_table, compare_svg};
use caskdrop::report::model_text;
use caskdrop::{DropOptions, UnitSystem};

/// Arguments of `caskdrop compare`.
#[derive(Debug, Clone, clap::Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub record: RecordArgs,
    /// Input deck of the full-size package (TOML); the built-in example when omitted
    #[arg(long)]
    pub deck: Option<PathBuf>,
    /// Drop angle of the test, deg (0 = side, 90 = end)
    #[arg(long, allow_hyphen_values = true, value_parser = args::theta)]
    pub theta: f64,
    /// Channel to compare (default: the CG fit when positions are known, else the first)
    #[arg(long)]
    pub channel: Option<String>,
    #[command(flatten)]
    pub model: crate::ModelFlags,
    /// Write the overlay of measured and predicted deceleration (full size) to this SVG file (-
    /// for stdout: the table then goes to stderr)
    #[arg(long, value_parser = output::file_arg())]
    pub svg: Option<FileOut>,
    /// Write the comparison as JSON (SI units) to this file (- for stdout)
    #[arg(long, value_parser = output::file_arg())]
    pub json: Option<FileOut>,
}

/// Run `caskdrop compare`.
pub fn run(args: &CompareArgs, u: UnitSystem) -> Result<Outcome> {
    let text = Plan::default()
        .input("record", Some(&args.record.file))
        .input("--deck", args.deck.as_deref())
        .file("--svg", args.svg.as_ref())
        .file("--json", args.json.as_ref())
        .check()?;
    let spec = CompareSpec {
        record: args.record.spec(),
        deck: args
            .deck
            .clone()
            .map_or(DeckSource::Builtin, DeckSource::File),
        theta_deg: args.theta,
        channel: args.channel.clone(),
        options: DropOptions {
            model: args.model.model()?,
            ..DropOptions::default()
        },
    };
    let out = commands::compare(&spec).map_err(with_unit_flags)?;
    let t = compare_output_table(&out, u);
    if let Some(o) = &args.json {
        let mut meta = crate::metadata(args.deck.as_deref(), &model_text(&out.model), u)?;
        meta.command = crate::command_line();
        o.write(
            serde_json::to_string_pretty(&compare_json(
                &out,
                u,
                &meta,
                crate::accel::record_metadata(&args.record.file, u),
            ))?
            .as_bytes(),
        )?;
    }
    if let Some(o) = &args.svg {
        o.write(compare_svg(&out.comparison)?.as_bytes())?;
    }
    writeln!(text, "{}", t.to_text())?;
    for (what, o) in [("JSON", &args.json), ("SVG", &args.svg)] {
        if let Some(FileOut::File(p)) = o {
            status(&format!("{what} written to {}", p.display()));
        }
    }
    Ok(Outcome::Done)
}
