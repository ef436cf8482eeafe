//! The design report: one self-contained HTML page (inline CSS and SVG, no network) that a
//! designer can hand to a reviewer, and every table of it for CSV/JSON files.
//!
//! Each plot sits in `<figure class="plot" id="plot-NAME">`; a small inline script counts the
//! figures whose SVG is missing and records the result (and any script error) in
//! `body[data-plot-check]`, which `scripts/check-report.sh` reads from the DOM Chromium renders.

use super::fd::inferred_note;
use super::plots;
use crate::design::celsius;
use crate::design::AttachmentDemand;
use crate::design::McResult;
use crate::design::{Envelope, Study};
use crate::design::{GoverningRun, KeyCurves};
use crate::material::{DynamicLaw, PressureLaw};
use crate::package::End;
use crate::plot::PlotError;
use crate::report::design::{
    attachment_table, governing_table, monte_carlo_tables, points_table, tolerance_table,
};
use crate::table::{num, q, trim, Cell, Table};
use crate::units::{Shown, UnitSystem};

/// Why the report cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    /// a plot failed
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// a design value the report needs is unusable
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
    /// the nominal package's F-d curves at the key angles ([`crate::design::key_curves`])
    pub key_curves: &'a KeyCurves,
    /// the governing drops with their histories ([`crate::design::governing_runs`])
    pub governing_runs: &'a [GoverningRun],
    /// Monte Carlo result, if run
    pub monte_carlo: Option<&'a McResult>,
    /// the validation against Table 1 (predicted vs measured), when the deck's geometry fits
    /// the tests; None shows how to run `caskdrop validate`
    pub validation: Option<&'a crate::validation::ValidationReport>,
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
    /// the strength window (a common factor on every zone's strength), if computed
    pub window: Option<&'a crate::sizing::StrengthWindow>,
}

/// The command that sized the deck, from its header line `# Sized by: COMMAND` (what `caskdrop
/// size` writes at the top of a sized deck); None for a deck not sized.
pub fn sized_by(deck_text: &str) -> Option<&str> {
    deck_text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .find_map(|l| l.strip_prefix("# Sized by: "))
        .map(str::trim)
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
        crate::report::model_text(&s.options.model),
    );
    t.note(crate::report::design::DECEL_NOTE);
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

    // computed once by the design stage (the renderer simulates nothing)
    let nominal = &r.key_curves.nominal;
    let curves = &r.key_curves.curves;
    let runs: Vec<(String, crate::dynamics::Response)> = r
        .governing_runs
        .iter()
        .map(|g| (g.label.clone(), g.response.clone()))
        .collect();

    let mut add_plot = |name: &str, svg: String| {
        plots_out.push((name.to_string(), svg));
    };
    add_plot("profile", plots::profile_svg(p, u)?);
    add_plot("fd_curves", plots::fd_svg(p, curves, u)?);
    add_plot("peak_g_vs_theta", plots::peak_g_svg(s, e)?);
    add_plot("crush_vs_theta", plots::crush_svg(s, e, u)?);
    add_plot("histories", plots::histories_svg(e.limit_g, &runs)?);
    if let Some(mc) = r.monte_carlo {
        let g: Vec<f64> = mc.samples.iter().map(|x| x.peak_g).collect();
        add_plot("monte_carlo_cdf", plots::mc_cdf_svg(e.limit_g, &g)?);
    }
    if let Some(w) = r.window {
        add_plot("strength_window", plots::window_svg(w, &p.name)?);
    }
    let plot = |name: &str| -> &str {
        plots_out
            .iter()
            .find(|(n, _)| n == name)
            .map_or("", |(_, s)| s.as_str())
    };

    tables.push((
        "verdict".into(),
        crate::report::design::verdict_table(s, r.verdict),
    ));
    tables.push(("cases".into(), crate::report::design::cases_table(s, u)));
    tables.push((
        "problems".into(),
        crate::report::design::problems_table(s, e, u),
    ));
    tables.push(("inputs".into(), inputs_table(s, u)));
    tables.push(("governing".into(), governing_table(s, e, u)));
    tables.push(("tolerance".into(), tolerance_table(s, e, u)));
    tables.push(("attachment".into(), attachment_table(s, e, r.attachment, u)));
    for (_, curve) in curves {
        tables.push((
            format!("fd_{:.1}deg", curve.theta.to_degrees()).replace('.', "_"),
            super::fd::fd_table(nominal, End::Top, curve, u, 20),
        ));
    }
    if let Some(mc) = r.monte_carlo {
        let ts = monte_carlo_tables(s, mc, u);
        tables.push(("monte_carlo".into(), ts[0].clone()));
        tables.push(("exceedance".into(), ts[1].clone()));
    }
    if let Some(w) = r.window {
        tables.push(("strength_window".into(), super::size::window_table(w, s, u)));
    }
    if let Some(v) = r.validation {
        tables.push((
            "validation_0".into(),
            super::validation::validation_table(v, u),
        ));
    }
    let (geo_profiles, geo_zones) = geometry_tables(p, u);
    tables.push(("geometry_profiles".into(), geo_profiles));
    tables.push(("geometry_zones".into(), geo_zones));
    let points = points_table(s, e, u);
    let tab = |name: &str| -> String {
        tables
            .iter()
            .find(|(n, _)| n == name)
            .map_or(String::new(), |(n, t)| table_html(t, n))
    };
    let meta = r.metadata;
    let model = crate::report::model_text(&s.options.model);
    let pass = r.verdict.pass;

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

    // the verdict box: criteria, model, what governs each, PASS/FAIL
    h.push_str(&format!(
        "<section id=\"verdict\" class=\"verdict-box {}\"><h2>Verdict: {}</h2>",
        if pass { "pass" } else { "fail" },
        if pass { "PASS" } else { "FAIL" }
    ));
    h.push_str(&format!(
        "<p class=\"context\">{} drops: {} tolerance cases &times; {} angles (0-90 deg by {} deg and the special angles{}); {}; deceleration = contact force over weight at the CG (accelerometer reading); units {}.</p>",
        e.points.len(),
        s.cases.len(),
        s.angles.len(),
        super::plot_number(s.theta_step_deg),
        if e.slapdown_critical_deg.is_some() { ", with the slapdown-critical angle" } else { "" },
        escape(&model),
        u
    ));
    if let Some(cmd) = sized_by(r.deck_text) {
        h.push_str(&format!(
            "<p class=\"sized\"><strong>Sized deck.</strong> Its zone crush strengths were sized by <code>{}</code> (the deck's header says how); the envelope below is the check of that sizing on the full study.</p>",
            escape(cmd)
        ));
    }
    h.push_str("<table class=\"criteria\"><thead><tr><th>criterion</th><th>requirement</th><th>result</th><th>what governs</th></tr></thead><tbody>");
    for c in &r.verdict.checks {
        let (cls, word) = match c.status {
            crate::design::Status::Pass => ("pass", "PASS"),
            crate::design::Status::Fail => ("fail", "FAIL"),
            crate::design::Status::NotChecked => ("dnf", "not checked"),
            crate::design::Status::Incomplete => ("fail", "INCOMPLETE"),
        };
        h.push_str(&format!(
            "<tr><td class=\"text\">{}</td><td class=\"text\">{}</td><td class=\"{cls}\">{word}</td><td class=\"text\">{}</td></tr>",
            escape(&c.name),
            escape(&c.requirement),
            escape(&c.detail)
        ));
    }
    h.push_str("</tbody></table>");
    if let Some(w) = crate::report::design::coinciding_cases_note(s) {
        h.push_str(&format!("<p class=\"warning\">{}</p>", escape(&w)));
    }
    h.push_str(&format!(
        "<p class=\"meta\">{} &middot; caskdrop {} &middot; deck <code>{}</code>, sha256 <code title=\"{}\">{}</code> &middot; <code>{}</code></p>",
        escape(meta.date_utc.as_deref().unwrap_or("date unknown")),
        escape(&meta.caskdrop_version),
        escape(r.source),
        escape(&meta.deck_sha256),
        escape(super::table::short_hash(&meta.deck_sha256)),
        escape(r.command)
    ));
    h.push_str("</section>");

    // table of contents
    let sections: Vec<(&str, &str)> = vec![
        ("problems", "Problems, by cause"),
        ("package", "The package and its limiters"),
        ("fd", "Static force-crush curves"),
        ("envelope", "Design envelope"),
        ("histories", "Time histories of the governing cases"),
        ("attachment", "Attachment demand"),
        ("montecarlo", "Monte Carlo"),
        ("validation", "Validation against Table 1"),
        ("assumptions", "Assumptions and limitations"),
        ("inputs", "Inputs"),
        ("appendix-problems", "Appendix A: every problem"),
        ("appendix-deck", "Appendix B: the deck"),
        ("appendix-files", "Appendix C: the files of this report"),
    ];
    h.push_str("<nav id=\"toc\"><h2>Contents</h2><ol>");
    for (id, title) in &sections {
        h.push_str(&format!("<li><a href=\"#{id}\">{}</a></li>", escape(title)));
    }
    h.push_str("</ol></nav>");
    let head = |n: usize| -> String {
        let (id, title) = sections[n];
        let num = if id.starts_with("appendix") {
            String::new()
        } else {
            format!("{}. ", n + 1)
        };
        format!("<section id=\"{id}\"><h2>{num}{}</h2>", escape(title))
    };

    // 1. problems, grouped by cause, once
    h.push_str(&head(0));
    if e.verdict.problems.is_empty() {
        h.push_str("<p>None: every drop passes.</p>");
    } else {
        h.push_str("<table class=\"problems\"><thead><tr><th>cause</th><th>drops</th><th>cases</th><th>theta [deg]</th><th>detail</th></tr></thead><tbody>");
        for g in &e.verdict.problems {
            let worst = match (g.cause, g.worst) {
                (crate::design::Cause::OverLimit, Some((v, i))) => format!(
                    "worst {v:.2} g at {} deg, {}",
                    super::plot_number(e.points[i].theta_deg),
                    s.cases[e.points[i].case].label
                ),
                _ => g.detail.clone(),
            };
            h.push_str(&format!(
                "<tr><td class=\"fail\">{}</td><td>{} of {}</td><td>{} of {}</td><td class=\"text\">{}</td><td class=\"text\">{}</td></tr>",
                escape(g.cause.name()),
                g.points.len(),
                e.points.len(),
                g.cases.len(),
                s.cases.len(),
                escape(&g.angle_ranges),
                escape(&worst)
            ));
        }
        h.push_str("</tbody></table>");
        h.push_str("<p class=\"note\">Each cause once, its angles as ranges; the full list, one row per drop, is <a href=\"#appendix-problems\">Appendix A</a> and <code>problems.csv</code>.</p>");
    }
    h.push_str("</section>");

    // 2. package
    h.push_str(&head(1));
    let rest: Vec<String> = p.limiters[0]
        .geometry
        .zones
        .zones
        .iter()
        .filter(|z| z.rest)
        .map(|z| format!("zone {} fills the honeycomb no box holds", z.name))
        .collect();
    h.push_str("<div class=\"side-by-side\"><div>");
    h.push_str(&figure(
        "profile",
        &format!(
            "Section of the package (equal scales): overpack, limiter envelopes, rigid backbone (paper section 2: the two internal shells) and honeycomb zone regions (boxes clipped to the envelope's bounding box){}",
            if rest.is_empty() { String::new() } else { format!("; {}", rest.join("; ")) }
        ),
        plot("profile"),
    ));
    h.push_str("</div><div class=\"geometry\">");
    h.push_str(&tab("geometry_zones"));
    h.push_str(&format!(
        "<details><summary>Profiles: envelope and backbone points ({} rows)</summary>{}</details>",
        tables
            .iter()
            .find(|(n, _)| n == "geometry_profiles")
            .map_or(0, |(_, t)| t.rows.len()),
        tab("geometry_profiles")
    ));
    h.push_str("</div></div></section>");

    // 3. F-d
    h.push_str(&head(2));
    h.push_str(&figure(
        "fd_curves",
        "F-d curves of the top limiter at the side (0), slapdown (15), CG-over-corner and end (90) angles, nominal crush strengths at ambient temperature, to the plateau; past the lock-up crush the force rises steeply (the note under the plot gives its value at the available crush)",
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

    // 4. envelope
    h.push_str(&head(3));
    h.push_str(&figure(
        "peak_g_vs_theta",
        "Peak deceleration (contact force over weight, at the CG) against the drop angle over all tolerance cases, with the g limit, the single-impact boundary and the CG-over-corner line",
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
        "<details><summary>The tolerance cases ({})</summary>{}</details>",
        s.cases.len(),
        tab("cases")
    ));
    h.push_str(&format!(
        "<p>Every point of the envelope ({} drops): <code>points.csv</code>, <code>points.json</code>; all results in SI with the case list: <code>envelope.json</code>.</p>",
        e.points.len()
    ));
    if let Some(w) = r.window {
        h.push_str("<h3 id=\"window\">Strength window</h3>");
        let both = if w.feasible.is_empty() {
            "<strong>no common factor passes both</strong>".to_string()
        } else {
            format!(
                "the shaded interval passes both: <strong>k in {}</strong>",
                escape(&super::size::intervals_text(&w.feasible))
            )
        };
        h.push_str(&format!(
            "<p>How much room the design has: a common factor k on every zone's crush strength, and the envelope's highest peak g (over the g limit) and deepest crush (over the available crush) as functions of k. Lower strengths lower the g but use more crush. Here {both} (crush passes for k in {}, g for k in {}). <code>caskdrop size</code> varies the zones separately.</p>",
            escape(&super::size::intervals_text(&w.crush_ok)),
            escape(&super::size::intervals_text(&w.g_ok)),
        ));
        h.push_str(&figure(
            "strength_window",
            "Envelope peak g / g limit and deepest crush / available crush against the common strength factor k; 1 is the limit; the shaded interval passes both criteria",
            plot("strength_window"),
        ));
        h.push_str(&tab("strength_window"));
    }
    h.push_str("</section>");

    // 5. histories
    h.push_str(&head(4));
    h.push_str(&figure(
        "histories",
        "Deceleration at the CG (contact force over weight) against time from first contact, one curve per governing case, over the primary and secondary impacts",
        plot("histories"),
    ));
    h.push_str("</section>");

    // 6. attachment
    h.push_str(&head(5));
    h.push_str(&tab("attachment"));
    h.push_str("<p class=\"note\">The striking limiter bears on the overpack in compression; the attachment carries the inertial load of a limiter that is pulled away or sheared, so the demand of both limiters is reported. The verdict's criterion (ii) is this table.</p>");
    h.push_str("</section>");

    // 7. Monte Carlo
    h.push_str(&head(6));
    if r.monte_carlo.is_some() {
        h.push_str(&figure(
            "monte_carlo_cdf",
            "Empirical distribution of the peak deceleration over the Monte Carlo drops",
            plot("monte_carlo_cdf"),
        ));
        h.push_str(&tab("monte_carlo"));
        h.push_str(&tab("exceedance"));
    } else {
        h.push_str("<p>Not run (the report's command can add a Monte Carlo study of N drops; distributions from the deck's <code>[design.monte_carlo]</code> table).</p>");
    }
    h.push_str("</section>");

    // 8. validation
    h.push_str(&head(7));
    match r.validation {
        Some(_) => {
            h.push_str("<p class=\"note\">The paper's four quarter-scale 9 m drop tests (section 5, Table 1) run on this deck's replica at the tests' scale and scaled to full size, beside the paper's predictions and the measurements. This checks the model on the deck's own strengths: with the benchmark's uncalibrated starting strengths the errors are large by design.</p>");
            h.push_str(&tab("validation_0"));
        }
        None => h.push_str("<p>Not included in this report: this deck's geometry does not fit the tests' angles. <code>caskdrop validate</code> compares the model with the paper's Table 1 (deceleration, crush and duration of tests A-D; HI-STAR 100-like benchmark, geometry inferred).</p>"),
    }
    h.push_str("</section>");

    // 9. assumptions
    h.push_str(&head(8));
    h.push_str(&assumptions_html(s, u));
    h.push_str("</section>");

    // 10. inputs
    h.push_str(&head(9));
    h.push_str(&tab("inputs"));
    h.push_str("</section>");

    // appendices
    h.push_str(&head(10));
    h.push_str(&format!(
        "<details><summary>Every drop that does not pass, one row per drop and cause ({} rows)</summary>{}</details>",
        tables
            .iter()
            .find(|(n, _)| n == "problems")
            .map_or(0, |(_, t)| t.rows.len()),
        tab("problems")
    ));
    h.push_str("</section>");
    h.push_str(&head(11));
    h.push_str(&format!(
        "<p>Deck <code>{}</code>, SHA-256 <code>{}</code> (the deck file itself; files it names, such as coupon curves, are not in the hash).</p><details><summary>The deck as read ({} lines)</summary><pre class=\"deck\">{}</pre></details>",
        escape(r.source),
        escape(&meta.deck_sha256),
        r.deck_text.lines().count(),
        escape(r.deck_text)
    ));
    h.push_str("</section>");
    h.push_str(&head(12));
    h.push_str("<p>Every table of this page is beside it as CSV (one header line with units, numbers only in numeric columns, a few <code>#</code> comment lines on top) and JSON (metadata, columns with units, rows as arrays):</p><ul class=\"files\">");
    for (n, t) in tables
        .iter()
        .chain(std::iter::once(&("points".to_string(), points.clone())))
    {
        h.push_str(&format!(
            "<li><code>{n}.csv</code>, <code>{n}.json</code>: {}</li>",
            escape(&t.title)
        ));
    }
    h.push_str("<li><code>envelope.json</code>: every drop in SI with the case list, the verdict and the attachment demand</li>");
    for (n, _) in &plots_out {
        h.push_str(&format!("<li><code>{n}.svg</code></li>"));
    }
    h.push_str("</ul></section>");
    h.push_str(&format!(
        "<footer>Made by caskdrop {} with <code>{}</code> on {}. Method: Singh, Soler and Bullard, <em>Validation of an Impact Limiter Crush Prediction Model with Test Data: The Case of the HI-STAR 100 Package</em>; see docs/method.md and docs/design.md.</footer>",
        escape(r.version),
        escape(r.command),
        escape(meta.date_utc.as_deref().unwrap_or("an unknown date"))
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

/// The geometry as the model reads it: (profiles: every vertex of each limiter's envelope and
/// backbone parts; zones: each zone's regions, cells, material and crush strength).
pub fn geometry_tables(p: &crate::package::Package, u: UnitSystem) -> (Table, Table) {
    let l = |n: &str| u.header(n, Shown::Length);
    let mut prof = Table::with_headers(
        format!("Geometry: limiter profiles of {} (s along the axis from the limiter's datum, r radius)", p.name),
        vec!["limiter".into(), "part".into(), "point".into(), l("s"), l("r")],
    );
    let mut zones = Table::with_headers(
        format!("Geometry: honeycomb zones of {}", p.name),
        vec![
            "limiter".into(),
            "zone".into(),
            "region".into(),
            l("s min"),
            l("s max"),
            l("r min"),
            l("r max"),
            "cells".into(),
            "material".into(),
            u.header("p_c", Shown::Pressure),
        ],
    );
    let same = p.limiters[0].geometry == p.limiters[1].geometry;
    for end in [End::Top, End::Bottom] {
        if same && end == End::Bottom {
            prof.note("the bottom limiter is the same as the top one");
            zones.note("the bottom limiter is the same as the top one");
            break;
        }
        let g = &p.limiter(end).geometry;
        let mut parts: Vec<(String, &crate::geometry::SolidOfRevolution)> =
            vec![("envelope".into(), &g.envelope)];
        for (k, part) in g.core.parts.iter().enumerate() {
            parts.push((format!("backbone {}", k + 1), part));
        }
        for (name, solid) in parts {
            for (i, &(sv, rv)) in solid.profile.iter().enumerate() {
                prof.row(vec![
                    end.name().into(),
                    name.clone().into(),
                    (i + 1).into(),
                    q(u, Shown::Length, sv),
                    q(u, Shown::Length, rv),
                ]);
            }
        }
        for z in &g.zones.zones {
            let material = p
                .materials
                .get(z.material)
                .map_or("?".to_string(), |m| m.name.clone());
            let cells = format!("{:?}", z.cells).to_lowercase();
            if z.rest {
                zones.row(vec![
                    end.name().into(),
                    z.name.clone().into(),
                    "the rest".into(),
                    Cell::Empty,
                    Cell::Empty,
                    Cell::Empty,
                    Cell::Empty,
                    cells.clone().into(),
                    material.clone().into(),
                    q(u, Shown::Pressure, z.crush_strength),
                ]);
            }
            for (k, rg) in z.regions.iter().enumerate() {
                let b = |v: f64| {
                    if v.is_finite() {
                        q(u, Shown::Length, v)
                    } else {
                        Cell::Empty
                    }
                };
                zones.row(vec![
                    end.name().into(),
                    z.name.clone().into(),
                    (k + 1).into(),
                    b(rg.s_min),
                    b(rg.s_max),
                    b(rg.r_min),
                    b(rg.r_max),
                    cells.clone().into(),
                    material.clone().into(),
                    q(u, Shown::Pressure, z.crush_strength),
                ]);
            }
        }
    }
    zones.note("a region is a box of the (s, r) half-plane; an empty bound is unbounded; the honeycomb of a zone is what lies in its boxes, inside the envelope and outside the backbone");
    if let Some(n) = inferred_note(p) {
        prof.note(n.clone());
        zones.note(n);
    }
    (prof, zones)
}

/// The assumptions and limitations a reviewer needs, with this study's values.
fn assumptions_html(s: &Study, u: UnitSystem) -> String {
    let p = &s.package;
    let mut items: Vec<String> = Vec::new();
    items.push(format!(
        "<strong>Model.</strong> {}. The static force-crush curve of each limiter comes from the interpenetration of its envelope with the target and of the backbone with the honeycomb (paper section 4): F = min(p1 A1, p2 A2) at every increment. The planar model treats the package as a rigid body with three degrees of freedom (two translations and the axis angle) run to rest; the paper model is the paper's three steps (primary crush, rotation about the pivot, secondary impact) and refuses the small angles where the secondary end reaches the target during the primary crush.",
        escape(&crate::report::model_text(&s.options.model))
    ));
    items.push("<strong>Deceleration.</strong> Every deceleration is the contact force over the weight, z F / (M g): what an accelerometer at the CG reads (the kinematic acceleration is one g less while gravity acts). The end readings add the rigid-body rotation terms.".into());
    items.push("<strong>Strain definition (a choice the paper leaves open).</strong> eps = (d_ext + d_int) / T(theta) at both interfaces, T the available crush (the honeycomb depth between the envelope's and the backbone's lowest points along the vertical). Lock-up therefore stiffens both interfaces together as d approaches T; d = T is the crush at which the backbone reaches the target, and a drop that needs more BOTTOMS OUT.".into());
    items.push("<strong>Off-axis law (a choice).</strong> Uniaxial honeycomb loaded at angle phi to its cells resists with p(phi) = p_c (cos^2 phi + rho sin^2 phi), rho the transverse ratio (LS-DYNA's uncoupled honeycomb); exact at 0 and 90 deg, monotone between. Cross-core honeycomb has rho = 1.".into());
    let unload: Vec<String> = [End::Top, End::Bottom]
        .iter()
        .map(|&e| {
            format!(
                "{} {}",
                e.name(),
                u.show(Shown::Stiffness, p.limiter(e).unloading_stiffness)
            )
        })
        .collect();
    items.push(format!(
        "<strong>Unloading.</strong> Crush is permanent: below the maximum crush a limiter follows an elastic line of the deck's unloading stiffness ({}), stiffened to the curve's tangent at the turn when softer (a warning says so), with a damping ratio of {} on the unloading line (planar model). The restitution of a rebound follows from these two numbers, which the paper does not give: they matter for rebounds and later impacts, not for the primary peak.",
        unload.join(", "),
        super::plot_number(s.options.unloading_damping)
    ));
    items.push("<strong>Dynamic multiplier.</strong> z multiplies the static resistance (z = a + b v on the local crush velocity, or as the deck gives it).".into());
    items.push(format!(
        "<strong>Tolerance cases.</strong> Crush strengths x factor x the material's temperature factor; mass and inertia x the weight factor (the limiters' own masses unchanged). {}",
        crate::report::design::coinciding_cases_note(s)
            .map_or(String::new(), |w| escape(&w))
    ));
    if p.geometry_inferred {
        items.push("<strong>Geometry inferred.</strong> This package's dimensions were read off the paper's published figures (it gives no drawings): envelopes, backbone and zone boundaries are estimates, not the real design. Its results show how the method behaves on a package like HI-STAR 100; they are no statement about the real package.".into());
    }
    items.push("<strong>Not modelled.</strong> The overpack striking the target after bottoming (the run stops there), deformation of the overpack and the attachments, friction of the honeycomb against the target beyond the chosen friction model, strain-rate effects other than the multiplier, and the target's own compliance (it is unyielding, as the regulation requires).".into());
    let mut o = String::from("<ul class=\"assumptions\">");
    for i in items {
        o.push_str(&format!("<li>{i}</li>"));
    }
    o.push_str("</ul><p class=\"note\">The equations and every choice are in docs/method.md.</p>");
    o
}

const STYLE: &str = "<style>
body{font-family:sans-serif;max-width:1150px;margin:1em auto;padding:0 1em;color:#222;line-height:1.35}
h1{font-size:1.5em;margin:.3em 0}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
.verdict-box{border:2px solid;border-radius:6px;padding:.2em .8em .5em;margin:.6em 0}
.verdict-box h2{margin-top:.3em;border:none;font-size:1.35em}
.verdict-box.pass{border-color:#2a7a2a;background:#f1faf1}.verdict-box.pass h2{color:#165016}
.verdict-box.fail{border-color:#a01010;background:#fdf2f2}.verdict-box.fail h2{color:#8a1010}
.verdict-box table{font-size:.85em;background:white}
.context{margin:.2em 0 .5em}
.inferred{background:#fff5d6;padding:.4em;border-left:4px solid #e0b000;margin:.4em 0}
.warning{background:#fff5d6;padding:.3em .5em;border-left:4px solid #e08000;font-size:.9em}
.meta,.note,.files{font-size:.85em;color:#555}
nav#toc ol{columns:2;margin:.3em 0}nav#toc h2{margin-top:.8em}
table{border-collapse:collapse;font-size:.8em;margin:.5em 0}
caption{text-align:left;font-weight:bold;padding:.3em 0}
th,td{border:1px solid #ccc;padding:.15em .4em;text-align:right;vertical-align:top}
td.text{text-align:left}
th{background:#f0f0f0;text-align:left}
td.fail{color:#a00;font-weight:bold;text-align:left}td.pass{color:#070;font-weight:bold;text-align:left}td.dnf{color:#8a5a00;font-weight:bold;text-align:left}
.table{overflow-x:auto}
figure{margin:1em 0}figure svg{max-width:100%;height:auto}
figcaption{font-size:.85em;color:#444}
.side-by-side{display:flex;gap:1em;align-items:flex-start}.side-by-side>div{flex:2 1 0;min-width:0}.side-by-side>div.geometry{flex:1.4 1 0}
pre.deck{font-size:.75em;background:#f7f7f7;padding:.5em;overflow-x:auto;white-space:pre-wrap}
summary{cursor:pointer;color:#114;font-size:.9em;margin:.3em 0}
ul.assumptions li{margin:.3em 0}
footer{margin-top:3em;font-size:.8em;color:#666}
@media (max-width:900px){.side-by-side{display:block}}
@media print{
 body{max-width:none;margin:0;font-size:10pt}
 details>*{display:block!important}
 details::details-content{display:block!important;content-visibility:visible!important;height:auto!important}
 details>summary{list-style:none;font-weight:bold}
 nav#toc a{color:#222;text-decoration:none}
 section{break-inside:auto}figure,table{break-inside:avoid}
 .table{overflow:visible}
}
</style>";

const CHECK_SCRIPT: &str = "<script>
(function(){
  var errors=[];
  window.addEventListener('error',function(e){errors.push(String(e.message));});
  // print-to-PDF: every collapsed section open
  window.addEventListener('beforeprint',function(){
    var d=document.querySelectorAll('details');
    for(var i=0;i<d.length;i++){d[i].setAttribute('data-was-open',d[i].open?'1':'0');d[i].open=true;}
  });
  window.addEventListener('afterprint',function(){
    var d=document.querySelectorAll('details');
    for(var i=0;i<d.length;i++){if(d[i].getAttribute('data-was-open')==='0'){d[i].open=false;}}
  });
  function check(){
    var figs=document.querySelectorAll('figure.plot');
    var missing=[],outside=[];
    for(var i=0;i<figs.length;i++){
      var s=figs[i].querySelector('svg');
      if(!s||s.querySelectorAll('polyline,path,line').length===0){missing.push(figs[i].id);continue;}
      var area=s.querySelector('rect.plot-area');
      if(!area){outside.push(figs[i].id+':no-frame');continue;}
      var a=area.getBBox();
      var els=s.querySelectorAll('g.data polyline,g.data line,g.data circle');
      for(var j=0;j<els.length;j++){
        var b=els[j].getBBox();
        if(b.x<a.x-1.5||b.y<a.y-1.5||b.x+b.width>a.x+a.width+1.5||b.y+b.height>a.y+a.height+1.5){outside.push(figs[i].id);break;}
      }
    }
    var toc=document.getElementById('toc');
    var tocTop=toc?Math.round(toc.getBoundingClientRect().top+window.scrollY):-1;
    document.body.setAttribute('data-plot-check',
      (missing.length===0&&outside.length===0&&errors.length===0?'ok':'bad')+' plots='+figs.length+
      ' missing='+missing.join(',')+' outside='+outside.join(',')+' errors='+errors.join('|'));
    document.body.setAttribute('data-layout-check','toc-top='+tocTop+' viewport='+window.innerHeight+' width='+window.innerWidth);
  }
  check();
})();
</script>";
