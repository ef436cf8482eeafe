//! Input deck (TOML): parse, convert every dimensioned value to SI, and check the package.
//!
//! Every error names the file, the line and column, the field, the value and what was expected
//! (with a unit). See `docs/deck.md` and `examples/histar100.toml` for the format.
//!
//! The reader is split by the deck's sections: `package` (`[package]`, the overpack and
//! profiles, the inertia), `material` (`[materials.NAME]`), `limiter` (`[limiters.END]`,
//! `[crush]`), `zones` (`[[limiters.END.zones]]` and their regions), `design` (`[design]`),
//! `csv` (the CSV tables a deck names: coupon curves, user F-d curves), with the serde types of
//! the deck as written in `raw` and the physically sensible ranges in `range`. This module holds
//! the parse context that locates errors, the mapping of TOML errors to deck fields and the
//! entry points. The deck's writer, [`DeckEdit`], puts new values (calibrated or sized) into a
//! deck's text, keeping its comments: no other module knows where in the text a value lives.

use crate::package::Package;
use crate::units::{parse_quantity, Quantity};
use std::path::{Path, PathBuf};
use toml::Spanned;

mod csv;
mod design;
mod edit;
mod limiter;
mod material;
mod package;
mod range;
mod raw;
mod zones;

pub use design::{builtin_design, load_design, parse_design};
pub use edit::{pressure_text, significant, strengths_deck, DeckEdit, DeckEditError};
use range::{short, Range};
use raw::{Row, F, S};

/// The built-in example: the HI-STAR 100-like benchmark package (geometry inferred), with the
/// zone crush strengths, dynamic multiplier and lock-up strains calibrated to the paper's Table 1
/// drop tests (its header says by which `caskdrop calibrate` runs): the package as tested.
pub const HISTAR100_TOML: &str = include_str!("../../../../examples/histar100-calibrated.toml");

/// Name under which the built-in example is reported.
pub const HISTAR100_NAME: &str = "built-in example examples/histar100-calibrated.toml";

/// The benchmark's uncalibrated starting deck (the calibration's starting values: the paper
/// publishes no crush strengths), the input of the validation workflow (`caskdrop calibrate
/// examples/histar100.toml ...`).
pub const HISTAR100_START_TOML: &str = include_str!("../../../../examples/histar100.toml");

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
    let raw: raw::RawDeck = toml::from_str(src).map_err(|e| toml_error(&ctx, &e))?;
    let package = package::build(&ctx, raw)?;
    // the [design] table is part of the deck: `check` and every command refuse a bad one, and
    // its zone names must be the package's
    let (_, zone_at) = design::design_spec(&ctx)?;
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
    let (table, path, on_header) = error_place(src, off);
    let (field, missing) = error_field(&msg, &table, &path, on_header);
    let hint = error_hint(&msg, &field, &missing);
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

/// Where in the deck a structural error at offset `off` is: the table it is in (the last table
/// header, `[a.b]` or `[[a.b]]` with its index, up to the error's line), the path of the value
/// within that table ([`value_path`]) and whether the error is on the header line itself.
fn error_place(src: &str, off: usize) -> (String, String, bool) {
    // a line of a multi-line array may also start with '['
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
    (table, path, on_header)
}

/// The dotted field a structural error `msg` concerns, from its `table` and `path` (the missing
/// or unknown key appended; a misspelt header named up to its unknown part), and the missing
/// key, if that is the error.
fn error_field(msg: &str, table: &str, path: &str, on_header: bool) -> (String, Option<String>) {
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
        (Some(m), _) | (None, Some(m)) => join(&[table, path, m]),
        (None, None) => join(&[table, path]),
    };
    let field = if field.is_empty() {
        "deck".to_string()
    } else {
        field
    };
    (field, missing)
}

/// What to add to a structural error `msg` about `field`: how the value is written (a name in
/// quotes, a quantity with its unit, a plain number), or what a `missing` field holds.
fn error_hint(msg: &str, field: &str, missing: &Option<String>) -> String {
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
    if let (true, Some((k, eg))) = (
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
    }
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
