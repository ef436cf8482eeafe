//! caskdrop: impact-limiter crush and 9 m drop prediction for radioactive-material transport
//! packages, by the interpenetration force-crush model of Singh, Soler and Bullard (HI-STAR 100,
//! AL-STAR limiters).
//!
//! Stages, each a module: [`units`] (quantities at the boundary, SI inside), `deck` (input),
//! `material` (honeycomb pressure-strain law), `geometry` (solids of revolution, height fields,
//! interpenetration areas), `crush` (static F-d curves, section 4), [`dynamics`] (section 6),
//! `testdata` (accelerograms), `design` (envelope over orientations and tolerances), `report`.
#![warn(missing_docs)]

pub mod dynamics;
pub mod plot;
pub mod testdata;
pub mod units;
