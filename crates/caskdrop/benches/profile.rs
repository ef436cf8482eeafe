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

/// Wall times (s) of `a` and `b`, each the fastest of runs taken in turn (a, b, a, b, ...) until
/// about `budget` seconds have passed (at least twice each): the minimum is the cost of the work,
/// least disturbed by whatever else the machine runs, and taking turns exposes both to the same
/// disturbances.
fn fastest<T, U>(budget: f64, mut a: impl FnMut() -> T, mut b: impl FnMut() -> U) -> (f64, f64) {
    let start = Instant::now();
    let (mut ta, mut tb) = (f64::INFINITY, f64::INFINITY);
    let mut rounds = 0;
    while rounds < 2 || start.elapsed().as_secs_f64() < budget {
        let t = Instant::now();
        std::hint::black_box(a());
        ta = ta.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        std::hint::black_box(b());
        tb = tb.min(t.elapsed().as_secs_f64());
        rounds += 1;
    }
    (ta, tb)
}

/// The built-in example with both envelopes' segments cut into `pieces` parts.
fn refined(pieces: usize) -> Package {
    let mut p = builtin_example().expect("built-in example");
    for l in p.limiters.iter_mut() {
        l.geometry.envelope = l.geometry.envelope.subdivided(pieces);
    }
    p
}

/// Calls of each query in [`queries`].
const QUERIES: usize = 200_000;

/// The three per-step geometry queries at `QUERIES` angles over -20..20 deg.
fn queries(t: &PackageTables) -> f64 {
    let lim = &t.top;
    let mut acc = 0.0;
    for i in 0..QUERIES {
        let th = (-20.0 + 40.0 * i as f64 / QUERIES as f64).to_radians();
        acc += lim.support_depth(th) + lim.support_slope(th) + lim.available_crush(th);
    }
    acc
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
                let go = || run_drop(p, theta, &o).expect("drop");
                if threads == 1 {
                    one.install(go)
                } else {
                    go()
                }
            };
            let (t4, t240) = fastest(3.0, || run(&coarse), || run(&fine));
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
    let (q4, q240) = fastest(1.0, || queries(&tc), || queries(&tf));
    let (q4, q240) = (q4 / QUERIES as f64, q240 / QUERIES as f64);
    println!(
        "  lowest point + slope + available crush, one call each: {} points {:7.1} ns, {} points {:7.1} ns, ratio {:6.2}",
        pts(&coarse),
        q4 * 1e9,
        pts(&fine),
        q240 * 1e9,
        q240 / q4
    );
}
