//! What went wrong in an envelope, grouped by cause: each group once, with its angle ranges
//! ("1-4, 51-64 deg") and how many drops and tolerance cases it covers; the full list is one
//! row per point (see [`crate::report::design::problems_table`]).

use super::cases::ToleranceCase;
use super::study::DesignPoint;
use serde::Serialize;

/// Why a point does not pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// peak deceleration over the limit (objective i)
    OverLimit,
    /// a limiter bottomed out: the overpack meets the target (objective iii)
    Bottoming,
    /// the run reached a time or step limit: did not finish, neither pass nor fail
    DidNotFinish,
    /// the model could not run the drop
    DropFailed,
}

impl Cause {
    /// Short name, as in the tables.
    pub fn name(self) -> &'static str {
        match self {
            Cause::OverLimit => "peak g over the limit",
            Cause::Bottoming => "BOTTOMS OUT (overpack contact)",
            Cause::DidNotFinish => "did not finish",
            Cause::DropFailed => "drop failed",
        }
    }
}

/// The causes of one point (a point over the limit may bottom out too).
pub fn causes(p: &DesignPoint, limit_g: f64) -> Vec<Cause> {
    let mut v = Vec::new();
    if p.error.is_some() {
        if p.kind == "error" {
            // no result at all
            return vec![Cause::DropFailed];
        }
        v.push(Cause::DidNotFinish);
    }
    if p.peak_g > limit_g {
        v.push(Cause::OverLimit);
    }
    if p.bottoming {
        v.push(Cause::Bottoming);
    }
    v
}

/// One cause, once: the points it covers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProblemGroup {
    /// the cause
    pub cause: Cause,
    /// what the model said (for a failed drop: the message of the first point, numbers and
    /// all; the group holds every point whose message differs from it only in its numbers)
    pub detail: String,
    /// indices into the envelope's points
    pub points: Vec<usize>,
    /// the drop angles (deg), sorted, without repeats
    pub angles: Vec<f64>,
    /// indices into the study's cases, sorted
    pub cases: Vec<usize>,
    /// the angles written as ranges, e.g. "1-4, 51-64"
    pub angle_ranges: String,
    /// worst peak g (over the limit) or smallest crush margin (bottoming), when it applies
    pub worst: Option<(f64, usize)>,
}

impl ProblemGroup {
    /// One line: cause, drops, cases, angles and the worst point.
    pub fn line(&self, total_points: usize, total_cases: usize) -> String {
        format!(
            "{}{}: {} of {} drops, {} of {} tolerance cases, theta {} deg",
            self.cause.name(),
            if self.detail.is_empty() {
                String::new()
            } else {
                format!(" ({})", self.detail)
            },
            self.points.len(),
            total_points,
            self.cases.len(),
            total_cases,
            self.angle_ranges
        )
    }
}

/// The message with every number replaced by '#' (messages that differ only in numbers are one
/// cause).
fn shape(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len());
    let mut in_num = false;
    for c in msg.chars() {
        if c.is_ascii_digit() || (in_num && c == '.') {
            if !in_num {
                out.push('#');
            }
            in_num = true;
        } else {
            in_num = false;
            out.push(c);
        }
    }
    out
}

/// A number without trailing zeros: 51 -> "51", 54.256 -> "54.256", 0.5618 -> "0.562".
pub fn short_number(x: f64) -> String {
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// Sorted angles as ranges: angles no more than `step` (+1e-6) apart form a run, written
/// "a-b" (a single angle as itself), runs joined by ", ".
pub fn angle_ranges(angles: &[f64], step: f64) -> String {
    let mut v: Vec<f64> = angles.iter().copied().filter(|a| a.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut runs: Vec<(f64, f64)> = Vec::new();
    for a in v {
        match runs.last_mut() {
            Some(r) if a - r.1 <= step + 1e-6 => r.1 = a,
            _ => runs.push((a, a)),
        }
    }
    runs.iter()
        .map(|&(a, b)| {
            if a == b {
                short_number(a)
            } else {
                format!("{}-{}", short_number(a), short_number(b))
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The problems of an envelope's points, grouped by cause (and, for failed drops, by the shape
/// of the message), in the order over the limit, bottoming, did not finish, failed drops.
pub fn group_problems(
    points: &[DesignPoint],
    cases: &[ToleranceCase],
    limit_g: f64,
    step_deg: f64,
) -> Vec<ProblemGroup> {
    let _ = cases;
    // (cause, message shape) -> group
    let mut groups: Vec<(Cause, String, ProblemGroup)> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        for c in causes(p, limit_g) {
            let (key, detail) = match c {
                Cause::DropFailed | Cause::DidNotFinish => {
                    let m = p.error.clone().unwrap_or_default();
                    (shape(&m), m)
                }
                _ => (String::new(), String::new()),
            };
            let g = match groups.iter_mut().find(|(k, s, _)| *k == c && *s == key) {
                Some(g) => &mut g.2,
                None => {
                    groups.push((
                        c,
                        key,
                        ProblemGroup {
                            cause: c,
                            detail,
                            points: Vec::new(),
                            angles: Vec::new(),
                            cases: Vec::new(),
                            angle_ranges: String::new(),
                            worst: None,
                        },
                    ));
                    match groups.last_mut() {
                        Some(g) => &mut g.2,
                        None => continue,
                    }
                }
            };
            g.points.push(i);
            g.angles.push(p.theta_deg);
            g.cases.push(p.case);
            let score = match c {
                Cause::OverLimit => Some(p.peak_g),
                Cause::Bottoming => Some(-p.min_margin),
                _ => None,
            };
            if let Some(s) = score.filter(|s| s.is_finite()) {
                let better = match g.worst {
                    None => true,
                    Some((w, wi)) => {
                        s > match c {
                            Cause::OverLimit => w,
                            _ => -points[wi].min_margin,
                        }
                    }
                };
                if better {
                    g.worst = Some((
                        if c == Cause::OverLimit {
                            p.peak_g
                        } else {
                            p.min_margin
                        },
                        i,
                    ));
                }
            }
        }
    }
    let mut out: Vec<ProblemGroup> = groups.into_iter().map(|g| g.2).collect();
    for g in &mut out {
        g.angles.sort_by(f64::total_cmp);
        g.angles.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        g.cases.sort_unstable();
        g.cases.dedup();
        g.angle_ranges = angle_ranges(&g.angles, step_deg);
    }
    out.sort_by_key(|g| g.cause);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges() {
        let a = [
            51.0, 52.0, 53.0, 54.256, 54.0, 55.0, 1.0, 2.0, 3.0, 4.0, 70.0,
        ];
        assert_eq!(angle_ranges(&a, 1.0), "1-4, 51-55, 70");
        assert_eq!(angle_ranges(&[0.5618], 1.0), "0.562");
        assert_eq!(angle_ranges(&[], 1.0), "");
    }

    #[test]
    fn shapes() {
        assert_eq!(
            shape("does not apply at theta = 1.00 deg: 0.283 m into it"),
            shape("does not apply at theta = 3.00 deg: 0.1 m into it")
        );
        assert_ne!(shape("a 1"), shape("b 1"));
    }
}
