//! Monte Carlo study (paper section 2, step 6, taken probabilistically): crush strength, weight
//! and drop angle drawn from the deck's distributions; the distribution of peak g and crush and
//! the probability of exceeding each limit, with a Wilson score interval.
//!
//! Sample i draws from [`CounterRng::new`]`(seed, i)` only, and the results are collected in
//! index order, so a study is reproducible and identical on any number of threads.

use super::rng::CounterRng;
use super::study::{DesignPoint, Study, SweepAngle};
use super::DesignError;
use crate::dynamics::{simulate, LimiterModel};
use crate::pipeline::{drop_case, rigid_body};
use rayon::prelude::*;
use serde::Serialize;

/// z of the two-sided 95 % normal interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// A limiter model whose static force is another's times a factor c: F(theta, d) = c F0(theta, d).
///
/// When every zone's crush strength is scaled by the same c, the inequality test of section 4
/// (p1 A1 < p2 A2) compares c p1 A1 with c p2 A2, so the crush site, the interface crushes and the
/// curve's shape are unchanged and the force is exactly c times the nominal force; the dynamic
/// multiplier (a force-weighted mean) is unchanged too. This spares rebuilding the curves per
/// sample.
pub struct ScaledLimiter<'a, M: LimiterModel> {
    /// the nominal model
    pub inner: &'a M,
    /// the factor c on every crush strength
    pub factor: f64,
}

impl<M: LimiterModel> LimiterModel for ScaledLimiter<'_, M> {
    fn support_depth(&self, theta: f64) -> f64 {
        self.inner.support_depth(theta)
    }
    fn support_slope(&self, theta: f64) -> f64 {
        self.inner.support_slope(theta)
    }
    fn contact_arm(&self, theta: f64, crush: f64) -> f64 {
        self.inner.contact_arm(theta, crush)
    }
    fn static_force(&self, theta: f64, crush: f64) -> f64 {
        self.factor * self.inner.static_force(theta, crush)
    }
    fn crush_split(&self, theta: f64, crush: f64) -> (f64, f64) {
        self.inner.crush_split(theta, crush)
    }
    fn available_crush(&self, theta: f64) -> f64 {
        self.inner.available_crush(theta)
    }
    fn dynamic_factor(&self, theta: f64, crush: f64, v: f64) -> f64 {
        self.inner.dynamic_factor(theta, crush, v)
    }
    fn unloading_stiffness(&self) -> f64 {
        self.inner.unloading_stiffness()
    }
    fn force_tangent(&self, theta: f64, crush: f64) -> f64 {
        self.factor * self.inner.force_tangent(theta, crush)
    }
    fn footprint_extent(&self, theta: f64, crush: f64) -> (f64, f64) {
        self.inner.footprint_extent(theta, crush)
    }
}

/// One Monte Carlo sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct McSample {
    /// sample index (its random stream)
    pub index: u64,
    /// factor on every crush strength
    pub crush_factor: f64,
    /// factor on mass and inertia
    pub weight_factor: f64,
    /// drop angle (deg)
    pub theta_deg: f64,
    /// max over impacts of the CG peak g
    pub peak_g: f64,
    /// max over impacts of the total crush (m)
    pub crush: f64,
    /// max over impacts of crush / available
    pub crush_ratio: f64,
    /// a limiter bottomed out
    pub bottoming: bool,
    /// the drop failed (counted as exceeding every limit)
    pub error: Option<String>,
}

/// Summary statistics of a sample: mean = x_m + sum (x_i - x_m) / n (x_m the median, so that
/// identical values give their value exactly), sample standard deviation
/// sqrt(sum (x_i - mean)^2 / (n - 1)), extremes and percentiles (linear interpolation between
/// order statistics: x at rank h = (n - 1) q).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// number of finite values
    pub n: usize,
    /// mean
    pub mean: f64,
    /// sample standard deviation
    pub sd: f64,
    /// minimum
    pub min: f64,
    /// 5th percentile
    pub p05: f64,
    /// median
    pub p50: f64,
    /// 95th percentile
    pub p95: f64,
    /// 99th percentile
    pub p99: f64,
    /// maximum
    pub max: f64,
}

/// Statistics of the finite values of `v` (NaN everywhere when there are none).
pub fn stats(v: &[f64]) -> Stats {
    let mut x: Vec<f64> = v.iter().copied().filter(|a| a.is_finite()).collect();
    x.sort_by(f64::total_cmp);
    let n = x.len();
    if n == 0 {
        return Stats {
            n,
            mean: f64::NAN,
            sd: f64::NAN,
            min: f64::NAN,
            p05: f64::NAN,
            p50: f64::NAN,
            p95: f64::NAN,
            p99: f64::NAN,
            max: f64::NAN,
        };
    }
    // shifted by the median: exact for identical values, and less cancellation in the sd
    let shift = x[n / 2];
    let mean = shift + x.iter().map(|a| a - shift).sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (x.iter().map(|a| (a - mean) * (a - mean)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    Stats {
        n,
        mean,
        sd,
        min: x[0],
        p05: percentile(&x, 0.05),
        p50: percentile(&x, 0.5),
        p95: percentile(&x, 0.95),
        p99: percentile(&x, 0.99),
        max: x[n - 1],
    }
}

/// Percentile q of sorted values: x[i] + (h - i) (x[i+1] - x[i]), h = (n - 1) q, i = floor(h).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * q.clamp(0.0, 1.0);
    let i = h.floor() as usize;
    if i + 1 >= n {
        return sorted[n - 1];
    }
    sorted[i] + (h - i as f64) * (sorted[i + 1] - sorted[i])
}

/// Wilson score interval for a binomial proportion k / n at normal quantile z:
///
/// ```text
///   centre = (p + z^2 / 2n) / (1 + z^2 / n)
///   half   = z / (1 + z^2 / n) sqrt(p (1 - p) / n + z^2 / 4n^2)
/// ```
pub fn wilson(k: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let nf = n as f64;
    let p = k as f64 / nf;
    let z2 = z * z;
    let den = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / den;
    let half = z / den * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    // k = 0 and k = n give an end at p exactly in exact arithmetic: keep it so under rounding
    (
        (centre - half).max(0.0).min(p),
        (centre + half).min(1.0).max(p),
    )
}

/// Estimated probability of exceeding a limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Exceedance {
    /// the limit, in words
    pub limit: String,
    /// samples exceeding it
    pub count: usize,
    /// samples
    pub n: usize,
    /// estimate k / n
    pub p: f64,
    /// Wilson 95 % interval, lower end
    pub lo: f64,
    /// Wilson 95 % interval, upper end
    pub hi: f64,
}

impl Exceedance {
    fn new(limit: String, count: usize, n: usize) -> Self {
        let (lo, hi) = wilson(count, n, Z95);
        Exceedance {
            limit,
            count,
            n,
            p: if n > 0 {
                count as f64 / n as f64
            } else {
                f64::NAN
            },
            lo,
            hi,
        }
    }
}

/// Result of a Monte Carlo study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct McResult {
    /// seed
    pub seed: u64,
    /// every sample, in index order
    pub samples: Vec<McSample>,
    /// peak g (CG)
    pub peak_g: Stats,
    /// maximum crush (m)
    pub crush: Stats,
    /// crush / available crush
    pub crush_ratio: Stats,
    /// probability of exceeding the g limit and of bottoming out
    pub exceedance: Vec<Exceedance>,
}

impl Study {
    /// The Monte Carlo study: `n` samples, sample i drawing (crush factor, weight factor, angle)
    /// in that order from its own stream (seed, i); each drop uses the nominal curves scaled by
    /// the crush factor (`ScaledLimiter`, exact for a common factor) and the package with mass
    /// and inertia scaled by the weight factor, at the ambient temperature. Runs on all cores;
    /// `progress(n)` is called as samples complete.
    pub fn monte_carlo(
        &self,
        n: usize,
        seed: u64,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<McResult, DesignError> {
        if n == 0 {
            return Err(DesignError::Spec(
                "the number of Monte Carlo samples must be at least 1".into(),
            ));
        }
        let samples: Vec<McSample> = (0..n as u64)
            .into_par_iter()
            .map(|i| {
                let s = self.sample(seed, i);
                progress(1);
                s
            })
            .collect();
        Ok(self.result_from_samples(seed, samples))
    }

    /// The study's result from samples already drawn (any index order of a full set is the
    /// caller's to keep; the statistics and exceedance counts follow the order given): what
    /// [`Study::monte_carlo`] returns, so that a study split across workers and merged in index
    /// order gives the single run's result bit for bit. A failed drop counts as exceeding.
    pub fn result_from_samples(&self, seed: u64, samples: Vec<McSample>) -> McResult {
        let n = samples.len();
        let limit = self.package.acceptance.peak_g;
        let col = |f: &dyn Fn(&McSample) -> f64| samples.iter().map(f).collect::<Vec<f64>>();
        let over = samples
            .iter()
            .filter(|s| s.error.is_some() || s.peak_g > limit)
            .count();
        let bottom = samples
            .iter()
            .filter(|s| s.error.is_some() || s.bottoming)
            .count();
        McResult {
            seed,
            peak_g: stats(&col(&|s| s.peak_g)),
            crush: stats(&col(&|s| s.crush)),
            crush_ratio: stats(&col(&|s| s.crush_ratio)),
            exceedance: vec![
                Exceedance::new(format!("peak g > {limit:.1} g"), over, n),
                Exceedance::new(
                    "bottoming (crush reaches the available crush)".into(),
                    bottom,
                    n,
                ),
            ],
            samples,
        }
    }

    /// Sample `index` of the study under `seed` (a pure function of both).
    pub fn sample(&self, seed: u64, index: u64) -> McSample {
        let mc = &self.spec.monte_carlo;
        let mut rng = CounterRng::new(seed, index);
        let c = mc.crush.sample(&mut rng);
        let w = mc.weight.sample(&mut rng);
        let th = mc.theta_deg.sample(&mut rng).clamp(0.0, 90.0);
        let mut out = McSample {
            index,
            crush_factor: c,
            weight_factor: w,
            theta_deg: th,
            peak_g: f64::NAN,
            crush: f64::NAN,
            crush_ratio: f64::NAN,
            bottoming: false,
            error: None,
        };
        let mut p = self.package.clone();
        p.mass *= w;
        p.inertia *= w;
        let theta = th.to_radians();
        let t = self.nominal_tables().for_angle(theta);
        let top = ScaledLimiter {
            inner: &t.top,
            factor: c,
        };
        let bottom = ScaledLimiter {
            inner: t.bottom(),
            factor: c,
        };
        match simulate(
            &rigid_body(&p),
            &top,
            &bottom,
            &drop_case(&p, theta, &self.options),
        ) {
            Ok(r) => {
                let angle = SweepAngle {
                    deg: th,
                    label: String::new(),
                };
                let dp = DesignPoint::from_response(0, &angle, &r, p.acceptance.peak_g);
                out.peak_g = dp.peak_g;
                out.crush_ratio = dp.crush_ratio;
                out.crush = dp
                    .primary
                    .iter()
                    .chain(dp.secondary.iter())
                    .chain(dp.later.iter())
                    .map(|i| i.crush)
                    .fold(f64::NEG_INFINITY, f64::max);
                out.bottoming = dp.bottoming;
            }
            Err(e) => out.error = Some(e.to_string()),
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_a_hand_computation() {
        // k = 5, n = 100, z = 1.96: centre 0.0650, half 0.0418 (Wilson 1927; e.g. Newcombe 1998)
        let (lo, hi) = wilson(5, 100, 1.96);
        assert!((lo - 0.02154).abs() < 5e-5, "{lo}");
        assert!((hi - 0.11175).abs() < 5e-5, "{hi}");
        // zero successes: lower end 0, upper z^2 / (n + z^2)
        let (lo, hi) = wilson(0, 1000, 1.96);
        assert_eq!(lo, 0.0);
        assert!((hi - 1.96f64.powi(2) / (1000.0 + 1.96f64.powi(2))).abs() < 1e-12);
    }

    #[test]
    fn percentiles_interpolate() {
        let s = stats(&[4.0, 1.0, 3.0, 2.0, 5.0]);
        assert_eq!((s.min, s.p50, s.max), (1.0, 3.0, 5.0));
        assert!((s.p05 - 1.2).abs() < 1e-12 && (s.p95 - 4.8).abs() < 1e-12);
        assert!((s.sd - 2.5f64.sqrt()).abs() < 1e-12);
    }
}
