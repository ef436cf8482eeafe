//! The report of an analysed drop-test accelerogram (`caskdrop accel`): pulse metrics per
//! channel as tested and at full size, the velocity check, warnings, and the SVG overlay of the
//! filtered channels.

use std::fmt::Write as _;

use crate::accelerogram::{AccelReport, Accelerogram};
use crate::plot::{LinePlot, PlotError, Series};
use crate::table::{num, q, Cell, Table};
use crate::units::{Shown, UnitSystem, G0};

/// Largest number of points drawn per series (min/max per bucket keeps the peaks).
pub const PLOT_POINTS: usize = 4000;

/// Pulse metrics per channel (and the CG fit), as tested or at full size, in unit system `u`.
pub fn metrics_table(r: &AccelReport, full: bool, limit: Option<f64>, u: UnitSystem) -> Table {
    let mut t = Table::with_headers(
        if full {
            format!(
                "Full size (acceleration x s, time / s, crush / s; s = {}):",
                r.scale
            )
        } else {
            format!("As tested (scale s = {}):", r.scale)
        },
        vec![
            "channel".into(),
            u.header("pos", Shown::Position),
            "peak [g]".into(),
            "t_peak [ms]".into(),
            "start [ms]".into(),
            "duration [ms]".into(),
            u.header("dv", Shown::Velocity),
            u.header("crush", Shown::Length),
            "flag".into(),
        ],
    );
    for c in r.channels.iter().chain(r.cg_fit.iter()) {
        let m = if full { c.full_size } else { c.as_tested };
        let mut row: Vec<Cell> = vec![
            c.name.clone().into(),
            c.position_m
                .map_or(Cell::Empty, |x| q(u, Shown::Position, x)),
        ];
        match m {
            Some(m) => {
                row.extend([
                    q(u, Shown::Decel, m.peak / G0),
                    q(u, Shown::TimeMs, m.time_of_peak),
                    q(u, Shown::TimeMs, m.start),
                    q(u, Shown::TimeMs, m.duration),
                    q(u, Shown::Velocity, m.delta_v),
                    q(u, Shown::Length, m.max_crush),
                    match limit {
                        Some(l) if full && m.peak > l => "> LIMIT".into(),
                        _ => Cell::Empty,
                    },
                ]);
            }
            None => {
                row.extend(std::iter::repeat_n(Cell::Empty, 6));
                row.push("no pulse".into());
            }
        }
        t.row(row);
    }
    t
}

/// The printed report: header, metrics as tested and at full size, velocity check, warnings,
/// in unit system `u`.
pub fn accel_text(r: &AccelReport, limit: Option<f64>, u: UnitSystem) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "caskdrop accel: {}", r.source);
    let _ = writeln!(
        s,
        "  {} samples at {:.1} Hz; filter: {}",
        r.n_samples, r.sample_rate_hz, r.filter
    );
    let _ = writeln!(s, "  scale: {}", r.scale_rule);
    let _ = writeln!(s, "  filter at full size: {}", r.filter_full_size);
    let _ = writeln!(
        s,
        "  duration: from the 10 %-50 % edge lines extrapolated to zero; crush: double integral \
         from {}; gravity {}",
        if r.impact_speed_mps.is_some() {
            "the impact speed"
        } else {
            "v0 = dv (at rest at the end)"
        },
        if r.gravity_subtracted {
            "subtracted"
        } else {
            "not subtracted"
        }
    );
    let _ = writeln!(
        s,
        "  deceleration: the accelerometer reading (specific force) along the package axis, in g"
    );
    if let (Some(h), Some(v)) = (r.drop_height_m, r.impact_speed_mps) {
        let _ = writeln!(
            s,
            "  drop height {}: impact speed sqrt(2 g h) = {}",
            u.show(Shown::Height, h),
            u.show(Shown::Velocity, v)
        );
    }
    let _ = writeln!(s);
    s.push_str(&metrics_table(r, false, limit, u).to_text());
    let _ = writeln!(s);
    s.push_str(&metrics_table(r, true, limit, u).to_text());
    if let Some(l) = limit {
        let _ = writeln!(s, "  design limit {:.2} g (full size)", l / G0);
    }
    if r.impact_speed_mps.is_some() {
        let mut v = Table::with_headers(
            "Velocity check (dv against the impact speed):",
            vec![
                "channel".into(),
                u.header("v_i", Shown::Velocity),
                u.header("dv", Shown::Velocity),
                "dv/v_i [-]".into(),
                u.header("rebound", Shown::Velocity),
                "restitution [-]".into(),
            ],
        );
        for c in r.channels.iter().chain(r.cg_fit.iter()) {
            if let Some(x) = c.velocity_check {
                v.row(vec![
                    c.name.clone().into(),
                    q(u, Shown::Velocity, x.impact_speed),
                    q(u, Shown::Velocity, x.delta_v),
                    num(x.ratio, 3),
                    q(u, Shown::Velocity, x.rebound_speed),
                    num(x.restitution, 3),
                ]);
            }
        }
        let _ = writeln!(s);
        s.push_str(&v.to_text());
    }
    if let Some(rms) = r.cg_fit_rms_residual {
        let _ = writeln!(
            s,
            "\nCG fit a = a_cg + alpha x: rms residual {:.3} g",
            rms / G0
        );
    }
    if !r.warnings.is_empty() {
        s.push_str("\nWarnings:\n");
        for w in &r.warnings {
            let _ = writeln!(s, "  - {w}");
        }
    }
    s
}

/// Min/max decimation to at most about `PLOT_POINTS` points, keeping every bucket's extremes.
pub fn decimate(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    let bucket = (2 * n).div_ceil(PLOT_POINTS).max(1);
    if bucket <= 1 {
        return t.iter().copied().zip(y.iter().copied()).collect();
    }
    let mut out = Vec::with_capacity(PLOT_POINTS + 2);
    for start in (0..n).step_by(bucket) {
        let end = (start + bucket).min(n);
        let (mut imin, mut imax) = (start, start);
        for i in start..end {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (a, b) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((t[a], y[a]));
        if b != a {
            out.push((t[b], y[b]));
        }
    }
    out
}

/// Overlay of the filtered channels, full size, deceleration in g against time in ms.
pub fn accel_svg(
    r: &AccelReport,
    filtered: &Accelerogram,
    limit: Option<f64>,
) -> Result<String, PlotError> {
    let s = r.scale;
    let t_ms: Vec<f64> = filtered.time.iter().map(|t| t / s * 1e3).collect();
    let mut plot = LinePlot::new(
        format!(
            "{}: full size (s = {}), {}",
            r.source,
            s,
            r.filter.split(" (").next().unwrap_or("")
        ),
        "time, full size [ms]",
        "deceleration, full size [g]",
    );
    for (c, rep) in filtered
        .channels
        .iter()
        .zip(r.channels.iter().chain(r.cg_fit.iter()))
    {
        let pol = rep.as_tested.map_or(1.0, |m| m.polarity);
        let y: Vec<f64> = c.accel.iter().map(|a| pol * a * s / G0).collect();
        let series = Series::new(c.name.clone(), decimate(&t_ms, &y));
        plot = plot.with_series(if c.name == "CG (fit)" {
            series.dashed()
        } else {
            series
        });
    }
    if let Some(l) = limit {
        plot = plot.with_limit(format!("limit {:.1} g", l / G0), l / G0);
    }
    plot.to_svg()
}

/// The JSON of a record's analysis: the record's metadata `meta` (the caller's: the record file
/// and its hash), the units (SI) and the report.
pub fn accel_json(r: &AccelReport, meta: serde_json::Value) -> serde_json::Value {
    serde_json::json!({
        "metadata": meta,
        "units": "SI: accelerations m/s^2, times s, lengths m, velocities m/s",
        "report": r,
    })
}
