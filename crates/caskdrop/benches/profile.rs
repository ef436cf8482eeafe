//! Benchmark of the cost against the number of profile points: one `caskdrop drop` of the
//! built-in example (area tables, F-d curves and dynamics, as the command runs it) with its
//! 3-point envelope and with the same envelope written as a fine polyline of 241 points (every
//! segment cut into 120, the same shape, as a CAD export gives), and the per-call cost of the
//! geometry queries the dynamics makes at every step (lowest point, its slope, available crush).
//!
//! Run: `cargo bench -p caskdrop --bench profile`.

use caskdrop::deck::builtin_example;
use caskdrop::dynamics::LimiterModel;
use caskdrop::package::Package;
use caskdrop::pipeline::{run_drop, DropOptions, PackageTables};
use std::time::Instant;

/// Mean wall time (s) of `f`, repeated until about `budget` seconds have passed (at least once).
fn time<T>(budget: f64, mut f: impl FnMut() -> T) -> f64 {
    let t = Instant::now();
    let mut reps = 0usize;
    while reps == 0 || t.elapsed().as_secs_f64() < budget {
        std::hint::black_box(f());
        reps += 1;
    }
    t.elapsed().as_secs_f64() / reps as f64
}

/// The built-in example with both envelopes' segments cut into `pieces` parts.
fn refined(pieces: usize) -> Package {
    let mut p = builtin_example().expect("built-in example");
    for l in p.limiters.iter_mut() {
        l.geometry.envelope = l.geometry.envelope.subdivided(pieces);
    }
    p
}

/// Mean time (s) of one round of the three per-step geometry queries.
fn queries(t: &PackageTables) -> f64 {
    let lim = &t.top;
    let n = 200_000;
    let start = Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let th = (-20.0 + 40.0 * i as f64 / n as f64).to_radians();
        acc += lim.support_depth(th) + lim.support_slope(th) + lim.available_crush(th);
    }
    std::hint::black_box(acc);
    start.elapsed().as_secs_f64() / n as f64
}

fn main() {
    let o = DropOptions::default();
    let coarse = builtin_example().expect("built-in example");
    let fine = refined(120);
    let pts = |p: &Package| p.limiters[0].geometry.envelope.profile.len();
    println!(
        "caskdrop profile-points benchmark (built-in HI-STAR 100-like example, geometry inferred)"
    );
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let all = rayon::current_num_threads();
    println!("  one drop as `caskdrop drop` runs it (area tables, curves, dynamics)");
    for theta in [15.0, 90.0] {
        for threads in [1, all] {
            let run = |p: &Package| {
                let go = || time(2.0, || run_drop(p, theta, &o).expect("drop"));
                if threads == 1 {
                    one.install(go)
                } else {
                    go()
                }
            };
            let (t4, t240) = (run(&coarse), run(&fine));
            println!(
                "  drop at {theta:4.1} deg, {threads} thread(s): {} points {:9.1} ms, {} points {:9.1} ms, ratio {:6.2}",
                pts(&coarse),
                t4 * 1e3,
                pts(&fine),
                t240 * 1e3,
                t240 / t4
            );
        }
    }
    let (_, tc) = run_drop(&coarse, 15.0, &o).expect("drop");
    let (_, tf) = run_drop(&fine, 15.0, &o).expect("drop");
    let (q4, q240) = (queries(&tc), queries(&tf));
    println!(
        "  lowest point + slope + available crush, one call each: {} points {:7.1} ns, {} points {:7.1} ns, ratio {:6.2}",
        pts(&coarse),
        q4 * 1e9,
        pts(&fine),
        q240 * 1e9,
        q240 / q4
    );
}
