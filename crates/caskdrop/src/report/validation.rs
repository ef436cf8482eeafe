//! Tables of the validation against the drop tests (Table 1 of the paper), of the similitude
//! check and of the cross-validation, in the chosen unit system. Decelerations are accelerometer
//! readings: the contact force over the weight, z F / (M g).

use super::model_text;
use crate::deck::significant;
use crate::table::{f, num, q, Cell, Fmt, Table};
use crate::units::{Shown, UnitSystem, INCH};
use crate::validation::AccelAt;
use crate::validation::CrossReport;
use crate::validation::{CaseResult, DecelBand, Quantity, SimilitudeReport, ValidationReport};

/// The note every table with decelerations carries.
const DECEL_NOTE: &str =
    "decel: the contact force over the weight, z F / (M g) (an accelerometer reading)";

/// A Table 1 value (in, g or ms, as the tests file holds it) as a cell in unit system `u`.
fn value_cell(qn: Quantity, x: f64, u: UnitSystem) -> Cell {
    match qn {
        Quantity::Crush => q(u, Shown::Length, x * INCH),
        Quantity::Decel => num(x, 1),
        Quantity::Duration => num(x, 1),
    }
}

/// The unit of a Table 1 quantity in unit system `u`.
fn value_unit(qn: Quantity, u: UnitSystem) -> &'static str {
    match qn {
        Quantity::Crush => u.length_unit(),
        Quantity::Decel => "g",
        Quantity::Duration => "ms",
    }
}

fn opt_pct(x: Option<f64>) -> Cell {
    x.map_or(Cell::Empty, |v| num(v, 1))
}

/// Table 1 side by side, in unit system `u`: per case, quantity and measured reading,
/// caskdrop, the paper, measured, both errors and a flag (bottoming, failed run). A quantity
/// measured twice (B's duration) has a row per reading. Notes: the summary, the source,
/// "geometry inferred".
pub fn validation_table(r: &ValidationReport, u: UnitSystem) -> Table {
    validation_table_titled(
        r,
        &format!(
            "caskdrop validate: {} against Table 1, {}, deceleration (contact force over weight) at the {}, test article at scale {} (9 m drop) scaled to full size",
            r.package,
            model_text(&r.model),
            match r.accel_at {
                AccelAt::Cg => "CG",
                AccelAt::ImpactEnd => "impact end",
            },
            r.scale
        ),
        u,
    )
}

/// [`validation_table`] with another title.
pub fn validation_table_titled(r: &ValidationReport, title: &str, u: UnitSystem) -> Table {
    let mut t = Table::new(
        title,
        &[
            "case",
            "test",
            "theta [deg]",
            "quantity",
            "unit",
            "reading",
            "caskdrop",
            "paper",
            "measured",
            "caskdrop err [%]",
            "paper err [%]",
            "flag",
        ],
    );
    for c in &r.cases {
        let flag = match (&c.caskdrop, &c.failure) {
            (_, Some(e)) => format!("RUN FAILED: {e}"),
            (Some(p), None) => match p.bottoming_in {
                Some(d) => format!(
                    "BOTTOMS OUT at {} (available {})",
                    u.show(Shown::Length, d * INCH),
                    u.show(Shown::Length, p.available_in * INCH)
                ),
                None => String::new(),
            },
            (None, None) => String::new(),
        };
        for qn in Quantity::ALL {
            let name = match qn {
                Quantity::Crush if c.external_crush => "external crush",
                Quantity::Crush => "crush",
                Quantity::Decel => "deceleration",
                Quantity::Duration => "duration",
            };
            let readings = qn.readings(&c.measured);
            let ours = c.caskdrop_errors(qn);
            let papers = c.paper_errors(qn);
            for (k, m) in readings.iter().enumerate() {
                t.row(vec![
                    c.id.clone().into(),
                    c.kind.describe().into(),
                    num(c.theta_deg, 1),
                    name.into(),
                    value_unit(qn, u).into(),
                    (k + 1).into(),
                    c.caskdrop
                        .as_ref()
                        .map_or(Cell::Empty, |p| value_cell(qn, qn.of(p), u)),
                    c.paper
                        .as_ref()
                        .map_or(Cell::Empty, |p| value_cell(qn, qn.of_paper(p), u)),
                    value_cell(qn, *m, u),
                    ours.get(k).map_or(Cell::Empty, |e| num(*e, 1)),
                    papers.get(k).map_or(Cell::Empty, |e| num(*e, 1)),
                    if flag.is_empty() {
                        Cell::Empty
                    } else {
                        flag.clone().into()
                    },
                ]);
            }
        }
    }
    for s in &r.summary {
        t.note(format!(
            "mean |error| {}: caskdrop {} % ({} cases), paper {} % ({} cases)",
            s.quantity.key(),
            f(s.caskdrop_mae, 1),
            s.caskdrop_cases,
            f(s.paper_mae, 1),
            s.paper_cases
        ));
    }
    t.note("a quantity measured twice (B's duration, 61 and 45.2 ms) has a row per reading with the error against each; each weighs half in the mean");
    t.note(
        "deceleration: the contact force over the weight, z F / (M g) (an accelerometer reading)",
    );
    t.note(format!("measured and paper columns: {}", r.source));
    if let Some(n) = &r.inferred {
        t.note(n.clone());
    }
    t
}

/// The slapdown impacts' decelerations as a band from the CG to the struck end, with the
/// measured value placed in it (None without a slapdown case that ran).
pub fn band_table(r: &ValidationReport) -> Option<Table> {
    let bands: Vec<DecelBand> = r.cases.iter().filter_map(CaseResult::band).collect();
    if bands.is_empty() {
        return None;
    }
    let mut t = Table::new(
        "slapdown decelerations as a band (full size): caskdrop at the CG and at the struck end, the measurement placed in the band",
        &[
            "case",
            "CG [g]",
            "struck end [g]",
            "measured [g]",
            "measured vs band",
            "outside [%]",
        ],
    );
    for b in &bands {
        t.row(vec![
            b.id.clone().into(),
            num(b.cg_g, 1),
            num(b.end_g, 1),
            num(b.measured_g, 1),
            b.verdict.into(),
            num(b.outside_percent, 1),
        ]);
    }
    t.note("deceleration: the contact force over the weight, z F / (M g), at the CG; at the struck end the CG's plus the vertical component of alpha x r - omega^2 r (an accelerometer reading there)");
    t.note("the paper does not say where its accelerometers were: a reading anywhere between the CG and the struck end lies in the band; outside: (measured - nearer edge) / nearer edge");
    Some(t)
}

/// The mean |error| summary as a table (quantity, caskdrop, paper).
pub fn summary_table(r: &ValidationReport) -> Table {
    let mut t = Table::new(
        "mean absolute error over the cases",
        &[
            "quantity",
            "caskdrop [%]",
            "caskdrop cases",
            "paper [%]",
            "paper cases",
        ],
    );
    for s in &r.summary {
        t.row(vec![
            s.quantity.key().into(),
            num(s.caskdrop_mae, 1),
            s.caskdrop_cases.into(),
            num(s.paper_mae, 1),
            s.paper_cases.into(),
        ]);
    }
    t
}

/// One row per fold: fitted and held-out cases, mean |error| of each quantity over the
/// fitted cases and over the held-out ones, the fitted values, and the fit's problem.
pub fn cross_folds_table(r: &CrossReport) -> Table {
    let mut t = Table::new(
        format!(
            "cross-validation: {} ({} strain), {} fitted on each fold; mean |error| over the fitted and over the held-out (predicted) cases",
            r.package,
            r.strain.text(),
            r.fit.join(", ")
        ),
        &[
            "fitted",
            "held out",
            "fitted decel [%]",
            "fitted crush [%]",
            "fitted duration [%]",
            "predicted decel [%]",
            "predicted crush [%]",
            "predicted duration [%]",
            "fitted values",
            "problem",
        ],
    );
    for f in &r.folds {
        let mut row: Vec<Cell> = vec![f.fitted.join("+").into(), f.held_out.join(", ").into()];
        for ids in [&f.fitted, &f.held_out] {
            for q in Quantity::ALL {
                row.push(opt_pct(f.mean_abs(ids, q)));
            }
        }
        row.push(
            f.params
                .iter()
                .map(|p| format!("{} = {} {}", p.name, significant(p.value, 4), p.unit))
                .collect::<Vec<_>>()
                .join("; ")
                .into(),
        );
        row.push(f.problem.clone().map_or(Cell::Empty, Cell::from));
        t.row(row);
    }
    for f in &r.folds {
        for w in &f.warnings {
            t.note(format!("fold {}: WARNING: {w}", f.fitted.join("+")));
        }
    }
    t.note("error = (caskdrop - measured) / measured; a case's error is the mean |error| over its readings (B's two durations); a fold's the mean over its cases");
    t.note(DECEL_NOTE);
    t
}

/// Every case of every fold: the prediction, the measurement and the error, with the
/// case's role in the fold (fitted or held out).
pub fn cross_cases_table(r: &CrossReport) -> Table {
    let mut t = Table::new(
        "cross-validation, case by case (full size; Table 1 units: g, in, ms)",
        &[
            "fold",
            "case",
            "role",
            "quantity",
            "caskdrop",
            "measured",
            "error [%]",
            "band CG .. struck end [g]",
            "measured vs band",
            "flag",
        ],
    );
    for f in &r.folds {
        for c in &f.cases {
            let role = if f.fitted.contains(&c.id) {
                "fitted"
            } else {
                "held out"
            };
            let band = c.band();
            for q in Quantity::ALL {
                let readings = q.readings(&c.measured);
                let errs = c.caskdrop_errors(q);
                for (k, m) in readings.iter().enumerate() {
                    let flag = match (&c.caskdrop, &c.failure) {
                        (_, Some(e)) => format!("did not finish: {e}"),
                        (Some(p), None) if p.bottoming_in.is_some() => "BOTTOMS OUT".into(),
                        _ => String::new(),
                    };
                    t.row(vec![
                        f.fitted.join("+").into(),
                        c.id.clone().into(),
                        role.into(),
                        q.key().into(),
                        c.caskdrop.as_ref().map_or(Cell::Empty, |p| num(q.of(p), 2)),
                        num(*m, 2),
                        errs.get(k).map_or(Cell::Empty, |e| num(*e, 1)),
                        band.as_ref()
                            .filter(|_| q == Quantity::Decel)
                            .map_or(Cell::Empty, |b| {
                                format!("{:.1} .. {:.1}", b.cg_g.min(b.end_g), b.cg_g.max(b.end_g))
                                    .into()
                            }),
                        band.as_ref()
                            .filter(|_| q == Quantity::Decel)
                            .map_or(Cell::Empty, |b| {
                                if b.verdict == "inside" {
                                    "inside".into()
                                } else {
                                    format!("{} by {:.1} %", b.verdict, b.outside_percent.abs())
                                        .into()
                                }
                            }),
                        if flag.is_empty() {
                            Cell::Empty
                        } else {
                            flag.into()
                        },
                    ]);
                }
            }
        }
    }
    t.note(DECEL_NOTE);
    t.note("band: a slapdown impact's peak deceleration at the CG and at the struck end (the paper does not say where its accelerometers were); the compared value is the CG's unless the run says otherwise");
    t
}

/// The leave-one-out summary (None without a leave-one-out set of folds).
pub fn cross_loo_table(r: &CrossReport) -> Option<Table> {
    if r.loo.is_empty() {
        return None;
    }
    let mut t = Table::new(
        format!(
            "leave-one-out ({} strain): mean |error| of each case predicted by the fit on the other four, beside the fitted cases' and the paper's",
            r.strain.text()
        ),
        &[
            "quantity",
            "predicted (held out) [%]",
            "cases",
            "fitted [%]",
            "paper [%]",
        ],
    );
    for s in &r.loo {
        t.row(vec![
            s.quantity.key().into(),
            opt_pct(s.predictive),
            s.predictive_cases.into(),
            opt_pct(s.fitted),
            opt_pct(s.paper),
        ]);
    }
    t.note("paper: its own prediction's error against the same measurements (Table 1)");
    t.note(DECEL_NOTE);
    Some(t)
}

/// Every table, in the order printed.
pub fn cross_tables(r: &CrossReport) -> Vec<Table> {
    let mut v = vec![cross_folds_table(r)];
    v.extend(cross_loo_table(r));
    v.push(cross_cases_table(r));
    v
}

/// The similitude check as a table, in unit system `u`: per case and quantity, full size, the
/// replica scaled up and their difference (the effect of gravity, which does not scale).
pub fn similitude_table(r: &SimilitudeReport, u: UnitSystem) -> Table {
    let s = r.scale;
    let mut t = Table::new(
        format!(
            "similitude: {} run at full size directly and at scale {s} scaled up ({})",
            r.package,
            model_text(&r.model)
        ),
        &[
            "case",
            "test",
            "quantity",
            "unit",
            "full scale",
            "scale s scaled up",
            "difference [%]",
            "note",
        ],
    );
    for row in &r.rows {
        let q = row.quantity;
        let cell = |v: Option<f64>| match (q, v) {
            (Quantity::Crush, Some(x)) => Cell::Num(
                u.length(x * INCH),
                Fmt::Fixed(match u {
                    UnitSystem::Us => 3,
                    UnitSystem::Si => 2,
                }),
            ),
            (_, Some(x)) => num(x, 2),
            (_, None) => Cell::Empty,
        };
        let failed = row.full_scale.is_none() || row.replica_scaled_up.is_none();
        t.row(vec![
            row.id.clone().into(),
            row.test.clone().into(),
            q.key().into(),
            value_unit(q, u).into(),
            cell(row.full_scale),
            cell(row.replica_scaled_up),
            row.difference_percent.map_or(Cell::Empty, |x| num(x, 2)),
            if failed {
                "RUN FAILED".into()
            } else {
                Cell::Empty
            },
        ]);
    }
    t.note(format!("scale s = {s}"));
    t.note("decel: the contact force over the weight, z F / (M g) (an accelerometer reading)");
    t.note(format!("replica scaling: a x {s}, crush / {s}, duration / {s}; exact without gravity, so the difference is gravity's effect (the replica's 1 g is {s} g at full size)"));
    if let Some(n) = &r.inferred {
        t.note(n.clone());
    }
    t
}

/// The units note of the validation's JSON files.
const TABLE1_UNITS: &str =
    "Table 1's: deceleration g (contact force over weight), crush in, duration ms; errors %";

/// `validation.json`: the run's metadata, the units, the validation with every case, its table
/// and the similitude rows when run.
pub fn validation_json(
    r: &ValidationReport,
    similitude: Option<&SimilitudeReport>,
    u: UnitSystem,
    meta: &crate::table::Metadata,
) -> serde_json::Value {
    let mut json = serde_json::json!({
        "metadata": meta,
        "units": TABLE1_UNITS,
        "validation": r,
        "table": validation_table(r, u).to_json_with(None),
    });
    if let Some(s) = similitude {
        json["similitude"] = serde_json::to_value(&s.rows).unwrap_or_default();
    }
    json
}

/// `validation.md`: the validation table, the error summary, the slapdown band and the
/// similitude table when run, as Markdown.
pub fn validation_markdown(
    r: &ValidationReport,
    similitude: Option<&SimilitudeReport>,
    u: UnitSystem,
) -> String {
    let mut md = validation_table(r, u).to_markdown();
    md.push('\n');
    md.push_str(&summary_table(r).to_markdown());
    if let Some(b) = band_table(r) {
        md.push('\n');
        md.push_str(&b.to_markdown());
    }
    if let Some(s) = similitude {
        md.push('\n');
        md.push_str(&similitude_table(s, u).to_markdown());
    }
    md
}

/// `cross.json`: the run's metadata, the units, every fold and the tables.
pub fn cross_json(r: &CrossReport, meta: &crate::table::Metadata) -> serde_json::Value {
    serde_json::json!({
        "metadata": meta,
        "units": TABLE1_UNITS,
        "cross_validation": r,
        "tables": cross_tables(r).iter().map(|t| t.to_json_with(None)).collect::<Vec<_>>(),
    })
}
