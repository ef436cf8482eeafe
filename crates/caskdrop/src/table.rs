//! Plain tables of typed cells: aligned text for the terminal, tidy CSV and JSON for files,
//! Markdown for documents.
//!
//! A cell is a number (shown with a fixed number of decimals or significant digits, its unit in
//! the column header), a text, a yes/no or empty. The text rendering is for people; CSV and JSON
//! are for scripts: one header line, every number a bare number (the value shown, so files and
//! tables agree; `-0` is written `0`), text only where the value is text, a missing value empty
//! (CSV) or `null` (JSON). CSV comments are only at the top: the title, the run's metadata and
//! at most [`CSV_NOTES`] notes.

use serde::Serialize;
use serde_json::{json, Map, Value};

use crate::units::{Precision, Shown, UnitSystem};

/// How many notes a CSV file carries as comments (the rest are in the JSON and the text).
pub const CSV_NOTES: usize = 8;

/// How a number is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Fmt {
    /// this many decimals
    Fixed(usize),
    /// scientific notation with this many decimals of the mantissa
    Sci(usize),
    /// this many significant digits (at least zero decimals, never scientific)
    Sig(usize),
    /// at most this many decimals, trailing zeros dropped (factors: 0.9, 1.05, 1)
    Trim(usize),
}

impl Fmt {
    /// The number as text ("-" when not finite; never "-0.000").
    pub fn format(self, x: f64) -> String {
        if !x.is_finite() {
            return "-".to_string();
        }
        let s = match self {
            Fmt::Fixed(d) => format!("{x:.d$}"),
            Fmt::Sci(d) => format!("{x:.d$e}"),
            Fmt::Sig(n) => {
                let d = sig_decimals(x, n);
                format!("{x:.d$}")
            }
            Fmt::Trim(d) => {
                let s = format!("{x:.d$}");
                if s.contains('.') {
                    s.trim_end_matches('0').trim_end_matches('.').to_string()
                } else {
                    s
                }
            }
        };
        strip_negative_zero(s)
    }
}

/// Decimals that show `n` significant digits of `x` (0 for |x| >= 10^(n-1)).
pub fn sig_decimals(x: f64, n: usize) -> usize {
    if x == 0.0 || !x.is_finite() {
        return n.saturating_sub(1).min(12);
    }
    let mag = x.abs().log10().floor() as i64;
    (n as i64 - 1 - mag).clamp(0, 12) as usize
}

/// "-0.000" -> "0.000" (a rounded tiny negative is a zero, not a sign).
fn strip_negative_zero(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        Some(rest)
            if rest.contains('e')
                && rest
                    .split('e')
                    .next()
                    .is_some_and(|m| m.chars().all(|c| c == '0' || c == '.')) =>
        {
            rest.to_string()
        }
        _ => s,
    }
}

/// One cell of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// a number and how it is shown (its unit is in the column header)
    Num(f64, Fmt),
    /// an integer (a count, an index)
    Int(i64),
    /// text
    Text(String),
    /// yes or no
    Bool(bool),
    /// no value
    Empty,
}

impl Cell {
    /// The cell as shown in the text, Markdown and HTML renderings.
    pub fn shown(&self) -> String {
        match self {
            Cell::Num(x, f) => f.format(*x),
            Cell::Int(n) => n.to_string(),
            Cell::Text(s) => s.clone(),
            Cell::Bool(b) => if *b { "yes" } else { "no" }.to_string(),
            Cell::Empty => String::new(),
        }
    }

    /// The value as scripts read it: the shown number parsed back (so the file and the table
    /// agree), `null` for an empty cell or a non-finite number.
    pub fn json(&self) -> Value {
        match self {
            Cell::Num(x, f) => {
                let s = f.format(*x);
                match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => json!(v),
                    _ => Value::Null,
                }
            }
            Cell::Int(n) => json!(n),
            Cell::Text(s) => json!(s),
            Cell::Bool(b) => json!(b),
            Cell::Empty => Value::Null,
        }
    }

    /// The field as written to CSV (unquoted): numbers bare, booleans `true`/`false`, empty for
    /// no value.
    fn csv(&self) -> String {
        match self {
            Cell::Num(x, f) if x.is_finite() => f.format(*x),
            Cell::Num(..) | Cell::Empty => String::new(),
            Cell::Bool(b) => b.to_string(),
            other => other.shown(),
        }
    }

    /// True for numbers (right-aligned in text).
    pub fn is_number(&self) -> bool {
        matches!(self, Cell::Num(..) | Cell::Int(_))
    }

    /// The number, if the cell holds one.
    pub fn number(&self) -> Option<f64> {
        match self {
            Cell::Num(x, _) => Some(*x),
            Cell::Int(n) => Some(*n as f64),
            _ => None,
        }
    }
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.shown())
    }
}

impl From<String> for Cell {
    fn from(s: String) -> Self {
        Cell::Text(s)
    }
}

impl From<&str> for Cell {
    fn from(s: &str) -> Self {
        Cell::Text(s.to_string())
    }
}

impl From<bool> for Cell {
    fn from(b: bool) -> Self {
        Cell::Bool(b)
    }
}

impl From<usize> for Cell {
    fn from(n: usize) -> Self {
        Cell::Int(i64::try_from(n).unwrap_or(i64::MAX))
    }
}

impl PartialEq<&str> for Cell {
    fn eq(&self, other: &&str) -> bool {
        self.shown() == *other
    }
}

/// A number with `digits` decimals.
pub fn num(x: f64, digits: usize) -> Cell {
    Cell::Num(x, Fmt::Fixed(digits))
}

/// A number with `n` significant digits.
pub fn sig(x: f64, n: usize) -> Cell {
    Cell::Num(x, Fmt::Sig(n))
}

/// A number with at most `digits` decimals, trailing zeros dropped (factors, settings).
pub fn trim(x: f64, digits: usize) -> Cell {
    Cell::Num(x, Fmt::Trim(digits))
}

/// A number in scientific notation with `digits` decimals of the mantissa.
pub fn sci(x: f64, digits: usize) -> Cell {
    Cell::Num(x, Fmt::Sci(digits))
}

/// A quantity in the unit system's unit, written by its precision rule
/// ([`UnitSystem::precision`]); `si` is the value the library holds ([`UnitSystem::value`]).
pub fn q(u: UnitSystem, what: Shown, si: f64) -> Cell {
    let v = u.value(what, si);
    match u.precision(what) {
        Precision::Fixed(d) => Cell::Num(v, Fmt::Fixed(d)),
        Precision::Sci(d) => Cell::Num(v, Fmt::Sci(d)),
    }
}

/// [`q`] of an optional value (empty when None).
pub fn q_opt(u: UnitSystem, what: Shown, si: Option<f64>) -> Cell {
    si.map_or(Cell::Empty, |x| q(u, what, x))
}

/// A number when there is one, else an empty cell.
pub fn opt(x: Option<f64>, digits: usize) -> Cell {
    x.map_or(Cell::Empty, |v| num(v, digits))
}

/// Split a header "name [unit]" into its name and unit.
pub fn split_header(h: &str) -> (&str, Option<&str>) {
    match (h.rfind(" ["), h.ends_with(']')) {
        (Some(i), true) => (&h[..i], Some(&h[i + 2..h.len() - 1])),
        _ => (h, None),
    }
}

/// What every file of a run says about how it was made.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Metadata {
    /// caskdrop's version
    pub caskdrop_version: String,
    /// the command line
    pub command: String,
    /// where the deck came from (a file name, or the built-in example)
    pub deck: String,
    /// SHA-256 of the deck's text (hex; the main deck file only, not files it refers to)
    pub deck_sha256: String,
    /// the dynamic model and its options
    pub model: String,
    /// the units of the tables ("US customary" or "SI")
    pub units: String,
    /// when the run was made (UTC, ISO 8601), when known
    #[serde(skip_serializing_if = "Option::is_none")]
    pub date_utc: Option<String>,
}

impl Metadata {
    /// Metadata of a run on the deck text `deck_text` read from `deck`.
    pub fn new(
        deck: &str,
        deck_text: &str,
        command: &str,
        model: &str,
        units: UnitSystem,
    ) -> Metadata {
        Metadata {
            caskdrop_version: env!("CARGO_PKG_VERSION").to_string(),
            command: command.to_string(),
            deck: deck.to_string(),
            deck_sha256: sha256_hex(deck_text.as_bytes()),
            model: model.to_string(),
            units: units.to_string(),
            date_utc: None,
        }
    }

    /// The same with the date set to now.
    pub fn dated_now(mut self) -> Metadata {
        self.date_utc = Some(utc_now());
        self
    }

    /// One comment line for a CSV file.
    pub fn csv_line(&self) -> String {
        format!(
            "caskdrop {}; deck {} (sha256 {}); model {}; units {}{}",
            self.caskdrop_version,
            self.deck,
            short_hash(&self.deck_sha256),
            self.model,
            self.units,
            self.date_utc
                .as_ref()
                .map_or(String::new(), |d| format!("; {d}"))
        )
    }
}

/// The first 12 hex digits of a hash (enough to tell decks apart in a comment line).
pub fn short_hash(h: &str) -> &str {
    h.get(..12).unwrap_or(h)
}

/// SHA-256 of `bytes` as lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The current time, UTC, as "YYYY-MM-DDThh:mm:ssZ".
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    utc_string(secs)
}

/// Seconds since 1970-01-01T00:00:00Z as "YYYY-MM-DDThh:mm:ssZ" (proleptic Gregorian).
pub fn utc_string(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // civil from days (H. Hinnant's algorithm)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60
    )
}

/// A table of typed cells with a title, column headers (units in brackets, "F \[kip\]") and notes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// title line
    pub title: String,
    /// column headers, with units, e.g. "F \[kip\]"
    pub headers: Vec<String>,
    /// rows of cells
    pub rows: Vec<Vec<Cell>>,
    /// lines printed under the table (sources, flags, warnings)
    pub notes: Vec<String>,
    /// more members of the JSON document (e.g. the case list a "case" column refers to)
    pub json_extra: Vec<(String, Value)>,
}

impl Table {
    /// A new table with a title and headers.
    pub fn new(title: impl Into<String>, headers: &[&str]) -> Self {
        Table {
            title: title.into(),
            headers: headers.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
            notes: Vec::new(),
            json_extra: Vec::new(),
        }
    }

    /// A new table with owned headers.
    pub fn with_headers(title: impl Into<String>, headers: Vec<String>) -> Self {
        Table {
            title: title.into(),
            headers,
            rows: Vec::new(),
            notes: Vec::new(),
            json_extra: Vec::new(),
        }
    }

    /// Append a row.
    pub fn row(&mut self, cells: Vec<Cell>) {
        self.rows.push(cells);
    }

    /// Append a note.
    pub fn note(&mut self, n: impl Into<String>) {
        self.notes.push(n.into());
    }

    /// The index of the column with this header.
    pub fn column(&self, header: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == header)
    }

    /// Aligned text: numbers right-aligned, text left-aligned.
    pub fn to_text(&self) -> String {
        let ncol = self.headers.len();
        let mut width = vec![0usize; ncol];
        for (i, h) in self.headers.iter().enumerate() {
            width[i] = h.chars().count();
        }
        // a column is right-aligned when its cells are numbers (or it has a unit and no cell)
        let right: Vec<bool> = (0..ncol)
            .map(|i| {
                let mut any = split_header(&self.headers[i]).1.is_some();
                for r in &self.rows {
                    match r.get(i) {
                        Some(c) if c.is_number() => any = true,
                        Some(Cell::Empty) | None => {}
                        Some(_) => return false,
                    }
                }
                any
            })
            .collect();
        // an empty cell of a number column shows "-"
        let shown: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| {
                r.iter()
                    .enumerate()
                    .map(|(i, c)| match c {
                        Cell::Empty if right.get(i) == Some(&true) => "-".to_string(),
                        c => c.shown(),
                    })
                    .collect()
            })
            .collect();
        for r in &shown {
            for (i, c) in r.iter().enumerate().take(ncol) {
                width[i] = width[i].max(c.chars().count());
            }
        }
        let mut out = String::new();
        if !self.title.is_empty() {
            out.push_str(&self.title);
            out.push('\n');
        }
        let line = |cells: &[String], out: &mut String| {
            let mut parts = Vec::new();
            for (i, c) in cells.iter().enumerate().take(ncol) {
                let pad = width[i].saturating_sub(c.chars().count());
                if right[i] {
                    parts.push(format!("{}{}", " ".repeat(pad), c));
                } else {
                    parts.push(format!("{}{}", c, " ".repeat(pad)));
                }
            }
            out.push_str("  ");
            out.push_str(parts.join("  ").trim_end());
            out.push('\n');
        };
        line(&self.headers, &mut out);
        let rule: Vec<String> = width.iter().map(|w| "-".repeat(*w)).collect();
        line(&rule, &mut out);
        for r in &shown {
            line(r, &mut out);
        }
        for n in &self.notes {
            out.push_str("  ");
            out.push_str(n);
            out.push('\n');
        }
        out
    }

    /// CSV: `#` comment lines at the top (title, metadata, the first [`CSV_NOTES`] notes), one
    /// header line, then the rows: numbers bare, text quoted where needed, empty for no value.
    pub fn to_csv_with(&self, meta: Option<&Metadata>) -> String {
        let mut out = String::new();
        let mut comment = |n: &str| {
            if !n.is_empty() {
                out.push_str("# ");
                out.push_str(&n.replace(['\n', '\r'], " "));
                out.push('\n');
            }
        };
        comment(&self.title);
        if let Some(m) = meta {
            comment(&m.csv_line());
        }
        for n in self.notes.iter().take(CSV_NOTES) {
            comment(n);
        }
        if self.notes.len() > CSV_NOTES {
            comment(&format!(
                "({} more notes in the JSON file)",
                self.notes.len() - CSV_NOTES
            ));
        }
        let esc = |c: &str| {
            if c.contains([',', '"', '\n', '\r']) || c.starts_with('#') {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.to_string()
            }
        };
        out.push_str(
            &self
                .headers
                .iter()
                .map(|h| esc(h))
                .collect::<Vec<_>>()
                .join(","),
        );
        out.push('\n');
        for r in &self.rows {
            out.push_str(
                &r.iter()
                    .map(|c| match c {
                        Cell::Text(s) => esc(s),
                        other => other.csv(),
                    })
                    .collect::<Vec<_>>()
                    .join(","),
            );
            out.push('\n');
        }
        out
    }

    /// CSV without metadata.
    pub fn to_csv(&self) -> String {
        self.to_csv_with(None)
    }

    /// JSON: metadata (when given), title, the columns (header, name and unit), the rows as
    /// arrays in column order (numbers as numbers, `null` for no value), and the notes. In
    /// Python: `pandas.DataFrame(j["rows"], columns=[c["header"] for c in j["columns"]])`.
    pub fn to_json_with(&self, meta: Option<&Metadata>) -> Value {
        let columns: Vec<Value> = self
            .headers
            .iter()
            .map(|h| {
                let (name, unit) = split_header(h);
                json!({ "header": h, "name": name, "unit": unit })
            })
            .collect();
        let rows: Vec<Value> = self
            .rows
            .iter()
            .map(|r| Value::Array(r.iter().map(Cell::json).collect()))
            .collect();
        let mut doc = Map::new();
        if let Some(m) = meta {
            doc.insert(
                "metadata".into(),
                serde_json::to_value(m).unwrap_or(Value::Null),
            );
        }
        doc.insert("title".into(), json!(self.title));
        doc.insert("columns".into(), Value::Array(columns));
        doc.insert("rows".into(), Value::Array(rows));
        doc.insert("notes".into(), json!(self.notes));
        for (k, v) in &self.json_extra {
            doc.insert(k.clone(), v.clone());
        }
        Value::Object(doc)
    }

    /// [`Table::to_json_with`] as text: indented, or on one line for a table of more than 100
    /// rows (the envelope's every point).
    pub fn to_json_text(&self, meta: Option<&Metadata>) -> String {
        let v = self.to_json_with(meta);
        let s = if self.rows.len() > 100 {
            serde_json::to_string(&v)
        } else {
            serde_json::to_string_pretty(&v)
        };
        s.unwrap_or_else(|_| "null".into())
    }

    /// Markdown table (title as a bold line, notes under it).
    pub fn to_markdown(&self) -> String {
        let mut out = String::new();
        if !self.title.is_empty() {
            out.push_str(&format!("**{}**\n\n", self.title));
        }
        out.push_str(&format!("| {} |\n", self.headers.join(" | ")));
        out.push_str(&format!("|{}\n", "---|".repeat(self.headers.len())));
        for r in &self.rows {
            let cells: Vec<String> = r.iter().map(Cell::shown).collect();
            out.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
        for n in &self.notes {
            out.push_str(&format!("\n{n}\n"));
        }
        out
    }
}

/// Format a number with `digits` decimals ("-" when not finite, never "-0.00").
pub fn f(x: f64, digits: usize) -> String {
    Fmt::Fixed(digits).format(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_csv_json_markdown() {
        let mut t = Table::new("T", &["a [in]", "name", "ok"]);
        t.row(vec![num(1.5, 2), "x,y".into(), true.into()]);
        t.row(vec![Cell::Empty, "z".into(), false.into()]);
        t.note("note");
        let text = t.to_text();
        assert!(text.contains("a [in]"));
        assert!(text.contains("1.50"));
        let csv = t.to_csv();
        assert_eq!(
            csv,
            "# T\n# note\na [in],name,ok\n1.50,\"x,y\",true\n,z,false\n"
        );
        let j = t.to_json_with(None);
        assert_eq!(j["rows"][0][0], json!(1.5));
        assert_eq!(j["rows"][0][2], json!(true));
        assert_eq!(j["rows"][1][0], Value::Null);
        assert_eq!(j["columns"][0]["unit"], json!("in"));
        assert_eq!(j["columns"][1]["unit"], Value::Null);
        assert!(t.to_markdown().contains("| 1.50 | x,y | yes |"));
    }

    #[test]
    fn no_negative_zero() {
        assert_eq!(f(-0.0001, 3), "0.000");
        assert_eq!(f(-0.0, 1), "0.0");
        assert_eq!(f(-0.2, 1), "-0.2");
        assert_eq!(Fmt::Sci(2).format(-1.5e-3), "-1.50e-3");
        assert_eq!(num(-0.0004, 3).json(), json!(0.0));
    }

    #[test]
    fn significant_digits() {
        assert_eq!(Fmt::Sig(4).format(1816.947), "1817");
        assert_eq!(Fmt::Sig(4).format(0.012345), "0.01235");
        assert_eq!(Fmt::Sig(3).format(0.0), "0.00");
        assert_eq!(Fmt::Sig(4).format(25.06), "25.06");
    }

    #[test]
    fn csv_keeps_comments_short() {
        let mut t = Table::new("T", &["a"]);
        for i in 0..20 {
            t.note(format!("n{i}"));
        }
        let c = t.to_csv();
        assert_eq!(
            c.lines().filter(|l| l.starts_with('#')).count(),
            CSV_NOTES + 2
        );
        assert!(c
            .lines()
            .skip_while(|l| l.starts_with('#'))
            .all(|l| !l.starts_with('#')));
    }

    #[test]
    fn dates() {
        assert_eq!(utc_string(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_string(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_string(1_700_000_000), "2023-11-14T22:13:20Z");
    }

    #[test]
    fn sha256_known() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
