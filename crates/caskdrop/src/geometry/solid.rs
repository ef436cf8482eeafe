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
/// Cylinders, cones, chamfers and flat faces are all such segments. A solid has a length
/// (s0 < s1), except the flat disk of [`SolidOfRevolution::disk`].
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

    /// The flat disk s = `s`, r <= `radius`: a solid of zero length, profile [(s, 0), (s, R)]
    /// (one face). It is the rigid surface a limiter meets where a rigid part ends exactly at the
    /// limiter's first s (an end pad bolted to the overpack's end face): the support, the column
    /// queries (through its face) and `contains` (on the face) treat it as that face. Deck
    /// profiles must have a length ([`SolidOfRevolution::new`]); only this builds a disk.
    pub fn disk(s: f64, radius: f64) -> Result<Self, ProfileError> {
        if !s.is_finite() {
            return Err(ProfileError::NotFinite(0));
        }
        if !radius.is_finite() {
            return Err(ProfileError::NotFinite(1));
        }
        if radius < 0.0 {
            return Err(ProfileError::NegativeRadius {
                index: 1,
                r: radius,
            });
        }
        if radius == 0.0 {
            return Err(ProfileError::ZeroRadius);
        }
        Ok(SolidOfRevolution {
            profile: vec![(s, 0.0), (s, radius)],
        })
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
    #[inline]
    pub fn radius_at(&self, s: f64) -> Option<f64> {
        let (s0, s1) = self.s_range();
        if s < s0 || s > s1 {
            return None;
        }
        let mut best: Option<f64> = None;
        // the segments with sa <= s <= sb are consecutive (s does not decrease along the
        // profile): from the first that ends at or after s (found by bisection on a long
        // profile), while they start at or before s
        let first = if self.profile.len() > 8 {
            self.profile[1..].partition_point(|p| p.0 < s)
        } else {
            0
        };
        for w in self.profile[first..].windows(2) {
            let ((sa, ra), (sb, rb)) = (w[0], w[1]);
            if sa > s {
                break;
            }
            if sb < s {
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
    #[inline]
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

    /// [`SolidOfRevolution::column_exit`] with the id of the surface it exits through
    /// (0: first end face, 1: last end face, 2 + i: the surface that begins with profile segment
    /// i; see [`SolidOfRevolution::surface_ids`]). This is the reference: it tries every segment
    /// and face; `PreparedSolid::exit` gives the same answer in logarithmic time.
    pub fn column_exit_surface(&self, o: Orientation, u: f64, v: f64) -> Option<(f64, u32)> {
        let mut best = f64::NEG_INFINITY;
        let mut id = 0u32;
        let n = self.profile.len();
        let z0 = u * o.sin;
        let alpha = -o.cos;
        let eps = self.query_eps();
        let tol_r = RADIUS_TOL * self.length_scale();
        let ids = self.surface_ids();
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
            let sid = ids[k];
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
                let r_cone = beta + gamma * t;
                let z = z0 + alpha * t;
                if s >= sa - eps
                    && s <= sb + eps
                    && r_cone >= -eps
                    && on_cone(z * z + v * v, r_cone, tol_r)
                    && t > best
                {
                    best = t;
                    id = sid;
                }
            }
        }
        best.is_finite().then_some((best, id))
    }

    /// Tolerance (m) of the column queries on s and on the radius of a face.
    fn query_eps(&self) -> f64 {
        1e-12 * self.length_scale()
    }

    /// A length that sets the scale of the solid's round-off (m).
    fn length_scale(&self) -> f64 {
        1.0 + self.max_radius() + self.s_range().1.abs()
    }

    /// The surface id of each profile segment (segment i joins vertices i and i + 1): 2 plus the
    /// index of the first segment of its surface. Consecutive segments on one straight line
    /// (within 1e-9 of the solid's size, as a polyline that cuts one segment into many gives)
    /// are one surface, cones with cones and flat faces with flat faces: the height field is
    /// smooth across their joints, so the interpenetration integration treats them as one (no
    /// edge refinement, no node line at the joint). Ids 0 and 1 are the first and last end faces.
    pub fn surface_ids(&self) -> Vec<u32> {
        let tol = 1e-9 * self.length_scale();
        let mut ids = Vec::with_capacity(self.profile.len() - 1);
        // the run being extended: its first segment, its start vertex, whether it is a face
        let mut run: Option<(usize, (f64, f64), bool)> = None;
        for (k, w) in self.profile.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let face = b.0 <= a.0;
            match run {
                Some((first, start, f)) if f == face && on_line(start, a, b, tol) => {
                    ids.push(2 + first as u32)
                }
                _ => {
                    ids.push(2 + k as u32);
                    run = (a != b).then_some((k, a, face));
                }
            }
        }
        ids
    }

    /// The s of the profile's corners: its first and last vertex and every vertex where one
    /// surface ends and another begins ([`SolidOfRevolution::surface_ids`]); a vertex inside a
    /// straight run of segments is not a corner.
    pub fn corners_s(&self) -> Vec<f64> {
        let ids = self.surface_ids();
        let n = self.profile.len();
        let mut out = vec![self.profile[0].0];
        out.extend(
            (1..n - 1)
                .filter(|&k| ids[k - 1] != ids[k])
                .map(|k| self.profile[k].0),
        );
        out.push(self.profile[n - 1].0);
        out
    }
}

/// Relative tolerance on the radius at which a cone-segment root is accepted: the column must
/// meet the cone, r_column <= r_cone + RADIUS_TOL x size (a root of the quadratic accepted for a
/// round-off discriminant is otherwise not checked against the surface).
const RADIUS_TOL: f64 = 1e-9;

/// Whether a column point at squared distance `r2` from the axis lies on (not outside) a cone of
/// radius `r_cone` there, within `tol`.
#[inline]
fn on_cone(r2: f64, r_cone: f64, tol: f64) -> bool {
    let big = r_cone.max(0.0) + tol;
    r2 <= big * big
}

/// Whether `b` continues the straight line from `start` through `a`, beyond `a`: its distance
/// from that line is at most `tol` and it lies further along than `a`.
fn on_line(start: (f64, f64), a: (f64, f64), b: (f64, f64), tol: f64) -> bool {
    let (dx, dy) = (a.0 - start.0, a.1 - start.1);
    let (ex, ey) = (b.0 - start.0, b.1 - start.1);
    let len2 = dx * dx + dy * dy;
    len2 > 0.0 && (dx * ey - dy * ex).abs() <= tol * len2.sqrt() && dx * ex + dy * ey > len2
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
    /// Column exit of the union with a surface id (part index * 2^20 + surface id of the part).
    pub fn column_exit_surface(&self, o: Orientation, u: f64, v: f64) -> Option<(f64, u32)> {
        let mut best: Option<(f64, u32)> = None;
        for (i, p) in self.parts.iter().enumerate() {
            if let Some((t, id)) = p.column_exit_surface(o, u, v) {
                if best.is_none_or(|(b, _)| t > b) {
                    best = Some((t, ((i as u32) << 20) + id));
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
    fn a_disk_is_its_face() {
        let d = SolidOfRevolution::disk(2.0, 0.4).unwrap();
        assert_eq!(d.s_range(), (2.0, 2.0));
        assert_eq!(d.radius_at(2.0), Some(0.4));
        assert!(d.contains(2.0, 0.3) && !d.contains(2.0 + 1e-9, 0.3));
        // lowest point: the rim, s sin + r cos
        let o = Orientation::new(30f64.to_radians());
        assert_relative_eq!(d.support(o), 2.0 * 0.5 + 0.4 * o.cos, max_relative = 1e-15);
        // a column through the face exits on it (t = (s_f - u cos) / sin); edge-on, never
        for (u, v) in [(1.732, 0.1), (1.6, 0.0), (1.85, 0.2)] {
            let (t, _) = d.column_exit_surface(o, u, v).unwrap();
            let (s, y, z) = o.point(u, v, t);
            assert_relative_eq!(s, 2.0, max_relative = 1e-14);
            assert!((y * y + z * z).sqrt() <= 0.4);
            let (tp, _) = d.prepare(o).exit(u, v).unwrap();
            assert_relative_eq!(tp, t, max_relative = 1e-14);
        }
        assert!(d.column_exit_surface(o, 3.0, 0.0).is_none());
        assert!(d.prepare(Orientation::new(0.0)).exit(2.0, 0.1).is_none());
        assert!(SolidOfRevolution::disk(2.0, 0.0).is_err());
        assert!(SolidOfRevolution::disk(f64::NAN, 1.0).is_err());
    }

    #[test]
    fn clipping() {
        let c = SolidOfRevolution::cylinder(-1.0, 2.0, 1.0).unwrap();
        let k = c.clipped_below(0.5).unwrap();
        assert_eq!(k.s_range(), (0.5, 2.0));
        assert!(c.clipped_below(3.0).is_none());
    }
}

/// A solid prepared for many column queries at one orientation: the constants of each face and
/// segment that do not depend on the column are computed once, and the pieces are sorted along
/// the axis under a tree of bounding boxes (extent in s, largest radius) so that a query visits
/// O(log n) of the n pieces: a box is skipped when no point of it can be on the column (the
/// column's s and radius at depth t bound t) or deeper than the exit found so far. It gives the
/// same answers as [`SolidOfRevolution::column_exit_surface`], which tries every piece.
#[derive(Debug, Clone)]
pub struct PreparedSolid {
    o: Orientation,
    /// 1 / sin for the faces (0 when they are edge-on)
    inv_sin: f64,
    /// 1 / sin and 1 / cos for the boxes (0 where they vanish)
    inv_sin_all: f64,
    inv_cos: f64,
    eps: f64,
    tol_r: f64,
    /// margin of the boxes' bounds over the pieces' own tolerances (round-off of the bounds)
    margin: f64,
    pieces: Vec<Piece>,
    nodes: Vec<Node>,
}

/// One face or segment of a prepared solid, with its place in the reference query's order
/// (`rank`: among exits at exactly the same depth, the reference keeps the first it tried).
#[derive(Debug, Clone, Copy)]
struct Piece {
    shape: Shape,
    id: u32,
    rank: u32,
    s_lo: f64,
    s_hi: f64,
    /// largest radius at which the column can meet it (m), tolerances included
    r_hi: f64,
}

#[derive(Debug, Clone, Copy)]
enum Shape {
    /// flat face s = sf, lo <= r <= hi
    Face { sf: f64, lo: f64, hi: f64 },
    /// cone or cylinder segment R = ra + m (s - sa), sa < s < sb
    Cone {
        sa: f64,
        sb: f64,
        ra: f64,
        m: f64,
        gamma: f64,
        qa: f64,
    },
}

/// A box of the tree: the pieces `a..b` (a leaf) or the two child boxes `a` and `b`.
#[derive(Debug, Clone, Copy)]
struct Node {
    s_lo: f64,
    s_hi: f64,
    r_hi: f64,
    leaf: bool,
    a: u32,
    b: u32,
}

/// Pieces per leaf box.
const LEAF: usize = 4;

impl SolidOfRevolution {
    /// Prepare the solid for column queries at orientation `o`.
    pub fn prepare(&self, o: Orientation) -> PreparedSolid {
        let n = self.profile.len();
        let eps = self.query_eps();
        let scale = self.length_scale();
        let tol_r = RADIUS_TOL * scale;
        let ids = self.surface_ids();
        let edge_on = o.sin.abs() < 1e-15; // faces edge-on: never the exit
        let mut faces = Vec::new();
        let mut cones = Vec::new();
        let face = |sf: f64, lo: f64, hi: f64, id: u32| Piece {
            shape: Shape::Face { sf, lo, hi },
            id,
            rank: 0,
            s_lo: sf,
            s_hi: sf,
            r_hi: hi + eps,
        };
        if !edge_on {
            faces.push(face(self.profile[0].0, 0.0, self.profile[0].1, 0));
            faces.push(face(self.profile[n - 1].0, 0.0, self.profile[n - 1].1, 1));
        }
        for (k, w) in self.profile.windows(2).enumerate() {
            let ((sa, ra), (sb, rb)) = (w[0], w[1]);
            if sb <= sa {
                if !edge_on {
                    faces.push(face(sa, ra.min(rb), ra.max(rb), ids[k]));
                }
                continue;
            }
            let m = (rb - ra) / (sb - sa);
            let gamma = m * o.sin;
            cones.push(Piece {
                shape: Shape::Cone {
                    sa,
                    sb,
                    ra,
                    m,
                    gamma,
                    qa: o.cos * o.cos - gamma * gamma,
                },
                id: ids[k],
                rank: 0,
                s_lo: sa,
                s_hi: sb,
                // R on [sa - eps, sb + eps], and the acceptance tolerance on the radius
                r_hi: ra.max(rb) + m.abs() * eps + tol_r,
            });
        }
        // the reference tries the faces first, then the segments, each in profile order
        let mut pieces: Vec<Piece> = faces.into_iter().chain(cones).collect();
        for (i, p) in pieces.iter_mut().enumerate() {
            p.rank = i as u32;
        }
        pieces.sort_by(|x, y| x.s_lo.total_cmp(&y.s_lo).then(x.rank.cmp(&y.rank)));
        let mut nodes = Vec::new();
        if !pieces.is_empty() {
            build_node(&pieces, 0, pieces.len(), &mut nodes);
        }
        PreparedSolid {
            o,
            inv_sin: if edge_on { 0.0 } else { 1.0 / o.sin },
            inv_sin_all: if o.sin != 0.0 { 1.0 / o.sin } else { 0.0 },
            inv_cos: if o.cos > 0.0 { 1.0 / o.cos } else { 0.0 },
            eps,
            tol_r,
            margin: 1e-12 * scale,
            pieces,
            nodes,
        }
    }
}

/// Build the box over `pieces[a..b]` (and its children) and return its index in `nodes`.
fn build_node(pieces: &[Piece], a: usize, b: usize, nodes: &mut Vec<Node>) -> u32 {
    let here = nodes.len();
    let span = &pieces[a..b];
    nodes.push(Node {
        s_lo: span.iter().map(|p| p.s_lo).fold(f64::INFINITY, f64::min),
        s_hi: span
            .iter()
            .map(|p| p.s_hi)
            .fold(f64::NEG_INFINITY, f64::max),
        r_hi: span
            .iter()
            .map(|p| p.r_hi)
            .fold(f64::NEG_INFINITY, f64::max),
        leaf: true,
        a: a as u32,
        b: b as u32,
    });
    if b - a > LEAF {
        let mid = a + (b - a) / 2;
        let left = build_node(pieces, a, mid, nodes);
        let right = build_node(pieces, mid, b, nodes);
        nodes[here].leaf = false;
        nodes[here].a = left;
        nodes[here].b = right;
    }
    here as u32
}

/// The column (u, v) at one orientation, with the exit found so far.
struct Probe {
    ucos: f64,
    z0: f64,
    v2: f64,
    best: f64,
    rank: u32,
    id: u32,
}

impl Probe {
    /// Keep the exit at depth t of a piece if it is deeper than the best so far (or as deep and
    /// tried earlier by the reference).
    #[inline]
    fn offer(&mut self, t: f64, p: &Piece) {
        if t > self.best || (t == self.best && p.rank < self.rank) {
            self.best = t;
            self.rank = p.rank;
            self.id = p.id;
        }
    }
}

impl PreparedSolid {
    /// Depth and surface id of the column's exit (see [`SolidOfRevolution::column_exit_surface`]).
    #[inline]
    pub fn exit(&self, u: f64, v: f64) -> Option<(f64, u32)> {
        let o = self.o;
        let mut q = Probe {
            ucos: u * o.cos,
            z0: u * o.sin,
            v2: v * v,
            best: f64::NEG_INFINITY,
            rank: u32::MAX,
            id: 0,
        };
        if self.nodes.len() <= 1 {
            // a handful of pieces (one leaf): try them all, no box to check
            for p in &self.pieces {
                self.try_piece(p, &mut q);
            }
            return q.best.is_finite().then_some((q.best, q.id));
        }
        // depth-first, the deeper child first: with sin > 0 the depth grows with s. The stack
        // holds at most the tree's depth + 1 boxes: fewer than 2^32 pieces, depth below 32.
        let deeper_right = o.sin >= 0.0;
        let mut stack = [0u32; 40];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if !self.may_improve(node, &q) {
                continue;
            }
            if node.leaf {
                for p in &self.pieces[node.a as usize..node.b as usize] {
                    self.try_piece(p, &mut q);
                }
            } else {
                let (first, second) = if deeper_right {
                    (node.b, node.a)
                } else {
                    (node.a, node.b)
                };
                stack[top] = second;
                stack[top + 1] = first;
                top += 2;
            }
        }
        q.best.is_finite().then_some((q.best, q.id))
    }

    /// Whether some piece in the box can be met by the column at a depth t >= the best so far:
    /// the column's point at depth t must have s = u cos + t sin within the box's s range (an
    /// interval of t, cut at the best exit) and distance sqrt((u sin - t cos)^2 + v^2) from the
    /// axis at most the box's largest radius somewhere in it (the distance is least at
    /// t = u sin / cos, so the interval's point nearest to that decides).
    #[inline]
    fn may_improve(&self, node: &Node, q: &Probe) -> bool {
        let o = self.o;
        let r_hi = node.r_hi + self.margin;
        let w2 = r_hi * r_hi - q.v2;
        if w2 < 0.0 {
            return false;
        }
        // axial position: s_lo - eps <= u cos + t sin <= s_hi + eps
        let pad = self.eps + self.margin;
        let (a, b) = (node.s_lo - pad - q.ucos, node.s_hi + pad - q.ucos);
        let (lo, hi) = if o.sin > 0.0 {
            (a * self.inv_sin_all, b * self.inv_sin_all)
        } else if o.sin < 0.0 {
            (b * self.inv_sin_all, a * self.inv_sin_all)
        } else if a > 0.0 || b < 0.0 {
            return false;
        } else {
            (f64::NEG_INFINITY, f64::INFINITY)
        };
        // the bounds' own round-off, and no shallower than the best exit
        let slack = self.margin * (1.0 + hi.abs().min(1e300));
        let (lo, hi) = ((lo - slack).max(q.best), hi + slack);
        if lo > hi {
            return false;
        }
        // radius: |u sin - t cos| <= sqrt(w2) at the interval's point nearest u sin / cos
        let z = if o.cos > 0.0 {
            q.z0 - o.cos * (q.z0 * self.inv_cos).clamp(lo, hi)
        } else {
            q.z0
        };
        z * z <= w2
    }

    /// The reference's test of one piece, offering its exit to the probe.
    #[inline(always)]
    fn try_piece(&self, p: &Piece, q: &mut Probe) {
        let o = self.o;
        let eps = self.eps;
        match p.shape {
            Shape::Face { sf, lo, hi } => {
                let t = (sf - q.ucos) * self.inv_sin;
                if t < q.best {
                    return;
                }
                let z = q.z0 - o.cos * t;
                let r = (z * z + q.v2).sqrt();
                if r >= lo - eps && r <= hi + eps {
                    q.offer(t, p);
                }
            }
            Shape::Cone {
                sa,
                sb,
                ra,
                m,
                gamma,
                qa,
            } => {
                let beta = ra + m * (q.ucos - sa);
                let qb = 2.0 * (-q.z0 * o.cos - beta * gamma);
                let qc = q.z0 * q.z0 + q.v2 - beta * beta;
                for t in quadratic_roots(qa, qb, qc).into_iter().flatten() {
                    if t < q.best {
                        continue;
                    }
                    let s = q.ucos + t * o.sin;
                    let r_cone = beta + gamma * t;
                    if s >= sa - eps && s <= sb + eps && r_cone >= -eps {
                        let z = q.z0 - o.cos * t;
                        if on_cone(z * z + q.v2, r_cone, self.tol_r) {
                            q.offer(t, p);
                        }
                    }
                }
            }
        }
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
                    best = Some((t, ((i as u32) << 20) + id));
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

    /// Both queries over a grid of columns at several angles, including columns through the
    /// vertices' projections (ties between neighbouring pieces).
    fn assert_same_exits(env: &SolidOfRevolution) {
        let (s0, s1) = env.s_range();
        let rmax = env.max_radius();
        for th in [
            0.0f64, 3.0, 10.0, 22.5, 45.0, 67.5, 80.0, 89.0, 90.0, -20.0, -60.0, -89.0,
        ] {
            let o = Orientation::new(th.to_radians());
            let p = env.prepare(o);
            let (ulo, uhi) = (
                s0 * o.cos - rmax * o.sin.abs() - 0.1,
                s1 * o.cos + rmax * o.sin.abs() + 0.1,
            );
            let mut us: Vec<f64> = (0..=97)
                .map(|i| ulo + (uhi - ulo) * i as f64 / 97.0)
                .collect();
            us.extend(env.profile.iter().map(|q| q.0 * o.cos));
            for &u in &us {
                for j in 0..=23 {
                    let v = 1.05 * rmax * j as f64 / 23.0;
                    let a = env.column_exit_surface(o, u, v);
                    let b = p.exit(u, v);
                    match (a, b) {
                        (None, None) => {}
                        (Some((ta, ia)), Some((tb, ib))) => {
                            assert!(
                                (ta - tb).abs() < 1e-12,
                                "theta {th} u {u} v {v}: {ta} vs {tb}"
                            );
                            assert_eq!(ia, ib, "theta {th} u {u} v {v}");
                        }
                        _ => panic!("theta {th} u {u} v {v}: {a:?} vs {b:?}"),
                    }
                }
            }
        }
    }

    #[test]
    fn the_tree_of_boxes_finds_the_reference_exit_on_fine_profiles() {
        // a cylinder with chamfer and a face, cut into 60 pieces a segment
        let env = SolidOfRevolution::new(vec![(0.5, 1.0), (1.5, 1.0), (1.8, 0.7), (1.8, 0.2)])
            .unwrap()
            .subdivided(60);
        assert_same_exits(&env);
        // a genuinely curved profile: a quarter circle of 200 chords (no two collinear), a step
        // down and a cone to a point on the axis
        let mut pts: Vec<(f64, f64)> = (0..=200)
            .map(|k| {
                let a = std::f64::consts::FRAC_PI_2 * k as f64 / 200.0;
                (1.0 + 0.4 * a.sin(), 0.6 + 0.4 * a.cos())
            })
            .collect();
        pts.insert(0, (0.0, 1.0));
        pts.extend([(1.4, 0.3), (1.7, 0.0)]);
        assert_same_exits(&SolidOfRevolution::new(pts).unwrap());
    }

    #[test]
    fn collinear_pieces_are_one_surface() {
        let env =
            SolidOfRevolution::new(vec![(0.5, 1.0), (1.5, 1.0), (1.8, 0.7), (1.8, 0.2)]).unwrap();
        let fine = env.subdivided(5);
        assert_eq!(env.surface_ids(), vec![2, 3, 4]);
        // segments 0..5 on the cylinder, 5..10 on the chamfer, then the face
        let ids = fine.surface_ids();
        assert_eq!(&ids[..5], &[2; 5]);
        assert_eq!(&ids[5..10], &[7; 5]);
        assert_eq!(&ids[10..], &[12; 5]);
        assert_eq!(env.corners_s(), fine.corners_s());
        // a kink of 1e-6 rad is a corner
        let kinked =
            SolidOfRevolution::new(vec![(0.0, 1.0), (1.0, 1.0), (2.0, 1.0 + 1e-6)]).unwrap();
        assert_eq!(kinked.surface_ids(), vec![2, 3]);
        assert_eq!(kinked.corners_s(), vec![0.0, 1.0, 2.0]);
    }

    #[test]
    fn radius_by_search_is_the_largest_at_faces() {
        let env = SolidOfRevolution::new(vec![(0.0, 1.0), (1.0, 1.0), (1.0, 0.5), (2.0, 0.5)])
            .unwrap()
            .subdivided(3);
        assert_eq!(env.radius_at(1.0), Some(1.0));
        assert_eq!(env.radius_at(0.5), Some(1.0));
        assert!((env.radius_at(1.5).unwrap() - 0.5).abs() < 1e-15);
        assert_eq!(env.radius_at(2.0), Some(0.5));
        assert_eq!(env.radius_at(2.0 + 1e-12), None);
        assert_eq!(env.radius_at(-1e-12), None);
    }
}
