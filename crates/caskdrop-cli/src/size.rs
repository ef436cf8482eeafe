//! `caskdrop size`: parse the sizing's declaration, call `caskdrop::commands::size`, print the
//! answer and write the sized deck (atomically, never over the input). The work is in the
//! library.

use crate::output::{status, FileOut, Plan};
use crate::{args, output, ModelFlags, Outcome};
use anyhow::Result;
use caskdrop::commands::{
    self, BoundList, CommandError, DeckHeader, DeckSource, Margins, Objective, SizeSpec,
    SizingError, SizingSpec, SpecItem, TieList, VaryList,
};
use caskdrop::report::size::{size_tables, size_verdict_lines};
use caskdrop::{DropOptions, UnitSystem};
use clap::Args;
use std::path::PathBuf;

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
        SpecItem::Angles => "--angles",
    }
}

/// `caskdrop size`.
pub fn run_size(a: &SizeArgs, u: UnitSystem, command: &str) -> Result<Outcome> {
    let text_out = Plan::default()
        .input("deck", a.deck.as_deref())
        .file("--out", a.out.as_ref())
        .check()?;
    let spec = SizeSpec {
        deck: a.deck.clone().map_or(DeckSource::Builtin, DeckSource::File),
        theta_step_deg: a.theta_step,
        angles: a.angles.clone(),
        options: DropOptions {
            model: a.model.model()?,
            ..DropOptions::default()
        },
        sizing: SizingSpec {
            vary: a.vary.clone().map(|v| v.0).unwrap_or_default(),
            bounds: a.bounds.clone().map(|b| b.0).unwrap_or_default(),
            ties: a.tie.clone().map(|t| t.0).unwrap_or_default(),
            margins: a.margin,
            objective: a.objective,
            max_evaluations: a.max_evaluations as usize,
            screen_step_deg: a.screen_step,
        },
        write_deck: a.out.as_ref().map(|_| DeckHeader {
            lines: vec![format!("Sized by: {command}")],
            dir: a
                .deck
                .as_deref()
                .and_then(std::path::Path::parent)
                .map(std::path::Path::to_path_buf),
        }),
    };
    let out = commands::size(&spec, &|m| status(&format!("size: {m}"))).map_err(|e| match e {
        CommandError::Sizing(SizingError::Spec { item, message }) => {
            anyhow::anyhow!("{} {message}", flag(item))
        }
        e => anyhow::Error::from(e),
    })?;
    let r = &out.result;
    for t in size_tables(r, u, out.package.acceptance.peak_g) {
        writeln!(text_out, "{}", t.to_text())?;
    }
    let timing = format!(
        "{:.1} s in all ({:.1} s areas and curves once, {} working-set evaluations, {} full-study envelopes, {} rounds) on {} threads",
        out.total_seconds,
        out.areas_seconds,
        r.evaluations,
        r.full_envelopes,
        r.rounds,
        r.threads
    );
    for line in size_verdict_lines(r, u, &timing) {
        writeln!(text_out, "{line}")?;
    }
    if !r.feasible {
        if a.out.is_some() {
            status("no deck written: nothing passes (see above why)");
        }
        return Ok(Outcome::Fail);
    }
    match (&a.out, &out.deck_text) {
        (Some(o), Some(text)) => {
            o.write(text.as_bytes())?;
            if let FileOut::File(path) = o {
                status(&format!(
                    "wrote {}: the sized deck; check it with: caskdrop design {}",
                    path.display(),
                    path.display()
                ));
            }
        }
        _ => status("no deck written (give --out FILE to write the sized deck)"),
    }
    Ok(Outcome::Done)
}
