//! What the dynamics needs to know of one impact limiter: the interface between the static
//! crush model (geometry + honeycomb, or a user-supplied F-d table) and the equations of motion.
//!
//! Conventions (planar motion in the vertical plane that holds the package axis):
//! * the limiter's *own angle* `theta` (rad) is the angle between the package axis and the target
//!   plane, positive when this limiter's end of the axis is the lower one (theta = pi/2: end drop
//!   on this limiter, 0: side drop, negative: this end is the higher one);
//! * `crush` (m) is the total approach of the target towards the backbone at this limiter,
//!   measured along the vertical from first contact (d = d_ext + d_int of paper section 4);
//! * forces are in newtons, the static resistance before any dynamic multiplier.

/// One impact limiter as seen by the equations of motion.
///
/// Implemented by the geometry-based crush table (static F-d curves over theta, paper section 4)
/// and by user-supplied tabulated curves; tests use closed-form doubles (linear spring, constant
/// force).
pub trait LimiterModel: Send + Sync {
    /// Depth of the limiter envelope's lowest point below the package CG, measured along the
    /// vertical, at own angle `theta` (the support function of the envelope: max over the envelope
    /// of x sin(theta) + r cos(theta), x measured outward along the axis from the CG).
    fn support_depth(&self, theta: f64) -> f64;

    /// Derivative d(support_depth)/d(theta) (m/rad): the horizontal offset of the lowest point
    /// from the CG, positive towards this limiter's end. It sets the approach rate
    /// d(crush)/dt = support_slope(theta) d(theta)/dt - d(Y_cg)/dt.
    ///
    /// The default is a central difference with step 1e-6 rad; override it when the geometry
    /// knows the support point.
    fn support_slope(&self, theta: f64) -> f64 {
        let h = 1e-6;
        (self.support_depth(theta + h) - self.support_depth(theta - h)) / (2.0 * h)
    }

    /// Horizontal distance from the CG to the centre of the contact footprint, measured along the
    /// horizontal projection of the axis, positive towards this limiter's end, at own angle
    /// `theta` and total crush `crush` (the moment arm of the contact force about the CG).
    fn contact_arm(&self, theta: f64, crush: f64) -> f64;

    /// Static resistance f(d) (N) at own angle `theta` and total crush `crush` (paper section 4,
    /// F = min(p1 A1, p2 A2) integrated over the crush history). Zero for crush <= 0.
    fn static_force(&self, theta: f64, crush: f64) -> f64;

    /// Split of a total crush into (external, internal) interface crush (m) at `theta`.
    fn crush_split(&self, theta: f64, crush: f64) -> (f64, f64);

    /// Available crush (m) at `theta`: the vertical distance from the envelope's lowest point to
    /// the backbone's lowest point. A crush that reaches it means the overpack hits the target.
    fn available_crush(&self, theta: f64) -> f64;

    /// Dynamic multiplier z (dimensionless, paper section 6) at `theta`, `crush` and local crush
    /// velocity `v` (m/s, positive when crushing): z = a + b v for the linear law.
    fn dynamic_factor(&self, theta: f64, crush: f64, v: f64) -> f64;

    /// Stiffness (N/m) of the elastic unloading/reloading line below the maximum crush
    /// (plastic memory: crush is permanent, unloading follows this line from the maximum).
    fn unloading_stiffness(&self) -> f64;

    /// Tangent df/dd (N/m) of the static curve at own angle `theta` and crush `crush`: the
    /// unloading line is never softer than it (a softer line would return more energy than the
    /// curve stored). The default is a central difference with step 1e-7 of the crush scale.
    fn force_tangent(&self, theta: f64, crush: f64) -> f64 {
        let h = 1e-7 * self.available_crush(theta).abs().max(1e-3);
        let lo = (crush - h).max(0.0);
        (self.static_force(theta, crush + h) - self.static_force(theta, lo)) / (crush + h - lo)
    }

    /// Horizontal extent (u_lo, u_hi) of the footprint at own angle `theta` and total crush
    /// `crush`, as horizontal offsets from the CG (m, positive towards this limiter's end), in
    /// the plane of motion: the chord of the crush plane through the limiter's section. The
    /// planar model makes the crushed face of this extent the elastic contact after a crush.
    ///
    /// The default is a point footprint at the lowest point.
    fn footprint_extent(&self, theta: f64, crush: f64) -> (f64, f64) {
        let _ = crush;
        let u = self.support_slope(theta);
        (u, u)
    }
}
