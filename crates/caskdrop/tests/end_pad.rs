//! A limiter that starts exactly at the overpack's end (a pad bolted to the end face, no overlap):
//! the overpack's end face is the rigid surface behind it, so its available crush is its
//! thickness in an end drop and the geometric value at every other angle (it was infinite: the
//! overpack, cut to the envelope's range, left nothing).

use approx::assert_relative_eq;
use caskdrop::crush::{CrushCurve, CrushSettings, CrushSite};
use caskdrop::deck::parse_deck;
use caskdrop::dynamics::LimiterModel;
use caskdrop::package::{End, Package};
use caskdrop::pipeline::{run_drop, DropOptions, PackageAreas};
use std::f64::consts::PI;
mod support;
use support::TestDeck;

/// Overpack r 0.4 m over x in [-2, 2] m; on each end face a pad of radius `pad_r` from s =
/// `start` to 2.2 m (0.2 m thick when it starts at 2 m), one cross-core zone, perfectly plastic
/// at `strength`, no backbone.
fn pad_deck(start: &str, pad_r: &str, strength: &str) -> Result<Package, String> {
    let d = TestDeck::end_pad(start, "2.2 m", pad_r, strength, 300.0);
    parse_deck(&d.text(), "pads.toml", None).map_err(|e| e.to_string())
}

#[test]
fn the_overpack_end_face_is_the_rigid_core_of_an_end_pad() {
    let p = pad_deck("2 m", "0.45 m", "1 MPa").expect("valid deck");
    for end in [End::Top, End::Bottom] {
        let core = &p.limiter(end).geometry.core;
        assert_eq!(core.parts.len(), 1);
        // the end face: a flat disk of the overpack's radius at the pad's first s
        assert_eq!(core.parts[0].profile, vec![(2.0, 0.0), (2.0, 0.4)]);
    }
}

#[test]
fn an_end_pad_has_its_thickness_as_available_crush_in_an_end_drop() {
    let p = pad_deck("2 m", "0.45 m", "1 MPa").expect("valid deck");
    let areas = PackageAreas::build(
        &p,
        -60f64.to_radians(),
        90f64.to_radians(),
        1f64.to_radians(),
        CrushSettings::default(),
    )
    .expect("areas at every angle");
    let tables = areas.tables(&p).expect("tables");
    for th in [-60.0f64, -20.0, 0.0, 15.0, 45.0, 78.0, 90.0] {
        let t = th.to_radians();
        // lowest points: the pad's outer rim, (2.2, 0.45) for theta > 0 and (2, 0.45) below;
        // the end face's rim (2, 0.4)
        let pad_s = if th > 0.0 { 2.2 } else { 2.0 };
        let expected = (pad_s - 2.0) * t.sin() + (0.45 - 0.4) * t.cos();
        let got = p.available_crush(End::Top, t);
        assert!(got.is_finite(), "theta {th}: {got}");
        assert_relative_eq!(got, expected, max_relative = 1e-12, epsilon = 1e-15);
        // the same in the crush table the dynamics reads
        assert_relative_eq!(
            tables.top.available_crush(t),
            expected,
            max_relative = 1e-12,
            epsilon = 1e-15
        );
    }
    // end drop: the thickness, exactly
    assert_relative_eq!(
        p.available_crush(End::Top, PI / 2.0),
        0.2,
        max_relative = 1e-12
    );
    let c = CrushCurve::compute(
        &p.limiters[0].geometry,
        &p.materials,
        PI / 2.0,
        CrushSettings::default(),
    )
    .expect("curve");
    assert_relative_eq!(c.available, 0.2, max_relative = 1e-12);
}

#[test]
fn an_end_pad_in_an_end_drop_is_punched_by_the_end_face() {
    // target into the pad: its end face, pi 0.45^2; the overpack's end face into the pad: pi
    // 0.4^2, the smaller, so the internal interface crushes at F = p_c pi 0.4^2 throughout
    let p = pad_deck("2 m", "0.45 m", "1 MPa").expect("valid deck");
    let c = CrushCurve::compute(
        &p.limiters[0].geometry,
        &p.materials,
        PI / 2.0,
        CrushSettings::default(),
    )
    .expect("curve");
    // up to the lock-up strain 0.99 (the curve's strain is d / T, k / 400)
    for k in 2..=396 {
        // 0.1 %: the disk boundaries are integrated by subdivided edge cells
        assert_relative_eq!(c.total_area_int(k), PI * 0.16, max_relative = 1e-3);
        assert_relative_eq!(c.total_area_ext(0), PI * 0.2025, max_relative = 1e-3);
        assert_eq!(c.site[k], CrushSite::Internal);
        assert_relative_eq!(c.force[k], 1e6 * PI * 0.16, max_relative = 1e-3);
    }
}

#[test]
fn an_end_drop_on_an_end_pad_stops_within_its_thickness() {
    // F = 50 MPa x pi 0.4^2 = 25.13 MN against M g = 98.1 kN. The curve rises from 0 to F over
    // its first increment (delta = 0.2 m / 400), so it has done F (d - delta / 2) of work at
    // crush d; with the potential energy lost, M g (h + d), the drop from 9 m stops at
    // d = (M g h + F delta / 2) / (F - M g) = 35.5 mm, with the CG reading F / (M g) = 256.3 g
    let p = pad_deck("2 m", "0.45 m", "50 MPa").expect("valid deck");
    let (r, _) = run_drop(&p, 90.0, &DropOptions::default()).expect("end drop");
    let i = &r.impacts[0];
    let f = 50e6 * PI * 0.16;
    let (m, g, delta) = (10000.0, 9.80665, 0.2 / 400.0);
    let d = (m * g * 9.0 + f * delta / 2.0) / (f - m * g);
    // 0.2 %: the areas are good to 0.1 %
    assert_relative_eq!(i.max_crush, d, max_relative = 2e-3);
    assert_relative_eq!(i.peak_g, f / m / g, max_relative = 2e-3);
    assert!(i.max_crush < 0.2);
}

#[test]
fn a_pad_written_in_other_units_still_touches_the_end_face() {
    // 78.74015748 in = 1.99999999999 m, a hundredth of a nanometre into the overpack (a sliver
    // of it is rigid core), and 78.7401575 in = 2.0000000005 m, half a nanometre beyond its end
    // (the end face, moved onto the pad): the same pad, both times
    for start in ["78.74015748 in", "78.7401575 in"] {
        let p = pad_deck(start, "0.45 m", "1 MPa").expect("valid deck");
        let core = &p.limiters[0].geometry.core;
        assert_eq!(core.parts.len(), 1, "{start}");
        for th in [0.0f64, 30.0, 90.0] {
            let t = th.to_radians();
            let expected = 0.2 * t.sin() + 0.05 * t.cos();
            assert_relative_eq!(
                p.available_crush(End::Top, t),
                expected,
                max_relative = 1e-8
            );
        }
    }
}

#[test]
fn a_pad_that_stands_off_the_overpack_is_an_error() {
    // a 1 mm gap and no backbone: nothing rigid behind the honeycomb
    let e = pad_deck("2.001 m", "0.45 m", "1 MPa").expect_err("rejected");
    assert!(e.contains("limiters.top.envelope"), "{e}");
    assert!(e.contains("nothing rigid behind the honeycomb"), "{e}");
    assert!(e.contains("s = 2.0010 m"), "{e}");
    assert!(e.contains("overpack's end at s = 2.0000 m"), "{e}");
}

#[test]
fn a_pad_smaller_than_the_end_face_is_an_error() {
    // the end face's rim (r 0.4) pokes out of a pad of radius 0.3: the envelope must enclose the
    // rigid core, and the overpack would strike the target before the pad in a side drop
    let e = pad_deck("2 m", "0.3 m", "1 MPa").expect_err("rejected");
    assert!(e.contains("overpack.profile"), "{e}");
    assert!(e.contains("pokes through the envelope"), "{e}");
}
