//! Input deck (TOML): parse, convert every dimensioned value to SI, and check the package.
//!
//! Every error names the file, the line and column, the field, the value and what was expected
//! (with a unit). See `docs/deck.md` and `examples/histar100.toml` for the format.

use crate::crush::LimiterGeometry;
use crate::geometry::{HoneycombZone, Region, RigidCore, SolidOfRevolution, ZoneMap};
use crate::material::{CellDirection, DynamicLaw, Material, PressureLaw};
use crate::package::{Acceptance, Attachment, End, Limiter, Package};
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
#[error("{file}:{line}:{column}: {field}{value_part}: {message}", value_part = value.as_ref().map(|v| format!(" = {v}")).unwrap_or_default())]
pub struct DeckError {
    /// the deck file (or the built-in example's name)
    pub file: String,
    /// 1-based line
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
    #[serde(default)]
    rest: bool,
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
        let upto = &self.src[..offset.min(self.src.len())];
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
    let raw: RawDeck = toml::from_str(src).map_err(|e| {
        let off = e.span().map_or(0, |s| s.start);
        ctx.err(off, "deck", None, e.message().to_string())
    })?;
    build(&ctx, raw)
}

/// Read and parse a deck file.
pub fn load_deck(path: &Path) -> Result<Package, DeckError> {
    let src = std::fs::read_to_string(path).map_err(|e| DeckError {
        file: path.display().to_string(),
        line: 0,
        column: 0,
        field: "deck".into(),
        value: None,
        message: format!("cannot read the file: {e}"),
    })?;
    parse_deck(&src, &path.display().to_string(), path.parent())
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
        &materials,
        &overpack,
        "limiters.top",
    )?;
    let bottom_raw = lims.bottom.get_ref();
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
                &materials,
                &overpack,
                "limiters.bottom (same as top)",
            )?
        }
        None => limiter(
            ctx,
            bottom_raw,
            lims.bottom.span().start,
            End::Bottom,
            &names,
            &materials,
            &overpack,
            "limiters.bottom",
        )?,
    };
    let limiter_mass = top.mass + bottom.mass;
    if limiter_mass >= mass {
        return Err(ctx.err(
            lims.top.span().start,
            "limiters.*.mass",
            Some(format!("{limiter_mass} kg")),
            format!("the two limiters' masses add up to more than the package mass ({mass} kg)"),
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
    }
    Ok(total)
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
        ctx.err(
            pts.span().start,
            field,
            None,
            format!("{e}. A profile is a list of [s, r] points with s not decreasing, e.g. [[\"81.5 in\", \"64 in\"], [\"134.7 in\", \"64 in\"]]"),
        )
    })
}

fn material(ctx: &Ctx, name: &str, m: &Spanned<RawMaterial>) -> Result<Material, DeckError> {
    let at = |n: &str| format!("materials.{name}.{n}");
    let r = m.get_ref();
    let law = match (&r.coupon, &r.lockup_strain) {
        (Some(c), None) => coupon(ctx, c, &at("coupon"))?,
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
            DynamicLaw::Table { v: vs, z: zs }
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
    let mut lines = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let header = lines
        .next()
        .ok_or_else(|| bad(format!("{} is empty", path.display())))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    if cols.len() != 2 || !cols[0].starts_with("strain") {
        return Err(bad(format!(
            "{}: header must be `strain,pressure [psi]` or `strain,ratio`, found `{header}`",
            path.display()
        )));
    }
    let unit = cols[1]
        .split_once('[')
        .and_then(|(_, u)| u.strip_suffix(']'))
        .map(str::trim);
    let mut strain = Vec::new();
    let mut p = Vec::new();
    for (i, line) in lines.enumerate() {
        let row: Vec<&str> = line.split(',').map(str::trim).collect();
        let lineno = i + 2;
        let parse = |s: &str| s.parse::<f64>().ok().filter(|x| x.is_finite());
        let (Some(e), Some(v)) = (
            row.first().and_then(|s| parse(s)),
            row.get(1).and_then(|s| parse(s)),
        ) else {
            return Err(bad(format!(
                "{} line {lineno}: expected two finite numbers, found `{line}`",
                path.display()
            )));
        };
        let v = match unit {
            Some(u) => parse_quantity(&format!("{v} {u}"), Quantity::Pressure)
                .map_err(|e| bad(format!("{} header: {e}", path.display())))?,
            None => v,
        };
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
    materials: &[Material],
    overpack: &SolidOfRevolution,
    at: &str,
) -> Result<Limiter, DeckError> {
    let f = |n: &str| format!("{at}.{n}");
    let need = |o: Option<&S>, n: &str, eg: &str| -> Result<S, DeckError> {
        o.cloned().ok_or_else(|| {
            ctx.err(
                at_offset,
                &f(n),
                None,
                format!("missing; expected e.g. {n} = {eg}"),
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
        Some(c) => ctx.q(c, Quantity::Length, &f("centroid"))?,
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
    let mut parts = Vec::new();
    if let Some(p) = op_local.clipped_below(s0) {
        parts.push(p);
    }
    let backbone = r.backbone.clone().unwrap_or_default();
    for (i, b) in backbone.iter().enumerate() {
        let sb = solid(ctx, b, &f(&format!("backbone[{i}]")), 1.0)?;
        if let Some(p) = sb.clipped_below(s0) {
            parts.push(p);
        }
    }
    let core = RigidCore { parts };
    // the backbone and overpack must stay inside the envelope
    for (pi, p) in core.parts.iter().enumerate() {
        let (a, b) = p.s_range();
        let n = 200;
        for k in 0..=n {
            let s = a + (b - a) * k as f64 / n as f64;
            let rc = p.radius_at(s).unwrap_or(0.0);
            let re = envelope.radius_at(s);
            if re.is_none_or(|re| rc > re + 1e-9) {
                let what = if pi == 0 && op_local.clipped_below(s0).is_some() {
                    "the overpack"
                } else {
                    "a backbone part"
                };
                return Err(ctx.err(
                    env_raw.span().start,
                    &f("envelope"),
                    None,
                    format!(
                        "{what} pokes through the envelope at s = {:.4} m (radius {:.4} m, envelope radius {}); the envelope must enclose the backbone and the overpack end over its length",
                        s,
                        rc,
                        re.map_or("none (beyond its end)".to_string(), |v| format!("{v:.4} m"))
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
    let zones = zones(ctx, r, at_offset, names, materials, &envelope, &core, at)?;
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
    })
}

#[allow(clippy::too_many_arguments)]
fn zones(
    ctx: &Ctx,
    r: &RawLimiter,
    at_offset: usize,
    names: &[String],
    materials: &[Material],
    envelope: &SolidOfRevolution,
    core: &RigidCore,
    at: &str,
) -> Result<ZoneMap, DeckError> {
    let raw = r.zones.clone().unwrap_or_default();
    if raw.is_empty() {
        return Err(ctx.err(
            0,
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
        if !z.rest && regions.is_empty() {
            return Err(ctx.err(zs.span().start, &f("regions"), None, "a zone needs regions, or rest = true for the zone that fills the remaining honeycomb"));
        }
        out.push(HoneycombZone {
            name: z.name.get_ref().clone(),
            material: mi,
            cells,
            transverse_ratio: materials[mi].transverse_ratio,
            crush_strength: strength,
            regions,
            rest: z.rest,
        });
    }
    let rests: Vec<usize> = out
        .iter()
        .enumerate()
        .filter(|(_, z)| z.rest)
        .map(|(i, _)| i)
        .collect();
    if rests.len() > 1 {
        return Err(ctx.err(
            raw[rests[1]].span().start,
            &format!("{at}.zones[{}].rest", rests[1]),
            None,
            "only one zone may be the rest zone",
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
            for a in &out[i].regions {
                for b in &out[j].regions {
                    if a.overlap(b, &bounds) > 1e-12 * (s1 - s0) * bounds.r_max {
                        return Err(ctx.err(
                            raw[j].span().start,
                            &format!("{at}.zones[{j}].regions"),
                            None,
                            format!(
                                "zone '{}' overlaps zone '{}'; zones must not overlap",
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
                        at_offset,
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
    let src = std::fs::read_to_string(path).map_err(|e| DeckError {
        file: path.display().to_string(),
        line: 0,
        column: 0,
        field: "deck".into(),
        value: None,
        message: format!("cannot read the file: {e}"),
    })?;
    parse_design(&src, &path.display().to_string())
}

/// The built-in example's `[design]` table.
pub fn builtin_design() -> Result<crate::design::DesignSpec, DeckError> {
    parse_design(HISTAR100_TOML, HISTAR100_NAME)
}
