//! The flag names of the library's settings, added to the library's errors (in the manner of
//! ripgrep's `flags/`: the library names the quantity or setting, the CLI the flag that gave it).
//! Errors raised while clap parses a value already name the flag (`invalid value 'x' for
//! '--weights <WEIGHTS>': ...`); this module names it in errors found later, when the library
//! checks a value against the deck.

use caskdrop::commands::CommandError;
use caskdrop::commands::{Setting, ValidationError};
use caskdrop::DesignError;

/// The flag that gives a validation or calibration setting.
pub fn setting_flag(s: Setting) -> &'static str {
    match s {
        Setting::Fit => "--fit",
        Setting::Tie => "--tie",
        Setting::Weights => "--weights",
        Setting::AccelAt => "--accel-at",
        Setting::Starts => "starting factors (no flag: the library's default)",
        Setting::Folds => "--folds",
    }
}

/// One error of the chain, with the flag that gave the value when it is a setting's.
fn flagged(e: &(dyn std::error::Error + 'static)) -> String {
    let step = e
        .downcast_ref::<DesignError>()
        .or(match e.downcast_ref::<CommandError>() {
            Some(CommandError::Design(d)) => Some(d),
            _ => None,
        });
    if let Some(DesignError::Step { step, reason }) = step {
        return format!("--theta-step {step}: {reason}");
    }
    let validation =
        e.downcast_ref::<ValidationError>()
            .or(match e.downcast_ref::<CommandError>() {
                Some(CommandError::Validation(v)) => Some(v),
                _ => None,
            });
    if let Some(ValidationError::BadOption {
        setting,
        value,
        expected,
    }) = validation
    {
        return format!(
            "{} '{value}' ({setting}): {expected}",
            setting_flag(*setting)
        );
    }
    e.to_string()
}

/// The error's message as `{:#}` gives it (each cause after a colon), with flag names.
pub fn message(e: &anyhow::Error) -> String {
    e.chain().map(flagged).collect::<Vec<_>>().join(": ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_library_names_the_quantity_and_the_cli_its_flag() {
        let e = caskdrop::commands::check_step(7.0).unwrap_err();
        let lib = e.to_string();
        assert!(
            lib.starts_with("sweep step of the drop angle 7 deg"),
            "{lib}"
        );
        let cli = message(&anyhow::Error::new(e));
        assert!(cli.starts_with("--theta-step 7: 90 deg is not"), "{cli}");
        let e = "K".parse::<caskdrop::commands::TieSpec>().unwrap_err();
        assert!(!e.to_string().contains("--"), "{e}");
        let cli = message(&anyhow::Error::new(e));
        assert!(
            cli.starts_with("--tie 'K' (tie): expected FOLLOWER=LEADER"),
            "{cli}"
        );
    }
}
