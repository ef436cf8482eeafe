//! The CSV tables a deck names, read relative to the deck's folder: a material's coupon curve
//! (`coupon = "FILE.csv"`) and a limiter's user F-d curve (`fd_curve = "FILE.csv"`). Their errors
//! name the deck field and the file's line.

use super::range::{COORDINATE, FORCE};
use super::raw::S;
use super::{Ctx, DeckError};
use crate::material::{DynamicLaw, Material, PressureLaw};
use crate::package::TabulatedCurve;
use crate::units::{parse_quantity, Quantity};
use std::path::PathBuf;

/// A coupon curve CSV: header `strain,pressure [unit]` (or `strain,ratio` for p/p_c), rows of
/// numbers; the plateau (median of the pressure between 10 % and 50 % strain) normalises it.
pub(super) fn coupon(ctx: &Ctx, c: &S, field: &str) -> Result<PressureLaw, DeckError> {
    let path = match &ctx.dir {
        Some(d) => d.join(c.get_ref()),
        None => PathBuf::from(c.get_ref()),
    };
    let val = Some(format!("\"{}\"", c.get_ref()));
    let bad = |m: String| ctx.err(c.span().start, field, val.clone(), m);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| bad(format!("cannot read coupon file {}: {e}", path.display())))?;
    // (1-based line number in the file, line), skipping blank and comment lines
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (header_no, header) = lines
        .next()
        .ok_or_else(|| bad(format!("{} is empty", path.display())))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    if cols.len() != 2
        || !cols[0].starts_with("strain")
        || !(cols[1].starts_with("pressure") || cols[1].starts_with("ratio"))
    {
        return Err(bad(format!(
            "{} line {header_no}: header must be `strain,pressure [psi]` (any pressure unit) or `strain,ratio` (p/p_c), found `{header}`",
            path.display()
        )));
    }
    let unit = cols[1]
        .split_once('[')
        .and_then(|(_, u)| u.strip_suffix(']'))
        .map(str::trim);
    if let Some(u) = unit {
        // checked for the user's sake; the normalised curve does not depend on it
        parse_quantity(&format!("1 {u}"), Quantity::Pressure).map_err(|e| {
            bad(format!(
                "{} line {header_no}: the pressure unit [{u}]: {e}",
                path.display()
            ))
        })?;
    }
    let mut strain = Vec::new();
    let mut p = Vec::new();
    for (lineno, line) in lines {
        let row: Vec<&str> = line.split(',').map(str::trim).collect();
        let parse = |s: &str| s.parse::<f64>().ok().filter(|x| x.is_finite());
        let (2, Some(e), Some(v)) = (
            row.len(),
            row.first().and_then(|s| parse(s)),
            row.get(1).and_then(|s| parse(s)),
        ) else {
            return Err(bad(format!(
                "{} line {lineno}: expected two finite numbers, found `{line}`",
                path.display()
            )));
        };
        // the curve is normalised by its own plateau, so the values stay in the file's unit
        if v < 0.0 {
            return Err(bad(format!(
                "{} line {lineno}: pressure {v} is negative; expected a crush pressure >= 0",
                path.display()
            )));
        }
        if strain.last().is_some_and(|&l: &f64| e <= l) || !(0.0..=1.0).contains(&e) {
            return Err(bad(format!(
                "{} line {lineno}: strain {e} must be in [0, 1] and increase strictly",
                path.display()
            )));
        }
        if p.last().is_some_and(|&l: &f64| v < l) {
            return Err(bad(format!(
                "{} line {lineno}: pressure {v} decreases; the coupon curve must be non-decreasing",
                path.display()
            )));
        }
        strain.push(e);
        p.push(v);
    }
    if strain.len() < 3 {
        return Err(bad(format!(
            "{}: at least 3 rows are needed",
            path.display()
        )));
    }
    let mut plateau: Vec<f64> = strain
        .iter()
        .zip(&p)
        .filter(|(e, _)| (0.1..=0.5).contains(*e))
        .map(|(_, v)| *v)
        .collect();
    if plateau.is_empty() {
        return Err(bad(format!(
            "{}: no points between 10 % and 50 % strain to define the plateau",
            path.display()
        )));
    }
    plateau.sort_by(f64::total_cmp);
    let pc = plateau[plateau.len() / 2];
    if pc <= 0.0 {
        return Err(bad(format!(
            "{}: the plateau pressure is not positive",
            path.display()
        )));
    }
    if strain[0] > 0.0 {
        strain.insert(0, 0.0);
        p.insert(0, 0.0);
    }
    Ok(PressureLaw::Table {
        strain,
        ratio: p.iter().map(|v| v / pc).collect(),
    })
}

/// A user-supplied F-d curve: CSV with header `crush [unit],force [unit]` (e.g.
/// `crush [in],force [kip]`), rows of numbers, crush strictly increasing from 0, force >= 0.
pub(super) fn fd_curve(
    ctx: &Ctx,
    c: &S,
    material: Option<&S>,
    names: &[String],
    materials: &[Material],
    field: &str,
) -> Result<TabulatedCurve, DeckError> {
    let path = match &ctx.dir {
        Some(d) => d.join(c.get_ref()),
        None => PathBuf::from(c.get_ref()),
    };
    let val = Some(format!("\"{}\"", c.get_ref()));
    let bad = |m: String| ctx.err(c.span().start, field, val.clone(), m);
    let file = path.display().to_string();
    let text = std::fs::read_to_string(&path)
        .map_err(|e| bad(format!("cannot read F-d curve file {file}: {e}")))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines
        .next()
        .ok_or_else(|| bad(format!("{file} is empty")))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let unit = |col: Option<&&str>, name: &str| -> Option<String> {
        let c = col?;
        c.starts_with(name)
            .then(|| {
                c.split_once('[')
                    .and_then(|(_, u)| u.strip_suffix(']'))
                    .map(|u| u.trim().to_string())
            })
            .flatten()
    };
    let (Some(du), Some(fu)) = (unit(cols.first(), "crush"), unit(cols.get(1), "force")) else {
        return Err(bad(format!(
            "{file} line 1: header must be `crush [unit],force [unit]`, e.g. `crush [in],force [kip]`; found `{header}`"
        )));
    };
    let mut crush = Vec::new();
    let mut force = Vec::new();
    for (i, line) in lines {
        let lineno = i + 1;
        let row: Vec<&str> = line.split(',').map(str::trim).collect();
        let num = |k: usize, u: &str, q: Quantity| -> Result<f64, DeckError> {
            let cell = row.get(k).copied().unwrap_or("");
            parse_quantity(&format!("{cell} {u}"), q).map_err(|e| {
                bad(format!(
                    "{file} line {lineno}, column {}: `{cell}`: {e}",
                    k + 1
                ))
            })
        };
        let d = num(0, &du, Quantity::Length)?;
        let f = num(1, &fu, Quantity::Force)?;
        if crush.last().is_some_and(|&l: &f64| d <= l) || (crush.is_empty() && d < 0.0) {
            return Err(bad(format!(
                "{file} line {lineno}: crush {} {du} does not increase; the crush column must increase strictly from 0",
                row[0]
            )));
        }
        if f < 0.0 {
            return Err(bad(format!(
                "{file} line {lineno}: force {} {fu} is negative; expected a force >= 0",
                row[1]
            )));
        }
        for (x, r, q, k) in [
            (d, &COORDINATE, Quantity::Length, 0),
            (f, &FORCE, Quantity::Force, 1),
        ] {
            if !r.contains(x) {
                return Err(bad(format!(
                    "{file} line {lineno}, column {}: {} {} is out of range: expected {}, {}; {}",
                    k + 1,
                    row[k],
                    if k == 0 { &du } else { &fu },
                    q.expected(),
                    r.text,
                    r.why
                )));
            }
        }
        crush.push(d);
        force.push(f);
    }
    if crush.len() < 2 {
        return Err(bad(format!("{file}: at least 2 rows are needed")));
    }
    if crush[0] > 0.0 {
        crush.insert(0, 0.0);
        force.insert(0, 0.0);
    }
    let dynamic = match material {
        Some(m) => {
            let i = names.iter().position(|n| n == m.get_ref()).ok_or_else(|| {
                ctx.err(
                    m.span().start,
                    &field.replace("fd_curve", "fd_material"),
                    Some(format!("\"{}\"", m.get_ref())),
                    format!("no such material; expected one of: {}", names.join(", ")),
                )
            })?;
            materials[i].dynamic.clone()
        }
        None => DynamicLaw::Constant(1.0),
    };
    Ok(TabulatedCurve {
        source: file,
        crush,
        force,
        dynamic,
    })
}
