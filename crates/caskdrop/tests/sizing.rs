//! Sizing against closed forms: a flat-punch end limiter (an end pad, one zone, perfectly
//! plastic) in an end drop, whose peak g and crush are known exactly; an infeasible pad (too
//! thin) with the crush it lacks; ties and bounds on the benchmark; and the benchmark's answer
//! against an independent design study of the written deck.

use approx::assert_relative_eq;
use caskdrop::deck::strengths_deck;
use caskdrop::deck::{load_deck, load_design, parse_deck, parse_design};
use caskdrop::design::Study;
use caskdrop::pipeline::DropOptions;
mod support;
use caskdrop::sizing::{
    size, zone_strengths, Constraint, EnvelopeSummary, Objective, SizingError, SizingSpec, SpecItem,
};
use std::f64::consts::PI;
use support::TestDeck;

const G0: f64 = 9.80665;
const M: f64 = 10000.0;

/// Overpack r 0.4 m over x in [-2, 2] m; on each end face a pad of radius 0.45 m and thickness
/// `thick` (m), one cross-core zone P, perfectly plastic (lock-up at 99 % strain), constant
/// dynamic factor 1, strength `strength`; the g limit `limit` g; one tolerance case.
fn pad_text(thick: f64, strength: &str, limit: f64) -> String {
    TestDeck {
        extra: support::ONE_CASE.into(),
        ..TestDeck::end_pad(
            "2 m",
            &format!("{} m", 2.0 + thick),
            "0.45 m",
            strength,
            limit,
        )
    }
    .text()
}

/// The study of a pad deck at the end drop only.
fn pad_study(text: &str) -> Study {
    let p = parse_deck(text, "pads.toml", None).expect("valid deck");
    let spec = parse_design(text, "pads.toml").expect("design table");
    Study::new(&p, &spec, 90.0, DropOptions::default())
        .expect("study")
        .only_angles(&[90.0])
        .expect("90 deg is a sweep angle")
}

fn vary_p(objective: Objective) -> SizingSpec {
    SizingSpec {
        vary: vec!["P".into()],
        objective,
        ..SizingSpec::default()
    }
}

/// The force of the pad: the overpack's end face, pi 0.4^2, punches it (the smaller of the two
/// interfaces, tests/end_pad.rs), F = p_c pi 0.16.
fn force(p: f64) -> f64 {
    p * PI * 0.16
}

#[test]
fn the_most_crush_margin_within_the_g_limit_puts_the_peak_g_on_the_limit() {
    // F / (M g) = limit: p* = limit M g / (pi 0.16) = 19.51 MPa for 100 g; the deck starts at
    // 10 MPa (51 g, crush 0.18 m of 0.2)
    let s = pad_study(&pad_text(0.2, "10 MPa", 100.0));
    let r = size(&s, &vary_p(Objective::MaxCrushMargin), &|_| {}).expect("sized");
    assert!(r.feasible, "{:?}", r.bindings);
    let p_star = 100.0 * M * G0 / (PI * 0.16);
    // 0.3 %: the areas are good to 0.1 % (tests/end_pad.rs) and the optimiser stops within its
    // safety of 2e-4 of the limit
    assert_relative_eq!(r.zones[0].after, p_star, max_relative = 3e-3);
    assert_relative_eq!(r.after.peak_g, 100.0, max_relative = 3e-3);
    assert!(r.after.peak_g <= 100.0, "{}", r.after.peak_g);
    // the crush at that strength: d = (M g h + F delta / 2) / (F - M g), delta = 0.2 m / 400
    let f = force(r.zones[0].after);
    let d = (M * G0 * 9.0 + f * 0.2 / 800.0) / (f - M * G0);
    assert_relative_eq!(r.after.crush_ratio, d / 0.2, max_relative = 3e-3);
    assert!(r.after.pass);
}

#[test]
fn the_lowest_g_with_a_crush_margin_puts_the_crush_on_its_bound() {
    // crush <= 50 % of 0.2 m: (M g h + F delta / 2) / (F - M g) = 0.1 m gives
    // F / (M g) = (h + 0.1) / (0.1 - delta / 2) = 9.1 / 0.09975 = 91.23 g
    let s = pad_study(&pad_text(0.2, "10 MPa", 100.0));
    let spec = SizingSpec {
        margins: "crush=50%".parse().unwrap(),
        ..vary_p(Objective::MinG)
    };
    let r = size(&s, &spec, &|_| {}).expect("sized");
    assert!(r.feasible, "{:?}", r.bindings);
    let g = 9.1 / (0.1 - 0.2 / 800.0);
    assert_relative_eq!(r.after.peak_g, g, max_relative = 3e-3);
    assert!(r.after.crush_ratio <= 0.5, "{}", r.after.crush_ratio);
    assert_relative_eq!(r.after.crush_ratio, 0.5, max_relative = 3e-3);
}

#[test]
fn a_pad_too_thin_for_the_limit_gets_the_crush_it_lacks() {
    // 20 mm of honeycomb: at 100 g the drop needs 9 / 99 m = 91 mm; nothing passes, and the
    // explanation's deficit is the energy balance at the strength it ends at: the work up to
    // d_a is W = F (d_a - delta / 2) (the curve's first increment rises from 0), and
    // dE = M g (h + d_a) - W is absorbed at the mean force less the weight, dd = dE / (W / d_a - M g)
    let s = pad_study(&pad_text(0.02, "10 MPa", 100.0));
    let r = size(&s, &vary_p(Objective::MaxMargin), &|_| {}).expect("ran");
    assert!(!r.feasible);
    let b = r
        .bindings
        .iter()
        .find(|b| b.constraint == Constraint::Crush)
        .expect("the crush binds");
    assert_eq!(b.at.theta_deg, 90.0);
    assert!(b.at.bottoming);
    let f = force(r.zones[0].after);
    let (da, delta) = (0.02, 0.02 / 400.0);
    let w = f * (da - delta / 2.0);
    let de = M * G0 * (9.0 + da) - w;
    let dd = de / (w / da - M * G0);
    // 1 %: the areas to 0.1 %, and the lock-up rise over the last 1 % of the pad's strain
    assert_relative_eq!(b.excess, dd, max_relative = 1e-2);
    let text = b.describe(caskdrop::units::UnitSystem::Si);
    assert!(text.contains("at 90 deg"), "{text}");
    assert!(
        text.contains("more crush than the 20.0 mm it has"),
        "{text}"
    );
}

fn benchmark() -> (
    caskdrop::package::Package,
    caskdrop::design::DesignSpec,
    String,
) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/histar100-calibrated.toml");
    (
        load_deck(&path).expect("deck"),
        load_design(&path).expect("design"),
        std::fs::read_to_string(&path).expect("text"),
    )
}

#[test]
fn ties_and_bounds_hold_at_the_answer() {
    // a coarse study (every 30 deg and the special angles) keeps this quick: the ties and the
    // bounds are what is checked
    let (p, spec, _) = benchmark();
    let s = Study::new(&p, &spec, 30.0, DropOptions::default()).expect("study");
    let sizing = SizingSpec {
        vary: vec!["E".into(), "K".into(), "S".into()],
        bounds: "E=2000..2600psi"
            .parse::<caskdrop::sizing::BoundList>()
            .unwrap()
            .0,
        ties: "K=S,S=1.2*E"
            .parse::<caskdrop::sizing::TieList>()
            .unwrap()
            .0,
        max_evaluations: 8,
        screen_step_deg: 30.0,
        ..SizingSpec::default()
    };
    // K tied to S, S tied to E: a chain is refused (tie to a free zone)
    match size(&s, &sizing, &|_| {}) {
        Err(SizingError::Spec { item, message }) => {
            assert_eq!(item, SpecItem::Ties);
            assert!(message.contains("itself tied"), "{message}");
        }
        other => panic!("expected a tie error, got {other:?}"),
    }
    let sizing = SizingSpec {
        ties: "K=1.2*E,S=E"
            .parse::<caskdrop::sizing::TieList>()
            .unwrap()
            .0,
        ..sizing
    };
    let r = size(&s, &sizing, &|_| {}).expect("ran");
    let get = |z: &str| r.zones.iter().find(|q| q.zone == z).unwrap().after;
    let e = get("E");
    assert_relative_eq!(get("K"), 1.2 * e, max_relative = 1e-12);
    assert_relative_eq!(get("S"), e, max_relative = 1e-12);
    let psi = caskdrop::units::PSI;
    assert!(
        (2000.0 * psi..=2600.0 * psi).contains(&e),
        "E = {} psi",
        e / psi
    );
    // and a bound on an unvaried zone is an error naming the bounds
    let bad = SizingSpec {
        vary: vec!["E".into()],
        ties: Vec::new(),
        bounds: "K=1..2psi"
            .parse::<caskdrop::sizing::BoundList>()
            .unwrap()
            .0,
        ..SizingSpec::default()
    };
    assert!(matches!(
        size(&s, &bad, &|_| {}),
        Err(SizingError::Spec {
            item: SpecItem::Bounds,
            ..
        })
    ));
}

#[test]
fn the_benchmark_answer_is_what_design_finds_on_the_written_deck() {
    // coarse (every 30 deg and the special angles, 10 evaluations; the real command's default
    // is 1 deg and 60): the sizing's after-envelope against an independent study of the deck it
    // writes
    let (p, spec, text) = benchmark();
    let s = Study::new(&p, &spec, 30.0, DropOptions::default()).expect("study");
    let sizing = SizingSpec {
        vary: zone_strengths(&p).into_iter().map(|(z, _)| z).collect(),
        max_evaluations: 10,
        screen_step_deg: 30.0,
        ..SizingSpec::default()
    };
    let r = size(&s, &sizing, &|_| {}).expect("ran");
    let written = strengths_deck(&text, &r.strengths(), &["Sized by: test".into()]).unwrap();
    let q = parse_deck(&written, "sized.toml", None).expect("the written deck parses");
    let again = Study::new(&q, &spec, 30.0, DropOptions::default()).expect("study");
    let env = again.envelope(&|_| {});
    let e = EnvelopeSummary::of(&again, &env);
    // the written strengths carry 7 significant digits
    assert_relative_eq!(e.peak_g, r.after.peak_g, max_relative = 1e-4);
    assert_relative_eq!(e.crush_ratio, r.after.crush_ratio, max_relative = 1e-4);
    assert_eq!(e.bottoming, r.after.bottoming);
    assert_eq!(env.verdict.pass, r.after.pass);
    if r.feasible {
        assert!(env.verdict.pass, "sized feasible but design fails");
    } else {
        // nothing passes: the explanation names what fails in the design study
        assert!(!r.bindings.is_empty());
    }
    assert!(written.starts_with("# Sized by: test\n"));
}

#[test]
fn the_strength_window_of_a_pad_has_its_edges_where_the_closed_forms_cross() {
    // base 10 MPa: F = k p pi 0.16; g = F / (M g) is linear in k, so its edge k_g = 100 g /
    // g(1) is exact under the linear interpolation; the crush slack 1 - d / d_a (d as above) and,
    // below the edge, -dd / d_a (the crush lacked, as in the infeasible test) are evaluated at the
    // two factors around the edge and their chord's zero is the expected interpolated edge
    let s = pad_study(&pad_text(0.2, "10 MPa", 100.0));
    let ks = caskdrop::sizing::default_factors();
    let w = caskdrop::sizing::strength_window(&s, &ks, Default::default(), 90.0).expect("window");
    let (da, delta, mg) = (0.2, 0.2 / 400.0, M * G0);
    let g1 = force(10e6) / mg;
    let k_g = 100.0 / g1;
    let slack = |k: f64| {
        let f = force(k * 10e6);
        let d = (mg * 9.0 + f * delta / 2.0) / (f - mg);
        if d < da {
            1.0 - d / da
        } else {
            let w = f * (da - delta / 2.0);
            -((mg * (9.0 + da) - w) / (w / da - mg)) / da
        }
    };
    let i = ks.iter().position(|&k| slack(k) >= 0.0).expect("an edge");
    let (k0, k1) = (ks[i - 1], ks[i]);
    let k_b = k0 - slack(k0) * (k1 - k0) / (slack(k1) - slack(k0));
    assert_eq!(w.feasible.len(), 1, "{:?}", w.feasible);
    let (lo, hi) = w.feasible[0];
    // 0.3 %: the areas to 0.1 % move each slack by about that much
    assert_relative_eq!(hi, k_g, max_relative = 3e-3);
    assert_relative_eq!(lo, k_b, max_relative = 3e-3);
}
