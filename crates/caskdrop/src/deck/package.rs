//! `[package]`, `[acceptance]` and `[overpack]`: the package as a whole (mass, CG, transverse
//! inertia or its parts, drop height, the two limiters and their checks against the package),
//! and the profiles of solids of revolution that the overpack, envelopes and backbones are.

use super::limiter::{
    both_limiters, limiter_tables, strain_measure, LimiterTables, Loads, Surroundings,
};
use super::material::material;
use super::range::{COORDINATE, DROP_HEIGHT, MIN_SIZE, PACKAGE_MASS, PART_MASS, PEAK_G};
use super::raw::{Profile, RawDeck, RawInertiaPart, RawMaterial, RawPackage, S};
use super::{check_name, Ctx, DeckError};
use crate::geometry::ProfileError;
use crate::geometry::SolidOfRevolution;
use crate::material::Material;
use crate::package::{Acceptance, Limiter, Package};
use crate::units::{Quantity, G0};
use std::collections::BTreeMap;
use toml::Spanned;

/// The package of a deck as written, every value in SI and checked. The checks run in this
/// order, section by section, and the first one that fails is the error.
pub(super) fn build(ctx: &Ctx, raw: RawDeck) -> Result<Package, DeckError> {
    let rp = raw.package.get_ref();
    let mass = ctx.pos_in(&rp.mass, Quantity::Mass, &PACKAGE_MASS, "package.mass")?;
    let cg = ctx.q_in(&rp.cg, Quantity::Length, &COORDINATE, "package.cg")?;
    let drop_height = ctx.pos_in(
        &rp.drop_height,
        Quantity::Length,
        &DROP_HEIGHT,
        "package.drop_height",
    )?;
    // the impact speed V0 = sqrt(2 g h), the bound of the dynamic multipliers z = a + b V0
    let v0 = (2.0 * G0 * drop_height).sqrt();
    let inertia = inertia(ctx, &raw.package, cg)?;
    let peak_g = ctx.pos_in(
        &raw.acceptance.get_ref().peak_g,
        Quantity::Acceleration,
        &PEAK_G,
        "acceptance.peak_g",
    )? / G0;

    let overpack = solid(ctx, &raw.overpack.get_ref().profile, "overpack.profile")?;
    let overpack_at = raw.overpack.get_ref().profile.span().start;
    check_cg_within(ctx, &rp.cg, cg, &overpack)?;

    let (names, mut materials) = materials(ctx, &raw.materials, v0)?;

    let around = Surroundings {
        loads: Loads { mass, peak_g },
        names: &names,
        overpack: &overpack,
        overpack_at,
    };
    let tables = limiter_tables(ctx, &raw.limiters)?;
    let [mut top, mut bottom] = both_limiters(ctx, tables, &around, &mut materials)?;
    let strain = strain_measure(ctx, raw.crush.as_ref())?;
    top.geometry.strain = strain;
    bottom.geometry.strain = strain;
    check_limiter_mass(ctx, tables, [&top, &bottom], mass)?;
    let (d_max, length) = package_extent(cg, &overpack, [&top, &bottom]);
    check_gyration(ctx, &raw.package, mass, inertia, d_max, length)?;
    if rp.name.get_ref().trim().is_empty() {
        return Err(ctx.err(
            rp.name.span().start,
            "package.name",
            Some(format!("\"{}\"", rp.name.get_ref())),
            "the name is empty; expected the package's name, shown in every report, e.g. name = \"my cask\"",
        ));
    }
    Ok(Package {
        name: rp.name.get_ref().clone(),
        geometry_inferred: rp.geometry_inferred,
        mass,
        cg,
        inertia,
        drop_height,
        acceptance: Acceptance { peak_g },
        overpack,
        materials,
        limiters: [top, bottom],
        scale: 1.0,
    })
}

/// The transverse mass moment of inertia about the CG (kg m^2): `package.inertia` as given, or
/// from `package.inertia_parts` ([`inertia_from_parts`]); exactly one of the two.
fn inertia(ctx: &Ctx, package: &Spanned<RawPackage>, cg: f64) -> Result<f64, DeckError> {
    let rp = package.get_ref();
    match (&rp.inertia, rp.inertia_parts.is_empty()) {
        (Some(i), true) => ctx.pos(i, Quantity::Inertia, "package.inertia"),
        (None, false) => inertia_from_parts(ctx, &rp.inertia_parts, cg),
        (Some(i), false) => Err(ctx.err(
            i.span().start,
            "package.inertia",
            Some(format!("\"{}\"", i.get_ref())),
            "give either `inertia` or `inertia_parts`, not both",
        )),
        (None, true) => Err(ctx.err(
            package.span().start,
            "package.inertia",
            None,
            "missing: give the transverse mass moment of inertia about the CG, e.g. inertia = \"1.443e9 lb in^2\", or [[package.inertia_parts]]",
        )),
    }
}

/// The CG (`package.cg`, x in the overpack's datum) lies within the overpack's length.
fn check_cg_within(
    ctx: &Ctx,
    cg_raw: &S,
    cg: f64,
    overpack: &SolidOfRevolution,
) -> Result<(), DeckError> {
    let (x0, x1) = overpack.s_range();
    if cg < x0 || cg > x1 {
        return Err(ctx.err(
            cg_raw.span().start,
            "package.cg",
            Some(format!("\"{}\"", cg_raw.get_ref())),
            format!(
                "the CG must lie within the overpack's length, x from {x0:.4} m to {x1:.4} m (same datum as overpack.profile); expected a length"
            ),
        ));
    }
    Ok(())
}

/// The `[materials.NAME]` tables in name order: their names and the materials (`v0` the impact
/// speed, m/s, for the bound on z = a + b v).
fn materials(
    ctx: &Ctx,
    raw: &BTreeMap<String, Spanned<RawMaterial>>,
    v0: f64,
) -> Result<(Vec<String>, Vec<Material>), DeckError> {
    let mut names: Vec<String> = Vec::new();
    let mut materials = Vec::new();
    for (name, m) in raw {
        check_name(
            ctx,
            name,
            m.span().start,
            &format!("materials.{name}"),
            "material",
        )?;
        materials.push(material(ctx, name, m, v0)?);
        names.push(name.clone());
    }
    Ok((names, materials))
}

/// The two limiters together weigh less than the package (`package.mass` is the total, limiters
/// included); the error points at the heavier limiter's own `mass` entry.
fn check_limiter_mass(
    ctx: &Ctx,
    tables: LimiterTables,
    [top, bottom]: [&Limiter; 2],
    mass: f64,
) -> Result<(), DeckError> {
    let (top_raw, bottom_raw) = (tables.top.get_ref(), tables.bottom.get_ref());
    let limiter_mass = top.mass + bottom.mass;
    if limiter_mass < mass {
        return Ok(());
    }
    let (m, name) = match (&bottom_raw.same_as, &bottom_raw.mass) {
        (None, Some(bm)) if bottom.mass > top.mass => (Some(bm), "limiters.bottom.mass"),
        _ => (top_raw.mass.as_ref(), "limiters.top.mass"),
    };
    Err(ctx.err(
        m.map_or(tables.top.span().start, |m| m.span().start),
        name,
        m.map(|m| format!("\"{}\"", m.get_ref())),
        format!(
            "the two limiters weigh {limiter_mass:.0} kg together (top {:.0} kg + bottom {:.0} kg), not less than the package mass {mass:.0} kg; package.mass is the total, limiters included",
            top.mass, bottom.mass
        ),
    ))
}

/// The package's extent about its CG at x = `cg`: the largest distance d_max from the CG to a
/// point of the overpack's or a limiter envelope's profile (m), and the overall length along
/// the axis (m).
fn package_extent(cg: f64, overpack: &SolidOfRevolution, limiters: [&Limiter; 2]) -> (f64, f64) {
    let mut d_max: f64 = 0.0;
    let (mut x_lo, mut x_hi) = overpack.s_range();
    let points =
        overpack
            .profile
            .iter()
            .copied()
            .chain(limiters.into_iter().zip([1.0, -1.0]).flat_map(|(l, sign)| {
                l.geometry
                    .envelope
                    .profile
                    .iter()
                    .map(move |&(s, r)| (sign * s, r))
            }));
    for (x, r) in points {
        d_max = d_max.max((x - cg).hypot(r));
        x_lo = x_lo.min(x);
        x_hi = x_hi.max(x);
    }
    (d_max, x_hi - x_lo)
}

/// The radius of gyration k = sqrt(I / M) is physical: no mass distribution inside the package
/// has k above the largest distance `d_max` from the CG to a point of it (each mass m at
/// distance d adds at most m d^2 to I); below a thousandth of its `length` the inertia is a
/// typing error (real packages: k / L about 0.2 to 0.3) and rotations blow up.
fn check_gyration(
    ctx: &Ctx,
    package: &Spanned<RawPackage>,
    mass: f64,
    inertia: f64,
    d_max: f64,
    length: f64,
) -> Result<(), DeckError> {
    let rp = package.get_ref();
    let k = (inertia / mass).sqrt();
    let k_min = 1e-3 * length;
    if k.is_finite() && k <= d_max * (1.0 + 1e-9) && k >= k_min {
        return Ok(());
    }
    let (at, field, value, from) = match (&rp.inertia, rp.inertia_parts.first()) {
        (Some(i), _) => (
            i.span().start,
            "package.inertia",
            Some(format!("\"{}\"", i.get_ref())),
            String::new(),
        ),
        (None, Some(p)) => {
            let parts: f64 = rp
                .inertia_parts
                .iter()
                .filter_map(|p| ctx.q(&p.get_ref().mass, Quantity::Mass, "").ok())
                .sum();
            (
                p.span().start,
                "package.inertia_parts",
                None,
                format!(" (from the parts, whose masses add up to {parts:.4e} kg)"),
            )
        }
        (None, None) => (package.span().start, "package.inertia", None, String::new()),
    };
    let why = if k < k_min {
        format!("below a thousandth of the package's overall length {length:.4} m: real packages have k of some 0.2 to 0.3 times their length")
    } else {
        format!("more than the largest distance from the CG to any point of the package, {d_max:.4} m, which no distribution of its mass {mass:.4e} kg can give")
    };
    Err(ctx.err(
        at,
        field,
        value,
        format!(
            "the inertia {inertia:.4e} kg m^2{from} gives a radius of gyration k = sqrt(I / M) = {k:.4e} m, {why}; expected {}, with k between {k_min:.4e} m and {d_max:.4} m",
            Quantity::Inertia.expected()
        ),
    ))
}

/// Transverse inertia of uniform solid cylinders about the CG:
/// I = sum m (3 r^2 + L^2) / 12 + m (x_c - x_cg)^2.
fn inertia_from_parts(
    ctx: &Ctx,
    parts: &[Spanned<RawInertiaPart>],
    cg: f64,
) -> Result<f64, DeckError> {
    let mut total = 0.0;
    for (i, p) in parts.iter().enumerate() {
        let f = |n: &str| format!("package.inertia_parts[{i}].{n}");
        let p = p.get_ref();
        let m = ctx.pos_in(&p.mass, Quantity::Mass, &PART_MASS, &f("mass"))?;
        let r = ctx.pos_in(&p.radius, Quantity::Length, &COORDINATE, &f("radius"))?;
        let a = ctx.q_in(&p.x_min, Quantity::Length, &COORDINATE, &f("x_min"))?;
        let b = ctx.q_in(&p.x_max, Quantity::Length, &COORDINATE, &f("x_max"))?;
        if b <= a {
            return Err(ctx.err(
                p.x_max.span().start,
                &f("x_max"),
                Some(format!("\"{}\"", p.x_max.get_ref())),
                format!("must be greater than x_min of part '{}'", p.name.get_ref()),
            ));
        }
        let l = b - a;
        let xc = 0.5 * (a + b);
        total += m * (3.0 * r * r + l * l) / 12.0 + m * (xc - cg) * (xc - cg);
        if !total.is_finite() {
            return Err(ctx.err(
                p.radius.span().start,
                &f("radius"),
                Some(format!("\"{}\"", p.radius.get_ref())),
                "the inertia of the parts overflows; check the parts' masses and dimensions",
            ));
        }
    }
    Ok(total)
}

pub(super) fn solid(ctx: &Ctx, pts: &Profile, field: &str) -> Result<SolidOfRevolution, DeckError> {
    const EG: &str = "A profile is a list of [s, r] points with s not decreasing, e.g. [[\"81.5 in\", \"64 in\"], [\"134.7 in\", \"64 in\"]]";
    let mut raw: Vec<[S; 2]> = Vec::new();
    let mut v = Vec::new();
    for (i, pt) in pts.get_ref().iter().enumerate() {
        let at = format!("{field}[{i}]");
        let (a, b) = ctx.two(
            pt,
            &at,
            "a point [s, r] of two lengths, e.g. [\"81.5 in\", \"64 in\"]",
        )?;
        let (s, r) = (
            ctx.string(a, Quantity::Length, &format!("{at}[0]"))?,
            ctx.string(b, Quantity::Length, &format!("{at}[1]"))?,
        );
        let s_val = ctx.q_in(&s, Quantity::Length, &COORDINATE, &format!("{at}[0]"))?;
        let r_val = ctx.q(&r, Quantity::Length, &format!("{at}[1]"))?;
        if r_val < 0.0 {
            return Err(ctx.err(
                r.span().start,
                &format!("{at}[1]"),
                Some(format!("\"{}\"", r.get_ref())),
                "a radius must not be negative; expected a length >= 0",
            ));
        }
        let r_val = ctx.within(
            &r,
            r_val,
            Quantity::Length,
            &COORDINATE,
            &format!("{at}[1]"),
        )?;
        v.push((s_val, r_val));
        raw.push([s, r]);
    }
    let solid = SolidOfRevolution::new(v).map_err(|e| {
        // point at the offending point where there is one
        let at = match &e {
            ProfileError::Decreasing { index, .. } | ProfileError::NegativeRadius { index, .. } => {
                Some(*index)
            }
            ProfileError::NotFinite(index) => Some(*index),
            _ => None,
        }
        .and_then(|i| raw.get(i).map(|p| (i, &p[0])));
        match at {
            Some((i, s)) => ctx.err(
                s.span().start,
                &format!("{field}[{i}][0]"),
                Some(format!("\"{}\"", s.get_ref())),
                format!("{e}. {EG}"),
            ),
            None => ctx.err(pts.span().start, field, None, format!("{e}. {EG}")),
        }
    })?;
    let (s0, s1) = solid.s_range();
    let size = [
        (s1 - s0, "its length"),
        (solid.max_radius(), "its largest radius"),
    ];
    if let Some((x, what)) = size.iter().find(|(x, _)| *x < MIN_SIZE) {
        return Err(ctx.err(
            pts.span().start,
            field,
            None,
            format!(
                "{what} is {x:e} m, below 1 mm: no limiter or overpack (not even a scale model's) is that small; check the units of its points"
            ),
        ));
    }
    // A flat face (points at one s, and the end faces that join the first and last points to the
    // axis) runs one way; one that turns back (r 0 -> 2 -> 1 at one s) retraces itself: the
    // meridian folds back and the solid it describes is not what was meant.
    let prof = &solid.profile;
    let n = prof.len();
    let (s_first, s_last) = solid.s_range();
    let ext: Vec<(f64, f64)> = std::iter::once((s_first, 0.0))
        .chain(prof.iter().copied())
        .chain(std::iter::once((s_last, 0.0)))
        .collect();
    for j in 2..ext.len() {
        let ((sa, ra), (sb, rb), (sc, rc)) = (ext[j - 2], ext[j - 1], ext[j]);
        if sa == sb && sb == sc && (rb - ra) * (rc - rb) < 0.0 {
            let i = (j - 1).min(n - 1);
            let r = &raw[i][1];
            let faces = if j == 2 || j == ext.len() - 1 {
                " (the end face joins the first and last points to the axis)"
            } else {
                ""
            };
            return Err(ctx.err(
                r.span().start,
                &format!("{field}[{i}][1]"),
                Some(format!("\"{}\"", r.get_ref())),
                format!(
                    "the profile folds back on itself at s = {sb:.4} m: at that one s the radius runs {ra:.4} m -> {rb:.4} m -> {rc:.4} m{faces}, so the face runs back over itself; a flat face goes one way (outward or inward): remove the point, or describe the part as two profiles. {EG}"
                ),
            ));
        }
    }
    Ok(solid)
}
