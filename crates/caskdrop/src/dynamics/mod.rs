//! Drop dynamics (paper section 6): single impact, the paper's three-step slapdown model and a
//! general planar rigid-body model, driven by [`LimiterModel`]s.

mod limiter_model;

pub use limiter_model::LimiterModel;
