//! Interpenetration areas (paper section 4): the area of the external interface (target into
//! the limiter envelope) and of the internal interface (rigid backbone and overpack into the
//! honeycomb) as functions of approach, split by honeycomb zone.
//!
//! Method. For a solid seen from below, the footprint at approach d is the set of target-plane
//! points (u, v) whose vertical column meets the solid's bottom surface within d of its lowest
//! point: A(d) = |{(u, v) : h(u, v) <= d}| with h the bottom-surface height field. For a solid of
//! revolution h is non-decreasing in |v| (the set of the column inside the solid shrinks as the
//! column moves off the axis plane), so each strip of constant u is sampled at nodes in v until h
//! passes the largest approach of interest. The strip's measure {v : h <= d} is integrated exactly
//! for the piecewise-linear interpolant of h in v (each half-interval is a linear ramp in d), the
//! strips are summed by the midpoint rule in u, and every ramp is accumulated onto the d grid at
//! once through its first and second differences, so the whole curve A(d) costs one pass over the
//! columns.

use super::solid::{Orientation, RigidCore, SolidOfRevolution};
use super::zones::{CellDirection, ZoneMap};

/// Resolution of the interpenetration computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// number of cells along the footprint's length (u)
    pub strips: usize,
    /// number of cells across the half-width (v in [0, R_max])
    pub nodes_v: usize,
    /// how many times a cell that straddles an edge is subdivided 2 x 2
    pub edge_depth: u32,
    /// bisection steps locating an edge on a mid-line
    pub edge_iterations: u32,
}

impl Default for Resolution {
    fn default() -> Self {
        Resolution {
            strips: 160,
            nodes_v: 80,
            edge_depth: 2,
            edge_iterations: 6,
        }
    }
}

impl Resolution {
    /// Twice as fine in both directions (for convergence checks).
    pub fn refined(self) -> Self {
        Resolution {
            strips: self.strips * 2,
            nodes_v: self.nodes_v * 2,
            ..self
        }
    }
}

/// Area tables of one interface on the approach grid d_k = k delta, k = 0..=n.
#[derive(Debug, Clone, PartialEq)]
pub struct InterfaceAreas {
    /// grid step delta (m)
    pub delta: f64,
    /// geometric area per zone per node, area\[zone\]\[k\] (m^2)
    pub area: Vec<Vec<f64>>,
    /// off-axis-weighted area per zone per node: sum of k_c dA over the footprint (m^2), where
    /// k_c is the off-axis strength factor of the column
    pub weighted: Vec<Vec<f64>>,
    /// first moment about u = 0 of the off-axis-weighted footprint per zone: sum of k_c u dA
    /// (m^3), moment\[zone\]\[k\]; with the zones' crush strengths it gives the force centroid
    pub moment: Vec<Vec<f64>>,
}

impl InterfaceAreas {
    fn zeros(zones: usize, nodes: usize, delta: f64) -> Self {
        InterfaceAreas {
            delta,
            area: vec![vec![0.0; nodes]; zones],
            weighted: vec![vec![0.0; nodes]; zones],
            moment: vec![vec![0.0; nodes]; zones],
        }
    }
    /// Total geometric area at node k.
    pub fn total_area(&self, k: usize) -> f64 {
        self.area.iter().map(|a| a[k]).sum()
    }
    /// u of the force centroid of the footprint at node k for zone crush strengths `p` (Pa):
    /// u_c = sum_z p_z M_z / sum_z p_z W_z (0 where the footprint is empty).
    pub fn centroid_u(&self, k: usize, p: &[f64]) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for (z, pz) in p.iter().enumerate() {
            num += pz * self.moment[z][k];
            den += pz * self.weighted[z][k];
        }
        if den > 0.0 {
            num / den
        } else {
            0.0
        }
    }
}

/// Accumulator of truncated powers c (d - a)_+^n, n = 0, 1, 2, on the grid d_k = k delta,
/// exact at the nodes: with b the first node at or after a and e = d_b - a,
/// (d_k - a)^2 = e^2 + 2 e (k - b) delta + (k - b)^2 delta^2 for k >= b, so each term is three
/// deposits at node b and three running sums recover all values in one pass. It holds several
/// channels (zone areas, weighted areas, moments) side by side, so that a knot's node and offset
/// are computed once for all of them.
struct PowGrid {
    delta: f64,
    nodes: usize,
    channels: usize,
    c0: Vec<f64>,
    c1: Vec<f64>,
    c2: Vec<f64>,
}

/// Weights of one deposit per channel: (channel, weight).
type Weights = [(usize, f64); 3];

impl PowGrid {
    fn new(nodes: usize, channels: usize, delta: f64) -> Self {
        PowGrid {
            delta,
            nodes,
            channels,
            c0: vec![0.0; nodes * channels],
            c1: vec![0.0; nodes * channels],
            c2: vec![0.0; nodes * channels],
        }
    }
    /// First node index with d_k >= a (clamped at 0), or None beyond the grid.
    #[inline]
    fn first_node(&self, a: f64) -> Option<usize> {
        let x = a / self.delta;
        let b = if x <= 0.0 {
            0
        } else {
            let b = x as usize;
            if (b as f64) < x {
                b + 1
            } else {
                b
            }
        };
        (b < self.nodes).then_some(b)
    }
    /// c (d - a)_+^0 (a step), times each channel's weight.
    fn step(&mut self, a: f64, c: f64, ws: &Weights) {
        if let Some(b) = self.first_node(a) {
            let i = b * self.channels;
            for &(ch, w) in ws {
                self.c0[i + ch] += c * w;
            }
        }
    }
    /// c (d - a)_+ (a ramp), times each channel's weight.
    fn ramp(&mut self, a: f64, c: f64, ws: &Weights) {
        if let Some(b) = self.first_node(a) {
            let e = b as f64 * self.delta - a;
            let (k0, k1) = (c * e, c * self.delta);
            let i = b * self.channels;
            for &(ch, w) in ws {
                self.c0[i + ch] += k0 * w;
                self.c1[i + ch] += k1 * w;
            }
        }
    }
    /// c (d - a)_+^2, times each channel's weight.
    fn quad(&mut self, a: f64, c: f64, ws: &Weights) {
        if let Some(b) = self.first_node(a) {
            let e = b as f64 * self.delta - a;
            let (k0, k1, k2) = (
                c * e * e,
                2.0 * c * e * self.delta,
                c * self.delta * self.delta,
            );
            let i = b * self.channels;
            for &(ch, w) in ws {
                self.c0[i + ch] += k0 * w;
                self.c1[i + ch] += k1 * w;
                self.c2[i + ch] += k2 * w;
            }
        }
    }
    /// Weights spread as a linear ramp from 0 at d = lo to full at d = hi (the measure of a
    /// segment on which h is linear from lo to hi).
    fn linear(&mut self, lo: f64, hi: f64, ws: &Weights) {
        let h = hi - lo;
        if h <= 1e-9 * self.delta {
            self.step(lo, 1.0, ws);
        } else {
            self.ramp(lo, 1.0 / h, ws);
            self.ramp(hi, -1.0 / h, ws);
        }
    }
    /// Weights times the fraction of a triangle on which the linear h is <= d, vertices at
    /// heights h1 <= h2 <= h3 (sorted here): a piecewise quadratic in d,
    /// F = [(d-h1)_+^2 / (a H) - (d-h2)_+^2 H / (a b H) + (d-h3)_+^2 / (b H)], a = h2 - h1,
    /// b = h3 - h2, H = a + b, with its limits when a or b vanish.
    fn triangle(&mut self, mut h: [f64; 3], ws: &Weights) {
        if h[0] > h[1] {
            h.swap(0, 1);
        }
        if h[1] > h[2] {
            h.swap(1, 2);
        }
        if h[0] > h[1] {
            h.swap(0, 1);
        }
        let [h1, h2, h3] = h;
        let big = h3 - h1;
        if big <= 1e-9 * self.delta {
            self.step(h1, 1.0, ws);
            return;
        }
        let (a, b) = (h2 - h1, h3 - h2);
        let tiny = 1e-4 * big;
        if a <= tiny {
            self.ramp(h1, 2.0 / big, ws);
            self.quad(h1, -1.0 / (big * big), ws);
            self.quad(h3, 1.0 / (big * big), ws);
        } else if b <= tiny {
            self.quad(h1, 1.0 / (big * big), ws);
            self.quad(h3, -1.0 / (big * big), ws);
            self.ramp(h3, -2.0 / big, ws);
        } else {
            self.quad(h1, 1.0 / (a * big), ws);
            self.quad(h2, -1.0 / (a * b), ws);
            self.quad(h3, 1.0 / (b * big), ws);
        }
    }
    /// Values of channel `ch` at the nodes.
    fn values(&self, ch: usize) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.nodes);
        // running sums: p0 = sum c0, p1 = sum c1, lin = sum c1 (k - b), p2 = sum c2,
        // l2 = sum c2 (k - b), q2 = sum c2 (k - b)^2
        let (mut p0, mut p1, mut lin, mut p2, mut l2, mut q2) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for k in 0..self.nodes {
            if k > 0 {
                lin += p1;
                q2 += 2.0 * l2 + p2;
                l2 += p2;
            }
            let i = k * self.channels + ch;
            p0 += self.c0[i];
            p1 += self.c1[i];
            p2 += self.c2[i];
            out.push(p0 + lin + q2);
        }
        out
    }
}

/// Accumulators for one interface: per zone area, weighted area and moment, as channels z,
/// nz + z and 2 nz + z of one grid.
struct Accum {
    zones: usize,
    grid: PowGrid,
}

/// What one piece of footprint carries, per unit of its measure.
#[derive(Clone, Copy)]
struct Carried {
    zone: usize,
    factor: f64,
    u: f64,
}

impl Accum {
    fn new(zones: usize, nodes: usize, delta: f64) -> Self {
        Accum {
            zones,
            grid: PowGrid::new(nodes, 3 * zones.max(1), delta),
        }
    }
    fn weights(&self, c: Carried, da: f64) -> Weights {
        let nz = self.zones;
        let fw = da * c.factor;
        [(c.zone, da), (nz + c.zone, fw), (2 * nz + c.zone, fw * c.u)]
    }
    fn segment(&mut self, lo: f64, hi: f64, da: f64, col: &Column, u: f64) {
        let Some(zone) = col.zone else { return };
        let ws = self.weights(
            Carried {
                zone,
                factor: col.factor,
                u,
            },
            da,
        );
        self.grid.linear(lo, hi, &ws);
    }
    fn triangle(&mut self, cols: [&Column; 3], us: [f64; 3], da: f64) {
        let Some(zone) = cols[0].zone else { return };
        let ws = self.weights(
            Carried {
                zone,
                factor: (cols[0].factor + cols[1].factor + cols[2].factor) / 3.0,
                u: (us[0] + us[1] + us[2]) / 3.0,
            },
            da,
        );
        self.grid.triangle([cols[0].h, cols[1].h, cols[2].h], &ws);
    }
    fn finish(self, delta: f64) -> InterfaceAreas {
        let nz = self.zones;
        let mut out = InterfaceAreas::zeros(nz, self.grid.nodes, delta);
        out.area = (0..nz).map(|z| self.grid.values(z)).collect();
        out.weighted = (0..nz).map(|z| self.grid.values(nz + z)).collect();
        out.moment = (0..nz).map(|z| self.grid.values(2 * nz + z)).collect();
        out
    }
}

/// One sampled column: height above the lowest point (m, infinite when the column misses or has
/// no honeycomb at the interface), zone of the honeycomb at the interface and its strength factor.
#[derive(Debug, Clone, Copy)]
struct Column {
    h: f64,
    /// geometric height, also for columns without honeycomb at the interface (for the scan)
    geo: f64,
    zone: Option<usize>,
    factor: f64,
    /// surface and zone identity: the height field is smooth between columns of equal id
    id: u64,
}

const MISS: Column = Column {
    h: f64::INFINITY,
    geo: f64::INFINITY,
    zone: None,
    factor: 0.0,
    id: u64::MAX,
};

/// Which interface a height field describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Interface {
    External,
    Internal,
}

/// The external and internal interpenetration areas of one limiter at one orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct Interpenetration {
    /// target into the limiter envelope
    pub external: InterfaceAreas,
    /// backbone and overpack into the honeycomb
    pub internal: InterfaceAreas,
    /// depth of the envelope's lowest point (m, in the limiter frame)
    pub envelope_support: f64,
    /// depth of the rigid core's lowest point over honeycomb (m)
    pub core_support: f64,
}

impl Interpenetration {
    /// Available crush: envelope lowest point to backbone lowest point along the vertical.
    pub fn available_crush(&self) -> f64 {
        self.envelope_support - self.core_support
    }
}

/// Compute both interfaces' area tables at orientation `o` on the grid d_k = k delta,
/// k = 0..=nodes-1. Each column's area is weighted by `strength(zone, cos_phi)`, the strength
/// factor of the honeycomb of zone `zone` loaded at angle phi to its cells (phi between the
/// vertical and the cells' direction, found here from the zone's [`CellDirection`]); the law
/// itself is the material's (`crate::material`'s off-axis law), which geometry does not know.
#[allow(clippy::too_many_arguments)]
pub fn interpenetration(
    envelope: &SolidOfRevolution,
    core: &RigidCore,
    zones: &ZoneMap,
    o: Orientation,
    delta: f64,
    nodes: usize,
    res: Resolution,
    strength: &dyn Fn(usize, f64) -> f64,
) -> Interpenetration {
    let env_support = envelope.support(o);
    let core_support = core.support(o);
    let d_max = delta * (nodes - 1) as f64;
    let scale = envelope.max_radius().max(1e-9);
    let inward = 1e-7 * scale;
    let r_max = envelope.max_radius();

    let env_prep = envelope.prepare(o);
    let core_prep = core.prepare(o);
    let mut breaks: Vec<f64> = envelope.corners_s().iter().map(|s| s * o.cos).collect();
    for part in &core.parts {
        breaks.extend(part.corners_s().iter().map(|s| s * o.cos));
    }
    for z in &zones.zones {
        for g in &z.regions {
            breaks.extend(
                [g.s_min, g.s_max]
                    .iter()
                    .filter(|s| s.is_finite())
                    .map(|s| s * o.cos),
            );
        }
    }
    // a column of each interface: the exit of its solid, the honeycomb just inside the envelope
    // (external) or just below the core (internal), classified
    let column = |side: Interface, u: f64, v: f64| {
        let (hit, support, step) = match side {
            Interface::External => (env_prep.exit(u, v), env_support, -inward),
            Interface::Internal => (core_prep.exit(u, v), core_support, inward),
        };
        let Some((t, sid)) = hit else {
            return MISS;
        };
        let (s, y, z) = o.point(u, v, t + step);
        let c = classify(
            zones,
            core,
            envelope,
            o,
            s,
            y,
            z,
            support - t,
            side,
            strength,
        );
        Column {
            id: with_surface(c.id, sid),
            ..c
        }
    };
    let areas = |side: Interface| {
        height_field_areas(
            envelope,
            &breaks,
            res,
            o,
            d_max,
            zones.len(),
            nodes,
            delta,
            |u, v| column(side, u, v),
            r_max,
        )
    };
    let external = areas(Interface::External);
    let internal = areas(Interface::Internal);
    Interpenetration {
        external,
        internal,
        envelope_support: env_support,
        core_support,
    }
}

/// Zone and off-axis factor (`strength(zone, cos_phi)`) of the honeycomb at body point
/// (s, y, z) next to an interface.
#[allow(clippy::too_many_arguments)]
fn classify(
    zones: &ZoneMap,
    core: &RigidCore,
    envelope: &SolidOfRevolution,
    o: Orientation,
    s: f64,
    y: f64,
    z: f64,
    h: f64,
    side: Interface,
    strength: &dyn Fn(usize, f64) -> f64,
) -> Column {
    let r = (y * y + z * z).sqrt();
    let none = Column {
        geo: h,
        id: u64::MAX - 1,
        ..MISS
    };
    if side == Interface::Internal && !envelope.contains(s, r) {
        return none; // no honeycomb between this part of the core and the target
    }
    if core.contains(s, r) && side == Interface::External {
        return none;
    }
    match zones.zone_at(s, r) {
        Some(zi) => {
            let zone = &zones.zones[zi];
            // cosine of the angle between the vertical and the cells
            let cos_phi = match zone.cells {
                CellDirection::Axial => o.sin.abs(),
                CellDirection::Radial => {
                    if r > 0.0 {
                        (o.cos * z / r).abs()
                    } else {
                        o.cos
                    }
                }
                CellDirection::CrossCore => 1.0,
            };
            Column {
                h: h.max(0.0),
                geo: h,
                zone: Some(zi),
                factor: strength(zi, cos_phi),
                id: zi as u64,
            }
        }
        None => none,
    }
}

/// Combine a zone id with a surface id.
fn with_surface(zone_id: u64, surface: u32) -> u64 {
    if zone_id >= u64::MAX - 1 {
        zone_id ^ ((surface as u64) << 20)
    } else {
        zone_id | ((surface as u64) << 20)
    }
}

/// Sample a height field on a grid of nodes (u_i, v_j), v_j graded (see the code) and integrate the measure of
/// {h <= d} for every d at once.
///
/// * A cell whose four nodes exit through the same surface into the same zone is split into two
///   triangles on which h is taken linear; each adds its exact piecewise-quadratic area fraction
///   ([`PowGrid::triangle`]), so inclined faces and smooth curvature are integrated to second
///   order in the cell size.
/// * A cell that straddles an edge (a step of the backbone, an edge of the envelope, a zone
///   boundary, the silhouette) is subdivided 2 x 2 up to `edge_depth` times; the cells still
///   mixed at the bottom are integrated along their mid-line in u, with the edge located by
///   bisection in v, so that steps in h are not smeared into ramps.
///
/// Each u-line is sampled in v until h passes d_max (h is non-decreasing in |v| for a solid of
/// revolution). Node lines are placed at the projections s_i cos(theta) of the profiles' corners
/// (`breaks`; a vertex inside a straight run of segments is no corner), where the footprint has
/// straight edges in a side drop.
#[allow(clippy::too_many_arguments)]
fn height_field_areas(
    bounds_solid: &SolidOfRevolution,
    breaks: &[f64],
    res: Resolution,
    o: Orientation,
    d_max: f64,
    zones: usize,
    nodes: usize,
    delta: f64,
    column: impl Fn(f64, f64) -> Column,
    r_max: f64,
) -> InterfaceAreas {
    let (u_lo, u_hi) = u_extent(bounds_solid, o);
    // node v_j = R (t + t^2) / 2, t = j / n: half the uniform spacing at the symmetry plane,
    // where side-drop footprints start and h curves most, 1.5 times it at the rim
    let nv = res.nodes_v as f64;
    let vj = |j: usize| {
        let t = j as f64 / nv;
        0.5 * r_max * (t + t * t)
    };
    let us = node_lines(u_lo, u_hi, breaks, res.strips);
    let mut acc = Accum::new(zones, nodes, delta);
    let scan = |u: f64| -> Vec<Column> {
        let mut line = Vec::with_capacity(res.nodes_v + 1);
        for j in 0..=res.nodes_v {
            let c = column(u, vj(j));
            let beyond = c.geo > d_max && line.last().is_some_and(|p: &Column| p.geo > d_max);
            line.push(c);
            if beyond {
                break;
            }
        }
        line
    };
    let extend = |line: &mut Vec<Column>, u: f64, len: usize| {
        while line.len() < len {
            let j = line.len();
            line.push(column(u, vj(j)));
        }
    };
    let mut left = scan(us[0]);
    for i in 0..us.len() - 1 {
        let (u0, u1) = (us[i], us[i + 1]);
        let mut right = scan(u1);
        let len = left.len().max(right.len());
        extend(&mut left, u0, len);
        extend(&mut right, u1, len);
        for j in 0..len - 1 {
            let (v0, v1) = (vj(j), vj(j + 1));
            let corners = [left[j], right[j], right[j + 1], left[j + 1]];
            cell(
                &mut acc,
                &column,
                [u0, u1, v0, v1],
                corners,
                res.edge_depth,
                res.edge_iterations,
            );
        }
        left = right;
    }
    acc.finish(delta)
}

/// Integrate one cell [u0, u1] x [v0, v1] with corners (u0 v0, u1 v0, u1 v1, u0 v1); both sides
/// of the symmetry plane v = 0 count, hence the factor 2 in the areas.
fn cell(
    acc: &mut Accum,
    column: &impl Fn(f64, f64) -> Column,
    [u0, u1, v0, v1]: [f64; 4],
    c: [Column; 4],
    depth: u32,
    iterations: u32,
) {
    let id = c[0].id;
    if c.iter().all(|x| x.id == id) {
        if c[0].zone.is_none() {
            return;
        }
        let half = (u1 - u0) * (v1 - v0); // 2 sides x half the cell
        acc.triangle([&c[0], &c[1], &c[2]], [u0, u1, u1], half);
        acc.triangle([&c[0], &c[2], &c[3]], [u0, u1, u0], half);
        return;
    }
    let (um, vm) = (0.5 * (u0 + u1), 0.5 * (v0 + v1));
    if depth == 0 {
        midline(acc, column, um, u1 - u0, v0, v1, iterations);
        return;
    }
    let b = column(um, v0);
    let r = column(u1, vm);
    let t = column(um, v1);
    let l = column(u0, vm);
    let m = column(um, vm);
    cell(
        acc,
        column,
        [u0, um, v0, vm],
        [c[0], b, m, l],
        depth - 1,
        iterations,
    );
    cell(
        acc,
        column,
        [um, u1, v0, vm],
        [b, c[1], r, m],
        depth - 1,
        iterations,
    );
    cell(
        acc,
        column,
        [um, u1, vm, v1],
        [m, r, c[2], t],
        depth - 1,
        iterations,
    );
    cell(
        acc,
        column,
        [u0, um, vm, v1],
        [l, m, t, c[3]],
        depth - 1,
        iterations,
    );
}

/// Integrate a mixed cell along its mid-line u = um (width du), locating the edge in v by
/// bisection and integrating each side as linear in v.
fn midline(
    acc: &mut Accum,
    column: &impl Fn(f64, f64) -> Column,
    um: f64,
    du: f64,
    v0: f64,
    v1: f64,
    iterations: u32,
) {
    let a = (v0, column(um, v0));
    let b = (v1, column(um, v1));
    if a.1.id == b.1.id {
        interval(acc, a, b, du, um);
        return;
    }
    let (mut lo, mut hi) = (a, b);
    for _ in 0..iterations {
        let vm = 0.5 * (lo.0 + hi.0);
        let cm = (vm, column(um, vm));
        if cm.1.id == a.1.id {
            lo = cm;
        } else {
            hi = cm;
        }
    }
    interval(acc, a, lo, du, um);
    interval(acc, lo, hi, du, um);
    interval(acc, hi, b, du, um);
}

/// Node lines in u over [lo, hi]: about n + 1 lines, with a line at every break point inside the
/// range.
fn node_lines(lo: f64, hi: f64, breaks: &[f64], n: usize) -> Vec<f64> {
    let mut cuts: Vec<f64> = vec![lo, hi];
    let tol = 1e-9 * (hi - lo);
    cuts.extend(
        breaks
            .iter()
            .copied()
            .filter(|&b| b > lo + tol && b < hi - tol),
    );
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() <= tol);
    let len = hi - lo;
    let mut out = vec![lo];
    for w in cuts.windows(2) {
        let m = ((w[1] - w[0]) / len * n as f64).round().max(1.0) as usize;
        let du = (w[1] - w[0]) / m as f64;
        out.extend((1..=m).map(|i| w[0] + i as f64 * du));
    }
    out
}

/// A segment between two points in v on one u-line (same surface and zone, or one side of an
/// edge), as two halves, each linear from its point's h to the midpoint h and carrying its
/// point's zone. A point without honeycomb (infinite h) leaves its half empty and the other half
/// flat.
fn interval(acc: &mut Accum, a: (f64, Column), b: (f64, Column), du: f64, u: f64) {
    let half_area = 2.0 * du * 0.5 * (b.0 - a.0);
    if half_area <= 0.0 {
        return;
    }
    let (a, b) = (a.1, b.1);
    let both = a.h.is_finite() && b.h.is_finite();
    let mid = 0.5 * (a.h + b.h);
    for c in [&a, &b] {
        if !c.h.is_finite() {
            continue;
        }
        let (lo, hi) = if both {
            (c.h.min(mid), c.h.max(mid))
        } else {
            (c.h, c.h)
        };
        acc.segment(lo, hi, half_area, c, u);
    }
}

/// Range of u = s cos + z sin over the solid.
fn u_extent(solid: &SolidOfRevolution, o: Orientation) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &(s, r) in &solid.profile {
        for z in [-r, r] {
            let u = s * o.cos + z * o.sin;
            lo = lo.min(u);
            hi = hi.max(u);
        }
    }
    (lo, hi)
}

/// One vertical column of the footprint for the local strain measure (see
/// [`crate::crush::StrainMeasure::Local`]): the heights of its envelope and rigid-core exits
/// above their lowest points, the honeycomb between them, and what it carries at each interface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrainColumn {
    /// height of the envelope's bottom above the envelope's lowest point, h_e (m): the column
    /// is in the external footprint once d_ext >= h_e (infinite: no honeycomb at the envelope)
    pub h_ext: f64,
    /// height of the core's bottom above the core's lowest point, h_i (m): the column is in the
    /// internal footprint once d_int >= h_i (infinite: no rigid core above honeycomb here)
    pub h_int: f64,
    /// honeycomb thickness t_c along the vertical between the envelope's bottom and the rigid
    /// core's bottom (m); where no core is above, the envelope's chord
    pub thickness: f64,
    /// zone of the honeycomb at the envelope (usize::MAX: none)
    pub zone_ext: usize,
    /// off-axis-weighted area k dA at the envelope (m^2)
    pub w_ext: f64,
    /// zone of the honeycomb under the core (usize::MAX: none)
    pub zone_int: usize,
    /// off-axis-weighted area k dA under the core (m^2)
    pub w_int: f64,
}

impl StrainColumn {
    /// The column's strain eps_c = [(d_ext - h_e)_+ + (d_int - h_i)_+] / t_c: both crush
    /// fronts compact the same column of honeycomb.
    #[inline]
    pub fn strain(&self, d_ext: f64, d_int: f64) -> f64 {
        ((d_ext - self.h_ext).max(0.0) + (d_int - self.h_int).max(0.0)) / self.thickness
    }
}

/// The footprint's columns at one orientation, sorted by the height at which each interface
/// reaches them (so the footprint at crush d is a prefix).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StrainColumns {
    /// columns with honeycomb at the envelope, by increasing h_ext
    pub external: Vec<StrainColumn>,
    /// columns with honeycomb under the core, by increasing h_int
    pub internal: Vec<StrainColumn>,
}

/// Sample the vertical columns of a limiter at orientation `o` (off-axis strength law
/// `strength(zone, cos_phi)` as for [`interpenetration`]) on a midpoint grid of
/// `res.strips / 2` x `res.nodes_v / 2` cells (both sides of the symmetry plane), with each
/// column's honeycomb thickness between envelope and rigid core along the vertical. The grid is
/// coarser than the areas' because only a footprint-weighted mean of the pressure ratio is taken
/// from it (the areas themselves stay those of [`interpenetration`]).
pub fn strain_columns(
    envelope: &SolidOfRevolution,
    core: &RigidCore,
    zones: &ZoneMap,
    o: Orientation,
    res: Resolution,
    strength: &dyn Fn(usize, f64) -> f64,
) -> StrainColumns {
    let env_support = envelope.support(o);
    let core_support = core.support(o);
    let r_max = envelope.max_radius().max(1e-9);
    let inward = 1e-7 * r_max;
    let env_prep = envelope.prepare(o);
    let core_prep = core.prepare(o);
    let (u_lo, u_hi) = u_extent(envelope, o);
    let nu = (res.strips / 2).max(8);
    let nv = (res.nodes_v / 2).max(4);
    let (du, dv) = ((u_hi - u_lo) / nu as f64, r_max / nv as f64);
    let da = 2.0 * du * dv;
    // the envelope's extent along any vertical is below its diameter plus its length
    let (s0, s1) = (
        envelope.profile[0].0,
        envelope.profile[envelope.profile.len() - 1].0,
    );
    let reach = 2.0 * r_max + (s1 - s0).abs();
    let inside = |u: f64, v: f64, t: f64| {
        let (s, y, z) = o.point(u, v, t);
        envelope.contains(s, (y * y + z * z).sqrt())
    };
    // top of the envelope along the column above its exit t_e: march up, then bisect
    let entry = |u: f64, v: f64, t_e: f64| {
        let h = reach / 64.0;
        let mut lo = t_e - inward; // inside
        let mut hi = lo;
        for _ in 0..64 {
            hi = lo - h;
            if !inside(u, v, hi) {
                break;
            }
            lo = hi;
        }
        for _ in 0..40 {
            let m = 0.5 * (lo + hi);
            if inside(u, v, m) {
                lo = m;
            } else {
                hi = m;
            }
        }
        lo
    };
    let mut out = StrainColumns::default();
    for i in 0..nu {
        let u = u_lo + (i as f64 + 0.5) * du;
        for j in 0..nv {
            let v = (j as f64 + 0.5) * dv;
            let Some((t_e, _)) = env_prep.exit(u, v) else {
                continue;
            };
            let (s, y, z) = o.point(u, v, t_e - inward);
            let ext = classify(
                zones,
                core,
                envelope,
                o,
                s,
                y,
                z,
                env_support - t_e,
                Interface::External,
                strength,
            );
            let core_hit = core_prep.exit(u, v).filter(|&(t_c, _)| t_c < t_e);
            let (int, thickness) = match core_hit {
                Some((t_c, _)) => {
                    let (s, y, z) = o.point(u, v, t_c + inward);
                    let c = classify(
                        zones,
                        core,
                        envelope,
                        o,
                        s,
                        y,
                        z,
                        core_support - t_c,
                        Interface::Internal,
                        strength,
                    );
                    (c, t_e - t_c)
                }
                None => (MISS, t_e - entry(u, v, t_e)),
            };
            if thickness.is_nan() || thickness <= 0.0 || (ext.zone.is_none() && int.zone.is_none())
            {
                continue;
            }
            let col = StrainColumn {
                h_ext: if ext.zone.is_some() {
                    ext.h
                } else {
                    f64::INFINITY
                },
                h_int: if int.zone.is_some() {
                    int.h
                } else {
                    f64::INFINITY
                },
                thickness,
                zone_ext: ext.zone.unwrap_or(usize::MAX),
                w_ext: ext.factor * da,
                zone_int: int.zone.unwrap_or(usize::MAX),
                w_int: int.factor * da,
            };
            if ext.zone.is_some() {
                out.external.push(col);
            }
            if int.zone.is_some() {
                out.internal.push(col);
            }
        }
    }
    out.external.sort_by(|a, b| a.h_ext.total_cmp(&b.h_ext));
    out.internal.sort_by(|a, b| a.h_int.total_cmp(&b.h_int));
    out
}
