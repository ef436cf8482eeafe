//! Reports: tables (text, CSV, JSON, Markdown) of every stage's results.

pub mod drop;
pub mod fd;
pub mod table;

pub use table::Table;
