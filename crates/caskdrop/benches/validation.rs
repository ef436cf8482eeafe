//! Timing of `validate` (Table 1 on the quarter-scale article, areas included) and of a
//! four-parameter `calibrate` (zone E, K, S and the dynamic slope b on all of Table 1, nine
//! starts: three uniform factors and six scattered). Plain harness, std::time:
//! `cargo bench -p caskdrop --bench validation`.
//! Aim: a few seconds each on the 2-core machine.

use caskdrop::dynamics::Model;
use caskdrop::validation::validate;
use caskdrop::validation::TestsFile;
use caskdrop::validation::{calibrate, CalibrationSpec};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let p = caskdrop::deck::builtin_example().expect("built-in deck");
    let tests = TestsFile::builtin().expect("built-in Table 1");
    let n = 3;
    let t0 = Instant::now();
    for _ in 0..n {
        black_box(validate(&p, &tests, Model::PAPER).expect("validate"));
    }
    let v = t0.elapsed().as_secs_f64() / n as f64;
    println!("validate (5 cases, quarter scale, areas built): {v:.3} s");
    let spec = CalibrationSpec {
        fit: ["zone.E", "zone.K", "zone.S", "dynamic.b"]
            .map(Into::into)
            .to_vec(),
        ..CalibrationSpec::default()
    };
    let t0 = Instant::now();
    let rep = black_box(calibrate(&p, &tests, &spec).expect("calibrate"));
    let c = t0.elapsed().as_secs_f64();
    println!(
        "calibrate (4 parameters, 5 cases, {} starts): {c:.3} s, {} evaluations in the best start ({:.1} ms an evaluation of the 4 drops)",
        rep.starts.len(),
        rep.solver.evaluations,
        c * 1e3 / rep.starts.len() as f64 / rep.solver.evaluations.max(1) as f64
    );
}
