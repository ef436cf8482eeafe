//! Input deck (TOML): parse, convert every dimensioned value to SI, and check the package.
//!
//! Every error names the file, the line and column, the field, the value and what was expected
//! (with a unit). See `docs/deck.md` and `examples/histar100.toml` for the format.

use crate::crush::LimiterGeometry;
use crate::geometry::solid::ProfileError;
use crate::geometry::{HoneycombZone, Region, RigidCore, SolidOfRevolution, ZoneMap};
use crate::material::{CellDirection, DynamicLaw, Material, PressureLaw};
use crate::package::{Acceptance, Attachment, End, Limiter, Package, TabulatedCurve};
use crate::units::{parse_quantity, Quantity, G0};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// The built-in example: the HI-STAR 100-like benchmark package (geometry inferred).
pub const HISTAR100_TOML: &str = include_str!("../../../examples/histar100.toml");

/// Name under which the built-in example is reported.
pub const HISTAR100_NAME: &str = "built-in example examples/histar100.toml";

/// An error in a deck, with its location.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{at}: {field}{value_part}: {message}", at = if *line > 0 { format!(":{line}:{column}") } else { String::new() }, value_part = value.as_ref().map(|v| format!(" = {v}")).unwrap_or_default())]
pub struct DeckError {
    /// the deck file (or the built-in example's name)
    pub file: String,
    /// 1-based line (0 when the file could not be read: no location)
    pub line: usize,
    /// 1-based column
    pub column: usize,
    /// dotted path of the field, e.g. `limiters.top.zones[1].crush_strength`
    pub field: String,
    /// the offending value, as written
    pub value: Option<String>,
    /// what is wrong and what was expected
    pub message: String,
}

// ---------------------------------------------------------------- raw deck (as written)

type S = Spanned<String>;
type F = Spanned<f64>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDeck {
    package: Spanned<RawPackage>,
    acceptance: Spanned<RawAcceptance>,
    overpack: Spanned<RawSolid>,
    materials: BTreeMap<String, Spanned<RawMaterial>>,
    limiters: RawLimiters,
    /// read by [`parse_design`]
    #[serde(default, rename = "design")]
    _design: Option<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPackage {
    name: S,
    #[serde(default)]
    geometry_inferred: bool,
    mass: S,
    cg: S,
    inertia: Option<S>,
    #[serde(default)]
    inertia_parts: Vec<Spanned<RawInertiaPart>>,
    drop_height: S,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInertiaPart {
    name: S,
    mass: S,
    radius: S,
    x_min: S,
    x_max: S,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAcceptance {
    peak_g: S,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolid {
    profile: Spanned<Vec<[S; 2]>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    elastic_strain: Option<F>,
    lockup_strain: Option<F>,
    lockup_stiffness: Option<F>,
    coupon: Option<S>,
    transverse_ratio: F,
    dynamic: Spanned<RawDynamic>,
    #[serde(default)]
    temperature: Vec<Spanned<(S, F)>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDynamic {
    a: Option<F>,
    b: Option<S>,
    constant: Option<F>,
    table: Option<Vec<Spanned<(S, F)>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimiters {
    top: Spanned<RawLimiter>,
    bottom: Spanned<RawLimiter>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct RawLimiter {
    same_as: Option<S>,
    mass: Option<S>,
    centroid: Option<S>,
    unloading_stiffness: Option<S>,
    envelope: Option<Spanned<Vec<[S; 2]>>>,
    backbone: Option<Vec<Spanned<Vec<[S; 2]>>>>,
    zones: Option<Vec<Spanned<RawZone>>>,
    fd_curve: Option<S>,
    fd_material: Option<S>,
    attachment: Option<Spanned<RawAttachment>>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct RawAttachment {
    axial: S,
    transverse: S,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct RawZone {
    name: S,
    material: S,
    cells: S,
    crush_strength: S,
    lockup_strain: Option<F>,
    rest: Option<Spanned<bool>>,
    #[serde(default)]
    regions: Vec<Spanned<RawRegion>>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct RawRegion {
    s_min: Option<S>,
    s_max: Option<S>,
    r_min: Option<S>,
    r_max: Option<S>,
}

// ---------------------------------------------------------------- context for errors

struct Ctx<'a> {
    file: String,
    src: &'a str,
    dir: Option<PathBuf>,
}

impl Ctx<'_> {
    fn loc(&self, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(self.src.len());
        while !self.src.is_char_boundary(offset) {
            offset -= 1;
        }
        let upto = &self.src[..offset];
        let line = upto.matches('\n').count() + 1;
        let col = upto.rfind('\n').map_or(upto.len(), |i| upto.len() - i - 1) + 1;
        (line, col)
    }
    fn err(
        &self,
        offset: usize,
        field: &str,
        value: Option<String>,
        message: impl Into<String>,
    ) -> DeckError {
        let (line, column) = self.loc(offset);
        DeckError {
            file: self.file.clone(),
            line,
            column,
            field: field.to_string(),
            value,
            message: message.into(),
        }
    }
    /// A quantity in SI.
    fn q(&self, v: &S, q: Quantity, field: &str) -> Result<f64, DeckError> {
        parse_quantity(v.get_ref(), q).map_err(|e| {
            self.err(
                v.span().start,
                field,
                Some(format!("\"{}\"", v.get_ref())),
                e.to_string(),
            )
        })
    }
    /// A strictly positive quantity.
    fn pos(&self, v: &S, q: Quantity, field: &str) -> Result<f64, DeckError> {
        let x = self.q(v, q, field)?;
        if x <= 0.0 {
            return Err(self.err(
                v.span().start,
                field,
                Some(format!("\"{}\"", v.get_ref())),
                format!("must be greater than zero; expected {}", q.expected()),
            ));
        }
        Ok(x)
    }
    /// A plain number within (lo, hi) (open) or [lo, hi] when `closed`.
    fn num(
        &self,
        v: &F,
        lo: f64,
        hi: f64,
        closed: bool,
        field: &str,
        what: &str,
    ) -> Result<f64, DeckError> {
        let x = *v.get_ref();
        let ok = x.is_finite()
            && if closed {
                x >= lo && x <= hi
            } else {
                x > lo && x < hi
            };
        if !ok {
            let (a, b) = if closed { ('[', ']') } else { ('(', ')') };
            return Err(self.err(
                v.span().start,
                field,
                Some(format!("{x}")),
                format!("expected {what}, a dimensionless number in {a}{lo}, {hi}{b}"),
            ));
        }
        Ok(x)
    }
}

// ---------------------------------------------------------------- entry points

/// Parse a deck from text. `file` names it in error messages; `dir` resolves relative paths
/// (coupon CSVs).
pub fn parse_deck(src: &str, file: &str, dir: Option<&Path>) -> Result<Package, DeckError> {
    let ctx = Ctx {
        file: file.to_string(),
        src,
        dir: dir.map(Path::to_path_buf),
    };
    let raw: RawDeck = toml::from_str(src).map_err(|e| toml_error(&ctx, &e))?;
    build(&ctx, raw)
}

/// Whether `k` is a TOML key as written left of `=` (bare or dotted, maybe quoted).
fn is_key(k: &str) -> bool {
    !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-. \"'".contains(c))
}

/// What a required field holds, for "missing field" errors.
fn missing_hint(name: &str) -> String {
    let q = match name {
        "mass" => Some(Quantity::Mass),
        "cg" | "drop_height" | "radius" | "x_min" | "x_max" => Some(Quantity::Length),
        "peak_g" => Some(Quantity::Acceleration),
        "crush_strength" => Some(Quantity::Pressure),
        "axial" | "transverse" => Some(Quantity::Force),
        _ => None,
    };
    match (q, name) {
        (Some(q), _) => format!("; expected {}", q.expected()),
        (None, "profile") => "; expected a list of [s, r] points, e.g. profile = [[\"-100 in\", \"48 in\"], [\"100 in\", \"48 in\"]]".into(),
        (None, "transverse_ratio") => "; expected a number in [0, 1], e.g. transverse_ratio = 0.1".into(),
        (None, "dynamic") => "; expected e.g. dynamic = { a = 1.0, b = \"0.01 s/m\" }".into(),
        (None, "material") => "; expected the name of one of the [materials.NAME] tables".into(),
        (None, "name") => "; expected a name, e.g. name = \"E\"".into(),
        (None, "cells") => "; expected \"axial\", \"radial\" or \"cross-core\"".into(),
        (None, "top" | "bottom") => "; expected a [limiters.top] and a [limiters.bottom] table (the bottom may be same_as = \"top\")".into(),
        _ => String::new(),
    }
}

/// A TOML syntax or structure error, located, with the dotted field it concerns when that can
/// be read from the source (the table header above the error and the key on its line).
fn toml_error(ctx: &Ctx, e: &toml::de::Error) -> DeckError {
    let src = ctx.src;
    let mut off = e.span().map_or(0, |s| s.start).min(src.len());
    while !src.is_char_boundary(off) {
        off -= 1;
    }
    let msg = e.message().trim().to_string();
    let structural = [
        "missing field",
        "unknown field",
        "invalid type",
        "invalid length",
    ]
    .iter()
    .any(|p| msg.starts_with(p));
    if !structural {
        let msg = if msg.is_empty() {
            "unexpected character"
        } else {
            &msg
        };
        return ctx.err(off, "deck", None, format!("not valid TOML: {msg}"));
    }
    // the table the error is in: the last table header ([a.b] or [[a.b]]) up to the error's
    // line (a line of a multi-line array may also start with '[')
    let line_start = src[..off].rfind('\n').map_or(0, |i| i + 1);
    let line_end = src[off..].find('\n').map_or(src.len(), |i| off + i);
    let uncomment = |l: &str| l.split('#').next().unwrap_or("").trim().to_string();
    let is_header = |l: &str| {
        let name = l.trim_start_matches('[').trim_end_matches(']').trim();
        l.starts_with('[')
            && l.ends_with(']')
            && !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_-. \"".contains(c))
    };
    let header = src[..line_end]
        .lines()
        .map(uncomment)
        .rfind(|l| is_header(l))
        .unwrap_or_default();
    let mut table = header
        .trim_start_matches('[')
        .trim_end_matches(']')
        .trim()
        .to_string();
    if header.starts_with("[[") {
        let n = src[..line_end]
            .lines()
            .filter(|l| uncomment(l) == header)
            .count();
        table = format!("{table}[{}]", n.saturating_sub(1));
    }
    let line = &src[line_start..line_end];
    let on_header = is_header(&uncomment(line));
    // `key = value` on the error's line, and whether the error lies inside the value
    let (key, in_value) = match line.split_once('=') {
        Some((k, _)) if is_key(k.trim()) => {
            (Some(k.trim().to_string()), off > line_start + k.len())
        }
        _ => (None, false),
    };
    let quoted = |prefix: &str| {
        msg.strip_prefix(prefix)
            .and_then(|r| r.split('`').next())
            .map(str::to_string)
    };
    let missing = quoted("missing field `");
    let unknown = quoted("unknown field `");
    let join = |parts: &[&str]| {
        parts
            .iter()
            .filter(|p| !p.is_empty())
            .copied()
            .collect::<Vec<_>>()
            .join(".")
    };
    let k = key.as_deref().unwrap_or("");
    let field = if on_header && unknown.is_some() {
        table.clone()
    } else if let Some(m) = missing.as_ref().or(unknown.as_ref()) {
        if in_value {
            join(&[&table, k, m])
        } else {
            join(&[&table, m])
        }
    } else {
        join(&[&table, k])
    };
    let field = if field.is_empty() {
        "deck".to_string()
    } else {
        field
    };
    let hint = if msg.starts_with("invalid type") && msg.contains("expected a string") {
        "; a dimensioned value is a string with its unit, e.g. \"9 m\", \"2500 psi\"".to_string()
    } else if msg.starts_with("invalid type") && msg.contains("expected f64") {
        "; expected a plain number without quotes or unit, e.g. 0.65".to_string()
    } else if let Some(m) = &missing {
        missing_hint(m)
    } else {
        String::new()
    };
    let value = if msg.starts_with("missing field") || msg.starts_with("unknown field") {
        None
    } else {
        src[off..]
            .get(..e.span().map_or(0, |s| s.end.saturating_sub(s.start)))
            .map(|v| v.trim().to_string())
            .filter(|v| !v.is_empty() && !v.contains('\n'))
    };
    ctx.err(off, &field, value, format!("{msg}{hint}"))
}

/// Read and parse a deck file.
pub fn load_deck(path: &Path) -> Result<Package, DeckError> {
    let src = read_deck_file(path)?;
    parse_deck(&src, &path.display().to_string(), path.parent())
}

/// The text of a deck file, or an error naming it.
fn read_deck_file(path: &Path) -> Result<String, DeckError> {
    std::fs::read_to_string(path).map_err(|e| DeckError {
        file: path.display().to_string(),
        line: 0,
        column: 0,
        field: "deck".into(),
        value: None,
        message: format!("cannot read the file: {e}"),
    })
}

/// The built-in HI-STAR 100-like example (geometry inferred).
pub fn builtin_example() -> Result<Package, DeckError> {
    parse_deck(HISTAR100_TOML, HISTAR100_NAME, None)
}

// ---------------------------------------------------------------- building the package

fn build(ctx: &Ctx, raw: RawDeck) -> Result<Package, DeckError> {
    let rp = raw.package.get_ref();
    let mass = ctx.pos(&rp.mass, Quantity::Mass, "package.mass")?;
    let cg = ctx.q(&rp.cg, Quantity::Length, "package.cg")?;
    let drop_height = ctx.pos(&rp.drop_height, Quantity::Length, "package.drop_height")?;
    let inertia = match (&rp.inertia, rp.inertia_parts.is_empty()) {
        (Some(i), true) => ctx.pos(i, Quantity::Inertia, "package.inertia")?,
        (None, false) => inertia_from_parts(ctx, &rp.inertia_parts, cg)?,
        (Some(i), false) => {
            return Err(ctx.err(
                i.span().start,
                "package.inertia",
                Some(format!("\"{}\"", i.get_ref())),
                "give either `inertia` or `inertia_parts`, not both",
            ))
        }
        (None, true) => {
            return Err(ctx.err(
                raw.package.span().start,
                "package.inertia",
                None,
                "missing: give the transverse mass moment of inertia about the CG, e.g. inertia = \"1.443e9 lb in^2\", or [[package.inertia_parts]]",
            ))
        }
    };
    let peak_g = ctx.pos(
        &raw.acceptance.get_ref().peak_g,
        Quantity::Acceleration,
        "acceptance.peak_g",
    )? / G0;

    let overpack = solid(
        ctx,
        &raw.overpack.get_ref().profile,
        "overpack.profile",
        1.0,
    )?;

    let overpack_at = raw.overpack.get_ref().profile.span().start;
    let (x0, x1) = overpack.s_range();
    if cg < x0 || cg > x1 {
        return Err(ctx.err(
            rp.cg.span().start,
            "package.cg",
            Some(format!("\"{}\"", rp.cg.get_ref())),
            format!(
                "the CG must lie within the overpack's length, x from {x0:.4} m to {x1:.4} m (same datum as overpack.profile); expected a length"
            ),
        ));
    }

    let mut names: Vec<String> = Vec::new();
    let mut materials = Vec::new();
    for (name, m) in &raw.materials {
        materials.push(material(ctx, name, m)?);
        names.push(name.clone());
    }

    let lims = &raw.limiters;
    let top_raw = lims.top.get_ref();
    let top_at = lims.top.span().start;
    let top = limiter(
        ctx,
        top_raw,
        top_at,
        End::Top,
        &names,
        &mut materials,
        &overpack,
        overpack_at,
        "limiters.top",
    )?;
    if let Some(same) = &top_raw.same_as {
        return Err(ctx.err(
            same.span().start,
            "limiters.top.same_as",
            Some(format!("\"{}\"", same.get_ref())),
            "only the bottom limiter may be same_as = \"top\"; describe the top limiter in full",
        ));
    }
    let bottom_raw = lims.bottom.get_ref();
    if let Some(same) = &bottom_raw.same_as {
        let b = bottom_raw;
        let others = [
            ("mass", b.mass.is_some()),
            ("centroid", b.centroid.is_some()),
            ("unloading_stiffness", b.unloading_stiffness.is_some()),
            ("envelope", b.envelope.is_some()),
            ("backbone", b.backbone.is_some()),
            ("zones", b.zones.is_some()),
            ("attachment", b.attachment.is_some()),
        ];
        let given: Vec<&str> = others.iter().filter(|(_, g)| *g).map(|(n, _)| *n).collect();
        if !given.is_empty() {
            return Err(ctx.err(
                same.span().start,
                "limiters.bottom.same_as",
                Some(format!("\"{}\"", same.get_ref())),
                format!(
                    "same_as = \"top\" copies the whole top limiter, but [limiters.bottom] also gives {}; remove same_as and describe the bottom limiter in full, or remove those fields",
                    given.join(", ")
                ),
            ));
        }
    }
    let bottom = match &bottom_raw.same_as {
        Some(same) => {
            if same.get_ref() != "top" {
                return Err(ctx.err(
                    same.span().start,
                    "limiters.bottom.same_as",
                    Some(format!("\"{}\"", same.get_ref())),
                    "expected \"top\" (the bottom limiter may copy the top one)",
                ));
            }
            limiter(
                ctx,
                top_raw,
                top_at,
                End::Bottom,
                &names,
                &mut materials,
                &overpack,
                overpack_at,
                "limiters.bottom (same as top)",
            )?
        }
        None => limiter(
            ctx,
            bottom_raw,
            lims.bottom.span().start,
            End::Bottom,
            &names,
            &mut materials,
            &overpack,
            overpack_at,
            "limiters.bottom",
        )?,
    };
    let limiter_mass = top.mass + bottom.mass;
    if limiter_mass >= mass {
        // point at the heavier limiter's own mass entry
        let (m, name) = match (&bottom_raw.same_as, &bottom_raw.mass) {
            (None, Some(bm)) if bottom.mass > top.mass => (Some(bm), "limiters.bottom.mass"),
            _ => (top_raw.mass.as_ref(), "limiters.top.mass"),
        };
        return Err(ctx.err(
            m.map_or(top_at, |m| m.span().start),
            name,
            m.map(|m| format!("\"{}\"", m.get_ref())),
            format!(
                "the two limiters weigh {limiter_mass:.0} kg together (top {:.0} kg + bottom {:.0} kg), not less than the package mass {mass:.0} kg; package.mass is the total, limiters included",
                top.mass, bottom.mass
            ),
        ));
    }
    Ok(Package {
        name: rp.name.get_ref().clone(),
        geometry_inferred: rp.geometry_inferred,
        mass,
        cg,
        inertia,
        drop_height,
        acceptance: Acceptance { peak_g },
        overpack,
        materials,
        limiters: [top, bottom],
        scale: 1.0,
    })
}

/// Transverse inertia of uniform solid cylinders about the CG:
/// I = sum m (3 r^2 + L^2) / 12 + m (x_c - x_cg)^2.
fn inertia_from_parts(
    ctx: &Ctx,
    parts: &[Spanned<RawInertiaPart>],
    cg: f64,
) -> Result<f64, DeckError> {
    let mut total = 0.0;
    for (i, p) in parts.iter().enumerate() {
        let f = |n: &str| format!("package.inertia_parts[{i}].{n}");
        let p = p.get_ref();
        let m = ctx.pos(&p.mass, Quantity::Mass, &f("mass"))?;
        let r = ctx.pos(&p.radius, Quantity::Length, &f("radius"))?;
        let a = ctx.q(&p.x_min, Quantity::Length, &f("x_min"))?;
        let b = ctx.q(&p.x_max, Quantity::Length, &f("x_max"))?;
        if b <= a {
            return Err(ctx.err(
                p.x_max.span().start,
                &f("x_max"),
                Some(format!("\"{}\"", p.x_max.get_ref())),
                format!("must be greater than x_min of part '{}'", p.name.get_ref()),
            ));
        }
        let l = b - a;
        let xc = 0.5 * (a + b);
        total += m * (3.0 * r * r + l * l) / 12.0 + m * (xc - cg) * (xc - cg);
        if !total.is_finite() {
            return Err(ctx.err(
                p.radius.span().start,
                &f("radius"),
                Some(format!("\"{}\"", p.radius.get_ref())),
                "the inertia of the parts overflows; check the parts' masses and dimensions",
            ));
        }
    }
    Ok(total)
}

/// The rigid part of `part` within a limiter whose envelope starts at `s0`: the part cut to
/// s >= s0; a part that ends at s0 (within a nanometre a metre, the same point written in other
/// units) leaves its end face, a flat disk of its end radius (an end pad bolted to the overpack's
/// end face bears on that face). None if the part ends before s0.
fn rigid_within(part: &SolidOfRevolution, s0: f64) -> Option<SolidOfRevolution> {
    if let Some(p) = part.clipped_below(s0) {
        return Some(p);
    }
    let s1 = part.s_range().1;
    if s1 < s0 - 1e-9 * (1.0 + s0.abs()) {
        return None;
    }
    part.radius_at(s1)
        .and_then(|r| SolidOfRevolution::disk(s0, r).ok())
}

fn solid(
    ctx: &Ctx,
    pts: &Spanned<Vec<[S; 2]>>,
    field: &str,
    sign: f64,
) -> Result<SolidOfRevolution, DeckError> {
    let mut v = Vec::new();
    for (i, [s, r]) in pts.get_ref().iter().enumerate() {
        let s_val = ctx.q(s, Quantity::Length, &format!("{field}[{i}][0]"))?;
        let r_val = ctx.q(r, Quantity::Length, &format!("{field}[{i}][1]"))?;
        if r_val < 0.0 {
            return Err(ctx.err(
                r.span().start,
                &format!("{field}[{i}][1]"),
                Some(format!("\"{}\"", r.get_ref())),
                "a radius must not be negative; expected a length >= 0",
            ));
        }
        v.push((sign * s_val, r_val));
    }
    if sign < 0.0 {
        v.reverse();
    }
    SolidOfRevolution::new(v).map_err(|e| {
        // point at the offending point where there is one (indices are in profile order; a
        // reversed profile never reaches here with an index, it is only used for the overpack)
        let at = match &e {
            ProfileError::Decreasing { index, .. } | ProfileError::NegativeRadius { index, .. } => {
                Some(*index)
            }
            ProfileError::NotFinite(index) => Some(*index),
            _ => None,
        }
        .filter(|_| sign > 0.0)
        .and_then(|i| pts.get_ref().get(i).map(|p| (i, &p[0])));
        match at {
            Some((i, s)) => ctx.err(
                s.span().start,
                &format!("{field}[{i}][0]"),
                Some(format!("\"{}\"", s.get_ref())),
                format!("{e}. A profile is a list of [s, r] points with s not decreasing, e.g. [[\"81.5 in\", \"64 in\"], [\"134.7 in\", \"64 in\"]]"),
            ),
            None => ctx.err(
                pts.span().start,
                field,
                None,
                format!("{e}. A profile is a list of [s, r] points with s not decreasing, e.g. [[\"81.5 in\", \"64 in\"], [\"134.7 in\", \"64 in\"]]"),
            ),
        }
    })
}

fn material(ctx: &Ctx, name: &str, m: &Spanned<RawMaterial>) -> Result<Material, DeckError> {
    let at = |n: &str| format!("materials.{name}.{n}");
    let r = m.get_ref();
    let law = match (&r.coupon, &r.lockup_strain) {
        (Some(c), None) => {
            // the coupon curve fixes the whole shape: analytic parameters would be ignored
            let extra = [("elastic_strain", &r.elastic_strain), ("lockup_stiffness", &r.lockup_stiffness)];
            if let Some((n, Some(v))) = extra.iter().find(|(_, v)| v.is_some()) {
                return Err(ctx.err(
                    v.span().start,
                    &at(n),
                    Some(format!("{}", v.get_ref())),
                    format!("{n} belongs to the analytic law; with coupon = \"{}\" the coupon curve gives the whole shape: remove {n} or the coupon", c.get_ref()),
                ));
            }
            coupon(ctx, c, &at("coupon"))?
        }
        (None, Some(lock)) => {
            let lockup = ctx.num(lock, 0.0, 1.0, false, &at("lockup_strain"), "the lock-up strain (paper: 0.6-0.7)")?;
            let el = match &r.elastic_strain {
                Some(e) => ctx.num(e, 0.0, lockup, false, &at("elastic_strain"), "the strain at the end of the elastic rise, below the lock-up strain")?,
                None => 0.02_f64.min(0.5 * lockup),
            };
            let k = match &r.lockup_stiffness {
                Some(k) => ctx.num(k, 0.0, 1e6, false, &at("lockup_stiffness"), "the lock-up stiffness k (p = (1 + k) p_c at full compaction)")?,
                None => 20.0,
            };
            PressureLaw::Analytic {
                elastic_strain: el,
                lockup_strain: lockup,
                lockup_stiffness: k,
            }
        }
        (Some(c), Some(_)) => {
            return Err(ctx.err(c.span().start, &at("coupon"), None, "give either a coupon table or lockup_strain (analytic law), not both"))
        }
        (None, None) => {
            return Err(ctx.err(
                m.span().start,
                &at("lockup_strain"),
                None,
                "missing: give lockup_strain (e.g. 0.65) for the analytic law, or coupon = \"file.csv\"",
            ))
        }
    };
    let transverse_ratio = ctx.num(
        &r.transverse_ratio,
        0.0,
        1.0,
        true,
        &at("transverse_ratio"),
        "the transverse over axial crush strength of uniaxial honeycomb",
    )?;
    let d = r.dynamic.get_ref();
    if let (Some(b), None) = (&d.b, &d.a) {
        return Err(ctx.err(
            b.span().start,
            &at("dynamic.b"),
            Some(format!("\"{}\"", b.get_ref())),
            "b is the slope of z = a + b v and needs a: expected e.g. dynamic = { a = 1.0, b = \"0.01 s/m\" }",
        ));
    }
    let dynamic = match (&d.a, &d.constant, &d.table) {
        (Some(a), None, None) => {
            let a = ctx.num(a, 0.0, 100.0, false, &at("dynamic.a"), "the intercept a of z = a + b v")?;
            let b = match &d.b {
                Some(b) => ctx.q(b, Quantity::InverseVelocity, &at("dynamic.b"))?,
                None => 0.0,
            };
            if b < 0.0 {
                return Err(ctx.err(r.dynamic.span().start, &at("dynamic.b"), None, "the slope b of z = a + b v must not be negative; expected e.g. \"0.01 s/m\""));
            }
            DynamicLaw::Linear { a, b }
        }
        (None, Some(c), None) => DynamicLaw::Constant(ctx.num(c, 0.0, 100.0, false, &at("dynamic.constant"), "a constant dynamic multiplier z")?),
        (None, None, Some(t)) => {
            let mut vs = Vec::new();
            let mut zs = Vec::new();
            for (i, row) in t.iter().enumerate() {
                let (v, z) = row.get_ref();
                let vv = ctx.q(v, Quantity::Velocity, &at(&format!("dynamic.table[{i}][0]")))?;
                let zz = ctx.num(z, 0.0, 100.0, false, &at(&format!("dynamic.table[{i}][1]")), "a dynamic multiplier z")?;
                if vs.last().is_some_and(|&p: &f64| vv <= p) || (i == 0 && vv < 0.0) {
                    return Err(ctx.err(row.span().start, &at("dynamic.table"), Some(format!("\"{}\"", v.get_ref())), "velocities must start at >= 0 and increase strictly"));
                }
                vs.push(vv);
                zs.push(zz);
            }
            if vs.is_empty() {
                return Err(ctx.err(r.dynamic.span().start, &at("dynamic.table"), None, "the table is empty"));
            }
            DynamicLaw::Table(vs.into_iter().zip(zs).collect())
        }
        _ => {
            return Err(ctx.err(
                r.dynamic.span().start,
                &at("dynamic"),
                None,
                "give exactly one of: { a = 1.0, b = \"0.01 s/m\" } (z = a + b v), { constant = 1.1 }, or { table = [[\"0 m/s\", 1.0], [\"15 m/s\", 1.2]] }",
            ))
        }
    };
    let mut temperature_factor = Vec::new();
    for (i, row) in r.temperature.iter().enumerate() {
        let (t, f) = row.get_ref();
        let tk = ctx.q(
            t,
            Quantity::Temperature,
            &at(&format!("temperature[{i}][0]")),
        )?;
        let ff = ctx.num(
            f,
            0.0,
            100.0,
            false,
            &at(&format!("temperature[{i}][1]")),
            "a crush-strength factor (1 = unchanged)",
        )?;
        if temperature_factor
            .last()
            .is_some_and(|&(p, _): &(f64, f64)| tk <= p)
        {
            return Err(ctx.err(
                row.span().start,
                &at("temperature"),
                Some(format!("\"{}\"", t.get_ref())),
                "temperatures must increase strictly",
            ));
        }
        temperature_factor.push((tk, ff));
    }
    Ok(Material {
        name: name.to_string(),
        law,
        transverse_ratio,
        dynamic,
        temperature_factor,
    })
}

/// A coupon curve CSV: header `strain,pressure [unit]` (or `strain,ratio` for p/p_c), rows of
/// numbers; the plateau (median of the pressure between 10 % and 50 % strain) normalises it.
fn coupon(ctx: &Ctx, c: &S, field: &str) -> Result<PressureLaw, DeckError> {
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

#[allow(clippy::too_many_arguments)]
fn limiter(
    ctx: &Ctx,
    r: &RawLimiter,
    at_offset: usize,
    end: End,
    names: &[String],
    materials: &mut Vec<Material>,
    overpack: &SolidOfRevolution,
    overpack_at: usize,
    at: &str,
) -> Result<Limiter, DeckError> {
    let f = |n: &str| format!("{at}.{n}");
    let need = |o: Option<&S>, n: &str, eg: &str| -> Result<S, DeckError> {
        o.cloned().ok_or_else(|| {
            ctx.err(
                at_offset,
                &f(n),
                None,
                if end == End::Bottom && r.same_as.is_none() {
                    format!("missing; expected e.g. {n} = {eg}, or same_as = \"top\" to copy the top limiter")
                } else {
                    format!("missing; expected e.g. {n} = {eg}")
                },
            )
        })
    };
    let mass = ctx.pos(
        &need(r.mass.as_ref(), "mass", "\"15000 lb\"")?,
        Quantity::Mass,
        &f("mass"),
    )?;
    let k_u = ctx.pos(
        &need(
            r.unloading_stiffness.as_ref(),
            "unloading_stiffness",
            "\"1.5e7 lbf/in\"",
        )?,
        Quantity::Stiffness,
        &f("unloading_stiffness"),
    )?;
    let env_raw = r.envelope.as_ref().ok_or_else(|| ctx.err(at_offset, &f("envelope"), None, "missing; expected the envelope profile, e.g. envelope = [[\"81.5 in\", \"64 in\"], [\"134.7 in\", \"64 in\"]]"))?;
    let envelope = solid(ctx, env_raw, &f("envelope"), 1.0)?;
    let (s0, s1) = envelope.s_range();
    let centroid_s = match &r.centroid {
        Some(c) => {
            let v = ctx.q(c, Quantity::Length, &f("centroid"))?;
            if v < s0 || v > s1 {
                return Err(ctx.err(
                    c.span().start,
                    &f("centroid"),
                    Some(format!("\"{}\"", c.get_ref())),
                    format!("the limiter's centre of mass must lie within its envelope, s from {s0:.4} m to {s1:.4} m (this limiter's frame); expected a length"),
                ));
            }
            v
        }
        None => 0.5 * (s0 + s1),
    };
    // the overpack in this limiter's frame (s = sign x), cut to the envelope's range
    let op_local = SolidOfRevolution {
        profile: {
            let mut v: Vec<(f64, f64)> = overpack
                .profile
                .iter()
                .map(|&(x, rr)| (end.sign() * x, rr))
                .collect();
            if end == End::Bottom {
                v.reverse();
            }
            v
        },
    };
    // each rigid part with the deck field and offset that describe it
    let mut parts = Vec::new();
    let mut sources: Vec<(String, usize)> = Vec::new();
    if let Some(p) = rigid_within(&op_local, s0) {
        parts.push(p);
        sources.push(("overpack.profile".to_string(), overpack_at));
    }
    let backbone = r.backbone.clone().unwrap_or_default();
    for (i, b) in backbone.iter().enumerate() {
        let name = f(&format!("backbone[{i}]"));
        let sb = solid(ctx, b, &name, 1.0)?;
        if let Some(p) = rigid_within(&sb, s0) {
            parts.push(p);
            sources.push((name, b.span().start));
        }
    }
    if parts.is_empty() {
        let op_end = op_local.s_range().1;
        return Err(ctx.err(
            env_raw.span().start,
            &f("envelope"),
            None,
            format!(
                "nothing rigid behind the honeycomb: the envelope starts at s = {s0:.4} m, beyond the overpack's end at s = {op_end:.4} m (this limiter's frame), and no backbone part lies within it; expected an envelope that starts at or before the overpack's end (an end pad starts exactly there) or a backbone part inside it"
            ),
        ));
    }
    let core = RigidCore { parts };
    // the backbone and overpack must stay inside the envelope: R_part(s) <= R_env(s). Both are
    // piecewise linear, so checking at every vertex of both (and just inside each vertex, for
    // flat faces) and on a fine grid is enough.
    for (p, (name, offset)) in core.parts.iter().zip(&sources) {
        let (a, b) = p.s_range();
        let n = 200;
        let mut samples: Vec<f64> = (0..=n).map(|k| a + (b - a) * k as f64 / n as f64).collect();
        let tiny = 1e-9 * (b - a).max(1e-9);
        for &(sv, _) in p.profile.iter().chain(&envelope.profile) {
            samples.extend([sv, sv - tiny, sv + tiny]);
        }
        for s in samples.into_iter().filter(|&s| s >= a && s <= b) {
            let rc = p.radius_at(s).unwrap_or(0.0);
            let re = envelope.radius_at(s);
            if re.is_none_or(|re| rc > re + 1e-9) {
                let what = if name.starts_with("overpack") {
                    "the overpack"
                } else {
                    "the backbone part"
                };
                return Err(ctx.err(
                    *offset,
                    name,
                    None,
                    format!(
                        "{what} pokes through the envelope of {at} at s = {:.4} m (its radius {:.4} m, envelope radius {}); the envelope ({}) must enclose the backbone and the overpack end over its length",
                        s,
                        rc,
                        re.map_or("none: beyond the envelope's end".to_string(), |v| format!("{v:.4} m")),
                        f("envelope"),
                    ),
                ));
            }
        }
    }
    let attachment = match &r.attachment {
        Some(a) => Some(Attachment {
            axial: ctx.pos(&a.get_ref().axial, Quantity::Force, &f("attachment.axial"))?,
            transverse: ctx.pos(
                &a.get_ref().transverse,
                Quantity::Force,
                &f("attachment.transverse"),
            )?,
        }),
        None => None,
    };
    let tabulated = match &r.fd_curve {
        Some(c) => Some(fd_curve(
            ctx,
            c,
            r.fd_material.as_ref(),
            names,
            materials,
            &f("fd_curve"),
        )?),
        None => None,
    };
    let zones = if tabulated.is_some() && r.zones.is_none() {
        ZoneMap { zones: Vec::new() }
    } else {
        zones(ctx, r, at_offset, names, materials, &envelope, &core, at)?
    };
    Ok(Limiter {
        end,
        mass,
        centroid_s,
        unloading_stiffness: k_u,
        geometry: LimiterGeometry {
            envelope,
            core,
            zones,
        },
        attachment,
        tabulated,
    })
}

/// The material of a zone that overrides its material's lock-up strain (`lockup_strain` in a
/// `[[limiters.*.zones]]` table): a private copy of material `mi` named `MATERIAL@ZONE`, equal
/// to it except eps_L (so the zone follows p = p_c [1 + k ((eps - eps_L,zone) / (1 - eps_L,zone))^2]
/// past its own lock-up). The copy is shared by the zones of that name in both limiters when they
/// give the same value; a different value gets its own copy (`MATERIAL@ZONE#2`, ...). Errors: a
/// material with a coupon table (no analytic eps_L), a value outside (eps_e, 1).
fn zone_material(
    ctx: &Ctx,
    materials: &mut Vec<Material>,
    mi: usize,
    zone: &str,
    l: &F,
    field: &str,
) -> Result<usize, DeckError> {
    let base = materials[mi].clone();
    let PressureLaw::Analytic { elastic_strain, .. } = base.law else {
        return Err(ctx.err(
            l.span().start,
            field,
            Some(format!("{}", l.get_ref())),
            format!(
                "material {} has a coupon table; a zone's lockup_strain overrides the analytic law's eps_L only",
                base.name
            ),
        ));
    };
    let v = ctx.num(
        l,
        elastic_strain,
        1.0,
        false,
        field,
        "the zone's lock-up strain, above its material's elastic_strain and below 1",
    )?;
    let mut law = base.law.clone();
    if let PressureLaw::Analytic { lockup_strain, .. } = &mut law {
        *lockup_strain = v;
    }
    let stem = format!("{}@{zone}", base.name);
    let mut k = 1;
    loop {
        let name = if k == 1 {
            stem.clone()
        } else {
            format!("{stem}#{k}")
        };
        match materials.iter().position(|m| m.name == name) {
            Some(j) if materials[j].law == law => return Ok(j),
            Some(_) => k += 1,
            None => {
                materials.push(Material { name, law, ..base });
                return Ok(materials.len() - 1);
            }
        }
    }
}

/// A user-supplied F-d curve: CSV with header `crush [unit],force [unit]` (e.g.
/// `crush [in],force [kip]`), rows of numbers, crush strictly increasing from 0, force >= 0.
fn fd_curve(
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

#[allow(clippy::too_many_arguments)]
fn zones(
    ctx: &Ctx,
    r: &RawLimiter,
    at_offset: usize,
    names: &[String],
    materials: &mut Vec<Material>,
    envelope: &SolidOfRevolution,
    core: &RigidCore,
    at: &str,
) -> Result<ZoneMap, DeckError> {
    let raw = r.zones.clone().unwrap_or_default();
    if raw.is_empty() {
        return Err(ctx.err(
            at_offset,
            &format!("{at}.zones"),
            None,
            "missing: a limiter needs at least one honeycomb zone ([[limiters.top.zones]])",
        ));
    }
    let mut out = Vec::new();
    for (i, zs) in raw.iter().enumerate() {
        let z = zs.get_ref();
        let f = |n: &str| format!("{at}.zones[{i}].{n}");
        let mi = names
            .iter()
            .position(|n| n == z.material.get_ref())
            .ok_or_else(|| {
                ctx.err(
                    z.material.span().start,
                    &f("material"),
                    Some(format!("\"{}\"", z.material.get_ref())),
                    format!("no such material; expected one of: {}", names.join(", ")),
                )
            })?;
        let cells = match z.cells.get_ref().as_str() {
            "axial" => CellDirection::Axial,
            "radial" => CellDirection::Radial,
            "cross-core" | "crosscore" | "cross_core" => CellDirection::CrossCore,
            other => {
                return Err(ctx.err(
                    z.cells.span().start,
                    &f("cells"),
                    Some(format!("\"{other}\"")),
                    "expected \"axial\", \"radial\" or \"cross-core\"",
                ))
            }
        };
        let strength = ctx.pos(&z.crush_strength, Quantity::Pressure, &f("crush_strength"))?;
        if out
            .iter()
            .any(|o: &HoneycombZone| &o.name == z.name.get_ref())
        {
            return Err(ctx.err(
                z.name.span().start,
                &f("name"),
                Some(format!("\"{}\"", z.name.get_ref())),
                "zone names must be unique within a limiter",
            ));
        }
        let mut regions = Vec::new();
        for (j, g) in z.regions.iter().enumerate() {
            let gr = g.get_ref();
            let b = |v: &Option<S>, n: &str, default: f64| -> Result<f64, DeckError> {
                match v {
                    Some(v) => ctx.q(v, Quantity::Length, &f(&format!("regions[{j}].{n}"))),
                    None => Ok(default),
                }
            };
            let region = Region {
                s_min: b(&gr.s_min, "s_min", f64::NEG_INFINITY)?,
                s_max: b(&gr.s_max, "s_max", f64::INFINITY)?,
                r_min: b(&gr.r_min, "r_min", 0.0)?,
                r_max: b(&gr.r_max, "r_max", f64::INFINITY)?,
            };
            if region.s_min >= region.s_max || region.r_min >= region.r_max || region.r_min < 0.0 {
                return Err(ctx.err(
                    g.span().start,
                    &f(&format!("regions[{j}]")),
                    None,
                    "an empty region: expected s_min < s_max and 0 <= r_min < r_max",
                ));
            }
            if !region_has_honeycomb(&region, envelope, core) {
                return Err(ctx.err(
                    g.span().start,
                    &f(&format!("regions[{j}]")),
                    None,
                    "the region holds no honeycomb: it lies outside the envelope or inside the backbone/overpack",
                ));
            }
            regions.push(region);
        }
        let mi = match &z.lockup_strain {
            None => mi,
            Some(l) => zone_material(ctx, materials, mi, z.name.get_ref(), l, &f("lockup_strain"))?,
        };
        let rest = z.rest.as_ref().is_some_and(|r| *r.get_ref());
        if !rest && regions.is_empty() {
            return Err(ctx.err(zs.span().start, &f("regions"), None, "a zone needs regions, or rest = true for the zone that fills the remaining honeycomb"));
        }
        if let (true, Some(g)) = (rest, z.regions.first()) {
            return Err(ctx.err(
                z.rest.as_ref().map_or(g.span().start, |r| r.span().start),
                &f("rest"),
                Some("true".into()),
                "the rest zone takes all the remaining honeycomb and ignores regions; remove its regions, or remove rest = true",
            ));
        }
        out.push(HoneycombZone {
            name: z.name.get_ref().clone(),
            material: mi,
            cells,
            transverse_ratio: materials[mi].transverse_ratio,
            crush_strength: strength,
            regions,
            rest,
        });
    }
    let rests: Vec<usize> = out
        .iter()
        .enumerate()
        .filter(|(_, z)| z.rest)
        .map(|(i, _)| i)
        .collect();
    if rests.len() > 1 {
        let rest_at = |i: usize| {
            raw[i]
                .get_ref()
                .rest
                .as_ref()
                .map_or(raw[i].span().start, |r| r.span().start)
        };
        let (first_line, _) = ctx.loc(rest_at(rests[0]));
        return Err(ctx.err(
            rest_at(rests[1]),
            &format!("{at}.zones[{}].rest", rests[1]),
            Some("true".into()),
            format!(
                "zone '{}' (line {first_line}) is already the rest zone; only one zone may be the rest zone",
                out[rests[0]].name
            ),
        ));
    }
    // overlaps between zones, within the envelope's bounding box
    let (s0, s1) = envelope.s_range();
    let bounds = Region {
        s_min: s0,
        s_max: s1,
        r_min: 0.0,
        r_max: envelope.max_radius(),
    };
    for i in 0..out.len() {
        for j in i + 1..out.len() {
            for (ai, a) in out[i].regions.iter().enumerate() {
                for (bi, b) in out[j].regions.iter().enumerate() {
                    if a.overlap(b, &bounds) > 1e-12 * (s1 - s0) * bounds.r_max {
                        let here = raw[j]
                            .get_ref()
                            .regions
                            .get(bi)
                            .map_or(raw[j].span().start, |g| g.span().start);
                        return Err(ctx.err(
                            here,
                            &format!("{at}.zones[{j}].regions[{bi}]"),
                            None,
                            format!(
                                "zone '{}' overlaps zone '{}' ({at}.zones[{i}].regions[{ai}]) inside the envelope; zones must not overlap (regions are half-open: s_min <= s < s_max, r_min <= r < r_max, so a shared edge is not an overlap)",
                                out[j].name, out[i].name
                            ),
                        ));
                    }
                }
            }
        }
    }
    let map = ZoneMap { zones: out };
    // every honeycomb point must belong to a zone
    if rests.is_empty() {
        let n = 120;
        for a in 0..n {
            for b in 0..n {
                let s = s0 + (s1 - s0) * (a as f64 + 0.5) / n as f64;
                let rr = bounds.r_max * (b as f64 + 0.5) / n as f64;
                if envelope.contains(s, rr) && !core.contains(s, rr) && map.zone_at(s, rr).is_none()
                {
                    return Err(ctx.err(
                        raw[0].span().start,
                        &format!("{at}.zones"),
                        None,
                        format!("the honeycomb at s = {s:.4} m, r = {rr:.4} m belongs to no zone; add a region or mark one zone rest = true"),
                    ));
                }
            }
        }
    }
    Ok(map)
}

/// Whether a region contains honeycomb (a point inside the envelope and outside the core), by
/// sampling it on a grid clipped to the envelope's bounding box.
fn region_has_honeycomb(g: &Region, envelope: &SolidOfRevolution, core: &RigidCore) -> bool {
    let (s0, s1) = envelope.s_range();
    let (a, b) = (g.s_min.max(s0), g.s_max.min(s1));
    let (c, d) = (g.r_min.max(0.0), g.r_max.min(envelope.max_radius()));
    if a >= b || c >= d {
        return false;
    }
    let n = 40;
    (0..n).any(|i| {
        (0..n).any(|j| {
            let s = a + (b - a) * (i as f64 + 0.5) / n as f64;
            let r = c + (d - c) * (j as f64 + 0.5) / n as f64;
            envelope.contains(s, r) && !core.contains(s, r)
        })
    })
}

// ---------------------------------------------------------------- the optional [design] table

/// The `[design]` table alone (the rest of the deck is read by [`parse_deck`]).
#[derive(Debug, Deserialize)]
struct RawDesignDeck {
    design: Option<Spanned<RawDesign>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDesign {
    crush_factors: Option<Spanned<Vec<F>>>,
    weight_factors: Option<Spanned<Vec<F>>>,
    temperatures: Option<Vec<S>>,
    ambient: Option<S>,
    zones: Option<S>,
    #[serde(default)]
    zone_factors: BTreeMap<String, Spanned<Vec<F>>>,
    monte_carlo: Option<Spanned<RawMonteCarlo>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMonteCarlo {
    crush: Option<Spanned<RawDist>>,
    weight: Option<Spanned<RawDist>>,
    theta: Option<Spanned<RawDist>>,
}

/// A distribution as written: plain numbers for factors, strings with units for angles.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDist {
    dist: S,
    value: Option<toml::Value>,
    mean: Option<toml::Value>,
    sd: Option<toml::Value>,
    min: Option<toml::Value>,
    max: Option<toml::Value>,
}

/// The design study declared in a deck's optional `[design]` table (defaults where absent, see
/// [`crate::design::DesignSpec`]). Errors name the line and column like [`parse_deck`]'s.
pub fn parse_design(src: &str, file: &str) -> Result<crate::design::DesignSpec, DeckError> {
    use crate::design::{DesignSpec, ZoneCoupling, ZoneFactors};
    let ctx = Ctx {
        file: file.to_string(),
        src,
        dir: None,
    };
    let raw: RawDesignDeck = toml::from_str(src).map_err(|e| {
        let off = e.span().map_or(0, |s| s.start);
        ctx.err(off, "design", None, e.message().to_string())
    })?;
    let mut spec = DesignSpec::default();
    let Some(d) = raw.design else {
        return Ok(spec);
    };
    let table_at = d.span().start;
    let d = d.into_inner();
    let factors = |v: &Spanned<Vec<F>>, field: &str| -> Result<Vec<f64>, DeckError> {
        if v.get_ref().is_empty() {
            return Err(ctx.err(
                v.span().start,
                field,
                None,
                "the list is empty; expected factors such as [0.9, 1.0, 1.1]",
            ));
        }
        v.get_ref()
            .iter()
            .map(|x| {
                ctx.num(
                    x,
                    0.0,
                    100.0,
                    false,
                    field,
                    "a positive factor on the nominal value (1 = nominal)",
                )
            })
            .collect()
    };
    if let Some(v) = &d.crush_factors {
        spec.crush_factors = factors(v, "design.crush_factors")?;
    }
    if let Some(v) = &d.weight_factors {
        spec.weight_factors = factors(v, "design.weight_factors")?;
    }
    if let Some(ts) = &d.temperatures {
        spec.temperatures = ts
            .iter()
            .enumerate()
            .map(|(i, t)| {
                ctx.q(
                    t,
                    Quantity::Temperature,
                    &format!("design.temperatures[{i}]"),
                )
            })
            .collect::<Result<_, _>>()?;
    }
    if let Some(a) = &d.ambient {
        spec.ambient = ctx.q(a, Quantity::Temperature, "design.ambient")?;
    }
    if let Some(z) = &d.zones {
        spec.coupling = match z.get_ref().as_str() {
            "together" => ZoneCoupling::Together,
            "independent" => ZoneCoupling::Independent,
            other => {
                return Err(ctx.err(z.span().start, "design.zones", Some(format!("\"{other}\"")), "expected \"together\" (zones soft or stiff together) or \"independent\" (every combination)"))
            }
        };
    }
    for (name, v) in &d.zone_factors {
        spec.zone_factors.push(ZoneFactors {
            zone: name.clone(),
            factors: factors(v, &format!("design.zone_factors.{name}"))?,
        });
    }
    if let Some(mc) = &d.monte_carlo {
        let m = mc.get_ref();
        if let Some(x) = &m.crush {
            spec.monte_carlo.crush = dist(&ctx, x, "design.monte_carlo.crush", None)?;
        }
        if let Some(x) = &m.weight {
            spec.monte_carlo.weight = dist(&ctx, x, "design.monte_carlo.weight", None)?;
        }
        if let Some(x) = &m.theta {
            spec.monte_carlo.theta_deg =
                dist(&ctx, x, "design.monte_carlo.theta", Some(Quantity::Angle))?;
        }
    }
    spec.validate()
        .map_err(|e| ctx.err(table_at, "design", None, e.to_string()))?;
    Ok(spec)
}

/// A distribution: { dist = "normal", mean, sd, min, max }, { dist = "uniform", min, max } or
/// { dist = "fixed", value }; numbers, or for `q` quantities with units (angles in deg).
fn dist(
    ctx: &Ctx,
    x: &Spanned<RawDist>,
    field: &str,
    q: Option<Quantity>,
) -> Result<crate::design::Distribution, DeckError> {
    use crate::design::Distribution;
    let r = x.get_ref();
    let at = x.span().start;
    let val = |v: &Option<toml::Value>, n: &str| -> Result<Option<f64>, DeckError> {
        let f = format!("{field}.{n}");
        match (v, q) {
            (None, _) => Ok(None),
            (Some(toml::Value::Float(a)), None) => Ok(Some(*a)),
            (Some(toml::Value::Integer(a)), None) => Ok(Some(*a as f64)),
            (Some(toml::Value::String(s)), Some(q)) => {
                let si = parse_quantity(s, q)
                    .map_err(|e| ctx.err(at, &f, Some(format!("\"{s}\"")), e.to_string()))?;
                Ok(Some(if q == Quantity::Angle {
                    si.to_degrees()
                } else {
                    si
                }))
            }
            (Some(other), _) => Err(ctx.err(
                at,
                &f,
                Some(other.to_string()),
                match q {
                    Some(q) => format!("expected {}", q.expected()),
                    None => "expected a plain number (a factor, 1 = nominal)".to_string(),
                },
            )),
        }
    };
    let need = |v: Option<f64>, n: &str| {
        v.ok_or_else(|| {
            ctx.err(
                at,
                &format!("{field}.{n}"),
                None,
                format!("missing; the {} distribution needs {n}", r.dist.get_ref()),
            )
        })
    };
    let d = match r.dist.get_ref().as_str() {
        "fixed" => Distribution::Fixed {
            value: need(val(&r.value, "value")?, "value")?,
        },
        "normal" => {
            let mean = need(val(&r.mean, "mean")?, "mean")?;
            let sd = need(val(&r.sd, "sd")?, "sd")?;
            Distribution::Normal {
                mean,
                sd,
                min: val(&r.min, "min")?.unwrap_or(mean - 4.0 * sd),
                max: val(&r.max, "max")?.unwrap_or(mean + 4.0 * sd),
            }
        }
        "uniform" => Distribution::Uniform {
            min: need(val(&r.min, "min")?, "min")?,
            max: need(val(&r.max, "max")?, "max")?,
        },
        other => {
            return Err(ctx.err(
                r.dist.span().start,
                &format!("{field}.dist"),
                Some(format!("\"{other}\"")),
                "expected \"normal\", \"uniform\" or \"fixed\"",
            ))
        }
    };
    d.validate(field)
        .map_err(|e| ctx.err(at, field, None, e.to_string()))?;
    Ok(d)
}

/// Read a deck file's `[design]` table.
pub fn load_design(path: &Path) -> Result<crate::design::DesignSpec, DeckError> {
    let src = read_deck_file(path)?;
    parse_design(&src, &path.display().to_string())
}

/// The built-in example's `[design]` table.
pub fn builtin_design() -> Result<crate::design::DesignSpec, DeckError> {
    parse_design(HISTAR100_TOML, HISTAR100_NAME)
}
