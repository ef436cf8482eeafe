//! The design verdict, criterion by criterion (paper section 2): (i) peak deceleration at the
//! CG within the limit, (ii) attachment demand within the declared capacity at the governing
//! cases, (iii) no overpack contact; and whether every drop ran to its end. The design passes
//! when no criterion fails and every drop finished; a criterion the deck gives no data for
//! (no attachment capacity) is "not checked" and said so.

use super::attachment::AttachmentDemand;
use super::problems::{short_number, Cause};
use super::study::{Envelope, Study};
use crate::units::{Shown, UnitSystem};
use serde::Serialize;

/// The result of one criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// met at every point checked
    Pass,
    /// not met somewhere
    Fail,
    /// the deck gives nothing to check against
    NotChecked,
    /// some drops did not finish or could not be run: no verdict on them
    Incomplete,
}

/// One criterion of the verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// e.g. "(i) peak deceleration"
    pub name: String,
    /// what is required, with the limit
    pub requirement: String,
    /// the result
    pub status: Status,
    /// what governs it, where
    pub detail: String,
}

/// The verdict of a design study, criterion by criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignVerdict {
    /// no criterion fails and every drop finished
    pub pass: bool,
    /// the criteria
    pub checks: Vec<Check>,
}

/// The verdict of an envelope and its attachment demand (from
/// [`super::governing_attachment`]); the details' numbers in unit system `u`.
pub fn design_verdict(
    s: &Study,
    e: &Envelope,
    attachment: &[(usize, Vec<AttachmentDemand>)],
    u: UnitSystem,
) -> DesignVerdict {
    let n = e.points.len();
    let group = |c: Cause| e.verdict.problems.iter().filter(move |g| g.cause == c);
    let where_ = |i: usize| {
        let p = &e.points[i];
        format!(
            "theta = {} deg, {}",
            short_number(p.theta_deg),
            s.cases[p.case].label
        )
    };
    let mut checks = Vec::new();

    // (i) peak deceleration
    let over: Vec<_> = group(Cause::OverLimit).collect();
    let worst = super::study::governing_point(&e.points, super::study::Criterion::PeakG);
    checks.push(Check {
        name: "(i) peak deceleration".into(),
        requirement: format!("peak g at the CG <= {:.1} g at every drop", e.limit_g),
        status: if over.is_empty() {
            Status::Pass
        } else {
            Status::Fail
        },
        detail: match (over.first(), worst) {
            (Some(g), Some((i, v))) => format!(
                "over the limit at {} of {n} drops (theta {} deg, {} of {} cases); worst {v:.2} g at {}",
                g.points.len(),
                g.angle_ranges,
                g.cases.len(),
                s.cases.len(),
                where_(i)
            ),
            (None, Some((i, v))) => format!("highest {v:.2} g at {}", where_(i)),
            _ => "no drop computed".into(),
        },
    });

    // (ii) attachment
    let rows: Vec<(&usize, &AttachmentDemand)> = attachment
        .iter()
        .flat_map(|(i, ds)| ds.iter().map(move |d| (i, d)))
        .collect();
    let checked: Vec<_> = rows.iter().filter(|(_, d)| d.pass().is_some()).collect();
    let failed: Vec<_> = checked
        .iter()
        .filter(|(_, d)| d.pass() == Some(false))
        .collect();
    checks.push(Check {
        name: "(ii) attachment".into(),
        requirement: "limiter inertial load <= the attachment's declared capacity (axial and transverse) at the governing cases".into(),
        status: if checked.is_empty() {
            Status::NotChecked
        } else if failed.is_empty() {
            Status::Pass
        } else {
            Status::Fail
        },
        detail: if checked.is_empty() {
            "no attachment capacity declared in the deck".into()
        } else {
            let worst = checked.iter().min_by(|a, b| {
                let m = |d: &AttachmentDemand| {
                    d.axial_margin
                        .unwrap_or(f64::INFINITY)
                        .min(d.transverse_margin.unwrap_or(f64::INFINITY))
                };
                m(a.1).total_cmp(&m(b.1))
            });
            let mut d = format!(
                "{} of {} limiter rows over capacity",
                failed.len(),
                checked.len()
            );
            if let Some((i, w)) = worst {
                let (dir, demand, cap) = match (w.axial_margin, w.transverse_margin, w.capacity) {
                    (Some(a), Some(t), Some(c)) if a <= t => ("axial", w.axial, c.axial),
                    (_, _, Some(c)) => ("transverse", w.transverse, c.transverse),
                    _ => ("", 0.0, 0.0),
                };
                if !dir.is_empty() {
                    d.push_str(&format!(
                        "; worst: {} limiter {dir}, demand {:.0}% of capacity at {}",
                        w.end.name(),
                        demand / cap * 100.0,
                        where_(**i)
                    ));
                }
            }
            d
        },
    });

    // (iii) overpack contact
    let bottoms: Vec<_> = group(Cause::Bottoming).collect();
    let least = super::study::governing_point(&e.points, super::study::Criterion::CrushMargin);
    checks.push(Check {
        name: "(iii) no overpack contact".into(),
        requirement: "crush < available crush at every impact (the limiter never bottoms out)"
            .into(),
        status: if bottoms.is_empty() {
            Status::Pass
        } else {
            Status::Fail
        },
        detail: match (bottoms.first(), least) {
            (Some(g), _) => {
                let unconfirmed = e.points.iter().filter(|p| p.bottoming_unconfirmed).count();
                format!(
                    "BOTTOMS OUT at {} of {n} drops (theta {} deg, {} of {} cases){}",
                    g.points.len(),
                    g.angle_ranges,
                    g.cases.len(),
                    s.cases.len(),
                    if unconfirmed > 0 {
                        format!("; {unconfirmed} of them after the limiter forgot a crushed face (the model keeps one per limiter): the model's, not confirmed, still counted")
                    } else {
                        String::new()
                    }
                )
            }
            (None, Some((i, v))) => {
                format!(
                    "least crush margin {} at {}",
                    u.show(Shown::Length, -v),
                    where_(i)
                )
            }
            _ => "no drop computed".into(),
        },
    });

    // every drop ran
    let dnf: usize = group(Cause::DidNotFinish).map(|g| g.points.len()).sum();
    let failed_runs: Vec<_> = group(Cause::DropFailed).collect();
    let nf: usize = failed_runs.iter().map(|g| g.points.len()).sum();
    checks.push(Check {
        name: "every drop computed".into(),
        requirement: "every drop of the envelope runs to its end".into(),
        status: if dnf + nf == 0 {
            Status::Pass
        } else {
            Status::Incomplete
        },
        detail: if dnf + nf == 0 {
            format!("{n} of {n} drops")
        } else {
            let mut parts = Vec::new();
            if dnf > 0 {
                parts.push(format!("{dnf} did not finish"));
            }
            for g in &failed_runs {
                parts.push(format!(
                    "{} failed at theta {} deg ({} cases): {}",
                    g.points.len(),
                    g.angle_ranges,
                    g.cases.len(),
                    first_clause(&g.detail)
                ));
            }
            parts.join("; ")
        },
    });
    DesignVerdict {
        pass: checks
            .iter()
            .all(|c| matches!(c.status, Status::Pass | Status::NotChecked)),
        checks,
    }
}

/// The message up to its first ';' (the cause, without the advice).
fn first_clause(m: &str) -> &str {
    m.split(';').next().unwrap_or(m).trim()
}
