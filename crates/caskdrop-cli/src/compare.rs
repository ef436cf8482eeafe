//! `caskdrop compare`: a drop-test accelerogram against caskdrop's prediction for the same case,
//! metrics side by side with their errors, a curve-shape measure and an SVG overlay.

use std::path::PathBuf;

use crate::args;
use crate::output::{self, status, FileOut, Plan};
use crate::Outcome;
use anyhow::Result;
use caskdrop::deck::{builtin_example, load_deck};
use caskdrop::pipeline::{run_drop, DropOptions};
use caskdrop::plot::{LinePlot, Series};
use caskdrop::report::fd::inferred_note;
use caskdrop::report::table::{num, q, Table};
use caskdrop::testdata::{compare_with_prediction, TestComparison};
use caskdrop::units::{Shown, UnitSystem, G0};

use crate::accel::{decimate, RecordArgs};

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
    let (rec, opts) = args.record.load()?;
    let full = match &args.deck {
        Some(p) => load_deck(p)?,
        None => builtin_example()?,
    };
    // the article as tested: the replica at the record's scale, the deck's drop height unless
    // --height says otherwise
    let mut tested = if opts.scale == 1.0 {
        full.clone()
    } else {
        full.scaled(opts.scale)
    };
    if let Some(h) = opts.drop_height {
        tested.drop_height = h;
    }
    let mut opts = opts;
    opts.drop_height = Some(tested.drop_height);
    let o = DropOptions {
        model: args.model.model()?,
        ..DropOptions::default()
    };
    let o_model = o.model;
    let (r, _) = run_drop(&tested, args.theta, &o)?;
    let c = compare_with_prediction(&rec, &opts, args.channel.as_deref(), &r)?;
    let mut t = table(&c, u);
    t.title = format!(
        "caskdrop compare: {} against {} at theta = {} deg ({})",
        c.source,
        full.name,
        args.theta,
        caskdrop::validation::report::model_text(&o.model)
    );
    if let Some(n) = inferred_note(&full) {
        t.note(n);
    }
    if let Some(o) = &args.json {
        let mut meta = crate::metadata(
            args.deck.as_deref(),
            &caskdrop::validation::report::model_text(&o_model),
            u,
        )?;
        meta.command = crate::command_line();
        o.write(
            serde_json::to_string_pretty(&serde_json::json!({
                "metadata": meta,
                "record": crate::accel::record_metadata(&args.record.file, u),
                "units": "SI: accelerations m/s^2 (histories in g), times s, lengths m, velocities m/s",
                "comparison": c,
                "table": t.to_json_with(None),
            }))?
            .as_bytes(),
        )?;
    }
    if let Some(o) = &args.svg {
        o.write(overlay(&c)?.as_bytes())?;
    }
    writeln!(text, "{}", t.to_text())?;
    for (what, o) in [("JSON", &args.json), ("SVG", &args.svg)] {
        if let Some(FileOut::File(p)) = o {
            status(&format!("{what} written to {}", p.display()));
        }
    }
    Ok(Outcome::Done)
}

/// Metrics side by side with the errors of the prediction against the measurement.
pub fn table(c: &TestComparison, u: UnitSystem) -> Table {
    let mut t = Table::new(
        "",
        &[
            "quantity (full size)",
            "unit",
            "measured",
            "predicted",
            "error [%]",
        ],
    );
    let (m, p) = (&c.measured, &c.predicted);
    let mut row = |name: &str, what: Shown, mv: f64, pv: f64| {
        t.row(vec![
            name.into(),
            u.unit(what).into(),
            q(u, what, mv),
            q(u, what, pv),
            num((pv / mv - 1.0) * 100.0, 1),
        ]);
    };
    row("peak deceleration", Shown::Decel, m.peak / G0, p.peak / G0);
    row(
        "time of peak from pulse start",
        Shown::TimeMs,
        m.time_of_peak - m.start,
        p.time_of_peak - p.start,
    );
    row(
        "duration, edge lines",
        Shown::TimeMs,
        m.duration,
        p.duration,
    );
    row(
        "width at 10 % of peak",
        Shown::TimeMs,
        m.width_10,
        p.width_10,
    );
    row("velocity change", Shown::Velocity, m.delta_v, p.delta_v);
    row(
        "crush by double integration",
        Shown::Length,
        m.max_crush,
        p.max_crush,
    );
    t.note(format!(
        "Sprague-Geers: magnitude {:+.3}, phase {:.3}, combined {:.3} (0 = identical), over {} points",
        c.curve.magnitude, c.curve.phase, c.curve.combined, c.curve.n_points
    ));
    t.note(format!(
        "channel {}{}; filter {} applied to both; scale s = {}: full size = acceleration x s, time / s, crush / s; aligned at the pulse starts",
        c.channel,
        c.position_m.map_or(String::new(), |x| format!(" at x = {} from the CG", u.show(Shown::Position, x))),
        c.filter,
        c.scale
    ));
    t.note("predicted: the accelerometer reading (specific force, deceleration + 1 g) of the rigid body at the channel's position");
    for w in &c.warnings {
        t.note(format!("WARNING: {w}"));
    }
    t
}

/// SVG overlay of the two full-size histories.
pub fn overlay(c: &TestComparison) -> Result<String> {
    let (mt, ma): (Vec<f64>, Vec<f64>) = c
        .measured_history
        .iter()
        .map(|&(t, a)| (t * 1e3, a))
        .unzip();
    let (pt, pa): (Vec<f64>, Vec<f64>) = c
        .predicted_history
        .iter()
        .map(|&(t, a)| (t * 1e3, a))
        .unzip();
    let plot = LinePlot::new(
        format!(
            "{}: {} vs caskdrop, full size (s = {})",
            c.source, c.channel, c.scale
        ),
        "time from pulse start, full size [ms]",
        "deceleration, full size [g]",
    )
    .with_series(Series::new("measured (filtered)", decimate(&mt, &ma)))
    .with_series(Series::new("caskdrop (same filter)", decimate(&pt, &pa)).dashed());
    Ok(plot.to_svg()?)
}
