//! SVG plots of a design study, drawn with [`crate::plot::LinePlot`]: the package profile with its
//! zones and backbone, F-d curves, deceleration time histories, and peak g and crush against the
//! drop angle with the limits and the CG-over-corner line.

use crate::crush::CrushCurve;
use crate::design::{DesignPoint, Envelope, Study};
use crate::dynamics::Response;
use crate::geometry::SolidOfRevolution;
use crate::package::{End, Package};
use crate::pipeline::single_impact_angle;
use crate::plot::{LinePlot, LineStyle, PlotError, Series};
use crate::units::{Shown, UnitSystem, G0};

/// A zone's (name, legend label, outline points).
type ZoneOutline = (String, String, Vec<(f64, f64)>);

/// Closed outline of a solid of revolution in the package's (x, r) half-plane, both halves
/// (r and -r), x = sign s for a limiter frame; a NaN point ends it (so outlines can share a
/// series).
fn outline(solid: &SolidOfRevolution, sign: f64, u: UnitSystem) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = Vec::new();
    let pr = &solid.profile;
    if pr.is_empty() {
        return v;
    }
    let l = |a: f64| u.length(a);
    v.push((l(sign * pr[0].0), 0.0));
    for &(s, r) in pr {
        v.push((l(sign * s), l(r)));
    }
    let last = pr[pr.len() - 1].0;
    v.push((l(sign * last), 0.0));
    for &(s, r) in pr.iter().rev() {
        v.push((l(sign * s), -l(r)));
    }
    v.push((l(sign * pr[0].0), 0.0));
    v.push((f64::NAN, f64::NAN));
    v
}

/// The package in section: overpack, both limiters' envelopes, backbone parts and the zone
/// regions (boxes clipped to the envelope's bounding box; the honeycomb is what lies inside the
/// envelope and outside the backbone; the rest zone fills what no box holds).
pub fn profile_svg(p: &Package, u: UnitSystem) -> Result<String, PlotError> {
    let lu = u.length_unit();
    let mut env = Vec::new();
    let mut core = Vec::new();
    // (zone name, legend label, outline points)
    let mut zones: Vec<ZoneOutline> = Vec::new();
    for end in [End::Top, End::Bottom] {
        let sign = end.sign();
        let g = &p.limiter(end).geometry;
        env.extend(outline(&g.envelope, sign, u));
        // the first core part is the overpack end when it reaches under the envelope
        for part in &g.core.parts {
            core.extend(outline(part, sign, u));
        }
        let (s0, s1) = g.envelope.s_range();
        let rmax = g.envelope.max_radius();
        for z in &g.zones.zones {
            let k = match zones.iter().position(|(n, _, _)| *n == z.name) {
                Some(k) => k,
                None => {
                    let label = if z.rest {
                        format!("zone {} (the rest)", z.name)
                    } else {
                        format!("zone {}", z.name)
                    };
                    zones.push((z.name.clone(), label, Vec::new()));
                    zones.len() - 1
                }
            };
            for rg in &z.regions {
                let (a, b) = (rg.s_min.max(s0), rg.s_max.min(s1));
                let (c, d) = (rg.r_min.max(0.0), rg.r_max.min(rmax));
                if a >= b || c >= d {
                    continue;
                }
                for side in [1.0, -1.0] {
                    let pts = [(a, c), (b, c), (b, d), (a, d), (a, c)];
                    for (s, r) in pts {
                        zones[k].2.push((u.length(sign * s), side * u.length(r)));
                    }
                    zones[k].2.push((f64::NAN, f64::NAN));
                }
            }
        }
    }
    let op = outline(&p.overpack, 1.0, u);
    let mut plot = LinePlot::new(
        format!("{}: section (x along the axis from the datum)", p.name),
        format!("x [{lu}]"),
        format!("r [{lu}]"),
    )
    .with_series(Series::new("limiter envelope", env))
    .with_series(Series::new("overpack", op))
    .with_series(Series::new("backbone (rigid)", core));
    let styles = [LineStyle::Dashed, LineStyle::Dotted, LineStyle::DashDot];
    for (k, (_, label, pts)) in zones.into_iter().enumerate() {
        let s = Series::new(label, pts).styled(styles[k % styles.len()]);
        plot = plot.with_series(s);
    }
    plot.with_size(1000, 560).with_equal_aspect().to_svg()
}

/// Static F-d curves (force against total crush), one per (label, curve). The force axis ends
/// a little above the plateau (1.6 x the highest force at lock-up), with each curve's lock-up
/// crush marked: past it the force rises steeply to its value at the available crush, which a
/// note gives (off the scale).
pub fn fd_svg(
    p: &Package,
    curves: &[(String, CrushCurve)],
    u: UnitSystem,
) -> Result<String, PlotError> {
    let fu = u.force_unit();
    let at = |c: &CrushCurve, d: f64| crate::accelerogram::interp(&c.d, &c.force, d);
    let plateau = curves
        .iter()
        .map(|(_, c)| at(c, c.lockup_crush))
        .filter(|f| f.is_finite())
        .fold(0.0_f64, f64::max);
    let dmax = curves
        .iter()
        .map(|(_, c)| c.available)
        .fold(0.0_f64, f64::max);
    let mut plot = LinePlot::new(
        format!(
            "Static F-d curves, top limiter, nominal strengths ({})",
            p.name
        ),
        format!("total crush d [{}]", u.length_unit()),
        format!("force F [{fu}]"),
    );
    let styles = [
        LineStyle::Solid,
        LineStyle::Dashed,
        LineStyle::Dotted,
        LineStyle::DashDot,
    ];
    let mut top = Vec::new();
    for (k, (label, c)) in curves.iter().enumerate() {
        let pts =
            c.d.iter()
                .zip(&c.force)
                .map(|(&d, &f)| (u.length(d), u.force(f)))
                .collect();
        plot = plot.with_series(
            Series::new(
                format!(
                    "{label} (lock-up at {}, available {})",
                    u.show(Shown::Length, c.lockup_crush),
                    u.show(Shown::Length, c.available)
                ),
                pts,
            )
            .styled(styles[k % styles.len()]),
        );
        if let Some(f) = c.force.last() {
            top.push(format!("{label} {:.0} {fu}", u.force(*f)));
        }
    }
    if plateau > 0.0 {
        plot = plot
            .with_y_range(0.0, u.force(1.6 * plateau))
            .with_x_range(0.0, u.length(dmax) * 1.02)
            .with_note(format!(
                "past lock-up the honeycomb is solid and F rises steeply, off this scale; at the available crush: {}",
                top.join(", ")
            ));
    }
    plot.with_size(900, 520).to_svg()
}

/// Deceleration at the CG (the contact force over the weight, what an accelerometer reads)
/// against time, one series per (label, response), with the g limit. The time axis covers the
/// primary and secondary impacts (rebounds and resting contact after them are cut off and
/// said so).
pub fn histories_svg(limit_g: f64, runs: &[(String, Response)]) -> Result<String, PlotError> {
    let end = runs
        .iter()
        .flat_map(|(_, r)| {
            r.impacts
                .iter()
                .filter(|i| i.kind != crate::dynamics::ImpactKind::Later)
                .map(|i| i.t_contact + i.duration)
        })
        .filter(|t| t.is_finite())
        .fold(0.0_f64, f64::max);
    let last = runs
        .iter()
        .filter_map(|(_, r)| r.history.last().map(|h| h.t))
        .fold(0.0_f64, f64::max);
    let mut plot = LinePlot::new(
        "Deceleration time histories of the governing cases (CG)",
        "time from first contact [ms]",
        "deceleration at the CG, contact force / weight [g]",
    )
    .with_limit(format!("limit {limit_g:.0} g"), limit_g);
    let styles = [
        LineStyle::Solid,
        LineStyle::Dashed,
        LineStyle::Dotted,
        LineStyle::DashDot,
    ];
    for (k, (label, r)) in runs.iter().enumerate() {
        let pts = r.history.iter().map(|h| (h.t * 1e3, h.reading_g)).collect();
        plot = plot.with_series(Series::new(label.clone(), pts).styled(styles[k % styles.len()]));
    }
    if end > 0.0 && last > 1.15 * end {
        plot = plot.with_x_range(0.0, 1.15 * end * 1e3).with_note(format!(
            "to the end of the primary and secondary impacts; the runs go on to {:.0} ms (rebounds, then the package at rest on the target at 1 g)",
            last * 1e3
        ));
    }
    plot.with_size(900, 520).to_svg()
}

/// Sorted unique angles of the envelope and, per angle, a reduction over the points there.
fn by_angle(e: &Envelope, f: impl Fn(&[&DesignPoint]) -> f64) -> Vec<(f64, f64)> {
    let mut angles: Vec<f64> = e.points.iter().map(|p| p.theta_deg).collect();
    angles.sort_by(f64::total_cmp);
    angles.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    angles
        .into_iter()
        .map(|a| {
            let pts: Vec<&DesignPoint> = e
                .points
                .iter()
                .filter(|p| (p.theta_deg - a).abs() < 1e-9)
                .collect();
            (a, f(&pts))
        })
        .collect()
}

fn max_of(pts: &[&DesignPoint], f: impl Fn(&DesignPoint) -> Option<f64>) -> f64 {
    let v = pts
        .iter()
        .filter_map(|p| f(p))
        .filter(|x| x.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    if v.is_finite() {
        v
    } else {
        f64::NAN
    }
}

fn min_of(pts: &[&DesignPoint], f: impl Fn(&DesignPoint) -> Option<f64>) -> f64 {
    let v = pts
        .iter()
        .filter_map(|p| f(p))
        .filter(|x| x.is_finite())
        .fold(f64::INFINITY, f64::min);
    if v.is_finite() {
        v
    } else {
        f64::NAN
    }
}

/// Peak g against the drop angle over all tolerance cases: the envelope (max over cases) of the
/// primary and secondary impacts, the least over cases, the g limit, and vertical lines at the
/// CG-over-corner angle and the single-impact boundary.
pub fn peak_g_svg(s: &Study, e: &Envelope) -> Result<String, PlotError> {
    let p = &s.package;
    let c = p.cg_over_corner(End::Top);
    LinePlot::new(
        format!(
            "Peak deceleration vs drop angle, {} tolerance cases ({})",
            s.cases.len(),
            p.name
        ),
        "drop angle theta [deg]",
        "peak deceleration at the CG, contact force / weight [g]",
    )
    .with_series(Series::new(
        "primary, max over cases",
        by_angle(e, |v| max_of(v, |p| p.primary.as_ref().map(|i| i.peak_g))),
    ))
    .with_series(
        Series::new(
            "secondary, max over cases",
            by_angle(e, |v| max_of(v, |p| p.secondary.as_ref().map(|i| i.peak_g))),
        )
        .styled(LineStyle::Dashed),
    )
    .with_series(
        Series::new(
            "all impacts, min over cases",
            by_angle(e, |v| min_of(v, |p| Some(p.peak_g))),
        )
        .styled(LineStyle::Dotted),
    )
    .with_limit(format!("limit {:.0} g", e.limit_g), e.limit_g)
    .with_marker(
        format!("CG over corner {:.1} deg", c.theta.to_degrees()),
        c.theta.to_degrees(),
    )
    .with_marker(
        format!(
            "single impact from {:.1} deg",
            single_impact_angle(p).to_degrees()
        ),
        single_impact_angle(p).to_degrees(),
    )
    .with_size(900, 520)
    .to_svg()
}

/// Crush against the drop angle: the deepest over cases for the primary and secondary impacts
/// and the available crush of the primary limiter (the overpack-contact limit).
pub fn crush_svg(s: &Study, e: &Envelope, u: UnitSystem) -> Result<String, PlotError> {
    let p = &s.package;
    let c = p.cg_over_corner(End::Top);
    let l = |x: f64| u.length(x);
    LinePlot::new(
        format!(
            "Crush vs drop angle, {} tolerance cases ({})",
            s.cases.len(),
            p.name
        ),
        "drop angle theta [deg]",
        format!("total crush [{}]", u.length_unit()),
    )
    .with_series(Series::new(
        "primary, deepest over cases",
        by_angle(e, |v| l(max_of(v, |p| p.primary.as_ref().map(|i| i.crush)))),
    ))
    .with_series(
        Series::new(
            "secondary, deepest over cases",
            by_angle(e, |v| {
                l(max_of(v, |p| p.secondary.as_ref().map(|i| i.crush)))
            }),
        )
        .styled(LineStyle::Dashed),
    )
    .with_series(
        Series::new(
            "available crush, primary (overpack contact)",
            by_angle(e, |v| {
                l(min_of(v, |p| p.primary.as_ref().map(|i| i.available)))
            }),
        )
        .styled(LineStyle::Dotted),
    )
    .with_marker(
        format!("CG over corner {:.1} deg", c.theta.to_degrees()),
        c.theta.to_degrees(),
    )
    .with_size(900, 520)
    .to_svg()
}

/// Empirical distribution of the Monte Carlo peak g: fraction of samples at or below g, with the
/// limit.
pub fn mc_cdf_svg(limit_g: f64, peak_g: &[f64]) -> Result<String, PlotError> {
    let mut v: Vec<f64> = peak_g.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let n = v.len().max(1) as f64;
    let stride = (v.len() / 2000).max(1);
    let pts: Vec<(f64, f64)> = v
        .iter()
        .enumerate()
        .filter(|(i, _)| i % stride == 0 || *i + 1 == v.len())
        .map(|(i, &g)| (g, (i + 1) as f64 / n))
        .collect();
    LinePlot::new(
        "Monte Carlo: distribution of the peak deceleration",
        "peak deceleration at the CG [g]",
        "fraction of drops at or below",
    )
    .with_series(Series::new("empirical CDF", pts))
    .with_marker(format!("limit {limit_g:.0} g"), limit_g)
    .with_size(900, 480)
    .to_svg()
}

/// Weight of the package in the unit system's force unit (for captions): W = M g0.
pub fn weight(p: &Package, u: UnitSystem) -> f64 {
    u.force(p.mass * G0)
}

/// The strength window: envelope peak g / limit and deepest crush / available against the
/// common factor k on every zone's strength, the limit 1, the interval where both pass shaded.
pub fn window_svg(w: &crate::sizing::StrengthWindow, name: &str) -> Result<String, PlotError> {
    let g: Vec<(f64, f64)> = w.rows.iter().map(|r| (r.k, r.peak_g / w.limit_g)).collect();
    let c: Vec<(f64, f64)> = w.rows.iter().map(|r| (r.k, r.crush_ratio)).collect();
    let hi = g
        .iter()
        .chain(&c)
        .map(|p| p.1)
        .filter(|v| v.is_finite())
        .fold(1.2f64, f64::max)
        .min(3.0);
    let mut plot = LinePlot::new(
        format!("Strength window ({name})"),
        "common factor k on every zone's crush strength [-]",
        "fraction of the limit [-]",
    )
    .with_series(Series::new(
        format!(
            "peak g / {:.0} g limit (contact force / weight, CG)",
            w.limit_g
        ),
        g,
    ))
    .with_series(
        Series::new("crush / available crush (deepest impact)", c).styled(LineStyle::Dashed),
    )
    .with_limit("limit", 1.0)
    .with_y_range(0.0, hi * 1.05)
    .with_bands(
        if w.feasible.is_empty() {
            "no k passes both".to_string()
        } else {
            format!(
                "passes both: k in {}",
                super::size::intervals_text(&w.feasible)
            )
        },
        &w.feasible,
    )
    .with_size(900, 480);
    if w.feasible.is_empty() {
        plot = plot.with_note(
            "no common factor passes both criteria: see the table for which one fails at each k",
        );
    }
    if hi >= 3.0 {
        plot = plot.with_note("values above 3 are off the scale (see the table)");
    }
    plot.to_svg()
}
