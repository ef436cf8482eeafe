//! Attachment demand (paper section 2, design objective ii: the limiter must not detach): the
//! inertial load of each limiter, its mass times the specific force (acceleration less gravity,
//! what an accelerometer reads and what loads the attachment) at its centroid, split into axial
//! and transverse components of the package frame, against the deck's attachment capacity.

use crate::dynamics::{HistoryRow, Response};
use crate::package::{Attachment, End, Package};
use crate::units::G0;
use serde::Serialize;

/// Specific force (m/s^2: acceleration less gravity, the accelerometer reading) at the point at
/// axial coordinate `x` (m from the CG, towards the top end) of the rigid package, in the
/// package frame: (axial, transverse). a_cg is the CG's reading (contact force over mass).
///
/// World frame X horizontal towards the top end, Y up; phi > 0 with the top end lower, so the
/// axis is e_a = (cos phi, -sin phi), the transverse direction e_t = (sin phi, cos phi) and the
/// rotation rate about Z is -phi'. Rigid body: a = a_cg + alpha x r - omega^2 r with r = x e_a,
/// which gives
///
/// ```text
///   a_axial      = a_cg . e_a - x phi'^2
///   a_transverse = a_cg . e_t - x phi''
/// ```
pub fn point_acceleration(row: &HistoryRow, x: f64) -> (f64, f64) {
    let (s, c) = row.phi.sin_cos();
    let (ax, ay) = (row.ax_g * G0, row.reading_g * G0);
    let axial = ax * c - ay * s - x * row.omega * row.omega;
    let transverse = ax * s + ay * c - x * row.alpha;
    (axial, transverse)
}

/// Axial coordinate (m, from the CG towards the top end) of a limiter's centroid:
/// x = sign(end) s_centroid - x_cg.
pub fn centroid_x(p: &Package, end: End) -> f64 {
    end.sign() * p.limiter(end).centroid_s - p.cg
}

/// Inertial demand on one limiter's attachment over a drop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttachmentDemand {
    /// which limiter
    pub end: End,
    /// limiter mass (kg)
    pub mass: f64,
    /// peak |m a_axial| (N)
    pub axial: f64,
    /// time of the axial peak (s)
    pub t_axial: f64,
    /// peak |m a_transverse| (N)
    pub transverse: f64,
    /// time of the transverse peak (s)
    pub t_transverse: f64,
    /// the deck's capacity, if declared
    pub capacity: Option<Attachment>,
    /// axial capacity - demand (N)
    pub axial_margin: Option<f64>,
    /// transverse capacity - demand (N)
    pub transverse_margin: Option<f64>,
}

impl AttachmentDemand {
    /// Demand within capacity in both directions (true when no capacity is declared is not
    /// claimed: None).
    pub fn pass(&self) -> Option<bool> {
        match (self.axial_margin, self.transverse_margin) {
            (Some(a), Some(t)) => Some(a >= 0.0 && t >= 0.0),
            _ => None,
        }
    }
}

/// Demand on both limiters' attachments over the whole time history of a drop:
/// F_axial = max_t m |a_axial(t)|, F_transverse = max_t m |a_transverse(t)|
/// (`point_acceleration` at the centroid), margins = capacity - demand.
pub fn attachment_demand(p: &Package, r: &Response) -> Vec<AttachmentDemand> {
    [End::Top, End::Bottom]
        .into_iter()
        .map(|end| {
            let lim = p.limiter(end);
            let x = centroid_x(p, end);
            let (mut fa, mut ta, mut ft, mut tt) = (0.0f64, 0.0, 0.0f64, 0.0);
            for row in &r.history {
                let (aa, at) = point_acceleration(row, x);
                if (lim.mass * aa).abs() > fa {
                    fa = (lim.mass * aa).abs();
                    ta = row.t;
                }
                if (lim.mass * at).abs() > ft {
                    ft = (lim.mass * at).abs();
                    tt = row.t;
                }
            }
            AttachmentDemand {
                end,
                mass: lim.mass,
                axial: fa,
                t_axial: ta,
                transverse: ft,
                t_transverse: tt,
                capacity: lim.attachment,
                axial_margin: lim.attachment.map(|a| a.axial - fa),
                transverse_margin: lim.attachment.map(|a| a.transverse - ft),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(phi: f64, omega: f64, alpha: f64, ax_g: f64, ay_g: f64) -> HistoryRow {
        HistoryRow {
            t: 0.0,
            x: 0.0,
            y: 0.0,
            vx: 0.0,
            vy: 0.0,
            ax_g,
            ay_g,
            reading_g: ay_g,
            phi,
            omega,
            alpha,
            approach: [0.0; 2],
            crush: [0.0; 2],
            force: [0.0; 2],
        }
    }

    #[test]
    fn end_drop_is_all_axial_and_side_drop_all_transverse() {
        // end drop on the top limiter (phi = 90 deg), 50 g up: axial -50 g (towards the bottom
        // end), no transverse component
        let (a, t) =
            point_acceleration(&row(std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 50.0), 2.0);
        assert!((a + 50.0 * G0).abs() < 1e-9 && t.abs() < 1e-9);
        // side drop, 40 g up: all transverse
        let (a, t) = point_acceleration(&row(0.0, 0.0, 0.0, 0.0, 40.0), 2.0);
        assert!(a.abs() < 1e-12 && (t - 40.0 * G0).abs() < 1e-9);
    }

    #[test]
    fn rotation_adds_centripetal_and_tangential_terms() {
        // horizontal, omega = 2 rad/s, alpha = 3 rad/s^2, point 1.5 m towards the top:
        // axial -x omega^2 = -6, transverse -x alpha = -4.5 (the top end accelerates downward)
        let (a, t) = point_acceleration(&row(0.0, 2.0, 3.0, 0.0, 0.0), 1.5);
        assert!((a + 6.0).abs() < 1e-12 && (t + 4.5).abs() < 1e-12);
    }
}
