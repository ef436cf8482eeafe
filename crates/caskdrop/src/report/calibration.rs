//! Tables of a calibration (`caskdrop calibrate`): the fitted values with their intervals, the
//! residuals and the sensitivities, in the chosen unit system.

use crate::table::{num, Cell, Fmt, Table};
use crate::units::{UnitSystem, INCH, PSI};
use crate::validation::CalibrationReport;
use crate::validation::Quantity;

/// The note every table with decelerations carries.
const DECEL_NOTE: &str =
    "decel: the contact force over the weight, z F / (M g) (an accelerometer reading)";

/// Fitted values, units, confidence intervals, bounds, in unit system `u` (crush strengths
/// in psi or MPa).
pub fn calibration_params_table(r: &CalibrationReport, u: UnitSystem) -> Table {
    let mut t = Table::new(
        format!(
            "caskdrop calibrate: {} parameter{} fitted to cases {} (weights decel {}, crush {}, duration {})",
            r.params.len(),
            if r.params.len() == 1 { "" } else { "s" },
            r.cases.join(", "),
            r.weights.decel,
            r.weights.crush,
            r.weights.duration
        ),
        &[
            "parameter",
            "unit",
            "start",
            "fitted",
            "95 % CI lo",
            "95 % CI hi",
            "lower bound",
            "upper bound",
            "note",
        ],
    );
    // the value (in the parameter's display unit) in the unit system's unit
    let conv = |unit: &str| -> (String, f64) {
        match (unit, u) {
            ("psi", UnitSystem::Si) => ("MPa".into(), PSI / 1e6),
            _ => (unit.to_string(), 1.0),
        }
    };
    let g = |x: f64| -> Cell {
        if x.abs() >= 1e6 || (x != 0.0 && x.abs() < 1e-4) {
            Cell::Num(x, Fmt::Sci(3))
        } else {
            Cell::Num(x, Fmt::Sig(5))
        }
    };
    for q in &r.params {
        let (unit, k) = conv(&q.unit);
        t.row(vec![
            q.name.clone().into(),
            unit.into(),
            g(q.initial * k),
            g(q.value * k),
            q.ci95.map_or(Cell::Empty, |(a, _)| g(a * k)),
            q.ci95.map_or(Cell::Empty, |(_, b)| g(b * k)),
            g(q.bounds.0 * k),
            g(q.bounds.1 * k),
            q.at_bound.map_or(Cell::Empty, |s| {
                format!("AT {} BOUND", s.to_uppercase()).into()
            }),
        ]);
    }
    for (fo, le, ratio) in &r.ties {
        let found = r.values.iter().find(|(p, _)| &p.name == fo);
        let (unit, k) = conv(found.map_or("", |(p, _)| p.unit().0));
        let v = found.map_or(f64::NAN, |(p, v)| p.display(*v));
        t.row(vec![
            fo.clone().into(),
            unit.into(),
            Cell::Empty,
            g(v * k),
            Cell::Empty,
            Cell::Empty,
            Cell::Empty,
            Cell::Empty,
            format!("tied: {fo} = {ratio:.4} x {le}").into(),
        ]);
    }
    let s = &r.solver;
    t.note(format!(
        "solver: bounded Levenberg-Marquardt in ln(parameter); {} after {} iterations, {} model evaluations; cost 1/2 sum r^2 {:.4e} -> {:.4e}",
        if s.converged { format!("converged ({})", s.reason) } else { format!("NOT CONVERGED ({})", s.reason) },
        s.iterations,
        s.evaluations,
        s.initial_cost,
        s.cost
    ));
    t.note(format!(
        "starts (deck values x factor, or scattered over deck / 2 .. deck x 2; final cost): {}",
        r.starts
            .iter()
            .map(|(m, c, ok)| format!(
                "{m} -> {c:.4e}{}",
                if *ok { "" } else { " (not converged)" }
            ))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    for w in &r.warnings {
        t.note(format!("WARNING: {w}"));
    }
    if let Some(n) = &r.after.inferred {
        t.note(n.clone());
    }
    t
}

/// Residuals per case and quantity, in unit system `u`.
pub fn calibration_residuals_table(r: &CalibrationReport, u: UnitSystem) -> Table {
    let mut t = Table::new(
        "residuals at the solution (full size)",
        &[
            "case",
            "quantity",
            "unit",
            "predicted",
            "measured",
            "error [%]",
            "weight [-]",
        ],
    );
    for r in &r.residuals {
        let (unit, k, d) = match r.quantity {
            Quantity::Crush => (
                u.length_unit(),
                u.length(INCH),
                if u == UnitSystem::Us { 2 } else { 1 },
            ),
            Quantity::Decel => ("g", 1.0, 2),
            Quantity::Duration => ("ms", 1.0, 2),
        };
        t.row(vec![
            r.id.clone().into(),
            r.quantity.key().into(),
            unit.into(),
            num(r.predicted * k, d),
            num(r.measured * k, d),
            num(r.error_percent, 2),
            num(r.weight, 3),
        ]);
    }
    t.note(DECEL_NOTE);
    t
}

/// Elasticities d ln y / d ln p at the solution.
pub fn calibration_sensitivity_table(r: &CalibrationReport) -> Table {
    let mut h = vec!["case".to_string(), "quantity".to_string()];
    h.extend(r.sensitivity.params.iter().cloned());
    let hr: Vec<&str> = h.iter().map(String::as_str).collect();
    let mut t = Table::new(
        "sensitivity at the solution: d ln(prediction) / d ln(parameter)",
        &hr,
    );
    for (id, q, e) in &r.sensitivity.rows {
        let mut row: Vec<Cell> = vec![id.clone().into(), q.key().into()];
        row.extend(e.iter().map(|x| num(*x, 3)));
        t.row(row);
    }
    t.note("1 % more of the parameter changes the prediction by (value) %; a case no parameter moves cannot be fitted by them");
    t.note(DECEL_NOTE);
    t
}

/// Every table of a calibration, in the order printed: the fitted values, the residuals, the
/// sensitivities, Table 1 before and after.
pub fn calibration_tables(r: &CalibrationReport, u: UnitSystem) -> Vec<Table> {
    vec![
        calibration_params_table(r, u),
        calibration_residuals_table(r, u),
        calibration_sensitivity_table(r),
        super::validation::validation_table_titled(&r.before, "Table 1 before calibration", u),
        super::validation::validation_table_titled(&r.after, "Table 1 after calibration", u),
    ]
}

/// `calibration.json`: the run's metadata, the units, the fit and its tables.
pub fn calibration_json(
    r: &CalibrationReport,
    u: UnitSystem,
    meta: &crate::table::Metadata,
) -> serde_json::Value {
    serde_json::json!({
        "metadata": meta,
        "units": "fitted values in each parameter's own unit (psi for crush strengths, s/m for dynamic.b); Table 1's: deceleration g (contact force over weight), crush in, duration ms",
        "calibration": r,
        "tables": calibration_tables(r, u).iter().map(|t| t.to_json_with(None)).collect::<Vec<_>>(),
    })
}
