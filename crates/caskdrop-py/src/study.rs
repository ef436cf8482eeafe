//! `caskdrop._native.Study`: a design study of one deck (`caskdrop design`): the envelope over the
//! angles and tolerance cases, and the Monte Carlo study, whole or by ranges of sample indices
//! that are merged afterwards into exactly the result of the whole run (for `caskdrop.dask`).

use crate::cols::{Col, Cols};
use crate::deck::{to_py, PyDeck};
use crate::errors;
use crate::options::drop_options;
use caskdrop::design::zone_names;
use caskdrop::design::ImpactResult;
use caskdrop::design::Stats;
use caskdrop::design::{check_step, Envelope, McResult, McSample, Study};
use caskdrop::report::design::{
    governing_table, monte_carlo_tables, point_verdict, tolerance_table,
};
use caskdrop::units::UnitSystem;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::sync::Mutex;

/// Largest number of Monte Carlo samples in one call (10^9: beyond that the samples alone need
/// over 70 GB).
pub const MAX_SAMPLES: u64 = 1_000_000_000;

/// A design study: the deck's package and `[design]` table, the sweep step, the drop options,
/// the tolerance cases and the cached F-d curves (computed once, in the constructor).
#[pyclass(frozen, module = "caskdrop._native", name = "Study")]
pub struct PyStudy {
    study: Study,
}

/// Run `f` without the GIL, with a progress function that calls `progress(n)` (a Python
/// callable, if given) as work completes; the first exception it raises is raised after the run.
fn with_progress<T: Send>(
    py: Python<'_>,
    progress: Option<Py<PyAny>>,
    f: impl FnOnce(&(dyn Fn(usize) + Sync)) -> T + Send,
) -> PyResult<T> {
    let failed: Mutex<Option<PyErr>> = Mutex::new(None);
    let out = py.detach(|| match &progress {
        None => f(&|_| {}),
        Some(cb) => f(&|n| {
            Python::attach(|py| {
                if let Err(e) = cb.call1(py, (n,)) {
                    if let Ok(mut g) = failed.lock() {
                        g.get_or_insert(e);
                    }
                }
            })
        }),
    });
    match failed.into_inner() {
        Ok(Some(e)) => Err(e),
        _ => Ok(out),
    }
}

/// Every design point, SI, with the columns of `caskdrop design --out`'s points.csv (lengths in
/// m, durations in s) and the point's own fields.
fn points_cols(s: &Study, e: &Envelope) -> Cols {
    let pts = &e.points;
    let mut c = Cols::default();
    c.str("case", pts.iter().map(|p| s.cases[p.case].label.clone()));
    c.i64("case_index", pts.iter().map(|p| p.case as i64));
    c.f64("theta [deg]", pts.iter().map(|p| p.theta_deg));
    c.str("angle", pts.iter().map(|p| p.angle_label.clone()));
    c.str("kind", pts.iter().map(|p| p.kind.clone()));
    c.f64("peak g", pts.iter().map(|p| p.peak_g));
    c.f64("crush / available", pts.iter().map(|p| p.crush_ratio));
    c.f64("least margin [m]", pts.iter().map(|p| p.min_margin));
    for (which, get) in [
        (
            "primary",
            (|p: &caskdrop::design::DesignPoint| p.primary.clone())
                as fn(&caskdrop::design::DesignPoint) -> Option<ImpactResult>,
        ),
        ("secondary", |p| p.secondary.clone()),
    ] {
        let imp: Vec<Option<ImpactResult>> = pts.iter().map(get).collect();
        let col = |f: fn(&ImpactResult) -> f64| -> Vec<f64> {
            imp.iter().map(|i| i.as_ref().map_or(f64::NAN, f)).collect()
        };
        c.text(
            format!("limiter {which}"),
            imp.iter().map(|i| i.as_ref().map(|i| i.limiter.clone())),
        );
        c.f64(format!("peak g {which}"), col(|i| i.peak_g));
        c.f64(format!("crush {which} [m]"), col(|i| i.crush));
        c.f64(format!("crush_ext {which} [m]"), col(|i| i.crush_ext));
        c.f64(format!("crush_int {which} [m]"), col(|i| i.crush_int));
        c.f64(format!("available {which} [m]"), col(|i| i.available));
        c.f64(format!("margin {which} [m]"), col(|i| i.margin));
        c.f64(format!("duration {which} [s]"), col(|i| i.duration));
        c.f64(
            format!("bottoming {which} [m]"),
            col(|i| i.bottoming.unwrap_or(f64::NAN)),
        );
    }
    c.i64("later impacts", pts.iter().map(|p| p.later.len() as i64));
    c.bool("bottoming", pts.iter().map(|p| p.bottoming));
    c.bool("finished", pts.iter().map(|p| p.finished));
    c.bool("pass", pts.iter().map(|p| p.pass));
    c.text("error", pts.iter().map(|p| p.error.clone()));
    // as points.csv writes it
    c.str("verdict", pts.iter().map(|p| point_verdict(p).to_string()));
    c
}

/// The governing point per criterion.
fn governing_cols(s: &Study, e: &Envelope) -> Cols {
    let g = &e.governing;
    let pt = |i: usize| &e.points[g[i].point];
    let n = g.len();
    let mut c = Cols::default();
    c.str(
        "criterion",
        g.iter().map(|g| g.criterion.name().to_string()),
    );
    c.f64("value", g.iter().map(|g| g.value));
    c.i64("point", g.iter().map(|g| g.point as i64));
    c.f64("theta [deg]", (0..n).map(|i| pt(i).theta_deg));
    c.str("angle", (0..n).map(|i| pt(i).angle_label.clone()));
    c.str("case", (0..n).map(|i| s.cases[pt(i).case].label.clone()));
    c.f64("peak g", (0..n).map(|i| pt(i).peak_g));
    c.f64("crush / available", (0..n).map(|i| pt(i).crush_ratio));
    c.f64("least margin [m]", (0..n).map(|i| pt(i).min_margin));
    c.bool("pass", (0..n).map(|i| pt(i).pass));
    c
}

/// The tolerance cases of the study.
fn cases_cols(s: &Study) -> Cols {
    let cs = &s.cases;
    let mut c = Cols::default();
    c.str("case", cs.iter().map(|c| c.label.clone()));
    c.i64("strength_set", cs.iter().map(|c| c.strength_set as i64));
    c.f64(
        "crush_factor",
        cs.iter().map(|c| c.crush_factor.unwrap_or(f64::NAN)),
    );
    for (z, name) in zone_names(&s.package).iter().enumerate() {
        c.f64(
            format!("zone_factor {name}"),
            cs.iter()
                .map(|c| c.zone_factors.get(z).copied().unwrap_or(f64::NAN)),
        );
    }
    c.f64("weight_factor", cs.iter().map(|c| c.weight_factor));
    c.f64("temperature [K]", cs.iter().map(|c| c.temperature));
    c
}

/// The Monte Carlo samples (the library's fields; error None when the drop ran).
fn samples_cols(v: &[McSample]) -> PyResult<Cols> {
    let mut c = Cols::default();
    let idx = v
        .iter()
        .map(|s| i64::try_from(s.index).map_err(|_| errors::input("sample index above 2^63")))
        .collect::<PyResult<Vec<i64>>>()?;
    c.i64("index", idx);
    c.f64("crush_factor", v.iter().map(|s| s.crush_factor));
    c.f64("weight_factor", v.iter().map(|s| s.weight_factor));
    c.f64("theta [deg]", v.iter().map(|s| s.theta_deg));
    c.f64("peak g", v.iter().map(|s| s.peak_g));
    c.f64("crush [m]", v.iter().map(|s| s.crush));
    c.f64("crush / available", v.iter().map(|s| s.crush_ratio));
    c.bool("bottoming", v.iter().map(|s| s.bottoming));
    c.text("error", v.iter().map(|s| s.error.clone()));
    Ok(c)
}

/// The samples back from their columns ([`samples_cols`]).
fn samples_from(c: &Cols) -> PyResult<Vec<McSample>> {
    let f = |name: &str| -> PyResult<&Vec<f64>> {
        match c.get(name) {
            Some(Col::F64(v)) => Ok(v),
            _ => Err(errors::input(format!(
                "Monte Carlo samples: no float column '{name}'"
            ))),
        }
    };
    let index = match c.get("index") {
        Some(Col::I64(v)) => v,
        _ => {
            return Err(errors::input(
                "Monte Carlo samples: no integer column 'index'",
            ))
        }
    };
    let bottoming = match c.get("bottoming") {
        Some(Col::Bool(v)) => v,
        _ => {
            return Err(errors::input(
                "Monte Carlo samples: no bool column 'bottoming'",
            ))
        }
    };
    let error = match c.get("error") {
        Some(Col::Str(v)) => v,
        _ => return Err(errors::input("Monte Carlo samples: no text column 'error'")),
    };
    let (cf, wf, th, pg, cr, ra) = (
        f("crush_factor")?,
        f("weight_factor")?,
        f("theta [deg]")?,
        f("peak g")?,
        f("crush [m]")?,
        f("crush / available")?,
    );
    let n = index.len();
    if [cf, wf, th, pg, cr, ra].iter().any(|v| v.len() != n)
        || bottoming.len() != n
        || error.len() != n
    {
        return Err(errors::input(
            "Monte Carlo samples: the columns differ in length",
        ));
    }
    (0..n)
        .map(|i| {
            Ok(McSample {
                index: u64::try_from(index[i])
                    .map_err(|_| errors::input("Monte Carlo samples: a negative index"))?,
                crush_factor: cf[i],
                weight_factor: wf[i],
                theta_deg: th[i],
                peak_g: pg[i],
                crush: cr[i],
                crush_ratio: ra[i],
                bottoming: bottoming[i],
                error: error[i].clone(),
            })
        })
        .collect()
}

/// A Monte Carlo result as Python data.
fn mc_to_py<'py>(py: Python<'py>, s: &Study, r: &McResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("seed", r.seed)?;
    d.set_item("samples", samples_cols(&r.samples)?.to_py(py)?)?;
    let rows: [(&str, &Stats); 3] = [
        ("peak g", &r.peak_g),
        ("crush [m]", &r.crush),
        ("crush / available", &r.crush_ratio),
    ];
    let mut st = Cols::default();
    st.str("quantity", rows.iter().map(|(q, _)| q.to_string()));
    st.i64("n", rows.iter().map(|(_, s)| s.n as i64));
    for (name, get) in [
        ("mean", (|s: &Stats| s.mean) as fn(&Stats) -> f64),
        ("sd", |s| s.sd),
        ("min", |s| s.min),
        ("p05", |s| s.p05),
        ("p50", |s| s.p50),
        ("p95", |s| s.p95),
        ("p99", |s| s.p99),
        ("max", |s| s.max),
    ] {
        st.f64(name, rows.iter().map(|(_, s)| get(s)));
    }
    d.set_item("stats", st.to_py(py)?)?;
    let x = &r.exceedance;
    let mut ex = Cols::default();
    ex.str("limit", x.iter().map(|e| e.limit.clone()));
    ex.i64("count", x.iter().map(|e| e.count as i64));
    ex.i64("n", x.iter().map(|e| e.n as i64));
    ex.f64("p", x.iter().map(|e| e.p));
    ex.f64("lo", x.iter().map(|e| e.lo));
    ex.f64("hi", x.iter().map(|e| e.hi));
    d.set_item("exceedance", ex.to_py(py)?)?;
    let text: Vec<String> = monte_carlo_tables(s, r, UnitSystem::Si)
        .iter()
        .map(|t| t.to_text())
        .collect();
    d.set_item("text", text.join("\n"))?;
    Ok(d)
}

#[pymethods]
impl PyStudy {
    /// Check the study and compute the interpenetration areas and F-d curves once (without the
    /// GIL).
    #[new]
    #[pyo3(signature = (deck, theta_step=1.0, model="planar", friction=None, paper_spin=false))]
    fn new(
        py: Python<'_>,
        deck: PyRef<'_, PyDeck>,
        theta_step: f64,
        model: &str,
        friction: Option<&Bound<'_, PyAny>>,
        paper_spin: bool,
    ) -> PyResult<PyStudy> {
        let o = drop_options(model, friction, paper_spin)?;
        check_step(theta_step).map_err(|e| errors::design(&e))?;
        let (p, spec) = (&deck.package, &deck.design);
        let study = py
            .detach(|| Study::new(p, spec, theta_step, o))
            .map_err(|e| errors::design(&e))?;
        Ok(PyStudy { study })
    }

    /// The sweep step (deg).
    #[getter]
    fn theta_step(&self) -> f64 {
        self.study.theta_step_deg
    }

    /// The model with its options, in words.
    #[getter]
    fn model(&self) -> String {
        caskdrop::report::model_text(&self.study.options.model)
    }

    /// The sweep angles (deg) and their labels.
    fn angles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let a = &self.study.angles;
        let mut c = Cols::default();
        c.f64("theta [deg]", a.iter().map(|a| a.deg));
        c.str("angle", a.iter().map(|a| a.label.clone()));
        c.to_py(py)
    }

    /// The tolerance cases.
    fn cases<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        cases_cols(&self.study).to_py(py)
    }

    /// The most drops [`PyStudy::envelope`] runs (for a progress bar).
    fn planned_drops(&self) -> usize {
        self.study.planned_drops()
    }

    /// The design envelope (`caskdrop design`): every point, the governing cases, the verdict.
    #[pyo3(signature = (progress=None))]
    fn envelope<'py>(
        &self,
        py: Python<'py>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.study;
        let env = with_progress(py, progress, |cb| s.envelope(cb))?;
        let d = PyDict::new(py);
        d.set_item("points", points_cols(s, &env).to_py(py)?)?;
        d.set_item("governing", governing_cols(s, &env).to_py(py)?)?;
        d.set_item("cases", cases_cols(s).to_py(py)?)?;
        d.set_item("passed", env.verdict.pass)?;
        d.set_item("failures", env.verdict.failures.clone())?;
        d.set_item("limit_g", env.limit_g)?;
        d.set_item("slapdown_critical_deg", env.slapdown_critical_deg)?;
        d.set_item("envelope", to_py(py, &env)?)?;
        let text = [
            governing_table(s, &env, UnitSystem::Si).to_text(),
            tolerance_table(s, &env, UnitSystem::Si).to_text(),
        ];
        d.set_item("text", text.join("\n"))?;
        Ok(d)
    }

    /// The whole Monte Carlo study of `samples` drops under `seed`, on all cores.
    #[pyo3(signature = (samples, seed=1, progress=None))]
    fn monte_carlo<'py>(
        &self,
        py: Python<'py>,
        samples: u64,
        seed: u64,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(1..=MAX_SAMPLES).contains(&samples) {
            return Err(errors::input(format!(
                "samples {samples}: expected 1 to {MAX_SAMPLES}"
            )));
        }
        let n = usize::try_from(samples).map_err(|_| errors::input("samples beyond usize"))?;
        let s = &self.study;
        let r = with_progress(py, progress, |cb| s.monte_carlo(n, seed, cb))?
            .map_err(|e| errors::design(&e))?;
        mc_to_py(py, s, &r)
    }

    /// Samples `start..stop` of the Monte Carlo study under `seed` (each a pure function of its
    /// index and the seed): on all cores when `parallel`, else on the calling thread.
    #[pyo3(signature = (seed, start, stop, parallel=true))]
    fn sample_range<'py>(
        &self,
        py: Python<'py>,
        seed: u64,
        start: u64,
        stop: u64,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        if start > stop || stop - start > MAX_SAMPLES || stop > i64::MAX as u64 {
            return Err(errors::input(format!(
                "sample range {start}..{stop}: expected start <= stop, at most {MAX_SAMPLES} \
                 samples, indices below 2^63"
            )));
        }
        let s = &self.study;
        let v: Vec<McSample> = py.detach(|| {
            if parallel {
                (start..stop)
                    .into_par_iter()
                    .map(|i| s.sample(seed, i))
                    .collect()
            } else {
                (start..stop).map(|i| s.sample(seed, i)).collect()
            }
        });
        samples_cols(&v)?.to_py(py)
    }

    /// The Monte Carlo result from samples `0..n` in index order (the columns of
    /// [`PyStudy::sample_range`], concatenated): what [`PyStudy::monte_carlo`] returns for the
    /// same seed and n.
    fn merge_monte_carlo<'py>(
        &self,
        py: Python<'py>,
        seed: u64,
        samples: &Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let v = samples_from(&Cols::read(samples)?)?;
        if v.is_empty() {
            return Err(errors::input("Monte Carlo merge: no samples"));
        }
        if let Some((k, s)) = v.iter().enumerate().find(|(k, s)| s.index != *k as u64) {
            return Err(errors::input(format!(
                "Monte Carlo merge: sample {k} has index {}; the chunks must cover 0..{} in order",
                s.index,
                v.len()
            )));
        }
        let s = &self.study;
        let r = py.detach(|| s.result_from_samples(seed, v));
        mc_to_py(py, s, &r)
    }
}
