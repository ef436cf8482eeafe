//! The result of a drop simulation: time history, per-impact summaries and energy balance.

use serde::{Deserialize, Serialize};

/// Which limiter an impact summary is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Limiter {
    /// the top (+x) limiter
    Top,
    /// the bottom (-x) limiter
    Bottom,
    /// both together (side drop: one summary, forces summed)
    Both,
}

/// How an impact (or the run) ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// the force fell to zero on the unloading line while moving away (rebound)
    Separation,
    /// the rebound stopped on the elastic line (crush rate back to zero): the package is at rest
    /// up to an undamped elastic oscillation
    Rest,
    /// the paper model's step ended (max primary crush, step 1 of section 6)
    StepEnd,
    /// the time limit was reached
    TimeLimit,
    /// the crush reached the available crush: the overpack meets the target through the limiter
    /// and the static curve ends; the run stops there (what follows is a rigid impact the model
    /// does not describe)
    Bottomed,
}

/// Crush reaching the available crush (the overpack meets the target through the limiter).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bottoming {
    /// time (s) from first contact of the whole event
    pub time: f64,
    /// total crush (m) at which it happens, = available crush at the current angle
    pub crush: f64,
}

/// Summary of one impact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactSummary {
    /// which limiter
    pub limiter: Limiter,
    /// time of its first contact (s, from the first contact of the event)
    pub t_contact: f64,
    /// own angle of the limiter at its first contact (rad)
    pub theta_contact: f64,
    /// peak rigid-body deceleration at the CG in this impact's window (g): the vertical
    /// acceleration of the CG, positive up. Windows: the primary's runs from first contact to the
    /// secondary's first contact (or the end), the secondary's from then to the end; in the
    /// paper model they are step 1 and step 3.
    pub peak_g: f64,
    /// the same in m/s^2
    pub peak_decel: f64,
    /// time of the CG peak (s)
    pub t_peak: f64,
    /// peak deceleration at the top end (g), vertical component of a_cg + alpha x r - omega^2 r
    pub peak_g_top_end: f64,
    /// peak deceleration at the bottom end (g)
    pub peak_g_bottom_end: f64,
    /// maximum total crush (m)
    pub max_crush: f64,
    /// external interface crush at the maximum (m)
    pub max_crush_ext: f64,
    /// internal interface crush at the maximum (m)
    pub max_crush_int: f64,
    /// impact duration (s): first contact to separation, rest or the end of the run (paper
    /// model primary: the length of step 1, first contact to maximum crush)
    pub duration: f64,
    /// how the impact ended
    pub end: EndReason,
    /// crush rate of the limiter's lowest point at first contact (m/s, positive approaching):
    /// the vertical velocity of the end at contact
    pub contact_velocity: f64,
    /// angular velocity d(phi)/dt at first contact (rad/s; phi positive with the top end lower)
    pub angular_velocity: f64,
    /// upward velocity of the limiter's lowest point at separation (m/s), if it separated
    pub rebound_velocity: Option<f64>,
    /// bottoming, if the crush reached the available crush
    pub bottoming: Option<Bottoming>,
}

/// Energy bookkeeping (J): initial = plastic + elastic + kinetic + potential_change + friction
/// + arm_mismatch + transition_loss + residual.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct EnergyBalance {
    /// kinetic energy at first contact, 1/2 M V0^2
    pub initial: f64,
    /// absorbed by crushing: work of the contact forces minus the recoverable elastic energy
    pub plastic: f64,
    /// stored on the unloading lines at the end, sum F^2 / (2 k_u)
    pub elastic: f64,
    /// translational + rotational kinetic energy at the end
    pub kinetic: f64,
    /// M g (Y_end - Y_0): change of potential energy (negative when the CG went down)
    pub potential_change: f64,
    /// dissipated by friction at the target
    pub friction: f64,
    /// work removed from the body by the contact forces minus the work absorbed by the limiters
    /// (non-zero when the contact arm is not the horizontal offset of the lowest point)
    pub arm_mismatch: f64,
    /// energy discarded by the paper model between its steps (elastic energy at the end of
    /// step 1, which step 2 restarts without)
    pub transition_loss: f64,
    /// what is left: the integration error
    pub residual: f64,
    /// |residual| / initial
    pub relative_residual: f64,
}

impl EnergyBalance {
    /// Fill `residual` and `relative_residual` from the other terms.
    pub fn close(mut self) -> Self {
        self.residual = self.initial
            - (self.plastic
                + self.elastic
                + self.kinetic
                + self.potential_change
                + self.friction
                + self.arm_mismatch
                + self.transition_loss);
        self.relative_residual = if self.initial > 0.0 {
            self.residual.abs() / self.initial
        } else {
            self.residual.abs()
        };
        self
    }
}

/// One row of the time history (SI; accelerations in g). Time from the first contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HistoryRow {
    /// time (s)
    pub t: f64,
    /// horizontal CG displacement from first contact (m)
    pub x: f64,
    /// vertical CG displacement from first contact (m, positive up)
    pub y: f64,
    /// horizontal CG velocity (m/s)
    pub vx: f64,
    /// vertical CG velocity (m/s, positive up)
    pub vy: f64,
    /// horizontal CG acceleration (g)
    pub ax_g: f64,
    /// vertical CG acceleration (g, positive up = deceleration of the fall)
    pub ay_g: f64,
    /// axis angle (rad, positive with the top end lower; for a single impact, the striking
    /// limiter's own angle)
    pub phi: f64,
    /// angular velocity (rad/s)
    pub omega: f64,
    /// angular acceleration (rad/s^2)
    pub alpha: f64,
    /// approach (crush when positive) of the top and bottom limiters (m)
    pub approach: [f64; 2],
    /// contact force of the top and bottom limiters (N)
    pub force: [f64; 2],
}

/// Which simulation produced a [`Response`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ResponseKind {
    /// single impact, one degree of freedom (end, CG-over-corner, side drop)
    SingleImpact,
    /// the paper's three-step slapdown
    PaperSlapdown,
    /// the planar rigid-body model
    Planar,
}

/// Result of a drop simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Response {
    /// which model
    pub kind: ResponseKind,
    /// time history (accepted integrator steps and every event)
    pub history: Vec<HistoryRow>,
    /// impacts in order: primary, then secondary if any
    pub impacts: Vec<ImpactSummary>,
    /// energy bookkeeping at the end of the run
    pub energy: EnergyBalance,
    /// number of right-hand-side evaluations (cost)
    pub rhs_evaluations: usize,
}

impl Response {
    /// Write the time history as CSV with a header that carries the units.
    pub fn to_csv<W: std::io::Write>(&self, w: W) -> Result<(), csv::Error> {
        let mut wr = csv::Writer::from_writer(w);
        wr.write_record([
            "t [s]",
            "x [m]",
            "y [m]",
            "vx [m/s]",
            "vy [m/s]",
            "ax [g]",
            "ay [g]",
            "phi [rad]",
            "omega [rad/s]",
            "alpha [rad/s^2]",
            "approach_top [m]",
            "approach_bottom [m]",
            "force_top [N]",
            "force_bottom [N]",
        ])?;
        for r in &self.history {
            let vals = [
                r.t,
                r.x,
                r.y,
                r.vx,
                r.vy,
                r.ax_g,
                r.ay_g,
                r.phi,
                r.omega,
                r.alpha,
                r.approach[0],
                r.approach[1],
                r.force[0],
                r.force[1],
            ];
            wr.write_record(vals.iter().map(|v| format!("{v:.9e}")))?;
        }
        wr.flush()?;
        Ok(())
    }

    /// The primary impact (first in [`Response::impacts`]).
    pub fn primary(&self) -> Option<&ImpactSummary> {
        self.impacts.first()
    }

    /// The secondary impact, if any.
    pub fn secondary(&self) -> Option<&ImpactSummary> {
        self.impacts.get(1)
    }
}
