//! Timing of the design study of the built-in example (plain harness, std::time; run with
//! `cargo bench -p caskdrop --bench design`):
//!
//! * the default envelope: 18 tolerance cases (3 crush x 2 weights x 3 temperatures) x 94 angles
//!   (0..90 by 1 deg and the exact special ones) + the slapdown-critical angle, including the
//!   interpenetration areas (once) and the F-d curves (once per strength set); aim < 1 s;
//! * a Monte Carlo study of `CASKDROP_BENCH_SAMPLES` drops (default 100,000); aim < 60 s.
//!
//! Both on all cores (rayon); set RAYON_NUM_THREADS to change.

use caskdrop::deck::{builtin_design, builtin_example};
use caskdrop::design::Study;
use caskdrop::pipeline::DropOptions;
use std::time::Instant;

fn main() {
    let p = builtin_example().expect("built-in example");
    let spec = builtin_design().expect("built-in [design]");
    let threads = rayon::current_num_threads();
    let mut best = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut drops = 0;
    for _ in 0..3 {
        let t0 = Instant::now();
        let study = Study::new(&p, &spec, 1.0, DropOptions::default()).expect("study");
        let t1 = Instant::now();
        let env = study.envelope(&|_| {});
        let t2 = Instant::now();
        drops = env.points.len();
        let (a, b) = ((t1 - t0).as_secs_f64(), (t2 - t1).as_secs_f64());
        if a + b < best.0 {
            best = (a + b, a, b);
        }
    }
    println!(
        "design envelope, built-in example, {threads} threads: {drops} drops in {:.3} s (best of 3): areas + curves {:.3} s, drops {:.3} s ({:.2} ms a drop per thread)",
        best.0,
        best.1,
        best.2,
        best.2 * 1e3 * threads as f64 / drops as f64
    );
    let n: usize = std::env::var("CASKDROP_BENCH_SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    let study = Study::new(&p, &spec, 1.0, DropOptions::default()).expect("study");
    let t0 = Instant::now();
    let r = study.monte_carlo(n, 1, &|_| {}).expect("monte carlo");
    let dt = t0.elapsed().as_secs_f64();
    println!(
        "Monte Carlo, {threads} threads: {n} drops in {dt:.2} s ({:.3} ms a drop per thread); peak g mean {:.2} sd {:.2} p95 {:.2}; P(> {:.0} g) = {:.4} [{:.4}, {:.4}]",
        dt * 1e3 * threads as f64 / n as f64,
        r.peak_g.mean,
        r.peak_g.sd,
        r.peak_g.p95,
        p.acceptance.peak_g,
        r.exceedance[0].p,
        r.exceedance[0].lo,
        r.exceedance[0].hi
    );
}
