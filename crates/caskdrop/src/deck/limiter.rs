//! `[limiters.top]`, `[limiters.bottom]` and `[crush]`: a limiter's mass, unloading line,
//! envelope, rigid core (overpack end and backbone), attachment, user F-d curve and zones; the
//! strain measure of the crush model.

use super::csv::fd_curve;
use super::package::solid;
use super::range::{COORDINATE, FORCE};
use super::raw::{Profile, RawAttachment, RawCrush, RawLimiter, RawLimiters, S};
use super::zones::{zones, Honeycomb};
use super::{Ctx, DeckError};
use crate::crush::{LimiterGeometry, StrainMeasure};
use crate::geometry::{RigidCore, SolidOfRevolution, ZoneMap};
use crate::material::Material;
use crate::package::{Attachment, End, Limiter};
use crate::units::{Quantity, G0};
use toml::Spanned;

/// The rigid part of `part` within a limiter whose envelope starts at `s0`: the part cut to
/// s >= s0; a part that ends at s0 (within a nanometre a metre, the same point written in other
/// units) leaves its end face, a flat disk of its end radius (an end pad bolted to the overpack's
/// end face bears on that face). None if the part ends before s0.
fn rigid_within(part: &SolidOfRevolution, s0: f64) -> Option<SolidOfRevolution> {
    if let Some(p) = part.clipped_below(s0) {
        return Some(p);
    }
    let s1 = part.s_range().1;
    if s1 < s0 - 1e-9 * (1.0 + s0.abs()) {
        return None;
    }
    part.radius_at(s1)
        .and_then(|r| SolidOfRevolution::disk(s0, r).ok())
}

/// What the checks of a limiter need of the package: its mass (kg) and the acceptance limit
/// (in g).
pub(super) struct Loads {
    pub(super) mass: f64,
    pub(super) peak_g: f64,
}

/// What a limiter is read against: the package's loads, the names of the deck's materials (in
/// the order of the package's materials) and the overpack (package frame, x) with the offset of
/// its profile in the deck text.
pub(super) struct Surroundings<'a> {
    pub(super) loads: Loads,
    pub(super) names: &'a [String],
    pub(super) overpack: &'a SolidOfRevolution,
    pub(super) overpack_at: usize,
}

/// The two limiter tables as written, `[limiters.top]` and `[limiters.bottom]`.
#[derive(Clone, Copy)]
pub(super) struct LimiterTables<'a> {
    pub(super) top: &'a Spanned<RawLimiter>,
    pub(super) bottom: &'a Spanned<RawLimiter>,
}

/// Both limiter tables, or an error naming the missing one.
pub(super) fn limiter_tables<'a>(
    ctx: &Ctx,
    lims: &'a RawLimiters,
) -> Result<LimiterTables<'a>, DeckError> {
    match (&lims.top, &lims.bottom) {
        (Some(top), Some(bottom)) => Ok(LimiterTables { top, bottom }),
        (t, b) => {
            let (missing, other) = if t.is_none() {
                ("top", b.as_ref())
            } else {
                ("bottom", t.as_ref())
            };
            Err(ctx.err(
                other.map_or(0, |o| o.span().start),
                &format!("limiters.{missing}"),
                None,
                format!(
                    "missing table [limiters.{missing}]; expected a [limiters.top] and a [limiters.bottom] table (the bottom may be same_as = \"top\")"
                ),
            ))
        }
    }
}

/// The top and the bottom limiter; the bottom one is the top one's mirror image when it says
/// `same_as = "top"` (and nothing else).
pub(super) fn both_limiters(
    ctx: &Ctx,
    tables: LimiterTables,
    around: &Surroundings,
    materials: &mut Vec<Material>,
) -> Result<[Limiter; 2], DeckError> {
    let top_raw = tables.top.get_ref();
    let top_at = tables.top.span().start;
    let top = limiter(
        ctx,
        top_raw,
        top_at,
        End::Top,
        around,
        materials,
        "limiters.top",
    )?;
    if let Some(same) = &top_raw.same_as {
        return Err(ctx.err(
            same.span().start,
            "limiters.top.same_as",
            Some(format!("\"{}\"", same.get_ref())),
            "only the bottom limiter may be same_as = \"top\"; describe the top limiter in full",
        ));
    }
    let bottom_raw = tables.bottom.get_ref();
    let bottom = match &bottom_raw.same_as {
        Some(same) => {
            check_same_as_alone(ctx, bottom_raw, same)?;
            if same.get_ref() != "top" {
                return Err(ctx.err(
                    same.span().start,
                    "limiters.bottom.same_as",
                    Some(format!("\"{}\"", same.get_ref())),
                    "expected \"top\" (the bottom limiter may copy the top one)",
                ));
            }
            limiter(
                ctx,
                top_raw,
                top_at,
                End::Bottom,
                around,
                materials,
                "limiters.bottom (same as top)",
            )?
        }
        None => limiter(
            ctx,
            bottom_raw,
            tables.bottom.span().start,
            End::Bottom,
            around,
            materials,
            "limiters.bottom",
        )?,
    };
    Ok([top, bottom])
}

/// A bottom limiter that is `same_as = "top"` gives nothing else (the copy would ignore it).
fn check_same_as_alone(ctx: &Ctx, b: &RawLimiter, same: &S) -> Result<(), DeckError> {
    let others = [
        ("mass", b.mass.is_some()),
        ("centroid", b.centroid.is_some()),
        ("unloading_stiffness", b.unloading_stiffness.is_some()),
        ("envelope", b.envelope.is_some()),
        ("backbone", b.backbone.is_some()),
        ("zones", b.zones.is_some()),
        ("attachment", b.attachment.is_some()),
        ("fd_curve", b.fd_curve.is_some()),
        ("fd_material", b.fd_material.is_some()),
    ];
    let given: Vec<&str> = others.iter().filter(|(_, g)| *g).map(|(n, _)| *n).collect();
    if given.is_empty() {
        return Ok(());
    }
    Err(ctx.err(
        same.span().start,
        "limiters.bottom.same_as",
        Some(format!("\"{}\"", same.get_ref())),
        format!(
            "same_as = \"top\" copies the whole top limiter, but [limiters.bottom] also gives {}; remove same_as and describe the bottom limiter in full, or remove those fields",
            given.join(", ")
        ),
    ))
}

/// A `[limiters.END]` table (`r`, its header at `at_offset`, reported as `at`) as the limiter at
/// `end`: mass, unloading line, envelope, rigid core, attachment, user F-d curve, zones. A zone
/// with its own lock-up strain adds its material copy to `materials`.
pub(super) fn limiter(
    ctx: &Ctx,
    r: &RawLimiter,
    at_offset: usize,
    end: End,
    around: &Surroundings,
    materials: &mut Vec<Material>,
    at: &str,
) -> Result<Limiter, DeckError> {
    let f = |n: &str| format!("{at}.{n}");
    let need = |o: Option<&S>, n: &str, eg: &str| -> Result<S, DeckError> {
        o.cloned().ok_or_else(|| {
            ctx.err(
                at_offset,
                &f(n),
                None,
                if end == End::Bottom && r.same_as.is_none() {
                    format!("missing; expected e.g. {n} = {eg}, or same_as = \"top\" to copy the top limiter")
                } else {
                    format!("missing; expected e.g. {n} = {eg}")
                },
            )
        })
    };
    let mass = ctx.pos(
        &need(r.mass.as_ref(), "mass", "\"15000 lb\"")?,
        Quantity::Mass,
        &f("mass"),
    )?;
    let k_u_raw = need(
        r.unloading_stiffness.as_ref(),
        "unloading_stiffness",
        "\"1.5e7 lbf/in\"",
    )?;
    let k_u = ctx.pos(&k_u_raw, Quantity::Stiffness, &f("unloading_stiffness"))?;
    let env_raw = r.envelope.as_ref().ok_or_else(|| ctx.err(at_offset, &f("envelope"), None, "missing; expected the envelope profile, e.g. envelope = [[\"81.5 in\", \"64 in\"], [\"134.7 in\", \"64 in\"]]"))?;
    let envelope = solid(ctx, env_raw, &f("envelope"))?;
    check_unloading(
        ctx,
        &k_u_raw,
        k_u,
        &envelope,
        &around.loads,
        &f("unloading_stiffness"),
    )?;
    let centroid_s = centroid(ctx, r.centroid.as_ref(), &envelope, &f("centroid"))?;
    let op_local = overpack_in_frame(around.overpack, end);
    let (core, sources) = rigid_core(
        ctx,
        r,
        &op_local,
        around.overpack_at,
        env_raw,
        &envelope,
        at,
    )?;
    check_core_inside(ctx, &core, &sources, &envelope, at)?;
    let attachment = match &r.attachment {
        Some(a) => Some(attachment(ctx, a.get_ref(), at)?),
        None => None,
    };
    if let (Some(m), None) = (&r.fd_material, &r.fd_curve) {
        return Err(ctx.err(
            m.span().start,
            &f("fd_material"),
            Some(format!("\"{}\"", m.get_ref())),
            "fd_material names the dynamic multiplier of a user F-d curve, but the limiter has no fd_curve; give fd_curve = \"FILE.csv\" or remove fd_material",
        ));
    }
    let tabulated = match &r.fd_curve {
        Some(c) => Some(fd_curve(
            ctx,
            c,
            r.fd_material.as_ref(),
            around.names,
            materials,
            &f("fd_curve"),
        )?),
        None => None,
    };
    let zones = if tabulated.is_some() && r.zones.is_none() {
        ZoneMap { zones: Vec::new() }
    } else {
        let space = Honeycomb {
            envelope: &envelope,
            core: &core,
        };
        zones(ctx, r, at_offset, around.names, materials, &space, at)?
    };
    Ok(Limiter {
        end,
        mass,
        centroid_s,
        unloading_stiffness: k_u,
        geometry: LimiterGeometry {
            envelope,
            core,
            zones,
            strain: StrainMeasure::default(),
        },
        attachment,
        tabulated,
    })
}

/// The unloading line is stiff enough to be one: its elastic spring-back F / k_u at the
/// acceptance deceleration, F = M peak_g g, is shorter than the limiter's size (the larger of
/// its envelope's length and radius). A softer line is not an unloading line (and makes the
/// drop's elastic energy F^2 / 2 k_u overflow).
fn check_unloading(
    ctx: &Ctx,
    k_u_raw: &S,
    k_u: f64,
    envelope: &SolidOfRevolution,
    loads: &Loads,
    field: &str,
) -> Result<(), DeckError> {
    let (s0, s1) = envelope.s_range();
    let size = (s1 - s0).max(envelope.max_radius());
    let force = loads.mass * loads.peak_g * G0;
    let k_min = force / size;
    if k_u >= k_min {
        return Ok(());
    }
    Err(ctx.err(
        k_u_raw.span().start,
        field,
        Some(format!("\"{}\"", k_u_raw.get_ref())),
        format!(
            "an unloading line this soft is not physical: at the acceptance deceleration the package's force M x peak_g = {force:.4e} N would spring back F / k_u = {:.4e} m, more than the limiter's size {size:.4} m (the larger of its envelope's length and radius); expected a stiffness of at least {k_min:.4e} N/m ({:.4e} lbf/in), e.g. \"2e7 lbf/in\" for a 130 t package",
            force / k_u,
            k_min / (crate::units::POUND_FORCE / crate::units::INCH)
        ),
    ))
}

/// The limiter's centre of mass s (its frame), within its envelope; the envelope's mid-length
/// when not given.
fn centroid(
    ctx: &Ctx,
    c: Option<&S>,
    envelope: &SolidOfRevolution,
    field: &str,
) -> Result<f64, DeckError> {
    let (s0, s1) = envelope.s_range();
    let Some(c) = c else {
        return Ok(0.5 * (s0 + s1));
    };
    let v = ctx.q_in(c, Quantity::Length, &COORDINATE, field)?;
    if v < s0 || v > s1 {
        return Err(ctx.err(
            c.span().start,
            field,
            Some(format!("\"{}\"", c.get_ref())),
            format!("the limiter's centre of mass must lie within its envelope, s from {s0:.4} m to {s1:.4} m (this limiter's frame); expected a length"),
        ));
    }
    Ok(v)
}

/// The overpack in the frame of the limiter at `end`, s = sign x (profile points in increasing
/// s).
fn overpack_in_frame(overpack: &SolidOfRevolution, end: End) -> SolidOfRevolution {
    let mut v: Vec<(f64, f64)> = overpack
        .profile
        .iter()
        .map(|&(x, rr)| (end.sign() * x, rr))
        .collect();
    if end == End::Bottom {
        v.reverse();
    }
    SolidOfRevolution { profile: v }
}

/// The rigid core behind the honeycomb: the overpack (`op_local`, this limiter's frame) and the
/// backbone parts cut to the envelope's range, each with the deck field and offset that
/// describe it; an error when nothing rigid lies within the envelope.
fn rigid_core(
    ctx: &Ctx,
    r: &RawLimiter,
    op_local: &SolidOfRevolution,
    overpack_at: usize,
    env_raw: &Profile,
    envelope: &SolidOfRevolution,
    at: &str,
) -> Result<(RigidCore, Vec<(String, usize)>), DeckError> {
    let s0 = envelope.s_range().0;
    let mut parts = Vec::new();
    let mut sources: Vec<(String, usize)> = Vec::new();
    if let Some(p) = rigid_within(op_local, s0) {
        parts.push(p);
        sources.push(("overpack.profile".to_string(), overpack_at));
    }
    let backbone = r.backbone.clone().unwrap_or_default();
    for (i, b) in backbone.iter().enumerate() {
        let name = format!("{at}.backbone[{i}]");
        let sb = solid(ctx, b, &name)?;
        if let Some(p) = rigid_within(&sb, s0) {
            parts.push(p);
            sources.push((name, b.span().start));
        }
    }
    if parts.is_empty() {
        let op_end = op_local.s_range().1;
        return Err(ctx.err(
            env_raw.span().start,
            &format!("{at}.envelope"),
            None,
            format!(
                "nothing rigid behind the honeycomb: the envelope starts at s = {s0:.4} m, beyond the overpack's end at s = {op_end:.4} m (this limiter's frame), and no backbone part lies within it; expected an envelope that starts at or before the overpack's end (an end pad starts exactly there) or a backbone part inside it"
            ),
        ));
    }
    Ok((RigidCore { parts }, sources))
}

/// The backbone and overpack stay inside the envelope: R_part(s) <= R_env(s). Both are
/// piecewise linear, so checking at every vertex of both (and just inside each vertex, for
/// flat faces) and on a fine grid is enough.
fn check_core_inside(
    ctx: &Ctx,
    core: &RigidCore,
    sources: &[(String, usize)],
    envelope: &SolidOfRevolution,
    at: &str,
) -> Result<(), DeckError> {
    for (p, (name, offset)) in core.parts.iter().zip(sources) {
        let (a, b) = p.s_range();
        let n = 200;
        let mut samples: Vec<f64> = (0..=n).map(|k| a + (b - a) * k as f64 / n as f64).collect();
        let tiny = 1e-9 * (b - a).max(1e-9);
        for &(sv, _) in p.profile.iter().chain(&envelope.profile) {
            samples.extend([sv, sv - tiny, sv + tiny]);
        }
        for s in samples.into_iter().filter(|&s| s >= a && s <= b) {
            let rc = p.radius_at(s).unwrap_or(0.0);
            let re = envelope.radius_at(s);
            if re.is_none_or(|re| rc > re + 1e-9) {
                let what = if name.starts_with("overpack") {
                    "the overpack"
                } else {
                    "the backbone part"
                };
                return Err(ctx.err(
                    *offset,
                    name,
                    None,
                    format!(
                        "{what} pokes through the envelope of {at} at s = {:.4} m (its radius {:.4} m, envelope radius {}); the envelope ({at}.envelope) must enclose the backbone and the overpack end over its length",
                        s,
                        rc,
                        re.map_or("none: beyond the envelope's end".to_string(), |v| format!("{v:.4} m")),
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// `attachment = { axial, transverse }`: the capacities (N) of the limiter's attachment.
fn attachment(ctx: &Ctx, a: &RawAttachment, at: &str) -> Result<Attachment, DeckError> {
    Ok(Attachment {
        axial: ctx.pos_in(
            &a.axial,
            Quantity::Force,
            &FORCE,
            &format!("{at}.attachment.axial"),
        )?,
        transverse: ctx.pos_in(
            &a.transverse,
            Quantity::Force,
            &FORCE,
            &format!("{at}.attachment.transverse"),
        )?,
    })
}

/// `[crush] strain = "total" | "per-interface" | "local"` (the default when absent).
pub(super) fn strain_measure(
    ctx: &Ctx,
    c: Option<&Spanned<RawCrush>>,
) -> Result<StrainMeasure, DeckError> {
    let Some(s) = c.and_then(|c| c.get_ref().strain.as_ref()) else {
        return Ok(StrainMeasure::default());
    };
    StrainMeasure::parse(s.get_ref()).ok_or_else(|| {
        ctx.err(
            s.span().start,
            "crush.strain",
            Some(format!("\"{}\"", s.get_ref())),
            format!(
                "expected \"total\" (eps = (d_ext + d_int) / T at both interfaces), \"per-interface\" (eps_i = d_i / T) or \"local\" (each footprint column's crush over its own honeycomb thickness); the default is \"{}\"",
                StrainMeasure::default().text()
            ),
        )
    })
}
