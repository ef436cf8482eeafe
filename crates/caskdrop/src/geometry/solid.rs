//! Solids of revolution about the package axis, given by their meridian profile, and the two
//! queries the crush model needs of them: the support function (lowest point) and the exit of a
//! vertical column (the bottom surface height field).

use serde::Serialize;

/// Orientation of a limiter relative to the target, in the limiter's own frame.
///
/// Frame: s along the package axis, outward towards this limiter's end; the vertical plane through
/// the axis is the (s, z) plane; y is horizontal, normal to it. With own angle theta (rad, angle of
/// the axis with the target, positive when this end is the lower), the downward vertical is
/// d = (sin theta, 0, -cos theta) and the horizontal in-plane direction is
/// e_u = (cos theta, 0, sin theta), in (s, y, z) components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    /// sin(theta)
    pub sin: f64,
    /// cos(theta) (>= 0 for theta in [-90, 90] deg)
    pub cos: f64,
}

impl Orientation {
    /// Orientation for own angle `theta` (rad).
    pub fn new(theta: f64) -> Self {
        Orientation {
            sin: theta.sin(),
            cos: theta.cos(),
        }
    }
    /// Depth coordinate (along the downward vertical) of the meridian point (s, r) taken on the
    /// lowest side: s sin(theta) + r cos(theta).
    pub fn depth(&self, s: f64, r: f64) -> f64 {
        s * self.sin + r * self.cos
    }
    /// Body point (s, y, z) of the column (u, v) at depth t: s = u cos + t sin, z = u sin - t cos.
    pub fn point(&self, u: f64, v: f64, t: f64) -> (f64, f64, f64) {
        (u * self.cos + t * self.sin, v, u * self.sin - t * self.cos)
    }
}

/// A solid of revolution about the s axis: r <= R(s) for s0 <= s <= s1, with R piecewise linear
/// through the profile vertices (s_i, r_i). Consecutive vertices at the same s make a flat
/// (annular) face; the first and last vertices are joined to the axis by flat end faces.
/// Cylinders, cones, chamfers and flat faces are all such segments.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolidOfRevolution {
    /// profile vertices (s, r), s non-decreasing, r >= 0
    pub profile: Vec<(f64, f64)>,
}

/// Why a profile is not a valid solid of revolution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// fewer than two vertices
    #[error("a profile needs at least two [s, r] points, found {0}")]
    TooShort(usize),
    /// s decreases
    #[error("point {index}: s = {s:.4} m is less than the previous point's s = {prev:.4} m; s must not decrease along the profile")]
    Decreasing {
        /// index of the point
        index: usize,
        /// its s
        s: f64,
        /// previous s
        prev: f64,
    },
    /// negative radius
    #[error("point {index}: radius {r:.4} m is negative; expected r >= 0")]
    NegativeRadius {
        /// index of the point
        index: usize,
        /// its r
        r: f64,
    },
    /// zero length
    #[error("the profile has zero length along the axis (all points at s = {0:.4} m)")]
    ZeroLength(f64),
    /// zero radius everywhere
    #[error("the profile has zero radius everywhere")]
    ZeroRadius,
    /// not finite
    #[error("point {0} is not a finite number")]
    NotFinite(usize),
}

impl SolidOfRevolution {
    /// Build and check a solid from its profile.
    pub fn new(profile: Vec<(f64, f64)>) -> Result<Self, ProfileError> {
        if profile.len() < 2 {
            return Err(ProfileError::TooShort(profile.len()));
        }
        for (i, &(s, r)) in profile.iter().enumerate() {
            if !s.is_finite() || !r.is_finite() {
                return Err(ProfileError::NotFinite(i));
            }
            if r < 0.0 {
                return Err(ProfileError::NegativeRadius { index: i, r });
            }
            if i > 0 && s < profile[i - 1].0 {
                return Err(ProfileError::Decreasing {
                    index: i,
                    s,
                    prev: profile[i - 1].0,
                });
            }
        }
        let (s0, s1) = (profile[0].0, profile[profile.len() - 1].0);
        if s1 <= s0 {
            return Err(ProfileError::ZeroLength(s0));
        }
        if profile.iter().all(|&(_, r)| r == 0.0) {
            return Err(ProfileError::ZeroRadius);
        }
        Ok(SolidOfRevolution { profile })
    }

    /// A solid cylinder r <= radius, s0 <= s <= s1.
    pub fn cylinder(s0: f64, s1: f64, radius: f64) -> Result<Self, ProfileError> {
        Self::new(vec![(s0, radius), (s1, radius)])
    }

    /// The same solid with every profile segment cut into `pieces` equal parts (0 is taken as 1):
    /// more vertices, the same shape, since each new vertex lies on the segment it cuts (as a CAD
    /// export that writes a fine polyline gives). For cost and consistency checks.
    pub fn subdivided(&self, pieces: usize) -> SolidOfRevolution {
        let n = pieces.max(1);
        let mut profile = Vec::with_capacity((self.profile.len() - 1) * n + 1);
        profile.push(self.profile[0]);
        for w in self.profile.windows(2) {
            let ((sa, ra), (sb, rb)) = (w[0], w[1]);
            for k in 1..n {
                let f = k as f64 / n as f64;
                profile.push((sa + (sb - sa) * f, ra + (rb - ra) * f));
            }
            profile.push((sb, rb));
        }
        SolidOfRevolution { profile }
    }

    /// First and last s.
    pub fn s_range(&self) -> (f64, f64) {
        (self.profile[0].0, self.profile[self.profile.len() - 1].0)
    }

    /// Largest radius.
    pub fn max_radius(&self) -> f64 {
        self.profile.iter().map(|p| p.1).fold(0.0, f64::max)
    }

    /// Outer radius R(s) (the largest radius at s where faces make it ambiguous); None outside
    /// [s0, s1].
    pub fn radius_at(&self, s: f64) -> Option<f64> {
        let (s0, s1) = self.s_range();
        if s < s0 || s > s1 {
            return None;
        }
        let mut best: Option<f64> = None;
        for w in self.profile.windows(2) {
            let ((sa, ra), (sb, rb)) = (w[0], w[1]);
            if s < sa || s > sb {
                continue;
            }
            let r = if sb > sa {
                ra + (rb - ra) * (s - sa) / (sb - sa)
            } else {
                ra.max(rb)
            };
            best = Some(best.map_or(r, |b: f64| b.max(r)));
        }
        best
    }

    /// Whether the meridian point (s, r >= 0) is inside or on the solid.
    pub fn contains(&self, s: f64, r: f64) -> bool {
        self.radius_at(s).is_some_and(|big| r <= big)
    }

    /// Support function: the largest depth s sin(theta) + r cos(theta) over the solid, i.e. the
    /// depth of its lowest point (the solid includes both sides of the axis, so r enters with
    /// cos(theta) >= 0). The extreme lies at a profile vertex.
    pub fn support(&self, o: Orientation) -> f64 {
        self.profile
            .iter()
            .map(|&(s, r)| o.depth(s, r))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The profile vertex (s, r) that attains the support (the first, in profile order, within
    /// `tol` m of the maximum), with the last one: equal when the lowest point is a single
    /// vertex, different when a face (segment) is square to the target.
    pub fn support_points(&self, o: Orientation, tol: f64) -> ((f64, f64), (f64, f64)) {
        let best = self.support(o);
        let on: Vec<(f64, f64)> = self
            .profile
            .iter()
            .copied()
            .filter(|&(s, r)| o.depth(s, r) >= best - tol)
            .collect();
        (on[0], on[on.len() - 1])
    }

    /// The solid cut to s >= s_min (None if nothing is left).
    pub fn clipped_below(&self, s_min: f64) -> Option<Self> {
        let (s0, s1) = self.s_range();
        if s1 <= s_min {
            return None;
        }
        if s0 >= s_min {
            return Some(self.clone());
        }
        let mut out = Vec::new();
        let r_cut = self.radius_at(s_min).unwrap_or(0.0);
        out.push((s_min, r_cut));
        out.extend(self.profile.iter().copied().filter(|&(s, _)| s > s_min));
        SolidOfRevolution::new(out).ok()
    }

    /// Depth t of the lowest point of the solid on the vertical column through the target-plane
    /// point (u, v) (the largest t at which the column is in the solid), or None if the column
    /// misses it. Each cone or cylinder segment R = r_a + m (s - s_a) gives the quadratic
    ///
    /// ```text
    ///   (z0 + alpha t)^2 + v^2 = (beta + gamma t)^2,   z0 = u sin, alpha = -cos,
    ///   beta = r_a + m (u cos - s_a), gamma = m sin
    /// ```
    ///
    /// and each flat face s = s_f the plane t = (s_f - u cos) / sin; the exit is the largest root
    /// that lies on the segment.
    pub fn column_exit(&self, o: Orientation, u: f64, v: f64) -> Option<f64> {
        self.column_exit_surface(o, u, v).map(|(t, _)| t)
    }

    /// [`SolidOfRevolution::column_exit`] with the index of the surface it exits through
    /// (0: first end face, 1: last end face, 2 + i: profile segment i).
    pub fn column_exit_surface(&self, o: Orientation, u: f64, v: f64) -> Option<(f64, u32)> {
        let mut best = f64::NEG_INFINITY;
        let mut id = 0u32;
        let n = self.profile.len();
        let z0 = u * o.sin;
        let alpha = -o.cos;
        let eps = 1e-12 * (1.0 + self.max_radius() + self.s_range().1.abs());
        let face = |sf: f64, r_lo: f64, r_hi: f64| -> Option<f64> {
            if o.sin.abs() < 1e-15 {
                return None;
            }
            let t = (sf - u * o.cos) / o.sin;
            let z = z0 + alpha * t;
            let r = (z * z + v * v).sqrt();
            (r >= r_lo - eps && r <= r_hi + eps).then_some(t)
        };
        // end faces at the first and last vertex (from the axis to r_0 / r_last)
        for (k, (sf, hi)) in [self.profile[0], self.profile[n - 1]]
            .into_iter()
            .enumerate()
        {
            if let Some(t) = face(sf, 0.0, hi) {
                if t > best {
                    best = t;
                    id = k as u32;
                }
            }
        }
        for (k, w) in self.profile.windows(2).enumerate() {
            let ((sa, ra), (sb, rb)) = (w[0], w[1]);
            let sid = 2 + k as u32;
            if sb <= sa {
                if let Some(t) = face(sa, ra.min(rb), ra.max(rb)) {
                    if t > best {
                        best = t;
                        id = sid;
                    }
                }
                continue;
            }
            let m = (rb - ra) / (sb - sa);
            let beta = ra + m * (u * o.cos - sa);
            let gamma = m * o.sin;
            let qa = alpha * alpha - gamma * gamma;
            let qb = 2.0 * (z0 * alpha - beta * gamma);
            let qc = z0 * z0 + v * v - beta * beta;
            for t in quadratic_roots(qa, qb, qc).into_iter().flatten() {
                let s = u * o.cos + t * o.sin;
                if s >= sa - eps && s <= sb + eps && beta + gamma * t >= -eps && t > best {
                    best = t;
                    id = sid;
                }
            }
        }
        best.is_finite().then_some((best, id))
    }
}

/// Real roots of a t^2 + b t + c = 0 (numerically stable form), also for a = 0.
fn quadratic_roots(a: f64, b: f64, c: f64) -> [Option<f64>; 2] {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return [None, None];
    }
    if a.abs() <= 1e-14 * scale {
        if b == 0.0 {
            return [None, None];
        }
        return [Some(-c / b), None];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        // grazing: accept a double root when the discriminant is round-off
        if disc > -1e-12 * b * b {
            return [Some(-b / (2.0 * a)), None];
        }
        return [None, None];
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return [Some(0.0), None];
    }
    [Some(q / a), Some(c / q)]
}

/// Union of solids of revolution sharing the axis (the rigid backbone and overpack).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigidCore {
    /// the parts
    pub parts: Vec<SolidOfRevolution>,
}

impl RigidCore {
    /// Support (lowest point depth) of the union.
    pub fn support(&self, o: Orientation) -> f64 {
        self.parts
            .iter()
            .map(|p| p.support(o))
            .fold(f64::NEG_INFINITY, f64::max)
    }
    /// Column exit of the union: the largest exit of its parts.
    pub fn column_exit(&self, o: Orientation, u: f64, v: f64) -> Option<f64> {
        self.column_exit_surface(o, u, v).map(|(t, _)| t)
    }
    /// Column exit of the union with a surface id (part index * 1024 + surface of the part).
    pub fn column_exit_surface(&self, o: Orientation, u: f64, v: f64) -> Option<(f64, u32)> {
        let mut best: Option<(f64, u32)> = None;
        for (i, p) in self.parts.iter().enumerate() {
            if let Some((t, id)) = p.column_exit_surface(o, u, v) {
                if best.is_none_or(|(b, _)| t > b) {
                    best = Some((t, i as u32 * 1024 + id));
                }
            }
        }
        best
    }
    /// Whether the meridian point is in any part.
    pub fn contains(&self, s: f64, r: f64) -> bool {
        self.parts.iter().any(|p| p.contains(s, r))
    }
    /// Outer radius of the union at s (None where no part is).
    pub fn radius_at(&self, s: f64) -> Option<f64> {
        self.parts
            .iter()
            .filter_map(|p| p.radius_at(s))
            .reduce(f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn cylinder_column_exit_side_and_end() {
        let c = SolidOfRevolution::cylinder(0.0, 2.0, 1.0).unwrap();
        // side drop: column at u = 1 (s = 1), v = 0.6: lowest point at z = -0.8, t = 0.8
        let side = Orientation::new(0.0);
        assert_relative_eq!(
            c.column_exit(side, 1.0, 0.6).unwrap(),
            0.8,
            max_relative = 1e-12
        );
        assert!(c.column_exit(side, 1.0, 1.1).is_none());
        assert!(c.column_exit(side, 2.5, 0.0).is_none());
        assert_relative_eq!(c.support(side), 1.0);
        // end drop: column at u (= z) = 0.3: exit through the end face s = 2 at t = 2
        let end = Orientation::new(std::f64::consts::FRAC_PI_2);
        assert_relative_eq!(
            c.column_exit(end, 0.3, 0.2).unwrap(),
            2.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(c.support(end), 2.0, max_relative = 1e-12);
    }

    #[test]
    fn oblique_exit_is_on_the_surface_and_lowest() {
        let env = SolidOfRevolution::new(vec![(0.0, 1.0), (1.5, 1.0), (1.8, 0.7)]).unwrap();
        let o = Orientation::new(30f64.to_radians());
        for &(u, v) in &[(1.0, 0.1), (1.3, 0.5), (0.5, 0.0), (1.6, 0.3)] {
            if let Some(t) = env.column_exit(o, u, v) {
                let (s, y, z) = o.point(u, v, t);
                let r = (y * y + z * z).sqrt();
                assert!(env.contains(s, r - 1e-9) || (s - 1.8).abs() < 1e-9);
                // a bit deeper is outside
                let (s2, y2, z2) = o.point(u, v, t + 1e-6);
                assert!(!env.contains(s2, (y2 * y2 + z2 * z2).sqrt()));
            }
        }
    }

    #[test]
    fn validation_errors() {
        assert!(matches!(
            SolidOfRevolution::new(vec![(0.0, 1.0)]),
            Err(ProfileError::TooShort(1))
        ));
        assert!(matches!(
            SolidOfRevolution::new(vec![(1.0, 1.0), (0.0, 1.0)]),
            Err(ProfileError::Decreasing { .. })
        ));
        assert!(matches!(
            SolidOfRevolution::new(vec![(0.0, -1.0), (1.0, 1.0)]),
            Err(ProfileError::NegativeRadius { .. })
        ));
    }

    #[test]
    fn clipping() {
        let c = SolidOfRevolution::cylinder(-1.0, 2.0, 1.0).unwrap();
        let k = c.clipped_below(0.5).unwrap();
        assert_eq!(k.s_range(), (0.5, 2.0));
        assert!(c.clipped_below(3.0).is_none());
    }
}

/// A solid prepared for many column queries at one orientation: the segment and face constants
/// that do not depend on the column are computed once ([`SolidOfRevolution::column_exit_surface`]
/// gives the same answers, slower).
#[derive(Debug, Clone)]
pub struct PreparedSolid {
    o: Orientation,
    inv_sin: f64,
    eps: f64,
    faces: Vec<(f64, f64, f64, u32)>,
    segs: Vec<PreparedSegment>,
}

#[derive(Debug, Clone, Copy)]
struct PreparedSegment {
    sa: f64,
    sb: f64,
    ra: f64,
    m: f64,
    gamma: f64,
    qa: f64,
    id: u32,
}

impl SolidOfRevolution {
    /// Prepare the solid for column queries at orientation `o`.
    pub fn prepare(&self, o: Orientation) -> PreparedSolid {
        let n = self.profile.len();
        let eps = 1e-12 * (1.0 + self.max_radius() + self.s_range().1.abs());
        let mut faces = vec![
            (self.profile[0].0, 0.0, self.profile[0].1, 0u32),
            (self.profile[n - 1].0, 0.0, self.profile[n - 1].1, 1u32),
        ];
        let mut segs = Vec::new();
        for (k, w) in self.profile.windows(2).enumerate() {
            let ((sa, ra), (sb, rb)) = (w[0], w[1]);
            let id = 2 + k as u32;
            if sb <= sa {
                faces.push((sa, ra.min(rb), ra.max(rb), id));
                continue;
            }
            let m = (rb - ra) / (sb - sa);
            let gamma = m * o.sin;
            segs.push(PreparedSegment {
                sa,
                sb,
                ra,
                m,
                gamma,
                qa: o.cos * o.cos - gamma * gamma,
                id,
            });
        }
        if o.sin.abs() < 1e-15 {
            faces.clear();
        }
        PreparedSolid {
            o,
            inv_sin: if o.sin.abs() < 1e-15 {
                0.0
            } else {
                1.0 / o.sin
            },
            eps,
            faces,
            segs,
        }
    }
}

impl PreparedSolid {
    /// Depth and surface id of the column's exit (see [`SolidOfRevolution::column_exit_surface`]).
    #[inline]
    pub fn exit(&self, u: f64, v: f64) -> Option<(f64, u32)> {
        let o = self.o;
        let (ucos, z0) = (u * o.cos, u * o.sin);
        let eps = self.eps;
        let v2 = v * v;
        let mut best = f64::NEG_INFINITY;
        let mut id = 0u32;
        for &(sf, lo, hi, fid) in &self.faces {
            let t = (sf - ucos) * self.inv_sin;
            if t <= best {
                continue;
            }
            let z = z0 - o.cos * t;
            let r = (z * z + v2).sqrt();
            if r >= lo - eps && r <= hi + eps {
                best = t;
                id = fid;
            }
        }
        for g in &self.segs {
            let beta = g.ra + g.m * (ucos - g.sa);
            let qb = 2.0 * (-z0 * o.cos - beta * g.gamma);
            let qc = z0 * z0 + v2 - beta * beta;
            for t in quadratic_roots(g.qa, qb, qc).into_iter().flatten() {
                if t <= best {
                    continue;
                }
                let s = ucos + t * o.sin;
                if s >= g.sa - eps && s <= g.sb + eps && beta + g.gamma * t >= -eps {
                    best = t;
                    id = g.id;
                }
            }
        }
        best.is_finite().then_some((best, id))
    }
}

/// A rigid core prepared for column queries at one orientation.
#[derive(Debug, Clone)]
pub struct PreparedCore {
    parts: Vec<PreparedSolid>,
}

impl RigidCore {
    /// Prepare every part for column queries at orientation `o`.
    pub fn prepare(&self, o: Orientation) -> PreparedCore {
        PreparedCore {
            parts: self.parts.iter().map(|p| p.prepare(o)).collect(),
        }
    }
}

impl PreparedCore {
    /// Exit of the union (see [`RigidCore::column_exit_surface`]).
    #[inline]
    pub fn exit(&self, u: f64, v: f64) -> Option<(f64, u32)> {
        let mut best: Option<(f64, u32)> = None;
        for (i, p) in self.parts.iter().enumerate() {
            if let Some((t, id)) = p.exit(u, v) {
                if best.is_none_or(|(b, _)| t > b) {
                    best = Some((t, i as u32 * 1024 + id));
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod prepared_tests {
    use super::*;

    #[test]
    fn prepared_queries_match_the_direct_ones() {
        let env =
            SolidOfRevolution::new(vec![(0.5, 1.0), (1.5, 1.0), (1.8, 0.7), (1.8, 0.2)]).unwrap();
        for th in [0.0f64, 10.0, 45.0, 67.5, 90.0, -20.0] {
            let o = Orientation::new(th.to_radians());
            let p = env.prepare(o);
            for i in 0..40 {
                for j in 0..20 {
                    let (u, v) = (-1.0 + 0.08 * i as f64, 0.06 * j as f64);
                    let a = env.column_exit_surface(o, u, v);
                    let b = p.exit(u, v);
                    match (a, b) {
                        (None, None) => {}
                        (Some((ta, ia)), Some((tb, ib))) => {
                            assert!(
                                (ta - tb).abs() < 1e-12,
                                "theta {th} u {u} v {v}: {ta} vs {tb}"
                            );
                            assert_eq!(ia, ib);
                        }
                        _ => panic!("theta {th} u {u} v {v}: {a:?} vs {b:?}"),
                    }
                }
            }
        }
    }
}
