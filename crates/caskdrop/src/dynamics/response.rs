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

/// How an impact ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// the limiter left the target (its force fell to zero on the unloading line)
    Separation,
    /// the pulse is over while the limiter stays on the target: after the maximum crush its
    /// force fell below the package's weight (what follows is resting contact, not impact)
    PulseEnd,
    /// the rebound stopped on the elastic line (single-impact and paper models: the impact they
    /// describe is over)
    Rest,
    /// the paper model's step ended (max primary crush, step 1 of section 6)
    StepEnd,
    /// the run stopped before the impact ended (see [`Outcome::DidNotFinish`])
    DidNotFinish,
    /// the crush reached the available crush at the limiter's current angle: the overpack meets
    /// the target through the limiter and the static curve ends; the run stops there (what
    /// follows is a rigid impact the model does not describe)
    Bottomed,
}

/// How the whole run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// the package came to rest on the target (planar model: no limiter crushing, kinetic
    /// energy below 1e-4 of the drop energy and the package in equilibrium, at two checks
    /// 50 ms apart)
    Rest,
    /// no contact left and none possible (no gravity: the package moves away)
    Away,
    /// the impact the model describes is over (single-impact and paper models: separation or
    /// the rebound stopping on the elastic line)
    ImpactOver,
    /// a limiter bottomed out (see [`Bottoming`]); the run stops there
    Bottomed,
    /// the run reached a time or step limit before any of the above: **did not finish**, never
    /// a pass or a fail of the acceptance criteria
    DidNotFinish {
        /// which limit
        reason: String,
    },
}

impl Outcome {
    /// True unless the run did not finish.
    pub fn finished(&self) -> bool {
        !matches!(self, Outcome::DidNotFinish { .. })
    }
}

/// Crush reaching the available crush (the overpack meets the target through the limiter).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bottoming {
    /// time (s) from first contact of the whole event
    pub time: f64,
    /// total crush (m) at which it happens, = available crush at the current angle
    pub crush: f64,
}

/// The order of an impact in the event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpactKind {
    /// the first impact (the lower limiter; both limiters in a side drop)
    Primary,
    /// the other limiter's first impact (slapdown)
    Secondary,
    /// a third or later impact: a limiter striking again after a rebound or a reload
    Later,
}

/// Summary of one impact: one limiter's contact pulse, from its contact (or the reload that
/// starts it) to its separation or the end of its pulse.
///
/// Decelerations are **accelerometer readings**: the vertical contact force over the weight,
/// z F / (M g), at the CG, and at each end that plus the rigid-body rotation terms (the
/// vertical component of alpha x r - omega^2 r), in g. The kinematic acceleration (one g less
/// at the CG) is in the history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactSummary {
    /// which limiter
    pub limiter: Limiter,
    /// primary, secondary or later
    pub kind: ImpactKind,
    /// time of its first contact (s, from the first contact of the event)
    pub t_contact: f64,
    /// own angle of the limiter at its first contact (rad)
    pub theta_contact: f64,
    /// peak deceleration at the CG during this impact's pulse (g): the peak of the total vertical
    /// contact force over the weight, sum z F / (M g)
    pub peak_g: f64,
    /// the same in m/s^2 (peak_g x g0)
    pub peak_decel: f64,
    /// time of the CG peak (s)
    pub t_peak: f64,
    /// peak deceleration at the top end (g): (vertical acceleration there + g) / g
    pub peak_g_top_end: f64,
    /// peak deceleration at the bottom end (g)
    pub peak_g_bottom_end: f64,
    /// maximum total crush (m) of this limiter during the impact, measured from its virgin
    /// envelope's lowest point at the current angle
    pub max_crush: f64,
    /// own angle at the maximum crush (rad)
    pub theta_at_max: f64,
    /// available crush at the own angle of the maximum crush (m)
    pub available_at_max: f64,
    /// smallest margin (available crush at the instantaneous angle minus the crush, m) during
    /// the impact
    pub crush_margin: f64,
    /// external interface crush at the maximum (m)
    pub max_crush_ext: f64,
    /// internal interface crush at the maximum (m)
    pub max_crush_int: f64,
    /// impulse duration (s): contact to separation, or to the end of its pulse while the
    /// package rests (paper model primary: the length of step 1, first contact to maximum
    /// crush)
    pub duration: f64,
    /// how the impact ended
    pub end: EndReason,
    /// approach rate of the limiter at first contact (m/s, positive approaching)
    pub contact_velocity: f64,
    /// angular velocity d(phi)/dt at first contact (rad/s; phi positive with the top end lower)
    pub angular_velocity: f64,
    /// upward velocity of the limiter at separation (m/s), if it separated
    pub rebound_velocity: Option<f64>,
    /// rebound over contact velocity, if it separated
    pub restitution: Option<f64>,
    /// bottoming, if the crush reached the available crush
    pub bottoming: Option<Bottoming>,
}

impl ImpactSummary {
    /// A summary with the identification filled and every measure at its neutral start.
    pub fn start(limiter: Limiter, kind: ImpactKind, t: f64, theta: f64) -> Self {
        ImpactSummary {
            limiter,
            kind,
            t_contact: t,
            theta_contact: theta,
            peak_g: 0.0,
            peak_decel: 0.0,
            t_peak: t,
            peak_g_top_end: f64::NEG_INFINITY,
            peak_g_bottom_end: f64::NEG_INFINITY,
            max_crush: 0.0,
            theta_at_max: theta,
            available_at_max: f64::NAN,
            crush_margin: f64::INFINITY,
            max_crush_ext: 0.0,
            max_crush_int: 0.0,
            duration: 0.0,
            end: EndReason::DidNotFinish,
            contact_velocity: 0.0,
            angular_velocity: 0.0,
            rebound_velocity: None,
            restitution: None,
            bottoming: None,
        }
    }
}

/// Energy bookkeeping (J). Every term is computed on its own:
///
/// initial = plastic + elastic + damping + kinetic + potential_change + friction + transition
///           + residual,
///
/// and `residual` is what the integration leaves over: a run whose |residual| exceeds
/// [`ENERGY_TOLERANCE`] of the drop energy is an error ([`DynamicsError::EnergyBalance`](super::DynamicsError::EnergyBalance)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct EnergyBalance {
    /// kinetic energy at first contact, 1/2 M V0^2
    pub initial: f64,
    /// dissipated by crushing: the work of the contact forces on their own approach rates
    /// while crushing, less the recoverable energy left on the unloading line at each turn
    pub plastic: f64,
    /// recoverable energy stored in the limiters at the end (unloading lines)
    pub elastic: f64,
    /// dissipated on the unloading lines (their damping)
    pub damping: f64,
    /// translational + rotational kinetic energy at the end
    pub kinetic: f64,
    /// M g (Y_end - Y_0): change of potential energy (negative when the CG went down)
    pub potential_change: f64,
    /// dissipated by friction at the target, the integral of -T v_slip (>= 0)
    pub friction: f64,
    /// energy the paper model's step changes discard (step 1 -> 2: the primary's springback
    /// energy and, with the carried spin, the pivot's catch); zero for the other models
    pub transition: f64,
    /// initial minus all the terms above: the integration error
    pub residual: f64,
    /// |residual| / initial
    pub relative_residual: f64,
}

/// Largest |residual| / initial accepted (0.1 % of the drop energy).
pub const ENERGY_TOLERANCE: f64 = 1e-3;

impl EnergyBalance {
    /// Fill `residual` and `relative_residual` from the other terms.
    pub fn close(mut self) -> Self {
        self.residual = self.initial
            - (self.plastic
                + self.elastic
                + self.damping
                + self.kinetic
                + self.potential_change
                + self.friction
                + self.transition);
        self.relative_residual = if self.initial > 0.0 {
            self.residual.abs() / self.initial
        } else {
            self.residual.abs()
        };
        self
    }

    /// Ok when the balance closes within [`ENERGY_TOLERANCE`] and no dissipation is negative
    /// (beyond the same tolerance).
    pub fn check(&self) -> Result<(), super::DynamicsError> {
        let tol = ENERGY_TOLERANCE * self.initial.abs().max(1e-300);
        let bad = |name: &'static str, v: f64| super::DynamicsError::EnergyBalance {
            term: name,
            value: v,
            initial: self.initial,
        };
        if !self.residual.is_finite() || self.residual.abs() > tol {
            return Err(bad("residual", self.residual));
        }
        for (name, v) in [
            ("plastic", self.plastic),
            ("damping", self.damping),
            ("friction", self.friction),
        ] {
            if v < -tol {
                return Err(bad(name, v));
            }
        }
        Ok(())
    }
}

/// One located event of a run (the event log).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventRecord {
    /// time (s)
    pub t: f64,
    /// what happened ("contact", "turn", "reload", "separation", "pulse end", "bottoming",
    /// "stick", "slip", ...)
    pub kind: String,
    /// which limiter, if one
    pub limiter: Option<Limiter>,
}

/// Something the user should know about a run that did not stop it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Warning {
    /// the deck's unloading stiffness was softer than the curve's tangent at the turn (lock-up);
    /// the tangent was used, so the line returns no more than the curve stored
    UnloadingStiffened {
        /// which limiter
        limiter: Limiter,
        /// the deck's stiffness (N/m)
        deck: f64,
        /// the stiffness used (N/m)
        used: f64,
    },
    /// an impact rebounded with a restitution above [`RESTITUTION_WARNING`]: honeycomb gives
    /// back little, so check the unloading stiffness
    HighRestitution {
        /// which limiter
        limiter: Limiter,
        /// rebound over contact velocity
        restitution: f64,
    },
    /// the limiter bottomed out after it had lost a crushed face: a fresh crush began on
    /// material the model takes as virgin (rocking past the end face, for one), and the model,
    /// which keeps one crushed face per limiter, forgot the earlier one. That face may have
    /// carried the load, so this bottoming is the model's and is not confirmed (docs/method.md,
    /// "Memory of the crushed shape")
    BottomingAfterForgottenFace {
        /// which limiter
        limiter: Limiter,
        /// when the face was forgotten (s from first contact)
        forgotten_at: f64,
        /// the crush that face kept (m)
        forgotten_crush: f64,
    },
}

/// Restitution above which a rebound is flagged (honeycomb returns little energy).
pub const RESTITUTION_WARNING: f64 = 0.3;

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
    /// vertical CG acceleration (g, positive up = deceleration of the fall): kinematic
    pub ay_g: f64,
    /// deceleration read at the CG (g): the vertical contact force over the weight,
    /// sum z F / (M g) (= ay_g + 1 with gravity)
    pub reading_g: f64,
    /// axis angle (rad, positive with the top end lower; for a single impact, the striking
    /// limiter's own angle)
    pub phi: f64,
    /// angular velocity (rad/s)
    pub omega: f64,
    /// angular acceleration (rad/s^2)
    pub alpha: f64,
    /// approach (crush when positive) of the top and bottom limiters (m)
    pub approach: [f64; 2],
    /// crush that sets each limiter's force (m): the crush measured at its line of action
    /// (planar model; the approach for the other models), kept while it unloads
    pub crush: [f64; 2],
    /// contact force of the top and bottom limiters (N)
    pub force: [f64; 2],
}

/// The columns of a history row (SI units in the header), in the order of [`HistoryRow::values`].
pub const HISTORY_COLUMNS: [&str; 17] = [
    "t [s]",
    "x [m]",
    "y [m]",
    "vx [m/s]",
    "vy [m/s]",
    "ax [g]",
    "ay [g]",
    "reading_cg [g]",
    "phi [rad]",
    "omega [rad/s]",
    "alpha [rad/s^2]",
    "approach_top [m]",
    "approach_bottom [m]",
    "crush_top [m]",
    "crush_bottom [m]",
    "force_top [N]",
    "force_bottom [N]",
];

impl HistoryRow {
    /// The row's values in the order of [`HISTORY_COLUMNS`].
    pub fn values(&self) -> [f64; 17] {
        [
            self.t,
            self.x,
            self.y,
            self.vx,
            self.vy,
            self.ax_g,
            self.ay_g,
            self.reading_g,
            self.phi,
            self.omega,
            self.alpha,
            self.approach[0],
            self.approach[1],
            self.crush[0],
            self.crush[1],
            self.force[0],
            self.force[1],
        ]
    }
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
    /// impacts in order of their first contact: primary, secondary, later impacts
    pub impacts: Vec<ImpactSummary>,
    /// energy bookkeeping at the end of the run
    pub energy: EnergyBalance,
    /// number of right-hand-side evaluations (cost)
    pub rhs_evaluations: usize,
    /// how the run ended
    pub outcome: Outcome,
    /// every located event, in time order
    pub events: Vec<EventRecord>,
    /// what the user should know (stiffened unloading lines, high restitution)
    pub warnings: Vec<Warning>,
}

impl Response {
    /// Write the time history as CSV with a header that carries the units
    /// ([`HISTORY_COLUMNS`], every value `{:.9e}`).
    pub fn to_csv<W: std::io::Write>(&self, w: W) -> Result<(), csv::Error> {
        let mut wr = csv::Writer::from_writer(w);
        wr.write_record(HISTORY_COLUMNS)?;
        for r in &self.history {
            wr.write_record(r.values().iter().map(|v| format!("{v:.9e}")))?;
        }
        wr.flush()?;
        Ok(())
    }

    /// The primary impact (first in [`Response::impacts`]).
    pub fn primary(&self) -> Option<&ImpactSummary> {
        self.impacts.first()
    }

    /// The secondary impact (the other limiter's first), if any.
    pub fn secondary(&self) -> Option<&ImpactSummary> {
        self.impacts
            .iter()
            .find(|i| i.kind == ImpactKind::Secondary)
    }

    /// Impacts after the primary and the secondary.
    pub fn later(&self) -> impl Iterator<Item = &ImpactSummary> {
        self.impacts.iter().filter(|i| i.kind == ImpactKind::Later)
    }
}
