//! Static crush model against closed forms (issue 2: "How we will know it works").

use approx::assert_relative_eq;
use caskdrop::crush::{off_axis_law, CrushCurve, CrushSettings, CrushSite};
use caskdrop::deck::{builtin_example, parse_deck};
use caskdrop::geometry::{interpenetration, Orientation, Resolution, SolidOfRevolution};
use caskdrop::package::{End, Package};
use caskdrop::units::INCH;
use std::f64::consts::PI;
mod support;
use support::TestDeck;

/// A deck in SI with one cross-core zone, a perfectly plastic law (plateau from eps = 1e-6 to
/// 0.99) and the given envelope and backbone profiles (metres) ([`support::TestDeck`]).
fn deck(envelope: &str, backbone: &str) -> Package {
    let d = TestDeck {
        backbone: Some(backbone.to_string()),
        ..TestDeck::plastic(envelope)
    };
    parse_deck(&d.text(), "test.toml", None).expect("test deck is valid")
}

fn curve(p: &Package, theta_deg: f64) -> CrushCurve {
    CrushCurve::compute(
        &p.limiters[0].geometry,
        &p.materials,
        theta_deg.to_radians(),
        CrushSettings::default(),
    )
    .expect("curve")
}

#[test]
fn end_drop_on_a_flat_disk_has_constant_area() {
    // envelope: cylinder r 1 m from s 1.5 to 3 m (flat end face); backbone plate r 0.5 at s 2.5
    let p = deck(
        r#"[["1.5 m", "1 m"], ["3 m", "1 m"]]"#,
        r#"[[["2 m", "0.5 m"], ["2.5 m", "0.5 m"]]]"#,
    );
    let g = &p.limiters[0].geometry;
    let o = Orientation::new(PI / 2.0);
    let ip = interpenetration(
        &g.envelope,
        &g.core,
        &g.zones,
        o,
        0.005,
        101,
        Resolution::default(),
        &off_axis_law(&g.zones, &p.materials),
    );
    for k in 1..101 {
        // 0.1 %: the disk boundary is integrated by subdivided edge cells
        assert_relative_eq!(ip.external.total_area(k), PI, max_relative = 1e-3);
        assert_relative_eq!(ip.internal.total_area(k), PI * 0.25, max_relative = 1e-3);
    }
    assert_relative_eq!(ip.available_crush(), 0.5, max_relative = 1e-12);
}

#[test]
fn side_drop_area_is_the_cylinder_chord_formula() {
    // envelope cylinder R = 1 m, length L = 1.5 m, flat ends; A = 2 L sqrt(2 R d - d^2)
    let p = deck(
        r#"[["1.5 m", "1 m"], ["3 m", "1 m"]]"#,
        r#"[[["1.4 m", "0.3 m"], ["2.5 m", "0.3 m"]]]"#,
    );
    let g = &p.limiters[0].geometry;
    let ip = interpenetration(
        &g.envelope,
        &g.core,
        &g.zones,
        Orientation::new(0.0),
        0.004,
        151,
        Resolution::default(),
        &off_axis_law(&g.zones, &p.materials),
    );
    for k in 5..151 {
        let d = 0.004 * k as f64;
        let exact = 2.0 * 1.5 * (2.0 * d - d * d).sqrt();
        // 0.2 %: the footprint's straight ends lie on node lines (profile vertices), the sides are
        // integrated exactly for linear h, the error is the curvature of h across one cell
        assert_relative_eq!(ip.external.total_area(k), exact, max_relative = 2e-3);
    }
}

/// Area of the plane section {depth = support - d} of a solid, by brute force: a fine grid of
/// points in the plane, each tested for being inside the solid (no ray code involved).
fn brute_section_area(solid: &SolidOfRevolution, theta: f64, d: f64, n: usize) -> f64 {
    let o = Orientation::new(theta);
    let t = solid.support(o) - d;
    let (s0, s1) = solid.s_range();
    let rmax = solid.max_radius();
    let (ulo, uhi) = (
        s0 * o.cos - rmax * o.sin - 1.0,
        s1 * o.cos + rmax * o.sin + 1.0,
    );
    let du = (uhi - ulo) / n as f64;
    let dv = 2.0 * rmax / n as f64;
    let mut count = 0usize;
    for i in 0..n {
        for j in 0..n {
            let u = ulo + (i as f64 + 0.5) * du;
            let v = -rmax + (j as f64 + 0.5) * dv;
            let (s, y, z) = o.point(u, v, t);
            if solid.contains(s, (y * y + z * z).sqrt()) {
                count += 1;
            }
        }
    }
    count as f64 * du * dv
}

#[test]
fn oblique_cylinder_matches_a_brute_force_3d_estimate() {
    let p = deck(
        r#"[["1.5 m", "1 m"], ["3 m", "1 m"]]"#,
        r#"[[["1.4 m", "0.3 m"], ["2.5 m", "0.3 m"]]]"#,
    );
    let g = &p.limiters[0].geometry;
    for theta_deg in [20.0f64, 45.0, 70.0] {
        let th = theta_deg.to_radians();
        let ip = interpenetration(
            &g.envelope,
            &g.core,
            &g.zones,
            Orientation::new(th),
            0.01,
            41,
            Resolution::default(),
            &off_axis_law(&g.zones, &p.materials),
        );
        for k in [10usize, 25, 40] {
            let brute = brute_section_area(&g.envelope, th, 0.01 * k as f64, 4000);
            // the brute-force grid (4000^2 points) resolves the sliver's edge to ~0.2 %: 0.5 %
            assert_relative_eq!(ip.external.total_area(k), brute, max_relative = 5e-3);
        }
    }
}

#[test]
fn inequality_test_worked_by_hand() {
    // end drop: the envelope has a 45 deg conical nose from r 0.3 (flat tip face) to r 1.0,
    // the backbone a flat plate r 0.8, all honeycomb one perfectly plastic zone p = 1 MPa.
    // External area pi (0.3 + d_ext)^2 < internal pi 0.8^2 until d_ext = 0.5: the target crushes
    // the nose first; afterwards the internal interface is weaker and takes all the crush:
    //   F = p pi (0.3 + d)^2 for d <= 0.5, F = p pi 0.64 beyond, d_ext = 0.5.
    let p = deck(
        r#"[["1.0 m", "1 m"], ["2.3 m", "1 m"], ["3.0 m", "0.3 m"]]"#,
        r#"[[["1.8 m", "0.8 m"], ["2.0 m", "0.8 m"]]]"#,
    );
    let c = curve(&p, 90.0);
    assert_relative_eq!(c.available, 1.0, max_relative = 1e-12);
    let pc = 1e6;
    for k in (1..c.d.len()).filter(|&k| c.d[k] < 0.99 * c.available) {
        let d = c.d[k];
        if (d - 0.5).abs() < 0.01 {
            continue; // the switch-over increment
        }
        let (f, d_ext) = if d < 0.5 {
            (pc * PI * (0.3 + d).powi(2), d)
        } else {
            (pc * PI * 0.64, 0.5)
        };
        assert_relative_eq!(c.force[k], f, max_relative = 2e-3);
        assert!(
            (c.d_ext[k] - d_ext).abs() <= 2.0 * c.available / 400.0,
            "d {d}: d_ext {} vs {d_ext}",
            c.d_ext[k]
        );
        assert_relative_eq!(c.d_ext[k] + c.d_int[k], d, max_relative = 1e-12);
        let expected_site = if d < 0.5 {
            CrushSite::External
        } else {
            CrushSite::Internal
        };
        assert_eq!(c.site[k], expected_site, "at d = {d}");
    }
    // absorbed energy = integral of F: pi p [(0.3 + d)^3 - 0.027] / 3 up to 0.5, then linear
    let e_half = pc * PI * (0.8f64.powi(3) - 0.027) / 3.0;
    let e_end = e_half + pc * PI * 0.64 * 0.5;
    let k99 = c.d.len() - 5; // d = 0.99
    assert_relative_eq!(
        c.energy[k99],
        e_end - pc * PI * 0.64 * 0.01,
        max_relative = 2e-3
    );
}

#[test]
fn constant_force_crush_energy_is_force_times_crush() {
    // flat end face r 1 and flat backbone plate r 0.5, plastic: F = p pi 0.25 from the first step
    let p = deck(
        r#"[["1.5 m", "1 m"], ["3 m", "1 m"]]"#,
        r#"[[["2 m", "0.5 m"], ["2.5 m", "0.5 m"]]]"#,
    );
    let c = curve(&p, 90.0);
    let f = 1e6 * PI * 0.25;
    // up to the lock-up strain 0.99 of the test material
    for k in (1..c.d.len()).filter(|&k| c.d[k] < 0.99 * c.available) {
        assert_relative_eq!(c.force[k], f, max_relative = 1e-3);
        assert_eq!(c.site[k], CrushSite::Internal);
    }
    let n = c.d.len() - 5; // 0.99 of the available crush
                           // the first increment rises from 0 (trapezoid): E = F (d - delta / 2)
    assert_relative_eq!(
        c.energy[n],
        f * (c.d[n] - 0.5 * c.d[1]),
        max_relative = 1e-3
    );
}

#[test]
fn builtin_example_derived_quantities() {
    let p = builtin_example().expect("built-in deck parses");
    let c = p.cg_over_corner(End::Top);
    assert!(
        (c.theta.to_degrees() - 67.5).abs() < 0.1,
        "CGOC {}",
        c.theta.to_degrees()
    );
    assert!((c.theta_min.to_degrees() - 64.59).abs() < 0.01);
    assert!((c.theta_max.to_degrees() - 70.41).abs() < 0.01);
    let avail = |deg: f64| p.available_crush(End::Top, deg.to_radians()) / INCH;
    assert!((avail(0.0) - 16.0).abs() < 1e-3);
    assert!((avail(90.0) - 17.659).abs() < 1e-3);
    assert!((avail(c.theta.to_degrees()) - 25.06).abs() < 5e-3);
    // the bottom limiter is the mirror image
    assert!((p.available_crush(End::Bottom, 0.3) - p.available_crush(End::Top, 0.3)).abs() < 1e-12);
    assert!((p.radius_of_gyration() / INCH - (1.443e9f64 / 282000.0).sqrt()).abs() < 1e-6);
}

#[test]
fn grid_convergence_halving_the_cell_changes_force_by_under_0_2_percent() {
    let p = builtin_example().expect("built-in deck parses");
    for theta in [0.0, 15.0, 45.0, 67.5, 90.0] {
        let coarse = curve(&p, theta);
        let fine = CrushCurve::compute(
            &p.limiters[0].geometry,
            &p.materials,
            f64::to_radians(theta),
            CrushSettings {
                resolution: Resolution::default().refined(),
                ..CrushSettings::default()
            },
        )
        .expect("fine curve");
        // away from contact onset: from 10 % of the available crush on
        for k in coarse.d.len() / 10..coarse.d.len() {
            let rel = (coarse.force[k] / fine.force[k] - 1.0).abs();
            assert!(
                rel < 2e-3,
                "theta {theta}: d {:.3} in: coarse {} fine {} ({:.3} %)",
                coarse.d[k] / INCH,
                coarse.force[k],
                fine.force[k],
                rel * 100.0
            );
        }
    }
}

#[test]
fn replica_scaling() {
    let p = builtin_example().expect("built-in deck parses");
    let q = p.scaled(0.25);
    assert_relative_eq!(q.mass, p.mass / 64.0, max_relative = 1e-12);
    assert_relative_eq!(q.inertia, p.inertia / 1024.0, max_relative = 1e-12);
    assert_relative_eq!(
        q.available_crush(End::Top, 0.2),
        0.25 * p.available_crush(End::Top, 0.2),
        max_relative = 1e-12
    );
    assert_relative_eq!(
        q.cg_over_corner(End::Top).theta,
        p.cg_over_corner(End::Top).theta,
        max_relative = 1e-12
    );
    // same materials: force at the same strain scales with area, s^2
    let (a, b) = (curve(&p, 30.0), curve(&q, 30.0));
    for k in (40..a.d.len()).step_by(40) {
        assert_relative_eq!(b.force[k], a.force[k] / 16.0, max_relative = 1e-6);
    }
}
