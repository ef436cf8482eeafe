//! `[design]`: the design study a deck declares (tolerance factors, temperatures, zone
//! coupling, Monte Carlo distributions), see [`crate::design::DesignSpec`].

use super::range::TEMPERATURE;
use super::raw::{F, S};
use super::{a_type, read_deck_file, toml_error, Ctx, DeckError, HISTAR100_NAME, HISTAR100_TOML};
use crate::design::{DesignSpec, Distribution, ZoneCoupling, ZoneFactors};
use crate::units::{parse_quantity, Quantity};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use toml::Spanned;

/// The `[design]` table alone (the rest of the deck is read by [`parse_deck`](super::parse_deck)).
#[derive(Debug, Deserialize)]
struct RawDesignDeck {
    design: Option<Spanned<RawDesign>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDesign {
    crush_factors: Option<Spanned<Vec<F>>>,
    weight_factors: Option<Spanned<Vec<F>>>,
    temperatures: Option<Spanned<Vec<S>>>,
    ambient: Option<S>,
    zones: Option<S>,
    #[serde(default)]
    zone_factors: BTreeMap<String, Spanned<Vec<F>>>,
    monte_carlo: Option<Spanned<RawMonteCarlo>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMonteCarlo {
    crush: Option<Spanned<RawDist>>,
    weight: Option<Spanned<RawDist>>,
    theta: Option<Spanned<RawDist>>,
}

/// A distribution as written: plain numbers for factors, strings with units for angles.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDist {
    dist: S,
    value: Option<Spanned<toml::Value>>,
    mean: Option<Spanned<toml::Value>>,
    sd: Option<Spanned<toml::Value>>,
    min: Option<Spanned<toml::Value>>,
    max: Option<Spanned<toml::Value>>,
}

/// The design study declared in a deck's optional `[design]` table (defaults where absent, see
/// [`crate::design::DesignSpec`]). Errors name the line and column of the offending key like
/// [`parse_deck`](super::parse_deck)'s. [`parse_deck`](super::parse_deck) reads the table too, and also checks that the zones of
/// `zone_factors` exist.
pub fn parse_design(src: &str, file: &str) -> Result<crate::design::DesignSpec, DeckError> {
    let ctx = Ctx {
        file: file.to_string(),
        src,
        dir: None,
    };
    design_spec(&ctx).map(|(spec, _)| spec)
}

/// The `[design]` table, and where each `zone_factors` list is (zone name, offset).
pub(super) fn design_spec(ctx: &Ctx) -> Result<(DesignSpec, Vec<(String, usize)>), DeckError> {
    let raw: RawDesignDeck = toml::from_str(ctx.src).map_err(|e| toml_error(ctx, &e))?;
    let mut spec = DesignSpec::default();
    let Some(d) = raw.design else {
        return Ok((spec, Vec::new()));
    };
    let table_at = d.span().start;
    let d = d.into_inner();
    if let Some(v) = &d.crush_factors {
        spec.crush_factors = factors(ctx, v, "design.crush_factors")?;
    }
    if let Some(v) = &d.weight_factors {
        spec.weight_factors = factors(ctx, v, "design.weight_factors")?;
    }
    if let Some(ts) = &d.temperatures {
        spec.temperatures = temperatures(ctx, ts)?;
    }
    if let Some(a) = &d.ambient {
        spec.ambient = ctx.q_in(a, Quantity::Temperature, &TEMPERATURE, "design.ambient")?;
    }
    if let Some(z) = &d.zones {
        spec.coupling = coupling(ctx, z)?;
    }
    let zone_at = zone_factors(ctx, &d.zone_factors, &mut spec)?;
    if let Some(mc) = &d.monte_carlo {
        monte_carlo(ctx, mc.get_ref(), &mut spec)?;
    }
    // every check of DesignSpec::validate is made above at its key; this is a backstop
    spec.validate()
        .map_err(|e| ctx.err(table_at, "design", None, e.to_string()))?;
    Ok((spec, zone_at))
}

/// A list of factors on a nominal value (`field`, e.g. `design.crush_factors`): not empty, each
/// in (0, 100).
fn factors(ctx: &Ctx, v: &Spanned<Vec<F>>, field: &str) -> Result<Vec<f64>, DeckError> {
    if v.get_ref().is_empty() {
        return Err(ctx.err(
            v.span().start,
            field,
            None,
            "the list is empty; expected factors such as [0.9, 1.0, 1.1]",
        ));
    }
    v.get_ref()
        .iter()
        .enumerate()
        .map(|(i, x)| {
            ctx.num(
                x,
                0.0,
                100.0,
                false,
                &format!("{field}[{i}]"),
                "a positive factor on the nominal value (1 = nominal)",
            )
        })
        .collect()
}

/// `design.temperatures`: the service temperatures (K), not empty.
fn temperatures(ctx: &Ctx, ts: &Spanned<Vec<S>>) -> Result<Vec<f64>, DeckError> {
    if ts.get_ref().is_empty() {
        return Err(ctx.err(
            ts.span().start,
            "design.temperatures",
            None,
            "the list is empty; expected temperatures such as [\"-29 C\", \"21 C\", \"38 C\"]",
        ));
    }
    ts.get_ref()
        .iter()
        .enumerate()
        .map(|(i, t)| {
            ctx.q_in(
                t,
                Quantity::Temperature,
                &TEMPERATURE,
                &format!("design.temperatures[{i}]"),
            )
        })
        .collect()
}

/// `design.zones = "together" | "independent"`: how the zone factors combine.
fn coupling(ctx: &Ctx, z: &S) -> Result<ZoneCoupling, DeckError> {
    match z.get_ref().as_str() {
        "together" => Ok(ZoneCoupling::Together),
        "independent" => Ok(ZoneCoupling::Independent),
        other => Err(ctx.err(
            z.span().start,
            "design.zones",
            Some(format!("\"{other}\"")),
            "expected \"together\" (zones soft or stiff together) or \"independent\" (every combination)",
        )),
    }
}

/// `design.zone_factors.NAME`: each zone's own factors, into `spec` (with zones "together", as
/// many as `crush_factors`); where each list is (zone name, offset), for the check that the
/// zone exists.
fn zone_factors(
    ctx: &Ctx,
    raw: &BTreeMap<String, Spanned<Vec<F>>>,
    spec: &mut DesignSpec,
) -> Result<Vec<(String, usize)>, DeckError> {
    let mut zone_at = Vec::new();
    for (name, v) in raw {
        let field = format!("design.zone_factors.{name}");
        let fs = factors(ctx, v, &field)?;
        if spec.coupling == ZoneCoupling::Together && fs.len() != spec.crush_factors.len() {
            return Err(ctx.err(
                v.span().start,
                &field,
                None,
                format!(
                    "{} factors, but crush_factors has {}; with zones = \"together\" every list must have the same length (or use zones = \"independent\")",
                    fs.len(),
                    spec.crush_factors.len()
                ),
            ));
        }
        zone_at.push((name.clone(), v.span().start));
        spec.zone_factors.push(ZoneFactors {
            zone: name.clone(),
            factors: fs,
        });
    }
    Ok(zone_at)
}

/// `[design.monte_carlo]`: the distributions of the crush and weight factors and of the drop
/// angle, into `spec`.
fn monte_carlo(ctx: &Ctx, m: &RawMonteCarlo, spec: &mut DesignSpec) -> Result<(), DeckError> {
    if let Some(x) = &m.crush {
        spec.monte_carlo.crush = dist(ctx, x, "design.monte_carlo.crush", None)?;
    }
    if let Some(x) = &m.weight {
        spec.monte_carlo.weight = dist(ctx, x, "design.monte_carlo.weight", None)?;
    }
    if let Some(x) = &m.theta {
        spec.monte_carlo.theta_deg =
            dist(ctx, x, "design.monte_carlo.theta", Some(Quantity::Angle))?;
    }
    Ok(())
}

/// A distribution: { dist = "normal", mean, sd, min, max }, { dist = "uniform", min, max } or
/// { dist = "fixed", value }; numbers (factors, which must stay positive), or for `q` quantities
/// with units (angles in deg, which must stay within [0, 90] deg). Each error is at the key
/// that is wrong.
fn dist(
    ctx: &Ctx,
    x: &Spanned<RawDist>,
    field: &str,
    q: Option<Quantity>,
) -> Result<Distribution, DeckError> {
    let reader = DistReader {
        ctx,
        r: x.get_ref(),
        at: x.span().start,
        field,
        q,
    };
    let d = reader.distribution()?;
    reader.check_draws(&d)?;
    d.validate(field)
        .map_err(|e| ctx.err(reader.at, field, None, e.to_string()))?;
    Ok(d)
}

/// A distribution table being read: the table as written, where it starts, its field (e.g.
/// `design.monte_carlo.crush`) and the quantity of its values (None: plain factors).
struct DistReader<'a> {
    ctx: &'a Ctx<'a>,
    r: &'a RawDist,
    at: usize,
    field: &'a str,
    q: Option<Quantity>,
}

impl DistReader<'_> {
    /// What a value of the distribution is, for the messages.
    fn expected(&self) -> String {
        match self.q {
            Some(q) => q.expected().to_string(),
            None => "a plain number (a factor, 1 = nominal)".to_string(),
        }
    }

    /// Key `n`'s value, when written: a plain number for factors, a quantity with its unit
    /// (angles in deg) otherwise; finite.
    fn val(&self, v: &Option<Spanned<toml::Value>>, n: &str) -> Result<Option<f64>, DeckError> {
        let (ctx, field, q) = (self.ctx, self.field, self.q);
        let expected = self.expected();
        let f = format!("{field}.{n}");
        let Some(v) = v else { return Ok(None) };
        let shown = ctx.text(v.span());
        let x = match (v.get_ref(), q) {
            (toml::Value::Float(a), None) => *a,
            (toml::Value::Integer(a), None) => *a as f64,
            (toml::Value::String(s), Some(q)) => {
                let si = parse_quantity(s, q)
                    .map_err(|e| ctx.err(v.span().start, &f, shown.clone(), e.to_string()))?;
                if q == Quantity::Angle {
                    si.to_degrees()
                } else {
                    si
                }
            }
            (other, _) => {
                return Err(ctx.err(
                    v.span().start,
                    &f,
                    shown,
                    format!("expected {expected}; found {}", a_type(other)),
                ))
            }
        };
        if !x.is_finite() {
            return Err(ctx.err(
                v.span().start,
                &f,
                shown,
                format!("not a finite number; expected {expected}"),
            ));
        }
        Ok(Some(x))
    }

    /// A value the distribution needs: missing is an error at the distribution.
    fn need(&self, v: Option<f64>, n: &str) -> Result<f64, DeckError> {
        let (ctx, r, at, field) = (self.ctx, self.r, self.at, self.field);
        v.ok_or_else(|| {
            ctx.err(
                at,
                &format!("{field}.{n}"),
                None,
                format!("missing; the {} distribution needs {n}", r.dist.get_ref()),
            )
        })
    }

    /// An error at key `n` (at the distribution when the key is not written).
    fn bad(&self, n: &str, message: String) -> DeckError {
        let (ctx, r, at, field) = (self.ctx, self.r, self.at, self.field);
        let v = match n {
            "value" => &r.value,
            "mean" => &r.mean,
            "sd" => &r.sd,
            "min" => &r.min,
            _ => &r.max,
        };
        ctx.err(
            v.as_ref().map_or(at, |v| v.span().start),
            &format!("{field}.{n}"),
            v.as_ref().and_then(|v| ctx.text(v.span())),
            message,
        )
    }

    /// The distribution the table declares: fixed, normal (bounds mean -/+ 4 sd unless given)
    /// or uniform.
    fn distribution(&self) -> Result<Distribution, DeckError> {
        let (ctx, r, field) = (self.ctx, self.r, self.field);
        let d = match r.dist.get_ref().as_str() {
            "fixed" => Distribution::Fixed {
                value: self.need(self.val(&r.value, "value")?, "value")?,
            },
            "normal" => {
                let mean = self.need(self.val(&r.mean, "mean")?, "mean")?;
                let sd = self.need(self.val(&r.sd, "sd")?, "sd")?;
                if sd < 0.0 {
                    return Err(
                        self.bad("sd", "the standard deviation must not be negative".into())
                    );
                }
                let min = self.val(&r.min, "min")?.unwrap_or(mean - 4.0 * sd);
                let max = self.val(&r.max, "max")?.unwrap_or(mean + 4.0 * sd);
                if mean < min {
                    return Err(self.bad(
                        "min",
                        format!(
                            "min = {min} is above the mean {mean}; expected min <= mean <= max"
                        ),
                    ));
                }
                if mean > max {
                    return Err(self.bad(
                        "max",
                        format!(
                            "max = {max} is below the mean {mean}; expected min <= mean <= max"
                        ),
                    ));
                }
                Distribution::Normal { mean, sd, min, max }
            }
            "uniform" => {
                let min = self.need(self.val(&r.min, "min")?, "min")?;
                let max = self.need(self.val(&r.max, "max")?, "max")?;
                if min > max {
                    return Err(self.bad(
                        "max",
                        format!("max = {max} is below min = {min}; expected min <= max"),
                    ));
                }
                Distribution::Uniform { min, max }
            }
            other => {
                return Err(ctx.err(
                    r.dist.span().start,
                    &format!("{field}.dist"),
                    Some(format!("\"{other}\"")),
                    "expected \"normal\", \"uniform\" or \"fixed\"",
                ))
            }
        };
        Ok(d)
    }

    /// The draws stay in range: factors above 0, angles within [0, 90] deg; the error is at the
    /// key that holds the smallest or largest draw.
    fn check_draws(&self, d: &Distribution) -> Result<(), DeckError> {
        let q = self.q;
        let (lo_key, hi_key) = match *d {
            Distribution::Fixed { .. } => ("value", "value"),
            Distribution::Normal { sd: 0.0, .. } => ("mean", "mean"),
            _ => ("min", "max"),
        };
        match q {
            None if d.lower() <= 0.0 => {
                return Err(self.bad(
                    lo_key,
                    format!(
                        "the factor can be drawn as low as {}; a crush or weight factor must stay positive: expected a smallest draw above 0",
                        d.lower()
                    ),
                ))
            }
            Some(_) if d.lower() < 0.0 => {
                return Err(self.bad(
                    lo_key,
                    format!(
                        "the drop angle can be drawn as low as {} deg; expected angles within [0, 90] deg",
                        d.lower()
                    ),
                ))
            }
            Some(_) if d.upper() > 90.0 => {
                return Err(self.bad(
                    hi_key,
                    format!(
                        "the drop angle can be drawn as high as {} deg; expected angles within [0, 90] deg",
                        d.upper()
                    ),
                ))
            }
            _ => {}
        }
        Ok(())
    }
}

/// Read a deck file's `[design]` table.
pub fn load_design(path: &Path) -> Result<crate::design::DesignSpec, DeckError> {
    let src = read_deck_file(path)?;
    parse_design(&src, &path.display().to_string())
}

/// The built-in example's `[design]` table.
pub fn builtin_design() -> Result<crate::design::DesignSpec, DeckError> {
    parse_design(HISTAR100_TOML, HISTAR100_NAME)
}
