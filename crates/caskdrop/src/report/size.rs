//! Tables of the sizing (`caskdrop size`) and of the strength window, in the chosen unit system.
//! Decelerations are accelerometer readings: the contact force over the weight, z F / (M g), at
//! the CG.

use crate::design::Study;
use crate::sizing::{zone_strengths, EnvelopeSummary, GoverningDrop, SizingResult, StrengthWindow};
use crate::table::{num, q, Cell, Table};
use crate::units::{Shown, UnitSystem};

/// Where a governing drop is: "54.2 deg, case 3 (...)".
pub fn at(g: &Option<GoverningDrop>) -> String {
    g.as_ref().map_or("-".into(), |d| {
        format!(
            "{} deg, {}",
            crate::design::short_number(d.theta_deg),
            d.case_label
        )
    })
}

/// The full study's envelope at the deck's strengths and at the sized ones: peak g and crush
/// with their margins and where they govern, bottoming and unfinished drops, the design verdict.
pub fn size_envelope_table(r: &SizingResult, u: UnitSystem, limit_g: f64) -> Table {
    let mut t = Table::new(
        "caskdrop size: the envelope before and after (full study)",
        &[
            "strengths",
            "max peak g CG [g]",
            "g margin [%]",
            "governing (peak g)",
            "max crush / available [-]",
            "crush margin [%]",
            &u.header("crush at it", Shown::Length),
            &u.header("available there", Shown::Length),
            "governing (crush)",
            "bottoming drops",
            "unfinished drops",
            "drops",
            "design verdict",
        ],
    );
    for (name, s) in [("deck", &r.before), ("sized", &r.after)] {
        let e: &EnvelopeSummary = s;
        t.row(vec![
            Cell::Text(name.into()),
            num(e.peak_g, 2),
            num(100.0 * e.g_margin, 1),
            Cell::Text(at(&e.peak_g_at)),
            num(e.crush_ratio, 3),
            num(100.0 * e.crush_margin, 1),
            e.crush_at
                .as_ref()
                .map_or(Cell::Empty, |d| q(u, Shown::Length, d.crush)),
            e.crush_at
                .as_ref()
                .map_or(Cell::Empty, |d| q(u, Shown::Length, d.available)),
            Cell::Text(at(&e.crush_at)),
            Cell::Int(e.bottoming as i64),
            Cell::Int(e.unfinished as i64),
            Cell::Int(e.drops as i64),
            Cell::Text(if e.pass { "PASS" } else { "FAIL" }.into()),
        ]);
    }
    t.note(format!(
        "g margin = 1 - peak g / {limit_g:.1} g limit; crush margin = 1 - crush / available crush, at the deepest impact; margins asked for: g {:.1} %, crush {:.1} %",
        100.0 * r.margins.g,
        100.0 * r.margins.crush
    ));
    t.note("design verdict: as `caskdrop design` (g limit, no bottoming, every drop finished; without the margins)");
    t.note("deceleration: the contact force over the weight, z F / (M g), at the CG (what an accelerometer there reads, in g)");
    t
}

/// Each zone's crush strength: the deck's, the sized one, the change, the bounds and ties.
pub fn size_strengths_table(r: &SizingResult, u: UnitSystem) -> Table {
    let mut t = Table::new(
        "caskdrop size: zone crush strengths",
        &[
            "zone",
            &u.header("deck", Shown::Pressure),
            &u.header("sized", Shown::Pressure),
            "change [%]",
            &u.header("lower bound", Shown::Pressure),
            &u.header("upper bound", Shown::Pressure),
            "tied to",
            "at a bound",
        ],
    );
    for z in &r.zones {
        t.row(vec![
            Cell::Text(z.zone.clone()),
            q(u, Shown::Pressure, z.before),
            q(u, Shown::Pressure, z.after),
            num(100.0 * (z.after / z.before - 1.0), 1),
            q(u, Shown::Pressure, z.range.lo),
            q(u, Shown::Pressure, z.range.hi),
            Cell::Text(
                z.tied_to
                    .as_ref()
                    .map_or(String::new(), |(o, k)| format!("{k} x {o}")),
            ),
            Cell::Text(z.at_bound.clone().unwrap_or_default()),
        ]);
    }
    t.note(format!("objective: {}", r.objective.describe()));
    t
}

/// The sensitivities of the governing peak g and crush ratio to +1 % of each zone's strength.
pub fn size_sensitivity_table(r: &SizingResult) -> Table {
    let mut t = Table::new(
        "caskdrop size: sensitivities at the answer (per +1 % strength of the zone and the zones tied to it)",
        &[
            "zone",
            "d peak g [g]",
            "d crush / available [-]",
        ],
    );
    for s in &r.sensitivities {
        t.row(vec![
            Cell::Text(s.zone.clone()),
            num(s.peak_g_per_pct, 3),
            num(s.crush_ratio_per_pct, 4),
        ]);
    }
    t.note(format!(
        "forward differences over +2 % on the optimiser's working set ({} drops: the special and governing angles and a coarser grid, each distinct tolerance case once); of the governing drop, so they change where another drop takes over",
        r.working_drops
    ));
    t
}

/// The window as a table (the CSV/JSON and the report's table), in unit system `u`.
pub fn window_table(w: &StrengthWindow, study: &Study, u: UnitSystem) -> Table {
    let zones = zone_strengths(&study.package);
    let mut h: Vec<String> = vec!["k [-]".into()];
    for (z, _) in &zones {
        h.push(u.header(&format!("p_c {z}"), Shown::Pressure));
    }
    h.extend(super::design::worst_headers(u));
    h.extend([
        "bottoming drops".into(),
        "unfinished drops".into(),
        "verdict".into(),
    ]);
    let mut t = Table::with_headers(
        format!("caskdrop: strength window, {}", study.package.name),
        h,
    );
    for r in &w.rows {
        let mut row = vec![num(r.k, 3)];
        for (_, p) in &zones {
            row.push(q(u, Shown::Pressure, p * r.k));
        }
        row.extend([
            num(r.peak_g, 2),
            num(r.peak_g_theta, 3),
            num(r.crush_ratio, 3),
            num(r.crush_theta, 3),
            q(u, Shown::Length, r.min_margin),
            Cell::Int(r.bottoming as i64),
            Cell::Int(r.unfinished as i64),
            Cell::Text(if r.pass() { "pass" } else { "FAIL" }.into()),
        ]);
        t.row(row);
    }
    t.note(format!(
        "k: common factor on every zone's nominal crush strength; {} drops per factor (the special angles and a coarser grid x the distinct tolerance cases, as the sizing's working set; the slapdown-critical refinement is not run)",
        w.drops_per_factor
    ));
    t.note(format!(
        "criteria: peak g <= {:.1} g ({:.1} g limit less a {:.0} % margin); crush <= {:.0} % of the available crush, no bottoming; every drop finished",
        (1.0 - w.margins.g) * w.limit_g,
        w.limit_g,
        w.margins.g * 100.0,
        (1.0 - w.margins.crush) * 100.0
    ));
    t.note(format!(
        "crush passes for k in {}; g passes for k in {}; WINDOW (both pass): {} (edges interpolated linearly between factors)",
        intervals_text(&w.crush_ok),
        intervals_text(&w.g_ok),
        intervals_text(&w.feasible)
    ));
    t.note("deceleration: the contact force over the weight, z F / (M g), at the CG (what an accelerometer there reads, in g)");
    t
}

/// Every table of a sizing, in the order printed: the strengths, the envelope before and after,
/// the sensitivities; `limit_g` is the acceptance's peak deceleration.
pub fn size_tables(r: &SizingResult, u: UnitSystem, limit_g: f64) -> Vec<Table> {
    vec![
        size_strengths_table(r, u),
        size_envelope_table(r, u, limit_g),
        size_sensitivity_table(r),
    ]
}

/// The verdict of a sizing as text lines: when infeasible, why (the binding criteria and the
/// bounds reached); then the `SIZING: FEASIBLE | INFEASIBLE` line with `timing`.
pub fn size_verdict_lines(r: &SizingResult, u: UnitSystem, timing: &str) -> Vec<String> {
    let mut v = Vec::new();
    if !r.feasible {
        v.push("INFEASIBLE: no strength set within the bounds passes every criterion with the margins; the least infeasible found (above) fails because:".to_string());
        for b in &r.bindings {
            v.push(format!("  {}", b.describe(u)));
        }
        let stuck: Vec<String> = r
            .zones
            .iter()
            .filter_map(|z| {
                z.at_bound
                    .as_ref()
                    .map(|b| format!("{} at its {b} bound", z.zone))
            })
            .collect();
        if !stuck.is_empty() {
            v.push(format!("  bounds reached: {}", stuck.join(", ")));
        }
    }
    if !r.feasible && r.after.unfinished > 0 {
        v.push(format!(
            "  {} drops of the full study at the answer did not finish: nothing is established there",
            r.after.unfinished
        ));
    }
    v.push(format!("SIZING: {} ({timing})", size_verdict(r)));
    v
}

/// The sizing's verdict in one word: FEASIBLE; DID NOT FINISH when drops of the full study at
/// the answer did not finish (nothing is established); INFEASIBLE otherwise.
pub fn size_verdict(r: &SizingResult) -> &'static str {
    if r.feasible {
        "FEASIBLE"
    } else if r.after.unfinished > 0 {
        "DID NOT FINISH"
    } else {
        "INFEASIBLE"
    }
}

/// "0.84-1.12, 1.5-1.6" or "none".
pub fn intervals_text(v: &[(f64, f64)]) -> String {
    if v.is_empty() {
        return "none".into();
    }
    v.iter()
        .map(|(a, b)| format!("{a:.3}-{b:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}
