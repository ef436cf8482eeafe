//! The paper's three-step slapdown model (section 6, Figures 4a-4c and 5).
//!
//! 1. **Primary crush**: M D'' = M g - z_1 f_1(D) on the primary limiter's curve at the impact
//!    angle, the whole mass M, no rotation; it ends at the maximum primary crush (D' = 0).
//!    *Interpretation*: the paper says the package "decelerates and then begins to overturn" and
//!    starts step 2 with d(phi)/dt = 0; we end step 1 when the vertical velocity is zero. The
//!    elastic energy then stored in the primary limiter, z_1(0) f_1(D_max)^2 / (2 k_u), is not
//!    carried into step 2 (reported as `transition_loss`): the primary limiter springs back to
//!    zero force and is reloaded in step 3 only if the package moves down again.
//! 2. **Rotation about the pivot**: I_p phi'' = -M g R cos(phi) with phi(0) = theta,
//!    phi'(0) = 0 (option [`DropCase::paper_carry_spin`]: phi'(0) = -H / I_p, H the angular
//!    impulse of the primary force about the CG in step 1 — the "overturning couple" the paper
//!    names but its initial condition drops; the energy so added is counted as a negative
//!    `transition_loss`). The pivot is the primary limiter's first contact point (a body point,
//!    which has moved down by D_max during step 1) and does not slide. *Interpretation*:
//!    M g R cos(phi) is the moment of gravity about the pivot, R cos(phi) being the horizontal
//!    distance from the pivot to the CG; we compute that distance exactly from the pivot's body
//!    position (equal to R cos(phi) when the pivot lies on the axis, the paper's figure), and phi
//!    is the axis angle, decreasing as the secondary end falls. I_p = I_cg + M R^2.
//! 3. **Secondary impact**: I_p phi'' = -M g R cos(phi) + z_2 f_2(D_phi) D (D = horizontal
//!    moment arm of the secondary force about the pivot) and M Delta'' = M g - z_1 F_1 - z_2 F_2
//!    (the paper's M Delta'' = z_1 F_1 + z_2 F_2 + M g with resistive forces counted negative),
//!    where Delta is the downward translation of the pivot (the whole package), Delta(0) = 0,
//!    Delta'(0) = 0 (step 1 ended with zero vertical velocity). *Interpretation*: the primary
//!    crush is D_1 = D_sep + Delta (D_sep: zero force on the primary's elastic line), so the
//!    primary reloads along its elastic line and then its plastic curve; the secondary crush is
//!    D_2 = support_depth_2(angle) - Y_cg, with Y_cg = -D_max - Delta + (CG above pivot). The two
//!    equations are the paper's, uncoupled (no inertial cross terms between Delta and phi); the
//!    kinetic energy reported is that of the model, 1/2 I_p phi'^2 + 1/2 M Delta'^2. Step 3 ends
//!    when the secondary limiter separates or its rebound stops, or at the time limit.
//!
//! Consequence of the literal reading: the secondary is driven by gravity alone from rest, so it
//! needs gravity (with `gravity: false` it never comes) and, on a HI-STAR-100-like test double
//! at 15 deg, the secondary end arrives at 6.2 m/s against a 13.3 m/s drop speed, which cannot
//! make the secondary the more severe impact as the paper's Table 1 reports. With
//! `paper_carry_spin` it arrives at 16.9 m/s; the planar model gives 23.8 m/s without friction
//! and 15.9 m/s with a sticking pivot.

use std::cell::Cell;

use super::case::{DropCase, DynamicsError, RigidPackage};
use super::contact::{event_direction, Contact, ContactEvent, Phase};
use super::ode::{integrate, max_over, Direction, End, OdeSystem, Options, Step, MAX_EVENTS};
use super::response::{
    Bottoming, EndReason, EnergyBalance, HistoryRow, ImpactSummary, Limiter, Response, ResponseKind,
};
use super::single::{check_model, run, Striker, MAX_PHASES};
use super::LimiterModel;
use crate::units::G0;

fn rot(phi: f64, p: (f64, f64)) -> (f64, f64) {
    let (s, c) = phi.sin_cos();
    (p.0 * c + p.1 * s, -p.0 * s + p.1 * c)
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Ev {
    /// step 2: the secondary's approach rises through zero
    SecondaryContact,
    Contact(usize, ContactEvent),
    Bottom(usize),
    /// step 3: the secondary's approach rate rises through zero on its elastic line
    Rest,
}

/// Steps 2 and 3. State: [phi, phi', Delta, Delta', W_1, W_2, W_body].
/// Contact index 0 = primary, 1 = secondary.
struct Rot<'a> {
    pkg: RigidPackage,
    lims: [&'a dyn LimiterModel; 2],
    /// own-angle sign of each: own = sign * phi
    sgn: [f64; 2],
    contacts: [Contact; 2],
    /// step 3 active (secondary in play, Delta free)
    step3: bool,
    pivot: (f64, f64),
    pivot_y: f64,
    d1_base: f64,
    ip: f64,
    g: f64,
    table: Vec<Ev>,
    avail: [f64; 2],
    scale: [f64; 7],
    count: Cell<usize>,
}

#[derive(Debug, Clone, Copy)]
struct Kin {
    yc: f64,
    vyc: f64,
    r: (f64, f64),
    d: [f64; 2],
    dd: [f64; 2],
    f: [f64; 2],
    h2: f64,
    phidd: f64,
    deldd: f64,
}

impl Rot<'_> {
    fn kin(&self, y: &[f64; 7]) -> Kin {
        let (phi, om, del, deld) = (y[0], y[1], y[2], y[3]);
        let r = rot(phi, self.pivot);
        let yc = self.pivot_y - del - r.1;
        let vyc = -deld + r.0 * om;
        let mut d = [0.0; 2];
        let mut dd = [0.0; 2];
        let mut f = [0.0; 2];
        // primary: crush from the pivot's sinking
        d[0] = self.d1_base + del;
        dd[0] = deld;
        // secondary: geometric approach
        let th2 = self.sgn[1] * phi;
        d[1] = self.lims[1].support_depth(th2) - yc;
        dd[1] = self.sgn[1] * self.lims[1].support_slope(th2) * om - vyc;
        let mut h2 = self.sgn[1] * self.lims[1].support_slope(th2);
        if self.step3 {
            let th1 = self.sgn[0] * phi;
            f[0] = self.contacts[0].force(self.lims[0], th1, d[0], dd[0]);
            f[1] = self.contacts[1].force(self.lims[1], th2, d[1], dd[1]);
            if f[1] > 0.0 {
                h2 = self.sgn[1] * self.lims[1].contact_arm(th2, d[1].max(0.0));
            }
        }
        let m = self.pkg.mass;
        // I_p phi'' = -M g (r_x) - (h2 - r_x) F_2  (CCW moments about the pivot, phi clockwise)
        let phidd = (-m * self.g * r.0 - (h2 - r.0) * f[1]) / self.ip;
        let deldd = if self.step3 {
            self.g - (f[0] + f[1]) / m
        } else {
            0.0
        };
        Kin {
            yc,
            vyc,
            r,
            d,
            dd,
            f,
            h2,
            phidd,
            deldd,
        }
    }

    /// Vertical accelerations (up) of CG, top end, bottom end:
    /// Y'' = -Delta'' + r_x phi'' + r_y phi'^2; end: Y'' - q_x phi'' - q_y phi'^2.
    fn vertical_acc(&self, y: &[f64; 7], ends: [f64; 2]) -> [f64; 3] {
        let k = self.kin(y);
        let (phi, om) = (y[0], y[1]);
        let ay = -k.deldd + k.r.0 * k.phidd + k.r.1 * om * om;
        let mut out = [ay, 0.0, 0.0];
        for (j, x) in ends.iter().enumerate() {
            let q = rot(phi, (*x, 0.0));
            out[j + 1] = ay - q.0 * k.phidd - q.1 * om * om;
        }
        out
    }
}

impl OdeSystem<7> for Rot<'_> {
    fn rhs(&self, _t: f64, y: &[f64; 7]) -> [f64; 7] {
        self.count.set(self.count.get() + 1);
        let k = self.kin(y);
        let (om, deld) = (y[1], y[3]);
        [
            om,
            k.phidd,
            deld,
            k.deldd,
            k.f[0] * k.dd[0],
            k.f[1] * k.dd[1],
            deld * (k.f[0] + k.f[1]) + om * (k.h2 - k.r.0) * k.f[1],
        ]
    }
    fn events(&self, _t: f64, y: &[f64; 7], g: &mut [f64]) {
        let k = self.kin(y);
        for (j, ev) in self.table.iter().enumerate() {
            g[j] = match *ev {
                Ev::SecondaryContact => k.d[1],
                Ev::Contact(i, kind) => self.contacts[i].event_value(kind, k.d[i], k.dd[i]),
                Ev::Bottom(i) => k.d[i] - self.avail[i],
                Ev::Rest => k.dd[1],
            };
        }
    }
    fn n_events(&self) -> usize {
        self.table.len()
    }
    fn direction(&self, i: usize) -> Direction {
        match self.table[i] {
            Ev::SecondaryContact | Ev::Bottom(_) | Ev::Rest => Direction::Rising,
            Ev::Contact(_, kind) => event_direction(kind),
        }
    }
    fn scales(&self) -> [f64; 7] {
        self.scale
    }
}

fn build_table(step3: bool, contacts: &[Contact; 2], bottomed: [bool; 2]) -> Vec<Ev> {
    let mut t = Vec::new();
    if !step3 {
        t.push(Ev::SecondaryContact);
        return t;
    }
    for (i, c) in contacts.iter().enumerate() {
        for &k in c.active_events() {
            t.push(Ev::Contact(i, k));
        }
        if !bottomed[i] {
            t.push(Ev::Bottom(i));
        }
    }
    if contacts[1].phase == Phase::Elastic && contacts[1].f_max > 0.0 {
        t.push(Ev::Rest);
    }
    t.truncate(MAX_EVENTS);
    t
}

/// The paper's three-step slapdown (section 6) at `case.theta` (0 < |theta| < CG-over-corner):
/// the lower end's limiter is the primary. Time starts at the primary's first contact.
pub fn paper_slapdown(
    pkg: &RigidPackage,
    top: &dyn LimiterModel,
    bottom: &dyn LimiterModel,
    case: &DropCase,
) -> Result<Response, DynamicsError> {
    pkg.validate()?;
    case.validate()?;
    let th0 = case.theta;
    if th0 == 0.0 {
        return Err(DynamicsError::Invalid {
            name: "theta",
            value: th0,
            must: "non-zero for a slapdown (theta = 0 is the side drop)",
        });
    }
    // primary = the lower end's limiter; own angle = sgn * phi
    let (lp, ls, sgn, lab) = if th0 > 0.0 {
        (top, bottom, [1.0, -1.0], [Limiter::Top, Limiter::Bottom])
    } else {
        (bottom, top, [-1.0, 1.0], [Limiter::Bottom, Limiter::Top])
    };
    let thp = sgn[0] * th0;
    let (sp, ap) = check_model(lp, thp)?;
    let (_, as_) = check_model(ls, sgn[1] * th0)?;
    let m = pkg.mass;
    let g = case.g();
    let v0 = case.impact_speed();
    let e0 = 0.5 * m * v0 * v0;
    let ends = [pkg.top_end_x, pkg.bottom_end_x];

    // ---- step 1: primary crush, 1 degree of freedom
    let s1 = run(
        m,
        &[Striker {
            model: lp,
            theta: thp,
        }],
        lab[0],
        case,
        true,
    )?;
    let mut history = s1.response.history.clone();
    for r in history.iter_mut() {
        r.phi = th0;
        if sgn[0] < 0.0 {
            r.approach = [f64::NAN, r.approach[0]];
            r.force = [r.force[1], r.force[0]];
        } else {
            r.approach[1] = f64::NAN;
        }
    }
    let mut rhs = s1.response.rhs_evaluations;
    let mut prim = s1.response.impacts[0].clone();
    let step1_energy = s1.response.energy;
    let c1 = s1.contacts[0];
    let d1max = s1.d.max(c1.d_max);
    let transition_loss = step1_energy.elastic;
    let mut t = s1.t;
    if prim.end != EndReason::StepEnd {
        // bottomed, or no maximum before the time limit: return step 1 alone
        if prim.end != EndReason::Bottomed {
            prim.end = EndReason::TimeLimit;
        }
        return Ok(Response {
            kind: ResponseKind::PaperSlapdown,
            history,
            impacts: vec![prim],
            energy: step1_energy,
            rhs_evaluations: rhs,
        });
    }

    // ---- steps 2 and 3: rotation about the pivot
    let slope_p = sgn[0] * lp.support_slope(thp);
    let pivot_world = (slope_p, -sp);
    let pivot = rot(-th0, pivot_world);
    let r2 = pivot.0 * pivot.0 + pivot.1 * pivot.1;
    let ip = pkg.inertia_cg + m * r2;
    let mut contacts = [c1, Contact::untouched(ls.unloading_stiffness())];
    // zero-force point of the primary's elastic line; a rigid line starts just below d_max so
    // that the reload event (crush rising through d_max) is seen from the negative side
    let d1_base = if contacts[0].rigid() {
        contacts[0].d_max - 1e-9 * sp.abs().max(1e-3)
    } else {
        contacts[0].d_sep()
    };
    let mut bottomed = [s1.bottomed[0], false];
    let lscale = sp.abs().max(ap).max(as_).max(1e-3);
    let scale = [1.0, v0 / lscale, lscale, v0, e0, e0, e0];
    let mut step3 = false;
    let make = |step3: bool, contacts: [Contact; 2], bottomed: [bool; 2]| Rot {
        pkg: *pkg,
        lims: [lp, ls],
        sgn,
        contacts,
        step3,
        pivot,
        pivot_y: -d1max,
        d1_base,
        ip,
        g,
        table: build_table(step3, &contacts, bottomed),
        avail: [ap, as_],
        scale,
        count: Cell::new(0),
    };
    // step 2 starts at rest (paper), or with the angular momentum about the pivot that the
    // primary force gave about the CG: L_p = I_cg omega + M r x v_cg = H (v_cg = 0 at the
    // end of step 1), so phi'(0) = -sgn H / I_p (a force at a positive arm lifts its end)
    let om0 = if case.paper_carry_spin {
        -sgn[0] * s1.angular_impulse / ip
    } else {
        0.0
    };
    let spin_energy = 0.5 * ip * om0 * om0;
    let mut y = [th0, om0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut opt = Options {
        rtol: case.rtol,
        h_max: case.t_max / 100.0,
        h_init: 0.0,
        max_steps: 500_000,
    };
    let mut sec = ImpactSummary {
        limiter: lab[1],
        t_contact: f64::NAN,
        theta_contact: f64::NAN,
        peak_g: f64::NEG_INFINITY,
        peak_decel: f64::NEG_INFINITY,
        t_peak: f64::NAN,
        peak_g_top_end: f64::NEG_INFINITY,
        peak_g_bottom_end: f64::NEG_INFINITY,
        max_crush: 0.0,
        max_crush_ext: 0.0,
        max_crush_int: 0.0,
        duration: 0.0,
        end: EndReason::TimeLimit,
        contact_velocity: f64::NAN,
        angular_velocity: f64::NAN,
        rebound_velocity: None,
        bottoming: None,
    };
    let mut theta_at_max = sgn[1] * th0;
    let mut prim_max = d1max;
    let y0c = sp;
    let last;
    let t_end = case.t_max;
    let mut phases = 0;
    // the model's step 1 has the primary limiter alone take the drop; if the secondary end is
    // already on or below the target when the rotation would start, the two impacts overlap and
    // the three steps do not describe the drop (small angles)
    let d2_start = make(false, contacts, bottomed).kin(&y).d[1];
    if d2_start >= 0.0 {
        return Err(DynamicsError::PaperModelNotApplicable {
            theta_deg: case.theta.to_degrees(),
            reason: format!(
                "the secondary limiter reaches the target during the primary crush (it is {:.3} m into it when the rotation step starts)",
                d2_start
            ),
        });
    }
    loop {
        phases += 1;
        if phases > MAX_PHASES {
            return Err(DynamicsError::TooManyPhases(MAX_PHASES));
        }
        let sys = make(step3, contacts, bottomed);
        let seg = integrate(&sys, t, y, t_end, &opt)?;
        rhs += sys.count.get();
        for s in &seg.steps {
            let ys = s.eval(s.t1());
            history.push(row(&sys, s.t1(), &ys, sgn, pivot_world.0, y0c));
            let k = sys.kin(&ys);
            if step3 && k.d[1] > sec.max_crush {
                sec.max_crush = k.d[1];
                theta_at_max = sgn[1] * ys[0];
            }
            if step3 {
                prim_max = prim_max.max(k.d[0]);
            }
        }
        if step3 {
            update_peaks(&mut sec, &sys, &seg.steps, ends);
        }
        t = seg.t;
        y = seg.y;
        opt.h_init = seg.h_next;
        let k = sys.kin(&y);
        if step3 {
            if k.d[1] > sec.max_crush {
                sec.max_crush = k.d[1];
                theta_at_max = sgn[1] * y[0];
            }
            prim_max = prim_max.max(k.d[0]);
        }
        let ev = match seg.end {
            End::TimeLimit => {
                last = sys;
                break;
            }
            End::Event(j) => sys.table[j],
        };
        match ev {
            Ev::SecondaryContact => {
                step3 = true;
                contacts[1] = Contact::loading(ls.unloading_stiffness());
                sec.t_contact = t;
                sec.theta_contact = sgn[1] * y[0];
                sec.contact_velocity = k.dd[1];
                sec.angular_velocity = y[1];
            }
            Ev::Contact(i, kind) => {
                let th = sgn[i] * y[0];
                let lim = if i == 0 { lp } else { ls };
                contacts[i].apply(kind, lim, th, k.d[i]);
                let separated = kind == ContactEvent::Separate
                    || (kind == ContactEvent::Turn && contacts[i].rigid());
                if i == 1 && separated {
                    sec.end = EndReason::Separation;
                    sec.rebound_velocity = Some(-k.dd[1]);
                    last = make(step3, contacts, bottomed);
                    break;
                }
            }
            Ev::Bottom(i) => {
                bottomed[i] = true;
                let b = Some(Bottoming {
                    time: t,
                    crush: k.d[i],
                });
                if i == 1 {
                    sec.bottoming = b;
                } else if prim.bottoming.is_none() {
                    prim.bottoming = b;
                }
                sec.end = EndReason::Bottomed;
                last = make(step3, contacts, bottomed);
                break;
            }
            Ev::Rest => {
                sec.end = EndReason::Rest;
                last = make(step3, contacts, bottomed);
                break;
            }
        }
    }
    let sys = last;
    let k = sys.kin(&y);
    let mut impacts = Vec::new();
    prim.max_crush = prim_max;
    let (e1, i1) = lp.crush_split(thp, prim_max);
    prim.max_crush_ext = e1;
    prim.max_crush_int = i1;
    impacts.push(prim);
    if sec.t_contact.is_finite() {
        sec.duration = t - sec.t_contact;
        let (e2, i2) = ls.crush_split(theta_at_max, sec.max_crush);
        sec.max_crush_ext = e2;
        sec.max_crush_int = i2;
        impacts.push(sec);
    }
    let elastic = sys.contacts[0].elastic_energy(k.f[0]) + sys.contacts[1].elastic_energy(k.f[1]);
    let absorbed3 = y[4] + y[5];
    let energy = EnergyBalance {
        initial: e0,
        plastic: step1_energy.plastic + absorbed3 - elastic,
        elastic,
        kinetic: 0.5 * ip * y[1] * y[1] + 0.5 * m * y[3] * y[3],
        potential_change: m * g * (k.yc - y0c),
        arm_mismatch: y[6] - absorbed3,
        transition_loss: transition_loss - spin_energy,
        ..Default::default()
    }
    .close();
    Ok(Response {
        kind: ResponseKind::PaperSlapdown,
        history,
        impacts,
        energy,
        rhs_evaluations: rhs,
    })
}

fn update_peaks(sec: &mut ImpactSummary, sys: &Rot<'_>, steps: &[Step<7>], ends: [f64; 2]) {
    for j in 0..3 {
        if let Some((t, _, a)) = max_over(steps, |_, yy| sys.vertical_acc(yy, ends)[j]) {
            match j {
                0 => {
                    if a > sec.peak_decel {
                        sec.peak_decel = a;
                        sec.peak_g = a / G0;
                        sec.t_peak = t;
                    }
                }
                1 => sec.peak_g_top_end = sec.peak_g_top_end.max(a / G0),
                _ => sec.peak_g_bottom_end = sec.peak_g_bottom_end.max(a / G0),
            }
        }
    }
}

fn row(sys: &Rot<'_>, t: f64, y: &[f64; 7], sgn: [f64; 2], xp: f64, y0c: f64) -> HistoryRow {
    let k = sys.kin(y);
    let acc = sys.vertical_acc(y, [0.0, 0.0]);
    let om = y[1];
    // CG horizontal: X = x_p - r_x, X' = -r_y phi', X'' = -r_y phi'' + r_x phi'^2
    let ax = -k.r.1 * k.phidd + k.r.0 * om * om;
    let (ap, fp) = if sgn[0] > 0.0 {
        ([k.d[0], k.d[1]], [k.f[0], k.f[1]])
    } else {
        ([k.d[1], k.d[0]], [k.f[1], k.f[0]])
    };
    HistoryRow {
        t,
        x: xp - k.r.0,
        y: k.yc - y0c,
        vx: -k.r.1 * om,
        vy: k.vyc,
        ax_g: ax / G0,
        ay_g: acc[0] / G0,
        phi: y[0],
        omega: om,
        alpha: k.phidd,
        approach: ap,
        force: fp,
    }
}
