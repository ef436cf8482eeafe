//! The library's commands (`caskdrop::commands`): bad input is an error naming what is wrong,
//! and the design command's governing drops are the envelope's governing points, run once.

use caskdrop::commands::{self, CheckSpec, DeckSource, DesignRun, DropSpec, Silent};
use caskdrop::{CommandError, DropOptions, UnitSystem};

#[test]
fn a_bad_deck_or_scale_is_an_error_naming_it() {
    let bad = DeckSource::Text {
        text: "[package]\nname = 1\n".into(),
        name: "my-deck.toml".into(),
    };
    let e = commands::check(&CheckSpec {
        deck: bad,
        scale: 1.0,
    })
    .unwrap_err();
    assert!(matches!(e, CommandError::Deck(_)), "{e:?}");
    assert!(e.to_string().contains("my-deck.toml"), "{e}");
    for s in [0.0, -1.0, f64::NAN, 20.0] {
        let e = commands::drop(&DropSpec {
            scale: s,
            ..DropSpec::new(DeckSource::Builtin, 90.0)
        })
        .unwrap_err();
        assert!(matches!(e, CommandError::Scale(_)), "{s}: {e:?}");
        assert!(e.to_string().contains("[0.001, 10]"), "{e}");
    }
    let e = commands::design(
        &DesignRun {
            deck: DeckSource::Builtin,
            theta_step_deg: 7.0,
            monte_carlo: None,
            options: DropOptions::default(),
            units: UnitSystem::Si,
            report_data: false,
        },
        &Silent,
    )
    .unwrap_err();
    // the library names the quantity, not the CLI's flag
    assert!(
        e.to_string()
            .starts_with("sweep step of the drop angle 7 deg"),
        "{e}"
    );
}

#[test]
fn the_governing_drops_are_the_envelope_points_run_once() {
    let out = commands::design(
        &DesignRun {
            deck: DeckSource::Builtin,
            theta_step_deg: 30.0,
            monte_carlo: None,
            options: DropOptions::default(),
            units: UnitSystem::Si,
            report_data: true,
        },
        &Silent,
    )
    .unwrap();
    let e = &out.envelope;
    // one run per distinct governing point whose drop ran, in the order they govern
    let mut want: Vec<usize> = Vec::new();
    for g in &e.governing {
        if !want.contains(&g.point) && e.points[g.point].error.is_none() {
            want.push(g.point);
        }
    }
    let got: Vec<usize> = out.governing.iter().map(|r| r.point).collect();
    assert_eq!(got, want);
    assert!(!got.is_empty());
    // each run is that point's drop: the same case and angle give the same peak deceleration
    // at the CG (the envelope's point and the re-run are separate runs of the same drop)
    for r in &out.governing {
        let p = &e.points[r.point];
        let peak = r
            .response
            .impacts
            .iter()
            .map(|i| i.peak_g)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (peak - p.peak_g).abs() <= 1e-9 * p.peak_g,
            "point {}: {peak} against {}",
            r.point,
            p.peak_g
        );
        assert!(
            r.label.contains(&format!("{:.2} deg", p.theta_deg)),
            "{}",
            r.label
        );
    }
    // the attachment demand is the governing runs'
    assert_eq!(out.attachment.len(), out.governing.len());
    // the key-angle curves: side, slapdown, CG over corner, end, in increasing angle, the end
    // drop's available crush that of the deck's check (17.659 in)
    let k = out.key_curves.as_ref().unwrap();
    let th: Vec<f64> = k.curves.iter().map(|(_, c)| c.theta.to_degrees()).collect();
    assert_eq!(th.len(), 4);
    assert!(th.windows(2).all(|w| w[0] < w[1]), "{th:?}");
    let end = &k.curves[3].1;
    assert!((end.available / caskdrop::units::INCH - 17.659).abs() < 1e-3);
    assert!(out.drops_run >= e.points.len());
}

#[test]
fn the_size_command_writes_a_deck_that_holds_its_strengths_or_none_when_infeasible() {
    use caskdrop::commands::{DeckHeader, SizingSpec};
    use caskdrop::SizeSpec;
    // an end drop alone on the calibrated built-in deck: one angle, a small budget
    let spec = SizeSpec {
        deck: DeckSource::Builtin,
        theta_step_deg: 15.0,
        angles: Some(vec![90.0]),
        options: DropOptions::default(),
        sizing: SizingSpec {
            max_evaluations: 12,
            screen_step_deg: 15.0,
            ..SizingSpec::default()
        },
        write_deck: Some(DeckHeader {
            lines: vec!["Sized by: a test".into()],
            dir: None,
        }),
    };
    let out = commands::size(&spec, &|_| {}).expect("sizing runs");
    let r = &out.result;
    // every zone varied (an empty vary list means all of them)
    assert_eq!(r.zones.len(), 3, "{:?}", r.zones);
    match &out.deck_text {
        Some(text) => {
            assert!(r.feasible);
            assert!(text.starts_with("# Sized by: a test"), "{}", &text[..80]);
            // the written deck, read back, carries the sized strengths (in its own units, to
            // the 7 significant digits it is written with)
            let back = commands::check(&CheckSpec {
                deck: DeckSource::Text {
                    text: text.clone(),
                    name: "sized.toml".into(),
                },
                scale: 1.0,
            })
            .expect("the sized deck parses");
            let got = caskdrop::sizing::zone_strengths(&back.package);
            for ((z, pa), want) in got.iter().zip(r.strengths()) {
                assert_eq!(z, &want.0);
                assert!((pa / want.1 - 1.0).abs() < 1e-6, "{z}: {pa} vs {}", want.1);
            }
        }
        None => assert!(!r.feasible, "feasible but no deck text"),
    }
    // an angle that is not a sweep angle is an error naming it, not a panic
    let e = commands::size(
        &SizeSpec {
            angles: Some(vec![7.0]),
            ..spec
        },
        &|_| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("7 deg: not a sweep angle"), "{e}");
}

#[test]
fn the_validate_command_runs_table_1_and_the_similitude_check() {
    use caskdrop::{ValidateOutput, ValidateSpec};
    let out: ValidateOutput = commands::validate(&ValidateSpec {
        similitude: true,
        ..ValidateSpec::new(DeckSource::Builtin, DropOptions::default())
    })
    .expect("validation runs");
    let ids: Vec<&str> = out.report.cases.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(ids, ["A", "B", "C", "D1", "D2"]);
    // three quantities per case, at full size and at the tests' quarter scale scaled up
    let sim = out.similitude.expect("asked for");
    assert_eq!(sim.rows.len(), 15);
    assert_eq!(sim.scale, 0.25);
    // gravity does not scale: the two differ, but by little (a few % at most, paper section 5)
    for row in &sim.rows {
        let d = row.difference_percent.expect("both ran");
        assert!(d.abs() < 10.0, "{} {:?}: {d} %", row.id, row.quantity);
    }
    // a tests file that does not exist is an error naming it
    let e = commands::validate(&ValidateSpec {
        tests: caskdrop::TestsSource::File("no-such-tests.json".into()),
        ..ValidateSpec::new(DeckSource::Builtin, DropOptions::default())
    })
    .unwrap_err();
    assert!(e.to_string().contains("no-such-tests.json"), "{e}");
}
