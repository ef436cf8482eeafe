//! `[materials.NAME]`: a crush material's pressure-strain law (analytic, a preset's or a coupon
//! curve's), off-axis ratio, dynamic multiplier and temperature factors; and the private copy of
//! a material that a zone with its own lock-up strain gets.

use super::csv::coupon;
use super::range::{TEMPERATURE, VELOCITY, Z_MAX};
use super::raw::{RawDynamic, RawMaterial, Row, F, S};
use super::{Ctx, DeckError};
use crate::material::{DynamicLaw, Material, MaterialPreset, PressureLaw};
use crate::units::Quantity;
use toml::Spanned;

/// A `[materials.NAME]` table; `v0` is the impact speed (m/s), the bound of z = a + b v.
pub(super) fn material(
    ctx: &Ctx,
    name: &str,
    m: &Spanned<RawMaterial>,
    v0: f64,
) -> Result<Material, DeckError> {
    let at = |n: &str| format!("materials.{name}.{n}");
    let r = m.get_ref();
    let preset = preset(ctx, r.preset.as_ref(), &at("preset"))?;
    let law = pressure_law(ctx, name, m, preset)?;
    let transverse_ratio = ctx.num(
        &r.transverse_ratio,
        0.0,
        1.0,
        true,
        &at("transverse_ratio"),
        "the transverse over axial crush strength of uniaxial honeycomb",
    )?;
    let dynamic = dynamic_law(ctx, name, &r.dynamic, v0)?;
    let temperature_factor = temperature_factors(ctx, name, &r.temperature)?;
    Ok(Material {
        name: name.to_string(),
        law,
        transverse_ratio,
        dynamic,
        temperature_factor,
        preset,
    })
}

/// `preset = "NAME"`: one of the material presets ([`crate::material::PRESETS`]).
fn preset(
    ctx: &Ctx,
    ps: Option<&S>,
    field: &str,
) -> Result<Option<&'static MaterialPreset>, DeckError> {
    let Some(ps) = ps else { return Ok(None) };
    crate::material::preset(ps.get_ref())
        .map(Some)
        .ok_or_else(|| {
            ctx.err(
                ps.span().start,
                field,
                Some(format!("\"{}\"", ps.get_ref())),
                format!(
                    "unknown material preset; expected one of {}",
                    crate::material::PRESETS
                        .iter()
                        .map(|p| format!("\"{}\" ({})", p.name, p.description))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
}

/// The pressure-strain law p(eps) / p_c (paper section 3): a coupon curve
/// (`coupon = "FILE.csv"`), or the analytic law of `lockup_strain` (the preset's unless given),
/// `elastic_strain` and `lockup_stiffness`; not both.
fn pressure_law(
    ctx: &Ctx,
    name: &str,
    m: &Spanned<RawMaterial>,
    preset: Option<&'static MaterialPreset>,
) -> Result<PressureLaw, DeckError> {
    let at = |n: &str| format!("materials.{name}.{n}");
    let r = m.get_ref();
    // the preset's lock-up strain unless the deck gives its own
    let preset_lockup = preset.map(|p| Spanned::new(m.span(), p.lockup_strain));
    let lockup_given = r.lockup_strain.as_ref().or(if r.coupon.is_none() {
        preset_lockup.as_ref()
    } else {
        None
    });
    let law = match (&r.coupon, lockup_given) {
        (Some(c), None) => {
            // the coupon curve fixes the whole shape: analytic parameters would be ignored
            let extra = [("elastic_strain", &r.elastic_strain), ("lockup_stiffness", &r.lockup_stiffness)];
            if let Some((n, Some(v))) = extra.iter().find(|(_, v)| v.is_some()) {
                return Err(ctx.err(
                    v.span().start,
                    &at(n),
                    Some(format!("{}", v.get_ref())),
                    format!("{n} belongs to the analytic law; with coupon = \"{}\" the coupon curve gives the whole shape: remove {n} or the coupon", c.get_ref()),
                ));
            }
            coupon(ctx, c, &at("coupon"))?
        }
        (None, Some(lock)) => {
            let lockup = ctx.num(lock, 0.0, 1.0, false, &at("lockup_strain"), "the lock-up strain (paper: 0.6-0.7)")?;
            let el = match &r.elastic_strain {
                Some(e) => ctx.num(e, 0.0, lockup, false, &at("elastic_strain"), "the strain at the end of the elastic rise, below the lock-up strain")?,
                None => 0.02_f64.min(0.5 * lockup),
            };
            let k = match &r.lockup_stiffness {
                Some(k) => ctx.num(k, 0.0, 1e6, false, &at("lockup_stiffness"), "the lock-up stiffness k (p = (1 + k) p_c at full compaction)")?,
                None => 20.0,
            };
            PressureLaw::Analytic {
                elastic_strain: el,
                lockup_strain: lockup,
                lockup_stiffness: k,
            }
        }
        (Some(c), Some(_)) => {
            return Err(ctx.err(c.span().start, &at("coupon"), Some(format!("\"{}\"", c.get_ref())), "give either a coupon table or lockup_strain (analytic law), not both"))
        }
        (None, None) => {
            return Err(ctx.err(
                m.span().start,
                &at("lockup_strain"),
                None,
                "missing: give lockup_strain (e.g. 0.65) for the analytic law, or coupon = \"file.csv\"",
            ))
        }
    };
    Ok(law)
}

/// `dynamic = {...}`: the dynamic multiplier z of the crush strength (paper section 6), linear
/// z = a + b v, a constant, or a table of z against the crush velocity; exactly one of them.
fn dynamic_law(
    ctx: &Ctx,
    name: &str,
    dynamic: &Spanned<RawDynamic>,
    v0: f64,
) -> Result<DynamicLaw, DeckError> {
    let at = |n: &str| format!("materials.{name}.{n}");
    let d = dynamic.get_ref();
    if let (Some(b), None) = (&d.b, &d.a) {
        return Err(ctx.err(
            b.span().start,
            &at("dynamic.b"),
            Some(format!("\"{}\"", b.get_ref())),
            "b is the slope of z = a + b v and needs a: expected e.g. dynamic = { a = 1.0, b = \"0.01 s/m\" }",
        ));
    }
    let dynamic = match (&d.a, &d.constant, &d.table) {
        (Some(a), None, None) => linear_law(ctx, name, a, d.b.as_ref(), v0)?,
        (None, Some(c), None) => DynamicLaw::Constant(ctx.num(c, 0.0, 100.0, false, &at("dynamic.constant"), "a constant dynamic multiplier z")?),
        (None, None, Some(t)) => dynamic_table(ctx, name, t)?,
        _ => {
            return Err(ctx.err(
                dynamic.span().start,
                &at("dynamic"),
                None,
                "give exactly one of: { a = 1.0, b = \"0.01 s/m\" } (z = a + b v), { constant = 1.1 }, or { table = [[\"0 m/s\", 1.0], [\"15 m/s\", 1.2]] }",
            ))
        }
    };
    Ok(dynamic)
}

/// z = a + b v: a in (0, 100), b >= 0 (s/m, 0 when not given), and z below [`Z_MAX`] at the
/// impact speed `v0`.
fn linear_law(
    ctx: &Ctx,
    name: &str,
    a: &F,
    b: Option<&S>,
    v0: f64,
) -> Result<DynamicLaw, DeckError> {
    let at = |n: &str| format!("materials.{name}.{n}");
    let a = ctx.num(
        a,
        0.0,
        100.0,
        false,
        &at("dynamic.a"),
        "the intercept a of z = a + b v",
    )?;
    let b = match b {
        Some(bs) => {
            let b = ctx.q(bs, Quantity::InverseVelocity, &at("dynamic.b"))?;
            let shown = Some(format!("\"{}\"", bs.get_ref()));
            if b < 0.0 {
                return Err(ctx.err(bs.span().start, &at("dynamic.b"), shown, "the slope b of z = a + b v must not be negative; expected an inverse velocity >= 0, e.g. \"0.01 s/m\""));
            }
            if a + b * v0 >= Z_MAX {
                return Err(ctx.err(
                    bs.span().start,
                    &at("dynamic.b"),
                    shown,
                    format!(
                        "z = a + b v at the impact speed V0 = {v0:.4} m/s is {:.4e}, not below {Z_MAX} (the range (0, {Z_MAX}) of every dynamic multiplier in the deck); expected an inverse velocity >= 0 and below (100 - a) / V0 = {:.4} s/m, e.g. \"0.01 s/m\"",
                        a + b * v0,
                        (Z_MAX - a) / v0
                    ),
                ));
            }
            b
        }
        None => 0.0,
    };
    Ok(DynamicLaw::Linear { a, b })
}

/// `dynamic = { table = [[velocity, z], ...] }`: velocities from >= 0 strictly increasing, z in
/// (0, 100).
fn dynamic_table(ctx: &Ctx, name: &str, t: &Spanned<Vec<Row>>) -> Result<DynamicLaw, DeckError> {
    let at = |n: &str| format!("materials.{name}.{n}");
    let mut vs = Vec::new();
    let mut zs = Vec::new();
    for (i, row) in t.get_ref().iter().enumerate() {
        let fi = |k: usize| at(&format!("dynamic.table[{i}][{k}]"));
        let (v, z) = ctx.two(
            row,
            &at(&format!("dynamic.table[{i}]")),
            "a row [velocity, z], e.g. [\"15 m/s\", 1.2]",
        )?;
        let (v, z) = (
            ctx.string(v, Quantity::Velocity, &fi(0))?,
            ctx.number(z, &fi(1), "a dynamic multiplier z")?,
        );
        let vv = ctx.q(&v, Quantity::Velocity, &fi(0))?;
        if vv >= 0.0 {
            ctx.within(&v, vv, Quantity::Velocity, &VELOCITY, &fi(0))?;
        }
        let zz = ctx.num(&z, 0.0, 100.0, false, &fi(1), "a dynamic multiplier z")?;
        if vs.last().is_some_and(|&p: &f64| vv <= p) || (i == 0 && vv < 0.0) {
            let why = match vs.last() {
                Some(p) => format!("{vv} m/s is not above the previous row's {p} m/s"),
                None => format!("{vv} m/s is negative"),
            };
            return Err(ctx.err(v.span().start, &fi(0), Some(format!("\"{}\"", v.get_ref())), format!("{why}; expected a velocity, the velocities starting at >= 0 and increasing strictly")));
        }
        vs.push(vv);
        zs.push(zz);
    }
    if vs.is_empty() {
        return Err(ctx.err(t.span().start, &at("dynamic.table"), None, "the table is empty; expected rows [velocity, z], e.g. table = [[\"0 m/s\", 1.0], [\"15 m/s\", 1.2]]"));
    }
    Ok(DynamicLaw::Table(vs.into_iter().zip(zs).collect()))
}

/// `temperature = [[T, factor], ...]`: the crush-strength factor against temperature,
/// temperatures strictly increasing.
fn temperature_factors(ctx: &Ctx, name: &str, rows: &[Row]) -> Result<Vec<(f64, f64)>, DeckError> {
    let at = |n: &str| format!("materials.{name}.{n}");
    let mut temperature_factor = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let fi = |k: usize| at(&format!("temperature[{i}][{k}]"));
        let (t, f) = ctx.two(
            row,
            &at(&format!("temperature[{i}]")),
            "a row [temperature, factor], e.g. [\"-29 C\", 1.0]",
        )?;
        let t = ctx.string(t, Quantity::Temperature, &fi(0))?;
        let f = ctx.number(f, &fi(1), "a crush-strength factor")?;
        let tk = ctx.q_in(&t, Quantity::Temperature, &TEMPERATURE, &fi(0))?;
        let ff = ctx.num(
            &f,
            0.0,
            100.0,
            false,
            &at(&format!("temperature[{i}][1]")),
            "a crush-strength factor (1 = unchanged)",
        )?;
        if temperature_factor
            .last()
            .is_some_and(|&(p, _): &(f64, f64)| tk <= p)
        {
            return Err(ctx.err(
                t.span().start,
                &fi(0),
                Some(format!("\"{}\"", t.get_ref())),
                "temperatures must increase strictly; expected a temperature above the previous row's",
            ));
        }
        temperature_factor.push((tk, ff));
    }
    Ok(temperature_factor)
}

/// The material of a zone that overrides its material's lock-up strain (`lockup_strain` in a
/// `[[limiters.*.zones]]` table): a private copy of material `mi` named `MATERIAL@ZONE`, equal
/// to it except eps_L (so the zone follows p = p_c [1 + k ((eps - eps_L,zone) / (1 - eps_L,zone))^2]
/// past its own lock-up). The copy is shared by the zones of that name in both limiters when they
/// give the same value; a different value gets its own copy (`MATERIAL@ZONE#2`, ...). Errors: a
/// material with a coupon table (no analytic eps_L), a value outside (eps_e, 1).
pub(super) fn zone_material(
    ctx: &Ctx,
    materials: &mut Vec<Material>,
    mi: usize,
    zone: &str,
    l: &F,
    field: &str,
) -> Result<usize, DeckError> {
    let base = materials[mi].clone();
    let PressureLaw::Analytic { elastic_strain, .. } = base.law else {
        return Err(ctx.err(
            l.span().start,
            field,
            Some(format!("{}", l.get_ref())),
            format!(
                "material {} has a coupon table; a zone's lockup_strain overrides the analytic law's eps_L only",
                base.name
            ),
        ));
    };
    let v = ctx.num(
        l,
        elastic_strain,
        1.0,
        false,
        field,
        "the zone's lock-up strain, above its material's elastic_strain and below 1",
    )?;
    let mut law = base.law.clone();
    if let PressureLaw::Analytic { lockup_strain, .. } = &mut law {
        *lockup_strain = v;
    }
    let stem = format!("{}@{zone}", base.name);
    let mut k = 1;
    loop {
        let name = if k == 1 {
            stem.clone()
        } else {
            format!("{stem}#{k}")
        };
        match materials.iter().position(|m| m.name == name) {
            Some(j) if materials[j].law == law => return Ok(j),
            Some(_) => k += 1,
            None => {
                materials.push(Material { name, law, ..base });
                return Ok(materials.len() - 1);
            }
        }
    }
}
