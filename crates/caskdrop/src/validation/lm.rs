//! A short bounded Levenberg-Marquardt least-squares solver with a forward-difference Jacobian.
//!
//! Minimises C(x) = 1/2 sum_i r_i(x)^2 subject to lo <= x <= hi. Each iteration solves
//!
//! ```text
//!   (J^T J + lambda diag(J^T J)) delta = -J^T r,     x_new = clamp(x + delta, lo, hi)
//! ```
//!
//! (Marquardt's scaling), accepts the step when C decreases (lambda / 3) and otherwise retries
//! with lambda x 4. Converged when the relative decrease of C is below `ftol`, the step below
//! `xtol`, or the projected gradient below `gtol`. A failed evaluation at a trial point counts as
//! a rejected step. Written here rather than taken from a crate because the problems are tiny
//! (at most a few parameters and a few tens of residuals), need simple bounds, and each residual
//! evaluation is a set of drop simulations that can fail.

use serde::Serialize;

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LmOptions {
    /// maximum iterations (Jacobian evaluations)
    pub max_iter: usize,
    /// relative cost decrease for convergence
    pub ftol: f64,
    /// step size (in x) for convergence
    pub xtol: f64,
    /// projected-gradient infinity norm for convergence
    pub gtol: f64,
    /// forward-difference step in x. The default 1e-2 (in ln p: a 1 % change of the parameter)
    /// is chosen for the drop problems: their outputs carry small jumps (event times, e.g. a
    /// 0.4 % flicker of the side-drop separation time) that a 1e-5 step would turn into
    /// derivatives of several units; at 1e-2 such a jump moves an elasticity by at most 0.4 and
    /// the truncation error of a smooth response stays near 1 % of its elasticity.
    pub fd_step: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iter: 60,
            ftol: 1e-10,
            xtol: 1e-7,
            gtol: 1e-10,
            fd_step: 1e-2,
        }
    }
}

/// The solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LmResult {
    /// the parameters
    pub x: Vec<f64>,
    /// residuals at x
    pub residuals: Vec<f64>,
    /// Jacobian at x, row per residual
    pub jacobian: Vec<Vec<f64>>,
    /// C(x) = 1/2 sum r^2
    pub cost: f64,
    /// cost at the start
    pub initial_cost: f64,
    /// iterations done
    pub iterations: usize,
    /// residual evaluations done
    pub evaluations: usize,
    /// whether a convergence test was met
    pub converged: bool,
    /// which test, or why it stopped
    pub reason: String,
}

/// 1/2 sum r^2.
pub fn cost(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

/// Solve the small dense system A x = b by Gaussian elimination with partial pivoting; None when
/// singular.
pub fn solve(a: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let mut m: Vec<Vec<f64>> = a
        .iter()
        .zip(b)
        .map(|(row, &bi)| {
            let mut r = row.clone();
            r.push(bi);
            r
        })
        .collect();
    for k in 0..n {
        let piv = (k..n).max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))?;
        if m[piv][k].abs() < 1e-300 || !m[piv][k].is_finite() {
            return None;
        }
        m.swap(k, piv);
        let pivot = m[k].clone();
        for row in m.iter_mut().skip(k + 1) {
            let f = row[k] / pivot[k];
            for (a, b) in row[k..].iter_mut().zip(&pivot[k..]) {
                *a -= f * b;
            }
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| m[k][j] * x[j]).sum();
        x[k] = (m[k][n] - s) / m[k][k];
    }
    Some(x)
}

/// Inverse of a small symmetric positive-definite matrix (None when singular).
pub fn inverse(a: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let mut cols = Vec::with_capacity(n);
    for j in 0..n {
        let e: Vec<f64> = (0..n).map(|i| if i == j { 1.0 } else { 0.0 }).collect();
        cols.push(solve(a, &e)?);
    }
    Some(
        (0..n)
            .map(|i| (0..n).map(|j| cols[j][i]).collect())
            .collect(),
    )
}

/// J^T J and J^T r.
pub fn normal_equations(j: &[Vec<f64>], r: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let n = j.first().map_or(0, |row| row.len());
    let mut a = vec![vec![0.0; n]; n];
    let mut g = vec![0.0; n];
    for (row, &ri) in j.iter().zip(r) {
        for p in 0..n {
            g[p] += row[p] * ri;
            for q in 0..n {
                a[p][q] += row[p] * row[q];
            }
        }
    }
    (a, g)
}

/// Forward-difference Jacobian at x (step away from an upper bound).
pub fn jacobian<E>(
    f: &mut impl FnMut(&[f64]) -> Result<Vec<f64>, E>,
    x: &[f64],
    r: &[f64],
    hi: &[f64],
    h: f64,
) -> Result<Vec<Vec<f64>>, E> {
    let mut jac = vec![vec![0.0; x.len()]; r.len()];
    for p in 0..x.len() {
        let mut xp = x.to_vec();
        let step = if x[p] + h > hi[p] { -h } else { h };
        xp[p] += step;
        let rp = f(&xp)?;
        for i in 0..r.len() {
            jac[i][p] = (rp[i] - r[i]) / step;
        }
    }
    Ok(jac)
}

/// Minimise 1/2 |f(x)|^2 on [lo, hi] from x0. An error of `f` at x0 or in a Jacobian is returned;
/// at a trial point it rejects the step.
pub fn levenberg_marquardt<E>(
    mut f: impl FnMut(&[f64]) -> Result<Vec<f64>, E>,
    x0: &[f64],
    lo: &[f64],
    hi: &[f64],
    o: &LmOptions,
) -> Result<LmResult, E> {
    let n = x0.len();
    let mut x: Vec<f64> = (0..n).map(|i| x0[i].clamp(lo[i], hi[i])).collect();
    let mut r = f(&x)?;
    let mut evals = 1;
    let mut c = cost(&r);
    let initial_cost = c;
    let mut lambda = 1e-3;
    let mut converged = false;
    let mut reason = String::from("iteration limit");
    let mut it = 0;
    let mut jac = jacobian(&mut f, &x, &r, hi, o.fd_step)?;
    evals += n;
    while it < o.max_iter {
        it += 1;
        let (a, g) = normal_equations(&jac, &r);
        // projected gradient: components pushing out of an active bound do not count
        let pg = (0..n)
            .map(|i| {
                if (x[i] <= lo[i] && g[i] > 0.0) || (x[i] >= hi[i] && g[i] < 0.0) {
                    0.0
                } else {
                    g[i].abs()
                }
            })
            .fold(0.0, f64::max);
        if pg <= o.gtol || c <= 1e-30 {
            converged = true;
            reason = "gradient".into();
            break;
        }
        let mut accepted = false;
        let mut small_step = false;
        for _ in 0..30 {
            let mut m = a.clone();
            for i in 0..n {
                m[i][i] += lambda * a[i][i].max(1e-12);
            }
            let neg: Vec<f64> = g.iter().map(|v| -v).collect();
            let Some(delta) = solve(&m, &neg) else {
                lambda *= 4.0;
                continue;
            };
            let xn: Vec<f64> = (0..n)
                .map(|i| (x[i] + delta[i]).clamp(lo[i], hi[i]))
                .collect();
            let step = (0..n).map(|i| (xn[i] - x[i]).abs()).fold(0.0, f64::max);
            if step == 0.0 {
                // every component pushes out of an active bound
                small_step = true;
                break;
            }
            evals += 1;
            match f(&xn) {
                Ok(rn) if cost(&rn) < c => {
                    let cn = cost(&rn);
                    let rel = (c - cn) / c.max(1e-300);
                    x = xn;
                    r = rn;
                    c = cn;
                    lambda = (lambda / 3.0).max(1e-12);
                    accepted = true;
                    if step <= o.xtol {
                        small_step = true;
                    } else if rel <= o.ftol {
                        converged = true;
                        reason = "cost decrease".into();
                    }
                    break;
                }
                _ => lambda *= 4.0,
            }
            if lambda > 1e16 {
                break;
            }
        }
        if small_step {
            converged = true;
            reason = "step size".into();
            if !accepted {
                break;
            }
        }
        if !accepted {
            // even a vanishing steepest-descent step (lambda > 1e16) does not decrease C: x is
            // stationary to within the noise of the evaluations
            converged = true;
            reason = "stationary (no step decreases the cost)".into();
            break;
        }
        jac = jacobian(&mut f, &x, &r, hi, o.fd_step)?;
        evals += n;
        if converged || small_step {
            break;
        }
    }
    Ok(LmResult {
        x,
        residuals: r,
        jacobian: jac,
        cost: c,
        initial_cost,
        iterations: it,
        evaluations: evals,
        converged,
        reason,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rosenbrock_as_least_squares() {
        // r = (10 (y - x^2), 1 - x): minimum 0 at (1, 1)
        let f = |x: &[f64]| -> Result<Vec<f64>, ()> {
            Ok(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]])
        };
        let o = LmOptions {
            max_iter: 200,
            ..LmOptions::default()
        };
        let r = levenberg_marquardt(f, &[-1.2, 1.0], &[-5.0, -5.0], &[5.0, 5.0], &o).unwrap();
        assert!(r.converged, "{}", r.reason);
        assert!(
            (r.x[0] - 1.0).abs() < 1e-5 && (r.x[1] - 1.0).abs() < 1e-5,
            "{:?}",
            r.x
        );
    }

    #[test]
    fn exponential_fit_recovers_parameters() {
        let ts: Vec<f64> = (0..20).map(|i| i as f64 * 0.2).collect();
        let data: Vec<f64> = ts.iter().map(|t| 2.5 * (-1.3 * t).exp()).collect();
        let f = |x: &[f64]| -> Result<Vec<f64>, ()> {
            Ok(ts
                .iter()
                .zip(&data)
                .map(|(t, d)| x[0] * (-x[1] * t).exp() - d)
                .collect())
        };
        let r = levenberg_marquardt(
            f,
            &[1.0, 0.5],
            &[0.0, 0.0],
            &[10.0, 10.0],
            &LmOptions::default(),
        )
        .unwrap();
        assert!(
            (r.x[0] - 2.5).abs() < 1e-6 && (r.x[1] - 1.3).abs() < 1e-6,
            "{:?}",
            r.x
        );
    }

    #[test]
    fn bound_is_respected_and_reported_by_the_gradient_test() {
        // minimum at x = 3, bound at 2: the solution is the bound
        let f = |x: &[f64]| -> Result<Vec<f64>, ()> { Ok(vec![x[0] - 3.0]) };
        let r = levenberg_marquardt(f, &[0.0], &[0.0], &[2.0], &LmOptions::default()).unwrap();
        assert_eq!(r.x[0], 2.0);
        assert!(r.converged);
    }

    #[test]
    fn solve_and_inverse() {
        let a = vec![vec![4.0, 1.0], vec![1.0, 3.0]];
        let x = solve(&a, &[1.0, 2.0]).unwrap();
        assert!((4.0 * x[0] + x[1] - 1.0).abs() < 1e-14 && (x[0] + 3.0 * x[1] - 2.0).abs() < 1e-14);
        let inv = inverse(&a).unwrap();
        assert!((inv[0][0] - 3.0 / 11.0).abs() < 1e-14 && (inv[0][1] + 1.0 / 11.0).abs() < 1e-14);
        assert!(solve(&[vec![1.0, 2.0], vec![2.0, 4.0]], &[1.0, 2.0]).is_none());
    }
}
