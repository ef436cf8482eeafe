//! Benchmark of the static crush model (issue 2): one F-d curve of the built-in example at the
//! default resolution, and the table of 91 curves (theta 0..90 by 1 deg) on one core and on all
//! cores, with the area accuracy of the default resolution against a 4x finer reference.
//!
//! Run: `cargo bench -p caskdrop --bench crush`.

use caskdrop::crush::{AreaTable, CrushCurve, CrushSettings, CurveAreas};
use caskdrop::deck::builtin_example;
use caskdrop::geometry::Resolution;
use caskdrop::package::End;
use std::time::Instant;

fn time<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    let _ = f();
    let t = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(f());
    }
    t.elapsed().as_secs_f64() / reps as f64
}

fn main() {
    let p = builtin_example().expect("built-in example");
    let geom = &p.limiters[0].geometry;
    let s = CrushSettings::default();
    println!("caskdrop crush benchmark (built-in HI-STAR 100-like example, geometry inferred)");
    println!(
        "default resolution: {} x {} cells, edge depth {}, {} crush steps",
        s.resolution.strips, s.resolution.nodes_v, s.resolution.edge_depth, s.steps
    );
    for th in [0.0f64, 15.0, 67.5, 90.0] {
        let t = time(20, || {
            CrushCurve::compute(geom, &p.materials, th.to_radians(), s)
        });
        println!("  one F-d curve, theta {th:5.1} deg: {:8.3} ms", t * 1e3);
    }
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let t1 = one.install(|| {
        time(2, || {
            AreaTable::build(&p, End::Top, 0.0, 90f64.to_radians(), 1f64.to_radians(), s)
        })
    });
    let tn = time(2, || {
        AreaTable::build(&p, End::Top, 0.0, 90f64.to_radians(), 1f64.to_radians(), s)
    });
    println!(
        "  91 curves (0..90 by 1 deg), 1 thread: {:8.1} ms ({:.3} ms a curve)",
        t1 * 1e3,
        t1 / 91.0 * 1e3
    );
    println!(
        "  91 curves, {} threads:         {:8.1} ms (speed-up {:.2})",
        rayon::current_num_threads(),
        tn * 1e3,
        t1 / tn
    );
    // accuracy of the default resolution: worst area error against a 4x finer grid
    let fine = CrushSettings {
        resolution: Resolution {
            strips: 640,
            nodes_v: 320,
            edge_depth: 3,
            edge_iterations: 16,
        },
        ..s
    };
    let mut worst: f64 = 0.0;
    for th in [0.0f64, 15.0, 45.0, 67.5, 90.0] {
        let a = CurveAreas::compute(geom, &p.materials, th.to_radians(), s).expect("areas");
        let b = CurveAreas::compute(geom, &p.materials, th.to_radians(), fine).expect("areas");
        for k in a.steps / 10..=a.steps {
            for (x, y) in [
                (&a.areas.external, &b.areas.external),
                (&a.areas.internal, &b.areas.internal),
            ] {
                let (xa, ya) = (x.total_area(k), y.total_area(k));
                if ya > 0.0 {
                    worst = worst.max((xa / ya - 1.0).abs());
                }
            }
        }
    }
    println!(
        "  area accuracy at the default resolution (d >= 10 % of available, vs 640 x 320): {:.3} %",
        worst * 100.0
    );
}
