//! The lowest point of a solid of revolution in logarithmic time: the upper convex hull of its
//! meridian vertices, searched by bisection.
//!
//! The depth of the meridian point (s, r) below the limiter-frame origin at own angle theta is
//! s sin(theta) + r cos(theta), with cos(theta) >= 0 for theta in [-90, 90] deg, so the lowest
//! point of the solid (the support) is a vertex of the upper hull of its profile points (below
//! it only points that are never deepest: inside the hull, or lower at the same s). Along the
//! upper hull, s increasing, the edge directions turn clockwise, so the depth rises to its maximum
//! and then falls: the first edge along which it does not rise starts at the lowest vertex.

use super::solid::Orientation;

/// The upper convex hull of a set of meridian points (s, r), for support queries.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportHull {
    /// hull vertices, s strictly increasing
    vertices: Vec<(f64, f64)>,
}

impl SupportHull {
    /// The hull of `points` (any order). Non-finite points are ignored.
    pub fn new(points: impl IntoIterator<Item = (f64, f64)>) -> SupportHull {
        let mut pts: Vec<(f64, f64)> = points
            .into_iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        // by s, the largest r first: of several points at one s only the highest can be lowest
        pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)));
        pts.dedup_by(|later, first| later.0 == first.0);
        // a vertex within this distance of the chord of its neighbours is no corner (the
        // vertices of a polyline that cuts a segment into many are off it by round-off only)
        let size = pts
            .iter()
            .map(|p| p.0.abs().max(p.1.abs()))
            .fold(0.0, f64::max);
        let tol = 1e-12 * (1.0 + size);
        let mut hull: Vec<(f64, f64)> = Vec::with_capacity(pts.len());
        for p in pts {
            // drop the last vertex while it is not above the chord to p by more than tol
            while hull.len() >= 2 {
                let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
                let cross = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
                let chord = ((p.0 - a.0).powi(2) + (p.1 - a.1).powi(2)).sqrt();
                if cross >= -tol * chord {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(p);
        }
        SupportHull { vertices: hull }
    }

    /// The hull's vertices, s strictly increasing.
    pub fn vertices(&self) -> &[(f64, f64)] {
        &self.vertices
    }

    /// The lowest vertex at orientation `o` (the first along s when an edge is square to the
    /// target), or None for an empty hull.
    pub fn support_point(&self, o: Orientation) -> Option<(f64, f64)> {
        let h = &self.vertices;
        if h.is_empty() {
            return None;
        }
        let depth = |i: usize| o.depth(h[i].0, h[i].1);
        // first i whose edge to i + 1 does not go deeper (the last vertex if none)
        let (mut lo, mut hi) = (0usize, h.len() - 1);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if depth(mid + 1) <= depth(mid) {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        Some(h[lo])
    }

    /// Depth of the lowest point, s sin(theta) + r cos(theta) at the lowest vertex (minus
    /// infinity for an empty hull, like a maximum over nothing).
    pub fn support(&self, o: Orientation) -> f64 {
        self.support_point(o)
            .map_or(f64::NEG_INFINITY, |(s, r)| o.depth(s, r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::SolidOfRevolution;

    /// The first deepest profile vertex, by trying them all.
    fn brute(points: &[(f64, f64)], o: Orientation) -> (f64, (f64, f64)) {
        let mut best = (f64::NEG_INFINITY, (0.0, 0.0));
        for &(s, r) in points {
            let d = o.depth(s, r);
            if d > best.0 {
                best = (d, (s, r));
            }
        }
        best
    }

    #[test]
    fn hull_support_is_the_largest_depth_of_all_vertices() {
        let mut arc: Vec<(f64, f64)> = (0..=240)
            .map(|k| {
                let a = std::f64::consts::FRAC_PI_2 * k as f64 / 240.0;
                (2.0 + 0.5 * a.sin(), 1.0 + 0.5 * a.cos())
            })
            .collect();
        arc.insert(0, (0.0, 1.5));
        arc.push((2.5, 0.2));
        let profiles = [
            SolidOfRevolution::new(vec![(2.06, 1.63), (3.42, 1.63), (3.57, 1.27)])
                .unwrap()
                .subdivided(120)
                .profile,
            // a step up, a face, a dip (not convex)
            vec![
                (0.0, 0.5),
                (1.0, 0.5),
                (1.0, 1.0),
                (1.5, 0.8),
                (2.0, 1.1),
                (2.0, 0.0),
            ],
            arc,
        ];
        for pts in &profiles {
            let hull = SupportHull::new(pts.iter().copied());
            for i in 0..=360 {
                let th = (-90.0 + 0.5 * i as f64).to_radians();
                let o = Orientation::new(th);
                let (d, _) = brute(pts, o);
                let got = hull.support(o);
                // the hull drops vertices within 1e-12 of a chord
                assert!(
                    (got - d).abs() <= 2e-12 * (1.0 + d.abs()),
                    "theta {th}: {got} vs {d}"
                );
            }
        }
        assert_eq!(
            SupportHull::new([]).support(Orientation::new(0.3)),
            f64::NEG_INFINITY
        );
    }

    #[test]
    fn hull_of_a_subdivided_profile_is_its_corners() {
        let env = SolidOfRevolution::new(vec![(2.06, 1.63), (3.42, 1.63), (3.57, 1.27)]).unwrap();
        let fine = env.subdivided(120);
        let (a, b) = (
            SupportHull::new(env.profile.clone()),
            SupportHull::new(fine.profile),
        );
        assert_eq!(a.vertices(), b.vertices());
        assert_eq!(a.vertices().len(), 3);
        // side drop: the cylinder is square to the target; the first vertex along s
        assert_eq!(a.support_point(Orientation::new(0.0)), Some((2.06, 1.63)));
    }
}
