//! Input deck (TOML): parse, convert every dimensioned value to SI, and check the package.
//!
//! Every error names the file, the line and column, the field, the value and what was expected
//! (with a unit). See `docs/deck.md` and `examples/histar100.toml` for the format.

use crate::crush::{LimiterGeometry, StrainMeasure};
use crate::geometry::ProfileError;
use crate::geometry::{HoneycombZone, Region, RigidCore, SolidOfRevolution, ZoneMap};
use crate::material::{CellDirection, DynamicLaw, Material, PressureLaw};
use crate::package::{Acceptance, Attachment, End, Limiter, Package, TabulatedCurve};
use crate::units::{parse_quantity, Quantity, G0};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// The built-in example: the HI-STAR 100-like benchmark package (geometry inferred), with the
/// zone crush strengths, dynamic multiplier and lock-up strains calibrated to the paper's Table 1
/// drop tests (its header says by which `caskdrop calibrate` runs): the package as tested.
pub const HISTAR100_TOML: &str = include_str!("../../../examples/histar100-calibrated.toml");

/// Name under which the built-in example is reported.
pub const HISTAR100_NAME: &str = "built-in example examples/histar100-calibrated.toml";

/// The benchmark's uncalibrated starting deck (the calibration's starting values: the paper
/// publishes no crush strengths), the input of the validation workflow (`caskdrop calibrate
/// examples/histar100.toml ...`).
pub const HISTAR100_START_TOML: &str = include_str!("../../../examples/histar100.toml");

/// Name under which the starting deck is reported.
pub const HISTAR100_START_NAME: &str = "examples/histar100.toml";

/// "a string", "an integer", ...: the type of a TOML value, with its article.
fn a_type(v: &toml::Value) -> String {
    let t = v.type_str();
    let article = if t.starts_with(['a', 'i']) { "an" } else { "a" };
    format!("{article} {t}")
}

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
/// A list written in the deck, each element as written (checked for its count and types by the
/// reader, so that a point or a row with a third element is an error, not silently cut short).
type Row = Spanned<Vec<Spanned<toml::Value>>>;
/// A profile: a list of `[s, r]` points.
type Profile = Spanned<Vec<Row>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDeck {
    package: Spanned<RawPackage>,
    acceptance: Spanned<RawAcceptance>,
    overpack: Spanned<RawSolid>,
    materials: BTreeMap<String, Spanned<RawMaterial>>,
    limiters: RawLimiters,
    #[serde(default)]
    crush: Option<Spanned<RawCrush>>,
    /// read by [`design_spec`] (after the rest, so that its errors come in file order)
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

/// `[crush]`: options of the static crush model.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCrush {
    strain: Option<S>,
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
    profile: Profile,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    preset: Option<S>,
    elastic_strain: Option<F>,
    lockup_strain: Option<F>,
    lockup_stiffness: Option<F>,
    coupon: Option<S>,
    transverse_ratio: F,
    dynamic: Spanned<RawDynamic>,
    #[serde(default)]
    temperature: Vec<Row>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDynamic {
    a: Option<F>,
    b: Option<S>,
    constant: Option<F>,
    table: Option<Spanned<Vec<Row>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimiters {
    // optional here so that a missing one is reported as `limiters.bottom` (the TOML reader
    // would locate it in the sibling table and name it `limiters.top.bottom`)
    top: Option<Spanned<RawLimiter>>,
    bottom: Option<Spanned<RawLimiter>>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct RawLimiter {
    same_as: Option<S>,
    mass: Option<S>,
    centroid: Option<S>,
    unloading_stiffness: Option<S>,
    envelope: Option<Profile>,
    backbone: Option<Vec<Profile>>,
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
    regions: Option<Spanned<Vec<Spanned<RawRegion>>>>,
}

impl RawZone {
    /// The regions as written (none when the key is absent).
    fn regions(&self) -> &[Spanned<RawRegion>] {
        self.regions.as_ref().map_or(&[], |r| r.get_ref())
    }
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct RawRegion {
    s_min: Option<S>,
    s_max: Option<S>,
    r_min: Option<S>,
    r_max: Option<S>,
}

// ---------------------------------------------------------------- physically sensible ranges

/// A range (SI) that a deck value must lie in, beyond its sign: values outside it are typing
/// errors (a unit or an exponent gone wrong) or make derived quantities overflow. Each is stated
/// and justified in docs/deck.md, "Ranges".
struct Range {
    /// lower bound (SI)
    lo: f64,
    /// whether the lower bound itself is allowed
    lo_closed: bool,
    /// upper bound (SI), included
    hi: f64,
    /// the range as shown, e.g. "from 0.1 kg to 2000 t"
    text: &'static str,
    /// why
    why: &'static str,
}

/// The package mass M.
const PACKAGE_MASS: Range = Range {
    lo: 0.1,
    lo_closed: true,
    hi: 2.0e6,
    text: "from 0.1 kg to 2000 t",
    why: "a package, or a scale model of one, weighs more than 0.1 kg; the heaviest packages shipped, whole reactor pressure vessels, weigh about 1000 t",
};
/// The mass of one of `package.inertia_parts`.
const PART_MASS: Range = Range {
    lo: 0.0,
    lo_closed: false,
    hi: 2.0e6,
    text: "above 0 and at most 2000 t",
    why: "a part is not heavier than the heaviest package",
};
/// A position along the axis or a radius.
const COORDINATE: Range = Range {
    lo: -100.0,
    lo_closed: true,
    hi: 100.0,
    text: "within 100 m of the datum, or of the axis",
    why: "no transport package comes near 100 m: the largest are some 15 m long and 6 m across",
};
/// The smallest length and largest radius of a profile.
const MIN_SIZE: f64 = 1e-3;
/// The drop height h.
const DROP_HEIGHT: Range = Range {
    lo: 1e-3,
    lo_closed: true,
    hi: 1000.0,
    text: "from 1 mm to 1 km",
    why: "the regulatory drops are 0.3 m to 9 m, 10 CFR 71.71 and 71.73; 1 km gives 140 m/s, above any impact test",
};
/// The acceptance limit on the peak deceleration.
const PEAK_G: Range = Range {
    lo: G0,
    lo_closed: false,
    hi: 1e4 * G0,
    text: "above 1 g and at most 10000 g",
    why: "a limit at or below 1 g can never be met, as the target alone holds the package up with 1 g; limits are some 50 g to a few hundred g",
};
/// A zone's crush strength p_c.
const CRUSH_STRENGTH: Range = Range {
    lo: 1e3,
    lo_closed: true,
    hi: 1e9,
    text: "from 1 kPa to 1 GPa",
    why: "from below the softest crushable foams, some 10 kPa, to far above the strongest crush materials, dense honeycomb and wood at tens of MPa",
};
/// An attachment capacity or a force of a user F-d curve.
const FORCE: Range = Range {
    lo: 0.0,
    lo_closed: true,
    hi: 1e12,
    text: "at most 1e12 N = 2.2e8 kip",
    why: "the force that stops 2000 t at 50000 g",
};
/// A temperature (K).
const TEMPERATURE: Range = Range {
    lo: 0.0,
    lo_closed: false,
    hi: 2000.0,
    text: "above absolute zero, 0 K = -273.15 C, and at most 2000 K",
    why: "no limiter material is solid above 2000 K: steel melts near 1800 K",
};
/// A crush velocity of a dynamic multiplier table.
const VELOCITY: Range = Range {
    lo: 0.0,
    lo_closed: true,
    hi: 1000.0,
    text: "from 0 to 1000 m/s",
    why: "far above any impact speed: a 1 km drop gives 140 m/s",
};
/// The largest dynamic multiplier z; also the bound on z = a + b v at the impact speed.
const Z_MAX: f64 = 100.0;

/// `x` with 5 significant digits: plain between 0.001 and 1e6, else with an exponent.
fn short(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) || !x.is_finite() {
        return format!("{x:.4e}");
    }
    let digits = (4 - x.abs().log10().floor() as i64).max(0) as usize;
    let t = format!("{x:.digits$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

impl Range {
    fn contains(&self, x: f64) -> bool {
        x.is_finite() && (x > self.lo || (self.lo_closed && x == self.lo)) && x <= self.hi
    }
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
    /// The source text of `span` on one line, for the `= VALUE` part of an error.
    fn text(&self, span: std::ops::Range<usize>) -> Option<String> {
        self.src
            .get(span)
            .map(|t| t.split_whitespace().collect::<Vec<_>>().join(" "))
            .filter(|t| !t.is_empty())
    }
    /// The two elements of a row or point that must have exactly two; `shape` says what it holds.
    fn two<'r>(
        &self,
        row: &'r Row,
        field: &str,
        shape: &str,
    ) -> Result<(&'r Spanned<toml::Value>, &'r Spanned<toml::Value>), DeckError> {
        match row.get_ref().as_slice() {
            [a, b] => Ok((a, b)),
            els => Err(self.err(
                row.span().start,
                field,
                self.text(row.span()),
                format!("expected {shape}: exactly 2 elements, found {}", els.len()),
            )),
        }
    }
    /// An element that must be a string holding a quantity `q` with its unit.
    fn string(&self, v: &Spanned<toml::Value>, q: Quantity, field: &str) -> Result<S, DeckError> {
        match v.get_ref() {
            toml::Value::String(t) => Ok(Spanned::new(v.span(), t.clone())),
            other => Err(self.err(
                v.span().start,
                field,
                self.text(v.span()),
                format!(
                    "expected a string with its unit, {}; found {} (a dimensioned value is a string with its unit, e.g. \"9 m\")",
                    q.expected(),
                    a_type(other)
                ),
            )),
        }
    }
    /// An element that must be a plain number (float or integer).
    fn number(&self, v: &Spanned<toml::Value>, field: &str, what: &str) -> Result<F, DeckError> {
        match v.get_ref() {
            toml::Value::Float(x) => Ok(Spanned::new(v.span(), *x)),
            toml::Value::Integer(i) => Ok(Spanned::new(v.span(), *i as f64)),
            other => Err(self.err(
                v.span().start,
                field,
                self.text(v.span()),
                format!(
                    "expected {what}, a plain number without quotes or unit, e.g. 1.0; found {}",
                    a_type(other)
                ),
            )),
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
    /// `x`, the SI value of `v` (quantity `q`), when it lies in `range`.
    fn within(
        &self,
        v: &S,
        x: f64,
        q: Quantity,
        range: &Range,
        field: &str,
    ) -> Result<f64, DeckError> {
        if range.contains(x) {
            return Ok(x);
        }
        Err(self.err(
            v.span().start,
            field,
            Some(format!("\"{}\"", v.get_ref())),
            format!(
                "{} {} is out of range: expected {}, {}; {}",
                short(x),
                q.si_unit(),
                q.expected(),
                range.text,
                range.why
            ),
        ))
    }
    /// A quantity in SI within `range`.
    fn q_in(&self, v: &S, q: Quantity, range: &Range, field: &str) -> Result<f64, DeckError> {
        let x = self.q(v, q, field)?;
        self.within(v, x, q, range, field)
    }
    /// A strictly positive quantity within `range`.
    fn pos_in(&self, v: &S, q: Quantity, range: &Range, field: &str) -> Result<f64, DeckError> {
        let x = self.pos(v, q, field)?;
        self.within(v, x, q, range, field)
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
    let package = build(&ctx, raw)?;
    // the [design] table is part of the deck: `check` and every command refuse a bad one, and
    // its zone names must be the package's
    let (_, zone_at) = design_spec(&ctx)?;
    let zones = crate::design::zone_names(&package);
    if let Some((name, at)) = zone_at.iter().find(|(n, _)| !zones.contains(n)) {
        return Err(ctx.err(
            *at,
            &format!("design.zone_factors.{name}"),
            None,
            format!(
                "no such zone; expected the name of one of the package's zones: {}",
                zones.join(", ")
            ),
        ));
    }
    Ok(package)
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
        (None, "package") => "; expected a [package] table with name, mass, cg, inertia and drop_height".into(),
        (None, "acceptance") => "; expected an [acceptance] table, e.g. peak_g = \"60 g\"".into(),
        (None, "overpack") => "; expected an [overpack] table with the overpack's profile".into(),
        (None, "materials") => "; expected a [materials.NAME] table for each crush material".into(),
        (None, "limiters") => "; expected a [limiters.top] and a [limiters.bottom] table (the bottom may be same_as = \"top\")".into(),
        _ => String::new(),
    }
}

/// Where offset `off` lies among the values that follow a table header (scanning from `start`,
/// the start of the line after the header): the key (at the top level), then for each enclosing
/// array the element's index and for each enclosing inline table the key whose value it is in,
/// as a dotted path such as `regions[1].s_min` or `backbone[2]`. Multi-line arrays, strings
/// (including multi-line ones) and comments are followed, so an error on a continuation line is
/// placed in its element. At a key position (before `key =`) the key itself is not included.
fn value_path(src: &str, start: usize, off: usize) -> String {
    enum Frame {
        Array(usize),
        Inline(Option<String>),
    }
    let b = src.as_bytes();
    let end = off.min(b.len());
    let mut i = start.min(end);
    let mut top: Option<String> = None;
    let mut stack: Vec<Frame> = Vec::new();
    let mut expect_key = true;
    // the end of the string starting at `i` (a quote)
    let skip_string = |i: usize| -> usize {
        let q = b[i];
        let triple = b.get(i..i + 3).is_some_and(|t| t.iter().all(|&c| c == q));
        let mut j = if triple { i + 3 } else { i + 1 };
        while j < b.len() {
            if q == b'"' && b[j] == b'\\' {
                j += 2;
                continue;
            }
            if b[j] == q && (!triple || b.get(j..j + 3).is_some_and(|t| t.iter().all(|&c| c == q)))
            {
                return j + if triple { 3 } else { 1 };
            }
            if !triple && b[j] == b'\n' {
                return j;
            }
            j += 1;
        }
        j
    };
    while i < end {
        let c = b[i];
        if expect_key && (c.is_ascii_alphanumeric() || b"_-\"'".contains(&c)) {
            // a key up to `=` (quoted parts may hold anything but their quote)
            let mut j = i;
            while j < b.len() && b[j] != b'=' && b[j] != b'\n' {
                j = if b[j] == b'"' || b[j] == b'\'' {
                    skip_string(j)
                } else {
                    j + 1
                };
            }
            if j >= end || b.get(j) != Some(&b'=') {
                break;
            }
            let key: String = src[i..j]
                .split('.')
                .map(|p| p.trim().trim_matches('"').trim_matches('\''))
                .collect::<Vec<_>>()
                .join(".");
            match stack.last_mut() {
                Some(Frame::Inline(k)) => *k = Some(key),
                _ => top = Some(key),
            }
            expect_key = false;
            i = j + 1;
            continue;
        }
        match c {
            b'#' => {
                while i < end && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'"' | b'\'' => {
                i = skip_string(i);
                continue;
            }
            b'\n' if stack.is_empty() => {
                top = None;
                expect_key = true;
            }
            b'[' => stack.push(Frame::Array(0)),
            b'{' => {
                stack.push(Frame::Inline(None));
                expect_key = true;
            }
            b',' => match stack.last_mut() {
                Some(Frame::Array(n)) => *n += 1,
                Some(Frame::Inline(k)) => {
                    *k = None;
                    expect_key = true;
                }
                None => {}
            },
            b']' | b'}' => {
                stack.pop();
                expect_key = matches!(stack.last(), Some(Frame::Inline(None)));
            }
            _ => {}
        }
        i += 1;
    }
    let mut path = top.unwrap_or_default();
    for f in &stack {
        match f {
            Frame::Array(n) => path.push_str(&format!("[{n}]")),
            Frame::Inline(Some(k)) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Frame::Inline(None) => {}
        }
    }
    path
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
    // the header and where the line after it starts
    let (header, body_start) = src[..line_end]
        .split_inclusive('\n')
        .scan(0, |at, l| {
            *at += l.len();
            Some((uncomment(l), *at))
        })
        .filter(|(l, _)| is_header(l))
        .last()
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
    // where in the table's values the error is: the key, then indices of arrays and keys of
    // inline tables, also over the lines of a multi-line array
    let path = if on_header {
        String::new()
    } else {
        value_path(src, body_start.min(off), off)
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
    let field = match (&unknown, &missing) {
        // a misspelt header: the header's path up to the unknown part ([materialz.x] -> materialz)
        (Some(m), _) if on_header => {
            let parts: Vec<&str> = table.split('.').collect();
            let n = parts
                .iter()
                .position(|p| p.trim().trim_matches('"') == m)
                .map_or(parts.len(), |i| i + 1);
            parts[..n].join(".")
        }
        (Some(m), _) | (None, Some(m)) => join(&[&table, &path, m]),
        (None, None) => join(&[&table, &path]),
    };
    let field = if field.is_empty() {
        "deck".to_string()
    } else {
        field
    };
    // the fields whose strings are names or words, not quantities with a unit
    let plain = [
        ("name", "\"E\""),
        ("same_as", "\"top\""),
        ("coupon", "\"coupon.csv\""),
        ("fd_curve", "\"fd.csv\""),
        ("fd_material", "\"al5052\""),
        ("material", "\"al5052\""),
        ("cells", "\"axial\""),
        ("dist", "\"normal\""),
        ("zones", "\"together\""),
    ];
    let last = field.rsplit('.').next().unwrap_or("");
    let word = plain.iter().find(|(k, _)| *k == last);
    let hint = if let (true, Some((k, eg))) = (
        msg.starts_with("invalid type") && msg.contains("expected a string"),
        word,
    ) {
        format!("; expected a string in quotes, e.g. {k} = {eg}")
    } else if msg.starts_with("invalid type") && msg.contains("expected a string") {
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

/// The text of a deck file (for its hash and its echo in a report), or an error naming it.
pub fn read_deck_text(path: &Path) -> Result<String, DeckError> {
    read_deck_file(path)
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

/// The built-in HI-STAR 100-like example (geometry inferred), calibrated ([`HISTAR100_TOML`]).
pub fn builtin_example() -> Result<Package, DeckError> {
    parse_deck(HISTAR100_TOML, HISTAR100_NAME, None)
}

/// The benchmark's uncalibrated starting deck ([`HISTAR100_START_TOML`]).
pub fn builtin_start_example() -> Result<Package, DeckError> {
    parse_deck(HISTAR100_START_TOML, HISTAR100_START_NAME, None)
}

// ---------------------------------------------------------------- building the package

/// A material or zone name: not empty, and free of the characters that the names derived from it
/// use as separators (`MATERIAL@ZONE#2` for a zone's own copy of a material, `--fit a,b`,
/// ties `K=S`), so that every name the calibration writes and reads back stays unambiguous.
fn check_name(ctx: &Ctx, name: &str, at: usize, field: &str, what: &str) -> Result<(), DeckError> {
    let bad: Vec<char> = name.chars().filter(|c| "@#,=".contains(*c)).collect();
    if name.trim().is_empty() || !bad.is_empty() {
        return Err(ctx.err(
            at,
            field,
            Some(format!("\"{name}\"")),
            if bad.is_empty() {
                format!("the {what} name is empty; expected a name such as \"al5052\" or \"E\"")
            } else {
                format!(
                    "the {what} name contains '{}'; expected a name without @ # , = (they separate the names derived from it: MATERIAL@ZONE for a zone's own copy of a material, parameter lists, ties K=S)",
                    bad[0]
                )
            },
        ));
    }
    Ok(())
}

fn build(ctx: &Ctx, raw: RawDeck) -> Result<Package, DeckError> {
    let rp = raw.package.get_ref();
    let mass = ctx.pos_in(&rp.mass, Quantity::Mass, &PACKAGE_MASS, "package.mass")?;
    let cg = ctx.q_in(&rp.cg, Quantity::Length, &COORDINATE, "package.cg")?;
    let drop_height = ctx.pos_in(
        &rp.drop_height,
        Quantity::Length,
        &DROP_HEIGHT,
        "package.drop_height",
    )?;
    let v0 = (2.0 * G0 * drop_height).sqrt();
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
    let peak_g = ctx.pos_in(
        &raw.acceptance.get_ref().peak_g,
        Quantity::Acceleration,
        &PEAK_G,
        "acceptance.peak_g",
    )? / G0;

    let overpack = solid(ctx, &raw.overpack.get_ref().profile, "overpack.profile")?;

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
        check_name(
            ctx,
            name,
            m.span().start,
            &format!("materials.{name}"),
            "material",
        )?;
        materials.push(material(ctx, name, m, v0)?);
        names.push(name.clone());
    }

    let loads = Loads { mass, peak_g };
    let lims = &raw.limiters;
    let (top_sp, bottom_sp) = match (&lims.top, &lims.bottom) {
        (Some(t), Some(b)) => (t, b),
        (t, b) => {
            let (missing, other) = if t.is_none() {
                ("top", b.as_ref())
            } else {
                ("bottom", t.as_ref())
            };
            return Err(ctx.err(
                other.map_or(0, |o| o.span().start),
                &format!("limiters.{missing}"),
                None,
                format!(
                    "missing table [limiters.{missing}]; expected a [limiters.top] and a [limiters.bottom] table (the bottom may be same_as = \"top\")"
                ),
            ));
        }
    };
    let top_raw = top_sp.get_ref();
    let top_at = top_sp.span().start;
    let top = limiter(
        ctx,
        top_raw,
        top_at,
        End::Top,
        &loads,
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
    let bottom_raw = bottom_sp.get_ref();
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
            ("fd_curve", b.fd_curve.is_some()),
            ("fd_material", b.fd_material.is_some()),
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
                &loads,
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
            bottom_sp.span().start,
            End::Bottom,
            &loads,
            &names,
            &mut materials,
            &overpack,
            overpack_at,
            "limiters.bottom",
        )?,
    };
    let strain = strain_measure(ctx, raw.crush.as_ref())?;
    let (mut top, mut bottom) = (top, bottom);
    top.geometry.strain = strain;
    bottom.geometry.strain = strain;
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
    // the radius of gyration k = sqrt(I / M): no mass distribution inside the package has k above
    // the largest distance from the CG to a point of it (each mass m at distance d adds at most
    // m d^2 to I); below a thousandth of its length the inertia is a typing error (real
    // packages: k / L about 0.2 to 0.3) and rotations blow up
    let mut d_max: f64 = 0.0;
    let (mut x_lo, mut x_hi) = overpack.s_range();
    let points = overpack.profile.iter().copied().chain(
        [(&top, 1.0), (&bottom, -1.0)]
            .into_iter()
            .flat_map(|(l, sign)| {
                l.geometry
                    .envelope
                    .profile
                    .iter()
                    .map(move |&(s, r)| (sign * s, r))
            }),
    );
    for (x, r) in points {
        d_max = d_max.max((x - cg).hypot(r));
        x_lo = x_lo.min(x);
        x_hi = x_hi.max(x);
    }
    let k = (inertia / mass).sqrt();
    let k_min = 1e-3 * (x_hi - x_lo);
    if !(k.is_finite() && k <= d_max * (1.0 + 1e-9) && k >= k_min) {
        let (at, field, value, from) = match (&rp.inertia, rp.inertia_parts.first()) {
            (Some(i), _) => (
                i.span().start,
                "package.inertia",
                Some(format!("\"{}\"", i.get_ref())),
                String::new(),
            ),
            (None, Some(p)) => {
                let parts: f64 = rp
                    .inertia_parts
                    .iter()
                    .filter_map(|p| ctx.q(&p.get_ref().mass, Quantity::Mass, "").ok())
                    .sum();
                (
                    p.span().start,
                    "package.inertia_parts",
                    None,
                    format!(" (from the parts, whose masses add up to {parts:.4e} kg)"),
                )
            }
            (None, None) => (
                raw.package.span().start,
                "package.inertia",
                None,
                String::new(),
            ),
        };
        let why = if k < k_min {
            format!("below a thousandth of the package's overall length {:.4} m: real packages have k of some 0.2 to 0.3 times their length", x_hi - x_lo)
        } else {
            format!("more than the largest distance from the CG to any point of the package, {d_max:.4} m, which no distribution of its mass {mass:.4e} kg can give")
        };
        return Err(ctx.err(
            at,
            field,
            value,
            format!(
                "the inertia {inertia:.4e} kg m^2{from} gives a radius of gyration k = sqrt(I / M) = {k:.4e} m, {why}; expected {}, with k between {k_min:.4e} m and {d_max:.4} m",
                Quantity::Inertia.expected()
            ),
        ));
    }
    if rp.name.get_ref().trim().is_empty() {
        return Err(ctx.err(
            rp.name.span().start,
            "package.name",
            Some(format!("\"{}\"", rp.name.get_ref())),
            "the name is empty; expected the package's name, shown in every report, e.g. name = \"my cask\"",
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
        let m = ctx.pos_in(&p.mass, Quantity::Mass, &PART_MASS, &f("mass"))?;
        let r = ctx.pos_in(&p.radius, Quantity::Length, &COORDINATE, &f("radius"))?;
        let a = ctx.q_in(&p.x_min, Quantity::Length, &COORDINATE, &f("x_min"))?;
        let b = ctx.q_in(&p.x_max, Quantity::Length, &COORDINATE, &f("x_max"))?;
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

fn solid(ctx: &Ctx, pts: &Profile, field: &str) -> Result<SolidOfRevolution, DeckError> {
    const EG: &str = "A profile is a list of [s, r] points with s not decreasing, e.g. [[\"81.5 in\", \"64 in\"], [\"134.7 in\", \"64 in\"]]";
    let mut raw: Vec<[S; 2]> = Vec::new();
    let mut v = Vec::new();
    for (i, pt) in pts.get_ref().iter().enumerate() {
        let at = format!("{field}[{i}]");
        let (a, b) = ctx.two(
            pt,
            &at,
            "a point [s, r] of two lengths, e.g. [\"81.5 in\", \"64 in\"]",
        )?;
        let (s, r) = (
            ctx.string(a, Quantity::Length, &format!("{at}[0]"))?,
            ctx.string(b, Quantity::Length, &format!("{at}[1]"))?,
        );
        let s_val = ctx.q_in(&s, Quantity::Length, &COORDINATE, &format!("{at}[0]"))?;
        let r_val = ctx.q(&r, Quantity::Length, &format!("{at}[1]"))?;
        if r_val < 0.0 {
            return Err(ctx.err(
                r.span().start,
                &format!("{at}[1]"),
                Some(format!("\"{}\"", r.get_ref())),
                "a radius must not be negative; expected a length >= 0",
            ));
        }
        let r_val = ctx.within(
            &r,
            r_val,
            Quantity::Length,
            &COORDINATE,
            &format!("{at}[1]"),
        )?;
        v.push((s_val, r_val));
        raw.push([s, r]);
    }
    let solid = SolidOfRevolution::new(v).map_err(|e| {
        // point at the offending point where there is one
        let at = match &e {
            ProfileError::Decreasing { index, .. } | ProfileError::NegativeRadius { index, .. } => {
                Some(*index)
            }
            ProfileError::NotFinite(index) => Some(*index),
            _ => None,
        }
        .and_then(|i| raw.get(i).map(|p| (i, &p[0])));
        match at {
            Some((i, s)) => ctx.err(
                s.span().start,
                &format!("{field}[{i}][0]"),
                Some(format!("\"{}\"", s.get_ref())),
                format!("{e}. {EG}"),
            ),
            None => ctx.err(pts.span().start, field, None, format!("{e}. {EG}")),
        }
    })?;
    let (s0, s1) = solid.s_range();
    let size = [
        (s1 - s0, "its length"),
        (solid.max_radius(), "its largest radius"),
    ];
    if let Some((x, what)) = size.iter().find(|(x, _)| *x < MIN_SIZE) {
        return Err(ctx.err(
            pts.span().start,
            field,
            None,
            format!(
                "{what} is {x:e} m, below 1 mm: no limiter or overpack (not even a scale model's) is that small; check the units of its points"
            ),
        ));
    }
    // A flat face (points at one s, and the end faces that join the first and last points to the
    // axis) runs one way; one that turns back (r 0 -> 2 -> 1 at one s) retraces itself: the
    // meridian folds back and the solid it describes is not what was meant.
    let prof = &solid.profile;
    let n = prof.len();
    let (s_first, s_last) = solid.s_range();
    let ext: Vec<(f64, f64)> = std::iter::once((s_first, 0.0))
        .chain(prof.iter().copied())
        .chain(std::iter::once((s_last, 0.0)))
        .collect();
    for j in 2..ext.len() {
        let ((sa, ra), (sb, rb), (sc, rc)) = (ext[j - 2], ext[j - 1], ext[j]);
        if sa == sb && sb == sc && (rb - ra) * (rc - rb) < 0.0 {
            let i = (j - 1).min(n - 1);
            let r = &raw[i][1];
            let faces = if j == 2 || j == ext.len() - 1 {
                " (the end face joins the first and last points to the axis)"
            } else {
                ""
            };
            return Err(ctx.err(
                r.span().start,
                &format!("{field}[{i}][1]"),
                Some(format!("\"{}\"", r.get_ref())),
                format!(
                    "the profile folds back on itself at s = {sb:.4} m: at that one s the radius runs {ra:.4} m -> {rb:.4} m -> {rc:.4} m{faces}, so the face runs back over itself; a flat face goes one way (outward or inward): remove the point, or describe the part as two profiles. {EG}"
                ),
            ));
        }
    }
    Ok(solid)
}

/// A `[materials.NAME]` table; `v0` is the impact speed (m/s), the bound of z = a + b v.
fn material(
    ctx: &Ctx,
    name: &str,
    m: &Spanned<RawMaterial>,
    v0: f64,
) -> Result<Material, DeckError> {
    let at = |n: &str| format!("materials.{name}.{n}");
    let r = m.get_ref();
    let preset = match &r.preset {
        Some(ps) => Some(crate::material::preset(ps.get_ref()).ok_or_else(|| {
            ctx.err(
                ps.span().start,
                &at("preset"),
                Some(format!("\"{}\"", ps.get_ref())),
                format!(
                    "unknown material preset; expected one of {}",
                    crate::material::PRESETS
                        .iter()
                        .map(|p| format!("\"{}\" ({})", p.name, p.description))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })?),
        None => None,
    };
    // the preset's lock-up strain unless the deck gives its own
    let preset_lockup = preset.map(|p| Spanned::new(m.span(), p.lockup_strain));
    let lockup_given = r.lockup_strain.as_ref().or(if r.coupon.is_none() {
        preset_lockup.as_ref()
    } else {
        None
    });
    let law = match (&r.coupon, lockup_given) {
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
            return Err(ctx.err(c.span().start, &at("coupon"), Some(format!("\"{}\"", c.get_ref())), "give either a coupon table or lockup_strain (analytic law), not both"))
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
                Some(bs) => {
                    let b = ctx.q(bs, Quantity::InverseVelocity, &at("dynamic.b"))?;
                    let shown = Some(format!("\"{}\"", bs.get_ref()));
                    if b < 0.0 {
                        return Err(ctx.err(bs.span().start, &at("dynamic.b"), shown, "the slope b of z = a + b v must not be negative; expected an inverse velocity >= 0, e.g. \"0.01 s/m\""));
                    }
                    if a + b * v0 >= Z_MAX {
                        return Err(ctx.err(
                            bs.span().start,
                            &at("dynamic.b"),
                            shown,
                            format!(
                                "z = a + b v at the impact speed V0 = {v0:.4} m/s is {:.4e}, not below {Z_MAX} (the range (0, {Z_MAX}) of every dynamic multiplier in the deck); expected an inverse velocity >= 0 and below (100 - a) / V0 = {:.4} s/m, e.g. \"0.01 s/m\"",
                                a + b * v0,
                                (Z_MAX - a) / v0
                            ),
                        ));
                    }
                    b
                }
                None => 0.0,
            };
            DynamicLaw::Linear { a, b }
        }
        (None, Some(c), None) => DynamicLaw::Constant(ctx.num(c, 0.0, 100.0, false, &at("dynamic.constant"), "a constant dynamic multiplier z")?),
        (None, None, Some(t)) => {
            let mut vs = Vec::new();
            let mut zs = Vec::new();
            for (i, row) in t.get_ref().iter().enumerate() {
                let fi = |k: usize| at(&format!("dynamic.table[{i}][{k}]"));
                let (v, z) = ctx.two(row, &at(&format!("dynamic.table[{i}]")), "a row [velocity, z], e.g. [\"15 m/s\", 1.2]")?;
                let (v, z) = (ctx.string(v, Quantity::Velocity, &fi(0))?, ctx.number(z, &fi(1), "a dynamic multiplier z")?);
                let vv = ctx.q(&v, Quantity::Velocity, &fi(0))?;
                if vv >= 0.0 {
                    ctx.within(&v, vv, Quantity::Velocity, &VELOCITY, &fi(0))?;
                }
                let zz = ctx.num(&z, 0.0, 100.0, false, &fi(1), "a dynamic multiplier z")?;
                if vs.last().is_some_and(|&p: &f64| vv <= p) || (i == 0 && vv < 0.0) {
                    let why = match vs.last() {
                        Some(p) => format!("{vv} m/s is not above the previous row's {p} m/s"),
                        None => format!("{vv} m/s is negative"),
                    };
                    return Err(ctx.err(v.span().start, &fi(0), Some(format!("\"{}\"", v.get_ref())), format!("{why}; expected a velocity, the velocities starting at >= 0 and increasing strictly")));
                }
                vs.push(vv);
                zs.push(zz);
            }
            if vs.is_empty() {
                return Err(ctx.err(t.span().start, &at("dynamic.table"), None, "the table is empty; expected rows [velocity, z], e.g. table = [[\"0 m/s\", 1.0], [\"15 m/s\", 1.2]]"));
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
        let fi = |k: usize| at(&format!("temperature[{i}][{k}]"));
        let (t, f) = ctx.two(
            row,
            &at(&format!("temperature[{i}]")),
            "a row [temperature, factor], e.g. [\"-29 C\", 1.0]",
        )?;
        let t = ctx.string(t, Quantity::Temperature, &fi(0))?;
        let f = ctx.number(f, &fi(1), "a crush-strength factor")?;
        let tk = ctx.q_in(&t, Quantity::Temperature, &TEMPERATURE, &fi(0))?;
        let ff = ctx.num(
            &f,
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
                t.span().start,
                &fi(0),
                Some(format!("\"{}\"", t.get_ref())),
                "temperatures must increase strictly; expected a temperature above the previous row's",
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
        preset,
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

/// What the checks of a limiter need of the package: its mass (kg) and the acceptance limit
/// (in g).
struct Loads {
    mass: f64,
    peak_g: f64,
}

#[allow(clippy::too_many_arguments)]
fn limiter(
    ctx: &Ctx,
    r: &RawLimiter,
    at_offset: usize,
    end: End,
    loads: &Loads,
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
    let k_u_raw = need(
        r.unloading_stiffness.as_ref(),
        "unloading_stiffness",
        "\"1.5e7 lbf/in\"",
    )?;
    let k_u = ctx.pos(&k_u_raw, Quantity::Stiffness, &f("unloading_stiffness"))?;
    let env_raw = r.envelope.as_ref().ok_or_else(|| ctx.err(at_offset, &f("envelope"), None, "missing; expected the envelope profile, e.g. envelope = [[\"81.5 in\", \"64 in\"], [\"134.7 in\", \"64 in\"]]"))?;
    let envelope = solid(ctx, env_raw, &f("envelope"))?;
    let (s0, s1) = envelope.s_range();
    // the elastic spring-back F / k_u of the unloading line at the acceptance deceleration must
    // be shorter than the limiter itself: a softer line is not an unloading line (and makes the
    // drop's elastic energy F^2 / 2 k_u overflow)
    let size = (s1 - s0).max(envelope.max_radius());
    let force = loads.mass * loads.peak_g * G0;
    let k_min = force / size;
    if k_u < k_min {
        return Err(ctx.err(
            k_u_raw.span().start,
            &f("unloading_stiffness"),
            Some(format!("\"{}\"", k_u_raw.get_ref())),
            format!(
                "an unloading line this soft is not physical: at the acceptance deceleration the package's force M x peak_g = {force:.4e} N would spring back F / k_u = {:.4e} m, more than the limiter's size {size:.4} m (the larger of its envelope's length and radius); expected a stiffness of at least {k_min:.4e} N/m ({:.4e} lbf/in), e.g. \"2e7 lbf/in\" for a 130 t package",
                force / k_u,
                k_min / (crate::units::POUND_FORCE / crate::units::INCH)
            ),
        ));
    }
    let centroid_s = match &r.centroid {
        Some(c) => {
            let v = ctx.q_in(c, Quantity::Length, &COORDINATE, &f("centroid"))?;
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
        let sb = solid(ctx, b, &name)?;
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
            axial: ctx.pos_in(
                &a.get_ref().axial,
                Quantity::Force,
                &FORCE,
                &f("attachment.axial"),
            )?,
            transverse: ctx.pos_in(
                &a.get_ref().transverse,
                Quantity::Force,
                &FORCE,
                &f("attachment.transverse"),
            )?,
        }),
        None => None,
    };
    if let (Some(m), None) = (&r.fd_material, &r.fd_curve) {
        return Err(ctx.err(
            m.span().start,
            &f("fd_material"),
            Some(format!("\"{}\"", m.get_ref())),
            "fd_material names the dynamic multiplier of a user F-d curve, but the limiter has no fd_curve; give fd_curve = \"FILE.csv\" or remove fd_material",
        ));
    }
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
            strain: StrainMeasure::default(),
        },
        attachment,
        tabulated,
    })
}

/// `[crush] strain = "total" | "per-interface" | "local"` (the default when absent).
fn strain_measure(ctx: &Ctx, c: Option<&Spanned<RawCrush>>) -> Result<StrainMeasure, DeckError> {
    let Some(s) = c.and_then(|c| c.get_ref().strain.as_ref()) else {
        return Ok(StrainMeasure::default());
    };
    StrainMeasure::parse(s.get_ref()).ok_or_else(|| {
        ctx.err(
            s.span().start,
            "crush.strain",
            Some(format!("\"{}\"", s.get_ref())),
            format!(
                "expected \"total\" (eps = (d_ext + d_int) / T at both interfaces), \"per-interface\" (eps_i = d_i / T) or \"local\" (each footprint column's crush over its own honeycomb thickness); the default is \"{}\"",
                StrainMeasure::default().text()
            ),
        )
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
            format!("missing: a limiter needs at least one honeycomb zone ([[{at}.zones]]), or an fd_curve"),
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
                    if names.is_empty() {
                        "no such material: the deck has no [materials.NAME] table; expected the name of one".to_string()
                    } else {
                        format!("no such material; expected one of: {}", names.join(", "))
                    },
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
        check_name(
            ctx,
            z.name.get_ref(),
            z.name.span().start,
            &f("name"),
            "zone",
        )?;
        let strength = ctx.pos_in(
            &z.crush_strength,
            Quantity::Pressure,
            &CRUSH_STRENGTH,
            &f("crush_strength"),
        )?;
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
        for (j, g) in z.regions().iter().enumerate() {
            let gr = g.get_ref();
            let b = |v: &Option<S>, n: &str, default: f64| -> Result<f64, DeckError> {
                match v {
                    Some(v) => ctx.q_in(
                        v,
                        Quantity::Length,
                        &COORDINATE,
                        &f(&format!("regions[{j}].{n}")),
                    ),
                    None => Ok(default),
                }
            };
            let region = Region {
                s_min: b(&gr.s_min, "s_min", f64::NEG_INFINITY)?,
                s_max: b(&gr.s_max, "s_max", f64::INFINITY)?,
                r_min: b(&gr.r_min, "r_min", 0.0)?,
                r_max: b(&gr.r_max, "r_max", f64::INFINITY)?,
            };
            // at the bound that makes the region empty (the upper one when both are given)
            let at_bound = |upper: &Option<S>, lower: &Option<S>, un: &str, ln: &str| {
                let spot = |v: &S, n: &str| {
                    (
                        v.span().start,
                        f(&format!("regions[{j}].{n}")),
                        Some(format!("\"{}\"", v.get_ref())),
                    )
                };
                match (upper, lower) {
                    (Some(v), _) => spot(v, un),
                    (None, Some(v)) => spot(v, ln),
                    // both open: never empty
                    (None, None) => (g.span().start, f(&format!("regions[{j}]")), None),
                }
            };
            if let (Some(v), true) = (&gr.r_min, region.r_min < 0.0) {
                return Err(ctx.err(
                    v.span().start,
                    &f(&format!("regions[{j}].r_min")),
                    Some(format!("\"{}\"", v.get_ref())),
                    "a radius must not be negative; expected a length >= 0 (an omitted r_min is 0, the axis)",
                ));
            }
            if region.s_min >= region.s_max {
                let (off, field, value) = at_bound(&gr.s_max, &gr.s_min, "s_max", "s_min");
                return Err(ctx.err(
                    off,
                    &field,
                    value,
                    format!(
                        "an empty region: s_max = {:.4} m is not above s_min = {:.4} m; expected s_min < s_max (a region is s_min <= s < s_max)",
                        region.s_max, region.s_min
                    ),
                ));
            }
            if region.r_min >= region.r_max {
                let (off, field, value) = at_bound(&gr.r_max, &gr.r_min, "r_max", "r_min");
                return Err(ctx.err(
                    off,
                    &field,
                    value,
                    format!(
                        "an empty region: r_max = {:.4} m is not above r_min = {:.4} m; expected 0 <= r_min < r_max (a region is r_min <= r < r_max)",
                        region.r_max, region.r_min
                    ),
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
            // at `regions = []` when written, else at the zone's header
            let at = z
                .regions
                .as_ref()
                .map_or(zs.span().start, |r| r.span().start);
            return Err(ctx.err(at, &f("regions"), None, "a zone needs regions, or rest = true for the zone that fills the remaining honeycomb"));
        }
        if let (true, Some(g)) = (rest, z.regions().first()) {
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
                            .regions()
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
    temperatures: Option<Spanned<Vec<S>>>,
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
    value: Option<Spanned<toml::Value>>,
    mean: Option<Spanned<toml::Value>>,
    sd: Option<Spanned<toml::Value>>,
    min: Option<Spanned<toml::Value>>,
    max: Option<Spanned<toml::Value>>,
}

/// The design study declared in a deck's optional `[design]` table (defaults where absent, see
/// [`crate::design::DesignSpec`]). Errors name the line and column of the offending key like
/// [`parse_deck`]'s. [`parse_deck`] reads the table too, and also checks that the zones of
/// `zone_factors` exist.
pub fn parse_design(src: &str, file: &str) -> Result<crate::design::DesignSpec, DeckError> {
    let ctx = Ctx {
        file: file.to_string(),
        src,
        dir: None,
    };
    design_spec(&ctx).map(|(spec, _)| spec)
}

/// The `[design]` table, and where each `zone_factors` list is (zone name, offset).
fn design_spec(ctx: &Ctx) -> Result<(crate::design::DesignSpec, Vec<(String, usize)>), DeckError> {
    use crate::design::{DesignSpec, ZoneCoupling, ZoneFactors};
    let raw: RawDesignDeck = toml::from_str(ctx.src).map_err(|e| toml_error(ctx, &e))?;
    let mut spec = DesignSpec::default();
    let Some(d) = raw.design else {
        return Ok((spec, Vec::new()));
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
            .enumerate()
            .map(|(i, x)| {
                ctx.num(
                    x,
                    0.0,
                    100.0,
                    false,
                    &format!("{field}[{i}]"),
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
        if ts.get_ref().is_empty() {
            return Err(ctx.err(
                ts.span().start,
                "design.temperatures",
                None,
                "the list is empty; expected temperatures such as [\"-29 C\", \"21 C\", \"38 C\"]",
            ));
        }
        spec.temperatures = ts
            .get_ref()
            .iter()
            .enumerate()
            .map(|(i, t)| {
                ctx.q_in(
                    t,
                    Quantity::Temperature,
                    &TEMPERATURE,
                    &format!("design.temperatures[{i}]"),
                )
            })
            .collect::<Result<_, _>>()?;
    }
    if let Some(a) = &d.ambient {
        spec.ambient = ctx.q_in(a, Quantity::Temperature, &TEMPERATURE, "design.ambient")?;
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
    let mut zone_at = Vec::new();
    for (name, v) in &d.zone_factors {
        let field = format!("design.zone_factors.{name}");
        let fs = factors(v, &field)?;
        if spec.coupling == ZoneCoupling::Together && fs.len() != spec.crush_factors.len() {
            return Err(ctx.err(
                v.span().start,
                &field,
                None,
                format!(
                    "{} factors, but crush_factors has {}; with zones = \"together\" every list must have the same length (or use zones = \"independent\")",
                    fs.len(),
                    spec.crush_factors.len()
                ),
            ));
        }
        zone_at.push((name.clone(), v.span().start));
        spec.zone_factors.push(ZoneFactors {
            zone: name.clone(),
            factors: fs,
        });
    }
    if let Some(mc) = &d.monte_carlo {
        let m = mc.get_ref();
        if let Some(x) = &m.crush {
            spec.monte_carlo.crush = dist(ctx, x, "design.monte_carlo.crush", None)?;
        }
        if let Some(x) = &m.weight {
            spec.monte_carlo.weight = dist(ctx, x, "design.monte_carlo.weight", None)?;
        }
        if let Some(x) = &m.theta {
            spec.monte_carlo.theta_deg =
                dist(ctx, x, "design.monte_carlo.theta", Some(Quantity::Angle))?;
        }
    }
    // every check of DesignSpec::validate is made above at its key; this is a backstop
    spec.validate()
        .map_err(|e| ctx.err(table_at, "design", None, e.to_string()))?;
    Ok((spec, zone_at))
}

/// A distribution: { dist = "normal", mean, sd, min, max }, { dist = "uniform", min, max } or
/// { dist = "fixed", value }; numbers (factors, which must stay positive), or for `q` quantities
/// with units (angles in deg, which must stay within [0, 90] deg). Each error is at the key
/// that is wrong.
fn dist(
    ctx: &Ctx,
    x: &Spanned<RawDist>,
    field: &str,
    q: Option<Quantity>,
) -> Result<crate::design::Distribution, DeckError> {
    use crate::design::Distribution;
    let r = x.get_ref();
    let at = x.span().start;
    let expected = match q {
        Some(q) => q.expected().to_string(),
        None => "a plain number (a factor, 1 = nominal)".to_string(),
    };
    let val = |v: &Option<Spanned<toml::Value>>, n: &str| -> Result<Option<f64>, DeckError> {
        let f = format!("{field}.{n}");
        let Some(v) = v else { return Ok(None) };
        let shown = ctx.text(v.span());
        let x = match (v.get_ref(), q) {
            (toml::Value::Float(a), None) => *a,
            (toml::Value::Integer(a), None) => *a as f64,
            (toml::Value::String(s), Some(q)) => {
                let si = parse_quantity(s, q)
                    .map_err(|e| ctx.err(v.span().start, &f, shown.clone(), e.to_string()))?;
                if q == Quantity::Angle {
                    si.to_degrees()
                } else {
                    si
                }
            }
            (other, _) => {
                return Err(ctx.err(
                    v.span().start,
                    &f,
                    shown,
                    format!("expected {expected}; found {}", a_type(other)),
                ))
            }
        };
        if !x.is_finite() {
            return Err(ctx.err(
                v.span().start,
                &f,
                shown,
                format!("not a finite number; expected {expected}"),
            ));
        }
        Ok(Some(x))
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
    // an error at key `n` (at the distribution when the key is not written)
    let bad = |n: &str, message: String| {
        let v = match n {
            "value" => &r.value,
            "mean" => &r.mean,
            "sd" => &r.sd,
            "min" => &r.min,
            _ => &r.max,
        };
        ctx.err(
            v.as_ref().map_or(at, |v| v.span().start),
            &format!("{field}.{n}"),
            v.as_ref().and_then(|v| ctx.text(v.span())),
            message,
        )
    };
    let d = match r.dist.get_ref().as_str() {
        "fixed" => Distribution::Fixed {
            value: need(val(&r.value, "value")?, "value")?,
        },
        "normal" => {
            let mean = need(val(&r.mean, "mean")?, "mean")?;
            let sd = need(val(&r.sd, "sd")?, "sd")?;
            if sd < 0.0 {
                return Err(bad(
                    "sd",
                    "the standard deviation must not be negative".into(),
                ));
            }
            let min = val(&r.min, "min")?.unwrap_or(mean - 4.0 * sd);
            let max = val(&r.max, "max")?.unwrap_or(mean + 4.0 * sd);
            if mean < min {
                return Err(bad(
                    "min",
                    format!("min = {min} is above the mean {mean}; expected min <= mean <= max"),
                ));
            }
            if mean > max {
                return Err(bad(
                    "max",
                    format!("max = {max} is below the mean {mean}; expected min <= mean <= max"),
                ));
            }
            Distribution::Normal { mean, sd, min, max }
        }
        "uniform" => {
            let min = need(val(&r.min, "min")?, "min")?;
            let max = need(val(&r.max, "max")?, "max")?;
            if min > max {
                return Err(bad(
                    "max",
                    format!("max = {max} is below min = {min}; expected min <= max"),
                ));
            }
            Distribution::Uniform { min, max }
        }
        other => {
            return Err(ctx.err(
                r.dist.span().start,
                &format!("{field}.dist"),
                Some(format!("\"{other}\"")),
                "expected \"normal\", \"uniform\" or \"fixed\"",
            ))
        }
    };
    // the key that holds the smallest and the largest draw
    let (lo_key, hi_key) = match d {
        Distribution::Fixed { .. } => ("value", "value"),
        Distribution::Normal { sd: 0.0, .. } => ("mean", "mean"),
        _ => ("min", "max"),
    };
    match q {
        None if d.lower() <= 0.0 => {
            return Err(bad(
                lo_key,
                format!(
                    "the factor can be drawn as low as {}; a crush or weight factor must stay positive: expected a smallest draw above 0",
                    d.lower()
                ),
            ))
        }
        Some(_) if d.lower() < 0.0 => {
            return Err(bad(
                lo_key,
                format!(
                    "the drop angle can be drawn as low as {} deg; expected angles within [0, 90] deg",
                    d.lower()
                ),
            ))
        }
        Some(_) if d.upper() > 90.0 => {
            return Err(bad(
                hi_key,
                format!(
                    "the drop angle can be drawn as high as {} deg; expected angles within [0, 90] deg",
                    d.upper()
                ),
            ))
        }
        _ => {}
    }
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
