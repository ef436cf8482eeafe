//! `[[limiters.END.zones]]`: a limiter's honeycomb zones (material, cell direction, crush
//! strength, own lock-up strain) and their regions; the checks that they do not overlap and
//! leave no honeycomb without a zone.

use super::material::zone_material;
use super::range::{COORDINATE, CRUSH_STRENGTH};
use super::raw::{RawLimiter, RawRegion, RawZone, S};
use super::{check_name, Ctx, DeckError};
use crate::geometry::{HoneycombZone, Region, RigidCore, SolidOfRevolution, ZoneMap};
use crate::material::{CellDirection, Material};
use crate::units::Quantity;
use toml::Spanned;

/// The space a limiter's honeycomb fills: inside its envelope and outside its rigid core.
pub(super) struct Honeycomb<'a> {
    pub(super) envelope: &'a SolidOfRevolution,
    pub(super) core: &'a RigidCore,
}

impl Honeycomb<'_> {
    /// Whether the point (s, r) of the limiter's frame is honeycomb.
    fn holds(&self, s: f64, r: f64) -> bool {
        self.envelope.contains(s, r) && !self.core.contains(s, r)
    }

    /// The envelope's bounding box (s0 <= s < s1, 0 <= r < R_max).
    fn bounds(&self) -> Region {
        let (s0, s1) = self.envelope.s_range();
        Region {
            s_min: s0,
            s_max: s1,
            r_min: 0.0,
            r_max: self.envelope.max_radius(),
        }
    }
}

/// The zones of limiter table `r` (its header at `at_offset`, reported as `at`), in `space`: each
/// zone read ([`zone`]), then at most one rest zone, no overlap, and, without a rest zone, every
/// point of the honeycomb in a zone. `names` are the deck's materials; a zone's own lock-up
/// strain adds its material copy to `materials`.
pub(super) fn zones(
    ctx: &Ctx,
    r: &RawLimiter,
    at_offset: usize,
    names: &[String],
    materials: &mut Vec<Material>,
    space: &Honeycomb,
    at: &str,
) -> Result<ZoneMap, DeckError> {
    let raw = r.zones.clone().unwrap_or_default();
    if raw.is_empty() {
        return Err(ctx.err(
            at_offset,
            &format!("{at}.zones"),
            None,
            format!("missing: a limiter needs at least one honeycomb zone ([[{at}.zones]]), or an fd_curve"),
        ));
    }
    let mut out = Vec::new();
    for (i, zs) in raw.iter().enumerate() {
        let field = format!("{at}.zones[{i}]");
        let z = zone(ctx, zs, &field, names, materials, space, &out)?;
        out.push(z);
    }
    check_one_rest(ctx, &raw, &out, at)?;
    check_no_overlap(ctx, &raw, &out, space, at)?;
    let map = ZoneMap { zones: out };
    if !map.zones.iter().any(|z| z.rest) {
        check_covered(ctx, &raw, &map, space, at)?;
    }
    Ok(map)
}

/// One `[[limiters.END.zones]]` table (reported as `field`, e.g. `limiters.top.zones[1]`): its
/// material among `names`, cells, name (unique among the zones `done` before it), crush
/// strength, regions, own lock-up strain and rest flag.
fn zone(
    ctx: &Ctx,
    zs: &Spanned<RawZone>,
    field: &str,
    names: &[String],
    materials: &mut Vec<Material>,
    space: &Honeycomb,
    done: &[HoneycombZone],
) -> Result<HoneycombZone, DeckError> {
    let z = zs.get_ref();
    let f = |n: &str| format!("{field}.{n}");
    let mi = names
        .iter()
        .position(|n| n == z.material.get_ref())
        .ok_or_else(|| {
            ctx.err(
                z.material.span().start,
                &f("material"),
                Some(format!("\"{}\"", z.material.get_ref())),
                if names.is_empty() {
                    "no such material: the deck has no [materials.NAME] table; expected the name of one".to_string()
                } else {
                    format!("no such material; expected one of: {}", names.join(", "))
                },
            )
        })?;
    let cells = cells(ctx, &z.cells, &f("cells"))?;
    check_name(
        ctx,
        z.name.get_ref(),
        z.name.span().start,
        &f("name"),
        "zone",
    )?;
    let strength = ctx.pos_in(
        &z.crush_strength,
        Quantity::Pressure,
        &CRUSH_STRENGTH,
        &f("crush_strength"),
    )?;
    if done.iter().any(|o| &o.name == z.name.get_ref()) {
        return Err(ctx.err(
            z.name.span().start,
            &f("name"),
            Some(format!("\"{}\"", z.name.get_ref())),
            "zone names must be unique within a limiter",
        ));
    }
    let regions = z
        .regions()
        .iter()
        .enumerate()
        .map(|(j, g)| region(ctx, g, &f(&format!("regions[{j}]")), space))
        .collect::<Result<Vec<_>, _>>()?;
    let mi = match &z.lockup_strain {
        None => mi,
        Some(l) => zone_material(ctx, materials, mi, z.name.get_ref(), l, &f("lockup_strain"))?,
    };
    let rest = z.rest.as_ref().is_some_and(|r| *r.get_ref());
    if !rest && regions.is_empty() {
        // at `regions = []` when written, else at the zone's header
        let at = z
            .regions
            .as_ref()
            .map_or(zs.span().start, |r| r.span().start);
        return Err(ctx.err(
            at,
            &f("regions"),
            None,
            "a zone needs regions, or rest = true for the zone that fills the remaining honeycomb",
        ));
    }
    if let (true, Some(g)) = (rest, z.regions().first()) {
        return Err(ctx.err(
            z.rest.as_ref().map_or(g.span().start, |r| r.span().start),
            &f("rest"),
            Some("true".into()),
            "the rest zone takes all the remaining honeycomb and ignores regions; remove its regions, or remove rest = true",
        ));
    }
    Ok(HoneycombZone {
        name: z.name.get_ref().clone(),
        material: mi,
        cells,
        crush_strength: strength,
        regions,
        rest,
    })
}

/// `cells = "axial" | "radial" | "cross-core"`: the direction of the honeycomb's cells.
fn cells(ctx: &Ctx, c: &S, field: &str) -> Result<CellDirection, DeckError> {
    match c.get_ref().as_str() {
        "axial" => Ok(CellDirection::Axial),
        "radial" => Ok(CellDirection::Radial),
        "cross-core" | "crosscore" | "cross_core" => Ok(CellDirection::CrossCore),
        other => Err(ctx.err(
            c.span().start,
            field,
            Some(format!("\"{other}\"")),
            "expected \"axial\", \"radial\" or \"cross-core\"",
        )),
    }
}

/// One region of a zone (reported as `field`, e.g. `limiters.top.zones[1].regions[0]`): the
/// half-open box s_min <= s < s_max, r_min <= r < r_max (an omitted bound is open, r_min the
/// axis), not empty and holding some honeycomb of `space`.
fn region(
    ctx: &Ctx,
    g: &Spanned<RawRegion>,
    field: &str,
    space: &Honeycomb,
) -> Result<Region, DeckError> {
    let gr = g.get_ref();
    let f = |n: &str| format!("{field}.{n}");
    let b = |v: &Option<S>, n: &str, default: f64| -> Result<f64, DeckError> {
        match v {
            Some(v) => ctx.q_in(v, Quantity::Length, &COORDINATE, &f(n)),
            None => Ok(default),
        }
    };
    let region = Region {
        s_min: b(&gr.s_min, "s_min", f64::NEG_INFINITY)?,
        s_max: b(&gr.s_max, "s_max", f64::INFINITY)?,
        r_min: b(&gr.r_min, "r_min", 0.0)?,
        r_max: b(&gr.r_max, "r_max", f64::INFINITY)?,
    };
    // at the bound that makes the region empty (the upper one when both are given)
    let at_bound = |upper: &Option<S>, lower: &Option<S>, un: &str, ln: &str| {
        let spot = |v: &S, n: &str| (v.span().start, f(n), Some(format!("\"{}\"", v.get_ref())));
        match (upper, lower) {
            (Some(v), _) => spot(v, un),
            (None, Some(v)) => spot(v, ln),
            // both open: never empty
            (None, None) => (g.span().start, field.to_string(), None),
        }
    };
    if let (Some(v), true) = (&gr.r_min, region.r_min < 0.0) {
        return Err(ctx.err(
            v.span().start,
            &f("r_min"),
            Some(format!("\"{}\"", v.get_ref())),
            "a radius must not be negative; expected a length >= 0 (an omitted r_min is 0, the axis)",
        ));
    }
    if region.s_min >= region.s_max {
        let (off, field, value) = at_bound(&gr.s_max, &gr.s_min, "s_max", "s_min");
        return Err(ctx.err(
            off,
            &field,
            value,
            format!(
                "an empty region: s_max = {:.4} m is not above s_min = {:.4} m; expected s_min < s_max (a region is s_min <= s < s_max)",
                region.s_max, region.s_min
            ),
        ));
    }
    if region.r_min >= region.r_max {
        let (off, field, value) = at_bound(&gr.r_max, &gr.r_min, "r_max", "r_min");
        return Err(ctx.err(
            off,
            &field,
            value,
            format!(
                "an empty region: r_max = {:.4} m is not above r_min = {:.4} m; expected 0 <= r_min < r_max (a region is r_min <= r < r_max)",
                region.r_max, region.r_min
            ),
        ));
    }
    if !region_has_honeycomb(&region, space) {
        return Err(ctx.err(
            g.span().start,
            field,
            None,
            "the region holds no honeycomb: it lies outside the envelope or inside the backbone/overpack",
        ));
    }
    Ok(region)
}

/// At most one zone of a limiter is the rest zone (`rest = true`).
fn check_one_rest(
    ctx: &Ctx,
    raw: &[Spanned<RawZone>],
    out: &[HoneycombZone],
    at: &str,
) -> Result<(), DeckError> {
    let rests: Vec<usize> = out
        .iter()
        .enumerate()
        .filter(|(_, z)| z.rest)
        .map(|(i, _)| i)
        .collect();
    if rests.len() <= 1 {
        return Ok(());
    }
    let rest_at = |i: usize| {
        raw[i]
            .get_ref()
            .rest
            .as_ref()
            .map_or(raw[i].span().start, |r| r.span().start)
    };
    let (first_line, _) = ctx.loc(rest_at(rests[0]));
    Err(ctx.err(
        rest_at(rests[1]),
        &format!("{at}.zones[{}].rest", rests[1]),
        Some("true".into()),
        format!(
            "zone '{}' (line {first_line}) is already the rest zone; only one zone may be the rest zone",
            out[rests[0]].name
        ),
    ))
}

/// No two zones overlap within the envelope's bounding box (regions are half-open, so a shared
/// edge is not an overlap).
fn check_no_overlap(
    ctx: &Ctx,
    raw: &[Spanned<RawZone>],
    out: &[HoneycombZone],
    space: &Honeycomb,
    at: &str,
) -> Result<(), DeckError> {
    let bounds = space.bounds();
    let tol = 1e-12 * (bounds.s_max - bounds.s_min) * bounds.r_max;
    for i in 0..out.len() {
        for j in i + 1..out.len() {
            for (ai, a) in out[i].regions.iter().enumerate() {
                for (bi, b) in out[j].regions.iter().enumerate() {
                    if a.overlap(b, &bounds) > tol {
                        let here = raw[j]
                            .get_ref()
                            .regions()
                            .get(bi)
                            .map_or(raw[j].span().start, |g| g.span().start);
                        return Err(ctx.err(
                            here,
                            &format!("{at}.zones[{j}].regions[{bi}]"),
                            None,
                            format!(
                                "zone '{}' overlaps zone '{}' ({at}.zones[{i}].regions[{ai}]) inside the envelope; zones must not overlap (regions are half-open: s_min <= s < s_max, r_min <= r < r_max, so a shared edge is not an overlap)",
                                out[j].name, out[i].name
                            ),
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Every point of the honeycomb belongs to a zone (checked on a 120 x 120 grid of cell centres
/// over the envelope's bounding box), when no zone is the rest zone.
fn check_covered(
    ctx: &Ctx,
    raw: &[Spanned<RawZone>],
    map: &ZoneMap,
    space: &Honeycomb,
    at: &str,
) -> Result<(), DeckError> {
    let bounds = space.bounds();
    let (s0, s1) = (bounds.s_min, bounds.s_max);
    let n = 120;
    for a in 0..n {
        for b in 0..n {
            let s = s0 + (s1 - s0) * (a as f64 + 0.5) / n as f64;
            let rr = bounds.r_max * (b as f64 + 0.5) / n as f64;
            if space.holds(s, rr) && map.zone_at(s, rr).is_none() {
                return Err(ctx.err(
                    raw[0].span().start,
                    &format!("{at}.zones"),
                    None,
                    format!("the honeycomb at s = {s:.4} m, r = {rr:.4} m belongs to no zone; add a region or mark one zone rest = true"),
                ));
            }
        }
    }
    Ok(())
}

/// Whether a region contains honeycomb (a point inside the envelope and outside the core), by
/// sampling it on a grid clipped to the envelope's bounding box.
fn region_has_honeycomb(g: &Region, space: &Honeycomb) -> bool {
    let (s0, s1) = space.envelope.s_range();
    let (a, b) = (g.s_min.max(s0), g.s_max.min(s1));
    let (c, d) = (g.r_min.max(0.0), g.r_max.min(space.envelope.max_radius()));
    if a >= b || c >= d {
        return false;
    }
    let n = 40;
    (0..n).any(|i| {
        (0..n).any(|j| {
            let s = a + (b - a) * (i as f64 + 0.5) / n as f64;
            let r = c + (d - c) * (j as f64 + 0.5) / n as f64;
            space.holds(s, r)
        })
    })
}
