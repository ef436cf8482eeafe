//! `caskdrop._native.accel` (`caskdrop accel`: a drop-test accelerogram filtered, its pulse
//! metrics as tested and at full size) and `caskdrop._native.validate` (`caskdrop validate`:
//! Table 1 of the paper against the deck).

use crate::cols::Cols;
use crate::deck::{to_py, PyDeck};
use crate::errors;
use crate::options::{drop_options, scale};
use caskdrop::accelerogram::{
    analyze, read_csv, AnalysisOptions, ChannelReport, FilterSpec, ImportOptions, PulseMetrics,
};
use caskdrop::deck::builtin_example;
use caskdrop::units::{parse_quantity, Quantity, G0};
use caskdrop::validation::AccelAt;
use caskdrop::validation::TestsFile;
use caskdrop::validation::{validate_at, Quantity as TableQuantity};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// Largest drop height and sensor distance from the CG accepted (m), as on the CLI.
const MAX_LENGTH_M: f64 = 1000.0;

/// A length: a number in metres, or a text with its unit ("9 m", "30 ft", "+60 in").
fn length(what: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    let x = if let Ok(s) = v.extract::<String>() {
        let t = s.trim();
        parse_quantity(t.strip_prefix('+').unwrap_or(t), Quantity::Length)
            .map_err(|e| errors::input(format!("{what}: {e}")))?
    } else {
        v.extract::<f64>()
            .map_err(|_| errors::input(format!("{what}: expected metres or a text with a unit")))?
    };
    if x.is_finite() && x.abs() <= MAX_LENGTH_M {
        Ok(x)
    } else {
        Err(errors::input(format!(
            "{what} = {x} m: expected within {MAX_LENGTH_M} m"
        )))
    }
}

fn metrics_cols(rows: &[&ChannelReport], full: bool) -> Cols {
    let m: Vec<Option<PulseMetrics>> = rows
        .iter()
        .map(|c| if full { c.full_size } else { c.as_tested })
        .collect();
    let col = |f: fn(&PulseMetrics) -> f64| -> Vec<f64> {
        m.iter().map(|x| x.as_ref().map_or(f64::NAN, f)).collect()
    };
    let mut c = Cols::default();
    c.str("channel", rows.iter().map(|r| r.name.clone()));
    c.f64(
        "position [m]",
        rows.iter().map(|r| r.position_m.unwrap_or(f64::NAN)),
    );
    c.bool("pulse", m.iter().map(Option::is_some));
    c.f64("polarity", col(|x| x.polarity));
    c.f64("peak [m/s^2]", col(|x| x.peak));
    c.f64("peak [g]", col(|x| x.peak / G0));
    c.f64("time_of_peak [s]", col(|x| x.time_of_peak));
    c.f64("start [s]", col(|x| x.start));
    c.f64("end [s]", col(|x| x.end));
    c.f64("duration [s]", col(|x| x.duration));
    c.f64("width_10 [s]", col(|x| x.width_10));
    c.f64("delta_v [m/s]", col(|x| x.delta_v));
    c.f64("max_crush [m]", col(|x| x.max_crush));
    c.f64("v0 [m/s]", col(|x| x.v0));
    if !full {
        let v: Vec<_> = rows.iter().map(|r| r.velocity_check).collect();
        let vc = |f: fn(&caskdrop::accelerogram::VelocityCheck) -> f64| -> Vec<f64> {
            v.iter().map(|x| x.as_ref().map_or(f64::NAN, f)).collect()
        };
        c.f64("impact_speed [m/s]", vc(|x| x.impact_speed));
        c.f64("dv/v_i", vc(|x| x.ratio));
        c.f64("rebound_speed [m/s]", vc(|x| x.rebound_speed));
        c.f64("restitution", vc(|x| x.restitution));
    }
    c
}

/// Read, filter and analyse an accelerogram CSV (`caskdrop accel`).
#[pyfunction]
#[pyo3(signature = (path, filter="none", scale=1.0, height=None, time_unit=None, accel_unit=None,
                    positions=None, subtract_g=false))]
#[allow(clippy::too_many_arguments)]
pub fn accel<'py>(
    py: Python<'py>,
    path: PathBuf,
    filter: &str,
    scale: f64,
    height: Option<&Bound<'py, PyAny>>,
    time_unit: Option<String>,
    accel_unit: Option<String>,
    positions: Option<&Bound<'py, PyDict>>,
    subtract_g: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let filter: FilterSpec = filter.parse().map_err(|e| errors::filter(&e))?;
    let scale = self::scale(scale)?;
    let drop_height = match height {
        Some(h) if !h.is_none() => {
            let v = length("height", h)?;
            if v <= 0.0 {
                return Err(errors::input(format!(
                    "height = {v} m: expected a drop height over 0"
                )));
            }
            Some(v)
        }
        _ => None,
    };
    let mut pos = Vec::new();
    if let Some(d) = positions {
        for (k, v) in d.iter() {
            let name: String = k.extract()?;
            let x = length(&format!("position of {name}"), &v)?;
            pos.push((name, x));
        }
    }
    let import = ImportOptions {
        time_unit,
        accel_unit,
        positions: pos,
    };
    let opts = AnalysisOptions {
        filter,
        scale,
        drop_height,
        subtract_gravity: subtract_g,
    };
    let (report, filtered) = py
        .detach(|| {
            let rec = read_csv(&path, &import)?;
            analyze(&rec, &opts)
        })
        .map_err(|e| errors::accelerogram(&e))?;
    let rows: Vec<&ChannelReport> = report.channels.iter().chain(report.cg_fit.iter()).collect();
    let d = PyDict::new(py);
    d.set_item("as_tested", metrics_cols(&rows, false).to_py(py)?)?;
    d.set_item("full_size", metrics_cols(&rows, true).to_py(py)?)?;
    let mut f = Cols::default();
    f.f64("t [s]", filtered.time.iter().copied());
    for c in &filtered.channels {
        f.f64(format!("{} [m/s^2]", c.name), c.accel.iter().copied());
    }
    d.set_item("filtered", f.to_py(py)?)?;
    d.set_item("warnings", report.warnings.clone())?;
    d.set_item("report", to_py(py, &report)?)?;
    Ok(d)
}

/// Table 1 of the paper against a deck (`caskdrop validate`); the built-in example without one.
#[pyfunction]
#[pyo3(signature = (deck=None, model="planar", friction=None, paper_spin=false, accel_at="cg",
                    tests=None))]
pub fn validate<'py>(
    py: Python<'py>,
    deck: Option<PyRef<'py, PyDeck>>,
    model: &str,
    friction: Option<&Bound<'py, PyAny>>,
    paper_spin: bool,
    accel_at: &str,
    tests: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = drop_options(model, friction, paper_spin)?;
    let at = match accel_at.trim() {
        "cg" => AccelAt::Cg,
        "impact-end" | "impact_end" => AccelAt::ImpactEnd,
        other => {
            return Err(errors::input(format!(
                "accel_at '{other}': expected 'cg' or 'impact-end'"
            )))
        }
    };
    let builtin;
    let p = match &deck {
        Some(d) => &d.package,
        None => {
            builtin = builtin_example().map_err(|e| errors::deck(&e))?;
            &builtin
        }
    };
    let tests = match tests {
        Some(path) => TestsFile::load(&path),
        None => TestsFile::builtin(),
    }
    .map_err(|e| errors::validation(&e))?;
    let rep = py
        .detach(|| validate_at(p, &tests, &o, at))
        .map_err(|e| errors::validation(&e))?;
    // one row per case, quantity and measured reading
    let mut rows: Vec<(usize, TableQuantity, usize)> = Vec::new();
    for (ci, c) in rep.cases.iter().enumerate() {
        for q in TableQuantity::ALL {
            for k in 0..q.readings(&c.measured).len() {
                rows.push((ci, q, k));
            }
        }
    }
    let case = |ci: usize| &rep.cases[ci];
    let mut t = Cols::default();
    t.str("case", rows.iter().map(|r| case(r.0).id.clone()));
    t.str(
        "kind",
        rows.iter().map(|r| case(r.0).kind.describe().to_string()),
    );
    t.f64("theta [deg]", rows.iter().map(|r| case(r.0).theta_deg));
    t.str(
        "quantity",
        rows.iter().map(|&(ci, q, _)| {
            if q == TableQuantity::Crush && case(ci).external_crush {
                "external crush [in]".to_string()
            } else {
                q.label().to_string()
            }
        }),
    );
    t.i64("reading", rows.iter().map(|r| r.2 as i64));
    t.f64(
        "caskdrop",
        rows.iter()
            .map(|&(ci, q, _)| case(ci).caskdrop.as_ref().map_or(f64::NAN, |p| q.of(p))),
    );
    t.f64(
        "paper",
        rows.iter()
            .map(|&(ci, q, _)| case(ci).paper.as_ref().map_or(f64::NAN, |p| q.of_paper(p))),
    );
    t.f64(
        "measured",
        rows.iter().map(|&(ci, q, k)| {
            q.readings(&case(ci).measured)
                .get(k)
                .copied()
                .unwrap_or(f64::NAN)
        }),
    );
    t.f64(
        "caskdrop err [%]",
        rows.iter().map(|&(ci, q, k)| {
            case(ci)
                .caskdrop_errors(q)
                .get(k)
                .copied()
                .unwrap_or(f64::NAN)
        }),
    );
    t.f64(
        "paper err [%]",
        rows.iter()
            .map(|&(ci, q, k)| case(ci).paper_errors(q).get(k).copied().unwrap_or(f64::NAN)),
    );
    t.f64(
        "bottoming [in]",
        rows.iter().map(|&(ci, _, _)| {
            case(ci)
                .caskdrop
                .as_ref()
                .and_then(|p| p.bottoming_in)
                .unwrap_or(f64::NAN)
        }),
    );
    t.text(
        "failure",
        rows.iter().map(|&(ci, _, _)| case(ci).failure.clone()),
    );
    let mut s = Cols::default();
    let sm = &rep.summary;
    s.str(
        "quantity",
        sm.iter().map(|e| e.quantity.label().to_string()),
    );
    s.f64("caskdrop mean |err| [%]", sm.iter().map(|e| e.caskdrop_mae));
    s.i64("caskdrop cases", sm.iter().map(|e| e.caskdrop_cases as i64));
    s.f64("paper mean |err| [%]", sm.iter().map(|e| e.paper_mae));
    s.i64("paper cases", sm.iter().map(|e| e.paper_cases as i64));
    let d = PyDict::new(py);
    d.set_item("table", t.to_py(py)?)?;
    d.set_item("summary", s.to_py(py)?)?;
    d.set_item("report", to_py(py, &rep)?)?;
    d.set_item(
        "text",
        caskdrop::report::validation::validation_table(&rep, caskdrop::units::UnitSystem::Us)
            .to_text(),
    )?;
    Ok(d)
}
