//! Reports: tables (text, CSV, JSON, Markdown) of every stage's results and of the commands'
//! outputs ([`crate::commands`]), the SVG plots and the design study's self-contained HTML
//! report. A renderer takes results and never simulates (`tests/architecture.rs`).

pub mod accel;
pub mod calibration;
pub mod compare;
pub mod design;
pub mod drop;
pub mod fd;
pub mod html;
pub mod plots;
pub mod size;
pub mod validation;

/// The tables of typed cells every stage fills, in [`crate::table`] (a top-level module, so that
/// the stages that build tables need not import `report`, which renders their results).
pub use crate::table;
pub use crate::table::Table;

/// A number for running text: at most three decimals, trailing zeros dropped (1, 0.562, 54.256).
pub fn plot_number(x: f64) -> String {
    crate::design::short_number(x)
}

/// The model and its options as text: "planar model, friction none", "paper model (spin
/// carried into step 2)".
pub fn model_text(m: &crate::dynamics::Model) -> String {
    match m {
        crate::dynamics::Model::Planar { friction } => {
            format!("planar model, friction {}", friction_text(*friction))
        }
        crate::dynamics::Model::Paper { carry_spin: true } => {
            "paper model (spin carried into step 2)".into()
        }
        crate::dynamics::Model::Paper { carry_spin: false } => "paper model".into(),
    }
}

/// Friction as text: none, stick, mu=0.3.
pub fn friction_text(f: crate::dynamics::Friction) -> String {
    match f {
        crate::dynamics::Friction::None => "none".into(),
        crate::dynamics::Friction::Stick => "stick".into(),
        crate::dynamics::Friction::Coulomb(mu) => format!("mu={mu}"),
    }
}
