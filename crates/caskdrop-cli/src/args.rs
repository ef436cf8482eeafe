//! Parsers of the numeric options, used as clap `value_parser`s: every value is checked (finite,
//! in range) when the command line is read, and clap's error names the flag and the value
//! (`invalid value '0' for '--every <EVERY>': ...`, exit code 2).

use caskdrop::commands::check_step;
use caskdrop::{parse_quantity, DesignError, Quantity, G0};

/// Largest `fd --steps` (the F-d curve at 100,000 increments takes seconds).
pub const MAX_STEPS: usize = 100_000;
/// Largest `--samples` (a million Monte Carlo drops take about six minutes on two cores).
pub const MAX_SAMPLES: usize = 1_000_000;
/// Replica scales accepted (model / full size): the library's.
pub use caskdrop::commands::SCALE_RANGE;

fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{s} is not a finite number"))
    }
}

fn count(s: &str, lo: usize, hi: usize) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => Err(format!("expected a whole number from {lo} to {hi}")),
    }
}

/// A drop angle, deg, in [0, 90].
pub fn theta(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (0.0..=90.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "theta = {s} deg is outside [0, 90] deg (0 = side drop, 90 = end drop)"
        ))
    }
}

/// A replica scale in [`SCALE_RANGE`]: `0.25` or, where `ratio`, `1/4`.
fn scale_of(s: &str, ratio: bool) -> Result<f64, String> {
    let v = match s.split_once('/') {
        Some((a, b)) if ratio => number(a)? / number(b)?,
        _ => number(s)?,
    };
    let (lo, hi) = SCALE_RANGE;
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "scale {s}: expected a number in [{lo}, {hi}] (model / full size, e.g. 0.25 for \
             quarter scale)"
        ))
    }
}

/// `--scale` of check, fd and drop: a number.
pub fn scale(s: &str) -> Result<f64, String> {
    scale_of(s, false)
}

/// `--scale` of accel and compare: `0.25` or `1/4`.
pub fn scale_ratio(s: &str) -> Result<f64, String> {
    scale_of(s, true)
}

/// `fd --steps`: crush increments, 2 to [`MAX_STEPS`].
pub fn steps(s: &str) -> Result<usize, String> {
    count(s, 2, MAX_STEPS)
}

/// `fd --every`: print every n-th point, 1 to [`MAX_STEPS`].
pub fn every(s: &str) -> Result<usize, String> {
    count(s, 1, MAX_STEPS)
}

/// `--samples`: Monte Carlo drops, 1 to [`MAX_SAMPLES`].
pub fn samples(s: &str) -> Result<usize, String> {
    count(s, 1, MAX_SAMPLES)
}

/// `--theta-step`: a number, then the library's check ([`check_step`]: in [0.01, 90] deg and
/// dividing 90 deg; otherwise the nearest steps that do).
pub fn theta_step(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    match check_step(v) {
        Ok(_) => Ok(v),
        Err(DesignError::Step { reason, .. }) => Err(reason),
        Err(e) => Err(e.to_string()),
    }
}

fn quantity(
    s: &str,
    q: Quantity,
    what: &str,
    lo: f64,
    hi: f64,
    shown: &str,
) -> Result<f64, String> {
    let v = parse_quantity(s, q).map_err(|e| e.to_string())?;
    if v.is_finite() && v > lo && v <= hi {
        Ok(v)
    } else {
        Err(format!("expected a {what} in {shown}"))
    }
}

/// `--height`: a drop height with its unit, over 0 and at most 1000 m.
pub fn height(s: &str) -> Result<f64, String> {
    quantity(s, Quantity::Length, "height", 0.0, 1000.0, "(0, 1000 m]")
}

/// `--limit`: a deceleration with its unit, over 0 and at most 10,000 g.
pub fn limit(s: &str) -> Result<f64, String> {
    quantity(
        s,
        Quantity::Acceleration,
        "deceleration",
        0.0,
        1e4 * G0,
        "(0, 10000 g]",
    )
}

/// `--position NAME=POSITION`: a sensor's axial position from the CG, within 1000 m.
pub fn position(s: &str) -> Result<(String, f64), String> {
    let (name, val) = s
        .split_once('=')
        .ok_or_else(|| "expected NAME=POSITION, e.g. A1=\"+60 in\"".to_string())?;
    let v = val.trim();
    let x = parse_quantity(v.strip_prefix('+').unwrap_or(v), Quantity::Length)
        .map_err(|e| e.to_string())?;
    if !(x.is_finite() && x.abs() <= 1000.0) {
        return Err("expected a position within 1000 m of the CG".into());
    }
    Ok((name.trim().to_string(), x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_that_do_not_divide_90_get_short_neighbours() {
        let e = theta_step("7").unwrap_err();
        assert!(e.contains("use e.g. 6 or 7.5 deg"), "{e}");
        assert_eq!(theta_step("2.5"), Ok(2.5));
        assert!(theta_step("0.005").is_err());
        assert!(theta_step("nan").is_err());
    }

    #[test]
    fn bounds() {
        assert!(every("0").is_err());
        assert!(steps("18446744073709551615").is_err());
        assert_eq!(steps("400"), Ok(400));
        assert!(samples("1000000000").is_err());
        assert!(scale("inf").is_err());
        assert_eq!(scale_ratio("1/4"), Ok(0.25));
        assert!(scale_ratio("1/0").is_err());
        assert!(theta("-0.5").is_err());
        assert!(theta("90").is_ok());
    }
}
