//! General planar rigid-body drop model (3 degrees of freedom, in the manner of Sandia's SLAP).
//!
//! World frame: X horizontal, Y vertical up (CG height above the target), phi the axis angle
//! (positive with the top end lower, i.e. clockwise). A body point at body offset (x, y) (the
//! offset at phi = 0) sits at world offset r = R(phi) (x, y) = (x cos phi + y sin phi,
//! -x sin phi + y cos phi) from the CG; its velocity is v = (X' + phi' r_y, Y' - phi' r_x) and
//! its acceleration a = (X'' + phi'' r_y - phi'^2 r_x, Y'' - phi'' r_x - phi'^2 r_y)
//! (a = a_cg + alpha x r - omega^2 r with the counter-clockwise rate -phi').
//!
//! Limiter i (0 = top, own angle phi; 1 = bottom, own angle -phi) touches with approach
//! D_i = support_depth_i(own angle) - Y, approach rate D_i' = s_i phi' - Y' (s_0 = S_0'(phi),
//! s_1 = -S_1'(-phi)), and pushes up with F_i (plastic memory, [`Contact`]) at horizontal offset
//! h_0 = +arm_0, h_1 = -arm_1 (contact_arm). Friction T acts horizontally. Equations:
//!
//! M X'' = T,   M Y'' = F_0 + F_1 - M g,   I phi'' = -(h_0 F_0 + h_1 F_1) + r_y,T T,
//!
//! where r_y,T is the vertical offset of the friction's point of application (-Y at the target
//! plane; the pivot's offset for [`Friction::Stick`]).

use std::cell::Cell;

use super::case::{DropCase, DynamicsError, Friction, RigidPackage};
use super::contact::{event_direction, Contact, ContactEvent, Phase};
use super::ode::{integrate, max_over, Direction, End, OdeSystem, Options, Step, MAX_EVENTS};
use super::response::{
    Bottoming, EndReason, EnergyBalance, HistoryRow, ImpactSummary, Limiter, Response, ResponseKind,
};
use super::single::{check_model, MAX_PHASES};
use super::LimiterModel;
use crate::units::G0;

/// Baumgarte frequency (rad/s) of the no-slip drift correction: weak against the contact
/// frequencies (hundreds of rad/s), so it only removes integration drift.
const BAUMGARTE: f64 = 20.0;

/// Clockwise rotation R(phi) of a body offset into a world offset.
fn rot(phi: f64, p: (f64, f64)) -> (f64, f64) {
    let (s, c) = phi.sin_cos();
    (p.0 * c + p.1 * s, -p.0 * s + p.1 * c)
}

/// Coulomb friction state.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Coulomb {
    /// no relative slip at the target line; T solved from d(v_s)/dt = -beta v_s
    Stuck,
    /// slipping with slip direction sign s: T = -s mu N
    Slip(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Ev {
    Contact(usize, ContactEvent),
    Bottom(usize),
    /// approach rate of contact i rising through zero on its elastic line (rebound stopped)
    Rest(usize),
    /// stuck -> slip: mu N - |T_req| falls through zero
    Unstick,
    /// slip -> stuck candidate: slip velocity crosses zero
    SlipZero(Direction),
    /// held rigid contact: reaction falls through zero (release, separation)
    HeldRelease(usize),
    /// held rigid contact: reaction rises through the plastic force (crushing resumes)
    HeldCrush(usize),
}

/// Everything the right-hand side needs, for one phase.
struct Sys<'a> {
    pkg: RigidPackage,
    lims: [&'a dyn LimiterModel; 2],
    contacts: [Contact; 2],
    g: f64,
    friction: Friction,
    coulomb: Coulomb,
    /// pivot (body offset) and its initial world X, for Stick
    pivot: (f64, f64),
    pivot_x0: f64,
    primary: usize,
    /// initial CG height
    y0c: f64,
    table: Vec<Ev>,
    avail: [f64; 2],
    scale: [f64; 10],
    count: Cell<usize>,
}

/// Kinematics and forces at one state.
#[derive(Debug, Clone, Copy)]
struct Eval {
    d: [f64; 2],
    dd: [f64; 2],
    f: [f64; 2],
    h: [f64; 2],
    t_fric: f64,
    /// horizontal velocity of the friction's point of application
    fric_vx: f64,
    /// stuck friction required (Coulomb) and normal force
    t_req: f64,
    normal: f64,
    slip_v: f64,
    /// reaction of held contacts (N)
    reaction: [f64; 2],
    acc: [f64; 3],
}

/// Forces and kinematics known before the constraint solve.
#[derive(Debug, Clone, Copy, Default)]
struct Known {
    d: [f64; 2],
    dd: [f64; 2],
    slope: [f64; 2],
    curv: [f64; 2],
    f: [f64; 2],
    h: [f64; 2],
    fsum: f64,
    q: f64,
}

/// The friction equation of the constraint solve.
#[derive(Debug, Clone, Copy, PartialEq)]
enum FricRow {
    Zero,
    /// T = -s mu N, holding s mu
    Slip(f64),
    /// no slip of the target line (Coulomb stuck)
    Target,
    /// no slip of the pivot (Stick): target acceleration and the pivot's r_x
    Pivot {
        target: f64,
        rx: f64,
    },
}

/// d^2(support_depth)/d(theta)^2 by central difference of the slope.
fn curvature(lim: &dyn LimiterModel, th: f64) -> f64 {
    let h = 1e-5;
    (lim.support_slope(th + h) - lim.support_slope(th - h)) / (2.0 * h)
}

/// Solve a 3x3 linear system by Gaussian elimination with partial pivoting (a singular system
/// returns zeros).
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> [f64; 3] {
    for c in 0..3 {
        let p = (c..3)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        if a[p][c].abs() < 1e-300 {
            return [0.0; 3];
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..3 {
            let f = a[r][c] / a[c][c];
            for k in c..3 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let mut s = b[r];
        for k in r + 1..3 {
            s -= a[r][k] * x[k];
        }
        x[r] = s / a[r][r];
    }
    x
}

impl Sys<'_> {
    fn own(i: usize, phi: f64) -> f64 {
        if i == 0 {
            phi
        } else {
            -phi
        }
    }

    /// Reactions (R_0, R_1, T) from the linear constraint equations A u = b: a held contact i
    /// keeps d_i'' = s_i phi'' + c_i phi'^2 - Y'' = -2 beta d_i' - beta^2 (d_i - d_max); the
    /// friction row is T = 0, T = -s mu N (slip), the target-line no-slip
    /// X'' - Y phi'' - phi' Y' = -beta v_s (Coulomb stuck) or the pivot no-slip
    /// X'' + r_y phi'' - phi'^2 r_x = -2 beta v_p - beta^2 e_p (Stick).
    #[allow(clippy::too_many_arguments)]
    fn solve(&self, y: &[f64; 10], k: &Known, row_t: FricRow, ry: f64) -> [f64; 3] {
        let m = self.pkg.mass;
        let inertia = self.pkg.inertia_cg;
        let (yc, om, vy) = (y[1], y[5], y[4]);
        // phi'' = (q + [-h0, -h1, ry] . u)/I ; Y'' = (F + [1, 1, 0] . u)/M - g ; X'' = T/M
        let cphi = [-k.h[0] / inertia, -k.h[1] / inertia, ry / inertia];
        let phi0 = k.q / inertia;
        let cy = [1.0 / m, 1.0 / m, 0.0];
        let y0 = k.fsum / m - self.g;
        let mut a = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for i in 0..2 {
            if self.contacts[i].phase == Phase::Held {
                let s = k.slope[i];
                for c in 0..3 {
                    a[i][c] = s * cphi[c] - cy[c];
                }
                let e = k.d[i] - self.contacts[i].d_max;
                let rhs = -2.0 * BAUMGARTE * k.dd[i] - BAUMGARTE * BAUMGARTE * e;
                b[i] = rhs - k.curv[i] * om * om - s * phi0 + y0;
            } else {
                a[i][i] = 1.0;
            }
        }
        match row_t {
            FricRow::Zero => a[2][2] = 1.0,
            FricRow::Slip(smu) => {
                a[2] = [smu, smu, 1.0];
                b[2] = -smu * k.fsum;
            }
            FricRow::Target => {
                // X'' - Y phi'' = -beta v_s + phi' Y'
                for c in 0..3 {
                    a[2][c] = -yc * cphi[c];
                }
                a[2][2] += 1.0 / m;
                b[2] = -BAUMGARTE * (y[3] - om * yc) + om * vy + yc * phi0;
            }
            FricRow::Pivot { target, rx } => {
                for c in 0..3 {
                    a[2][c] = ry * cphi[c];
                }
                a[2][2] += 1.0 / m;
                b[2] = target + om * om * rx - ry * phi0;
            }
        }
        solve3(a, b)
    }

    fn eval(&self, y: &[f64; 10]) -> Eval {
        let (yc, phi, vx, vy, om) = (y[1], y[2], y[3], y[4], y[5]);
        let m = self.pkg.mass;
        let inertia = self.pkg.inertia_cg;
        let mut k = Known::default();
        let mut held = [false; 2];
        for i in 0..2 {
            let th = Self::own(i, phi);
            let lim = self.lims[i];
            let sg = if i == 0 { 1.0 } else { -1.0 };
            k.d[i] = lim.support_depth(th) - yc;
            k.slope[i] = sg * lim.support_slope(th);
            k.dd[i] = k.slope[i] * om - vy;
            held[i] = self.contacts[i].phase == Phase::Held;
            if held[i] {
                k.curv[i] = curvature(lim, th);
                k.h[i] = sg * lim.contact_arm(th, k.d[i].max(0.0));
                continue;
            }
            k.f[i] = self.contacts[i].force(lim, th, k.d[i], k.dd[i]);
            k.h[i] = if k.f[i] > 0.0 {
                sg * lim.contact_arm(th, k.d[i].max(0.0))
            } else {
                k.slope[i]
            };
        }
        k.fsum = k.f[0] + k.f[1];
        // moment of the known vertical forces, CCW sign folded in: I phi'' = q + ...
        k.q = -(k.h[0] * k.f[0] + k.h[1] * k.f[1]);
        let slip_v = vx - om * yc;
        let loaded = k.fsum > 0.0 || held[0] || held[1];
        let (row, ry, fvx) = match self.friction {
            Friction::None => (FricRow::Zero, -yc, slip_v),
            Friction::Coulomb(mu) => match self.coulomb {
                Coulomb::Stuck if loaded => (FricRow::Target, -yc, slip_v),
                Coulomb::Stuck => (FricRow::Zero, -yc, slip_v),
                Coulomb::Slip(s) => (FricRow::Slip(s * mu), -yc, slip_v),
            },
            Friction::Stick => {
                let r = rot(phi, self.pivot);
                let vpx = vx + om * r.1;
                if k.f[self.primary] > 0.0 || held[self.primary] {
                    let err = y[0] + r.0 - self.pivot_x0;
                    let target = -2.0 * BAUMGARTE * vpx - BAUMGARTE * BAUMGARTE * err;
                    (FricRow::Pivot { target, rx: r.0 }, r.1, vpx)
                } else {
                    (FricRow::Zero, r.1, vpx)
                }
            }
        };
        let u = if held[0] || held[1] || !matches!(row, FricRow::Zero) {
            self.solve(y, &k, row, ry)
        } else {
            [0.0; 3]
        };
        let t_req = match (self.friction, row) {
            (Friction::Coulomb(_), FricRow::Target) => u[2],
            (Friction::Coulomb(_), _) => self.solve(y, &k, FricRow::Target, -yc)[2],
            _ => 0.0,
        };
        let mut f = k.f;
        let mut reaction = [0.0; 2];
        for i in 0..2 {
            if held[i] {
                f[i] = u[i];
                reaction[i] = u[i];
            }
        }
        let t_fric = u[2];
        let normal = f[0] + f[1];
        let q = -(k.h[0] * f[0] + k.h[1] * f[1]);
        let ax = t_fric / m;
        let ay = normal / m - self.g;
        let al = (q + ry * t_fric) / inertia;
        Eval {
            d: k.d,
            dd: k.dd,
            f,
            h: k.h,
            t_fric,
            fric_vx: fvx,
            t_req,
            normal,
            slip_v,
            reaction,
            acc: [ax, ay, al],
        }
    }

    /// Vertical accelerations (m/s^2, up) of the CG, the top end and the bottom end.
    fn vertical_acc(&self, y: &[f64; 10]) -> [f64; 3] {
        let e = self.eval(y);
        let (phi, om) = (y[2], y[5]);
        let mut out = [e.acc[1], 0.0, 0.0];
        for (k, x) in [self.pkg.top_end_x, self.pkg.bottom_end_x]
            .iter()
            .enumerate()
        {
            let r = rot(phi, (*x, 0.0));
            out[k + 1] = e.acc[1] - e.acc[2] * r.0 - om * om * r.1;
        }
        out
    }
}

impl OdeSystem<10> for Sys<'_> {
    fn rhs(&self, _t: f64, y: &[f64; 10]) -> [f64; 10] {
        self.count.set(self.count.get() + 1);
        let e = self.eval(y);
        let (vx, vy, om) = (y[3], y[4], y[5]);
        let mut body = 0.0;
        for i in 0..2 {
            // vertical velocity of the material point under the force: Y' - phi' h
            body -= e.f[i] * (vy - om * e.h[i]);
        }
        [
            vx,
            vy,
            om,
            e.acc[0],
            e.acc[1],
            e.acc[2],
            e.f[0] * e.dd[0],
            e.f[1] * e.dd[1],
            body,
            -e.t_fric * e.fric_vx,
        ]
    }
    fn events(&self, _t: f64, y: &[f64; 10], g: &mut [f64]) {
        let e = self.eval(y);
        for (k, ev) in self.table.iter().enumerate() {
            g[k] = match *ev {
                Ev::Contact(i, kind) => self.contacts[i].event_value(kind, e.d[i], e.dd[i]),
                Ev::Bottom(i) => e.d[i] - self.avail[i],
                Ev::Rest(i) => e.dd[i],
                Ev::Unstick => match self.friction {
                    Friction::Coulomb(mu) => mu * e.normal - e.t_req.abs(),
                    _ => 1.0,
                },
                Ev::SlipZero(_) => e.slip_v,
                Ev::HeldRelease(i) => e.reaction[i],
                Ev::HeldCrush(i) => {
                    let th = Self::own(i, y[2]);
                    let d = e.d[i].max(0.0);
                    e.reaction[i]
                        - self.lims[i].dynamic_factor(th, d, 0.0) * self.lims[i].static_force(th, d)
                }
            };
        }
    }
    fn n_events(&self) -> usize {
        self.table.len()
    }
    fn direction(&self, i: usize) -> Direction {
        match self.table[i] {
            Ev::Contact(_, kind) => event_direction(kind),
            Ev::Bottom(_) | Ev::Rest(_) => Direction::Rising,
            Ev::Unstick | Ev::HeldRelease(_) => Direction::Falling,
            Ev::SlipZero(d) => d,
            Ev::HeldCrush(_) => Direction::Rising,
        }
    }
    fn scales(&self) -> [f64; 10] {
        self.scale
    }
}

/// Per-limiter bookkeeping for the summaries.
#[derive(Debug, Clone, Copy, Default)]
struct Track {
    t_contact: Option<f64>,
    theta_contact: f64,
    v_contact: f64,
    om_contact: f64,
    max_d: f64,
    theta_at_max: f64,
    t_sep: Option<f64>,
    rebound: Option<f64>,
    rested: bool,
    bottoming: Option<Bottoming>,
}

/// Peaks (value, time) of the vertical deceleration at CG, top end, bottom end in one window.
type Peaks = [(f64, f64); 3];

fn update_peaks(peaks: &mut Peaks, sys: &Sys<'_>, steps: &[Step<10>]) {
    for (k, p) in peaks.iter_mut().enumerate() {
        if let Some((t, _, a)) = max_over(steps, |_, yy| sys.vertical_acc(yy)[k]) {
            if a > p.0 {
                *p = (a, t);
            }
        }
    }
}

fn build_table(
    contacts: &[Contact; 2],
    bottomed: [bool; 2],
    friction: Friction,
    coulomb: Coulomb,
) -> Vec<Ev> {
    let mut t = Vec::new();
    for (i, c) in contacts.iter().enumerate() {
        for &k in c.active_events() {
            t.push(Ev::Contact(i, k));
        }
        if !bottomed[i] {
            t.push(Ev::Bottom(i));
        }
        if c.phase == Phase::Elastic && c.f_max > 0.0 {
            t.push(Ev::Rest(i));
        }
        if c.phase == Phase::Held {
            t.push(Ev::HeldRelease(i));
            t.push(Ev::HeldCrush(i));
        }
    }
    if let Friction::Coulomb(_) = friction {
        match coulomb {
            Coulomb::Stuck => t.push(Ev::Unstick),
            Coulomb::Slip(s) => t.push(Ev::SlipZero(if s > 0.0 {
                Direction::Falling
            } else {
                Direction::Rising
            })),
        }
    }
    t.truncate(MAX_EVENTS);
    t
}

/// Decide the Coulomb state at a state where the slip velocity is zero: stuck if the required
/// friction fits in mu N; otherwise slipping against it. With no normal force the ratio
/// |T_req| / N is estimated from a unit force on the primary limiter.
fn decide_coulomb(sys: &Sys<'_>, y: &[f64; 10], mu: f64) -> Coulomb {
    let e = sys.eval(y);
    let (t_req, n) = if e.normal > 0.0 {
        (e.t_req, e.normal)
    } else {
        // T_req per unit force at the primary: Y (-h_p) / I / (1/M + Y^2/I)
        let m = sys.pkg.mass;
        let i = sys.pkg.inertia_cg;
        let yc = y[1];
        let hp = e.h[sys.primary];
        (yc * (-hp) / i / (1.0 / m + yc * yc / i), 1.0)
    };
    if t_req.abs() <= mu * n {
        Coulomb::Stuck
    } else {
        Coulomb::Slip(-t_req.signum())
    }
}

/// Simulate a drop with the general planar rigid-body model at any angle `case.theta` (the
/// friction of `case.friction`; `case.model` and `case.cg_over_corner` are ignored). Time starts
/// at the first contact of the lower limiter. The run ends when, after the secondary limiter's
/// first contact, both limiters are force-free after a separation or the secondary's rebound
/// stops on its elastic line; or, before any secondary contact, when the primary's rebound stops
/// while the package rotates away from the secondary; or at `case.t_max`.
pub fn planar_drop(
    pkg: &RigidPackage,
    top: &dyn LimiterModel,
    bottom: &dyn LimiterModel,
    case: &DropCase,
) -> Result<Response, DynamicsError> {
    pkg.validate()?;
    case.validate()?;
    let lims = [top, bottom];
    let th0 = case.theta;
    let (s0, a0) = check_model(top, th0)?;
    let (s1, a1) = check_model(bottom, -th0)?;
    let v0 = case.impact_speed();
    let g = case.g();
    let m = pkg.mass;
    let e0 = 0.5 * m * v0 * v0;
    let both = (s0 - s1).abs() <= 1e-12 * s0.abs().max(s1.abs()).max(1.0);
    let primary = if s0 >= s1 { 0 } else { 1 };
    let y0c = s0.max(s1);
    let mut contacts = [
        Contact::untouched(top.unloading_stiffness()),
        Contact::untouched(bottom.unloading_stiffness()),
    ];
    contacts[primary] = Contact::loading(lims[primary].unloading_stiffness());
    if both {
        contacts[1 - primary] = Contact::loading(lims[1 - primary].unloading_stiffness());
    }
    // primary's lowest point, body offset (for the Stick pivot)
    let slope_p = if primary == 0 {
        top.support_slope(th0)
    } else {
        -bottom.support_slope(-th0)
    };
    let pivot_world = (slope_p, -y0c);
    let pivot = rot(-th0, pivot_world);
    let lscale = y0c.abs().max(a0.abs()).max(a1.abs()).max(1e-3);
    let wscale = v0 / lscale;
    let scale = [lscale, lscale, 1.0, v0, v0, wscale, e0, e0, e0, e0];
    let mut y = [0.0, y0c, th0, 0.0, -v0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut t = 0.0;
    let mut coulomb = Coulomb::Stuck;
    let mut tracks = [Track::default(); 2];
    tracks[primary].t_contact = Some(0.0);
    tracks[primary].theta_contact = Sys::own(primary, th0);
    tracks[primary].v_contact = v0;
    if both {
        tracks[1 - primary] = tracks[primary];
        tracks[1 - primary].theta_contact = Sys::own(1 - primary, th0);
    }
    let mut bottomed = [false; 2];
    let mut peaks: [Peaks; 2] = [[(f64::NEG_INFINITY, 0.0); 3]; 2];
    let mut history = Vec::new();
    let mut rhs = 0usize;
    let mut end_reason = EndReason::TimeLimit;
    let mut opt = Options {
        rtol: case.rtol,
        h_max: case.t_max / 100.0,
        h_init: 0.0,
        max_steps: 500_000,
    };
    let make = |contacts: [Contact; 2], coulomb: Coulomb, bottomed: [bool; 2]| Sys {
        pkg: *pkg,
        lims,
        contacts,
        g,
        friction: case.friction,
        coulomb,
        pivot,
        pivot_x0: pivot_world.0,
        primary,
        y0c,
        table: build_table(&contacts, bottomed, case.friction, coulomb),
        avail: [a0, a1],
        scale,
        count: Cell::new(0),
    };
    if let Friction::Coulomb(mu) = case.friction {
        coulomb = decide_coulomb(&make(contacts, coulomb, bottomed), &y, mu);
    }
    let mut last_sys = make(contacts, coulomb, bottomed);
    history.push(row(&last_sys, t, &y));
    let mut phases = 0usize;
    loop {
        phases += 1;
        if phases > MAX_PHASES {
            return Err(DynamicsError::TooManyPhases(MAX_PHASES));
        }
        let sys = make(contacts, coulomb, bottomed);
        let seg = integrate(&sys, t, y, case.t_max, &opt)?;
        rhs += sys.count.get();
        for s in &seg.steps {
            let ys = s.eval(s.t1());
            history.push(row(&sys, s.t1(), &ys));
            let e = sys.eval(&ys);
            for i in 0..2 {
                if e.d[i] > tracks[i].max_d {
                    tracks[i].max_d = e.d[i];
                    tracks[i].theta_at_max = Sys::own(i, ys[2]);
                }
            }
        }
        let secondary_started = tracks[1 - primary].t_contact.is_some();
        let window = if secondary_started && !both { 1 } else { 0 };
        update_peaks(&mut peaks[window], &sys, &seg.steps);
        t = seg.t;
        y = seg.y;
        opt.h_init = seg.h_next;
        let e = sys.eval(&y);
        for i in 0..2 {
            if e.d[i] > tracks[i].max_d {
                tracks[i].max_d = e.d[i];
                tracks[i].theta_at_max = Sys::own(i, y[2]);
            }
        }
        let ev = match seg.end {
            End::TimeLimit => {
                last_sys = sys;
                break;
            }
            End::Event(k) => sys.table[k],
        };
        let mut stop = false;
        match ev {
            Ev::Contact(i, kind) => {
                if kind == ContactEvent::Reload && tracks[i].t_contact.is_none() {
                    tracks[i].t_contact = Some(t);
                    tracks[i].theta_contact = Sys::own(i, y[2]);
                    tracks[i].v_contact = e.dd[i];
                    tracks[i].om_contact = y[5];
                }
                contacts[i].apply(kind, lims[i], Sys::own(i, y[2]), e.d[i]);
                let mut separated = kind == ContactEvent::Separate;
                if kind == ContactEvent::Turn && contacts[i].rigid() {
                    // rigid unloading: held at d_max if the motion presses on, else free
                    let mut trial = contacts;
                    trial[i].phase = Phase::Held;
                    let mut tsys = make(trial, coulomb, bottomed);
                    let r = tsys.eval(&y).reaction[i];
                    // with unlimited (Stick) or large friction the rigid contact can be
                    // inconsistent (Painlevé): no reaction >= 0 with friction, yet the free
                    // motion presses on. Then the frictionless decision is taken, and the held
                    // contact may carry a small tension until it reloads or releases.
                    tsys.friction = Friction::None;
                    let r_free = tsys.eval(&y).reaction[i];
                    if r > 0.0 || r_free > 0.0 {
                        contacts[i].phase = Phase::Held;
                    } else {
                        separated = true;
                    }
                }
                if separated {
                    tracks[i].t_sep = Some(t);
                    tracks[i].rebound = Some(-e.dd[i]);
                    let other = 1 - i;
                    let other_free = e.f[other] <= 0.0
                        || contacts[other].phase == Phase::Elastic
                            && e.d[other] <= contacts[other].d_sep();
                    if (secondary_started || both) && other_free {
                        end_reason = EndReason::Separation;
                        stop = true;
                    }
                }
                if kind == ContactEvent::Reload || kind == ContactEvent::Recontact {
                    tracks[i].t_sep = None;
                }
            }
            Ev::HeldCrush(i) => {
                contacts[i].phase = Phase::Plastic;
                tracks[i].t_sep = None;
            }
            Ev::HeldRelease(i) => {
                contacts[i].phase = Phase::Elastic;
                tracks[i].t_sep = Some(t);
                tracks[i].rebound = Some(-e.dd[i]);
                let other = 1 - i;
                let other_free = e.f[other] <= 0.0;
                if (secondary_started || both) && other_free {
                    end_reason = EndReason::Separation;
                    stop = true;
                }
            }
            Ev::Bottom(i) => {
                bottomed[i] = true;
                tracks[i].bottoming = Some(Bottoming {
                    time: t,
                    crush: e.d[i],
                });
                end_reason = EndReason::Bottomed;
                stop = true;
            }
            Ev::Rest(i) => {
                // the rebound stopped while still in contact (not the apex of a bounce in flight)
                let sec = 1 - primary;
                let after_secondary = secondary_started && (i == sec || both);
                let primary_settles =
                    !secondary_started && i == primary && y[5] * sign(primary) >= 0.0;
                if e.f[i] > 0.0 && (after_secondary || primary_settles) {
                    tracks[i].rested = true;
                    end_reason = EndReason::Rest;
                    stop = true;
                }
            }
            Ev::Unstick | Ev::SlipZero(_) => {
                if let Friction::Coulomb(mu) = case.friction {
                    coulomb = match ev {
                        Ev::Unstick => Coulomb::Slip(-e.t_req.signum()),
                        _ => decide_coulomb(&sys, &y, mu),
                    };
                }
            }
        }
        if stop {
            last_sys = make(contacts, coulomb, bottomed);
            break;
        }
    }
    let sys = last_sys;
    let e = sys.eval(&y);
    let elastic = contacts[0].elastic_energy(e.f[0]) + contacts[1].elastic_energy(e.f[1]);
    let absorbed = y[6] + y[7];
    let energy = EnergyBalance {
        initial: e0,
        plastic: absorbed - elastic,
        elastic,
        kinetic: 0.5 * m * (y[3] * y[3] + y[4] * y[4]) + 0.5 * pkg.inertia_cg * y[5] * y[5],
        potential_change: m * g * (y[1] - y0c),
        friction: y[9],
        arm_mismatch: y[8] - absorbed,
        ..Default::default()
    }
    .close();
    let mut order: Vec<usize> = (0..2).filter(|&i| tracks[i].t_contact.is_some()).collect();
    order.sort_by(|&a, &b| {
        let (ta, tb) = (tracks[a].t_contact, tracks[b].t_contact);
        ta.partial_cmp(&tb).unwrap_or(std::cmp::Ordering::Equal)
    });
    if order.first() != Some(&primary) {
        order.retain(|&i| i != primary);
        order.insert(0, primary);
    }
    let impacts = order
        .iter()
        .enumerate()
        .map(|(w, &i)| {
            let tr = tracks[i];
            let pk = if both { peaks[0] } else { peaks[w.min(1)] };
            let t0 = tr.t_contact.unwrap_or(0.0);
            let t_end = tr.t_sep.unwrap_or(t);
            let end = if tr.t_sep.is_some() {
                EndReason::Separation
            } else if tr.rested {
                EndReason::Rest
            } else {
                end_reason
            };
            let (ext, int) = lims[i].crush_split(tr.theta_at_max, tr.max_d.max(0.0));
            ImpactSummary {
                limiter: if i == 0 {
                    Limiter::Top
                } else {
                    Limiter::Bottom
                },
                t_contact: t0,
                theta_contact: tr.theta_contact,
                peak_g: pk[0].0 / G0,
                peak_decel: pk[0].0,
                t_peak: pk[0].1,
                peak_g_top_end: pk[1].0 / G0,
                peak_g_bottom_end: pk[2].0 / G0,
                max_crush: tr.max_d.max(0.0),
                max_crush_ext: ext,
                max_crush_int: int,
                duration: t_end - t0,
                end,
                contact_velocity: tr.v_contact,
                angular_velocity: tr.om_contact,
                rebound_velocity: tr.rebound,
                bottoming: tr.bottoming,
            }
        })
        .collect();
    Ok(Response {
        kind: ResponseKind::Planar,
        history,
        impacts,
        energy,
        rhs_evaluations: rhs,
    })
}

/// +1 for the top limiter, -1 for the bottom: phi' * sign > 0 lowers that limiter's end.
fn sign(i: usize) -> f64 {
    if i == 0 {
        1.0
    } else {
        -1.0
    }
}

fn row(sys: &Sys<'_>, t: f64, y: &[f64; 10]) -> HistoryRow {
    let e = sys.eval(y);
    HistoryRow {
        t,
        x: y[0],
        y: y[1] - sys.y0c,
        vx: y[3],
        vy: y[4],
        ax_g: e.acc[0] / G0,
        ay_g: e.acc[1] / G0,
        phi: y[2],
        omega: y[5],
        alpha: e.acc[2],
        approach: e.d,
        force: e.f,
    }
}
