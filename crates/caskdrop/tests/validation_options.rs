//! The validation options: where the deceleration is read (`AccelAt`), the paper model's carried
//! spin, and per-zone lock-up strains (parameter, deck override, synthetic recovery).

use caskdrop::deck::{parse_deck, HISTAR100_START_TOML};
use caskdrop::dynamics::{Friction, Model};
use caskdrop::material::PressureLaw;
use caskdrop::pipeline::DropOptions;
use caskdrop::units::UnitSystem;
use caskdrop::validation::calibrated_deck;
use caskdrop::validation::resolve;
use caskdrop::validation::{calibrate, CalibrationSpec};
use caskdrop::validation::{plan_cases, AccelAt, Runner};
use caskdrop::validation::{validate_at, Quantity};
use caskdrop::validation::{Readings, TestsFile, TABLE1_IDS};

fn planar() -> DropOptions {
    DropOptions {
        model: Model::Planar {
            friction: Friction::None,
        },
        ..DropOptions::default()
    }
}

#[test]
fn impact_end_reading_moves_only_the_rotating_impacts_decelerations() {
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let tests = TestsFile::builtin().unwrap();
    let cg = validate_at(&p, &tests, &planar(), AccelAt::Cg).unwrap();
    let end = validate_at(&p, &tests, &planar(), AccelAt::ImpactEnd).unwrap();
    for (a, b) in cg.cases.iter().zip(&end.cases) {
        let (pa, pb) = (a.caskdrop.as_ref().unwrap(), b.caskdrop.as_ref().unwrap());
        // the same drops: every crush, duration and both raw decelerations identical
        for q in [Quantity::Crush, Quantity::Duration] {
            assert_eq!(q.of(pa), q.of(pb), "{} {:?}", a.id, q);
        }
        assert_eq!(pa.decel_cg_g, pb.decel_cg_g);
        assert_eq!(pa.decel_end_g, pb.decel_end_g);
        // the compared value is the chosen one
        assert_eq!(pa.decel_g, pa.decel_cg_g);
        assert_eq!(pb.decel_g, pb.decel_end_g);
        match a.id.as_str() {
            // no rotation in an end drop at 90 deg or a flat side drop: end = CG (to rounding)
            "A" | "C" => assert!(
                (pb.decel_g - pa.decel_g).abs() < 1e-6 * pa.decel_g,
                "{}: {} vs {}",
                a.id,
                pb.decel_g,
                pa.decel_g
            ),
            // the planar primary impact of a slapdown mostly rotates the package: the struck end
            // decelerates several times harder than the CG (17.5 g vs 69 g on the calibrated deck)
            "D1" => assert!(
                pb.decel_g > 2.0 * pa.decel_g,
                "D1: end {} vs CG {}",
                pb.decel_g,
                pa.decel_g
            ),
            _ => {}
        }
    }
    assert!(
        caskdrop::report::validation::validation_table(&end, UnitSystem::Us)
            .title
            .contains("impact end")
    );
}

#[test]
fn paper_spin_strengthens_the_paper_models_secondary_impact() {
    // The paper model's step 2 starts from rest (phi' = 0): D2 is weak (about 6 g). With the
    // primary's angular impulse carried, the secondary end arrives faster (16.9 m/s against
    // 6.2 m/s, dynamics/paper.rs), so D2's deceleration grows; A, B, C (single impacts) stay.
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let tests = TestsFile::builtin().unwrap();
    let paper = |carry_spin| DropOptions {
        model: Model::Paper { carry_spin },
        ..DropOptions::default()
    };
    let lit = validate_at(&p, &tests, &paper(false), AccelAt::Cg).unwrap();
    let spin = validate_at(&p, &tests, &paper(true), AccelAt::Cg).unwrap();
    let d = |r: &caskdrop::validation::ValidationReport, id: &str| {
        r.cases
            .iter()
            .find(|c| c.id == id)
            .and_then(|c| c.caskdrop.clone())
            .unwrap()
            .decel_g
    };
    for id in ["A", "B", "C"] {
        assert_eq!(d(&lit, id), d(&spin, id), "{id}");
    }
    assert!(
        d(&spin, "D2") > 3.0 * d(&lit, "D2"),
        "D2 {} vs {}",
        d(&spin, "D2"),
        d(&lit, "D2")
    );
    assert!(
        caskdrop::report::validation::validation_table(&spin, UnitSystem::Us)
            .title
            .contains("spin carried")
    );
}

#[test]
fn zone_lockup_strain_gives_the_zone_its_own_material() {
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let q = resolve(&p, "zone.E.lockup_strain").unwrap();
    assert_eq!(q.get(&p), 0.65);
    let mut pp = p.clone();
    q.set(&mut pp, 0.72);
    assert_eq!(q.get(&pp), 0.72);
    let n = p.materials.len();
    assert_eq!(pp.materials.len(), n + 1, "one copy");
    assert_eq!(pp.materials[n].name, "al5052@E");
    for l in &pp.limiters {
        for z in &l.geometry.zones.zones {
            let eps = pp.materials[z.material].law.lockup_strain();
            assert_eq!(eps, if z.name == "E" { 0.72 } else { 0.65 }, "{}", z.name);
        }
    }
    // a second set reuses the copy; a material's dynamic slope reaches the copy too, its lock-up
    // strain does not
    q.set(&mut pp, 0.70);
    assert_eq!(pp.materials.len(), n + 1);
    resolve(&p, "dynamic.b").unwrap().set(&mut pp, 0.03);
    resolve(&p, "lockup_strain").unwrap().set(&mut pp, 0.6);
    let copy = &pp.materials[n];
    assert!(matches!(copy.dynamic, caskdrop::material::DynamicLaw::Linear { b, .. } if b == 0.03));
    assert_eq!(copy.law.lockup_strain(), 0.70);
    assert_eq!(pp.materials[0].law.lockup_strain(), 0.6);
    // unknown zone
    assert!(resolve(&p, "zone.Q.lockup_strain").is_err());
}

#[test]
fn deck_zone_lockup_override_parses_and_round_trips() {
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let vals = vec![(resolve(&p, "zone.S.lockup_strain").unwrap(), 0.77)];
    let text = calibrated_deck(HISTAR100_START_TOML, &vals, &[]).unwrap();
    let back = parse_deck(&text, "zone override", None).unwrap();
    assert_eq!(vals[0].0.get(&back), 0.77);
    // both limiters' S zones (bottom same_as top) share one copy; E and K keep the material's
    let m: Vec<&str> = back.materials.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(m, ["al5052", "al5052@S"]);
    for l in &back.limiters {
        for z in &l.geometry.zones.zones {
            let want = if z.name == "S" { 0.77 } else { 0.65 };
            assert_eq!(back.materials[z.material].law.lockup_strain(), want);
            if let PressureLaw::Analytic {
                lockup_stiffness, ..
            } = back.materials[z.material].law
            {
                assert_eq!(lockup_stiffness, 20.0, "only eps_L differs");
            }
        }
    }
    // out of range (at or below the elastic strain, or at 1): a deck error naming the field
    for bad in ["0.01", "1.0"] {
        let t = text.replace("lockup_strain = 0.77", &format!("lockup_strain = {bad}"));
        let e = parse_deck(&t, "bad", None).unwrap_err().to_string();
        assert!(e.contains("zones[") && e.contains("lockup_strain"), "{e}");
    }
}

#[test]
fn per_zone_lockup_fit_recovers_a_synthetic_truth() {
    // Synthetic measurements from the planar model at zone E eps_L = 0.60, zone S eps_L = 0.70
    // (material 0.65 elsewhere), E = 2300 psi; fitted from the deck's 0.65 / 0.65 / 2000 psi.
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let truth = [
        ("zone.E", 2300.0 * caskdrop::units::PSI),
        ("zone.E.lockup_strain", 0.60),
        ("zone.S.lockup_strain", 0.70),
    ];
    let mut tests = TestsFile::builtin().unwrap();
    let cases = plan_cases(&p, &tests, &TABLE1_IDS).unwrap();
    let r = Runner::with_options(&p, cases, tests.test_scale(), planar()).unwrap();
    let mut q = r.package.clone();
    for (n, v) in truth {
        resolve(&p, n).unwrap().set(&mut q, v);
    }
    for (c, pr) in tests.cases.iter_mut().zip(&r.predict(&q)) {
        let pr = pr.as_ref().unwrap();
        c.measured.decel_g = pr.decel_g;
        c.measured.crush_in = pr.crush_in;
        c.measured.duration_ms = Readings::One(pr.duration_ms);
    }
    let spec = CalibrationSpec {
        fit: truth.iter().map(|(n, _)| (*n).into()).collect(),
        model: Model::Planar {
            friction: Friction::None,
        },
        ..CalibrationSpec::default()
    };
    let rep = calibrate(&p, &tests, &spec).unwrap();
    rep.check().unwrap();
    for ((name, t), (qq, v)) in truth.iter().zip(&rep.values) {
        assert_eq!(&qq.name, name);
        // exact data: the fit's step test (relative 1e-8 in ln p) leaves far less than 0.5 %
        assert!((v - t).abs() < 0.005 * t, "{name}: fitted {v}, truth {t}");
    }
    assert!(rep.solver.cost < 1e-6, "cost {}", rep.solver.cost);
}
