//! Bad inputs of validate and calibrate end in the named errors.

use caskdrop::dynamics::Model;
use caskdrop::validation::calibrate::{calibrate, CalibrationSpec, Weights};
use caskdrop::validation::lm::LmOptions;
use caskdrop::validation::report::validate;
use caskdrop::validation::tests_file::{Readings, TestsFile, TABLE1_JSON};
use caskdrop::validation::ValidationError;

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
    match validate(&p, &t, Model::Paper) {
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
        match validate(&p, &parse(&v).unwrap(), Model::Paper) {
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
                fit: fit.iter().map(|s| s.to_string()).collect(),
                ties: ties.iter().map(|s| s.to_string()).collect(),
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
