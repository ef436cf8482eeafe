//! The drop-test results a validation compares with: for each case of the paper's Table 1
//! (section 6) the drop angle, the measured peak deceleration, crush and impact duration (scaled
//! to full size) and, when published, the paper's own predicted values.

use super::ValidationError;
use serde::{Deserialize, Serialize};

/// The built-in tests file: a copy of `shared/benchmarks/histar100/table1.json` (the paper's
/// Table 1), with its `source` line.
pub const TABLE1_JSON: &str = include_str!("../../../../data/table1.json");

/// Name under which the built-in tests file is reported.
pub const TABLE1_NAME: &str = "built-in data/table1.json";

/// Scale of the test article when the file does not say (the paper's quarter-scale tests).
pub const DEFAULT_TEST_SCALE: f64 = 0.25;

/// One or several readings of a measured quantity (the paper quotes two durations, "61/45.2",
/// for its CG-over-corner test).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Readings {
    /// a single value
    One(f64),
    /// several readings of the same quantity
    Many(Vec<f64>),
}

impl Readings {
    /// The readings as a list.
    pub fn values(&self) -> Vec<f64> {
        match self {
            Readings::One(x) => vec![*x],
            Readings::Many(v) => v.clone(),
        }
    }
}

/// Peak deceleration (g), crush (in) and impact duration (ms), full size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Quantities {
    /// peak rigid-body deceleration, g
    pub decel_g: f64,
    /// crush, in
    pub crush_in: f64,
    /// impact duration, ms (one or several readings)
    pub duration_ms: Readings,
}

/// One drop test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TestCase {
    /// id as in Table 1: A (end), B (CG-over-corner), C (side), D1 / D2 (slapdown primary /
    /// secondary)
    pub id: String,
    /// description
    pub name: String,
    /// drop angle of the package axis with the target, deg
    pub theta_deg: f64,
    /// the paper's predicted values, if published
    #[serde(default)]
    pub predicted: Option<Quantities>,
    /// the measured values
    pub measured: Quantities,
    /// available crush quoted by the paper, in
    #[serde(default)]
    pub max_available_crush_in: Option<f64>,
    /// which crush was measured ("external interface" for CG-over-corner); total when absent
    #[serde(default)]
    pub crush_measured_at: Option<String>,
}

impl TestCase {
    /// True when only the external-interface crush was measured.
    pub fn external_crush(&self) -> bool {
        self.crush_measured_at
            .as_deref()
            .is_some_and(|s| s.to_ascii_lowercase().contains("external"))
    }
}

/// A tests file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TestsFile {
    /// where the numbers come from
    pub source: String,
    /// units of the quantities: must be g, in, ms when given
    #[serde(default)]
    pub units: Option<serde_json::Value>,
    /// remarks
    #[serde(default)]
    pub notes: Vec<String>,
    /// scale of the test article (default 0.25)
    #[serde(default)]
    pub scale: Option<f64>,
    /// the tests
    pub cases: Vec<TestCase>,
    /// the file's name, for messages (not part of the JSON)
    #[serde(skip)]
    pub file: String,
}

/// What kind of drop a Table 1 case is, from its id.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseKind {
    /// A: end drop (90 deg), single impact
    End,
    /// B: CG-over-corner, single impact at the deck's CG-over-corner angle
    CgOverCorner,
    /// C: side drop (0 deg), both limiters together
    Side,
    /// D1: slapdown, primary impact
    SlapdownPrimary,
    /// D2: slapdown, secondary impact
    SlapdownSecondary,
}

impl CaseKind {
    /// The kind of case `id` (A, B, C, D1, D2), None for other ids.
    pub fn of_id(id: &str) -> Option<CaseKind> {
        Some(match id {
            "A" => CaseKind::End,
            "B" => CaseKind::CgOverCorner,
            "C" => CaseKind::Side,
            "D1" => CaseKind::SlapdownPrimary,
            "D2" => CaseKind::SlapdownSecondary,
            _ => return None,
        })
    }
    /// Short description.
    pub fn describe(self) -> &'static str {
        match self {
            CaseKind::End => "end drop, 90 deg",
            CaseKind::CgOverCorner => "CG-over-corner",
            CaseKind::Side => "side drop, 0 deg",
            CaseKind::SlapdownPrimary => "slapdown, primary impact",
            CaseKind::SlapdownSecondary => "slapdown, secondary impact",
        }
    }
}

/// The ids of the paper's Table 1, in order.
pub const TABLE1_IDS: [&str; 5] = ["A", "B", "C", "D1", "D2"];

impl TestsFile {
    /// Parse a tests file from JSON text; `file` names it in errors. Checks that every value is
    /// finite and positive, the ids are unique Table 1 ids, and the units (if given) are g, in, ms.
    pub fn parse(text: &str, file: &str) -> Result<TestsFile, ValidationError> {
        let err = |message: String| ValidationError::TestsFile {
            file: file.to_string(),
            message,
        };
        let mut t: TestsFile = serde_json::from_str(text).map_err(|e| err(e.to_string()))?;
        t.file = file.to_string();
        if let Some(u) = &t.units {
            for (k, want) in [("deceleration", "g"), ("crush", "in"), ("duration", "ms")] {
                if let Some(v) = u.get(k) {
                    if v.as_str() != Some(want) {
                        return Err(err(format!(
                            "units.{k} = {v}: only \"{want}\" is supported"
                        )));
                    }
                }
            }
        }
        if let Some(s) = t.scale {
            if !(s.is_finite() && s > 0.0) {
                return Err(err(format!("scale = {s}: expected a positive number")));
            }
        }
        let mut seen = std::collections::BTreeSet::new();
        for c in &t.cases {
            if CaseKind::of_id(&c.id).is_none() {
                return Err(err(format!(
                    "case id '{}' is not one of Table 1's ids {}",
                    c.id,
                    TABLE1_IDS.join(", ")
                )));
            }
            if !seen.insert(c.id.clone()) {
                return Err(err(format!("case {} appears twice", c.id)));
            }
            if !(c.theta_deg.is_finite() && (0.0..=90.0).contains(&c.theta_deg)) {
                return Err(err(format!(
                    "case {}: theta_deg = {}: expected 0..90",
                    c.id, c.theta_deg
                )));
            }
            let m = &c.measured;
            let mut vals = vec![m.decel_g, m.crush_in];
            vals.extend(m.duration_ms.values());
            if m.duration_ms.values().is_empty()
                || vals.iter().any(|v| !(v.is_finite() && *v > 0.0))
            {
                return Err(err(format!(
                    "case {}: measured values must be positive numbers",
                    c.id
                )));
            }
        }
        Ok(t)
    }

    /// The built-in Table 1 ([`TABLE1_JSON`]).
    pub fn builtin() -> Result<TestsFile, ValidationError> {
        TestsFile::parse(TABLE1_JSON, TABLE1_NAME)
    }

    /// Read and parse a tests file.
    pub fn load(path: &std::path::Path) -> Result<TestsFile, ValidationError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ValidationError::TestsFile {
            file: name.clone(),
            message: format!("cannot read the file: {e}"),
        })?;
        TestsFile::parse(&text, &name)
    }

    /// Scale of the test article (the file's `scale`, else 0.25).
    pub fn test_scale(&self) -> f64 {
        self.scale.unwrap_or(DEFAULT_TEST_SCALE)
    }

    /// The case with id `id`, or a [`ValidationError::MissingCase`] naming the expected ids.
    pub fn case(&self, id: &str, expected: &[&str]) -> Result<&TestCase, ValidationError> {
        self.cases
            .iter()
            .find(|c| c.id == id)
            .ok_or_else(|| ValidationError::MissingCase {
                file: self.file.clone(),
                id: id.to_string(),
                what: CaseKind::of_id(id)
                    .map_or("unknown", |k| k.describe())
                    .to_string(),
                expected: expected.join(", "),
            })
    }
}
