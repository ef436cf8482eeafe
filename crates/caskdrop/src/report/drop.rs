//! Table for `caskdrop drop`: per impact, peak deceleration (contact force over weight, at the
//! CG and at each end), crush against the available crush at the limiter's own angle, duration,
//! margin to the g limit, pass or fail; the outcome of the run and the energy balance, every
//! term on its own.

use super::fd::inferred_note;
use super::table::{f, Table};
use crate::dynamics::{EndReason, ImpactKind, Outcome, Response, Warning};
use crate::package::Package;
use crate::units::UnitSystem;

/// Summary of one drop.
pub fn drop_table(p: &Package, theta_deg: f64, r: &Response, u: UnitSystem, what: &str) -> Table {
    let lu = u.length_unit();
    let mut tab = Table::new(
        format!(
            "caskdrop drop: {} at theta = {theta_deg} deg, scale {}, {what}",
            p.name, p.scale
        ),
        &[
            "impact",
            "limiter",
            "t contact [ms]",
            "peak g CG",
            "peak g top end",
            "peak g bottom end",
            &format!("crush [{lu}]"),
            &format!("ext [{lu}]"),
            &format!("int [{lu}]"),
            &format!("available [{lu}]"),
            &format!("crush margin [{lu}]"),
            "duration [ms]",
            "ends by",
            "g margin",
            "verdict",
        ],
    );
    let limit = p.acceptance.peak_g;
    let finished = r.outcome.finished();
    for imp in &r.impacts {
        let verdict = if let Some(b) = imp.bottoming {
            format!(
                "FAIL: BOTTOMS OUT at crush {:.3} {lu} (available {:.3} {lu})",
                u.length(b.crush),
                u.length(imp.available_at_max)
            )
        } else if imp.peak_g > limit {
            "FAIL: peak g over the limit".to_string()
        } else if !finished {
            "did not finish".to_string()
        } else {
            "pass".to_string()
        };
        let kind = match (imp.kind, r.impacts.len()) {
            (ImpactKind::Primary, 1) => "single",
            (ImpactKind::Primary, _) => "primary",
            (ImpactKind::Secondary, _) => "secondary",
            (ImpactKind::Later, _) => "later",
        };
        let ends = match imp.end {
            EndReason::Separation => "separation",
            EndReason::PulseEnd => "pulse end (rests)",
            EndReason::Rest => "rebound stops",
            EndReason::StepEnd => "paper step end",
            EndReason::DidNotFinish => "did not finish",
            EndReason::Bottomed => "bottoming",
        };
        let margin = limit - imp.peak_g;
        tab.row(vec![
            kind.into(),
            format!("{:?}", imp.limiter).to_lowercase(),
            f(imp.t_contact * 1e3, 2),
            f(imp.peak_g, 2),
            f(imp.peak_g_top_end, 2),
            f(imp.peak_g_bottom_end, 2),
            f(u.length(imp.max_crush), 3),
            f(u.length(imp.max_crush_ext), 3),
            f(u.length(imp.max_crush_int), 3),
            f(u.length(imp.available_at_max), 3),
            f(u.length(imp.crush_margin), 3),
            f(imp.duration * 1e3, 2),
            ends.into(),
            format!("{:+.2} g ({:+.1} %)", margin, margin / limit * 100.0),
            verdict,
        ]);
    }
    tab.note(match &r.outcome {
        Outcome::Rest => "run: the package comes to rest on the target".to_string(),
        Outcome::Away => {
            "run: the package moves away from the target, no further contact possible".to_string()
        }
        Outcome::ImpactOver => "run: the impact the model describes is over".to_string(),
        Outcome::Bottomed => {
            "run: stopped where a limiter BOTTOMS OUT (the overpack meets the target through it)"
                .to_string()
        }
        Outcome::DidNotFinish { reason } => format!("run: DID NOT FINISH ({reason}): no verdict"),
    });
    for imp in r.impacts.iter().skip(1) {
        tab.note(format!(
            "{:?} {:?} impact at first contact: approach velocity {:.3} {}, angular velocity {:.4} rad/s",
            imp.kind,
            imp.limiter,
            u.velocity(imp.contact_velocity),
            u.velocity_unit(),
            imp.angular_velocity
        ));
    }
    for imp in &r.impacts {
        if let (Some(v), Some(e)) = (imp.rebound_velocity, imp.restitution) {
            tab.note(format!(
                "{:?} {:?}: rebound velocity {:.3} {} (restitution {:.3})",
                imp.kind,
                imp.limiter,
                u.velocity(v),
                u.velocity_unit(),
                e
            ));
        }
    }
    for w in &r.warnings {
        tab.note(match w {
            Warning::UnloadingStiffened { limiter, deck, used } => format!(
                "warning: {limiter:?} limiter: the unloading stiffness {:.4e} {} is softer than the curve's tangent at the turn; {:.4e} {} used (lock-up)",
                u.stiffness(*deck),
                u.stiffness_unit(),
                u.stiffness(*used),
                u.stiffness_unit()
            ),
            Warning::HighRestitution {
                limiter,
                restitution,
            } => format!(
                "warning: {limiter:?} limiter rebounds with restitution {restitution:.3} (above {}): honeycomb gives back little; check the unloading stiffness",
                crate::dynamics::RESTITUTION_WARNING
            ),
        });
    }
    let e = &r.energy;
    let ue = |j: f64| f(u.energy(j), 1);
    tab.note(format!(
        "energy [{}]: initial {} = plastic {} + elastic {} + damping {} + kinetic {} + potential change {} + friction {}{}; residual {} ({:.2e} of the initial)",
        u.energy_unit(),
        ue(e.initial),
        ue(e.plastic),
        ue(e.elastic),
        ue(e.damping),
        ue(e.kinetic),
        ue(e.potential_change),
        ue(e.friction),
        if e.transition != 0.0 {
            format!(" + paper step transitions {}", ue(e.transition))
        } else {
            String::new()
        },
        ue(e.residual),
        e.relative_residual
    ));
    tab.note(format!("decelerations: contact force over the weight, z F / (M g) at the CG, plus the rigid-body rotation terms at each end (what an accelerometer reads); acceptance: peak <= {limit:.1} g at the CG, no overpack contact (crush < available crush at the limiter's instantaneous angle)"));
    if let Some(n) = inferred_note(p) {
        tab.note(n);
    }
    tab
}
