//! `caskdrop size`: parse the sizing's declaration, call `caskdrop::sizing::size`, print the
//! answer and write the sized deck (atomically, never over the input). The work is in the
//! library.

use crate::output::{status, FileOut, Plan};
use crate::{args, output, ModelFlags, Outcome};
use anyhow::{bail, Context, Result};
use caskdrop::deck::strengths_deck;
use caskdrop::deck::{builtin_design, builtin_example, load_deck, load_design, parse_deck};
use caskdrop::design::Study;
use caskdrop::pipeline::DropOptions;
use caskdrop::sizing::{
    size, with_strengths, zone_strengths, BoundList, EnvelopeSummary, GoverningDrop, Margins,
    Objective, SizingError, SizingResult, SizingSpec, SpecItem, TieList, VaryList,
};
use caskdrop::table::{num, q, Cell, Table};
use caskdrop::units::{Shown, UnitSystem};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `caskdrop size`.
#[derive(Args)]
pub struct SizeArgs {
    /// input deck (TOML); the built-in example when omitted
    pub deck: Option<PathBuf>,
    /// zones whose crush strengths vary, e.g. zone.E,zone.K,zone.S (default: every zone)
    #[arg(long)]
    pub vary: Option<VaryList>,
    /// bounds on the varied strengths, e.g. zone.E=1000..4000psi,K=10..30MPa (default: the
    /// deck's strength / 4 to x 4)
    #[arg(long)]
    pub bounds: Option<BoundList>,
    /// ties: K=S (K's strength equals S's) or K=1.2*S; the tied zone follows the other
    #[arg(long)]
    pub tie: Option<TieList>,
    /// margins kept beyond the acceptance: crush=10% (crush <= 90 % of the available crush) and
    /// g=5% (peak g <= 95 % of the limit)
    #[arg(long, default_value = "crush=0%,g=0%")]
    pub margin: Margins,
    /// what is optimised: max-margin (the largest worst-case margin, min of the g and crush
    /// margins as fractions of their limits), min-g (lowest peak g subject to the crush margin)
    /// or max-crush-margin (most crush margin subject to the g limit)
    #[arg(long, default_value = "max-margin")]
    pub objective: Objective,
    /// write the sized deck here (comments kept, a header naming this command); - for stdout
    #[arg(long, value_parser = output::file_arg())]
    pub out: Option<FileOut>,
    /// sweep step of the drop angle of the full study, deg, 0.01 to 90 (must divide 90)
    #[arg(long, default_value = "1", allow_hyphen_values = true, value_parser = args::theta_step)]
    pub theta_step: f64,
    /// angle step of the optimiser's working set, deg (sweep angles that are multiples of it,
    /// plus the special and the governing angles); the answer is always checked on the full
    /// study
    #[arg(long, default_value = "5", allow_hyphen_values = true, value_parser = args::theta_step)]
    pub screen_step: f64,
    /// size on these sweep angles only, deg (e.g. 90 for an end drop); default every angle of
    /// the study
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub angles: Option<Vec<f64>>,
    /// evaluations of the working set per round, at most
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u32).range(4..=10000))]
    pub max_evaluations: u32,
    #[command(flatten)]
    pub model: ModelFlags,
}

/// The flag a declaration error is about.
fn flag(item: SpecItem) -> &'static str {
    match item {
        SpecItem::Vary => "--vary",
        SpecItem::Bounds => "--bounds",
        SpecItem::Ties => "--tie",
        SpecItem::Step => "--screen-step",
    }
}

/// A place and a strength in the unit system.
fn at(g: &Option<GoverningDrop>) -> String {
    g.as_ref().map_or("-".into(), |d| {
        format!(
            "{} deg, {}",
            caskdrop::design::problems::short_number(d.theta_deg),
            d.case_label
        )
    })
}

fn envelope_table(r: &SizingResult, u: UnitSystem, limit_g: f64) -> Table {
    let mut t = Table::new(
        "caskdrop size: the envelope before and after (full study)",
        &[
            "strengths",
            "max peak g CG [g]",
            "g margin [%]",
            "governing (peak g)",
            "max crush / available [-]",
            "crush margin [%]",
            &u.header("crush at it", Shown::Length),
            &u.header("available there", Shown::Length),
            "governing (crush)",
            "bottoming drops",
            "unfinished drops",
            "drops",
            "design verdict",
        ],
    );
    for (name, s) in [("deck", &r.before), ("sized", &r.after)] {
        let e: &EnvelopeSummary = s;
        t.row(vec![
            Cell::Text(name.into()),
            num(e.peak_g, 2),
            num(100.0 * e.g_margin, 1),
            Cell::Text(at(&e.peak_g_at)),
            num(e.crush_ratio, 3),
            num(100.0 * e.crush_margin, 1),
            e.crush_at
                .as_ref()
                .map_or(Cell::Empty, |d| q(u, Shown::Length, d.crush)),
            e.crush_at
                .as_ref()
                .map_or(Cell::Empty, |d| q(u, Shown::Length, d.available)),
            Cell::Text(at(&e.crush_at)),
            Cell::Int(e.bottoming as i64),
            Cell::Int(e.unfinished as i64),
            Cell::Int(e.drops as i64),
            Cell::Text(if e.pass { "PASS" } else { "FAIL" }.into()),
        ]);
    }
    t.note(format!(
        "g margin = 1 - peak g / {limit_g:.1} g limit; crush margin = 1 - crush / available crush, at the deepest impact; margins asked for: g {:.1} %, crush {:.1} %",
        100.0 * r.margins.g,
        100.0 * r.margins.crush
    ));
    t.note("design verdict: as `caskdrop design` (g limit, no bottoming, every drop finished; without the margins)");
    t.note("deceleration: the contact force over the weight, z F / (M g), at the CG (what an accelerometer there reads, in g)");
    t
}

fn strengths_table(r: &SizingResult, u: UnitSystem) -> Table {
    let mut t = Table::new(
        "caskdrop size: zone crush strengths",
        &[
            "zone",
            &u.header("deck", Shown::Pressure),
            &u.header("sized", Shown::Pressure),
            "change [%]",
            &u.header("lower bound", Shown::Pressure),
            &u.header("upper bound", Shown::Pressure),
            "tied to",
            "at a bound",
        ],
    );
    for z in &r.zones {
        t.row(vec![
            Cell::Text(z.zone.clone()),
            q(u, Shown::Pressure, z.before),
            q(u, Shown::Pressure, z.after),
            num(100.0 * (z.after / z.before - 1.0), 1),
            q(u, Shown::Pressure, z.range.lo),
            q(u, Shown::Pressure, z.range.hi),
            Cell::Text(
                z.tied_to
                    .as_ref()
                    .map_or(String::new(), |(o, k)| format!("{k} x {o}")),
            ),
            Cell::Text(z.at_bound.clone().unwrap_or_default()),
        ]);
    }
    t.note(format!("objective: {}", r.objective.describe()));
    t
}

fn sensitivity_table(r: &SizingResult) -> Table {
    let mut t = Table::new(
        "caskdrop size: sensitivities at the answer (per +1 % strength of the zone and the zones tied to it)",
        &[
            "zone",
            "d peak g [g]",
            "d crush / available [-]",
        ],
    );
    for s in &r.sensitivities {
        t.row(vec![
            Cell::Text(s.zone.clone()),
            num(s.peak_g_per_pct, 3),
            num(s.crush_ratio_per_pct, 4),
        ]);
    }
    t.note(format!(
        "forward differences over +2 % on the optimiser's working set ({} drops: the special and governing angles and a coarser grid, each distinct tolerance case once); of the governing drop, so they change where another drop takes over",
        r.working_drops
    ));
    t
}

/// `caskdrop size`.
pub fn run_size(a: &SizeArgs, u: UnitSystem, command: &str) -> Result<Outcome> {
    let text_out = Plan::default()
        .input("deck", a.deck.as_deref())
        .file("--out", a.out.as_ref())
        .check()?;
    let (p, spec, name) = match &a.deck {
        Some(path) => (
            load_deck(path)?,
            load_design(path)?,
            path.display().to_string(),
        ),
        None => (
            builtin_example()?,
            builtin_design()?,
            caskdrop::deck::HISTAR100_NAME.to_string(),
        ),
    };
    let (src, _) = crate::deck_source(a.deck.as_deref())?;
    let opts = DropOptions {
        model: a.model.model()?,
        ..DropOptions::default()
    };
    let sizing = SizingSpec {
        vary: a.vary.clone().map_or_else(
            || zone_strengths(&p).into_iter().map(|(z, _)| z).collect(),
            |v| v.0,
        ),
        bounds: a.bounds.clone().map(|b| b.0).unwrap_or_default(),
        ties: a.tie.clone().map(|t| t.0).unwrap_or_default(),
        margins: a.margin,
        objective: a.objective,
        max_evaluations: a.max_evaluations as usize,
        screen_step_deg: a.screen_step,
    };
    let start = Instant::now();
    caskdrop::design::study::check_study(&p, &spec, a.theta_step)?;
    let mut study = Study::new(&p, &spec, a.theta_step, opts)?;
    if let Some(degs) = &a.angles {
        study = study
            .only_angles(degs)
            .map_err(|e| anyhow::anyhow!("--angles: {e}"))?;
    }
    let areas_s = start.elapsed().as_secs_f64();
    let r = size(&study, &sizing, &|m| status(&format!("size: {m}"))).map_err(|e| match e {
        SizingError::Spec { item, message } => anyhow::anyhow!("{} {message}", flag(item)),
        e => anyhow::Error::from(e),
    })?;
    let total_s = start.elapsed().as_secs_f64();
    let limit = p.acceptance.peak_g;
    for t in [
        strengths_table(&r, u),
        envelope_table(&r, u, limit),
        sensitivity_table(&r),
    ] {
        writeln!(text_out, "{}", t.to_text())?;
    }
    if !r.feasible {
        writeln!(
            text_out,
            "INFEASIBLE: no strength set within the bounds passes every criterion with the margins; the least infeasible found (above) fails because:"
        )?;
        for b in &r.bindings {
            writeln!(text_out, "  {}", b.describe(u))?;
        }
        let stuck: Vec<String> = r
            .zones
            .iter()
            .filter_map(|z| {
                z.at_bound
                    .as_ref()
                    .map(|b| format!("{} at its {b} bound", z.zone))
            })
            .collect();
        if !stuck.is_empty() {
            writeln!(text_out, "  bounds reached: {}", stuck.join(", "))?;
        }
    }
    let timing = format!(
        "{total_s:.1} s in all ({areas_s:.1} s areas and curves once, {} working-set evaluations, {} full-study envelopes, {} rounds) on {} threads",
        r.evaluations,
        r.full_envelopes,
        r.rounds,
        r.threads
    );
    writeln!(
        text_out,
        "SIZING: {} ({})",
        if r.feasible { "FEASIBLE" } else { "INFEASIBLE" },
        timing
    )?;
    if !r.feasible {
        if a.out.is_some() {
            status("no deck written: nothing passes (see above why)");
        }
        return Ok(Outcome::Fail);
    }
    if let Some(out) = &a.out {
        let base = a.deck.as_deref().and_then(std::path::Path::parent);
        let text = sized_deck(&src, &name, command, &r, &study, u, base)?;
        out.write(text.as_bytes())?;
        if let FileOut::File(path) = out {
            status(&format!(
                "wrote {}: the sized deck; check it with: caskdrop design {}",
                path.display(),
                path.display()
            ));
        }
    } else {
        status("no deck written (give --out FILE to write the sized deck)");
    }
    Ok(Outcome::Done)
}

/// The sized deck: the input's text with the sized strengths, under a header naming the command
/// and the result; parsed back to check that it carries them.
fn sized_deck(
    src: &str,
    name: &str,
    command: &str,
    r: &SizingResult,
    study: &Study,
    u: UnitSystem,
    base: Option<&std::path::Path>,
) -> Result<String> {
    let a = &r.after;
    let mut header = vec![
        format!("Sized by: {command}"),
        format!("Sized from {name}: {}", r.objective.describe()),
        format!(
            "Full study at the sized strengths: peak g {:.2} g at {} (limit {:.1} g), deepest crush {:.1} % of the available at {}; design verdict {}",
            a.peak_g,
            at(&a.peak_g_at),
            study.package.acceptance.peak_g,
            100.0 * a.crush_ratio,
            at(&a.crush_at),
            if a.pass { "PASS" } else { "FAIL" }
        ),
        "Sized values (the rest of the deck is unchanged):".to_string(),
    ];
    for z in &r.zones {
        header.push(format!(
            "  zone.{} = {} (was {})",
            z.zone,
            u.show(Shown::Pressure, z.after),
            u.show(Shown::Pressure, z.before)
        ));
    }
    let text = strengths_deck(src, &r.strengths(), &header)?;
    let back = parse_deck(&text, name, base).context("internal: the sized deck does not parse")?;
    let want = with_strengths(&study.package, &r.strengths());
    for ((z, got), (_, w)) in zone_strengths(&back).iter().zip(zone_strengths(&want)) {
        if (got - w).abs() > 1e-6 * w {
            bail!("internal: the written deck has zone {z} = {got} Pa, the sizing {w} Pa");
        }
    }
    Ok(text)
}
