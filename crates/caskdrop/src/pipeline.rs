//! From a package and a drop angle to a simulated drop: tabulate both limiters' F-d curves over
//! the angles the drop can visit, build the rigid body and the drop case, and run the dynamics.

use crate::crush::{drop_angle, CrushError, CrushSettings};
use crate::crush::{AreaTable, CrushTable};
use crate::dynamics::{simulate, DropCase, DynamicsError, Friction, Model, Response, RigidPackage};
use crate::package::{End, Package};

/// Why a drop could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DropError {
    /// the static model failed (angle, geometry)
    #[error(transparent)]
    Crush(#[from] CrushError),
    /// the dynamics failed (inputs, integration)
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}

/// Largest Coulomb friction coefficient accepted at the target (a steel-on-concrete contact is
/// about 0.5; 5 is far beyond any physical contact and still bounded).
pub const MAX_MU: f64 = 5.0;

/// Friction at the target as written: `none`, `stick` or `mu=VALUE` with 0 <= VALUE <=
/// [`MAX_MU`] (the planar model's [`crate::dynamics::Friction`]); displayed as written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionSpec(pub Friction);

/// Why a friction text is not one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("friction '{0}': expected none, stick or mu=VALUE with a coefficient in [0, {MAX_MU}] (e.g. mu=0.3)")]
pub struct FrictionError(pub String);

impl FrictionSpec {
    /// Coulomb friction of coefficient `mu`, checked to be in [0, [`MAX_MU`]].
    pub fn coulomb(mu: f64) -> Result<FrictionSpec, FrictionError> {
        if mu.is_finite() && (0.0..=MAX_MU).contains(&mu) {
            Ok(FrictionSpec(Friction::Coulomb(mu)))
        } else {
            Err(FrictionError(format!("mu={mu}")))
        }
    }
}

impl std::str::FromStr for FrictionSpec {
    type Err = FrictionError;

    fn from_str(s: &str) -> Result<FrictionSpec, FrictionError> {
        let bad = || FrictionError(s.to_string());
        match s.trim() {
            "none" => Ok(FrictionSpec(Friction::None)),
            "stick" => Ok(FrictionSpec(Friction::Stick)),
            t => {
                let mu: f64 = t
                    .strip_prefix("mu=")
                    .and_then(|v| v.trim().parse().ok())
                    .ok_or_else(bad)?;
                FrictionSpec::coulomb(mu).map_err(|_| bad())
            }
        }
    }
}

impl std::fmt::Display for FrictionSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self.0 {
            Friction::None => write!(f, "none"),
            Friction::Stick => write!(f, "stick"),
            Friction::Coulomb(mu) => write!(f, "mu={mu}"),
        }
    }
}

/// Options of one drop beyond its angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DropOptions {
    /// the dynamic model with its options (the planar model by default)
    pub model: Model,
    /// integrator relative tolerance
    pub rtol: f64,
    /// gravity during the event
    pub gravity: bool,
    /// angular step of the F-d table (rad)
    pub table_step: f64,
    /// static model resolution
    pub settings: CrushSettings,
    /// damping ratio of the unloading lines (planar model, [`DropCase::unloading_damping`])
    pub unloading_damping: f64,
}

impl Default for DropOptions {
    fn default() -> Self {
        let case = DropCase::new(0.0, 9.0);
        DropOptions {
            model: Model::default(),
            rtol: case.rtol,
            gravity: true,
            table_step: 1f64.to_radians(),
            settings: CrushSettings::default(),
            unloading_damping: case.unloading_damping,
        }
    }
}

/// The F-d tables of both limiters of a package over an angle range.
#[derive(Debug, Clone)]
pub struct PackageTables {
    /// top limiter (own angle = package angle)
    pub top: CrushTable,
    /// bottom limiter (own angle = minus the package angle); shares the top's curves when the
    /// two limiters are mirror images about the CG
    pub bottom: Option<CrushTable>,
}

impl PackageTables {
    /// The bottom limiter's table (the top's when shared).
    pub fn bottom(&self) -> &CrushTable {
        self.bottom.as_ref().unwrap_or(&self.top)
    }
}

/// The two limiters are mirror images about the CG (then one table serves both).
pub fn symmetric(p: &Package) -> bool {
    p.limiters[0].geometry == p.limiters[1].geometry
        && p.limiters[0].unloading_stiffness == p.limiters[1].unloading_stiffness
        && p.cg == 0.0
}

/// Cached interpenetration areas of both limiters (strength independent).
#[derive(Debug, Clone)]
pub struct PackageAreas {
    /// top limiter areas
    pub top: AreaTable,
    /// bottom limiter areas, None when the package is symmetric
    pub bottom: Option<AreaTable>,
}

impl PackageAreas {
    /// Areas of both limiters over own angles [lo, hi] (rad).
    pub fn build(
        p: &Package,
        lo: f64,
        hi: f64,
        step: f64,
        settings: CrushSettings,
    ) -> Result<Self, CrushError> {
        let top = AreaTable::build(p, End::Top, lo, hi, step, settings)?;
        let bottom = if symmetric(p) {
            None
        } else {
            Some(AreaTable::build(p, End::Bottom, lo, hi, step, settings)?)
        };
        Ok(PackageAreas { top, bottom })
    }

    /// Curves with the package's (possibly tolerance-modified) crush strengths.
    pub fn tables(&self, p: &Package) -> Result<PackageTables, CrushError> {
        Ok(PackageTables {
            top: CrushTable::from_areas(p, End::Top, &self.top)?,
            bottom: match &self.bottom {
                Some(b) => Some(CrushTable::from_areas(p, End::Bottom, b)?),
                None => None,
            },
        })
    }
}

/// The package as a planar rigid body (axis x from the CG, top end positive).
pub fn rigid_body(p: &Package) -> RigidPackage {
    RigidPackage {
        mass: p.mass,
        inertia_cg: p.inertia,
        top_end_x: p.limiters[0].geometry.envelope.s_range().1 - p.cg,
        bottom_end_x: -(p.limiters[1].geometry.envelope.s_range().1 + p.cg),
    }
}

/// The angle at or above which a drop is a single impact on the lower limiter: the smallest
/// angle at which the CG is over the contact (below it the package slaps down).
pub fn single_impact_angle(p: &Package) -> f64 {
    p.cg_over_corner(End::Top).theta_min
}

/// Own-angle range a drop at package angle `theta` (rad) can visit, for the tables. The planar
/// model can turn the package any way (rebounds, tip-over past the vertical, where the folded
/// own angles of [-89, 90] deg serve): the whole range. The paper model's single impacts stay at
/// theta; its slapdown rotates the primary from theta towards and a little past the horizontal,
/// the secondary mirrors it.
pub fn table_range(theta: f64, single: f64, model: Model) -> (f64, f64) {
    use std::f64::consts::FRAC_PI_2;
    let margin = 5f64.to_radians();
    match model {
        Model::Planar { .. } => (-FRAC_PI_2, FRAC_PI_2),
        Model::Paper { .. } if theta >= single || theta == 0.0 => (theta, theta),
        Model::Paper { .. } => (
            (-theta - margin).max(-FRAC_PI_2),
            (theta + margin).min(FRAC_PI_2),
        ),
    }
}

/// The drop case for package angle `theta` (rad, top end lower).
pub fn drop_case(p: &Package, theta: f64, o: &DropOptions) -> DropCase {
    DropCase {
        theta,
        height: p.drop_height,
        cg_over_corner: single_impact_angle(p),
        model: o.model,
        rtol: o.rtol,
        gravity: o.gravity,
        unloading_damping: o.unloading_damping,
        ..DropCase::new(theta, p.drop_height)
    }
}

/// One drop of package `p` at `theta_deg` (deg, in [0, 90], the top limiter strikes first).
pub fn run_drop(
    p: &Package,
    theta_deg: f64,
    o: &DropOptions,
) -> Result<(Response, PackageTables), DropError> {
    let theta = drop_angle(theta_deg)?;
    let (lo, hi) = table_range(theta, single_impact_angle(p), o.model);
    let areas = PackageAreas::build(p, lo, hi, o.table_step, o.settings)?;
    let tables = areas.tables(p)?;
    let r = run_with_tables(p, theta, &tables, o)?;
    Ok((r, tables))
}

/// One drop with tables already built (they must cover the angles the drop visits).
pub fn run_with_tables(
    p: &Package,
    theta: f64,
    t: &PackageTables,
    o: &DropOptions,
) -> Result<Response, DropError> {
    let case = drop_case(p, theta, o);
    Ok(simulate(&rigid_body(p), &t.top, t.bottom(), &case)?)
}
