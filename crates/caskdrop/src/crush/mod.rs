//! Static force-crush (F-d) model (paper section 4): interpenetration at two interfaces and the
//! inequality test at every crush increment.
//!
//! At each increment of total crush d -> d + delta, the two candidate resisting forces are
//!
//! ```text
//!   F_ext = sum_z p_z(eps) A1_z(d_ext + delta)     (target into the envelope)
//!   F_int = sum_z p_z(eps) A2_z(d_int + delta)     (backbone into the honeycomb)
//! ```
//!
//! and the increment goes to the interface with the smaller one (p1 A1 < p2 A2: external crush,
//! otherwise internal); F(d + delta) is that smaller force and d = d_ext + d_int. A_z are the
//! off-axis-weighted areas of honeycomb zone z (`crate::geometry::footprint`).
//!
//! Strain. The paper does not say which thickness turns crush into the strain of its pressure
//! law; the deck chooses ([`StrainMeasure`], `[crush] strain = ...`):
//!
//! * `total`: eps = (d_ext + d_int) / T(theta) at both interfaces, with T(theta) the honeycomb
//!   depth along the vertical between the envelope's and the backbone's lowest points (the
//!   available crush). The column under the backbone's lowest point is compacted by both crush
//!   fronts, and the whole footprint locks up when it does.
//! * `per-interface`: eps_i = d_i / T(theta) at each interface on its own.
//! * `local`: every vertical column c of the footprint has its own honeycomb thickness t_c
//!   between the envelope and the rigid core and its own crush, so its own strain
//!   eps_c = [(d_ext - h_e,c)_+ + (d_int - h_i,c)_+] / t_c ([`crate::geometry::StrainColumn`]),
//!   and the force at an interface is the integral of p_z(eps_c) k_c dA over its footprint:
//!   F = sum_z p_z W_z(d) R_z, R_z = sum_c k_c dA ratio_z(eps_c) / sum_c k_c dA (the mean
//!   pressure ratio of the zone's footprint columns, sampled on a grid of columns; W_z the
//!   weighted area of the exact area integration). Where every column has the same thickness and
//!   enters at once (a flat end on a flat core) eps_c = (d_ext + d_int) / T and `local` is `total`.
//!
//! In every measure d = T is the crush at which the backbone would reach the target (bottoming):
//! the curve ends there and says so.

use crate::geometry::{
    interpenetration, strain_columns, Interpenetration, Orientation, Resolution, StrainColumn,
    StrainColumns, ZoneMap,
};
/// The limiter's geometry lives in [`crate::geometry`] (a package holds it; the crush model
/// reads it); re-exported here, where the F-d model takes it, with its strain measure.
pub use crate::geometry::{LimiterGeometry, StrainMeasure};
use crate::material::Material;

mod table;
use serde::Serialize;
pub use table::AreaTable;
pub use table::CrushTable;

/// The interface that takes a crush increment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CrushSite {
    /// target into the envelope (p1 A1 <= p2 A2)
    External,
    /// backbone into the honeycomb (p2 A2 < p1 A1)
    Internal,
}

/// Numerical settings of the F-d computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrushSettings {
    /// crush increments from 0 to the available crush
    pub steps: usize,
    /// interpenetration grid
    pub resolution: Resolution,
}

impl Default for CrushSettings {
    fn default() -> Self {
        CrushSettings {
            steps: 400,
            resolution: Resolution::default(),
        }
    }
}

/// A static F-d curve at one orientation, with its history: crush at each interface, areas per
/// zone, absorbed energy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrushCurve {
    /// own angle theta (rad)
    pub theta: f64,
    /// available crush T(theta) (m): envelope lowest point to backbone lowest point
    pub available: f64,
    /// depth of the envelope's lowest point below the limiter-frame origin (m)
    pub envelope_support: f64,
    /// zone names, in the order of the per-zone columns
    pub zone_names: Vec<String>,
    /// total crush d (m), from 0 to `available`
    pub d: Vec<f64>,
    /// static resisting force F(d) (N)
    pub force: Vec<f64>,
    /// external-interface crush (m)
    pub d_ext: Vec<f64>,
    /// internal-interface crush (m)
    pub d_int: Vec<f64>,
    /// which interface took the increment ending at each point (the first point: External)
    pub site: Vec<CrushSite>,
    /// geometric external area per zone at d_ext (m^2): area_ext\[zone\]\[k\]
    pub area_ext: Vec<Vec<f64>>,
    /// geometric internal area per zone at d_int (m^2)
    pub area_int: Vec<Vec<f64>>,
    /// force carried by each zone at the crushing interface (N): zone_force\[zone\]\[k\]
    pub zone_force: Vec<Vec<f64>>,
    /// u of the external footprint's force centroid (m, limiter frame)
    pub centroid_u: Vec<f64>,
    /// absorbed energy, integral of F dd (trapezoid) (J)
    pub energy: Vec<f64>,
    /// strain measure the curve was computed with
    pub strain: StrainMeasure,
    /// lock-up onset: the total crush at which honeycomb at the crushing interface first reaches
    /// its zone's lock-up strain (total: eps_L,min T; the available crush when it never does)
    pub lockup_crush: f64,
    /// lock-up stiffening: the total crush at which the force first exceeds the plateau force of
    /// the same footprint (every zone at p_z) by 10 %, i.e. where lock-up carries a tenth of
    /// the load (the available crush when it never does)
    pub stiffening_crush: f64,
}

/// Lock-up surcharge (fraction of the plateau force) that marks [`CrushCurve::stiffening_crush`].
pub const STIFFENING_SURCHARGE: f64 = 0.10;

/// Why an F-d curve cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CrushError {
    /// no honeycomb between envelope and backbone at this angle
    #[error("available crush at theta = {theta_deg:.3} deg is {available} m: the backbone reaches the envelope's lowest point (no honeycomb between them)")]
    NoCrush {
        /// angle, deg
        theta_deg: f64,
        /// available crush, m
        available: f64,
    },
    /// a zone names a material that is not there
    #[error("zone '{zone}' refers to material index {index}, but only {count} materials exist")]
    MissingMaterial {
        /// zone
        zone: String,
        /// index
        index: usize,
        /// number of materials
        count: usize,
    },
    /// a drop angle outside [0, 90] deg
    #[error("drop angle theta = {0} deg is outside [0, 90] deg (0 = side drop, 90 = end drop)")]
    Angle(f64),
    /// a bad angle table
    #[error("angle table from {lo} to {hi} rad with step {step} rad: expected lo <= hi and a positive step")]
    Table {
        /// lowest angle
        lo: f64,
        /// highest angle
        hi: f64,
        /// step
        step: f64,
    },
    /// bad settings
    #[error("crush settings need at least 2 steps and a grid of at least 4 x 4 (got {steps} steps, {strips} x {nodes})")]
    Settings {
        /// steps
        steps: usize,
        /// strips
        strips: usize,
        /// nodes
        nodes: usize,
    },
}

/// Mean pressure ratio R_z = sum_c k_c dA ratio_z(eps_c) / sum_c k_c dA of each zone over the
/// columns of `list` (sorted by their height at `site`) in the footprint of `site` at interface
/// crushes (de, di), and whether one of them has reached its zone's lock-up strain. A zone with
/// no sampled column yet (a footprint thinner than the column grid) takes the total strain.
fn local_ratios(
    list: &[StrainColumn],
    site: CrushSite,
    de: f64,
    di: f64,
    laws: &[&Material],
    locks: &[f64],
    available: f64,
) -> (Vec<f64>, bool) {
    let nz = laws.len();
    let (mut num, mut den) = (vec![0.0; nz], vec![0.0; nz]);
    let mut locked = false;
    for c in list {
        let (h, z, w, reach) = match site {
            CrushSite::External => (c.h_ext, c.zone_ext, c.w_ext, de),
            CrushSite::Internal => (c.h_int, c.zone_int, c.w_int, di),
        };
        if h > reach {
            break;
        }
        let eps = c.strain(de, di);
        num[z] += w * laws[z].law.ratio(eps);
        den[z] += w;
        locked |= eps >= locks[z];
    }
    let eps_total = (de + di) / available;
    let r = (0..nz)
        .map(|z| {
            if den[z] > 0.0 {
                num[z] / den[z]
            } else {
                laws[z].law.ratio(eps_total)
            }
        })
        .collect();
    (r, locked)
}

/// Check a user's drop angle (deg, the angle of the axis with the target) and return it in rad.
pub fn drop_angle(theta_deg: f64) -> Result<f64, CrushError> {
    if theta_deg.is_finite() && (0.0..=90.0).contains(&theta_deg) {
        Ok(theta_deg.to_radians())
    } else {
        Err(CrushError::Angle(theta_deg))
    }
}

/// The interpenetration areas of one limiter at one angle on the crush grid of its F-d curve
/// (the geometric, strength-independent part of the model, cached per geometry and angle).
#[derive(Debug, Clone, PartialEq)]
pub struct CurveAreas {
    /// own angle (rad)
    pub theta: f64,
    /// available crush T(theta) (m)
    pub available: f64,
    /// crush increments
    pub steps: usize,
    /// areas of both interfaces on d_k = k T / steps
    pub areas: Interpenetration,
    /// strain measure of the geometry
    pub strain: StrainMeasure,
    /// the footprint's columns (the local strain measure only)
    pub columns: Option<StrainColumns>,
}

/// Every zone's material is in `materials`.
fn check_materials(zones: &ZoneMap, materials: &[Material]) -> Result<(), CrushError> {
    match zones.zones.iter().find(|z| z.material >= materials.len()) {
        Some(z) => Err(CrushError::MissingMaterial {
            zone: z.name.clone(),
            index: z.material,
            count: materials.len(),
        }),
        None => Ok(()),
    }
}

/// The off-axis strength factor k(zone, cos phi) the interpenetration weights each column's area
/// by: the zone's cell direction and its material's transverse ratio rho in the material's law,
/// k = cos^2 phi + rho sin^2 phi for uniaxial honeycomb, 1 for cross-core
/// ([`crate::material::CellDirection::off_axis_factor`]). The zones' materials must be in
/// `materials` (`check_materials`).
pub fn off_axis_law<'a>(
    zones: &'a ZoneMap,
    materials: &'a [Material],
) -> impl Fn(usize, f64) -> f64 + 'a {
    move |zi, cos_phi| {
        let z = &zones.zones[zi];
        let rho = materials
            .get(z.material)
            .map_or(1.0, |m| m.transverse_ratio);
        z.cells.off_axis_factor(cos_phi, rho)
    }
}

impl CurveAreas {
    /// Interpenetration areas of `geom` at own angle `theta` (rad) on the F-d grid, each zone's
    /// weighted by its material's off-axis law (see [`off_axis_law`]).
    pub fn compute(
        geom: &LimiterGeometry,
        materials: &[Material],
        theta: f64,
        settings: CrushSettings,
    ) -> Result<CurveAreas, CrushError> {
        check_materials(&geom.zones, materials)?;
        let res = settings.resolution;
        if settings.steps < 2 || res.strips < 4 || res.nodes_v < 4 {
            return Err(CrushError::Settings {
                steps: settings.steps,
                strips: res.strips,
                nodes: res.nodes_v,
            });
        }
        let o = Orientation::new(theta);
        let available = geom.envelope.support(o) - geom.core.support(o);
        if available <= 0.0 || !available.is_finite() {
            return Err(CrushError::NoCrush {
                theta_deg: theta.to_degrees(),
                available,
            });
        }
        let n = settings.steps;
        let delta = available / n as f64;
        let law = off_axis_law(&geom.zones, materials);
        let areas = interpenetration(
            &geom.envelope,
            &geom.core,
            &geom.zones,
            o,
            delta,
            n + 1,
            res,
            &law,
        );
        let columns = (geom.strain == StrainMeasure::Local)
            .then(|| strain_columns(&geom.envelope, &geom.core, &geom.zones, o, res, &law));
        Ok(CurveAreas {
            theta,
            available,
            steps: n,
            areas,
            strain: geom.strain,
            columns,
        })
    }
}

impl CrushCurve {
    /// Compute the static F-d curve of `geom` at own angle `theta` (rad), paper section 4.
    pub fn compute(
        geom: &LimiterGeometry,
        materials: &[Material],
        theta: f64,
        settings: CrushSettings,
    ) -> Result<CrushCurve, CrushError> {
        let areas = CurveAreas::compute(geom, materials, theta, settings)?;
        CrushCurve::from_areas(&areas, &geom.zones, materials)
    }

    /// The F-d curve from cached areas, with the zones' crush strengths as given in `zones`
    /// (which must be the zones the areas were computed with, strengths aside): the inequality
    /// test p1 A1 vs p2 A2 at every increment.
    pub fn from_areas(
        areas: &CurveAreas,
        zones_map: &ZoneMap,
        materials: &[Material],
    ) -> Result<CrushCurve, CrushError> {
        check_materials(zones_map, materials)?;
        let (theta, available, n, ip) = (areas.theta, areas.available, areas.steps, &areas.areas);
        let delta = available / n as f64;
        let zones = &zones_map.zones;
        let strengths: Vec<f64> = zones.iter().map(|z| z.crush_strength).collect();
        let nz = zones.len();
        let laws: Vec<&Material> = zones.iter().map(|z| &materials[z.material]).collect();
        let locks: Vec<f64> = laws.iter().map(|m| m.law.lockup_strain()).collect();
        let measure = areas.strain;
        let no_columns = StrainColumns::default();
        let columns = areas.columns.as_ref().unwrap_or(&no_columns);
        // pressure ratio p / p_z of each zone at `site` with interface crushes (de, di), and
        // whether honeycomb there has reached its lock-up strain
        // (the total strain after the increment is step / n at either interface, taken as such
        // so that the total measure's curve stays bit for bit what it was)
        let ratios = |site: CrushSite, step: usize, de: f64, di: f64| -> (Vec<f64>, bool) {
            let uniform = |eps: f64| -> (Vec<f64>, bool) {
                (
                    laws.iter().map(|m| m.law.ratio(eps)).collect(),
                    locks.iter().any(|&l| eps >= l),
                )
            };
            match (measure, site) {
                (StrainMeasure::Total, _) => uniform(step as f64 / n as f64),
                (StrainMeasure::PerInterface, CrushSite::External) => uniform(de / available),
                (StrainMeasure::PerInterface, CrushSite::Internal) => uniform(di / available),
                (StrainMeasure::Local, _) => {
                    let list = match site {
                        CrushSite::External => &columns.external,
                        CrushSite::Internal => &columns.internal,
                    };
                    local_ratios(list, site, de, di, &laws, &locks, available)
                }
            }
        };
        let zone_forces = |areas: &[Vec<f64>], k: usize, r: &[f64]| -> Vec<f64> {
            (0..nz)
                .map(|z| zones[z].crush_strength * r[z] * areas[z][k])
                .collect()
        };
        let plateau = |areas: &[Vec<f64>], k: usize| -> f64 {
            (0..nz).map(|z| zones[z].crush_strength * areas[z][k]).sum()
        };

        let mut curve = CrushCurve {
            theta,
            available,
            envelope_support: ip.envelope_support,
            zone_names: zones.iter().map(|z| z.name.clone()).collect(),
            d: vec![0.0],
            force: vec![0.0],
            d_ext: vec![0.0],
            d_int: vec![0.0],
            site: vec![CrushSite::External],
            area_ext: (0..nz).map(|z| vec![ip.external.area[z][0]]).collect(),
            area_int: (0..nz).map(|z| vec![ip.internal.area[z][0]]).collect(),
            zone_force: vec![vec![0.0]; nz],
            centroid_u: vec![ip.external.centroid_u(0, &strengths)],
            energy: vec![0.0],
            strain: measure,
            lockup_crush: available,
            stiffening_crush: available,
        };
        let mut onset: Option<f64> = (measure == StrainMeasure::Total)
            .then(|| locks.iter().copied().fold(1.0, f64::min) * available);
        let mut stiffening: Option<f64> = None;
        let (mut ke, mut ki) = (0usize, 0usize);
        for step in 1..=n {
            let (de, di) = ((ke + 1) as f64 * delta, (ki + 1) as f64 * delta);
            let (re, le) = ratios(CrushSite::External, step, de, ki as f64 * delta);
            let (ri, li) = ratios(CrushSite::Internal, step, ke as f64 * delta, di);
            let fe = zone_forces(&ip.external.weighted, ke + 1, &re);
            let fi = zone_forces(&ip.internal.weighted, ki + 1, &ri);
            let (se, si): (f64, f64) = (fe.iter().sum(), fi.iter().sum());
            // the inequality test: the weaker interface crushes
            let (site, f, parts, locked, plain) = if se <= si {
                ke += 1;
                let plain = plateau(&ip.external.weighted, ke);
                (CrushSite::External, se, fe, le, plain)
            } else {
                ki += 1;
                let plain = plateau(&ip.internal.weighted, ki);
                (CrushSite::Internal, si, fi, li, plain)
            };
            let d = step as f64 * delta;
            if locked && onset.is_none() {
                onset = Some(d);
            }
            if stiffening.is_none() && plain > 0.0 && f > (1.0 + STIFFENING_SURCHARGE) * plain {
                stiffening = Some(d);
            }
            let e_prev = curve.energy[step - 1];
            let f_prev = curve.force[step - 1];
            curve.d.push(d);
            curve.force.push(f);
            curve.d_ext.push(ke as f64 * delta);
            curve.d_int.push(ki as f64 * delta);
            curve.site.push(site);
            for (z, part) in parts.into_iter().enumerate() {
                curve.area_ext[z].push(ip.external.area[z][ke]);
                curve.area_int[z].push(ip.internal.area[z][ki]);
                curve.zone_force[z].push(part);
            }
            curve
                .centroid_u
                .push(ip.external.centroid_u(ke.max(1), &strengths));
            curve.energy.push(e_prev + 0.5 * (f + f_prev) * delta);
        }
        curve.lockup_crush = onset.unwrap_or(available).min(available);
        curve.stiffening_crush = stiffening.unwrap_or(available);
        Ok(curve)
    }

    /// A user-supplied F-d curve (static test, finite-element run) at own angle `theta`, resampled
    /// on the uniform grid of `steps` increments up to the available crush, which is the smaller
    /// of the geometry's T(theta) and the curve's last crush (beyond it nothing is known, so a
    /// drop that needs more is reported as bottoming out there). The crush is all counted as
    /// external (the split is unknown); `centroid_u` is the envelope's lowest point.
    pub fn from_tabulated(
        theta: f64,
        geometry_available: f64,
        centroid_u: f64,
        t: &crate::package::TabulatedCurve,
        steps: usize,
    ) -> CrushCurve {
        let last = t.crush[t.crush.len() - 1];
        let available = geometry_available.min(last);
        let n = steps.max(2);
        let delta = available / n as f64;
        let d: Vec<f64> = (0..=n).map(|k| k as f64 * delta).collect();
        let force: Vec<f64> = d
            .iter()
            .map(|&x| crate::material::interp_extrapolate(&t.crush, &t.force, x))
            .collect();
        let mut energy = vec![0.0];
        for k in 1..=n {
            let e = energy[k - 1] + 0.5 * (force[k] + force[k - 1]) * delta;
            energy.push(e);
        }
        CrushCurve {
            theta,
            available,
            envelope_support: 0.0,
            zone_names: vec![format!("tabulated ({})", t.source)],
            d_ext: d.clone(),
            d_int: vec![0.0; n + 1],
            site: vec![CrushSite::External; n + 1],
            area_ext: vec![vec![0.0; n + 1]],
            area_int: vec![vec![0.0; n + 1]],
            zone_force: vec![force.clone()],
            centroid_u: vec![centroid_u; n + 1],
            energy,
            strain: StrainMeasure::Total,
            lockup_crush: available,
            stiffening_crush: available,
            d,
            force,
        }
    }

    /// Static force at total crush `d` (linear interpolation; 0 for d <= 0; the last value past
    /// the end, where the limiter has bottomed out).
    pub fn force_at(&self, d: f64) -> f64 {
        self.interp(&self.force, d)
    }

    /// Tangent df/dd of the piecewise-linear curve at total crush `d` (N/m): the slope of the
    /// sample interval holding d (the last interval past the end).
    pub fn tangent_at(&self, d: f64) -> f64 {
        let n = self.d.len() - 1;
        let delta = self.available / n as f64;
        let i = ((d.max(0.0) / delta).floor() as usize).min(n - 1);
        (self.force[i + 1] - self.force[i]) / delta
    }

    /// Linear interpolation of a per-point column at crush `d` (clamped to the curve).
    pub fn interp(&self, col: &[f64], d: f64) -> f64 {
        if d <= 0.0 {
            return col[0];
        }
        let n = self.d.len() - 1;
        let x = d / self.available * n as f64;
        if x >= n as f64 {
            return col[n];
        }
        let i = x.floor() as usize;
        let f = x - i as f64;
        col[i] * (1.0 - f) + col[i + 1] * f
    }

    /// The lock-up surcharge that marks [`CrushCurve::stiffening_crush`] (a fraction of the
    /// plateau force, [`STIFFENING_SURCHARGE`]).
    pub fn stiffening_surcharge(&self) -> f64 {
        STIFFENING_SURCHARGE
    }

    /// Total geometric external area at point k.
    pub fn total_area_ext(&self, k: usize) -> f64 {
        self.area_ext.iter().map(|a| a[k]).sum()
    }

    /// Total geometric internal area at point k.
    pub fn total_area_int(&self, k: usize) -> f64 {
        self.area_int.iter().map(|a| a[k]).sum()
    }
}
