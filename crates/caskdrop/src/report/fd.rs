//! Tables for `caskdrop check` (derived quantities of a package) and `caskdrop fd` (a static
//! force-crush curve).

use super::table::{f, Table};
use crate::crush::{CrushCurve, CrushSite};
use crate::package::{End, Package};
use crate::units::{UnitSystem, G0, INCH, POUND_MASS};

/// The line every output about an inferred-geometry package carries.
pub fn inferred_note(p: &Package) -> Option<String> {
    p.geometry_inferred.then(|| {
        format!(
            "{}: geometry inferred from the paper's published figures (no drawings); not the real design",
            p.name
        )
    })
}

/// Derived quantities of a package: mass, radius of gyration, L/k, CG-over-corner angle and the
/// available crush at 0, 15, CG-over-corner and 90 deg, for each limiter.
pub fn check_tables(p: &Package, source: &str, u: UnitSystem) -> Vec<Table> {
    let mut t = Table::new(
        format!("caskdrop check: {} ({source}), scale {}", p.name, p.scale),
        &["quantity", "value", "unit"],
    );
    let lu = u.length_unit();
    let k = p.radius_of_gyration();
    let l = p.overall_length();
    let rows: Vec<(&str, String, String)> = vec![
        ("package mass M", f(u.mass(p.mass), 0), u.mass_unit().into()),
        (
            "transverse inertia about the CG I",
            format!(
                "{:.4e}",
                match u {
                    UnitSystem::Us => p.inertia / (POUND_MASS * INCH * INCH),
                    UnitSystem::Si => p.inertia,
                }
            ),
            match u {
                UnitSystem::Us => "lb in^2".into(),
                UnitSystem::Si => "kg m^2".into(),
            },
        ),
        (
            "radius of gyration k = sqrt(I/M)",
            f(u.length(k), 3),
            lu.into(),
        ),
        ("overall length L", f(u.length(l), 3), lu.into()),
        ("L / k", f(l / k, 4), "-".into()),
        ("drop height h", f(p.drop_height, 3), "m".into()),
        (
            "impact speed V0 = sqrt(2 g h)",
            f(u.velocity(p.impact_speed()), 3),
            u.velocity_unit().into(),
        ),
        (
            "acceptance: peak deceleration limit",
            f(p.acceptance.peak_g, 1),
            "g".into(),
        ),
    ];
    for (a, b, c) in rows {
        t.row(vec![a.into(), b, c]);
    }
    if let Some(n) = inferred_note(p) {
        t.note(n);
    }
    let mut out = vec![t];
    let same = p.limiters[0].geometry == p.limiters[1].geometry && p.cg == 0.0;
    for end in [End::Top, End::Bottom] {
        if same && end == End::Bottom {
            out[0].note("bottom limiter: identical to the top one (mirror image), same values");
            break;
        }
        let c = p.cg_over_corner(end);
        let mut a = Table::new(
            format!(
                "{} limiter: CG-over-corner {:.3} deg (CG over the contact from {:.3} to {:.3} deg); available crush",
                end.name(),
                c.theta.to_degrees(),
                c.theta_min.to_degrees(),
                c.theta_max.to_degrees()
            ),
            &["theta [deg]", "case", &format!("available crush [{lu}]")],
        );
        for (th, name) in [
            (0.0, "side"),
            (15.0, "slapdown"),
            (c.theta.to_degrees(), "CG over corner"),
            (90.0, "end"),
        ] {
            a.row(vec![
                f(th, 3),
                name.into(),
                f(u.length(p.available_crush(end, th.to_radians())), 3),
            ]);
        }
        a.note("available crush: vertical distance from the envelope's lowest point to the backbone's lowest point");
        out.push(a);
    }
    out
}

/// The F-d curve as a table: every `every`-th point and the last.
pub fn fd_table(p: &Package, end: End, c: &CrushCurve, u: UnitSystem, every: usize) -> Table {
    let lu = u.length_unit();
    let au = u.area_unit();
    let mut headers: Vec<String> = vec![
        format!("d [{lu}]"),
        format!("F [{}]", u.force_unit()),
        format!("F/Mg [g]"),
        format!("d_ext [{lu}]"),
        format!("d_int [{lu}]"),
        "crushing".into(),
    ];
    for z in &c.zone_names {
        headers.push(format!("A_ext {z} [{au}]"));
    }
    for z in &c.zone_names {
        headers.push(format!("A_int {z} [{au}]"));
    }
    headers.push(format!("energy [{}]", u.energy_unit()));
    let h: Vec<&str> = headers.iter().map(String::as_str).collect();
    let mut t = Table::new(
        format!(
            "static F-d curve, {} limiter, theta = {:.3} deg, scale {} ({})",
            end.name(),
            c.theta.to_degrees(),
            p.scale,
            p.name
        ),
        &h,
    );
    let n = c.d.len();
    let weight = p.mass * G0;
    for k in (0..n).filter(|k| k % every.max(1) == 0 || *k == n - 1) {
        let mut row = vec![
            f(u.length(c.d[k]), 3),
            f(u.force(c.force[k]), 1),
            f(c.force[k] / weight, 2),
            f(u.length(c.d_ext[k]), 3),
            f(u.length(c.d_int[k]), 3),
            match c.site[k] {
                CrushSite::External => "external".into(),
                CrushSite::Internal => "internal".into(),
            },
        ];
        for a in &c.area_ext {
            row.push(f(u.area(a[k]), 2));
        }
        for a in &c.area_int {
            row.push(f(u.area(a[k]), 2));
        }
        row.push(f(u.energy(c.energy[k]), 1));
        t.row(row);
    }
    t.note(format!(
        "available crush {:.3} {lu}: the curve ends there; a crush that reaches it BOTTOMS OUT (the backbone/overpack meets the target)",
        u.length(c.available)
    ));
    t.note(format!(
        "lock-up (strain eps_L) reached at total crush {:.3} {lu}; strain eps = d / available crush at both interfaces",
        u.length(c.lockup_crush)
    ));
    t.note("F = min(p1 A1, p2 A2) at every increment (paper section 4); A are geometric areas, the force uses off-axis-weighted areas");
    if let Some(nn) = inferred_note(p) {
        t.note(nn);
    }
    t
}
