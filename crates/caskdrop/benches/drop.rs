//! Benchmark of the drop dynamics on the built-in example with its real F-d curves (issue 3):
//! one drop per case with the curves already tabulated, and a sweep of 91 angles (0..90 deg by
//! 1 deg) over one table of curves for own angles -90..90 deg.
//!
//! Run: `cargo bench -p caskdrop --bench drop`.

use caskdrop::deck::builtin_example;
use caskdrop::dynamics::{Friction, Model};
use caskdrop::pipeline::{run_with_tables, DropOptions, PackageAreas};
use std::time::Instant;

fn main() {
    let p = builtin_example().expect("built-in example");
    let o = DropOptions::default();
    let t = Instant::now();
    let areas = PackageAreas::build(
        &p,
        -90f64.to_radians(),
        90f64.to_radians(),
        1f64.to_radians(),
        o.settings,
    )
    .expect("areas");
    let t_areas = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let tables = areas.tables(&p).expect("tables");
    let t_tables = t.elapsed().as_secs_f64();
    println!("caskdrop drop benchmark (built-in HI-STAR 100-like example, geometry inferred)");
    println!(
        "  area table, 181 angles (-90..90 by 1 deg), all threads: {:8.1} ms",
        t_areas * 1e3
    );
    println!(
        "  F-d curves from the areas (181 angles):                  {:8.1} ms",
        t_tables * 1e3
    );
    let planar = |friction| Model::Planar { friction };
    let cases = [
        ("end drop 90 deg, paper (1-DOF)", 90.0, Model::PAPER),
        ("end drop 90 deg, planar, to rest", 90.0, Model::PLANAR),
        ("CG over corner 67.5 deg, paper", 67.5, Model::PAPER),
        ("CG over corner 67.5 deg, planar", 67.5, Model::PLANAR),
        ("side drop 0 deg, paper", 0.0, Model::PAPER),
        ("side drop 0 deg, planar", 0.0, Model::PLANAR),
        ("slapdown 15 deg, paper model", 15.0, Model::PAPER),
        ("slapdown 15 deg, planar, no friction", 15.0, Model::PLANAR),
        (
            "slapdown 15 deg, planar, stick",
            15.0,
            planar(Friction::Stick),
        ),
    ];
    for (name, th, model) in cases {
        let oo = DropOptions { model, ..o };
        let reps = 20;
        let t = Instant::now();
        for _ in 0..reps {
            std::hint::black_box(
                run_with_tables(&p, f64::to_radians(th), &tables, &oo).expect("drop"),
            );
        }
        println!(
            "  one drop, {name:38}: {:8.3} ms",
            t.elapsed().as_secs_f64() / reps as f64 * 1e3
        );
    }
    for model in [Model::PAPER, Model::PLANAR] {
        let oo = DropOptions { model, ..o };
        let t = Instant::now();
        // the paper model refuses the smallest angles (overlapping impacts): counted, not run
        let mut refused = 0;
        for i in 0..=90 {
            if std::hint::black_box(run_with_tables(&p, f64::to_radians(i as f64), &tables, &oo))
                .is_err()
            {
                refused += 1;
            }
        }
        println!(
            "  sweep of 91 angles, {} model, one thread: {:8.1} ms ({refused} angles refused by the model)",
            model.name(),
            t.elapsed().as_secs_f64() * 1e3
        );
    }
}
