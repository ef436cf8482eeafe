//! Table for `caskdrop drop`: per impact, peak deceleration, crush at each interface against the
//! available crush, duration, margin to the g limit, pass or fail; the energy balance.

use super::fd::inferred_note;
use super::table::{f, Table};
use crate::dynamics::{Limiter, LimiterModel, Response};
use crate::package::Package;
use crate::pipeline::PackageTables;
use crate::units::UnitSystem;

/// Summary of one drop.
pub fn drop_table(
    p: &Package,
    theta_deg: f64,
    r: &Response,
    t: &PackageTables,
    u: UnitSystem,
    what: &str,
) -> Table {
    let lu = u.length_unit();
    let mut tab = Table::new(
        format!(
            "caskdrop drop: {} at theta = {theta_deg} deg, scale {}, {what}",
            p.name, p.scale
        ),
        &[
            "impact",
            "limiter",
            "peak g (CG)",
            "peak g top end",
            "peak g bottom end",
            &format!("crush [{lu}]"),
            &format!("ext [{lu}]"),
            &format!("int [{lu}]"),
            &format!("available [{lu}]"),
            "duration [ms]",
            "g margin",
            "verdict",
        ],
    );
    let limit = p.acceptance.peak_g;
    for (i, imp) in r.impacts.iter().enumerate() {
        let own = match imp.limiter {
            Limiter::Bottom => -imp.theta_contact,
            _ => imp.theta_contact,
        };
        let model: &dyn LimiterModel = match imp.limiter {
            Limiter::Bottom => t.bottom(),
            _ => &t.top,
        };
        let avail = model.available_crush(own);
        let bottomed = imp.bottoming.is_some();
        let verdict = if bottomed {
            format!(
                "FAIL: BOTTOMS OUT at crush {:.3} {lu}",
                u.length(imp.bottoming.map_or(0.0, |b| b.crush))
            )
        } else if imp.peak_g > limit {
            "FAIL: peak g over the limit".to_string()
        } else {
            "pass".to_string()
        };
        tab.row(vec![
            match (r.impacts.len(), i) {
                (1, _) => "single".into(),
                (_, 0) => "primary".into(),
                _ => "secondary".into(),
            },
            format!("{:?}", imp.limiter).to_lowercase(),
            f(imp.peak_g, 2),
            f(imp.peak_g_top_end, 2),
            f(imp.peak_g_bottom_end, 2),
            f(u.length(imp.max_crush), 3),
            f(u.length(imp.max_crush_ext), 3),
            f(u.length(imp.max_crush_int), 3),
            f(u.length(avail), 3),
            f(imp.duration * 1e3, 2),
            format!(
                "{:+.2} g ({:+.1} %)",
                limit - imp.peak_g,
                (limit - imp.peak_g) / limit * 100.0
            ),
            verdict,
        ]);
    }
    for imp in r.impacts.iter().skip(1) {
        tab.note(format!(
            "secondary end at first contact: vertical velocity {:.3} {}, angular velocity {:.4} rad/s",
            u.velocity(imp.contact_velocity),
            u.velocity_unit(),
            imp.angular_velocity
        ));
    }
    for imp in &r.impacts {
        if let Some(v) = imp.rebound_velocity {
            tab.note(format!(
                "{:?}: rebound velocity {:.3} {}",
                imp.limiter,
                u.velocity(v),
                u.velocity_unit()
            ));
        }
    }
    let e = &r.energy;
    let ue = |j: f64| f(u.energy(j), 1);
    tab.note(format!(
        "energy [{}]: initial {} = plastic {} + elastic {} + kinetic {} + potential change {} + friction {} + other {}; residual {} ({:.2e} relative)",
        u.energy_unit(),
        ue(e.initial),
        ue(e.plastic),
        ue(e.elastic),
        ue(e.kinetic),
        ue(e.potential_change),
        ue(e.friction),
        ue(e.arm_mismatch + e.transition_loss),
        ue(e.residual),
        e.relative_residual
    ));
    tab.note(format!("acceptance: peak rigid-body deceleration <= {limit:.1} g at the CG; no overpack contact (crush < available)"));
    if let Some(n) = inferred_note(p) {
        tab.note(n);
    }
    tab
}
