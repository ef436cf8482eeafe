//! Convergence of the drop dynamics in the integrator tolerance: the default rtol (1e-6) against
//! 1e-9 on the built-in example's real F-d curves, planar model, at the angles that exercise each
//! kind of run (end drop with rebounds, CG over corner, side drop, slapdown with and without
//! friction). Every impact's peak reading and crush must agree to 0.1 % (the design verdict's
//! resolution is 1 g in ~100 g), the durations to 0.5 ms, and the same impacts must be found.

use caskdrop::deck::builtin_example;
use caskdrop::dynamics::{DropCase, Friction, Model};
use caskdrop::pipeline::{run_with_tables, DropOptions, PackageAreas};

#[test]
fn default_tolerance_agrees_with_a_tight_one() {
    let p = builtin_example().unwrap();
    let o = DropOptions::default();
    assert_eq!(o.rtol, DropCase::new(0.0, 9.0).rtol);
    let areas = PackageAreas::build(
        &p,
        -90f64.to_radians(),
        90f64.to_radians(),
        1f64.to_radians(),
        o.settings,
    )
    .unwrap();
    let tables = areas.tables(&p).unwrap();
    let cases = [
        (90.0, Model::PLANAR),
        (67.5, Model::PLANAR),
        (0.0, Model::PLANAR),
        (15.0, Model::PLANAR),
        (
            15.0,
            Model::Planar {
                friction: Friction::Stick,
            },
        ),
        (
            40.0,
            Model::Planar {
                friction: Friction::Coulomb(0.3),
            },
        ),
    ];
    for (th, model) in cases {
        let run = |rtol: f64| {
            let oo = DropOptions { model, rtol, ..o };
            run_with_tables(&p, f64::to_radians(th), &tables, &oo).unwrap()
        };
        let (a, b) = (run(o.rtol), run(1e-9));
        assert!(a.outcome.finished() && b.outcome.finished(), "{th}");
        // the primary and secondary impacts (later ones are rebounds of a few g whose count can
        // differ by a chatter merged or not)
        let main = |r: &caskdrop::dynamics::Response| {
            r.impacts
                .iter()
                .filter(|i| i.kind != caskdrop::dynamics::ImpactKind::Later)
                .cloned()
                .collect::<Vec<_>>()
        };
        let (ma, mb) = (main(&a), main(&b));
        assert_eq!(ma.len(), mb.len(), "{th} deg {model:?}: impacts");
        for (x, y) in ma.iter().zip(&mb) {
            let rel = |u: f64, v: f64| (u - v).abs() / v.abs().max(1e-12);
            assert!(
                rel(x.peak_g, y.peak_g) < 1e-3,
                "{th} deg {model:?}: peak {} vs {}",
                x.peak_g,
                y.peak_g
            );
            assert!(
                rel(x.max_crush, y.max_crush) < 1e-3,
                "{th} deg {model:?}: crush {} vs {}",
                x.max_crush,
                y.max_crush
            );
            assert!(
                (x.duration - y.duration).abs() < 5e-4,
                "{th} deg {model:?}: duration {} vs {}",
                x.duration,
                y.duration
            );
        }
        // and the overall maxima the verdict uses, later impacts included
        let peak = |r: &caskdrop::dynamics::Response| {
            r.impacts.iter().map(|i| i.peak_g).fold(0.0, f64::max)
        };
        assert!((peak(&a) - peak(&b)).abs() / peak(&b) < 1e-3, "{th}");
        assert!(
            a.energy.relative_residual.abs() < 1e-4,
            "{th}: {:?}",
            a.energy
        );
    }
}

/// The paper model with its carried spin closes its energy balance on the real curves at the
/// default tolerance (its spin step holds the derivative of the tabulated contact arm, which
/// jumps at every table node, and runs at rtol 1e-9: at 1e-7 the residual reached 1.03e-3 of
/// the drop energy at 15 deg, above the 0.1 % the balance allows).
#[test]
fn paper_spin_closes_its_energy_on_the_real_curves() {
    let p = builtin_example().unwrap();
    for th in [10.0, 15.0, 20.0, 40.0] {
        let o = DropOptions {
            model: Model::Paper { carry_spin: true },
            ..DropOptions::default()
        };
        let (r, _) = caskdrop::pipeline::run_drop(&p, th, &o).unwrap();
        assert!(
            r.energy.relative_residual.abs() < 1e-4,
            "{th}: {:?}",
            r.energy
        );
    }
}

#[test]
fn rocking_past_the_end_face_lands_on_the_other_corner_instead_of_bottoming() {
    // The built-in deck dropped near the end (74, 81, 86 deg) crushes one corner of the end
    // face, rebounds and rocks past vertical onto the other corner. That corner is outside the
    // crushed face's chord, so it is virgin material and must be struck (an impact that
    // crushes it); it was taken as cut by the face's (infinite) plane, so nothing touched
    // until the overpack reached the target: a false bottoming. Every such run now comes to
    // rest, with its energy balance closed, and with no impact bottoming.
    use caskdrop::dynamics::Outcome;
    let p = builtin_example().unwrap();
    let o = DropOptions::default();
    for theta in [74.0, 81.0, 86.0] {
        let (r, _) = caskdrop::pipeline::run_drop(&p, theta, &o).unwrap();
        assert_eq!(r.outcome, Outcome::Rest, "{theta} deg: {:?}", r.outcome);
        assert!(
            r.impacts.iter().all(|i| i.bottoming.is_none()),
            "{theta} deg bottoms out"
        );
        assert!(
            r.impacts.len() >= 2,
            "{theta} deg: the rocking impacts are found"
        );
        // the balance closes to the integrator's error (2e-7 here), far inside the 1e-3 a run
        // may have before it is an error
        assert!(
            r.energy.relative_residual.abs() < 1e-5,
            "{theta} deg: energy residual {}",
            r.energy.relative_residual
        );
    }
}
