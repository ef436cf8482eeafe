//! Calibration recovers known parameters from synthetic measurements made by the model itself,
//! exactly and with noise; the calibrated deck round-trips.

use caskdrop::deck::{parse_deck, HISTAR100_START_TOML};
use caskdrop::dynamics::Model;
use caskdrop::units::PSI;
use caskdrop::validation::calibrated_deck;
use caskdrop::validation::resolve;
use caskdrop::validation::{calibrate, CalibrationSpec};
use caskdrop::validation::{plan_cases, Runner};
use caskdrop::validation::{Readings, TestsFile, TABLE1_IDS};

/// The truth: E, K, S (psi) and b (s/m).
const TRUTH: [(&str, f64); 4] = [
    ("zone.E", 2300.0 * PSI),
    ("zone.K", 2200.0 * PSI),
    ("zone.S", 2800.0 * PSI),
    ("dynamic.b", 0.02),
];

/// Table 1 with the measured columns replaced by the model's predictions at TRUTH, each
/// multiplied by (1 + noise[i]).
fn synthetic(noise: &[f64]) -> TestsFile {
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let mut tests = TestsFile::builtin().unwrap();
    let cases = plan_cases(&p, &tests, &TABLE1_IDS).unwrap();
    let r = Runner::new(
        &p,
        cases,
        tests.test_scale(),
        Model::Paper { carry_spin: false },
    )
    .unwrap();
    let mut q = r.package.clone();
    for (n, v) in TRUTH {
        resolve(&p, n).unwrap().set(&mut q, v);
    }
    let preds = r.predict(&q);
    let mut k = 0;
    let mut next = || {
        let e = noise.get(k).copied().unwrap_or(0.0);
        k += 1;
        1.0 + e
    };
    for (c, pr) in tests.cases.iter_mut().zip(&preds) {
        let pr = pr.as_ref().unwrap();
        c.measured.decel_g = pr.decel_g * next();
        c.measured.crush_in = pr.crush_in * next();
        c.measured.duration_ms = Readings::One(pr.duration_ms * next());
    }
    tests
}

/// The fit with the model the synthetic data were made with (the paper model: fast).
fn spec() -> CalibrationSpec {
    CalibrationSpec {
        fit: TRUTH.iter().map(|(n, _)| (*n).into()).collect(),
        model: Model::PAPER,
        ..CalibrationSpec::default()
    }
}

#[test]
fn recovers_known_parameters_from_exact_synthetic_data() {
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let tests = synthetic(&[]);
    let rep = calibrate(&p, &tests, &spec()).unwrap();
    rep.check().unwrap();
    for ((name, truth), (q, v)) in TRUTH.iter().zip(&rep.values) {
        assert_eq!(&q.name.replace("al5052.", ""), name);
        let rel = (v - truth) / truth;
        assert!(
            rel.abs() < 0.005,
            "{name}: fitted {v}, truth {truth} ({:.3} %)",
            rel * 100.0
        );
    }
    assert!(rep.solver.cost < 1e-6, "cost {}", rep.solver.cost);
}

#[test]
fn recovers_parameters_from_noisy_data_within_the_confidence_interval() {
    // 1 % pseudo-random noise (a fixed sequence in [-1, 1] %) on each of the 15 measurements.
    // 15 residuals of about 1 % and 4 parameters: the linearised 95 % interval is the honest
    // tolerance; the test asks that each truth lies inside it and within 10 % (the interval of a
    // weakly determined parameter, K, which only test B sees well, is a few %).
    let noise = [
        0.6, -0.9, 0.3, -0.2, 0.8, -0.5, 0.1, 0.9, -0.7, 0.4, -0.3, 0.7, -0.8, 0.2, -0.1,
    ]
    .map(|x| x * 0.01);
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let tests = synthetic(&noise);
    let rep = calibrate(&p, &tests, &spec()).unwrap();
    rep.check().unwrap();
    for ((name, truth), (fp, (q, v))) in TRUTH.iter().zip(rep.params.iter().zip(&rep.values)) {
        let rel = (v - truth) / truth;
        let (lo, hi) = fp.ci95.expect("15 residuals, 4 parameters: an interval");
        let t = q.display(*truth);
        assert!(lo <= t && t <= hi, "{name}: truth {t} outside [{lo}, {hi}]");
        assert!(rel.abs() < 0.10, "{name}: {:.2} %", rel * 100.0);
    }
}

#[test]
fn calibrated_deck_keeps_comments_and_parses_to_the_values() {
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let vals = vec![
        (resolve(&p, "zone.E").unwrap(), 2345.5 * PSI),
        (resolve(&p, "dynamic.b").unwrap(), 0.0234567),
        (resolve(&p, "lockup_strain").unwrap(), 0.71),
        (resolve(&p, "al5052.lockup_stiffness").unwrap(), 35.5),
    ];
    let text = calibrated_deck(HISTAR100_START_TOML, &vals, &["made by a test".into()]).unwrap();
    assert!(text.starts_with("# made by a test\n"));
    assert!(text.contains("crush_strength = \"2345.500 psi\"        # not published: starting value of the calibration"));
    assert!(text.contains("lockup_strain = 0.71"));
    assert!(text.contains("lockup_stiffness = 35.5"));
    assert!(text.contains("# aluminium honeycomb, Type 5052"));
    let back = parse_deck(&text, "calibrated", None).unwrap();
    for (q, v) in &vals {
        assert!((q.get(&back) - v).abs() < 1e-6 * v, "{}", q.name);
    }
    // zone E in both limiters (bottom is same_as top)
    let e = |i: usize| back.limiters[i].geometry.zones.zones[0].crush_strength;
    assert_eq!(e(0), e(1));
}
