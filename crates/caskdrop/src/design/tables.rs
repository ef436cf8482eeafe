//! Tables of a design study (text, CSV, JSON through [`Table`]), in the chosen unit system.

use super::attachment::AttachmentDemand;
use super::cases::celsius;
use super::monte_carlo::{McResult, Stats};
use super::study::{Envelope, Study};
use crate::report::fd::inferred_note;
use crate::report::table::{f, Table};
use crate::units::UnitSystem;

/// Every point of the envelope: angle, case, per impact peak g, crush, available crush, margin,
/// duration, bottoming and pass/fail.
pub fn points_table(s: &Study, e: &Envelope, u: UnitSystem) -> Table {
    let lu = u.length_unit();
    let h = [
        "case".to_string(),
        "theta [deg]".into(),
        "angle".into(),
        "kind".into(),
        "peak g primary".into(),
        "peak g secondary".into(),
        format!("crush primary [{lu}]"),
        format!("available primary [{lu}]"),
        format!("margin primary [{lu}]"),
        format!("crush secondary [{lu}]"),
        format!("available secondary [{lu}]"),
        format!("margin secondary [{lu}]"),
        "duration primary [ms]".into(),
        "duration secondary [ms]".into(),
        "bottoming".into(),
        "verdict".into(),
    ];
    let hr: Vec<&str> = h.iter().map(String::as_str).collect();
    let mut t = Table::new(
        format!(
            "caskdrop design: every point ({} drops), {}",
            e.points.len(),
            s.package.name
        ),
        &hr,
    );
    for p in &e.points {
        let imp = |i: &Option<super::study::ImpactResult>, k: usize| -> String {
            i.as_ref().map_or(String::new(), |i| match k {
                0 => f(i.peak_g, 2),
                1 => f(u.length(i.crush), 3),
                2 => f(u.length(i.available), 3),
                3 => f(u.length(i.margin), 3),
                _ => f(i.duration * 1e3, 2),
            })
        };
        t.row(vec![
            s.cases[p.case].label.clone(),
            f(p.theta_deg, 3),
            p.angle_label.clone(),
            p.kind.clone(),
            imp(&p.primary, 0),
            imp(&p.secondary, 0),
            imp(&p.primary, 1),
            imp(&p.primary, 2),
            imp(&p.primary, 3),
            imp(&p.secondary, 1),
            imp(&p.secondary, 2),
            imp(&p.secondary, 3),
            imp(&p.primary, 4),
            imp(&p.secondary, 4),
            if p.bottoming {
                "BOTTOMS OUT".into()
            } else {
                "no".into()
            },
            match (&p.error, p.pass) {
                (Some(e), _) => format!("FAIL: {e}"),
                (None, true) => "pass".into(),
                (None, false) => "FAIL".into(),
            },
        ]);
    }
    notes(&mut t, s, e);
    t
}

fn notes(t: &mut Table, s: &Study, e: &Envelope) {
    t.note(format!(
        "acceptance: peak deceleration, read as the contact force over the weight (z F / (M g), what an accelerometer reads), <= {:.1} g at the CG (paper section 2, objective i); no overpack contact: crush < available crush at the limiter's instantaneous angle (objective iii); a drop that did not finish passes nothing",
        e.limit_g
    ));
    if let Some(n) = inferred_note(&s.package) {
        t.note(n);
    }
}

/// The governing case per criterion, with the point's values and verdict.
pub fn governing_table(s: &Study, e: &Envelope, u: UnitSystem) -> Table {
    let lu = u.length_unit();
    let h = [
        "criterion".to_string(),
        "value".into(),
        "theta [deg]".into(),
        "angle".into(),
        "case".into(),
        "peak g".into(),
        "crush / available".into(),
        format!("least margin [{lu}]"),
        "verdict".into(),
    ];
    let hr: Vec<&str> = h.iter().map(String::as_str).collect();
    let mut t = Table::new(
        format!(
            "caskdrop design: governing cases, {} ({} tolerance cases x {} angles); VERDICT: {}",
            s.package.name,
            s.cases.len(),
            s.angles.len(),
            if e.verdict.pass { "PASS" } else { "FAIL" }
        ),
        &hr,
    );
    for g in &e.governing {
        let p = &e.points[g.point];
        let value = match g.criterion {
            super::study::Criterion::CrushMargin => format!("{} {lu}", f(u.length(g.value), 3)),
            super::study::Criterion::CrushRatio => f(g.value, 3),
            _ => format!("{} g", f(g.value, 2)),
        };
        t.row(vec![
            g.criterion.name().into(),
            value,
            f(p.theta_deg, 3),
            p.angle_label.clone(),
            s.cases[p.case].label.clone(),
            f(p.peak_g, 2),
            f(p.crush_ratio, 3),
            f(u.length(p.min_margin), 3),
            if p.pass { "pass".into() } else { "FAIL".into() },
        ]);
    }
    if let Some(c) = e.slapdown_critical_deg {
        t.note(format!(
            "slapdown-critical angle (highest secondary peak g, golden-section refined): {c:.3} deg"
        ));
    }
    for fl in &e.verdict.failures {
        t.note(format!("FAIL: {fl}"));
    }
    notes(&mut t, s, e);
    t
}

/// One row per tolerance case: its factors, mass, temperature, zone strengths and its worst
/// values over the sweep.
pub fn tolerance_table(s: &Study, e: &Envelope, u: UnitSystem) -> Table {
    let pu = u.pressure_unit();
    let lu = u.length_unit();
    let zones = super::cases::zone_names(&s.package);
    let mut h = vec![
        "case".to_string(),
        format!("mass [{}]", u.mass_unit()),
        "T [C]".into(),
    ];
    for z in &zones {
        h.push(format!("p_c {z} [{pu}]"));
    }
    h.extend([
        "max peak g".to_string(),
        "at theta [deg]".into(),
        "max crush / available".into(),
        "at theta [deg]".into(),
        format!("least margin [{lu}]"),
        "bottoming points".into(),
        "verdict".into(),
    ]);
    let hr: Vec<&str> = h.iter().map(String::as_str).collect();
    let mut t = Table::new(
        format!("caskdrop design: tolerance cases, {}", s.package.name),
        &hr,
    );
    for (ci, c) in s.cases.iter().enumerate() {
        let pts: Vec<&super::study::DesignPoint> =
            e.points.iter().filter(|p| p.case == ci).collect();
        let best = |k: &dyn Fn(&super::study::DesignPoint) -> f64| {
            pts.iter()
                .filter(|p| k(p).is_finite())
                .max_by(|a, b| k(a).total_cmp(&k(b)))
                .copied()
        };
        let g = best(&|p| p.peak_g);
        let r = best(&|p| p.crush_ratio);
        let m = best(&|p| -p.min_margin);
        let p = super::cases::apply_case(&s.package, c).ok();
        let mut row = vec![
            c.label.clone(),
            p.as_ref().map_or("-".into(), |p| f(u.mass(p.mass), 0)),
            f(celsius(c.temperature), 1),
        ];
        for z in 0..zones.len() {
            row.push(p.as_ref().map_or("-".into(), |p| {
                f(
                    u.pressure(p.limiters[0].geometry.zones.zones[z].crush_strength),
                    1,
                )
            }));
        }
        let bottoms = pts.iter().filter(|p| p.bottoming).count();
        row.extend([
            g.map_or("-".into(), |p| f(p.peak_g, 2)),
            g.map_or("-".into(), |p| f(p.theta_deg, 3)),
            r.map_or("-".into(), |p| f(p.crush_ratio, 3)),
            r.map_or("-".into(), |p| f(p.theta_deg, 3)),
            m.map_or("-".into(), |p| f(u.length(p.min_margin), 3)),
            bottoms.to_string(),
            if pts.iter().all(|p| p.pass) {
                "pass".into()
            } else {
                "FAIL".into()
            },
        ]);
        t.row(row);
    }
    t.note("crush strengths: p_c = nominal x zone factor x the material's temperature factor; weight: mass and inertia x factor (limiter masses unchanged)");
    notes(&mut t, s, e);
    t
}

/// Attachment demand at the governing cases against the deck's capacity (objective ii).
pub fn attachment_table(
    s: &Study,
    rows: &[(String, Vec<AttachmentDemand>)],
    u: UnitSystem,
) -> Table {
    let fu = u.force_unit();
    let h = [
        "governing case".to_string(),
        "limiter".into(),
        format!("mass [{}]", u.mass_unit()),
        format!("axial demand [{fu}]"),
        format!("axial capacity [{fu}]"),
        format!("axial margin [{fu}]"),
        format!("transverse demand [{fu}]"),
        format!("transverse capacity [{fu}]"),
        format!("transverse margin [{fu}]"),
        "verdict".into(),
    ];
    let hr: Vec<&str> = h.iter().map(String::as_str).collect();
    let mut t = Table::new(
        format!("caskdrop design: attachment demand, {}", s.package.name),
        &hr,
    );
    let o = |v: Option<f64>| v.map_or("-".to_string(), |x| f(u.force(x), 1));
    for (what, ds) in rows {
        for d in ds {
            t.row(vec![
                what.clone(),
                d.end.name().into(),
                f(u.mass(d.mass), 0),
                f(u.force(d.axial), 1),
                o(d.capacity.map(|c| c.axial)),
                o(d.axial_margin),
                f(u.force(d.transverse), 1),
                o(d.capacity.map(|c| c.transverse)),
                o(d.transverse_margin),
                match d.pass() {
                    Some(true) => "pass".into(),
                    Some(false) => "FAIL: demand over capacity".into(),
                    None => "no capacity declared".into(),
                },
            ]);
        }
    }
    t.note("demand = limiter mass x specific force at its centroid (the accelerometer reading: a_cg + alpha x r - omega^2 r less gravity), in the package frame (axial, transverse), peak over the time history (rotation included in slapdown)");
    if let Some(n) = inferred_note(&s.package) {
        t.note(n);
    }
    t
}

/// Monte Carlo distribution and exceedance tables.
pub fn monte_carlo_tables(s: &Study, r: &McResult, u: UnitSystem) -> Vec<Table> {
    let lu = u.length_unit();
    let mut d = Table::new(
        format!(
            "caskdrop design: Monte Carlo, {} samples, seed {}, {}",
            r.samples.len(),
            r.seed,
            s.package.name
        ),
        &[
            "quantity", "n", "mean", "sd", "min", "p05", "p50", "p95", "p99", "max",
        ],
    );
    let row = |name: String, st: &Stats, k: &dyn Fn(f64) -> f64, dg: usize| {
        vec![
            name,
            st.n.to_string(),
            f(k(st.mean), dg),
            f(k(st.sd), dg),
            f(k(st.min), dg),
            f(k(st.p05), dg),
            f(k(st.p50), dg),
            f(k(st.p95), dg),
            f(k(st.p99), dg),
            f(k(st.max), dg),
        ]
    };
    d.row(row("peak g (CG)".into(), &r.peak_g, &|x| x, 2));
    d.row(row(
        format!("max crush [{lu}]"),
        &r.crush,
        &|x| u.length(x),
        3,
    ));
    d.row(row("crush / available".into(), &r.crush_ratio, &|x| x, 3));
    let mc = &s.spec.monte_carlo;
    d.note(format!(
        "distributions: crush factor {:?}; weight factor {:?}; theta [deg] {:?}; ambient temperature",
        mc.crush, mc.weight, mc.theta_deg
    ));
    if let Some(n) = inferred_note(&s.package) {
        d.note(n);
    }
    let mut x = Table::new(
        "caskdrop design: Monte Carlo probability of exceeding each limit (Wilson 95 % interval)",
        &["limit", "count", "n", "p", "95 % lo", "95 % hi"],
    );
    for e in &r.exceedance {
        x.row(vec![
            e.limit.clone(),
            e.count.to_string(),
            e.n.to_string(),
            format!("{:.5}", e.p),
            format!("{:.5}", e.lo),
            format!("{:.5}", e.hi),
        ]);
    }
    vec![d, x]
}
