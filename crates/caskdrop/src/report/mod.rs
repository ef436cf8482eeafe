//! Reports: tables (text, CSV, JSON, Markdown) of every stage's results, the design study's SVG
//! plots and its self-contained HTML report.

pub mod drop;
pub mod fd;
pub mod html;
pub mod plots;
pub mod table;

pub use table::Table;
