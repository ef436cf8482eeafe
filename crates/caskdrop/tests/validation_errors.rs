//! Bad inputs of validate and calibrate end in the named errors.

use caskdrop::dynamics::Model;
use caskdrop::material::PressureLaw;
use caskdrop::validation::resolve;
use caskdrop::validation::validate;
use caskdrop::validation::LmOptions;
use caskdrop::validation::ValidationError;
use caskdrop::validation::{calibrate, CalibrationSpec, Weights};
use caskdrop::validation::{Readings, TestsFile, TABLE1_JSON};

fn table1() -> serde_json::Value {
    serde_json::from_str(TABLE1_JSON).unwrap()
}

fn parse(v: &serde_json::Value) -> Result<TestsFile, ValidationError> {
    TestsFile::parse(&v.to_string(), "test.json")
}

#[test]
fn a_missing_case_is_named() {
    let mut v = table1();
    v["cases"]
        .as_array_mut()
        .unwrap()
        .retain(|c| c["id"] != "D2");
    let t = parse(&v).unwrap();
    let p = caskdrop::deck::builtin_example().unwrap();
    match validate(&p, &t, Model::Paper { carry_spin: false }) {
        Err(ValidationError::MissingCase { id, .. }) => assert_eq!(id, "D2"),
        other => panic!("{other:?}"),
    }
    // a calibration on A and C only does not need it
    let spec = CalibrationSpec {
        fit: vec!["zone.E".into()],
        cases: vec!["A".into(), "C".into()],
        starts: vec![1.0],
        lm: LmOptions {
            max_iter: 2,
            ..LmOptions::default()
        },
        ..CalibrationSpec::default()
    };
    assert!(calibrate(&p, &t, &spec).is_ok());
}

#[test]
fn an_angle_that_does_not_fit_the_deck_is_refused() {
    let p = caskdrop::deck::builtin_example().unwrap();
    for (id, theta) in [("B", 60.0), ("D1", 75.0), ("C", 5.0), ("A", 40.0)] {
        let mut v = table1();
        for c in v["cases"].as_array_mut().unwrap() {
            if c["id"] == id {
                c["theta_deg"] = theta.into();
            }
        }
        match validate(&p, &parse(&v).unwrap(), Model::Paper { carry_spin: false }) {
            Err(ValidationError::AngleMismatch { id: got, .. }) => assert_eq!(got, id),
            other => panic!("{id}: {other:?}"),
        }
    }
}

#[test]
fn malformed_tests_files_are_refused() {
    assert!(matches!(
        TestsFile::parse("{", "x.json"),
        Err(ValidationError::TestsFile { .. })
    ));
    let mut v = table1();
    v["cases"][0]["measured"]["decel_g"] = (-1.0).into();
    assert!(matches!(parse(&v), Err(ValidationError::TestsFile { .. })));
    let mut v = table1();
    v["cases"][0]["id"] = "Z".into();
    assert!(matches!(parse(&v), Err(ValidationError::TestsFile { .. })));
    let mut v = table1();
    v["units"]["crush"] = "mm".into();
    assert!(matches!(parse(&v), Err(ValidationError::TestsFile { .. })));
    // the two readings of B's duration are kept
    let t = TestsFile::builtin().unwrap();
    assert_eq!(
        t.cases[1].measured.duration_ms,
        Readings::Many(vec![61.0, 45.2])
    );
}

#[test]
fn unknown_parameters_ties_and_weights_are_refused() {
    let p = caskdrop::deck::builtin_example().unwrap();
    let t = TestsFile::builtin().unwrap();
    let run = |fit: &[&str], ties: &[&str]| {
        calibrate(
            &p,
            &t,
            &CalibrationSpec {
                fit: fit.iter().map(|s| (*s).into()).collect(),
                ties: ties.iter().map(|s| s.parse().unwrap()).collect(),
                ..CalibrationSpec::default()
            },
        )
    };
    match run(&["zone.X"], &[]) {
        Err(ValidationError::UnknownParameter { name, hint }) => {
            assert_eq!(name, "zone.X");
            assert!(hint.contains("zone.E") && hint.contains("al5052.dynamic.b"));
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        run(&["steel.dynamic.b"], &[]),
        Err(ValidationError::UnknownParameter { .. })
    ));
    assert!(matches!(
        run(&["bogus"], &[]),
        Err(ValidationError::UnknownParameter { .. })
    ));
    assert!(matches!(
        run(&["zone.K"], &["K=S"]),
        Err(ValidationError::BadOption { .. })
    ));
    assert!(matches!(
        run(&["zone.S"], &["K=dynamic.b"]),
        Err(ValidationError::BadOption { .. })
    ));
    assert!(matches!(
        run(&[], &[]),
        Err(ValidationError::BadOption { .. })
    ));
    assert!(Weights::parse("decel=1,mass=2").is_err());
    assert!(Weights::parse("decel=-1").is_err());
    assert_eq!(Weights::parse("duration=0").unwrap().duration, 0.0);
}

#[test]
fn a_fit_that_does_not_converge_is_an_error() {
    let p = caskdrop::deck::builtin_example().unwrap();
    let t = TestsFile::builtin().unwrap();
    let spec = CalibrationSpec {
        fit: vec!["zone.E".into(), "dynamic.b".into()],
        cases: vec!["A".into()],
        starts: vec![1.0],
        lm: LmOptions {
            max_iter: 1,
            ..LmOptions::default()
        },
        ..CalibrationSpec::default()
    };
    let rep = calibrate(&p, &t, &spec).unwrap();
    assert!(!rep.solver.converged);
    assert!(matches!(
        rep.check(),
        Err(ValidationError::NotConverged { iterations: 1, .. })
    ));
}

#[test]
fn a_parameter_on_its_bound_is_an_error() {
    // A measured end-drop crush of 0.05 in cannot be reached: even the upper bound of the
    // end-core strength, 50 000 psi (25 x the deck's), leaves about 12 in / 25 ~ 0.5 in of crush,
    // so zone E is driven to its upper bound and the fit says so.
    let p = caskdrop::deck::builtin_example().unwrap();
    let mut t = TestsFile::builtin().unwrap();
    t.cases[0].measured.crush_in = 0.05;
    let spec = CalibrationSpec {
        fit: vec!["zone.E".into()],
        cases: vec!["A".into()],
        weights: Weights {
            decel: 0.0,
            crush: 1.0,
            duration: 0.0,
        },
        starts: vec![1.0],
        ..CalibrationSpec::default()
    };
    let rep = calibrate(&p, &t, &spec).unwrap();
    assert_eq!(rep.params[0].at_bound, Some("upper"), "{:?}", rep.params[0]);
    match rep.check() {
        Err(ValidationError::AtBound { name, side, .. }) => {
            assert_eq!(name, "zone.E");
            assert_eq!(side, "upper");
        }
        other => panic!("{other:?}"),
    }
}

/// The example deck with elastic strain 0.95 and lock-up strain 0.97: valid (0 < eps_e < eps_L
/// < 1), but [eps_e + 0.05, 0.98] = [1.0, 0.98] is empty; the calibration's clamp used to panic
/// with `min > max`.
fn late_lockup_deck() -> caskdrop::package::Package {
    let src = caskdrop::deck::HISTAR100_START_TOML
        .replace("elastic_strain = 0.02 ", "elastic_strain = 0.95 ")
        .replace("lockup_strain = 0.65 ", "lockup_strain = 0.97 ");
    caskdrop::deck::parse_deck(&src, "late.toml", None).unwrap()
}

#[test]
fn lockup_strain_bounds_follow_the_material() {
    let p = late_lockup_deck();
    for name in [
        "lockup_strain",
        "al5052.lockup_strain",
        "zone.E.lockup_strain",
    ] {
        let q = resolve(&p, name).unwrap();
        // above eps_e, below 1, and the deck's own 0.97 strictly inside
        assert!((q.lower - 0.96).abs() < 1e-12, "{name}: {q:?}");
        assert!((q.upper - 0.985).abs() < 1e-12, "{name}: {q:?}");
    }
    // the example's own material keeps the documented [eps_e + 0.05, 0.98]
    let q = resolve(&caskdrop::deck::builtin_example().unwrap(), "lockup_strain").unwrap();
    assert!((q.lower - 0.07).abs() < 1e-12 && q.upper == 0.98, "{q:?}");
}

#[test]
fn calibrating_a_late_lockup_strain_does_not_panic() {
    let p = late_lockup_deck();
    let t = TestsFile::builtin().unwrap();
    let spec = CalibrationSpec {
        fit: vec!["lockup_strain".into()],
        cases: vec!["A".into()],
        starts: vec![1.0, 1.25],
        scatter: 1,
        lm: LmOptions {
            max_iter: 1,
            ..LmOptions::default()
        },
        ..CalibrationSpec::default()
    };
    let rep = calibrate(&p, &t, &spec).unwrap();
    let f = &rep.params[0];
    assert!(f.value >= 0.96 && f.value <= 0.985, "{f:?}");
    assert_eq!(f.bounds, (0.96, 0.985));
}

#[test]
fn a_law_with_no_room_for_the_lockup_strain_is_a_clear_error() {
    // not a deck (the reader refuses it), a package changed in code
    let mut p = caskdrop::deck::builtin_example().unwrap();
    p.materials[0].law = PressureLaw::Analytic {
        elastic_strain: 0.97,
        lockup_strain: 0.95,
        lockup_stiffness: 20.0,
    };
    match resolve(&p, "al5052.lockup_strain") {
        Err(ValidationError::BadParameter { name, reason }) => {
            assert_eq!(name, "al5052.lockup_strain");
            assert!(
                reason.contains("material al5052")
                    && reason.contains("0 < elastic_strain < lockup_strain < 1"),
                "{reason}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn all_zero_weights_are_an_error_not_a_converged_fit() {
    let p = caskdrop::deck::builtin_example().unwrap();
    let t = TestsFile::builtin().unwrap();
    let zero = Weights {
        decel: 0.0,
        crush: 0.0,
        duration: 0.0,
    };
    let spec = CalibrationSpec {
        fit: vec!["zone.E".into()],
        weights: zero,
        ..CalibrationSpec::default()
    };
    let e = calibrate(&p, &t, &spec).unwrap_err();
    match &e {
        ValidationError::BadWeights { weights, reason } => {
            assert_eq!(*weights, zero);
            assert!(reason.contains("every weight is 0"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // the library names no command-line flag
    assert!(!e.to_string().contains("--"), "{e}");
    assert_eq!(Weights::parse("decel=0,crush=0,duration=0").unwrap_err(), e);
    // a negative or non-finite weight set in code
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let w = Weights {
            crush: bad,
            ..Weights::default()
        };
        match w.validate() {
            Err(ValidationError::BadWeights { reason, .. }) => {
                assert!(reason.contains("crush weight"), "{reason}")
            }
            other => panic!("{other:?}"),
        }
    }
    // one weight above 0 is enough
    assert!(Weights::parse("decel=0,crush=0,duration=1").is_ok());
}
