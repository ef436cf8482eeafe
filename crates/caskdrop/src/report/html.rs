//! The design report: one self-contained HTML page (inline CSS and SVG, no network) that a
//! designer can hand to a reviewer, and every table of it for CSV/JSON files.
//!
//! Each plot sits in `<figure class="plot" id="plot-NAME">`; a small inline script counts the
//! figures whose SVG is missing and records the result (and any script error) in
//! `body[data-plot-check]`, which `scripts/check-report.sh` reads from the DOM Chromium renders.

use super::fd::inferred_note;
use super::plots;
use super::table::{num, q, trim, Cell, Table};
use crate::crush::{drop_angle, CrushCurve};
use crate::design::attachment::AttachmentDemand;
use crate::design::cases::{apply_case, celsius, nominal_case};
use crate::design::monte_carlo::McResult;
use crate::design::study::{Envelope, Study};
use crate::design::tables::{
    attachment_table, governing_table, monte_carlo_tables, points_table, tolerance_table,
};
use crate::material::{DynamicLaw, PressureLaw};
use crate::package::End;
use crate::plot::PlotError;
use crate::units::{Shown, UnitSystem};

/// Why the report cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    /// a plot failed
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// a re-run drop or a curve failed
    #[error(transparent)]
    Design(#[from] crate::design::DesignError),
}

/// What the report is built from.
pub struct ReportInput<'a> {
    /// the study (package, cases, cached curves)
    pub study: &'a Study,
    /// its envelope
    pub envelope: &'a Envelope,
    /// attachment demand at the governing cases
    pub attachment: &'a [(usize, Vec<AttachmentDemand>)],
    /// Monte Carlo result, if run
    pub monte_carlo: Option<&'a McResult>,
    /// validation tables (predicted vs measured), when a validation module provides them; None
    /// shows how to run `caskdrop validate`
    pub validation: Option<&'a [Table]>,
    /// where the deck came from
    pub source: &'a str,
    /// the command line that made the report
    pub command: &'a str,
    /// the tool's version
    pub version: &'a str,
    /// units of every table and plot
    pub units: UnitSystem,
    /// the verdict by criterion (attachment included)
    pub verdict: &'a crate::design::DesignVerdict,
    /// the run's metadata (version, deck hash, command, model, units, date)
    pub metadata: &'a super::table::Metadata,
    /// the deck's text, echoed in the report
    pub deck_text: &'a str,
}

/// The built report.
pub struct Report {
    /// the page
    pub html: String,
    /// (file stem, table) of every table on the page
    pub tables: Vec<(String, Table)>,
    /// (file stem, SVG) of every plot on the page
    pub plots: Vec<(String, String)>,
}

/// Escape text for HTML: & < > " '.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

/// A table as HTML (title as caption, notes under it, FAIL cells marked).
pub fn table_html(t: &Table, id: &str) -> String {
    let mut o = format!("<div class=\"table\" id=\"table-{}\"><table>", escape(id));
    o.push_str(&format!(
        "<caption>{}</caption><thead><tr>",
        escape(&t.title)
    ));
    for h in &t.headers {
        o.push_str(&format!("<th>{}</th>", escape(h)));
    }
    o.push_str("</tr></thead><tbody>");
    for r in &t.rows {
        o.push_str("<tr>");
        for c in r {
            let text = c.shown();
            let cls = if text.contains("FAIL") || text.contains("BOTTOMS") {
                " class=\"fail\""
            } else if text == "pass" || text == "PASS" {
                " class=\"pass\""
            } else if text == "did not finish" || text == "drop failed" {
                " class=\"dnf\""
            } else if c.is_number() {
                ""
            } else {
                " class=\"text\""
            };
            o.push_str(&format!("<td{cls}>{}</td>", escape(&text)));
        }
        o.push_str("</tr>");
    }
    o.push_str("</tbody></table>");
    for n in &t.notes {
        o.push_str(&format!("<p class=\"note\">{}</p>", escape(n)));
    }
    o.push_str(&format!(
        "<p class=\"files\">as CSV: <code>{id}.csv</code>, JSON: <code>{id}.json</code></p></div>"
    ));
    o
}

fn figure(name: &str, caption: &str, svg: &str) -> String {
    format!(
        "<figure class=\"plot\" id=\"plot-{}\">{}<figcaption>{} (file <code>{}.svg</code>)</figcaption></figure>",
        escape(name),
        svg.trim_start_matches(|c: char| c != '<'),
        escape(caption),
        escape(name)
    )
}

/// The inputs, echoed with units: package, acceptance, limiters, zones, materials, study. One
/// row per input: a number in "value" with its "unit", or a word in "setting".
pub fn inputs_table(s: &Study, u: UnitSystem) -> Table {
    let p = &s.package;
    let mut t = Table::new(
        format!("Inputs: {} (units: {u})", p.name),
        &["item", "value", "unit", "setting"],
    );
    let qrow = |t: &mut Table, a: String, what: Shown, v: f64| {
        t.row(vec![
            a.into(),
            q(u, what, v),
            u.unit(what).into(),
            Cell::Empty,
        ])
    };
    let nrow =
        |t: &mut Table, a: String, v: Cell| t.row(vec![a.into(), v, "-".into(), Cell::Empty]);
    let trow = |t: &mut Table, a: String, v: String| {
        t.row(vec![a.into(), Cell::Empty, Cell::Empty, v.into()])
    };
    qrow(&mut t, "package mass M".into(), Shown::Mass, p.mass);
    qrow(
        &mut t,
        "transverse inertia about the CG I".into(),
        Shown::Inertia,
        p.inertia,
    );
    qrow(&mut t, "CG from the datum".into(), Shown::Length, p.cg);
    qrow(&mut t, "drop height h".into(), Shown::Height, p.drop_height);
    qrow(
        &mut t,
        "impact speed V0 = sqrt(2 g h)".into(),
        Shown::Velocity,
        p.impact_speed(),
    );
    qrow(
        &mut t,
        "acceptance: peak deceleration limit (CG)".into(),
        Shown::Decel,
        p.acceptance.peak_g,
    );
    trow(
        &mut t,
        "acceptance: no overpack contact".into(),
        "crush < available crush".into(),
    );
    for end in [End::Top, End::Bottom] {
        let l = p.limiter(end);
        let n = end.name();
        qrow(&mut t, format!("{n} limiter mass"), Shown::Mass, l.mass);
        qrow(
            &mut t,
            format!("{n} limiter centroid s"),
            Shown::Length,
            l.centroid_s,
        );
        qrow(
            &mut t,
            format!("{n} limiter unloading stiffness"),
            Shown::Stiffness,
            l.unloading_stiffness,
        );
        match l.attachment {
            Some(a) => {
                qrow(
                    &mut t,
                    format!("{n} attachment axial capacity"),
                    Shown::Force,
                    a.axial,
                );
                qrow(
                    &mut t,
                    format!("{n} attachment transverse capacity"),
                    Shown::Force,
                    a.transverse,
                );
            }
            None => trow(
                &mut t,
                format!("{n} attachment capacity"),
                "not declared".into(),
            ),
        }
        for z in &l.geometry.zones.zones {
            qrow(
                &mut t,
                format!(
                    "{n} zone {} crush strength ({:?} cells, material {})",
                    z.name,
                    z.cells,
                    p.materials.get(z.material).map_or("?", |m| m.name.as_str())
                ),
                Shown::Pressure,
                z.crush_strength,
            );
        }
    }
    for m in &p.materials {
        let mn = &m.name;
        match &m.law {
            PressureLaw::Analytic {
                elastic_strain,
                lockup_strain,
                lockup_stiffness,
            } => {
                trow(
                    &mut t,
                    format!("material {mn} pressure law"),
                    "analytic".into(),
                );
                nrow(
                    &mut t,
                    format!("material {mn} elastic strain eps_e"),
                    num(*elastic_strain, 4),
                );
                nrow(
                    &mut t,
                    format!("material {mn} lock-up strain eps_L"),
                    num(*lockup_strain, 4),
                );
                nrow(
                    &mut t,
                    format!("material {mn} lock-up stiffness k"),
                    trim(*lockup_stiffness, 4),
                );
            }
            PressureLaw::Table { strain, .. } => trow(
                &mut t,
                format!("material {mn} pressure law"),
                format!("coupon table, {} points", strain.len()),
            ),
        }
        nrow(
            &mut t,
            format!("material {mn} transverse ratio"),
            num(m.transverse_ratio, 3),
        );
        match &m.dynamic {
            DynamicLaw::Constant(a) => nrow(
                &mut t,
                format!("material {mn} dynamic multiplier z"),
                trim(*a, 4),
            ),
            DynamicLaw::Linear { a, b } => {
                trow(
                    &mut t,
                    format!("material {mn} dynamic multiplier"),
                    "z = a + b v".into(),
                );
                nrow(
                    &mut t,
                    format!("material {mn} dynamic multiplier a"),
                    trim(*a, 4),
                );
                t.row(vec![
                    format!("material {mn} dynamic multiplier b").into(),
                    trim(*b, 4),
                    "s/m".into(),
                    Cell::Empty,
                ]);
            }
            DynamicLaw::Table(rows) => trow(
                &mut t,
                format!("material {mn} dynamic multiplier"),
                format!("table, {} points", rows.len()),
            ),
        }
        if m.temperature_factor.is_empty() {
            trow(
                &mut t,
                format!("material {mn} temperature factor"),
                "1 at every temperature".into(),
            );
        }
        for (tk, k) in &m.temperature_factor {
            nrow(
                &mut t,
                format!("material {mn} temperature factor at {:.0} C", celsius(*tk)),
                trim(*k, 4),
            );
        }
    }
    let sp = &s.spec;
    for f in &sp.crush_factors {
        nrow(&mut t, "design: crush factor".into(), trim(*f, 4));
    }
    for z in &sp.zone_factors {
        for f in &z.factors {
            nrow(
                &mut t,
                format!("design: zone {} factor", z.zone),
                trim(*f, 4),
            );
        }
    }
    trow(
        &mut t,
        "design: zones".into(),
        format!("{:?}", sp.coupling).to_lowercase(),
    );
    for f in &sp.weight_factors {
        nrow(&mut t, "design: weight factor".into(), trim(*f, 4));
    }
    for tk in &sp.temperatures {
        qrow(&mut t, "design: temperature".into(), Shown::Celsius, *tk);
    }
    qrow(
        &mut t,
        "design: ambient temperature".into(),
        Shown::Celsius,
        sp.ambient,
    );
    qrow(
        &mut t,
        "design: sweep step".into(),
        Shown::AngleDeg,
        s.theta_step_deg,
    );
    t.row(vec![
        "design: angles per case".into(),
        s.angles.len().into(),
        "-".into(),
        Cell::Empty,
    ]);
    trow(
        &mut t,
        "dynamic model".into(),
        crate::validation::report::model_text(&s.options.model),
    );
    if let Some(n) = inferred_note(p) {
        t.note(n);
    }
    t
}

/// Build the report: tables, plots and the page.
pub fn report_html(r: &ReportInput) -> Result<Report, ReportError> {
    let s = r.study;
    let e = r.envelope;
    let p = &s.package;
    let u = r.units;
    let mut tables: Vec<(String, Table)> = Vec::new();
    let mut plots_out: Vec<(String, String)> = Vec::new();

    // F-d curves at the key angles, nominal strengths at ambient
    let nominal = apply_case(p, &nominal_case(p, &s.spec))?;
    let c = p.cg_over_corner(End::Top);
    let mut curves = Vec::new();
    for (label, deg) in [
        ("side 0 deg".to_string(), 0.0),
        ("slapdown 15 deg".to_string(), 15.0),
        (
            format!("CG over corner {:.1} deg", c.theta.to_degrees()),
            c.theta.to_degrees(),
        ),
        ("end 90 deg".to_string(), 90.0),
    ] {
        let th = drop_angle(deg).map_err(crate::design::DesignError::from)?;
        let curve = CrushCurve::compute(
            &nominal.limiters[0].geometry,
            &nominal.materials,
            th,
            s.options.settings,
        )
        .map_err(crate::design::DesignError::from)?;
        curves.push((label, curve));
    }
    // the governing cases' histories
    let mut runs = Vec::new();
    let mut seen = Vec::new();
    for g in &e.governing {
        if seen.contains(&g.point) || e.points[g.point].error.is_some() {
            continue;
        }
        seen.push(g.point);
        let pt = &e.points[g.point];
        let (resp, _) = s.run(&s.cases[pt.case], pt.theta_deg)?;
        runs.push((
            format!(
                "{}: {:.2} deg, {}",
                g.criterion.name(),
                pt.theta_deg,
                s.cases[pt.case].label
            ),
            resp,
        ));
    }

    let mut add_plot = |name: &str, svg: String| {
        plots_out.push((name.to_string(), svg));
    };
    add_plot("profile", plots::profile_svg(p, u)?);
    add_plot("fd_curves", plots::fd_svg(p, &curves, u)?);
    add_plot("peak_g_vs_theta", plots::peak_g_svg(s, e)?);
    add_plot("crush_vs_theta", plots::crush_svg(s, e, u)?);
    add_plot("histories", plots::histories_svg(e.limit_g, &runs)?);
    if let Some(mc) = r.monte_carlo {
        let g: Vec<f64> = mc.samples.iter().map(|x| x.peak_g).collect();
        add_plot("monte_carlo_cdf", plots::mc_cdf_svg(e.limit_g, &g)?);
    }
    let plot = |name: &str| -> &str {
        plots_out
            .iter()
            .find(|(n, _)| n == name)
            .map_or("", |(_, s)| s.as_str())
    };

    tables.push((
        "verdict".into(),
        crate::design::tables::verdict_table(s, r.verdict),
    ));
    tables.push(("cases".into(), crate::design::tables::cases_table(s, u)));
    tables.push((
        "problems".into(),
        crate::design::tables::problems_table(s, e, u),
    ));
    tables.push(("inputs".into(), inputs_table(s, u)));
    tables.push(("governing".into(), governing_table(s, e, u)));
    tables.push(("tolerance".into(), tolerance_table(s, e, u)));
    tables.push(("attachment".into(), attachment_table(s, e, r.attachment, u)));
    for (_, curve) in &curves {
        tables.push((
            format!("fd_{:.1}deg", curve.theta.to_degrees()).replace('.', "_"),
            super::fd::fd_table(&nominal, End::Top, curve, u, 20),
        ));
    }
    if let Some(mc) = r.monte_carlo {
        let ts = monte_carlo_tables(s, mc, u);
        tables.push(("monte_carlo".into(), ts[0].clone()));
        tables.push(("exceedance".into(), ts[1].clone()));
    }
    if let Some(v) = r.validation {
        for (i, t) in v.iter().enumerate() {
            tables.push((format!("validation_{i}"), t.clone()));
        }
    }
    let points = points_table(s, e, u);
    let tab = |name: &str| -> String {
        tables
            .iter()
            .find(|(n, _)| n == name)
            .map_or(String::new(), |(n, t)| table_html(t, n))
    };

    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">");
    h.push_str(&format!(
        "<title>caskdrop design report: {}</title>",
        escape(&p.name)
    ));
    h.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">");
    h.push_str(STYLE);
    h.push_str("</head><body>");
    h.push_str(&format!("<h1>Design report: {}</h1>", escape(&p.name)));
    if let Some(n) = inferred_note(p) {
        h.push_str(&format!(
            "<p class=\"inferred\"><strong>Geometry inferred.</strong> {}</p>",
            escape(&n)
        ));
    }
    h.push_str(&format!(
        "<p class=\"verdict {}\">VERDICT: {} &mdash; {} drops ({} tolerance cases &times; {} angles{}), acceptance: peak g &le; {:.1} g, no overpack contact.</p>",
        if e.verdict.pass { "pass" } else { "fail" },
        if e.verdict.pass { "PASS" } else { "FAIL" },
        e.points.len(),
        s.cases.len(),
        s.angles.len(),
        if e.slapdown_critical_deg.is_some() { " + the slapdown-critical angle" } else { "" },
        e.limit_g
    ));
    if !e.verdict.failures.is_empty() {
        h.push_str("<ul class=\"failures\">");
        for fl in &e.verdict.failures {
            h.push_str(&format!("<li>{}</li>", escape(fl)));
        }
        h.push_str("</ul>");
    }
    h.push_str(&format!(
        "<p class=\"meta\">caskdrop {} &middot; deck: <code>{}</code> &middot; command: <code>{}</code></p>",
        escape(r.version),
        escape(r.source),
        escape(r.command)
    ));
    h.push_str("<nav><a href=\"#package\">Package</a> <a href=\"#fd\">F-d curves</a> <a href=\"#envelope\">Envelope</a> <a href=\"#histories\">Time histories</a> <a href=\"#attachment\">Attachment</a> <a href=\"#montecarlo\">Monte Carlo</a> <a href=\"#validation\">Validation</a> <a href=\"#inputs\">Inputs</a></nav>");

    h.push_str("<section id=\"package\"><h2>1. The package and its limiters</h2>");
    let rest: Vec<String> = p.limiters[0]
        .geometry
        .zones
        .zones
        .iter()
        .filter(|z| z.rest)
        .map(|z| format!("zone {} fills the honeycomb no box holds", z.name))
        .collect();
    h.push_str(&figure(
        "profile",
        &format!(
            "Section of the package: overpack, limiter envelopes, rigid backbone (paper section 2: the two internal shells) and honeycomb zone regions (dashed boxes, clipped to the envelope's bounding box){}",
            if rest.is_empty() { String::new() } else { format!("; {}", rest.join("; ")) }
        ),
        plot("profile"),
    ));
    h.push_str("</section>");

    h.push_str("<section id=\"fd\"><h2>2. Static force-crush curves (paper section 4)</h2>");
    h.push_str(&figure(
        "fd_curves",
        "F-d curves of the top limiter at the side (0), slapdown (15), CG-over-corner and end (90) angles, nominal crush strengths at ambient temperature",
        plot("fd_curves"),
    ));
    for (n, t) in &tables {
        if n.starts_with("fd_") {
            h.push_str(&format!(
                "<details><summary>{}</summary>{}</details>",
                escape(&t.title),
                table_html(t, n)
            ));
        }
    }
    h.push_str("</section>");

    h.push_str("<section id=\"envelope\"><h2>3. Design envelope (paper section 2, step 6)</h2>");
    h.push_str(&figure(
        "peak_g_vs_theta",
        "Peak rigid-body deceleration against the drop angle over all tolerance cases, with the g limit and the CG-over-corner line",
        plot("peak_g_vs_theta"),
    ));
    h.push_str(&figure(
        "crush_vs_theta",
        "Total crush against the drop angle over all tolerance cases, with the available crush (overpack contact)",
        plot("crush_vs_theta"),
    ));
    h.push_str(&tab("governing"));
    h.push_str(&tab("tolerance"));
    h.push_str(&format!(
        "<p>Every point of the envelope ({} drops): <code>points.csv</code>, <code>points.json</code>; all results in SI: <code>envelope.json</code>.</p>",
        e.points.len()
    ));
    h.push_str("</section>");

    h.push_str("<section id=\"histories\"><h2>4. Deceleration time histories of the governing cases (paper section 6)</h2>");
    h.push_str(&figure(
        "histories",
        "Vertical CG deceleration against time from first contact, one curve per governing case",
        plot("histories"),
    ));
    h.push_str("</section>");

    h.push_str(
        "<section id=\"attachment\"><h2>5. Attachment demand (paper section 2, objective ii)</h2>",
    );
    h.push_str(&tab("attachment"));
    h.push_str("<p class=\"note\">The striking limiter bears on the overpack in compression; the attachment carries the inertial load of a limiter that is pulled away or sheared, so the demand of both limiters is reported.</p>");
    h.push_str("</section>");

    h.push_str("<section id=\"montecarlo\"><h2>6. Monte Carlo</h2>");
    if r.monte_carlo.is_some() {
        h.push_str(&figure(
            "monte_carlo_cdf",
            "Empirical distribution of the peak deceleration over the Monte Carlo drops",
            plot("monte_carlo_cdf"),
        ));
        h.push_str(&tab("monte_carlo"));
        h.push_str(&tab("exceedance"));
    } else {
        h.push_str("<p>Not run. Add <code>--samples N [--seed S]</code> (distributions from the deck's <code>[design.monte_carlo]</code> table).</p>");
    }
    h.push_str("</section>");

    h.push_str("<section id=\"validation\"><h2>7. Validation against the quarter-scale tests (paper section 5, Table 1)</h2>");
    match r.validation {
        Some(v) => {
            for i in 0..v.len() {
                h.push_str(&tab(&format!("validation_{i}")));
            }
            if p.geometry_inferred {
                h.push_str("<p class=\"inferred\">HI-STAR 100-like benchmark: geometry inferred.</p>");
            }
        }
        None => h.push_str("<p>Not included in this report. Run <code>caskdrop validate</code> to compare the model with the paper's Table 1 (deceleration, crush and duration of tests A-D; HI-STAR 100-like benchmark, geometry inferred).</p>"),
    }
    h.push_str("</section>");

    h.push_str("<section id=\"inputs\"><h2>8. Inputs</h2>");
    h.push_str(&tab("inputs"));
    h.push_str("</section>");
    h.push_str(&format!(
        "<footer>Made by caskdrop {} with <code>{}</code>. Method: Singh, Soler and Bullard, <em>Validation of an Impact Limiter Crush Prediction Model with Test Data: The Case of the HI-STAR 100 Package</em>; see docs/method.md and docs/design.md.</footer>",
        escape(r.version),
        escape(r.command)
    ));
    h.push_str(CHECK_SCRIPT);
    h.push_str("</body></html>\n");
    tables.push(("points".into(), points));
    Ok(Report {
        html: h,
        tables,
        plots: plots_out,
    })
}

const STYLE: &str = "<style>
body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
nav a{margin-right:1em}
.verdict{font-weight:bold;padding:.5em;border-radius:4px}
.verdict.pass{background:#e6f4e6;color:#165016}.verdict.fail{background:#fbe5e5;color:#8a1010}
.inferred{background:#fff5d6;padding:.4em;border-left:4px solid #e0b000}
.meta,.note,.files{font-size:.85em;color:#555}
table{border-collapse:collapse;font-size:.8em;margin:.5em 0}
caption{text-align:left;font-weight:bold;padding:.3em 0}
th,td{border:1px solid #ccc;padding:.15em .4em;text-align:right}
th{background:#f0f0f0}
td.fail{color:#a00;font-weight:bold}td.pass{color:#070}
.table{overflow-x:auto}
figure{margin:1em 0}figure svg{max-width:100%;height:auto}
figcaption{font-size:.85em;color:#444}
footer{margin-top:3em;font-size:.8em;color:#666}
</style>";

const CHECK_SCRIPT: &str = "<script>
(function(){
  var errors=[];
  window.addEventListener('error',function(e){errors.push(String(e.message));});
  function check(){
    var figs=document.querySelectorAll('figure.plot');
    var missing=[];
    for(var i=0;i<figs.length;i++){
      var s=figs[i].querySelector('svg');
      if(!s||s.querySelectorAll('polyline,path,line').length===0){missing.push(figs[i].id);}
    }
    document.body.setAttribute('data-plot-check',
      (missing.length===0&&errors.length===0?'ok':'bad')+' plots='+figs.length+
      ' missing='+missing.join(',')+' errors='+errors.join('|'));
  }
  check();
})();
</script>";
