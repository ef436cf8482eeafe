//! `[limiters.top]`, `[limiters.bottom]` and `[crush]`: a limiter's mass, unloading line,
//! envelope, rigid core (overpack end and backbone), attachment, user F-d curve and zones; the
//! strain measure of the crush model.

use super::csv::fd_curve;
use super::package::solid;
use super::range::{COORDINATE, FORCE};
use super::raw::{RawCrush, RawLimiter, S};
use super::zones::zones;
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
pub(super) fn rigid_within(part: &SolidOfRevolution, s0: f64) -> Option<SolidOfRevolution> {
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

#[allow(clippy::too_many_arguments)]
pub(super) fn limiter(
    ctx: &Ctx,
    r: &RawLimiter,
    at_offset: usize,
    end: End,
    loads: &Loads,
    names: &[String],
    materials: &mut Vec<Material>,
    overpack: &SolidOfRevolution,
    overpack_at: usize,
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
    let (s0, s1) = envelope.s_range();
    // the elastic spring-back F / k_u of the unloading line at the acceptance deceleration must
    // be shorter than the limiter itself: a softer line is not an unloading line (and makes the
    // drop's elastic energy F^2 / 2 k_u overflow)
    let size = (s1 - s0).max(envelope.max_radius());
    let force = loads.mass * loads.peak_g * G0;
    let k_min = force / size;
    if k_u < k_min {
        return Err(ctx.err(
            k_u_raw.span().start,
            &f("unloading_stiffness"),
            Some(format!("\"{}\"", k_u_raw.get_ref())),
            format!(
                "an unloading line this soft is not physical: at the acceptance deceleration the package's force M x peak_g = {force:.4e} N would spring back F / k_u = {:.4e} m, more than the limiter's size {size:.4} m (the larger of its envelope's length and radius); expected a stiffness of at least {k_min:.4e} N/m ({:.4e} lbf/in), e.g. \"2e7 lbf/in\" for a 130 t package",
                force / k_u,
                k_min / (crate::units::POUND_FORCE / crate::units::INCH)
            ),
        ));
    }
    let centroid_s = match &r.centroid {
        Some(c) => {
            let v = ctx.q_in(c, Quantity::Length, &COORDINATE, &f("centroid"))?;
            if v < s0 || v > s1 {
                return Err(ctx.err(
                    c.span().start,
                    &f("centroid"),
                    Some(format!("\"{}\"", c.get_ref())),
                    format!("the limiter's centre of mass must lie within its envelope, s from {s0:.4} m to {s1:.4} m (this limiter's frame); expected a length"),
                ));
            }
            v
        }
        None => 0.5 * (s0 + s1),
    };
    // the overpack in this limiter's frame (s = sign x), cut to the envelope's range
    let op_local = SolidOfRevolution {
        profile: {
            let mut v: Vec<(f64, f64)> = overpack
                .profile
                .iter()
                .map(|&(x, rr)| (end.sign() * x, rr))
                .collect();
            if end == End::Bottom {
                v.reverse();
            }
            v
        },
    };
    // each rigid part with the deck field and offset that describe it
    let mut parts = Vec::new();
    let mut sources: Vec<(String, usize)> = Vec::new();
    if let Some(p) = rigid_within(&op_local, s0) {
        parts.push(p);
        sources.push(("overpack.profile".to_string(), overpack_at));
    }
    let backbone = r.backbone.clone().unwrap_or_default();
    for (i, b) in backbone.iter().enumerate() {
        let name = f(&format!("backbone[{i}]"));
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
            &f("envelope"),
            None,
            format!(
                "nothing rigid behind the honeycomb: the envelope starts at s = {s0:.4} m, beyond the overpack's end at s = {op_end:.4} m (this limiter's frame), and no backbone part lies within it; expected an envelope that starts at or before the overpack's end (an end pad starts exactly there) or a backbone part inside it"
            ),
        ));
    }
    let core = RigidCore { parts };
    // the backbone and overpack must stay inside the envelope: R_part(s) <= R_env(s). Both are
    // piecewise linear, so checking at every vertex of both (and just inside each vertex, for
    // flat faces) and on a fine grid is enough.
    for (p, (name, offset)) in core.parts.iter().zip(&sources) {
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
                        "{what} pokes through the envelope of {at} at s = {:.4} m (its radius {:.4} m, envelope radius {}); the envelope ({}) must enclose the backbone and the overpack end over its length",
                        s,
                        rc,
                        re.map_or("none: beyond the envelope's end".to_string(), |v| format!("{v:.4} m")),
                        f("envelope"),
                    ),
                ));
            }
        }
    }
    let attachment = match &r.attachment {
        Some(a) => Some(Attachment {
            axial: ctx.pos_in(
                &a.get_ref().axial,
                Quantity::Force,
                &FORCE,
                &f("attachment.axial"),
            )?,
            transverse: ctx.pos_in(
                &a.get_ref().transverse,
                Quantity::Force,
                &FORCE,
                &f("attachment.transverse"),
            )?,
        }),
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
            names,
            materials,
            &f("fd_curve"),
        )?),
        None => None,
    };
    let zones = if tabulated.is_some() && r.zones.is_none() {
        ZoneMap { zones: Vec::new() }
    } else {
        zones(ctx, r, at_offset, names, materials, &envelope, &core, at)?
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
