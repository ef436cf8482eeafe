//! A drop-test record against the prediction for the same case (issue 6, `caskdrop compare`):
//! the same filter-free metrics rules on both, at full size, with a curve-shape measure.
//!
//! * The measured channel is filtered and measured by [`analyze`]; the chosen channel (or the
//!   rigid-body CG fit when the record has positions, else the first channel) is compared.
//! * The prediction is run on the article as tested (scale s) and read as an accelerometer on the
//!   package axis at the channel's position x from the CG would read it: the specific force
//!   a_y(x) + g, with the rigid-body vertical acceleration
//!   a_y(x) = a_y,cg - x (cos(phi) alpha - sin(phi) omega^2) (phi the axis angle, top end lower).
//! * Both go to full size (acceleration x s, time / s, crush / s) and are aligned at their pulse
//!   starts (the extrapolated leading edges of [`pulse_metrics`]), then compared point by point
//!   (Sprague and Geers magnitude, phase and combined errors, [`compare_histories`]).

use super::{
    analyze, compare_histories, pulse_metrics, to_full_size, Accelerogram, AccelerogramError,
    AnalysisOptions, Comparison, PulseMetrics,
};
use crate::dynamics::Response;
use crate::units::G0;
use serde::Serialize;

/// The measured and predicted pulses side by side.
#[derive(Debug, Clone, Serialize)]
pub struct TestComparison {
    /// the record
    pub source: String,
    /// the channel compared
    pub channel: String,
    /// its axial position from the CG (m), when known
    pub position_m: Option<f64>,
    /// scale of the test article (model / full size)
    pub scale: f64,
    /// the filter applied to the record
    pub filter: String,
    /// measured pulse, full size
    pub measured: PulseMetrics,
    /// predicted pulse at the same position, full size, same rules
    pub predicted: PulseMetrics,
    /// curve-shape comparison of the aligned full-size histories
    pub curve: Comparison,
    /// measured deceleration history, full size: (t from pulse start \[s\], a \[g\])
    pub measured_history: Vec<(f64, f64)>,
    /// predicted history, full size: (t from pulse start \[s\], a \[g\])
    pub predicted_history: Vec<(f64, f64)>,
    /// warnings of the record and the comparison
    pub warnings: Vec<String>,
}

/// Why a comparison cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// the record could not be analysed
    #[error(transparent)]
    Record(#[from] AccelerogramError),
    /// no such channel
    #[error("{file}: no channel named '{name}'; the record has: {have}")]
    NoChannel {
        /// the record
        file: String,
        /// the name asked for
        name: String,
        /// the names it has
        have: String,
    },
    /// no pulse found
    #[error("{0}: no deceleration pulse found")]
    NoPulse(String),
}

/// The predicted accelerometer reading (specific force, m/s^2) at axial position `x` from the
/// CG (on the axis, positive towards the top end), from a simulated history.
pub fn predicted_reading(r: &Response, x: f64) -> Vec<(f64, f64)> {
    r.history
        .iter()
        .map(|h| {
            let ay = h.ay_g * G0 - x * (h.phi.cos() * h.alpha - h.phi.sin() * h.omega * h.omega);
            (h.t, ay + G0)
        })
        .collect()
}

/// The predicted reading over the primary and secondary impacts (to 20 % past their end: the
/// rebounds and the resting contact of a run to rest are left out), resampled at the record's
/// rate `rate` (with 20 % of the event's length of free fall before and after) and passed
/// through the record's filter, so that both are measured on the same footing.
pub fn filtered_prediction(
    r: &Response,
    x: f64,
    opts: &AnalysisOptions,
    rate: f64,
) -> Result<(Vec<f64>, Vec<f64>), AccelerogramError> {
    // the impact the record is about: the primary and the secondary, not the rebounds and the
    // resting contact (1 g for ever) of a run to rest
    let end = r
        .impacts
        .iter()
        .filter(|i| i.kind != crate::dynamics::ImpactKind::Later)
        .map(|i| i.t_contact + i.duration)
        .filter(|t| t.is_finite())
        .fold(0.0_f64, f64::max);
    let mut pred = predicted_reading(r, x);
    if end > 0.0 {
        let cut = end * 1.2;
        pred.retain(|p| p.0 <= cut);
    }
    let (t0, t1) = (
        pred.first().map_or(0.0, |p| p.0),
        pred.last().map_or(0.0, |p| p.0),
    );
    let pad = 0.2 * (t1 - t0);
    let n = (((t1 - t0 + 2.0 * pad) * rate).ceil() as usize).max(2);
    let (ht, ha): (Vec<f64>, Vec<f64>) = pred.iter().copied().unzip();
    let t: Vec<f64> = (0..n).map(|i| t0 - pad + i as f64 / rate).collect();
    let a: Vec<f64> = t
        .iter()
        .map(|&ti| {
            if ti < t0 || ti > t1 {
                0.0
            } else {
                super::interp(&ht, &ha, ti)
            }
        })
        .collect();
    let a = opts
        .filter
        .apply(&a, rate)
        .map_err(|e| AccelerogramError::Options {
            file: "prediction".into(),
            reason: format!("filtering the prediction: {e}"),
        })?;
    Ok((t, a))
}

/// Compare `rec` (as tested, at scale `opts.scale`) with the prediction `r` for the same case, run
/// on the article as tested; `channel` picks a channel by name.
pub fn compare_with_prediction(
    rec: &Accelerogram,
    opts: &AnalysisOptions,
    channel: Option<&str>,
    r: &Response,
) -> Result<TestComparison, CompareError> {
    let (report, filtered) = analyze(rec, opts)?;
    let names: Vec<&str> = filtered.channels.iter().map(|c| c.name.as_str()).collect();
    let index = match channel {
        Some(n) => names
            .iter()
            .position(|&c| c == n)
            .ok_or_else(|| CompareError::NoChannel {
                file: rec.source.clone(),
                name: n.to_string(),
                have: names.join(", "),
            })?,
        None => names.iter().position(|&c| c == "CG (fit)").unwrap_or(0),
    };
    let ch = &filtered.channels[index];
    let s = opts.scale;
    let gsub = if opts.subtract_gravity { G0 } else { 0.0 };
    let v0 = opts.drop_height.map(|h| (2.0 * G0 * h).sqrt());
    let nopulse = || CompareError::NoPulse(rec.source.clone());
    let m_tested = pulse_metrics(&filtered.time, &ch.accel, v0, gsub).ok_or_else(nopulse)?;
    let x = ch.position.unwrap_or(0.0);
    let (pt, pa) = filtered_prediction(r, x, opts, filtered.sample_rate_hz())?;
    let p_tested = pulse_metrics(&pt, &pa, v0, gsub).ok_or_else(nopulse)?;
    let measured = to_full_size(&m_tested, s);
    let predicted = to_full_size(&p_tested, s);
    let full = |t: &[f64], a: &[f64], pol: f64, t0: f64| -> Vec<(f64, f64)> {
        t.iter()
            .zip(a)
            .map(|(&t, &a)| ((t - t0) / s, pol * a * s / G0))
            .collect()
    };
    let measured_history = full(&filtered.time, &ch.accel, m_tested.polarity, m_tested.start);
    let predicted_history = full(&pt, &pa, p_tested.polarity, p_tested.start);
    let curve = compare_histories(&measured_history, &predicted_history);
    let mut warnings = report.warnings.clone();
    warnings.extend(curve.warnings.iter().cloned());
    Ok(TestComparison {
        source: rec.source.clone(),
        channel: ch.name.clone(),
        position_m: ch.position,
        scale: s,
        filter: report.filter.clone(),
        measured,
        predicted,
        curve,
        measured_history,
        predicted_history,
        warnings,
    })
}
