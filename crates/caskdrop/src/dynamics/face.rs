//! The planar model's contact law for one limiter, work-conjugate by construction
//! (docs/method.md, "Work-conjugate contact").
//!
//! **Crushing (plastic).** At own angle theta the force is F = z f(theta, c), acting at the
//! footprint's pressure centroid (the line of action a, horizontal offset from the CG), where c
//! is the crush *measured at the line of action*: c is integrated from the approach rate there,
//! v_a = a theta' - Y' (Y the CG height), so the crushing power is F v_a = F dc/dt: the work the
//! force does is the plastic work, by construction. At a fixed angle c equals the virgin
//! approach D = S(theta) - Y of the envelope's lowest point (S the support depth below the CG),
//! the crush of the static curve. c never decreases while crushing; the crush turns (becomes
//! unloading) where v_a falls through zero. (A force derived from the crush-energy potential
//! U(theta, D) was tried first: its moment arm S' + U_theta / f misses the footprint centroid
//! near the side drop, where U_theta is a secant across a kink, and wherever the inner interface
//! crushes, since U is then not a field of columns at the target.)
//!
//! **Memory of the crushed shape (elastic).** At the turn the limiter keeps a flat crushed
//! *face*: the crush plane at that angle, pushed out by the springback F/k, over the chord of
//! the footprint in the plane of motion, centred on the pressure centroid. Unloading, reloading
//! and contact at another angle act on that face as an elastic foundation of stiffness k spread
//! evenly over it (Winkler): each point w of the face presses with (k / 2b) e(w)_+, e its
//! penetration below the target. The force, its moment and the stored energy V follow in
//! closed form from the clipped linear e(w), and V is their potential, so the elastic contact
//! returns exactly what it stored. At the turn the face is flat on the target (e = F/k) and
//! gives the crushing force at the crushing line of action: the contact is continuous.
//! Crushing resumes when the face presses harder than the static curve at the current angle and
//! the crush kept at the turn (z f(theta, c)), or when virgin material, not removed by the
//! face's plane, touches (c then starts anew at zero).
//!
//! Own angles beyond +-90 deg are folded back (the limiter's section in the plane of motion is
//! symmetric about the axis), with horizontal offsets mirrored.

use std::f64::consts::{FRAC_PI_2, PI};

use super::LimiterModel;

/// Fold an own angle into [-pi/2, pi/2]: returns the folded angle and the sign of horizontal
/// offsets (-1 when mirrored).
pub(crate) fn fold(theta: f64) -> (f64, f64) {
    if theta > FRAC_PI_2 {
        (PI - theta, -1.0)
    } else if theta < -FRAC_PI_2 {
        (-PI - theta, -1.0)
    } else {
        (theta, 1.0)
    }
}

/// A limiter seen at any own angle (folded), with the queries the planar model needs.
#[derive(Clone, Copy)]
pub(crate) struct View<'a> {
    pub lim: &'a dyn LimiterModel,
}

/// The crushing contact at one state: static force, its line of action.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Crushing {
    /// static force f(theta, D) (N)
    pub f: f64,
    /// horizontal offset of the line of action from the CG (m, towards this limiter's end)
    pub arm: f64,
}

impl View<'_> {
    /// Support depth S(theta) (m).
    pub fn support(&self, theta: f64) -> f64 {
        self.lim.support_depth(fold(theta).0)
    }

    /// S'(theta): horizontal offset of the lowest point (m). At +-90 deg, where a flat end face
    /// is square to the target, the one-sided value from inside [-90, 90] is taken.
    pub fn slope(&self, theta: f64) -> f64 {
        let (t, sg) = fold(theta);
        let t = t.clamp(-FRAC_PI_2 + 1e-9, FRAC_PI_2 - 1e-9);
        sg * self.lim.support_slope(t)
    }

    /// Available crush at theta (m).
    pub fn available(&self, theta: f64) -> f64 {
        self.lim.available_crush(fold(theta).0)
    }

    /// Dynamic multiplier z(theta, D, v).
    pub fn z(&self, theta: f64, d: f64, v: f64) -> f64 {
        self.lim.dynamic_factor(fold(theta).0, d, v.max(0.0))
    }

    /// Static force f(theta, D) (N), 0 for D <= 0.
    pub fn force(&self, theta: f64, d: f64) -> f64 {
        if d <= 0.0 {
            0.0
        } else {
            self.lim.static_force(fold(theta).0, d)
        }
    }

    /// The crushing contact at crush `c`: f(theta, c) and the line of action, the footprint's
    /// pressure centroid.
    pub fn crushing(&self, theta: f64, c: f64) -> Crushing {
        let (t, sg) = fold(theta);
        // at c = 0 while crushing: the right limit f(0+), so that a curve with f(0+) > 0 (a
        // constant force) acts from the first instant of contact
        let cc = c.max(1e-12);
        Crushing {
            f: self.lim.static_force(t, cc),
            arm: sg * self.lim.contact_arm(t, cc),
        }
    }

    /// Tangent df/dD (N/m).
    pub fn tangent(&self, theta: f64, d: f64) -> f64 {
        self.lim.force_tangent(fold(theta).0, d)
    }

    /// Footprint chord (u_lo, u_hi) as horizontal offsets from the CG (m).
    pub fn extent(&self, theta: f64, d: f64) -> (f64, f64) {
        let (t, sg) = fold(theta);
        let (lo, hi) = self.lim.footprint_extent(t, d);
        if sg > 0.0 {
            (lo, hi)
        } else {
            (-hi, -lo)
        }
    }

    /// Depth below the CG of the virgin lowest point at `theta`, measured along the direction
    /// of own angle `theta_c`: p* . n(theta_c) with p* = S n(theta) + S' t(theta).
    pub fn support_point_depth(&self, theta: f64, theta_c: f64) -> f64 {
        let dl = theta - theta_c;
        self.support(theta) * dl.cos() - self.slope(theta) * dl.sin()
    }

    /// Horizontal coordinate of the lowest point at own angle `theta` along the horizontal
    /// t(theta_c) of another own angle: p . t(theta_c) = S sin(Delta) + S' cos(Delta) (m), with
    /// Delta = theta - theta_c; where it falls on a face crushed at theta_c.
    pub fn support_point_offset(&self, theta: f64, theta_c: f64) -> f64 {
        let dl = theta - theta_c;
        self.support(theta) * dl.sin() + self.slope(theta) * dl.cos()
    }
}

/// A crushed face in the body frame: the points rho n(theta_c) + u t(theta_c),
/// u in [u_c - b, u_c + b], with n(theta) = (sin, cos) the depth direction and
/// t(theta) = (cos, -sin) the horizontal of own angle theta, in (axial, radial) body
/// coordinates from the CG; an elastic foundation of total stiffness k spread evenly over it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Face {
    /// own angle at which it was crushed (rad)
    pub theta_c: f64,
    /// depth of its plane below the CG along n(theta_c) (m)
    pub rho: f64,
    /// horizontal offset of its centre at theta_c (m)
    pub u_c: f64,
    /// half length (m)
    pub b: f64,
    /// total stiffness (N/m)
    pub k: f64,
}

/// The elastic face contact at one state.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct FaceEval {
    /// vertical force (N)
    pub force: f64,
    /// horizontal offset of its line of action (m): dV/dtheta / force
    pub arm: f64,
    /// stored energy V (J)
    pub energy: f64,
    /// largest penetration over the face (m; negative when the face is off the target)
    pub e_max: f64,
    /// fraction of the face's length pressing on the target (0..1)
    pub fraction: f64,
}

impl Face {
    /// Force, line of action, stored energy and largest penetration at own angle `theta` and
    /// CG height `y`. With Delta = theta - theta_c the penetration along the face is
    /// e(w) = e_c + sin(Delta) w, e_c = rho cos(Delta) + u_c sin(Delta) - y; then
    /// F = (k/2b) int e_+ dw, V = (k/2b) int e_+^2 / 2 dw and
    /// dV/dtheta = h_c F + cos(Delta) (k/2b) int e_+ w dw, h_c = u_c cos(Delta) - rho sin(Delta)
    /// the centre's horizontal offset.
    pub fn eval(&self, theta: f64, y: f64) -> FaceEval {
        let (sd, cd) = (theta - self.theta_c).sin_cos();
        let e_c = self.rho * cd + self.u_c * sd - y;
        let h_c = self.u_c * cd - self.rho * sd;
        let beta = sd;
        let b = self.b;
        let e_max = e_c + beta.abs() * b;
        if e_max <= 0.0 {
            return FaceEval {
                force: 0.0,
                arm: h_c,
                energy: 0.0,
                e_max,
                fraction: 0.0,
            };
        }
        // active interval [w1, w2] where e > 0
        let (w1, w2) = if beta == 0.0 {
            (-b, b)
        } else {
            let w0 = -e_c / beta;
            if beta > 0.0 {
                (w0.max(-b), b)
            } else {
                (-b, w0.min(b))
            }
        };
        let dw = w2 - w1;
        let d2 = w2 * w2 - w1 * w1;
        let d3 = w2 * w2 * w2 - w1 * w1 * w1;
        let q = self.k / (2.0 * b);
        let i0 = e_c * dw + 0.5 * beta * d2;
        let i1 = 0.5 * e_c * d2 + beta * d3 / 3.0;
        let i2 = 0.5 * (e_c * e_c * dw + e_c * beta * d2 + beta * beta * d3 / 3.0);
        let force = (q * i0).max(0.0);
        let dvdth = h_c * force + cd * q * i1;
        FaceEval {
            force,
            arm: if force > 0.0 { dvdth / force } else { h_c },
            energy: (q * i2).max(0.0),
            e_max,
            fraction: (dw / (2.0 * b)).clamp(0.0, 1.0),
        }
    }

    /// The face left by crushing at own angle `theta` to virgin approach `d` with force `f`
    /// (static x z(0)), line of action `arm`, unloading stiffness `k`: the crush plane pushed
    /// out by the springback f/k, over the largest chord of the footprint centred on the line of
    /// action (at least 2e-4 of the support depth long).
    pub fn at_turn(view: &View<'_>, theta: f64, d: f64, f: f64, arm: f64, k: f64) -> Face {
        let (lo, hi) = view.extent(theta, d);
        // at least a ten-thousandth of the support depth (a length that scales with the package)
        let b = (arm - lo)
            .min(hi - arm)
            .max(1e-4 * view.support(theta).abs().max(1e-3));
        Face {
            theta_c: theta,
            rho: view.support(theta) - d + f / k,
            u_c: arm,
            b,
            k,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn face() -> Face {
        Face {
            theta_c: 0.2,
            rho: 1.5,
            u_c: 0.7,
            b: 0.3,
            k: 1e6,
        }
    }

    /// One point at (axial l, radial r) from the CG: S = p . n(theta), S' = p . t(theta).
    struct Point(f64, f64);
    impl LimiterModel for Point {
        fn support_depth(&self, th: f64) -> f64 {
            self.0 * th.sin() + self.1 * th.cos()
        }
        fn support_slope(&self, th: f64) -> f64 {
            self.0 * th.cos() - self.1 * th.sin()
        }
        fn contact_arm(&self, th: f64, _d: f64) -> f64 {
            self.support_slope(th)
        }
        fn static_force(&self, _th: f64, _d: f64) -> f64 {
            0.0
        }
        fn crush_split(&self, _th: f64, d: f64) -> (f64, f64) {
            (d, 0.0)
        }
        fn available_crush(&self, _th: f64) -> f64 {
            1.0
        }
        fn dynamic_factor(&self, _th: f64, _d: f64, _v: f64) -> f64 {
            1.0
        }
        fn unloading_stiffness(&self) -> f64 {
            1e6
        }
    }

    #[test]
    fn the_lowest_point_is_placed_on_a_face_at_another_angle_by_its_body_coordinates() {
        // a point limiter is its own lowest point at every angle: its depth along n(theta_c)
        // and its offset along t(theta_c) are its body coordinates, whatever the current angle
        let pt = Point(2.0, 0.5);
        let v = View { lim: &pt };
        for &tc in &[0.0f64, 0.3, 1.2] {
            let (n, t) = (
                2.0 * tc.sin() + 0.5 * tc.cos(),
                2.0 * tc.cos() - 0.5 * tc.sin(),
            );
            for &th in &[-1.0f64, 0.0, 0.4, 1.5] {
                assert!(
                    (v.support_point_depth(th, tc) - n).abs() < 1e-12,
                    "{th} {tc}"
                );
                assert!(
                    (v.support_point_offset(th, tc) - t).abs() < 1e-12,
                    "{th} {tc}"
                );
            }
        }
    }

    #[test]
    fn flat_face_is_a_spring_at_its_centre() {
        let f = face();
        let e = f.eval(0.2, 1.5 - 0.01);
        assert!((e.force - 1e4).abs() < 1e-6);
        assert!((e.arm - 0.7).abs() < 1e-12);
        assert!((e.energy - 0.5 * 1e6 * 1e-4).abs() < 1e-9);
        assert!(f.eval(0.2, 1.6).force == 0.0);
    }

    #[test]
    fn force_and_moment_are_the_gradient_of_the_energy() {
        let f = face();
        for &(th, y) in &[
            (0.2, 1.49),
            (0.25, 1.49),
            (0.15, 1.52),
            (0.21, 1.5001),
            (0.05, 1.4),
        ] {
            let e = f.eval(th, y);
            let h = 1e-7;
            let dvdy = (f.eval(th, y + h).energy - f.eval(th, y - h).energy) / (2.0 * h);
            let dvdt = (f.eval(th + h, y).energy - f.eval(th - h, y).energy) / (2.0 * h);
            assert!(
                (dvdy + e.force).abs() <= 1e-5 * e.force.max(1.0),
                "{th} {y}"
            );
            assert!(
                (dvdt - e.force * e.arm).abs() <= 1e-5 * (e.force * e.arm).abs().max(1.0),
                "{th} {y}: {dvdt} vs {}",
                e.force * e.arm
            );
        }
    }

    #[test]
    fn a_tilted_face_touches_at_its_low_edge() {
        let f = face();
        // tilted by 0.05 rad with the centre just at the target: half the face presses
        let y = 1.5 * 0.05f64.cos() + 0.7 * 0.05f64.sin();
        let e = f.eval(0.25, y);
        assert!(e.force > 0.0);
        // the pressed half is on the +w side: its line of action lies beyond the centre
        let h_c = 0.7 * 0.05f64.cos() - 1.5 * 0.05f64.sin();
        assert!(e.arm > h_c + 0.1 * 0.3, "{} vs {h_c}", e.arm);
    }
}
