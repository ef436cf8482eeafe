//! Table for `caskdrop drop`: per impact, peak deceleration (contact force over weight, at the
//! CG and at each end), crush against the available crush at the limiter's own angle, duration,
//! margin to the g limit, pass or fail; the outcome of the run and the energy balance, every
//! term on its own.

use super::fd::inferred_note;
use crate::dynamics::{EndReason, ImpactKind, Outcome, Response, Warning};
use crate::package::Package;
use crate::table::{f, q, Cell, Table};
use crate::units::{Shown, UnitSystem, G0};

/// Summary of one drop.
pub fn drop_table(p: &Package, theta_deg: f64, r: &Response, u: UnitSystem, what: &str) -> Table {
    let l = |n: &str| u.header(n, Shown::Length);
    let mut tab = Table::with_headers(
        format!(
            "caskdrop drop: {} at theta = {theta_deg} deg, scale {}, {what}",
            p.name, p.scale
        ),
        vec![
            "impact".into(),
            "limiter".into(),
            "t contact [ms]".into(),
            "peak g CG [g]".into(),
            "peak g top end [g]".into(),
            "peak g bottom end [g]".into(),
            l("crush"),
            l("ext"),
            l("int"),
            l("available"),
            l("crush margin"),
            "duration [ms]".into(),
            "ends by".into(),
            "g margin [g]".into(),
            "g margin [%]".into(),
            "verdict".into(),
            "reason".into(),
        ],
    );
    let limit = p.acceptance.peak_g;
    let finished = r.outcome.finished();
    for imp in &r.impacts {
        let (verdict, reason) = if let Some(b) = imp.bottoming {
            (
                "FAIL",
                format!(
                    "BOTTOMS OUT at crush {} (available {})",
                    u.show(Shown::Length, b.crush),
                    u.show(Shown::Length, imp.available_at_max)
                ),
            )
        } else if imp.peak_g > limit {
            ("FAIL", "peak g over the limit".to_string())
        } else if !finished {
            ("did not finish", String::new())
        } else {
            ("pass", String::new())
        };
        let kind = match (imp.kind, r.impacts.len()) {
            (ImpactKind::Primary, 1) => "single",
            (ImpactKind::Primary, _) => "primary",
            (ImpactKind::Secondary, _) => "secondary",
            (ImpactKind::Later, _) => "later",
        };
        let ends = match imp.end {
            EndReason::Separation => "separation",
            EndReason::PulseEnd => "pulse end (rests)",
            EndReason::Rest => "rebound stops",
            EndReason::StepEnd => "paper step end",
            EndReason::DidNotFinish => "did not finish",
            EndReason::Bottomed => "bottoming",
        };
        let margin = limit - imp.peak_g;
        tab.row(vec![
            kind.into(),
            format!("{:?}", imp.limiter).to_lowercase().into(),
            q(u, Shown::TimeMs, imp.t_contact),
            q(u, Shown::Decel, imp.peak_g),
            q(u, Shown::Decel, imp.peak_g_top_end),
            q(u, Shown::Decel, imp.peak_g_bottom_end),
            q(u, Shown::Length, imp.max_crush),
            q(u, Shown::Length, imp.max_crush_ext),
            q(u, Shown::Length, imp.max_crush_int),
            q(u, Shown::Length, imp.available_at_max),
            q(u, Shown::Length, imp.crush_margin),
            q(u, Shown::TimeMs, imp.duration),
            ends.into(),
            q(u, Shown::Decel, margin),
            q(u, Shown::Percent, margin / limit * 100.0),
            verdict.into(),
            if reason.is_empty() {
                Cell::Empty
            } else {
                reason.into()
            },
        ]);
    }
    tab.note(match &r.outcome {
        Outcome::Rest => "run: the package comes to rest on the target".to_string(),
        Outcome::Away => {
            "run: the package moves away from the target, no further contact possible".to_string()
        }
        Outcome::ImpactOver => "run: the impact the model describes is over".to_string(),
        Outcome::Bottomed => {
            "run: stopped where a limiter BOTTOMS OUT (the overpack meets the target through it)"
                .to_string()
        }
        Outcome::DidNotFinish { reason } => format!("run: DID NOT FINISH ({reason}): no verdict"),
    });
    for imp in r.impacts.iter().skip(1) {
        tab.note(format!(
            "{:?} {:?} impact at first contact: approach velocity {}, angular velocity {:.4} rad/s",
            imp.kind,
            imp.limiter,
            u.show(Shown::Velocity, imp.contact_velocity),
            imp.angular_velocity
        ));
    }
    for imp in &r.impacts {
        if let (Some(v), Some(e)) = (imp.rebound_velocity, imp.restitution) {
            tab.note(format!(
                "{:?} {:?}: rebound velocity {} (restitution {:.3})",
                imp.kind,
                imp.limiter,
                u.show(Shown::Velocity, v),
                e
            ));
        }
    }
    for w in &r.warnings {
        tab.note(match w {
            Warning::UnloadingStiffened { limiter, deck, used } => format!(
                "warning: {limiter:?} limiter: the unloading stiffness {} is softer than the curve's tangent at the turn; {} used (lock-up)",
                u.show(Shown::Stiffness, *deck),
                u.show(Shown::Stiffness, *used)
            ),
            Warning::HighRestitution {
                limiter,
                restitution,
            } => format!(
                "warning: {limiter:?} limiter rebounds with restitution {restitution:.3} (above {}): honeycomb gives back little; check the unloading stiffness",
                crate::dynamics::RESTITUTION_WARNING
            ),
            Warning::BottomingAfterForgottenFace {
                limiter,
                forgotten_at,
                forgotten_crush,
            } => format!(
                "warning: {limiter:?} limiter: this bottoming is the model's, NOT CONFIRMED: at {:.1} ms a fresh crush began on material the model takes as virgin and the crushed face it kept ({} deep) was forgotten (the model keeps one crushed face per limiter, docs/method.md); that face may have carried the load",
                forgotten_at * 1e3,
                u.show(Shown::Length, *forgotten_crush)
            ),
        });
    }
    let e = &r.energy;
    let ue = |j: f64| match u.precision(Shown::Energy) {
        crate::units::Precision::Fixed(d) => f(u.energy(j), d),
        crate::units::Precision::Sci(d) => format!("{:.d$e}", u.energy(j)),
    };
    tab.note(format!(
        "energy [{}]: initial {} = plastic {} + elastic {} + damping {} + kinetic {} + potential change {} + friction {}{}; residual {} ({:.2e} of the initial)",
        u.energy_unit(),
        ue(e.initial),
        ue(e.plastic),
        ue(e.elastic),
        ue(e.damping),
        ue(e.kinetic),
        ue(e.potential_change),
        ue(e.friction),
        if e.transition != 0.0 {
            format!(" + paper step transitions {}", ue(e.transition))
        } else {
            String::new()
        },
        ue(e.residual),
        e.relative_residual
    ));
    tab.note(format!("decelerations: contact force over the weight, z F / (M g) at the CG, plus the rigid-body rotation terms at each end (what an accelerometer reads); acceptance: peak <= {limit:.1} g at the CG, no overpack contact (crush < available crush at the limiter's instantaneous angle)"));
    if let Some(n) = inferred_note(p) {
        tab.note(n);
    }
    tab
}

/// The time history as CSV, SI units in the header, one row per integration step: time, CG
/// motion, accelerations, the CG reading, rotation, each limiter's approach and force. A value
/// the model does not track (the paper model's far limiter) is an empty field, never NaN; a
/// column with no value at all is left out.
pub fn history_csv(r: &Response) -> String {
    let headers = crate::dynamics::HISTORY_COLUMNS;
    let rows: Vec<[f64; 17]> = r.history.iter().map(|h| h.values()).collect();
    let keep: Vec<usize> = (0..headers.len())
        .filter(|&k| rows.iter().any(|row| row[k].is_finite()))
        .collect();
    let mut out = String::new();
    out.push_str(
        &keep
            .iter()
            .map(|&k| headers[k])
            .collect::<Vec<_>>()
            .join(","),
    );
    out.push('\n');
    for row in &rows {
        let cells: Vec<String> = keep
            .iter()
            .map(|&k| {
                let v = row[k];
                if v.is_finite() {
                    // -0 is written 0
                    format!("{:.9e}", if v == 0.0 { 0.0 } else { v })
                } else {
                    String::new()
                }
            })
            .collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// Sampling rate of [`accelerogram_csv`] (Hz): 20 kHz, enough for an SAE J211 CFC 1000 filter.
pub const ACCELEROGRAM_RATE_HZ: f64 = 20_000.0;

/// The predicted accelerometer readings of a drop, uniformly resampled at `rate_hz`, in the
/// accelerogram format that the test-data import reads ([`crate::accelerogram::parse_csv`]):
/// `time [ms]` from first contact, then the reading at the CG, at the top end and at the bottom
/// end \[g\] (the specific force: contact force over the weight at the CG, plus the rigid-body
/// rotation terms at the ends), a `# positions:` comment with the ends' axial positions from the
/// CG, and 10 ms of free fall (reading 0 g) before first contact. The record ends 20 % (at
/// least 10 ms) after the end of the primary and the secondary impact: the rebounds and the
/// package resting on the target (1 g) that follow are in the history, not in the record, so
/// that a pulse analysis measures the impact.
pub fn accelerogram_csv(p: &Package, r: &Response, rate_hz: f64) -> String {
    let body = crate::pipeline::rigid_body(p);
    let last = r
        .impacts
        .iter()
        .filter(|i| i.kind != ImpactKind::Later)
        .map(|i| i.t_contact + i.duration)
        .filter(|t| t.is_finite())
        .fold(0.0_f64, f64::max);
    let t_end = r.history.last().map_or(0.0, |h| h.t);
    let stop = (last * 1.2).max(last + 0.01).min(t_end);
    let lead = 0.010;
    let rate = if rate_hz.is_finite() && rate_hz > 0.0 {
        rate_hz
    } else {
        ACCELEROGRAM_RATE_HZ
    };
    let chans: Vec<(f64, Vec<(f64, f64)>)> = [0.0, body.top_end_x, body.bottom_end_x]
        .iter()
        .map(|&x| (x, crate::accelerogram::predicted_reading(r, x)))
        .collect();
    let n = ((stop + lead) * rate).floor() as usize + 1;
    let mut out = String::new();
    out.push_str(&format!(
        "# caskdrop drop: PREDICTED accelerometer readings (not a measurement) of {} at scale {}, resampled at {rate} Hz, to {:.1} ms (the primary and secondary impacts; later rebounds in history.csv)\n",
        p.name, p.scale, stop * 1e3
    ));
    out.push_str(&format!(
        "# positions: CG=0 m, top_end={:+.4} m, bottom_end={:+.4} m\n",
        body.top_end_x, body.bottom_end_x
    ));
    out.push_str("time [ms],CG [g],top_end [g],bottom_end [g]\n");
    let series: Vec<(Vec<f64>, Vec<f64>)> = chans
        .iter()
        .map(|(_, pts)| pts.iter().copied().unzip())
        .collect();
    for i in 0..n {
        let t = i as f64 / rate - lead;
        let mut line = format!("{:.4}", t * 1e3);
        for (ts, a) in &series {
            let v = if t < 0.0 || ts.is_empty() || t > ts[ts.len() - 1] {
                0.0
            } else {
                crate::accelerogram::interp(ts, a, t) / G0
            };
            let v = if v.is_finite() { v } else { 0.0 };
            line.push_str(&format!(",{:.4}", if v.abs() < 5e-5 { 0.0 } else { v }));
        }
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// `summary.json` of a drop: the run's metadata, the units (SI), the angle, scale and model, the
/// outcome, every impact, the energy balance, the events, the warnings and the summary table
/// `t` ([`drop_table`]).
pub fn drop_json(
    p: &Package,
    theta_deg: f64,
    model: &crate::dynamics::Model,
    r: &Response,
    t: &Table,
    meta: &crate::table::Metadata,
) -> serde_json::Value {
    serde_json::json!({
        "metadata": meta,
        "units": "SI: lengths m, times s, velocities m/s, forces N, energies J, angles rad; decelerations g (contact force over weight)",
        "theta_deg": theta_deg,
        "scale": p.scale,
        "model": model,
        "outcome": r.outcome,
        "impacts": r.impacts,
        "energy": r.energy,
        "events": r.events,
        "warnings": r.warnings,
        "table": t.to_json_with(None),
    })
}
