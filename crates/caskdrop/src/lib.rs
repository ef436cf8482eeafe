//! caskdrop: impact-limiter crush and 9 m drop prediction for radioactive-material transport
//! packages, by the interpenetration force-crush model of Singh, Soler and Bullard (HI-STAR 100,
//! AL-STAR limiters).
//!
//! The front door is [`commands`]: one function per subcommand of the CLI (`check`, `fd`,
//! `drop`, `accel`, `compare`, `validate` and `cross_validate`, `calibrate`, `design`, `size`,
//! `report`), from a typed spec to a typed output that carries what a renderer needs, computed
//! once; [`report`] renders outputs (text tables, CSV/JSON, SVG, HTML) and never simulates. The
//! core types, outputs and errors are re-exported here.
//!
//! Stages, each a module, data flowing one way (no import cycle: `tests/architecture.rs`):
//! [`units`] (quantities at the boundary, SI inside; the unit systems and precision rule of
//! every output) -> [`deck`] (input) -> [`package`] (checked package, SI) -> [`material`]
//! (the crush material's laws: pressure-strain, section 3; off-axis; rate multiplier, section
//! 6) and [`geometry`] (solids of revolution, zones, interpenetration areas; no material) ->
//! [`crush`] (static F-d curves, section 4) -> [`dynamics`] (drops, section 6), driven by
//! [`pipeline`] (tables of curves, the rigid body, one drop) -> [`design`] (tolerance cases,
//! the envelope over the angle, governing cases and their drops, problems by cause, attachment
//! demand, the verdict by criterion, Monte Carlo) and [`validation`] (Table 1, calibration);
//! [`accelerogram`] (drop-test accelerograms: import, filters, metrics, synthetic records,
//! comparison with a prediction); [`table`] (tables of typed cells as text, CSV, JSON and
//! Markdown), [`report`] (the renderers; the HTML report) and [`plot`] (SVG line plots).
//!
//! ```
//! use caskdrop::{commands, DeckSource, FdSpec, End};
//! let out = commands::fd(&FdSpec {
//!     deck: DeckSource::Builtin,
//!     theta_deg: 90.0,
//!     scale: 1.0,
//!     limiter: End::Top,
//!     steps: 400,
//! })
//! .unwrap();
//! assert!((out.curve.available / caskdrop::units::INCH - 17.659).abs() < 1e-3);
//! ```
#![warn(missing_docs)]

pub mod accelerogram;
pub mod commands;
pub mod crush;
pub mod deck;
pub mod design;
pub mod dynamics;
pub mod geometry;
pub mod material;
pub mod package;
pub mod pipeline;
pub mod plot;
pub mod report;
pub mod sizing;
pub mod table;
pub mod units;
pub mod validation;

// the commands, their specs and outputs
pub use commands::{
    AccelOutput, AccelSpec, CalibrateOutput, CalibrateSpec, CheckOutput, CheckSpec, CommandError,
    CompareOutput, CompareSpec, CrossOutput, CrossSpec, DeckHeader, DeckSource, DesignOutput,
    DesignRun, DropOutput, DropSpec, FdOutput, FdSpec, ReportOutput, ReportRun, SizeOutput,
    SizeSpec, TestsSource, ValidateOutput, ValidateSpec,
};
pub use report::html::{Report, ReportError};
// the core types
pub use commands::Deck;
pub use crush::CrushCurve;
pub use deck::DeckError;
pub use design::{DesignError, DesignSpec, DesignVerdict, Envelope, McResult, Study};
pub use dynamics::{Friction, Model, Response};
pub use package::{End, Package};
pub use pipeline::{DropError, DropOptions, FrictionSpec};
pub use table::Table;
pub use units::{parse_quantity, Quantity, UnitSystem, G0};
pub use validation::ValidationError;
pub use validation::ValidationReport;
