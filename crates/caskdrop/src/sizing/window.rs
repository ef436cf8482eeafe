//! The strength window: one common factor k on every zone's crush strength, and the envelope's
//! highest peak g and deepest crush as functions of k. Lower strengths lower the g but use more
//! crush; below k_bottoming a limiter bottoms out somewhere, above k_g-limit the g limit is
//! exceeded somewhere; the design has room where both pass.

use super::eval::{with_strengths, zone_strengths, Criteria};
use super::spec::Margins;
use super::SizingError;
use crate::design::{Study, SweepAngle};
use serde::Serialize;

/// The envelope at one factor k.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowRow {
    /// the factor on every zone's crush strength
    pub k: f64,
    /// highest CG peak g over the drops
    pub peak_g: f64,
    /// angle of it (deg)
    pub peak_g_theta: f64,
    /// highest crush / available crush (1 + the crush lacked / available where a single impact
    /// bottoms out, `super::eval::bottoming_deficit`; at least 1 for any bottoming)
    pub crush_ratio: f64,
    /// angle of it (deg)
    pub crush_theta: f64,
    /// least crush margin available - crush over the impacts (m)
    pub min_margin: f64,
    /// drops that bottom out
    pub bottoming: usize,
    /// drops that did not finish
    pub unfinished: usize,
    /// g slack ((1 - m_g) limit - peak g) / limit
    pub g_slack: f64,
    /// crush slack (1 - m_c) - crush / available
    pub crush_slack: f64,
}

impl WindowRow {
    /// Every criterion passes with its margin.
    pub fn pass(&self) -> bool {
        self.unfinished == 0 && self.g_slack >= 0.0 && self.crush_slack >= 0.0
    }
}

/// The strength window of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrengthWindow {
    /// one row per factor, ascending
    pub rows: Vec<WindowRow>,
    /// the g limit (g)
    pub limit_g: f64,
    /// the margins applied
    pub margins: Margins,
    /// intervals of k where the crush criterion passes (edges interpolated linearly on the
    /// slack between factors)
    pub crush_ok: Vec<(f64, f64)>,
    /// intervals of k where the g criterion passes
    pub g_ok: Vec<(f64, f64)>,
    /// intervals of k where every criterion passes: the window
    pub feasible: Vec<(f64, f64)>,
    /// drops per factor (distinct cases x sweep angles)
    pub drops_per_factor: usize,
}

/// The default factors: 0.5 to 2.0 in steps of 0.15 (11 envelopes).
pub fn default_factors() -> Vec<f64> {
    (0..=10).map(|i| 0.5 + 0.15 * i as f64).collect()
}

/// Intervals of k where slack(k) >= 0, the edges where the linear interpolation between two
/// factors crosses zero (an interval of one factor is [k, k]).
pub fn intervals(ks: &[f64], slack: &[f64]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<f64> = None;
    for i in 0..ks.len() {
        let ok = slack[i] >= 0.0;
        if ok && open.is_none() {
            open = Some(if i == 0 || !slack[i - 1].is_finite() {
                ks[i]
            } else {
                cross(ks[i - 1], slack[i - 1], ks[i], slack[i])
            });
        }
        if !ok {
            if let Some(a) = open.take() {
                let b = if slack[i].is_finite() {
                    cross(ks[i - 1], slack[i - 1], ks[i], slack[i])
                } else {
                    ks[i - 1]
                };
                out.push((a, b));
            }
        }
    }
    if let (Some(a), Some(&last)) = (open, ks.last()) {
        out.push((a, last));
    }
    out
}

/// Where the line through (k0, s0), (k1, s1) crosses zero.
fn cross(k0: f64, s0: f64, k1: f64, s1: f64) -> f64 {
    if s1 == s0 {
        return k0;
    }
    (k0 - s0 * (k1 - k0) / (s1 - s0)).clamp(k0.min(k1), k0.max(k1))
}

/// The envelope at each factor k on every zone's crush strength (ascending, positive), over the
/// study's distinct tolerance cases ([`super::distinct_cases`]) at its sweep angles that are multiples
/// of `step_deg` and its special angles (the sizing's working set, [`super::Evaluator`]; a step
/// equal to the study's takes every angle; the slapdown-critical refinement of
/// [`Study::envelope`] is not run), the areas reused.
pub fn strength_window(
    study: &Study,
    ks: &[f64],
    margins: Margins,
    step_deg: f64,
) -> Result<StrengthWindow, SizingError> {
    if ks.is_empty()
        || ks.iter().any(|k| !(k.is_finite() && *k > 0.0))
        || ks.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(SizingError::Factors(
            "they must be positive and ascending".into(),
        ));
    }
    if !(step_deg.is_finite() && step_deg > 0.0) {
        return Err(SizingError::Factors(format!(
            "the angle step {step_deg} deg must be positive"
        )));
    }
    let base = zone_strengths(&study.package);
    let jobs: Vec<(usize, SweepAngle)> = super::Evaluator::new(study, step_deg).jobs();
    let limit = study.package.acceptance.peak_g;
    let mut rows = Vec::new();
    for &k in ks {
        let s: Vec<(String, f64)> = base.iter().map(|(n, p)| (n.clone(), p * k)).collect();
        let st = study.restrength(&with_strengths(&study.package, &s))?;
        let pts = st.points(&jobs);
        // a bottoming single impact with the crush it lacked, so that the crush slack crosses
        // zero continuously and its interpolated edge means something
        let c = Criteria::of_with(&pts, &|p| super::eval::bottoming_deficit(&st, p));
        let theta = |i: Option<usize>| i.map_or(f64::NAN, |i| pts[i].theta_deg);
        rows.push(WindowRow {
            k,
            peak_g: c.peak_g,
            peak_g_theta: theta(c.peak_g_at),
            crush_ratio: c.crush_ratio,
            crush_theta: theta(c.crush_at),
            min_margin: pts
                .iter()
                .filter(|p| p.finished)
                .map(|p| p.min_margin)
                .fold(f64::INFINITY, f64::min),
            bottoming: c.bottoming,
            unfinished: c.unfinished,
            g_slack: c.g_slack(limit, margins.g),
            crush_slack: c.crush_slack(margins.crush),
        });
    }
    let fin = |r: &WindowRow, v: f64| if r.unfinished > 0 { -1.0 } else { v };
    let g: Vec<f64> = rows.iter().map(|r| fin(r, r.g_slack)).collect();
    let c: Vec<f64> = rows.iter().map(|r| fin(r, r.crush_slack)).collect();
    let both: Vec<f64> = g.iter().zip(&c).map(|(a, b)| a.min(*b)).collect();
    Ok(StrengthWindow {
        g_ok: intervals(ks, &g),
        crush_ok: intervals(ks, &c),
        feasible: intervals(ks, &both),
        rows,
        limit_g: limit,
        margins,
        drops_per_factor: jobs.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_interpolate_their_edges() {
        let ks = [0.5, 1.0, 1.5, 2.0];
        // crosses zero at 0.75 (from -1 to 1) and at 1.75 (from 1 to -1)
        let v = intervals(&ks, &[-1.0, 1.0, 1.0, -1.0]);
        assert_eq!(v, vec![(0.75, 1.75)]);
        assert_eq!(intervals(&ks, &[1.0, 1.0, 1.0, 1.0]), vec![(0.5, 2.0)]);
        assert!(intervals(&ks, &[-1.0; 4]).is_empty());
        // from -1 at 1.5 to 3 at 2.0: zero at 1.5 + 0.5 / 4
        assert_eq!(intervals(&ks, &[-1.0, -1.0, -1.0, 3.0]), vec![(1.625, 2.0)]);
    }
}
