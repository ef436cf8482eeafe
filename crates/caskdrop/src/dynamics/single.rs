//! Single impact (paper section 6, "unidirectional impact"): end drop, CG-over-corner, any angle
//! where one limiter alone touches, and the side drop where both limiters strike together.
//!
//! M D'' = M g - sum_i F_i(D, D'),  D(0) = 0,  D'(0) = V0 = sqrt(2 g h),
//!
//! with F_i = z_i(D') f_i(D) while loading and the elastic line of [`Contact`] below the maximum
//! crush. The event ends at separation (all forces zero on their unloading lines while moving up)
//! or at rest (the rebound stops on the elastic line), or at the time limit.

use std::cell::Cell;

use super::case::{DropCase, DynamicsError};
use super::contact::{event_direction, Contact, ContactEvent, Phase};
use super::ode::{integrate, max_over, Direction, End, OdeSystem, Options, MAX_EVENTS};
use super::response::{
    Bottoming, EndReason, EnergyBalance, HistoryRow, ImpactSummary, Limiter, Response, ResponseKind,
};
use super::LimiterModel;
use crate::units::G0;

/// Largest number of contact phase changes in one run.
pub(crate) const MAX_PHASES: usize = 20_000;

/// One limiter taking part in a single impact, at a fixed own angle.
pub struct Striker<'a> {
    /// the limiter
    pub model: &'a dyn LimiterModel,
    /// its own angle (rad, see [`LimiterModel`])
    pub theta: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Ev {
    Contact(usize, ContactEvent),
    Bottom(usize),
    Rest,
}

struct Sys<'a, 'b> {
    strikers: &'b [Striker<'a>],
    contacts: Vec<Contact>,
    mass: f64,
    g: f64,
    table: Vec<Ev>,
    avail: Vec<f64>,
    scale: [f64; 5],
    count: Cell<usize>,
}

impl Sys<'_, '_> {
    fn force(&self, i: usize, d: f64, v: f64) -> f64 {
        self.contacts[i].force(self.strikers[i].model, self.strikers[i].theta, d, v)
    }
    fn total_force(&self, d: f64, v: f64) -> f64 {
        (0..self.contacts.len()).map(|i| self.force(i, d, v)).sum()
    }
}

impl OdeSystem<5> for Sys<'_, '_> {
    fn rhs(&self, _t: f64, y: &[f64; 5]) -> [f64; 5] {
        self.count.set(self.count.get() + 1);
        let (d, v) = (y[0], y[1]);
        let f0 = self.force(0, d, v);
        let f1 = if self.contacts.len() > 1 {
            self.force(1, d, v)
        } else {
            0.0
        };
        // angular impulse about the CG of the contact forces (for the paper model's spin option)
        let s = &self.strikers[0];
        let arm = if f0 > 0.0 {
            s.model.contact_arm(s.theta, d.max(0.0))
        } else {
            0.0
        };
        [v, self.g - (f0 + f1) / self.mass, f0 * v, f1 * v, f0 * arm]
    }
    fn events(&self, _t: f64, y: &[f64; 5], g: &mut [f64]) {
        for (k, ev) in self.table.iter().enumerate() {
            g[k] = match *ev {
                Ev::Contact(i, kind) => self.contacts[i].event_value(kind, y[0], y[1]),
                Ev::Bottom(i) => y[0] - self.avail[i],
                Ev::Rest => y[1],
            };
        }
    }
    fn n_events(&self) -> usize {
        self.table.len()
    }
    fn direction(&self, i: usize) -> Direction {
        match self.table[i] {
            Ev::Contact(_, kind) => event_direction(kind),
            Ev::Bottom(_) => Direction::Rising,
            Ev::Rest => Direction::Rising,
        }
    }
    fn scales(&self) -> [f64; 5] {
        self.scale
    }
}

fn build_table(contacts: &[Contact], bottomed: &[bool]) -> Vec<Ev> {
    let mut t = Vec::new();
    for (i, c) in contacts.iter().enumerate() {
        for &k in c.active_events() {
            t.push(Ev::Contact(i, k));
        }
        if !bottomed[i] {
            t.push(Ev::Bottom(i));
        }
    }
    if contacts.iter().all(|c| c.phase == Phase::Elastic) && contacts.iter().any(|c| c.f_max > 0.0)
    {
        t.push(Ev::Rest);
    }
    t.truncate(MAX_EVENTS);
    t
}

pub(crate) fn check_model(lim: &dyn LimiterModel, theta: f64) -> Result<(f64, f64), DynamicsError> {
    let s = lim.support_depth(theta);
    if !s.is_finite() {
        return Err(DynamicsError::NonFiniteModel("support depth"));
    }
    let a = lim.available_crush(theta);
    if !a.is_finite() {
        return Err(DynamicsError::NonFiniteModel("available crush"));
    }
    let z0 = lim.dynamic_factor(theta, 0.0, 0.0);
    if !z0.is_finite() || z0 <= 0.0 {
        return Err(DynamicsError::Invalid {
            name: "dynamic factor z(0)",
            value: z0,
            must: "positive and finite",
        });
    }
    let k = lim.unloading_stiffness();
    if k.is_nan() || k <= 0.0 {
        return Err(DynamicsError::Invalid {
            name: "unloading stiffness",
            value: k,
            must: "positive (infinite allowed)",
        });
    }
    Ok((s, a))
}

/// Simulate a single impact: M D'' = M g - sum z_i(D') f_i(D) (paper section 6), with plastic
/// memory per limiter. `strikers` holds one limiter (end, CG-over-corner, oblique single impact)
/// or two (side drop, forces summed). `limiter` labels the summary. Time starts at first contact.
pub fn single_impact(
    mass: f64,
    strikers: &[Striker<'_>],
    limiter: Limiter,
    case: &DropCase,
) -> Result<Response, DynamicsError> {
    run(mass, strikers, limiter, case, false).map(|r| r.response)
}

/// The end state of a single-impact run (used by the paper's step 1).
pub(crate) struct SingleRun {
    pub response: Response,
    /// time at the end
    pub t: f64,
    /// crush at the end
    pub d: f64,
    /// angular impulse about the CG of the first striker's force, integral of F arm dt (N m s)
    pub angular_impulse: f64,
    /// plastic memory of each striker at the end
    pub contacts: Vec<Contact>,
    /// bottoming flags per striker
    pub bottomed: Vec<bool>,
}

/// Single impact; with `stop_at_turn` it stops at the first maximum of the crush (D' = 0), the
/// end of the paper's step 1.
pub(crate) fn run(
    mass: f64,
    strikers: &[Striker<'_>],
    limiter: Limiter,
    case: &DropCase,
    stop_at_turn: bool,
) -> Result<SingleRun, DynamicsError> {
    super::case::check("mass", mass, mass > 0.0, "positive")?;
    case.validate()?;
    if strikers.is_empty() || strikers.len() > 2 {
        return Err(DynamicsError::Invalid {
            name: "number of striking limiters",
            value: strikers.len() as f64,
            must: "1 or 2",
        });
    }
    let mut avail = Vec::new();
    for s in strikers {
        check_model(s.model, s.theta)?;
        avail.push(s.model.available_crush(s.theta));
    }
    let v0 = case.impact_speed();
    let g = case.g();
    let e0 = 0.5 * mass * v0 * v0;
    let ku: Vec<f64> = strikers
        .iter()
        .map(|s| s.model.unloading_stiffness())
        .collect();
    let mut contacts: Vec<Contact> = ku.iter().map(|&k| Contact::loading(k)).collect();
    let mut bottomed = vec![false; strikers.len()];
    let mut bottoming: Option<Bottoming> = None;
    let dscale = avail.iter().fold(0.0f64, |a, b| a.max(b.abs())).max(1e-3);
    let scale = [dscale, v0, e0, e0, mass * v0 * dscale];
    let mut opt = Options {
        rtol: case.rtol,
        h_max: case.t_max / 50.0,
        h_init: 0.0,
        max_steps: 200_000,
    };
    let mut t = 0.0;
    let mut y = [0.0, v0, 0.0, 0.0, 0.0];
    let mut history = Vec::new();
    let mut peak = (0.0, f64::NEG_INFINITY);
    let mut rhs = 0usize;
    let mut end_reason = EndReason::TimeLimit;
    let mut rebound = None;
    let mut max_crush = 0.0f64;
    let mut phases = 0usize;
    loop {
        phases += 1;
        if phases > MAX_PHASES {
            return Err(DynamicsError::TooManyPhases(MAX_PHASES));
        }
        let table = build_table(&contacts, &bottomed);
        let sys = Sys {
            strikers,
            contacts: contacts.clone(),
            mass,
            g,
            table,
            avail: avail.clone(),
            scale,
            count: Cell::new(0),
        };
        if history.is_empty() {
            history.push(row(&sys, t, &y));
        }
        let seg = integrate(&sys, t, y, case.t_max, &opt)?;
        rhs += sys.count.get();
        for s in &seg.steps {
            let ys = s.eval(s.t1());
            history.push(row(&sys, s.t1(), &ys));
            max_crush = max_crush.max(ys[0]);
        }
        if let Some((tp, _, a)) =
            max_over(&seg.steps, |_, yy| sys.total_force(yy[0], yy[1]) / mass - g)
        {
            if a > peak.1 {
                peak = (tp, a);
            }
        }
        t = seg.t;
        y = seg.y;
        opt.h_init = seg.h_next;
        max_crush = max_crush.max(y[0]);
        match seg.end {
            End::TimeLimit => break,
            End::Event(k) => match sys.table[k] {
                Ev::Contact(i, kind) => {
                    contacts[i].apply(kind, strikers[i].model, strikers[i].theta, y[0]);
                    if stop_at_turn && kind == ContactEvent::Turn {
                        end_reason = EndReason::StepEnd;
                        break;
                    }
                    let separated = kind == ContactEvent::Separate
                        || (kind == ContactEvent::Turn && contacts[i].rigid());
                    if separated
                        && contacts
                            .iter()
                            .all(|c| c.f_max <= 0.0 || y[0] <= c.d_sep() + 1e-12 * dscale)
                    {
                        end_reason = EndReason::Separation;
                        rebound = Some(-y[1]);
                        break;
                    }
                }
                Ev::Bottom(i) => {
                    bottomed[i] = true;
                    if bottoming.is_none() {
                        bottoming = Some(Bottoming {
                            time: t,
                            crush: y[0],
                        });
                    }
                    end_reason = EndReason::Bottomed;
                    break;
                }
                Ev::Rest => {
                    end_reason = EndReason::Rest;
                    break;
                }
            },
        }
    }
    // energy
    let forces: Vec<f64> = (0..contacts.len())
        .map(|i| contacts[i].force(strikers[i].model, strikers[i].theta, y[0], y[1]))
        .collect();
    let elastic: f64 = (0..contacts.len())
        .map(|i| contacts[i].elastic_energy(forces[i]))
        .sum();
    let energy = EnergyBalance {
        initial: e0,
        plastic: y[2] + y[3] - elastic,
        elastic,
        kinetic: 0.5 * mass * y[1] * y[1],
        potential_change: -mass * g * y[0],
        ..Default::default()
    }
    .close();
    let (ext, int) = strikers[0].model.crush_split(strikers[0].theta, max_crush);
    let peak_g = peak.1 / G0;
    let summary = ImpactSummary {
        limiter,
        t_contact: 0.0,
        theta_contact: strikers[0].theta,
        peak_g,
        peak_decel: peak.1,
        t_peak: peak.0,
        peak_g_top_end: peak_g,
        peak_g_bottom_end: peak_g,
        max_crush,
        max_crush_ext: ext,
        max_crush_int: int,
        duration: t,
        end: end_reason,
        contact_velocity: v0,
        angular_velocity: 0.0,
        rebound_velocity: rebound,
        bottoming,
    };
    Ok(SingleRun {
        response: Response {
            kind: ResponseKind::SingleImpact,
            history,
            impacts: vec![summary],
            energy,
            rhs_evaluations: rhs,
        },
        t,
        d: y[0],
        angular_impulse: y[4],
        contacts,
        bottomed,
    })
}

fn row(sys: &Sys<'_, '_>, t: f64, y: &[f64; 5]) -> HistoryRow {
    let f0 = sys.force(0, y[0], y[1]);
    let f1 = if sys.contacts.len() > 1 {
        sys.force(1, y[0], y[1])
    } else {
        0.0
    };
    let ay = (f0 + f1) / sys.mass - sys.g;
    let two = sys.contacts.len() > 1;
    HistoryRow {
        t,
        x: 0.0,
        y: -y[0],
        vx: 0.0,
        vy: -y[1],
        ax_g: 0.0,
        ay_g: ay / G0,
        phi: sys.strikers[0].theta,
        omega: 0.0,
        alpha: 0.0,
        approach: [y[0], if two { y[0] } else { f64::NAN }],
        force: [f0, f1],
    }
}
