//! The report of a drop-test accelerogram against caskdrop's prediction (`caskdrop compare`):
//! metrics side by side with their errors, the Sprague-Geers curve measure, and the SVG overlay.

use super::accel::decimate;
use crate::accelerogram::TestComparison;
use crate::commands::CompareOutput;
use crate::package::inferred_note;
use crate::plot::{LinePlot, PlotError, Series};
use crate::table::{num, q, Table};
use crate::units::{Shown, UnitSystem, G0};

/// Metrics side by side with the errors of the prediction against the measurement.
pub fn compare_table(c: &TestComparison, u: UnitSystem) -> Table {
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
pub fn compare_svg(c: &TestComparison) -> Result<String, PlotError> {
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
    plot.to_svg()
}

/// The table of a [`crate::commands::compare`] output: [`compare_table`] titled with the record,
/// the package, the angle and the model, and the inferred-geometry note when it applies.
pub fn compare_output_table(o: &CompareOutput, u: UnitSystem) -> Table {
    let c = &o.comparison;
    let mut t = compare_table(c, u);
    t.title = format!(
        "caskdrop compare: {} against {} at theta = {} deg ({})",
        c.source,
        o.package.name,
        o.theta_deg,
        crate::report::model_text(&o.model)
    );
    if let Some(n) = inferred_note(&o.package) {
        t.note(n);
    }
    t
}

/// The JSON of a comparison of a record with the prediction: the run's metadata, the record's
/// (`record`), the units (SI), the comparison and its table in unit system `u`.
pub fn compare_json(
    o: &CompareOutput,
    u: UnitSystem,
    meta: &crate::table::Metadata,
    record: serde_json::Value,
) -> serde_json::Value {
    serde_json::json!({
        "metadata": meta,
        "record": record,
        "units": "SI: accelerations m/s^2 (histories in g), times s, lengths m, velocities m/s",
        "comparison": o.comparison,
        "table": compare_output_table(o, u).to_json_with(None),
    })
}
