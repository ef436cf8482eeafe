//! `caskdrop._native.size(deck, ...)` and `strength_window(deck, ...)` (module functions: pyo3
//! takes one `#[pymethods]` block per class; the Python layer makes them `Deck.size` and
//! `Deck.strength_window`): the sizing of the zone crush
//! strengths (`caskdrop size`, the library's [`caskdrop::sizing::size`]) and the strength window
//! (the table `caskdrop report` writes as strength_window.csv,
//! [`caskdrop::sizing::strength_window`]). The declaration arrives as the library's own short
//! strings (`E,K`, `E=1000..4000psi`, `K=S`, `crush=10%,g=5%`, `max-margin`; the Python layer
//! writes them from lists and dicts) and is parsed by the library's parsers; an error names the
//! keyword it came from, as the CLI names its flag. Everything runs without the GIL.

use crate::cols::Cols;
use crate::deck::{to_py, PyDeck};
use crate::errors;
use crate::options::drop_options;
use caskdrop::design::{check_step, Study};
use caskdrop::report::size::{size_tables, size_verdict_lines, window_table};
use caskdrop::sizing::{
    default_factors, size as run_sizing, strength_window as window_of, with_strengths,
    zone_strengths, BoundList, EnvelopeSummary, GoverningDrop, Margins, Objective, SizingError,
    SizingResult, SizingSpec, SpecItem, StrengthWindow, TieList, VaryList,
};
use caskdrop::units::{UnitSystem, PSI};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::str::FromStr;
use std::sync::Mutex;
use std::time::Instant;

/// Evaluations of the working set per round (as the CLI's `size --max-evaluations`).
pub const EVALUATIONS_RANGE: (usize, usize) = (4, 10_000);

/// The keyword a part of the declaration came from (the Python layer's names).
fn keyword(item: SpecItem) -> &'static str {
    match item {
        SpecItem::Vary => "vary",
        SpecItem::Bounds => "bounds",
        SpecItem::Ties => "tie",
        SpecItem::Step => "screen_step",
        SpecItem::Angles => "angles",
    }
}

/// A sizing error as a Python exception: the declaration's errors name their keyword.
fn sizing_err(e: SizingError) -> PyErr {
    match e {
        SizingError::Spec { item, message } => {
            errors::input(format!("{}: {message}", keyword(item)))
        }
        SizingError::Factors(_) => errors::input(e.to_string()),
        SizingError::Design(d) => errors::design(&d),
    }
}

/// One of the library's declaration strings, parsed; the error names the keyword.
fn parse<T: FromStr>(name: &str, text: &str) -> PyResult<T>
where
    T::Err: std::fmt::Display,
{
    text.parse::<T>()
        .map_err(|e| errors::input(format!("{name}: {e}")))
}

/// The study of a deck at a sweep step, with a model, on some of its angles (all when None),
/// built without the GIL.
fn study(
    py: Python<'_>,
    deck: &PyDeck,
    theta_step: f64,
    angles: Option<Vec<f64>>,
    model: &str,
    friction: Option<&Bound<'_, PyAny>>,
    paper_spin: bool,
) -> PyResult<Study> {
    let o = drop_options(model, friction, paper_spin)?;
    check_step(theta_step).map_err(|e| errors::design(&e))?;
    let (p, spec) = (&deck.package, &deck.design);
    py.detach(|| {
        let s = Study::new(p, spec, theta_step, o).map_err(|e| errors::design(&e))?;
        match &angles {
            None => Ok(s),
            Some(a) => s
                .only_angles(a)
                .map_err(|e| errors::input(format!("angles: {e}"))),
        }
    })
}

/// Run `f` without the GIL, with a progress function that passes each message to `progress`
/// (a Python callable, if given); the first exception it raises is raised after the run.
fn with_messages<T: Send>(
    py: Python<'_>,
    progress: Option<Py<PyAny>>,
    f: impl FnOnce(&(dyn Fn(&str) + Sync)) -> T + Send,
) -> PyResult<T> {
    let failed: Mutex<Option<PyErr>> = Mutex::new(None);
    let out = py.detach(|| match &progress {
        None => f(&|_| {}),
        Some(cb) => f(&|m| {
            Python::attach(|py| {
                if let Err(e) = cb.call1(py, (m,)) {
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

/// The window's factors: the default (0.5 to 2.0 by 0.15) when None.
fn factors_or_default(ks: Option<Vec<f64>>) -> Vec<f64> {
    ks.unwrap_or_else(default_factors)
}

/// The strength window as columns, SI, with the columns of `caskdrop report`'s
/// strength_window.csv (strengths in Pa and psi, the least margin in m).
fn window_cols(study: &Study, w: &StrengthWindow) -> Cols {
    let zones = zone_strengths(&study.package);
    let r = &w.rows;
    let mut c = Cols::default();
    c.f64("k [-]", r.iter().map(|r| r.k));
    for (z, p) in &zones {
        c.f64(format!("p_c {z} [Pa]"), r.iter().map(|r| p * r.k));
    }
    for (z, p) in &zones {
        c.f64(format!("p_c {z} [psi]"), r.iter().map(|r| p * r.k / PSI));
    }
    c.f64("max peak g CG [g]", r.iter().map(|r| r.peak_g));
    c.f64(
        "theta of max peak g [deg]",
        r.iter().map(|r| r.peak_g_theta),
    );
    c.f64("max crush / available [-]", r.iter().map(|r| r.crush_ratio));
    c.f64(
        "theta of max crush / available [deg]",
        r.iter().map(|r| r.crush_theta),
    );
    c.f64("least margin [m]", r.iter().map(|r| r.min_margin));
    c.i64("bottoming drops", r.iter().map(|r| r.bottoming as i64));
    c.i64("unfinished drops", r.iter().map(|r| r.unfinished as i64));
    c.f64("g slack [-]", r.iter().map(|r| r.g_slack));
    c.f64("crush slack [-]", r.iter().map(|r| r.crush_slack));
    c.str(
        "verdict",
        r.iter()
            .map(|r| if r.pass() { "pass" } else { "FAIL" }.to_string()),
    );
    c
}

/// The window as Python data: the table, the intervals of k, the notes of the CLI's table.
fn window_to_py<'py>(
    py: Python<'py>,
    study: &Study,
    w: &StrengthWindow,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("table", window_cols(study, w).to_py(py)?)?;
    d.set_item("g_ok", w.g_ok.clone())?;
    d.set_item("crush_ok", w.crush_ok.clone())?;
    d.set_item("feasible", w.feasible.clone())?;
    d.set_item("limit_g", w.limit_g)?;
    d.set_item("margin_g", w.margins.g)?;
    d.set_item("margin_crush", w.margins.crush)?;
    d.set_item("drops_per_factor", w.drops_per_factor)?;
    let t = window_table(w, study, UnitSystem::Si);
    d.set_item("notes", t.notes.clone())?;
    d.set_item("text", t.to_text())?;
    Ok(d)
}

/// The varied zones: strengths before and after in Pa and psi, bounds, ties.
fn zones_cols(r: &SizingResult) -> Cols {
    let z = &r.zones;
    let mut c = Cols::default();
    c.str("zone", z.iter().map(|z| z.zone.clone()));
    c.f64("deck [Pa]", z.iter().map(|z| z.before));
    c.f64("sized [Pa]", z.iter().map(|z| z.after));
    c.f64("deck [psi]", z.iter().map(|z| z.before / PSI));
    c.f64("sized [psi]", z.iter().map(|z| z.after / PSI));
    c.f64(
        "change [%]",
        z.iter().map(|z| 100.0 * (z.after / z.before - 1.0)),
    );
    c.f64("lower bound [Pa]", z.iter().map(|z| z.range.lo));
    c.f64("upper bound [Pa]", z.iter().map(|z| z.range.hi));
    c.f64("lower bound [psi]", z.iter().map(|z| z.range.lo / PSI));
    c.f64("upper bound [psi]", z.iter().map(|z| z.range.hi / PSI));
    c.text(
        "tied to",
        z.iter().map(|z| z.tied_to.as_ref().map(|(o, _)| o.clone())),
    );
    c.f64(
        "tie ratio [-]",
        z.iter()
            .map(|z| z.tied_to.as_ref().map_or(f64::NAN, |(_, k)| *k)),
    );
    c.text("at a bound", z.iter().map(|z| z.at_bound.clone()));
    c
}

/// The full study's envelope before (the deck's strengths) and after (the sized ones), one row
/// each, SI (margins as fractions).
fn envelope_cols(r: &SizingResult) -> Cols {
    let rows: [(&str, &EnvelopeSummary); 2] = [("deck", &r.before), ("sized", &r.after)];
    let theta = |g: &Option<GoverningDrop>| g.as_ref().map_or(f64::NAN, |d| d.theta_deg);
    let case = |g: &Option<GoverningDrop>| g.as_ref().map(|d| d.case_label.clone());
    let mut c = Cols::default();
    c.str("strengths", rows.iter().map(|(n, _)| n.to_string()));
    c.f64("max peak g CG [g]", rows.iter().map(|(_, e)| e.peak_g));
    c.f64("g margin [-]", rows.iter().map(|(_, e)| e.g_margin));
    c.f64(
        "theta of max peak g [deg]",
        rows.iter().map(|(_, e)| theta(&e.peak_g_at)),
    );
    c.text(
        "case of max peak g",
        rows.iter().map(|(_, e)| case(&e.peak_g_at)),
    );
    c.f64(
        "max crush / available [-]",
        rows.iter().map(|(_, e)| e.crush_ratio),
    );
    c.f64("crush margin [-]", rows.iter().map(|(_, e)| e.crush_margin));
    c.f64(
        "crush at it [m]",
        rows.iter()
            .map(|(_, e)| e.crush_at.as_ref().map_or(f64::NAN, |d| d.crush)),
    );
    c.f64(
        "available there [m]",
        rows.iter()
            .map(|(_, e)| e.crush_at.as_ref().map_or(f64::NAN, |d| d.available)),
    );
    c.f64(
        "theta of max crush [deg]",
        rows.iter().map(|(_, e)| theta(&e.crush_at)),
    );
    c.text(
        "case of max crush",
        rows.iter().map(|(_, e)| case(&e.crush_at)),
    );
    c.i64(
        "bottoming drops",
        rows.iter().map(|(_, e)| e.bottoming as i64),
    );
    c.i64(
        "unfinished drops",
        rows.iter().map(|(_, e)| e.unfinished as i64),
    );
    c.i64("drops", rows.iter().map(|(_, e)| e.drops as i64));
    c.str(
        "design verdict",
        rows.iter()
            .map(|(_, e)| if e.pass { "PASS" } else { "FAIL" }.to_string()),
    );
    c
}

/// The sensitivities at the answer.
fn sensitivity_cols(r: &SizingResult) -> Cols {
    let s = &r.sensitivities;
    let mut c = Cols::default();
    c.str("zone", s.iter().map(|s| s.zone.clone()));
    c.f64("d peak g per +1% [g]", s.iter().map(|s| s.peak_g_per_pct));
    c.f64(
        "d crush / available per +1% [-]",
        s.iter().map(|s| s.crush_ratio_per_pct),
    );
    c
}

/// The verdict in one word: FEASIBLE; DID NOT FINISH when drops of the full study at the answer
/// did not finish (nothing is established); INFEASIBLE otherwise.
pub fn verdict(r: &SizingResult) -> &'static str {
    caskdrop::report::size::size_verdict(r)
}

/// The sized deck: the deck's text with the sized strengths under a header saying how it was
/// sized (as `caskdrop size --out` writes it, the header naming this call), parsed back to
/// check that it carries them (the library's [`caskdrop::commands::sized_deck_text`]).
fn sized_deck(deck: &PyDeck, r: &SizingResult, study: &Study, call: &str) -> PyResult<String> {
    let header = caskdrop::commands::DeckHeader {
        lines: vec![format!("Sized by: {call}")],
        dir: deck.base_dir.clone(),
    };
    caskdrop::commands::sized_deck_text(&deck.text, &deck.name, study, r, &header)
        .map_err(|e| errors::compute(e.to_string()))
}

/// The sizing as Python data.
fn result_to_py<'py>(
    py: Python<'py>,
    deck: &PyDeck,
    study: &Study,
    r: &SizingResult,
    window: Option<(&Study, &StrengthWindow)>,
    call: &str,
    timing: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    // what `caskdrop --units si size` prints: its tables, then the verdict (and why)
    let mut text = String::new();
    for t in size_tables(r, UnitSystem::Si, study.package.acceptance.peak_g) {
        text += &t.to_text();
        text += "\n";
    }
    for l in size_verdict_lines(r, UnitSystem::Si, timing) {
        text += &l;
        text += "\n";
    }
    d.set_item("text", text)?;
    d.set_item("feasible", r.feasible)?;
    d.set_item("verdict", verdict(r))?;
    d.set_item("zones", zones_cols(r).to_py(py)?)?;
    d.set_item("envelope", envelope_cols(r).to_py(py)?)?;
    d.set_item("sensitivities", sensitivity_cols(r).to_py(py)?)?;
    d.set_item("before", to_py(py, &r.before)?)?;
    d.set_item("after", to_py(py, &r.after)?)?;
    d.set_item("bindings", to_py(py, &r.bindings)?)?;
    let reasons: Vec<String> = r
        .bindings
        .iter()
        .map(|b| b.describe(UnitSystem::Si))
        .collect();
    d.set_item("reasons", reasons)?;
    d.set_item("objective", r.objective.name())?;
    d.set_item("objective_text", r.objective.describe())?;
    d.set_item("margin_g", r.margins.g)?;
    d.set_item("margin_crush", r.margins.crush)?;
    d.set_item("limit_g", study.package.acceptance.peak_g)?;
    d.set_item("evaluations", r.evaluations)?;
    d.set_item("full_envelopes", r.full_envelopes)?;
    d.set_item("rounds", r.rounds)?;
    d.set_item("working_drops", r.working_drops)?;
    d.set_item("threads", r.threads)?;
    d.set_item("theta_step", study.theta_step_deg)?;
    d.set_item("model", caskdrop::report::model_text(&study.options.model))?;
    // as the CLI: no deck is written when nothing passes
    let text = if r.feasible {
        Some(sized_deck(deck, r, study, call)?)
    } else {
        None
    };
    d.set_item("deck_text", text)?;
    match window {
        Some((s, w)) => d.set_item("window", window_to_py(py, s, w)?)?,
        None => d.set_item("window", py.None())?,
    }
    Ok(d)
}

/// Size the zone crush strengths (`caskdrop size`): the declaration as the library's strings
/// (None: every zone varied, the deck's strength / 4 to x 4, no tie), then the strength
/// window at the answer (factors None: the default 0.5..2.0; `window=false`: none).
#[pyfunction]
#[pyo3(signature = (
        deck, vary=None, bounds=None, tie=None, margin="crush=0%,g=0%", objective="max-margin",
        theta_step=1.0, screen_step=5.0, angles=None, max_evaluations=60, model="planar",
        friction=None, paper_spin=false, window=true, window_factors=None, progress=None,
        call="caskdrop (Python) Deck.size()".to_string()
    ))]
#[allow(clippy::too_many_arguments)]
pub fn size<'py>(
    py: Python<'py>,
    deck: PyRef<'py, PyDeck>,
    vary: Option<&str>,
    bounds: Option<&str>,
    tie: Option<&str>,
    margin: &str,
    objective: &str,
    theta_step: f64,
    screen_step: f64,
    angles: Option<Vec<f64>>,
    max_evaluations: usize,
    model: &str,
    friction: Option<&Bound<'py, PyAny>>,
    paper_spin: bool,
    window: bool,
    window_factors: Option<Vec<f64>>,
    progress: Option<Py<PyAny>>,
    call: String,
) -> PyResult<Bound<'py, PyDict>> {
    if deck.scale != 1.0 {
        return Err(errors::input(format!(
            "size: the deck is a replica at scale {}; size the full-size deck (the sized deck is \
             written at full size, and a replica's drops do not scale exactly: gravity does not)",
            deck.scale
        )));
    }
    let (lo, hi) = EVALUATIONS_RANGE;
    if !(lo..=hi).contains(&max_evaluations) {
        return Err(errors::input(format!(
            "max_evaluations {max_evaluations}: expected a whole number from {lo} to {hi}"
        )));
    }
    check_step(screen_step).map_err(|e| errors::input(format!("screen_step: {e}")))?;
    let vary = match vary {
        Some(v) => parse::<VaryList>("vary", v)?.0,
        None => zone_strengths(&deck.package)
            .into_iter()
            .map(|(z, _)| z)
            .collect(),
    };
    let spec = SizingSpec {
        vary,
        bounds: bounds
            .map(|b| parse::<BoundList>("bounds", b))
            .transpose()?
            .map(|b| b.0)
            .unwrap_or_default(),
        ties: tie
            .map(|t| parse::<TieList>("tie", t))
            .transpose()?
            .map(|t| t.0)
            .unwrap_or_default(),
        margins: parse::<Margins>("margin", margin)?,
        objective: parse::<Objective>("objective", objective)?,
        max_evaluations,
        screen_step_deg: screen_step,
    };
    let ks = factors_or_default(window_factors);
    let start = Instant::now();
    let st = study(py, &deck, theta_step, angles, model, friction, paper_spin)?;
    let areas_s = start.elapsed().as_secs_f64();
    type Sized = (SizingResult, Option<(Study, StrengthWindow)>, String);
    let (r, w, timing) = with_messages(py, progress, |cb| -> Result<Sized, SizingError> {
        let r = run_sizing(&st, &spec, cb)?;
        // as the CLI's SIZING line (the window after it is not counted)
        let total_s = start.elapsed().as_secs_f64();
        let timing = format!(
            "{total_s:.1} s in all ({areas_s:.1} s areas and curves once, {} working-set evaluations, {} full-study envelopes, {} rounds) on {} threads",
            r.evaluations, r.full_envelopes, r.rounds, r.threads
        );
        if !window {
            return Ok((r, None, timing));
        }
        cb("strength window at the sized strengths");
        let sized = st.restrength(&with_strengths(&st.package, &r.strengths()))?;
        let w = window_of(
            &sized,
            &ks,
            spec.margins,
            screen_step.max(st.theta_step_deg),
        )?;
        Ok((r, Some((sized, w)), timing))
    })?
    .map_err(sizing_err)?;
    let w = w.as_ref().map(|(s, w)| (s, w));
    result_to_py(py, &deck, &st, &r, w, &call, &timing)
}

/// The strength window of this deck (the table `caskdrop report` writes as
/// strength_window.csv): a common factor k on every zone's crush strength, the envelope's
/// highest peak g and deepest crush per factor, on the special angles and the sweep angles
/// that are multiples of `step` (None: 5 deg or the sweep step, whichever is larger, as the
/// report), each distinct tolerance case once.
#[pyfunction]
#[pyo3(signature = (
        deck, factors=None, theta_step=1.0, step=None, margin="crush=0%,g=0%", angles=None,
        model="planar", friction=None, paper_spin=false
    ))]
#[allow(clippy::too_many_arguments)]
pub fn strength_window<'py>(
    py: Python<'py>,
    deck: PyRef<'py, PyDeck>,
    factors: Option<Vec<f64>>,
    theta_step: f64,
    step: Option<f64>,
    margin: &str,
    angles: Option<Vec<f64>>,
    model: &str,
    friction: Option<&Bound<'py, PyAny>>,
    paper_spin: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let margins = parse::<Margins>("margin", margin)?;
    let ks = factors_or_default(factors);
    let st = study(py, &deck, theta_step, angles, model, friction, paper_spin)?;
    let step = step.unwrap_or(5f64.max(st.theta_step_deg));
    let w = py
        .detach(|| window_of(&st, &ks, margins, step))
        .map_err(sizing_err)?;
    window_to_py(py, &st, &w)
}
