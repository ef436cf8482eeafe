//! `caskdrop._native.Deck`: a checked package and its design study declaration, with the
//! commands that need nothing else: `check`, `fd` and `drop`. Each converts its arguments, calls
//! the library without the GIL and returns plain Python data (see [`crate::cols`]).

use crate::cols::Cols;
use crate::errors;
use crate::options::{drop_options, scale};
use caskdrop::crush::{drop_angle, CrushCurve, CrushSettings, CrushSite};
use caskdrop::deck::{parse_deck, parse_design, DeckError, HISTAR100_NAME, HISTAR100_TOML};
use caskdrop::design::DesignSpec;
use caskdrop::dynamics::{
    EndReason, EventRecord, ImpactKind, ImpactSummary, Limiter, Model, Outcome, Response, Warning,
};
use caskdrop::package::{End, Package};
use caskdrop::pipeline::run_drop;
use caskdrop::report::drop::drop_table;
use caskdrop::units::{UnitSystem, G0};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Largest number of F-d increments (as the CLI's `fd --steps`).
pub const MAX_STEPS: usize = 100_000;

/// A deck: the checked package (possibly scaled) and its `[design]` table, with the text it was
/// read from (so that it can be sent to another process and read again there).
#[pyclass(frozen, module = "caskdrop._native", name = "Deck")]
pub struct PyDeck {
    /// the package, at `scale`
    pub package: Package,
    /// the `[design]` table
    pub design: DesignSpec,
    /// the deck's TOML text
    pub text: String,
    /// the name errors give it (the file, or the built-in example's name)
    pub name: String,
    /// the folder relative paths are resolved from (coupon CSVs)
    pub base_dir: Option<PathBuf>,
    /// replica scale (1 = as written)
    pub scale: f64,
}

fn read(
    text: &str,
    name: &str,
    base_dir: Option<&Path>,
) -> Result<(Package, DesignSpec), DeckError> {
    let p = parse_deck(text, name, base_dir)?;
    let d = parse_design(text, name)?;
    Ok((p, d))
}

impl PyDeck {
    fn build(text: String, name: String, base_dir: Option<PathBuf>, s: f64) -> PyResult<PyDeck> {
        let s = scale(s)?;
        let (p, design) = read(&text, &name, base_dir.as_deref()).map_err(|e| errors::deck(&e))?;
        Ok(PyDeck {
            package: if s == 1.0 { p } else { p.scaled(s) },
            design,
            text,
            name,
            base_dir,
            scale: s,
        })
    }
}

/// "top" or "bottom".
pub fn end(limiter: &str) -> PyResult<End> {
    match limiter.trim() {
        "top" => Ok(End::Top),
        "bottom" => Ok(End::Bottom),
        other => Err(errors::input(format!(
            "limiter '{other}': expected 'top' or 'bottom'"
        ))),
    }
}

/// The limiter's name as the CSVs write it.
pub fn limiter_name(l: Limiter) -> String {
    match l {
        Limiter::Top => "top",
        Limiter::Bottom => "bottom",
        Limiter::Both => "both",
    }
    .into()
}

/// The outcome's name (as summary.json writes it) and, for a run that did not finish, why.
pub fn outcome_name(o: &Outcome) -> (String, Option<String>) {
    match o {
        Outcome::Rest => ("rest".into(), None),
        Outcome::Away => ("away".into(), None),
        Outcome::ImpactOver => ("impact_over".into(), None),
        Outcome::Bottomed => ("bottomed".into(), None),
        Outcome::DidNotFinish { reason } => ("did_not_finish".into(), Some(reason.clone())),
    }
}

/// The time history, with the columns (and units) of `caskdrop drop --out`'s history.csv.
pub fn history_cols(r: &Response) -> Cols {
    let h = &r.history;
    let mut c = Cols::default();
    c.f64("t [s]", h.iter().map(|r| r.t));
    c.f64("x [m]", h.iter().map(|r| r.x));
    c.f64("y [m]", h.iter().map(|r| r.y));
    c.f64("vx [m/s]", h.iter().map(|r| r.vx));
    c.f64("vy [m/s]", h.iter().map(|r| r.vy));
    c.f64("ax [g]", h.iter().map(|r| r.ax_g));
    c.f64("ay [g]", h.iter().map(|r| r.ay_g));
    c.f64("reading_cg [g]", h.iter().map(|r| r.reading_g));
    c.f64("phi [rad]", h.iter().map(|r| r.phi));
    c.f64("omega [rad/s]", h.iter().map(|r| r.omega));
    c.f64("alpha [rad/s^2]", h.iter().map(|r| r.alpha));
    c.f64("approach_top [m]", h.iter().map(|r| r.approach[0]));
    c.f64("approach_bottom [m]", h.iter().map(|r| r.approach[1]));
    c.f64("crush_top [m]", h.iter().map(|r| r.crush[0]));
    c.f64("crush_bottom [m]", h.iter().map(|r| r.crush[1]));
    c.f64("force_top [N]", h.iter().map(|r| r.force[0]));
    c.f64("force_bottom [N]", h.iter().map(|r| r.force[1]));
    c
}

/// One row per impact: every field of the library's impact summary, SI (NaN where there is
/// none: no rebound, no bottoming).
pub fn impact_cols(v: &[ImpactSummary]) -> Cols {
    let mut c = Cols::default();
    let opt = |x: Option<f64>| x.unwrap_or(f64::NAN);
    c.str("limiter", v.iter().map(|i| limiter_name(i.limiter)));
    c.str(
        "kind",
        v.iter().map(|i| {
            match i.kind {
                ImpactKind::Primary => "primary",
                ImpactKind::Secondary => "secondary",
                ImpactKind::Later => "later",
            }
            .to_string()
        }),
    );
    c.f64("t_contact [s]", v.iter().map(|i| i.t_contact));
    c.f64("theta_contact [rad]", v.iter().map(|i| i.theta_contact));
    c.f64("peak_g [g]", v.iter().map(|i| i.peak_g));
    c.f64("peak_decel [m/s^2]", v.iter().map(|i| i.peak_decel));
    c.f64("t_peak [s]", v.iter().map(|i| i.t_peak));
    c.f64("peak_g_top_end [g]", v.iter().map(|i| i.peak_g_top_end));
    c.f64(
        "peak_g_bottom_end [g]",
        v.iter().map(|i| i.peak_g_bottom_end),
    );
    c.f64("max_crush [m]", v.iter().map(|i| i.max_crush));
    c.f64("theta_at_max [rad]", v.iter().map(|i| i.theta_at_max));
    c.f64("available_at_max [m]", v.iter().map(|i| i.available_at_max));
    c.f64("crush_margin [m]", v.iter().map(|i| i.crush_margin));
    c.f64("max_crush_ext [m]", v.iter().map(|i| i.max_crush_ext));
    c.f64("max_crush_int [m]", v.iter().map(|i| i.max_crush_int));
    c.f64("duration [s]", v.iter().map(|i| i.duration));
    c.str(
        "end",
        v.iter().map(|i| {
            match i.end {
                EndReason::Separation => "separation",
                EndReason::PulseEnd => "pulse_end",
                EndReason::Rest => "rest",
                EndReason::StepEnd => "step_end",
                EndReason::DidNotFinish => "did_not_finish",
                EndReason::Bottomed => "bottomed",
            }
            .to_string()
        }),
    );
    c.f64(
        "contact_velocity [m/s]",
        v.iter().map(|i| i.contact_velocity),
    );
    c.f64(
        "angular_velocity [rad/s]",
        v.iter().map(|i| i.angular_velocity),
    );
    c.f64(
        "rebound_velocity [m/s]",
        v.iter().map(|i| opt(i.rebound_velocity)),
    );
    c.f64("restitution", v.iter().map(|i| opt(i.restitution)));
    c.f64(
        "bottoming_time [s]",
        v.iter().map(|i| opt(i.bottoming.map(|b| b.time))),
    );
    c.f64(
        "bottoming_crush [m]",
        v.iter().map(|i| opt(i.bottoming.map(|b| b.crush))),
    );
    c
}

fn event_cols(v: &[EventRecord]) -> Cols {
    let mut c = Cols::default();
    c.f64("t [s]", v.iter().map(|e| e.t));
    c.str("kind", v.iter().map(|e| e.kind.clone()));
    c.text("limiter", v.iter().map(|e| e.limiter.map(limiter_name)));
    c
}

/// What `caskdrop drop --out` writes to summary.json.
#[derive(Serialize)]
struct Summary<'a> {
    theta_deg: f64,
    model: Model,
    outcome: &'a Outcome,
    impacts: &'a [ImpactSummary],
    energy: &'a caskdrop::dynamics::EnergyBalance,
    events: &'a [EventRecord],
    warnings: &'a [Warning],
}

/// A Serialize value as Python objects.
pub fn to_py<'py, T: Serialize + ?Sized>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, v).map_err(|e| errors::compute(format!("conversion to Python: {e}")))
}

#[pymethods]
impl PyDeck {
    /// Read a deck file (TOML): the package and its `[design]` table.
    #[staticmethod]
    #[pyo3(signature = (path, scale=1.0))]
    fn from_file(py: Python<'_>, path: PathBuf, scale: f64) -> PyResult<PyDeck> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            errors::deck(&DeckError {
                file: name.clone(),
                line: 0,
                column: 0,
                field: "deck".into(),
                value: None,
                message: format!("cannot read the file: {e}"),
            })
        })?;
        let dir = path.parent().map(Path::to_path_buf);
        py.detach(|| PyDeck::build(text, name, dir, scale))
    }

    /// A deck from its TOML text; `name` names it in errors, `base_dir` resolves relative paths.
    #[staticmethod]
    #[pyo3(signature = (text, name="<text>".to_string(), base_dir=None, scale=1.0))]
    fn from_text(
        py: Python<'_>,
        text: String,
        name: String,
        base_dir: Option<PathBuf>,
        scale: f64,
    ) -> PyResult<PyDeck> {
        py.detach(|| PyDeck::build(text, name, base_dir, scale))
    }

    /// The built-in HI-STAR 100-like example (geometry inferred).
    #[staticmethod]
    #[pyo3(signature = (scale=1.0))]
    fn builtin(scale: f64) -> PyResult<PyDeck> {
        PyDeck::build(HISTAR100_TOML.into(), HISTAR100_NAME.into(), None, scale)
    }

    /// The same deck at another replica scale (lengths s, masses s^3, inertia s^5).
    fn scaled(&self, scale: f64) -> PyResult<PyDeck> {
        PyDeck::build(
            self.text.clone(),
            self.name.clone(),
            self.base_dir.clone(),
            scale,
        )
    }

    /// The deck's TOML text.
    #[getter]
    fn text(&self) -> String {
        self.text.clone()
    }

    /// The name errors give the deck.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// The package's name.
    #[getter]
    fn package_name(&self) -> String {
        self.package.name.clone()
    }

    /// The folder relative paths are resolved from.
    #[getter]
    fn base_dir(&self) -> Option<PathBuf> {
        self.base_dir.clone()
    }

    /// The replica scale.
    #[getter]
    fn scale(&self) -> f64 {
        self.scale
    }

    /// Derived quantities (`caskdrop check`), SI.
    fn check<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.package;
        let d = PyDict::new(py);
        d.set_item("name", &p.name)?;
        d.set_item("source", &self.name)?;
        d.set_item("scale", p.scale)?;
        d.set_item("geometry_inferred", p.geometry_inferred)?;
        d.set_item("mass [kg]", p.mass)?;
        d.set_item("inertia [kg m^2]", p.inertia)?;
        let k = p.radius_of_gyration();
        let l = p.overall_length();
        d.set_item("radius_of_gyration [m]", k)?;
        d.set_item("overall_length [m]", l)?;
        d.set_item("L/k", l / k)?;
        d.set_item("drop_height [m]", p.drop_height)?;
        d.set_item("impact_speed [m/s]", p.impact_speed())?;
        d.set_item("peak_g_limit [g]", p.acceptance.peak_g)?;
        for e in [End::Top, End::Bottom] {
            let c = p.cg_over_corner(e);
            let l = PyDict::new(py);
            l.set_item("cg_over_corner [deg]", c.theta.to_degrees())?;
            l.set_item("cg_over_contact_from [deg]", c.theta_min.to_degrees())?;
            l.set_item("cg_over_contact_to [deg]", c.theta_max.to_degrees())?;
            let a = PyDict::new(py);
            for th in [0.0, 15.0, c.theta.to_degrees(), 90.0] {
                a.set_item(th, p.available_crush(e, th.to_radians()))?;
            }
            l.set_item("available_crush [m]", a)?;
            l.set_item("mass [kg]", p.limiter(e).mass)?;
            d.set_item(e.name(), l)?;
        }
        Ok(d)
    }

    /// The static F-d curve of a limiter at a drop angle (`caskdrop fd`), every point, SI:
    /// (columns, attributes). Beyond the CLI's CSV columns: the force each zone carries at the
    /// crushing interface and the external footprint's force centroid; the attributes carry the
    /// lock-up onset and stiffening crush and the strain measure the curve was computed with
    /// (what the CSV's notes say).
    #[pyo3(signature = (theta, limiter="top", steps=400))]
    fn fd<'py>(
        &self,
        py: Python<'py>,
        theta: f64,
        limiter: &str,
        steps: usize,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        let end = end(limiter)?;
        if !(2..=MAX_STEPS).contains(&steps) {
            return Err(errors::input(format!(
                "steps {steps}: expected a whole number from 2 to {MAX_STEPS}"
            )));
        }
        let th = drop_angle(theta).map_err(|e| errors::crush(&e))?;
        let p = &self.package;
        let settings = CrushSettings {
            steps,
            ..CrushSettings::default()
        };
        let c = py
            .detach(|| CrushCurve::compute(&p.limiter(end).geometry, &p.materials, th, settings))
            .map_err(|e| errors::crush(&e))?;
        let mut t = Cols::default();
        let weight = p.mass * G0;
        t.f64("d [m]", c.d.iter().copied());
        t.f64("F [N]", c.force.iter().copied());
        t.f64("F/Mg [g]", c.force.iter().map(|f| f / weight));
        t.f64("d_ext [m]", c.d_ext.iter().copied());
        t.f64("d_int [m]", c.d_int.iter().copied());
        t.str(
            "crushing",
            c.site.iter().map(|s| {
                match s {
                    CrushSite::External => "external",
                    CrushSite::Internal => "internal",
                }
                .to_string()
            }),
        );
        for (z, a) in c.zone_names.iter().zip(&c.area_ext) {
            t.f64(format!("A_ext {z} [m^2]"), a.iter().copied());
        }
        for (z, a) in c.zone_names.iter().zip(&c.area_int) {
            t.f64(format!("A_int {z} [m^2]"), a.iter().copied());
        }
        t.f64("energy [J]", c.energy.iter().copied());
        for (z, f) in c.zone_names.iter().zip(&c.zone_force) {
            t.f64(format!("F_zone {z} [N]"), f.iter().copied());
        }
        t.f64("centroid_u [m]", c.centroid_u.iter().copied());
        let attrs = PyDict::new(py);
        attrs.set_item("package", &p.name)?;
        attrs.set_item("limiter", end.name())?;
        attrs.set_item("theta [deg]", c.theta.to_degrees())?;
        attrs.set_item("scale", p.scale)?;
        attrs.set_item("available [m]", c.available)?;
        attrs.set_item("lockup_crush [m]", c.lockup_crush)?;
        attrs.set_item("lockup_crush / available [-]", c.lockup_crush / c.available)?;
        attrs.set_item("stiffening_crush [m]", c.stiffening_crush)?;
        attrs.set_item(
            "stiffening_crush / available [-]",
            c.stiffening_crush / c.available,
        )?;
        attrs.set_item("stiffening_surcharge [-]", c.stiffening_surcharge())?;
        attrs.set_item("strain", c.strain.text())?;
        attrs.set_item("strain_definition", c.strain.definition())?;
        attrs.set_item("envelope_support [m]", c.envelope_support)?;
        Ok((t.to_py(py)?, attrs))
    }

    /// One 9 m drop at `theta` deg (`caskdrop drop`): history, impacts, events (columns), energy,
    /// outcome, warnings and the summary.json document.
    #[pyo3(signature = (theta, model="planar", friction=None, paper_spin=false))]
    fn drop<'py>(
        &self,
        py: Python<'py>,
        theta: f64,
        model: &str,
        friction: Option<&Bound<'py, PyAny>>,
        paper_spin: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let o = drop_options(model, friction, paper_spin)?;
        let p = &self.package;
        let (r, _) = py
            .detach(|| run_drop(p, theta, &o))
            .map_err(|e| errors::drop(&e))?;
        let d = PyDict::new(py);
        d.set_item("history", history_cols(&r).to_py(py)?)?;
        d.set_item("impacts", impact_cols(&r.impacts).to_py(py)?)?;
        d.set_item("events", event_cols(&r.events).to_py(py)?)?;
        let (name, reason) = outcome_name(&r.outcome);
        d.set_item("outcome", name)?;
        d.set_item("outcome_reason", reason)?;
        d.set_item("energy", to_py(py, &r.energy)?)?;
        d.set_item("warnings", to_py(py, &r.warnings)?)?;
        d.set_item("rhs_evaluations", r.rhs_evaluations)?;
        let what = caskdrop::report::model_text(&o.model);
        d.set_item(
            "text",
            drop_table(p, theta, &r, UnitSystem::Si, &what).to_text(),
        )?;
        d.set_item("model", what)?;
        // the CLI's verdict: bottoming or a peak over the limit fails; a run cut by the time
        // limit did not finish (and is no pass)
        let limit = p.acceptance.peak_g;
        let fail = !r.outcome.finished()
            || r.impacts
                .iter()
                .any(|i| i.bottoming.is_some() || i.peak_g > limit);
        d.set_item("passed", !fail)?;
        d.set_item("limit_g", limit)?;
        let summary = Summary {
            theta_deg: theta,
            model: o.model,
            outcome: &r.outcome,
            impacts: &r.impacts,
            energy: &r.energy,
            events: &r.events,
            warnings: &r.warnings,
        };
        d.set_item("summary", to_py(py, &summary)?)?;
        Ok(d)
    }
}
