//! `validate` on the built-in example: the table's structure, every caskdrop number computed
//! (it moves with the deck), the paper's and measured columns fixed by the tests file.

use caskdrop::deck::{parse_deck, HISTAR100_START_TOML};
use caskdrop::dynamics::Model;
use caskdrop::units::UnitSystem;
use caskdrop::validation::TestsFile;
use caskdrop::validation::{similitude, validate, Quantity};

fn cell_number(c: &caskdrop::report::table::Cell) -> f64 {
    c.number()
        .unwrap_or_else(|| panic!("'{c}' is not a number"))
}

#[test]
fn table_structure_and_every_number_is_computed() {
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let tests = TestsFile::builtin().unwrap();
    let rep = validate(&p, &tests, Model::Paper { carry_spin: false }).unwrap();
    let t = caskdrop::report::validation::validation_table(&rep, UnitSystem::Us);
    assert_eq!(t.headers.len(), 12);
    assert_eq!(
        t.rows.len(),
        5 * 3 + 1,
        "5 cases x 3 quantities, B's duration twice"
    );
    for r in &t.rows {
        assert_eq!(r.len(), 12);
        let v = cell_number(&r[6]);
        assert!(v.is_finite() && v > 0.0, "caskdrop cell {v} in {r:?}");
    }
    // B compares the external crush, and has a row per duration reading with its error
    let b_crush = &t.rows[4];
    assert_eq!(b_crush[3], "external crush");
    assert_eq!(b_crush[4], "in");
    let (b1, b2) = (&t.rows[5], &t.rows[6]);
    assert_eq!((cell_number(&b1[8]), cell_number(&b2[8])), (61.0, 45.2));
    assert_eq!((cell_number(&b1[5]), cell_number(&b2[5])), (1.0, 2.0));
    assert_ne!(cell_number(&b1[9]), cell_number(&b2[9]));
    // the paper's mean errors are the published table's: 2.7 % decel, 11.6 % crush
    let dec = rep
        .summary
        .iter()
        .find(|s| s.quantity == Quantity::Decel)
        .unwrap();
    assert!((dec.paper_mae - 2.72).abs() < 0.01, "{}", dec.paper_mae);
    let cr = rep
        .summary
        .iter()
        .find(|s| s.quantity == Quantity::Crush)
        .unwrap();
    assert!((cr.paper_mae - 11.6).abs() < 0.05, "{}", cr.paper_mae);
    // the geometry-inferred note and the source line
    assert!(t.notes.iter().any(|n| n.contains("geometry inferred")));
    assert!(t.notes.iter().any(|n| n.contains("Table 1")));
    // caskdrop's errors are computed from its column and the measured one
    let a = &rep.cases[0];
    let pred = a.caskdrop.as_ref().unwrap();
    let e = (pred.decel_g - 53.9) / 53.9 * 100.0;
    assert!((a.caskdrop_errors(Quantity::Decel)[0] - e).abs() < 1e-12);
    // markdown and CSV carry the same rows
    assert_eq!(
        t.to_csv().lines().filter(|l| !l.starts_with('#')).count(),
        17
    );
    assert!(t.to_markdown().contains("| A | end drop, 90 deg |"));
}

#[test]
fn changing_a_crush_strength_changes_the_predictions_only() {
    let tests = TestsFile::builtin().unwrap();
    let base = caskdrop::deck::builtin_start_example().unwrap();
    let text = HISTAR100_START_TOML.replacen(
        "crush_strength = \"2000 psi\"",
        "crush_strength = \"2400 psi\"",
        1,
    );
    assert_ne!(text, HISTAR100_START_TOML);
    let stronger = parse_deck(&text, "modified", None).unwrap();
    let r0 = validate(&base, &tests, Model::Paper { carry_spin: false }).unwrap();
    let r1 = validate(&stronger, &tests, Model::Paper { carry_spin: false }).unwrap();
    let (t0, t1) = (
        caskdrop::report::validation::validation_table(&r0, UnitSystem::Us),
        caskdrop::report::validation::validation_table(&r1, UnitSystem::Us),
    );
    // zone E (end core) carries the end drop: its deceleration rises, its crush falls
    let a0 = r0.cases[0].caskdrop.as_ref().unwrap();
    let a1 = r1.cases[0].caskdrop.as_ref().unwrap();
    assert!(
        a1.decel_g > a0.decel_g * 1.05,
        "{} -> {}",
        a0.decel_g,
        a1.decel_g
    );
    assert!(
        a1.crush_in < a0.crush_in * 0.97,
        "{} -> {}",
        a0.crush_in,
        a1.crush_in
    );
    // the paper's and the measured columns stay the same
    for (x, y) in t0.rows.iter().zip(&t1.rows) {
        assert_eq!(x[7], y[7]);
        assert_eq!(x[8], y[8]);
        assert_eq!(x[10], y[10]);
    }
    assert_ne!(t0.rows[0][6], t1.rows[0][6]);
}

#[test]
fn similitude_differences_are_gravity_sized() {
    // Without gravity the replica scales exactly; with it, the quarter-scale article feels
    // gravity as 0.25 g full-size equivalent instead of 1 g, so single impacts differ by the order
    // of 1 g / (peak g) in deceleration (a few %), and much less in crush and duration.
    let p = caskdrop::deck::builtin_start_example().unwrap();
    let tests = TestsFile::builtin().unwrap();
    let sim = similitude(&p, &tests, Model::Paper { carry_spin: false }).unwrap();
    let t = caskdrop::report::validation::similitude_table(&sim, UnitSystem::Us);
    let rows = &sim.rows;
    assert_eq!(rows.len(), 15);
    assert_eq!(t.rows.len(), 15);
    for r in rows
        .iter()
        .filter(|r| ["A", "B", "C"].contains(&r.id.as_str()))
    {
        let d = r.difference_percent.unwrap();
        let limit = if r.quantity == Quantity::Decel {
            10.0
        } else {
            3.0
        };
        assert!(d.abs() < limit, "{} {:?}: {d} %", r.id, r.quantity);
        assert!(d != 0.0, "gravity must show: {} {:?}", r.id, r.quantity);
    }
}

#[test]
fn bottoming_is_shown_not_hidden() {
    // An end core of 100 psi (1/20 of the deck's) cannot stop the package in its 17.659 in of
    // honeycomb: the end drop bottoms out and every row of case A says so.
    let text = HISTAR100_START_TOML.replacen(
        "crush_strength = \"2000 psi\"",
        "crush_strength = \"100 psi\"",
        1,
    );
    let weak = parse_deck(&text, "weak", None).unwrap();
    let rep = validate(
        &weak,
        &TestsFile::builtin().unwrap(),
        Model::Paper { carry_spin: false },
    )
    .unwrap();
    let a = rep.cases[0].caskdrop.as_ref().unwrap();
    let b = a.bottoming_in.expect("the end drop bottoms out");
    assert!((b - 17.659).abs() < 0.01, "bottoming at {b} in");
    let t = caskdrop::report::validation::validation_table(&rep, UnitSystem::Us);
    for r in &t.rows[0..3] {
        assert!(r[11].shown().starts_with("BOTTOMS OUT"), "{r:?}");
    }
    assert!(t.rows[3..]
        .iter()
        .all(|r| !r[11].shown().starts_with("BOTTOMS OUT at 17.66")));
}
