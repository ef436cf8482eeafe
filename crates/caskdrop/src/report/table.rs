//! Plain tables: aligned text for the terminal, CSV and JSON for files.

use serde::Serialize;

/// A table of strings with a title, column headers (units included) and notes.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Table {
    /// title line
    pub title: String,
    /// column headers, with units, e.g. "F [kip]"
    pub headers: Vec<String>,
    /// rows of cells
    pub rows: Vec<Vec<String>>,
    /// lines printed under the table (sources, flags, warnings)
    pub notes: Vec<String>,
}

impl Table {
    /// A new table with a title and headers.
    pub fn new(title: impl Into<String>, headers: &[&str]) -> Self {
        Table {
            title: title.into(),
            headers: headers.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Append a row.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// Append a note.
    pub fn note(&mut self, n: impl Into<String>) {
        self.notes.push(n.into());
    }

    /// Aligned text: numbers right-aligned, text left-aligned.
    pub fn to_text(&self) -> String {
        let ncol = self.headers.len();
        let mut width = vec![0usize; ncol];
        for (i, h) in self.headers.iter().enumerate() {
            width[i] = h.chars().count();
        }
        for r in &self.rows {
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
                let numeric = c
                    .trim_start_matches(['-', '+'])
                    .chars()
                    .next()
                    .is_some_and(|ch| ch.is_ascii_digit());
                let pad = width[i].saturating_sub(c.chars().count());
                if numeric {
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
        for r in &self.rows {
            line(r, &mut out);
        }
        for n in &self.notes {
            out.push_str("  ");
            out.push_str(n);
            out.push('\n');
        }
        out
    }

    /// CSV: a header row then the rows; notes as leading `#` comment lines.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        for n in std::iter::once(&self.title).chain(self.notes.iter()) {
            if !n.is_empty() {
                out.push_str("# ");
                out.push_str(n);
                out.push('\n');
            }
        }
        let esc = |c: &String| {
            if c.contains([',', '"', '\n']) {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        };
        out.push_str(&self.headers.iter().map(esc).collect::<Vec<_>>().join(","));
        out.push('\n');
        for r in &self.rows {
            out.push_str(&r.iter().map(esc).collect::<Vec<_>>().join(","));
            out.push('\n');
        }
        out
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
            out.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        for n in &self.notes {
            out.push_str(&format!("\n{n}\n"));
        }
        out
    }
}

/// Format a number with `digits` decimals.
pub fn f(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "-".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_csv_markdown() {
        let mut t = Table::new("T", &["a [in]", "name"]);
        t.row(vec!["1.50".into(), "x,y".into()]);
        t.note("note");
        let text = t.to_text();
        assert!(text.contains("a [in]"));
        assert!(text.contains("1.50"));
        let csv = t.to_csv();
        assert!(csv.starts_with("# T\n# note\na [in],name\n1.50,\"x,y\"\n"));
        assert!(t.to_markdown().contains("| 1.50 | x,y |"));
    }
}
