//! caskdrop: impact-limiter crush and 9 m drop prediction for radioactive-material transport
//! packages, by the interpenetration force-crush model of Singh, Soler and Bullard (HI-STAR 100,
//! AL-STAR limiters).
//!
//! Stages, each a module, data flowing one way:
//! [`units`] (quantities at the boundary, SI inside) -> [`deck`] (input) -> [`package`] (checked
//! package, SI) -> [`material`] (honeycomb pressure-strain law, section 3) and [`geometry`]
//! (solids of revolution, interpenetration areas) -> [`crush`] (static F-d curves, section 4) ->
//! [`dynamics`] (drops, section 6); [`testdata`] (accelerograms: filters, metrics, comparison);
//! [`report`] and [`plot`] (tables and SVG plots).
//!
//! ```
//! let package = caskdrop::deck::builtin_example().unwrap();
//! let theta = caskdrop::crush::drop_angle(90.0).unwrap();
//! let curve = caskdrop::crush::CrushCurve::compute(
//!     &package.limiters[0].geometry,
//!     &package.materials,
//!     theta,
//!     caskdrop::crush::CrushSettings::default(),
//! )
//! .unwrap();
//! assert!((curve.available / caskdrop::units::INCH - 17.659).abs() < 1e-3);
//! ```
#![warn(missing_docs)]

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
pub mod testdata;
pub mod units;
pub mod validation;
