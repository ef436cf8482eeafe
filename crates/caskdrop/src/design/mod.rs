//! Design study (paper section 2, step 6: "evaluate the effects of tolerances on crush
//! properties and on package weight, and confirm the adequacy of the full-scale impact limiter
//! design"): the envelope of drops over the angle and the tolerance cases, the governing case per
//! criterion and the verdict against the deck's acceptance (objectives i and iii), the
//! attachment demand (objective ii) and a Monte Carlo study.
//!
//! ```no_run
//! use caskdrop::design::{DesignSpec, Study};
//! let p = caskdrop::deck::builtin_example().unwrap();
//! let study = Study::new(&p, &DesignSpec::default(), 1.0, Default::default()).unwrap();
//! let env = study.envelope(&|_| {});
//! println!("pass: {}", env.verdict.pass);
//! ```

mod attachment;
mod cases;
mod key_results;
mod monte_carlo;
mod problems;
mod rng;
mod spec;
mod study;
mod verdict;

pub use attachment::{attachment_demand, AttachmentDemand};
pub use cases::{apply_case, celsius, nominal_case, tolerance_cases, zone_names, ToleranceCase};
pub use key_results::{attachment_of, governing_runs, key_curves, GoverningRun, KeyCurves};
pub use monte_carlo::{McResult, McSample, Stats};
pub use problems::{causes, short_number, Cause};
pub use rng::CounterRng;
pub use spec::{DesignSpec, Distribution, MonteCarloSpec, ZoneCoupling, ZoneFactors};
pub use study::{
    check_step, check_study, Criterion, DesignPoint, Envelope, Governing, ImpactResult, Study,
    SweepAngle,
};
pub use verdict::{design_verdict, DesignVerdict, Status};

use crate::crush::CrushError;
use crate::pipeline::DropError;

/// Why a design study cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// the sweep step of the drop angle is unusable (the CLI names its flag: the library names
    /// the quantity)
    #[error("sweep step of the drop angle {step} deg: {reason}")]
    Step {
        /// the step, deg
        step: f64,
        /// what is wrong
        reason: String,
    },
    /// a tolerance case makes a crush strength zero or negative
    #[error("tolerance case {case}: the crush strength of zone {zone} would be {value} Pa; every factor (zone factor x temperature factor) must keep it positive")]
    NonPositiveStrength {
        /// the case
        case: String,
        /// the zone
        zone: String,
        /// the resulting strength, Pa
        value: f64,
    },
    /// the study's declaration is inconsistent
    #[error("{0}")]
    Spec(String),
    /// the static model failed
    #[error(transparent)]
    Crush(#[from] CrushError),
    /// a drop failed
    #[error(transparent)]
    Drop(#[from] DropError),
}

/// The attachment demand at each governing case of an envelope (running those drops for their
/// time histories, [`governing_runs`]): (index of the point in [`Envelope::points`], demands of
/// both limiters), each point once.
pub fn governing_attachment(
    s: &Study,
    e: &Envelope,
) -> Result<Vec<(usize, Vec<AttachmentDemand>)>, DesignError> {
    Ok(attachment_of(&governing_runs(s, e)?))
}
