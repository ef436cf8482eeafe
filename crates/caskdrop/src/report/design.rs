//! Tables of a design study (text, CSV, JSON through [`Table`]), in the chosen unit system.
//!
//! Every table that names a tolerance case gives it as its index into the study's case list
//! ("case") and as numeric columns: the crush-strength factor (one per zone when the zones take
//! different factors), the weight factor and the temperature. Decelerations are accelerometer
//! readings: the contact force over the weight, z F / (M g), at the CG.

use crate::design::AttachmentDemand;
use crate::design::{causes, Cause};
use crate::design::{celsius, ToleranceCase};
use crate::design::{Criterion, DesignPoint, Envelope, ImpactResult, Study};
use crate::design::{DesignVerdict, Status};
use crate::design::{McResult, Stats};
use crate::package::inferred_note;
use crate::table::{num, q, q_opt, Cell, Table};
use crate::units::{Shown, UnitSystem};

/// The headers of the worst values over a sweep: the highest CG peak g and the deepest crush
/// over the available, each with its angle, and the least crush margin.
pub fn worst_headers(u: UnitSystem) -> [String; 5] {
    [
        "max peak g CG [g]".to_string(),
        "theta of max peak g [deg]".into(),
        "max crush / available [-]".into(),
        "theta of max crush / available [deg]".into(),
        u.header("least margin", Shown::Length),
    ]
}

/// The note every table with decelerations carries.
pub const DECEL_NOTE: &str = "deceleration: the contact force over the weight, z F / (M g), at the CG (what an accelerometer there reads, in g)";

/// The case columns' headers: "case" (index into the case list), the strength factor(s), the
/// weight factor and the temperature.
pub fn case_headers(s: &Study) -> Vec<String> {
    let mut h = vec!["case".to_string()];
    if s.cases.iter().all(|c| c.crush_factor.is_some()) {
        h.push("strength factor [-]".into());
    } else {
        for z in crate::design::zone_names(&s.package) {
            h.push(format!("strength factor {z} [-]"));
        }
    }
    h.push("weight factor [-]".into());
    h.push("T [C]".into());
    h
}

/// The case columns of case `ci` (see [`case_headers`]).
pub fn case_cells(s: &Study, ci: usize) -> Vec<Cell> {
    let Some(c) = s.cases.get(ci) else {
        return vec![Cell::Empty; case_headers(s).len()];
    };
    let mut v: Vec<Cell> = vec![ci.into()];
    if s.cases.iter().all(|c| c.crush_factor.is_some()) {
        v.push(factor(c.crush_factor.unwrap_or(f64::NAN)));
    } else {
        v.extend(c.zone_factors.iter().map(|&f| factor(f)));
    }
    v.push(factor(c.weight_factor));
    v.push(num(celsius(c.temperature), 1));
    v
}

/// The case list a "case" column refers to, for the JSON files: index, label, factors and
/// temperature (C).
pub fn case_list_json(s: &Study) -> serde_json::Value {
    let zones = crate::design::zone_names(&s.package);
    serde_json::Value::Array(
        s.cases
            .iter()
            .enumerate()
            .map(|(i, c)| {
                serde_json::json!({
                    "case": i,
                    "label": c.label,
                    "strength_factor": c.crush_factor,
                    "zone_strength_factors": zones
                        .iter()
                        .zip(&c.zone_factors)
                        .map(|(z, f)| (z.clone(), serde_json::json!(f)))
                        .collect::<serde_json::Map<String, serde_json::Value>>(),
                    "weight_factor": c.weight_factor,
                    "temperature_c": celsius(c.temperature),
                })
            })
            .collect(),
    )
}

/// Attach the case list to a table whose "case" column refers to it.
fn with_cases(mut t: Table, s: &Study) -> Table {
    t.json_extra.push(("cases".into(), case_list_json(s)));
    t
}

fn factor(f: f64) -> Cell {
    Cell::Num(f, crate::table::Fmt::Trim(4))
}

/// The list of tolerance cases: index, label, factors, temperature, and the mass and zone
/// strengths they give.
pub fn cases_table(s: &Study, u: UnitSystem) -> Table {
    let zones = crate::design::zone_names(&s.package);
    let mut h = case_headers(s);
    h.push("label".into());
    h.push(u.header("mass", Shown::Mass));
    for z in &zones {
        h.push(u.header(&format!("p_c {z}"), Shown::Pressure));
    }
    let mut t = Table::with_headers(
        format!("caskdrop design: tolerance cases, {}", s.package.name),
        h,
    );
    for (ci, c) in s.cases.iter().enumerate() {
        let mut row = case_cells(s, ci);
        row.push(c.label.clone().into());
        let p = crate::design::apply_case(&s.package, c).ok();
        row.push(
            p.as_ref()
                .map_or(Cell::Empty, |p| q(u, Shown::Mass, p.mass)),
        );
        for z in 0..zones.len() {
            row.push(p.as_ref().map_or(Cell::Empty, |p| {
                q(
                    u,
                    Shown::Pressure,
                    p.limiters[0].geometry.zones.zones[z].crush_strength,
                )
            }));
        }
        t.row(row);
    }
    t.note("crush strengths: p_c = nominal x zone factor x the material's temperature factor; weight: mass and inertia x factor (limiter masses unchanged)");
    if let Some(n) = coinciding_cases_note(s) {
        t.note(n);
    }
    with_cases(t, s)
}

/// Cases that give the same package (same strengths, same mass): e.g. a temperature factor of 1
/// at every temperature makes the temperature cases copies of each other. None when all differ.
pub fn coinciding_cases_note(s: &Study) -> Option<String> {
    let key = |c: &ToleranceCase| -> Option<Vec<u64>> {
        let p = crate::design::apply_case(&s.package, c).ok()?;
        let mut k = vec![p.mass.to_bits()];
        for l in &p.limiters {
            k.extend(
                l.geometry
                    .zones
                    .zones
                    .iter()
                    .map(|z| z.crush_strength.to_bits()),
            );
        }
        Some(k)
    };
    let keys: Vec<Option<Vec<u64>>> = s.cases.iter().map(key).collect();
    let mut distinct: Vec<&Vec<u64>> = Vec::new();
    for k in keys.iter().flatten() {
        if !distinct.contains(&k) {
            distinct.push(k);
        }
    }
    (distinct.len() < s.cases.len()).then(|| {
        format!(
            "WARNING: the {} tolerance cases are only {} distinct packages (cases with the same crush strengths and mass coincide{}): the envelope repeats them",
            s.cases.len(),
            distinct.len(),
            if s.package.materials.iter().all(|m| m.temperature_factor.iter().all(|(_, k)| *k == 1.0)) {
                "; every material's temperature factor is 1, so the temperatures change nothing"
            } else {
                ""
            }
        )
    })
}

/// The verdict of a point as a word: pass, FAIL, did not finish or drop failed.
pub fn point_verdict(p: &DesignPoint) -> &'static str {
    if p.pass {
        "pass"
    } else if p.error.is_some() && p.kind == "error" {
        "drop failed"
    } else if !p.finished {
        "did not finish"
    } else {
        "FAIL"
    }
}

/// Every point of the envelope: case, angle, per impact peak g, crush, available crush, margin,
/// duration, bottoming and the verdict.
pub fn points_table(s: &Study, e: &Envelope, u: UnitSystem) -> Table {
    let l = |n: &str| u.header(n, Shown::Length);
    let mut h = case_headers(s);
    h.extend([
        "theta [deg]".to_string(),
        "angle".into(),
        "kind".into(),
        "peak g primary [g]".into(),
        "peak g secondary [g]".into(),
        l("crush primary"),
        l("available primary"),
        l("margin primary"),
        l("crush secondary"),
        l("available secondary"),
        l("margin secondary"),
        "duration primary [ms]".into(),
        "duration secondary [ms]".into(),
        "bottoming".into(),
        "verdict".into(),
        "error".into(),
    ]);
    let mut t = Table::with_headers(
        format!(
            "caskdrop design: every point ({} drops), {}",
            e.points.len(),
            s.package.name
        ),
        h,
    );
    for p in &e.points {
        let imp = |i: &Option<ImpactResult>, k: usize| -> Cell {
            i.as_ref().map_or(Cell::Empty, |i| match k {
                0 => q(u, Shown::Decel, i.peak_g),
                1 => q(u, Shown::Length, i.crush),
                2 => q(u, Shown::Length, i.available),
                3 => q(u, Shown::Length, i.margin),
                _ => q(u, Shown::TimeMs, i.duration),
            })
        };
        let mut row = case_cells(s, p.case);
        row.extend([
            q(u, Shown::AngleDeg, p.theta_deg),
            p.angle_label.clone().into(),
            p.kind.clone().into(),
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
            p.bottoming.into(),
            point_verdict(p).into(),
            p.error.clone().map_or(Cell::Empty, Cell::Text),
        ]);
        t.row(row);
    }
    notes(&mut t, s, e);
    with_cases(t, s)
}

fn notes(t: &mut Table, s: &Study, e: &Envelope) {
    t.note(format!(
        "acceptance: peak deceleration, read as the contact force over the weight (z F / (M g), what an accelerometer reads), <= {:.1} g at the CG (paper section 2, objective i); no overpack contact: crush < available crush at the limiter's instantaneous angle (objective iii); a drop that did not finish passes nothing",
        e.limit_g
    ));
    t.note(DECEL_NOTE);
    t.note("case: index into the tolerance case list (cases.csv; envelope.json \"cases\")");
    if let Some(n) = inferred_note(&s.package) {
        t.note(n);
    }
}

/// The governing case per criterion, with the point's values and verdict.
pub fn governing_table(s: &Study, e: &Envelope, u: UnitSystem) -> Table {
    let mut h = vec![
        "criterion".to_string(),
        "value".into(),
        "unit".into(),
        "theta [deg]".into(),
        "angle".into(),
    ];
    h.extend(case_headers(s));
    h.extend([
        "peak g CG [g]".to_string(),
        "crush / available [-]".into(),
        u.header("least margin", Shown::Length),
        "verdict".into(),
    ]);
    let mut t = Table::with_headers(
        format!(
            "caskdrop design: governing cases, {} ({} tolerance cases x {} angles); VERDICT: {}",
            s.package.name,
            s.cases.len(),
            s.angles.len(),
            if e.verdict.pass { "PASS" } else { "FAIL" }
        ),
        h,
    );
    for g in &e.governing {
        let p = &e.points[g.point];
        let (value, unit) = match g.criterion {
            Criterion::CrushMargin => (q(u, Shown::Length, g.value), u.length_unit()),
            Criterion::CrushRatio => (q(u, Shown::Ratio, g.value), "-"),
            _ => (q(u, Shown::Decel, g.value), "g"),
        };
        let mut row = vec![
            g.criterion.name().into(),
            value,
            unit.into(),
            q(u, Shown::AngleDeg, p.theta_deg),
            p.angle_label.clone().into(),
        ];
        row.extend(case_cells(s, p.case));
        row.extend([
            q(u, Shown::Decel, p.peak_g),
            q(u, Shown::Ratio, p.crush_ratio),
            q(u, Shown::Length, p.min_margin),
            point_verdict(p).into(),
        ]);
        t.row(row);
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
    with_cases(t, s)
}

/// Every point that does not pass, one row per point and cause: case, angle, cause, the
/// values and the model's message.
pub fn problems_table(s: &Study, e: &Envelope, u: UnitSystem) -> Table {
    let mut h = case_headers(s);
    h.extend([
        "theta [deg]".to_string(),
        "cause".into(),
        "peak g CG [g]".into(),
        u.header("least margin", Shown::Length),
        "detail".into(),
    ]);
    let mut t = Table::with_headers(
        format!(
            "caskdrop design: every problem, one row per drop and cause, {}",
            s.package.name
        ),
        h,
    );
    for p in &e.points {
        for c in causes(p, e.limit_g) {
            let mut row = case_cells(s, p.case);
            row.extend([
                q(u, Shown::AngleDeg, p.theta_deg),
                c.name().into(),
                q(u, Shown::Decel, p.peak_g),
                q(u, Shown::Length, p.min_margin),
                match c {
                    Cause::DidNotFinish | Cause::DropFailed => {
                        p.error.clone().map_or(Cell::Empty, Cell::Text)
                    }
                    Cause::Bottoming if p.bottoming_unconfirmed => Cell::Text(
                        "not confirmed: after the limiter forgot a crushed face (the model keeps one per limiter)"
                            .into(),
                    ),
                    _ => Cell::Empty,
                },
            ]);
            t.row(row);
        }
    }
    notes(&mut t, s, e);
    with_cases(t, s)
}

/// One row per tolerance case: its factors, mass, zone strengths and its worst values over the
/// sweep.
pub fn tolerance_table(s: &Study, e: &Envelope, u: UnitSystem) -> Table {
    let zones = crate::design::zone_names(&s.package);
    let mut h = case_headers(s);
    h.push(u.header("mass", Shown::Mass));
    for z in &zones {
        h.push(u.header(&format!("p_c {z}"), Shown::Pressure));
    }
    h.extend(worst_headers(u));
    h.extend([
        "theta of least margin [deg]".into(),
        "bottoming points".into(),
        "verdict".into(),
    ]);
    let mut t = Table::with_headers(
        format!("caskdrop design: tolerance cases, {}", s.package.name),
        h,
    );
    for (ci, c) in s.cases.iter().enumerate() {
        let pts: Vec<&DesignPoint> = e.points.iter().filter(|p| p.case == ci).collect();
        let best = |k: &dyn Fn(&DesignPoint) -> f64| {
            pts.iter()
                .filter(|p| k(p).is_finite())
                .max_by(|a, b| k(a).total_cmp(&k(b)))
                .copied()
        };
        let g = best(&|p| p.peak_g);
        let r = best(&|p| p.crush_ratio);
        let m = best(&|p| -p.min_margin);
        let p = crate::design::apply_case(&s.package, c).ok();
        let mut row = case_cells(s, ci);
        row.push(
            p.as_ref()
                .map_or(Cell::Empty, |p| q(u, Shown::Mass, p.mass)),
        );
        for z in 0..zones.len() {
            row.push(p.as_ref().map_or(Cell::Empty, |p| {
                q(
                    u,
                    Shown::Pressure,
                    p.limiters[0].geometry.zones.zones[z].crush_strength,
                )
            }));
        }
        let bottoms = pts.iter().filter(|p| p.bottoming).count();
        let at = |p: Option<&DesignPoint>| q_opt(u, Shown::AngleDeg, p.map(|p| p.theta_deg));
        row.extend([
            q_opt(u, Shown::Decel, g.map(|p| p.peak_g)),
            at(g),
            q_opt(u, Shown::Ratio, r.map(|p| p.crush_ratio)),
            at(r),
            q_opt(u, Shown::Length, m.map(|p| p.min_margin)),
            at(m),
            bottoms.into(),
            if pts.iter().all(|p| p.pass) {
                "pass".into()
            } else if pts.iter().any(|p| !p.finished) {
                "FAIL (some drops did not finish or failed)".into()
            } else {
                "FAIL".into()
            },
        ]);
        t.row(row);
    }
    t.note("crush strengths: p_c = nominal x zone factor x the material's temperature factor; weight: mass and inertia x factor (limiter masses unchanged)");
    if let Some(n) = coinciding_cases_note(s) {
        t.note(n);
    }
    notes(&mut t, s, e);
    with_cases(t, s)
}

/// Attachment demand at the governing cases against the deck's capacity (objective ii).
pub fn attachment_table(
    s: &Study,
    e: &Envelope,
    rows: &[(usize, Vec<AttachmentDemand>)],
    u: UnitSystem,
) -> Table {
    let fh = |n: &str| u.header(n, Shown::Force);
    let mut h = vec!["governing for".to_string(), "theta [deg]".into()];
    h.extend(case_headers(s));
    h.extend([
        "limiter".to_string(),
        u.header("limiter mass", Shown::Mass),
        fh("axial demand"),
        fh("axial capacity"),
        fh("axial margin"),
        fh("transverse demand"),
        fh("transverse capacity"),
        fh("transverse margin"),
        "verdict".into(),
    ]);
    let mut t = Table::with_headers(
        format!("caskdrop design: attachment demand, {}", s.package.name),
        h,
    );
    let of = |v: Option<f64>| q_opt(u, Shown::Force, v);
    for (pi, ds) in rows {
        let Some(p) = e.points.get(*pi) else {
            continue;
        };
        let what: Vec<&str> = e
            .governing
            .iter()
            .filter(|g| g.point == *pi)
            .map(|g| g.criterion.name())
            .collect();
        for d in ds {
            let mut row = vec![what.join("; ").into(), q(u, Shown::AngleDeg, p.theta_deg)];
            row.extend(case_cells(s, p.case));
            row.extend([
                d.end.name().into(),
                q(u, Shown::Mass, d.mass),
                q(u, Shown::Force, d.axial),
                of(d.capacity.map(|c| c.axial)),
                of(d.axial_margin),
                q(u, Shown::Force, d.transverse),
                of(d.capacity.map(|c| c.transverse)),
                of(d.transverse_margin),
                match d.pass() {
                    Some(true) => "pass".into(),
                    Some(false) => "FAIL".into(),
                    None => "no capacity declared".into(),
                },
            ]);
            t.row(row);
        }
    }
    t.note("demand = limiter mass x specific force at its centroid (the accelerometer reading: a_cg + alpha x r - omega^2 r less gravity), in the package frame (axial, transverse), peak over the time history (rotation included in slapdown); FAIL: demand over capacity in either direction");
    t.note(DECEL_NOTE.replace("deceleration:", "the drops' deceleration:"));
    if let Some(n) = inferred_note(&s.package) {
        t.note(n);
    }
    with_cases(t, s)
}

/// The verdict, one row per acceptance criterion: PASS, FAIL, not checked or incomplete.
pub fn verdict_table(s: &Study, v: &DesignVerdict) -> Table {
    let mut t = Table::new(
        format!(
            "caskdrop design: VERDICT {} for {}",
            if v.pass { "PASS" } else { "FAIL" },
            s.package.name
        ),
        &["criterion", "requirement", "result", "detail"],
    );
    for c in &v.checks {
        t.row(vec![
            c.name.clone().into(),
            c.requirement.clone().into(),
            match c.status {
                Status::Pass => "PASS",
                Status::Fail => "FAIL",
                Status::NotChecked => "not checked",
                Status::Incomplete => "INCOMPLETE (did not finish or failed)",
            }
            .into(),
            c.detail.clone().into(),
        ]);
    }
    t.note(DECEL_NOTE);
    if let Some(n) = inferred_note(&s.package) {
        t.note(n);
    }
    t
}

/// Monte Carlo distribution and exceedance tables.
pub fn monte_carlo_tables(s: &Study, r: &McResult, u: UnitSystem) -> Vec<Table> {
    let mut d = Table::new(
        format!(
            "caskdrop design: Monte Carlo, {} samples, seed {}, {}",
            r.samples.len(),
            r.seed,
            s.package.name
        ),
        &[
            "quantity", "unit", "n", "mean", "sd", "min", "p05", "p50", "p95", "p99", "max",
        ],
    );
    let row = |name: &str, what: Shown, st: &Stats| {
        let c = |x: f64| q(u, what, x);
        vec![
            name.into(),
            u.unit(what).into(),
            st.n.into(),
            c(st.mean),
            c(st.sd),
            c(st.min),
            c(st.p05),
            c(st.p50),
            c(st.p95),
            c(st.p99),
            c(st.max),
        ]
    };
    d.row(row("peak g (CG)", Shown::Decel, &r.peak_g));
    d.row(row("max crush", Shown::Length, &r.crush));
    d.row(row("crush / available", Shown::Ratio, &r.crush_ratio));
    let mc = &s.spec.monte_carlo;
    d.note(format!(
        "distributions: crush factor {:?}; weight factor {:?}; theta [deg] {:?}; ambient temperature",
        mc.crush, mc.weight, mc.theta_deg
    ));
    d.note(DECEL_NOTE);
    if let Some(n) = inferred_note(&s.package) {
        d.note(n);
    }
    let mut x = Table::new(
        "caskdrop design: Monte Carlo probability of exceeding each limit (Wilson 95 % interval)",
        &["limit", "count", "n", "p [-]", "95 % lo [-]", "95 % hi [-]"],
    );
    for e in &r.exceedance {
        x.row(vec![
            e.limit.clone().into(),
            e.count.into(),
            e.n.into(),
            num(e.p, 5),
            num(e.lo, 5),
            num(e.hi, 5),
        ]);
    }
    x.note(DECEL_NOTE);
    vec![d, x]
}

/// Every table of a design study, named as its files are (`verdict`, `cases`, `points`,
/// `problems`, `governing`, `tolerance`, `attachment`, and `monte_carlo`, `exceedance` when a
/// Monte Carlo study ran), in the order they are printed.
pub fn design_tables(
    s: &Study,
    e: &Envelope,
    attachment: &[(usize, Vec<AttachmentDemand>)],
    v: &DesignVerdict,
    mc: Option<&McResult>,
    u: UnitSystem,
) -> Vec<(String, Table)> {
    let mut out = vec![
        ("verdict".to_string(), verdict_table(s, v)),
        ("cases".into(), cases_table(s, u)),
        ("points".into(), points_table(s, e, u)),
        ("problems".into(), problems_table(s, e, u)),
        ("governing".into(), governing_table(s, e, u)),
        ("tolerance".into(), tolerance_table(s, e, u)),
        ("attachment".into(), attachment_table(s, e, attachment, u)),
    ];
    if let Some(r) = mc {
        let mut ts = monte_carlo_tables(s, r, u).into_iter();
        for name in ["monte_carlo", "exceedance"] {
            if let Some(t) = ts.next() {
                out.push((name.into(), t));
            }
        }
    }
    out
}

/// `envelope.json`: the metadata, the units (SI), the case list the points refer to by index,
/// the sweep angles, the envelope and the verdict by criterion.
pub fn envelope_json(
    s: &Study,
    e: &Envelope,
    v: &DesignVerdict,
    attachment: &[(usize, Vec<AttachmentDemand>)],
    meta: &crate::table::Metadata,
) -> serde_json::Value {
    serde_json::json!({
        "metadata": meta,
        "units": "SI: lengths m, times s, masses kg, forces N, temperatures K, angles deg (theta_deg); decelerations g (contact force over weight at the CG)",
        "cases": s.cases,
        "angles": s.angles,
        "theta_step_deg": s.theta_step_deg,
        "verdict": v,
        "attachment": attachment,
        "envelope": e,
    })
}

/// `monte_carlo_samples.json`: the metadata, the units and every sample.
pub fn monte_carlo_samples_json(r: &McResult, meta: &crate::table::Metadata) -> serde_json::Value {
    serde_json::json!({
        "metadata": meta,
        "units": "SI: crush m, theta deg; peak g (contact force over weight at the CG)",
        "samples": r.samples,
    })
}

/// The verdict line of a study: PASS or FAIL, with the number of design points and of drops run.
pub fn verdict_line(v: &DesignVerdict, points: usize, drops_run: usize) -> String {
    format!(
        "VERDICT: {} ({points} design points; {drops_run} drops run with the slapdown-critical search)",
        if v.pass { "PASS" } else { "FAIL" },
    )
}
