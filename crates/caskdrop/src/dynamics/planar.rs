//! General planar rigid-body drop model (3 degrees of freedom, in the manner of Sandia's SLAP),
//! at every angle, from the first contact until the package is at rest on the target (or, with
//! no gravity, moves away for good).
//!
//! World frame: X horizontal, Y vertical up (CG height above the target), phi the axis angle
//! (positive with the top end lower, i.e. clockwise). A body point at world offset r from the CG
//! moves with v = (X' + phi' r_y, Y' - phi' r_x), so a force (F_x, F_y) at r has the
//! generalised moment F_x r_y - F_y r_x. Limiter i (0 = top, own angle theta_0 = phi; 1 =
//! bottom, theta_1 = -phi) pushes up with F_i at the world horizontal offset h_i = sigma_i a_i
//! (sigma = +1, -1; a_i its line of action in its own frame, [`super::face`]); friction T acts
//! horizontally at the target plane (r_y = -Y):
//!
//! M X'' = T,   M Y'' = F_0 + F_1 - M g,   I phi'' = -(h_0 F_0 + h_1 F_1) - Y T.
//!
//! Every point at the target plane slips with v_s = X' - phi' Y. Friction: none; Coulomb
//! (T = -sign(v_s) mu N while slipping, the no-slip force while it fits in mu N, stick/slip
//! changes as events); stick (no slip while any limiter carries load: the no-slip force, a
//! constraint doing no work, and an impulse that stops the slip when a limiter lands sliding).
//!
//! Energy: the crushing work of each limiter, the damping of the unloading lines and the
//! friction work are integrated with the motion as their own states; with the kinetic,
//! potential and stored elastic energies they must return the drop energy (else an error).

use super::case::{DropCase, DynamicsError, Friction, Model, RigidPackage};
use super::face::{Face, FaceEval, View};
use super::ode::{maxima_over, Direction, OdeSystem, Segment, Step, MAX_EVENTS};
use super::phases::{drive, Control, Limits, Phased};
use super::response::{
    Bottoming, EndReason, EnergyBalance, EventRecord, HistoryRow, ImpactKind, ImpactSummary,
    Limiter, Outcome, Response, ResponseKind, Warning, RESTITUTION_WARNING,
};
use super::single::{check_model, MAX_PHASES};
use super::LimiterModel;
use crate::units::G0;

/// Rate (1/s) at which a drift of the no-slip velocity is removed: weak against the contact
/// frequencies (hundreds of rad/s), so it only corrects integration drift.
const BAUMGARTE: f64 = 20.0;

/// Slip velocity (m/s) above which a stuck Coulomb contact is treated as slipping (a slip the
/// no-slip control did not hold, e.g. after a force-free interval): far above its drift.
const STUCK_SLIP: f64 = 1e-3;

/// Interval (s) of the rest checks.
const CHECK_DT: f64 = 0.01;
/// A settled package is at rest when it has not moved after this long (s).
const REST_WINDOW: f64 = 0.05;

/// Clockwise rotation R(phi) of a body offset (x, y) into a world offset.
fn rot(phi: f64, p: (f64, f64)) -> (f64, f64) {
    let (s, c) = phi.sin_cos();
    (p.0 * c + p.1 * s, -p.0 * s + p.1 * c)
}

/// +1 for the top limiter (own angle phi), -1 for the bottom (own angle -phi).
fn sigma(i: usize) -> f64 {
    if i == 0 {
        1.0
    } else {
        -1.0
    }
}

/// Loading state of one limiter.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    /// crushing on the static curve times the dynamic multiplier
    Crushing,
    /// on the elastic face left by the last crush (or untouched: no face)
    Elastic,
}

/// Contact state of one limiter.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lc {
    mode: Mode,
    face: Option<Face>,
    /// damping coefficient of the face's unloading (N s/m)
    c: f64,
    /// rotational damping coefficient of the face (N m s/rad), scaled by the fraction of the
    /// face pressing
    c_rot: f64,
    bottomed: bool,
}

/// Friction state.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Fric {
    /// no friction force (frictionless, or no limiter loaded)
    Free,
    /// no slip at the target line; T from d(v_s)/dt = -beta v_s
    Stuck,
    /// slipping with slip direction sign s: T = -s mu N
    Slip(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Ev {
    /// crushing: the approach rate at the line of action falls through zero
    Turn(usize),
    /// crushing: the envelope leaves the target before the crush turns (a rotation lifts it)
    Lift(usize),
    /// elastic: the face presses harder than the static curve
    Reload(usize),
    /// elastic: virgin material (not removed by the face's plane) reaches the target
    Virgin(usize),
    /// elastic: the face leaves / reaches the target
    FaceOff(usize),
    FaceOn(usize),
    /// the crush reaches the available crush at the current angle
    Bottom(usize),
    /// an open impact's force falls below the weight after its maximum crush
    PulseEnd(usize),
    /// stuck -> slip: mu N - |T_req| falls through zero
    Unstick,
    /// slipping: the slip velocity crosses zero
    SlipZero(Direction),
}

/// Everything the right-hand side needs, for one phase.
struct Sys<'a> {
    pkg: RigidPackage,
    views: [View<'a>; 2],
    lc: [Lc; 2],
    g: f64,
    friction: Friction,
    fric: Fric,
    table: Vec<Ev>,
    scale: [f64; 12],
}

/// One limiter at one state.
#[derive(Debug, Clone, Copy, Default)]
struct LimEval {
    /// own angle
    th: f64,
    /// virgin approach D = S - Y
    d: f64,
    /// total vertical force (N)
    f: f64,
    /// world horizontal offset of its line of action
    h: f64,
    /// approach rate at the line of action (m/s)
    va: f64,
    /// crushing: static force and z; elastic: the undamped face force
    f_static: f64,
    face: FaceEval,
    /// damping moment in the limiter's own frame (N m)
    m_damp: f64,
}

/// Kinematics and forces at one state.
#[derive(Debug, Clone, Copy)]
struct Eval {
    l: [LimEval; 2],
    /// each limiter touches the target (crushing, or its face penetrating)
    touch: [bool; 2],
    /// friction force
    t: f64,
    /// no-slip friction the constraint needs
    t_req: f64,
    normal: f64,
    slip_v: f64,
    acc: [f64; 3],
    /// damping power of both limiters (W, >= 0)
    damp_power: f64,
}

impl Sys<'_> {
    fn lim_eval(&self, i: usize, y: &[f64; 12]) -> LimEval {
        let (yc, phi, vy, om) = (y[1], y[2], y[4], y[5]);
        let v = &self.views[i];
        let th = sigma(i) * phi;
        let thd = sigma(i) * om;
        let d = v.support(th) - yc;
        let lc = &self.lc[i];
        match lc.mode {
            Mode::Crushing => {
                // the crush c measured where the force acts (integrated from the approach rate
                // there) sets the force: F = z f(theta, c) at the footprint centroid
                let c = y[10 + i];
                let cr = v.crushing(th, c);
                let va = cr.arm * thd - vy;
                let z = v.z(th, c.max(0.0), va);
                let f = if d > 0.0 { z * cr.f } else { 0.0 };
                LimEval {
                    th,
                    d,
                    f,
                    h: sigma(i) * cr.arm,
                    va,
                    f_static: cr.f,
                    face: FaceEval::default(),
                    m_damp: 0.0,
                }
            }
            Mode::Elastic => match lc.face {
                None => LimEval {
                    th,
                    d,
                    h: sigma(i) * v.slope(th),
                    va: v.slope(th) * thd - vy,
                    ..Default::default()
                },
                Some(face) => {
                    let fe = face.eval(th, yc);
                    let va = fe.arm * thd - vy;
                    let damped = (fe.force - lc.c * (-va).max(0.0)).max(0.0);
                    let m_damp = if fe.force > 0.0 {
                        -lc.c_rot * fe.fraction * thd
                    } else {
                        0.0
                    };
                    LimEval {
                        th,
                        d,
                        f: damped,
                        h: sigma(i) * fe.arm,
                        va,
                        f_static: fe.force,
                        face: fe,
                        m_damp,
                    }
                }
            },
        }
    }

    fn eval(&self, y: &[f64; 12]) -> Eval {
        let (yc, vx, vy, om) = (y[1], y[3], y[4], y[5]);
        let m = self.pkg.mass;
        let inertia = self.pkg.inertia_cg;
        let l = [self.lim_eval(0, y), self.lim_eval(1, y)];
        let normal = l[0].f + l[1].f;
        // own-frame moments map to phi with the own-angle sign: theta_i = sigma_i phi
        let q = -(l[0].h * l[0].f + l[1].h * l[1].f) + l[0].m_damp - l[1].m_damp;
        let slip_v = vx - om * yc;
        // no-slip force: d(v_s)/dt = X'' - Y phi'' - phi' Y' = -beta v_s with
        // X'' = T/M, phi'' = (q - Y T)/I
        let t_req =
            (-BAUMGARTE * slip_v + om * vy + yc * q / inertia) / (1.0 / m + yc * yc / inertia);
        // touching the target (geometrically: crushing, or the face penetrating), which holds a
        // stick constraint also while an unloading face's damped force is clipped to zero
        let touch = [0, 1].map(|i| match self.lc[i].mode {
            Mode::Crushing => l[i].d >= 0.0,
            Mode::Elastic => l[i].face.e_max > 0.0,
        });
        let touching = touch[0] || touch[1];
        let t = match (self.friction, self.fric) {
            (Friction::None, _) => 0.0,
            // slipping: Coulomb friction opposing the actual slip, whatever the state says
            // (dissipative by construction; the state catches up at the next event)
            (Friction::Coulomb(mu), _) if slip_v.abs() > STUCK_SLIP => {
                -slip_v.signum() * mu * normal
            }
            (Friction::Coulomb(mu), Fric::Slip(s)) => -s * mu * normal,
            (Friction::Coulomb(mu), _) => t_req.clamp(-mu * normal, mu * normal),
            (Friction::Stick, Fric::Stuck) if touching => t_req,
            (Friction::Stick, _) => 0.0,
        };
        let mut damp_power = 0.0;
        for (i, le) in l.iter().enumerate() {
            if le.face.force > 0.0 {
                damp_power += (le.face.force - le.f) * (-le.va) - le.m_damp * sigma(i) * om;
            }
        }
        Eval {
            l,
            touch,
            t,
            t_req,
            normal,
            slip_v,
            acc: [t / m, normal / m - self.g, (q - yc * t) / inertia],
            damp_power,
        }
    }

    /// Vertical readings (g) at the CG, the top end and the bottom end: the vertical
    /// acceleration there plus g, over g0 (the CG's is the contact force over the weight).
    fn readings(&self, y: &[f64; 12]) -> [f64; 3] {
        let e = self.eval(y);
        let (phi, om) = (y[2], y[5]);
        let mut out = [e.acc[1] + self.g, 0.0, 0.0];
        for (k, x) in [self.pkg.top_end_x, self.pkg.bottom_end_x]
            .iter()
            .enumerate()
        {
            let r = rot(phi, (*x, 0.0));
            out[k + 1] = e.acc[1] - e.acc[2] * r.0 - om * om * r.1 + self.g;
        }
        out.map(|a| a / G0)
    }
}

impl OdeSystem<12> for Sys<'_> {
    fn rhs(&self, _t: f64, y: &[f64; 12]) -> [f64; 12] {
        let e = self.eval(y);
        let crush = |i: usize| {
            if self.lc[i].mode == Mode::Crushing {
                e.l[i].f * e.l[i].va
            } else {
                0.0
            }
        };
        let rate = |i: usize| {
            if self.lc[i].mode == Mode::Crushing && e.l[i].d >= 0.0 {
                e.l[i].va
            } else {
                0.0
            }
        };
        [
            y[3],
            y[4],
            y[5],
            e.acc[0],
            e.acc[1],
            e.acc[2],
            crush(0),
            crush(1),
            e.damp_power,
            -e.t * e.slip_v,
            rate(0),
            rate(1),
        ]
    }
    fn events(&self, _t: f64, y: &[f64; 12], g: &mut [f64]) {
        let e = self.eval(y);
        for (k, ev) in self.table.iter().enumerate() {
            g[k] = match *ev {
                Ev::Turn(i) => e.l[i].va,
                Ev::Reload(i) => {
                    let le = &e.l[i];
                    if le.d > 0.0 {
                        let v = &self.views[i];
                        let c = y[10 + i];
                        le.f - v.z(le.th, c, le.va) * v.force(le.th, c)
                    } else {
                        -1.0
                    }
                }
                Ev::Lift(i) => e.l[i].d,
                Ev::Virgin(i) => {
                    let le = &e.l[i];
                    match self.lc[i].face {
                        None => le.d,
                        Some(face) => {
                            // the lowest point is intact material unless the face's cut
                            // removed it: beyond the face's plane *and* within its chord
                            // (beyond a rounding tolerance: a face that is the lowest point
                            // itself, a point limiter, is never "intact virgin material")
                            let v = &self.views[i];
                            let below_plane =
                                face.rho - v.support_point_depth(le.th, face.theta_c) - 1e-9;
                            let off_chord =
                                (v.support_point_offset(le.th, face.theta_c) - face.u_c).abs()
                                    - face.b
                                    - 1e-9;
                            le.d.min(below_plane.max(off_chord))
                        }
                    }
                }
                Ev::FaceOff(i) | Ev::FaceOn(i) => e.l[i].face.e_max,
                Ev::Bottom(i) => {
                    let c = if self.lc[i].mode == Mode::Crushing {
                        y[10 + i]
                    } else {
                        f64::NEG_INFINITY
                    };
                    e.l[i].d.max(c) - self.views[i].available(e.l[i].th)
                }
                // the pulse is over when the force falls below the weight (with gravity off:
                // to zero, the separation)
                Ev::PulseEnd(i) => e.l[i].f - self.pkg.mass * self.g,
                Ev::Unstick => match self.friction {
                    Friction::Coulomb(mu) => mu * e.normal - e.t_req.abs(),
                    _ => 1.0,
                },
                Ev::SlipZero(_) => e.slip_v,
            };
        }
    }
    fn n_events(&self) -> usize {
        self.table.len()
    }
    fn direction(&self, i: usize) -> Direction {
        match self.table[i] {
            Ev::Turn(_) | Ev::FaceOff(_) | Ev::PulseEnd(_) | Ev::Unstick | Ev::Lift(_) => {
                Direction::Falling
            }
            Ev::Reload(_) | Ev::Virgin(_) | Ev::FaceOn(_) | Ev::Bottom(_) => Direction::Rising,
            Ev::SlipZero(d) => d,
        }
    }
    fn scales(&self) -> [f64; 12] {
        self.scale
    }
}

/// One impact being tracked.
#[derive(Debug, Clone)]
struct Open {
    limiter: usize,
    summary: ImpactSummary,
    /// the crush has turned at least once (the pulse-end test is armed)
    turned: bool,
    /// the impact was closed and resumed (a chattering contact): its end as first closed
    resumed: Option<(f64, EndReason, Option<f64>, Option<f64>)>,
    /// it crushed again (turned) since it resumed: then its pulse lasts to the new end
    crushed_again: bool,
}

/// Bookkeeping of the run outside the integrated state.
struct Run<'a> {
    pkg: RigidPackage,
    views: [View<'a>; 2],
    lc: [Lc; 2],
    fric: Fric,
    friction: Friction,
    g: f64,
    damping_ratio: f64,
    /// the deck's unloading stiffness of each limiter (N/m)
    k_deck: [f64; 2],
    scale: [f64; 12],
    /// impacts in order of start, and which are open
    impacts: Vec<Open>,
    open: [Option<usize>; 2],
    /// the limiter has had a first impact
    struck: [bool; 2],
    events: Vec<EventRecord>,
    warnings: Vec<Warning>,
    /// the last crushed face each limiter lost to a fresh crush on material the model takes as
    /// virgin: (time s, the crush it kept, m); the model keeps one face per limiter
    forgotten: [Option<(f64, f64)>; 2],
    /// plastic accounting: elastic energy carried into crushing phases, recoverable energy
    /// left at turns (J)
    carried_in: f64,
    left_at_turns: f64,
    /// friction work of the stick impulses (J)
    impulse_loss: f64,
    /// each limiter's crushing work (state 6 + i) at the start of its crushing phase, less
    /// the elastic energy it carried in (J)
    phase_start: [f64; 2],
    /// the time history (one row per accepted step)
    history: Vec<HistoryRow>,
    /// CG height at first contact (m)
    y0c: f64,
    /// drop energy (J)
    e0: f64,
    /// length scale of the run (m)
    lscale: f64,
    /// the farthest any limiter point can be below the CG (m): beyond it no contact is possible
    reach: f64,
    /// a check found the package settled at (t, phi, Y): rest if it still is 50 ms later
    rest_candidate: Option<(f64, f64, f64)>,
}

impl<'a> Phased<12> for Run<'a> {
    type Event = Ev;
    type System = Sys<'a>;

    fn phase(&self) -> Result<(Sys<'a>, Vec<Ev>), DynamicsError> {
        let sys = self.sys()?;
        let table = sys.table.clone();
        Ok((sys, table))
    }

    fn observe(&mut self, sys: &Sys<'a>, seg: &Segment<12>) {
        for s in &seg.steps {
            let ys = s.eval(s.t1());
            // one row per time (a zero-length step at an event would repeat one)
            let e = sys.eval(&ys);
            if self.history.last().is_none_or(|h| h.t < s.t1()) {
                self.history.push(row_of(sys, s.t1(), &ys, &e, self.y0c));
            }
            self.track(&e);
        }
        self.peaks(sys, &seg.steps);
        self.track(&sys.eval(&seg.y));
    }

    fn transition(
        &mut self,
        sys: &Sys<'a>,
        events: &[Ev],
        t: f64,
        y: &mut [f64; 12],
    ) -> Result<Control, DynamicsError> {
        self.rest_candidate = None;
        let e = sys.eval(y);
        for &ev in events {
            if let Some(o) = self.handle(ev, t, y, &e)? {
                return Ok(Control::Stop(o));
            }
        }
        Ok(Control::Continue)
    }

    fn check(&mut self, sys: &Sys<'a>, t: f64, y: &[f64; 12]) -> Control {
        let e = sys.eval(y);
        let (pkg, g, e0) = (self.pkg, self.g, self.e0);
        let m = pkg.mass;
        // no gravity: the package has nothing left to do once no limiter pushes and it no
        // longer moves (all the energy absorbed)
        let stored: f64 = e.l.iter().map(|l| l.face.energy).sum();
        let all_elastic = self.lc.iter().all(|l| l.mode == Mode::Elastic);
        if g == 0.0 && all_elastic && kinetic(&pkg, y) + stored < 1e-6 * e0 {
            for i in 0..2 {
                if self.open[i].is_some() {
                    self.close_impact(i, t, EndReason::Separation, None);
                }
            }
            return Control::Stop(Outcome::Rest);
        }
        // no contact left and none possible (no gravity, moving away beyond reach)
        let free = e.l.iter().all(|l| l.f <= 0.0);
        if free && g == 0.0 && y[4] > 0.0 && y[1] > self.reach {
            for i in 0..2 {
                if self.open[i].is_some() {
                    self.close_impact(i, t, EndReason::Separation, Some(-e.l[i].va));
                }
            }
            return Control::Stop(Outcome::Away);
        }
        let settled = all_elastic
            && kinetic(&pkg, y) < 1e-4 * e0
            && (e.normal - m * g).abs() < 0.02 * m * G0
            && e.acc[2].abs() * (pkg.top_end_x - pkg.bottom_end_x) < 0.02 * G0
            && g > 0.0;
        if !settled {
            self.rest_candidate = None;
            return Control::Continue;
        }
        match self.rest_candidate {
            None => self.rest_candidate = Some((t, y[2], y[1])),
            Some((tc, pc, yc)) => {
                if t - tc >= REST_WINDOW {
                    if (y[2] - pc).abs() < 1e-4 && (y[1] - yc).abs() < 1e-5 * self.lscale {
                        return Control::Stop(Outcome::Rest);
                    }
                    self.rest_candidate = Some((t, y[2], y[1]));
                }
            }
        }
        Control::Continue
    }
}

impl<'a> Run<'a> {
    fn sys(&self) -> Result<Sys<'a>, DynamicsError> {
        let table = self.table();
        if table.len() > MAX_EVENTS {
            return Err(DynamicsError::TooManyEvents(table.len(), MAX_EVENTS));
        }
        Ok(Sys {
            pkg: self.pkg,
            views: self.views,
            lc: self.lc,
            g: self.g,
            friction: self.friction,
            fric: self.fric,
            table,
            scale: self.scale,
        })
    }

    fn table(&self) -> Vec<Ev> {
        let mut t = Vec::new();
        for i in 0..2 {
            let lc = &self.lc[i];
            match lc.mode {
                Mode::Crushing => t.extend([Ev::Turn(i), Ev::Lift(i)]),
                Mode::Elastic => {
                    t.push(Ev::Virgin(i));
                    if lc.face.is_some() {
                        t.extend([Ev::Reload(i), Ev::FaceOff(i), Ev::FaceOn(i)]);
                    }
                }
            }
            if !lc.bottomed {
                t.push(Ev::Bottom(i));
            }
            if let Some(k) = self.open[i] {
                if self.impacts[k].turned {
                    t.push(Ev::PulseEnd(i));
                }
            }
        }
        if let Friction::Coulomb(_) = self.friction {
            match self.fric {
                Fric::Stuck => t.push(Ev::Unstick),
                Fric::Slip(s) => t.push(Ev::SlipZero(if s > 0.0 {
                    Direction::Falling
                } else {
                    Direction::Rising
                })),
                Fric::Free => {}
            }
        }
        t
    }

    fn label(i: usize) -> Limiter {
        if i == 0 {
            Limiter::Top
        } else {
            Limiter::Bottom
        }
    }

    fn log(&mut self, t: f64, kind: &str, i: Option<usize>) {
        self.events.push(EventRecord {
            t,
            kind: kind.to_string(),
            limiter: i.map(Self::label),
        });
    }

    /// Open an impact on limiter i at time t.
    fn open_impact(&mut self, i: usize, t: f64, y: &[f64; 12], e: &Eval) {
        // a contact within a tenth of its previous impact's duration after that impact ended is
        // that impact going on (a pressed contact chattering on a stiff face), not a new one
        if let Some(k) = (0..self.impacts.len())
            .rev()
            .find(|&k| self.impacts[k].limiter == i)
        {
            let s = &self.impacts[k].summary;
            let ended = s.t_contact + s.duration;
            if t - ended <= 0.1 * s.duration {
                let resumed = (s.duration, s.end, s.rebound_velocity, s.restitution);
                let o = &mut self.impacts[k];
                if o.resumed.is_none() {
                    o.resumed = Some(resumed);
                }
                o.crushed_again = false;
                self.open[i] = Some(k);
                return;
            }
        }
        let kind = if self.impacts.is_empty() || (t == 0.0 && !self.struck[i]) {
            ImpactKind::Primary
        } else if !self.struck[i] {
            ImpactKind::Secondary
        } else {
            ImpactKind::Later
        };
        self.struck[i] = true;
        let mut s = ImpactSummary::start(Self::label(i), kind, t, e.l[i].th);
        s.contact_velocity = e.l[i].va;
        s.angular_velocity = y[5];
        self.impacts.push(Open {
            limiter: i,
            summary: s,
            turned: false,
            resumed: None,
            crushed_again: false,
        });
        self.open[i] = Some(self.impacts.len() - 1);
    }

    /// Close limiter i's open impact at time t.
    fn close_impact(&mut self, i: usize, t: f64, end: EndReason, rebound: Option<f64>) {
        if let Some(k) = self.open[i].take() {
            let o = &mut self.impacts[k];
            if let (Some((d, e, r, c)), false) = (o.resumed, o.crushed_again) {
                // chatter after the pulse, no further crush: the pulse is as first closed
                if end != EndReason::Bottomed && end != EndReason::DidNotFinish {
                    o.summary.duration = d;
                    o.summary.end = e;
                    o.summary.rebound_velocity = r;
                    o.summary.restitution = c;
                    return;
                }
            }
            let s = &mut self.impacts[k].summary;
            s.duration = t - s.t_contact;
            s.end = end;
            s.rebound_velocity = rebound;
            if let Some(vr) = rebound {
                if s.contact_velocity > 0.0 {
                    let e = vr / s.contact_velocity;
                    s.restitution = Some(e);
                    if e > RESTITUTION_WARNING {
                        self.warnings.push(Warning::HighRestitution {
                            limiter: s.limiter,
                            restitution: e,
                        });
                    }
                }
            }
        }
    }

    /// Update the open impacts' crush measures at a state.
    fn track(&mut self, e: &Eval) {
        for i in 0..2 {
            if let Some(k) = self.open[i] {
                let le = &e.l[i];
                let avail = self.views[i].available(le.th);
                let s = &mut self.impacts[k].summary;
                if le.d > s.max_crush {
                    s.max_crush = le.d;
                    s.theta_at_max = le.th;
                    s.available_at_max = avail;
                }
                s.crush_margin = s.crush_margin.min(avail - le.d.max(0.0));
            }
        }
    }

    /// Peaks of the readings over a segment, for the impacts open during it.
    fn peaks(&mut self, sys: &Sys<'_>, steps: &[Step<12>]) {
        if self.open.iter().all(|o| o.is_none()) || steps.is_empty() {
            return;
        }
        // the lowest peak of the open impacts: a segment whose samples stay below it needs no
        // refinement
        let mut floor = [f64::INFINITY; 3];
        for k in self.open.iter().flatten() {
            let s = &self.impacts[*k].summary;
            floor[0] = floor[0].min(s.peak_g);
            floor[1] = floor[1].min(s.peak_g_top_end);
            floor[2] = floor[2].min(s.peak_g_bottom_end);
        }
        let found = maxima_over(steps, |yy| sys.readings(yy), floor);
        let best = found.map(|f| f.map_or((f64::NEG_INFINITY, 0.0), |(t, a)| (a, t)));
        for k in self.open.iter().flatten() {
            let s = &mut self.impacts[*k].summary;
            if best[0].0 > s.peak_g {
                s.peak_g = best[0].0;
                s.peak_decel = best[0].0 * G0;
                s.t_peak = best[0].1;
            }
            s.peak_g_top_end = s.peak_g_top_end.max(best[1].0);
            s.peak_g_bottom_end = s.peak_g_bottom_end.max(best[2].0);
        }
    }

    /// The stiffness of the unloading line after a turn at (theta, d): the deck's, or the
    /// curve's tangent times z(0) if that is stiffer (a warning then).
    fn unloading_k(&mut self, i: usize, th: f64, d: f64, f: f64, work: f64) -> f64 {
        let v = &self.views[i];
        let tangent = v.z(th, d, 0.0) * v.tangent(th, d);
        // and stiff enough that the line stores no more than the phase's crushing did:
        // F^2 / (2 k) <= W
        let by_work = if work > 0.0 {
            f * f / (2.0 * work)
        } else {
            0.0
        };
        let needed = tangent.max(by_work);
        let k = self.k_deck[i];
        if needed > k {
            if !self
                .warnings
                .iter()
                .any(|w| matches!(w, Warning::UnloadingStiffened { limiter, .. } if *limiter == Self::label(i)))
            {
                self.warnings.push(Warning::UnloadingStiffened {
                    limiter: Self::label(i),
                    deck: k,
                    used: needed,
                });
            }
            needed
        } else {
            k
        }
    }

    /// Start a crushing phase of limiter i (first contact, reload or virgin touch).
    fn start_crushing(&mut self, i: usize, y: &[f64; 12], e: &Eval) {
        self.carried_in += e.l[i].face.energy;
        self.phase_start[i] = y[6 + i] - e.l[i].face.energy;
        self.lc[i].mode = Mode::Crushing;
        self.lc[i].face = None;
    }

    /// The friction state when a limiter starts to carry load at a state with slip velocity
    /// `vs`; for stick, the impulse that stops the slip (returns the new state).
    fn landing_friction(&mut self, y: &mut [f64; 12], e: &Eval) {
        match self.friction {
            Friction::None => self.fric = Fric::Free,
            Friction::Stick => {
                if e.slip_v.abs() > 1e-12 {
                    // tangential impulse P at the target line: X' += P/M, phi' -= Y P / I,
                    // chosen so that v_s = X' - phi' Y becomes zero
                    let (m, inertia, yc) = (self.pkg.mass, self.pkg.inertia_cg, y[1]);
                    let ke0 = kinetic(&self.pkg, y);
                    let p = -e.slip_v / (1.0 / m + yc * yc / inertia);
                    y[3] += p / m;
                    y[5] -= yc * p / inertia;
                    self.impulse_loss += ke0 - kinetic(&self.pkg, y);
                }
                self.fric = Fric::Stuck;
            }
            Friction::Coulomb(mu) => {
                self.fric = decide_coulomb(e, mu);
            }
        }
    }

    /// Apply the phase change of event `ev` at time t (state y, evaluated as e); Some(outcome)
    /// when the run ends here.
    fn handle(
        &mut self,
        ev: Ev,
        t: f64,
        y: &mut [f64; 12],
        e: &Eval,
    ) -> Result<Option<Outcome>, DynamicsError> {
        // events of one batch share the state: one that an earlier event of the batch made
        // stale (a reload and a virgin touch of the same limiter) is skipped
        let crushing = |i: usize| self.lc[i].mode == Mode::Crushing;
        let stale = match ev {
            Ev::Turn(i) | Ev::Lift(i) => !crushing(i),
            Ev::Reload(i) | Ev::Virgin(i) | Ev::FaceOn(i) | Ev::FaceOff(i) => crushing(i),
            _ => false,
        };
        if stale {
            return Ok(None);
        }
        match ev {
            Ev::Turn(i) => {
                let le = e.l[i];
                let c = y[10 + i];
                let f = self.views[i].z(le.th, c, 0.0) * le.f_static;
                let work = y[6 + i] - self.phase_start[i];
                let k = self.unloading_k(i, le.th, c, f, work);
                let arm = le.h * sigma(i);
                let face = Face::at_turn(&self.views[i], le.th, le.d, f, arm, k);
                self.left_at_turns += f * f / (2.0 * k);
                self.lc[i].mode = Mode::Elastic;
                self.lc[i].face = Some(face);
                self.lc[i].c = 2.0 * self.damping_ratio * (k * self.pkg.mass).sqrt();
                // the face's rocking stiffness k b^2 / 3 against the package's inertia
                self.lc[i].c_rot = 2.0
                    * self.damping_ratio
                    * (k * face.b * face.b / 3.0 * self.pkg.inertia_cg).sqrt();
                if let Some(o) = self.open[i] {
                    self.impacts[o].turned = true;
                    self.impacts[o].crushed_again = true;
                }
                self.log(t, "turn", Some(i));
            }
            Ev::Lift(i) => {
                self.lc[i].mode = Mode::Elastic;
                self.lc[i].face = None;
                self.close_impact(i, t, EndReason::Separation, Some(-e.l[i].va));
                self.log(t, "lift-off", Some(i));
            }
            Ev::Reload(i) | Ev::Virgin(i) => {
                if matches!(ev, Ev::Virgin(_)) {
                    // virgin material: the crush starts anew where it touches, and the crushed
                    // face it had is forgotten (one face per limiter)
                    if self.lc[i].face.is_some() && y[10 + i] > 0.0 {
                        self.forgotten[i] = Some((t, y[10 + i]));
                    }
                    y[10 + i] = 0.0;
                }
                self.start_crushing(i, y, e);
                let name = if matches!(ev, Ev::Reload(_)) {
                    "reload"
                } else {
                    "contact"
                };
                if self.open[i].is_none() {
                    self.open_impact(i, t, y, e);
                }
                if self.fric == Fric::Free || !e.touching_other(i) {
                    self.landing_friction(y, e);
                }
                self.log(t, name, Some(i));
            }
            Ev::FaceOn(i) => {
                if self.open[i].is_none() {
                    self.open_impact(i, t, y, e);
                }
                if self.fric == Fric::Free || !e.touching_other(i) {
                    self.landing_friction(y, e);
                }
                self.log(t, "contact", Some(i));
            }
            Ev::FaceOff(i) => {
                self.close_impact(i, t, EndReason::Separation, Some(-e.l[i].va));
                if !e.touching_other(i) {
                    self.fric = Fric::Free;
                }
                self.log(t, "separation", Some(i));
            }
            Ev::PulseEnd(i) => {
                self.close_impact(i, t, EndReason::PulseEnd, None);
                self.log(t, "pulse end", Some(i));
            }
            Ev::Bottom(i) => {
                self.lc[i].bottomed = true;
                // a limiter resting on its face since its last impact ended bottoms out in an
                // impact of its own, so that the bottoming is reported where it happens
                if self.open[i].is_none() {
                    self.open_impact(i, t, y, e);
                    self.track(e);
                    // its reading is the one at this instant (no segment of it to search)
                    if let Some(o) = self.open[i] {
                        let s = &mut self.impacts[o].summary;
                        s.peak_g = e.normal / (self.pkg.mass * G0);
                        s.peak_decel = s.peak_g * G0;
                        s.t_peak = t;
                    }
                }
                if let Some((at, crush)) = self.forgotten[i] {
                    self.warnings.push(Warning::BottomingAfterForgottenFace {
                        limiter: Self::label(i),
                        forgotten_at: at,
                        forgotten_crush: crush,
                    });
                }
                if let Some(o) = self.open[i] {
                    self.impacts[o].summary.bottoming = Some(Bottoming {
                        time: t,
                        crush: e.l[i].d,
                    });
                }
                self.log(t, "bottoming", Some(i));
                for j in 0..2 {
                    if self.open[j].is_some() {
                        self.close_impact(j, t, EndReason::Bottomed, None);
                    }
                }
                return Ok(Some(Outcome::Bottomed));
            }
            Ev::Unstick => {
                self.fric = Fric::Slip(-e.t_req.signum());
                self.log(t, "slip", None);
            }
            Ev::SlipZero(_) => {
                if let Friction::Coulomb(mu) = self.friction {
                    let mut probe = *e;
                    probe.slip_v = 0.0;
                    self.fric = decide_coulomb(&probe, mu);
                    if self.fric == Fric::Stuck {
                        self.log(t, "stick", None);
                    }
                }
            }
        }
        Ok(None)
    }
}

impl Eval {
    /// The other limiter than `i` touches the target.
    fn touching_other(&self, i: usize) -> bool {
        self.touch[1 - i]
    }
}

fn kinetic(pkg: &RigidPackage, y: &[f64; 12]) -> f64 {
    0.5 * pkg.mass * (y[3] * y[3] + y[4] * y[4]) + 0.5 * pkg.inertia_cg * y[5] * y[5]
}

/// Coulomb state at a state where a limiter carries load: slipping if the slip velocity is
/// not zero or the no-slip force does not fit in mu N; stuck otherwise.
fn decide_coulomb(e: &Eval, mu: f64) -> Fric {
    let tiny = 1e-9;
    if e.slip_v.abs() > tiny {
        Fric::Slip(e.slip_v.signum())
    } else if e.normal > 0.0 && e.t_req.abs() > mu * e.normal {
        Fric::Slip(-e.t_req.signum())
    } else {
        Fric::Stuck
    }
}

/// Simulate a drop with the general planar rigid-body model at any angle `case.theta`, with the
/// friction of `case.model` (the planar options; [`Model::Paper`] is an error here). Time
/// starts at the first contact of the lower limiter (of both in a side drop). The run goes on
/// through every impact (primary, secondary, rebounds and reloads) until the package rests on
/// the target, or with no gravity moves away for good; a bottoming stops it; a run that
/// reaches `case.t_max` or the step budget did not finish ([`Outcome::DidNotFinish`]).
pub fn planar_drop(
    pkg: &RigidPackage,
    top: &dyn LimiterModel,
    bottom: &dyn LimiterModel,
    case: &DropCase,
) -> Result<Response, DynamicsError> {
    pkg.validate()?;
    case.validate()?;
    let friction = match case.model {
        Model::Planar { friction } => friction,
        Model::Paper { .. } => {
            return Err(DynamicsError::Invalid {
                name: "model",
                value: f64::NAN,
                must: "the planar model for planar_drop",
            })
        }
    };
    let views = [View { lim: top }, View { lim: bottom }];
    let th0 = case.theta;
    check_model(top, th0.clamp(-1.5533, std::f64::consts::FRAC_PI_2))?;
    check_model(bottom, (-th0).clamp(-1.5533, std::f64::consts::FRAC_PI_2))?;
    let k_deck = [top.unloading_stiffness(), bottom.unloading_stiffness()];
    for (i, k) in k_deck.iter().enumerate() {
        if !(k.is_finite() && *k > 0.0) {
            return Err(DynamicsError::Invalid {
                name: if i == 0 {
                    "top unloading stiffness"
                } else {
                    "bottom unloading stiffness"
                },
                value: *k,
                must: "positive and finite for the planar model",
            });
        }
    }
    let s0 = views[0].support(th0);
    let s1 = views[1].support(-th0);
    let v0 = case.impact_speed();
    let g = case.g();
    let m = pkg.mass;
    let e0 = 0.5 * m * v0 * v0;
    let both = (s0 - s1).abs() <= 1e-9 * s0.abs().max(s1.abs()).max(1.0);
    let primary = if s0 >= s1 { 0 } else { 1 };
    let y0c = s0.max(s1);
    let a0 = views[0].available(th0);
    let a1 = views[1].available(-th0);
    let lscale = y0c.abs().max(a0.abs()).max(a1.abs()).max(1e-3);
    let scale = [
        lscale,
        lscale,
        1.0,
        v0,
        v0,
        v0 / lscale,
        e0,
        e0,
        e0,
        e0,
        lscale,
        lscale,
    ];
    // the farthest any limiter point can be below the CG: beyond it no contact is possible
    let reach = (0..=72)
        .map(|k| -std::f64::consts::PI + k as f64 * std::f64::consts::PI / 36.0)
        .map(|t| views[0].support(t).max(views[1].support(t)))
        .fold(0.0f64, f64::max)
        * 1.05;
    let untouched = Lc {
        mode: Mode::Elastic,
        face: None,
        c: 0.0,
        c_rot: 0.0,
        bottomed: false,
    };
    let mut run = Run {
        pkg: *pkg,
        views,
        lc: [untouched; 2],
        fric: Fric::Free,
        friction,
        g,
        damping_ratio: case.unloading_damping,
        k_deck,
        scale,
        impacts: Vec::new(),
        open: [None, None],
        struck: [false; 2],
        events: Vec::new(),
        warnings: Vec::new(),
        forgotten: [None; 2],
        carried_in: 0.0,
        left_at_turns: 0.0,
        impulse_loss: 0.0,
        phase_start: [0.0; 2],
        history: Vec::new(),
        y0c,
        e0,
        lscale,
        reach,
        rest_candidate: None,
    };
    let mut y = [0.0, y0c, th0, 0.0, -v0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let starters: Vec<usize> = if both { vec![0, 1] } else { vec![primary] };
    {
        let e = run.sys()?.eval(&y);
        for &i in &starters {
            run.start_crushing(i, &y, &e);
            run.open_impact(i, 0.0, &y, &e);
            run.log(0.0, "contact", Some(i));
        }
        let e = run.sys()?.eval(&y);
        run.landing_friction(&mut y, &e);
    }
    run.history.push(row(&run.sys()?, 0.0, &y, y0c));
    let limits = Limits {
        rtol: case.rtol,
        h_max: 0.01,
        t_end: case.t_max,
        check_interval: Some(CHECK_DT),
        max_steps: 2_000_000,
        max_phases: MAX_PHASES,
    };
    let driven = drive(&mut run, 0.0, y, &limits)?;
    let (t, y, outcome, rhs) = (driven.t, driven.y, driven.outcome, driven.evaluations);
    if !outcome.finished() || outcome == Outcome::Rest {
        let end = if outcome.finished() {
            EndReason::PulseEnd
        } else {
            EndReason::DidNotFinish
        };
        for i in 0..2 {
            if run.open[i].is_some() {
                run.close_impact(i, t, end, None);
            }
        }
    }
    if run.history.last().is_none_or(|h| h.t < t) {
        let last = row(&run.sys()?, t, &y, y0c);
        run.history.push(last);
    }
    // energy, each term on its own
    let sys = run.sys()?;
    let e = sys.eval(&y);
    // a run that stops while a limiter crushes (bottoming) counts that crushing work as
    // plastic: what the crushed honeycomb would give back is what follows, not modelled
    let elastic: f64 = (0..2)
        .filter(|&i| run.lc[i].mode == Mode::Elastic)
        .map(|i| e.l[i].face.energy)
        .sum();
    let energy = EnergyBalance {
        initial: e0,
        plastic: y[6] + y[7] + run.carried_in - run.left_at_turns,
        elastic,
        damping: y[8],
        kinetic: kinetic(pkg, &y),
        potential_change: m * g * (y[1] - y0c),
        friction: y[9] + run.impulse_loss,
        transition: 0.0,
        ..Default::default()
    }
    .close();
    energy.check()?;
    let history = std::mem::take(&mut run.history);
    let impacts = run
        .impacts
        .into_iter()
        .map(|o| {
            let mut s = o.summary;
            let (ext, int) = views[o.limiter]
                .lim
                .crush_split(super::face::fold(s.theta_at_max).0, s.max_crush.max(0.0));
            s.max_crush_ext = ext;
            s.max_crush_int = int;
            if !s.available_at_max.is_finite() {
                s.available_at_max = views[o.limiter].available(s.theta_at_max);
            }
            s
        })
        .collect();
    Ok(Response {
        kind: ResponseKind::Planar,
        history,
        impacts,
        energy,
        rhs_evaluations: rhs,
        outcome,
        events: run.events,
        warnings: run.warnings,
    })
}

fn row(sys: &Sys<'_>, t: f64, y: &[f64; 12], y0c: f64) -> HistoryRow {
    row_of(sys, t, y, &sys.eval(y), y0c)
}

/// The history row of a state already evaluated.
fn row_of(sys: &Sys<'_>, t: f64, y: &[f64; 12], e: &Eval, y0c: f64) -> HistoryRow {
    HistoryRow {
        t,
        x: y[0],
        y: y[1] - y0c,
        vx: y[3],
        vy: y[4],
        ax_g: e.acc[0] / G0,
        ay_g: e.acc[1] / G0,
        reading_g: e.normal / (sys.pkg.mass * G0),
        phi: y[2],
        omega: y[5],
        alpha: e.acc[2],
        approach: [e.l[0].d, e.l[1].d],
        crush: [y[10], y[11]],
        force: [e.l[0].f, e.l[1].f],
    }
}
