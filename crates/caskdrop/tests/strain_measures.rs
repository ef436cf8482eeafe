//! The three strain measures of the crush model (issue 13): `local` reduces to `total` where
//! every footprint column has the same honeycomb thickness and enters at once (a flat end on a
//! flat core), and where they differ they differ as their definitions say.

use caskdrop::crush::{CrushCurve, CrushSettings, StrainMeasure};
use caskdrop::deck::parse_deck;
use caskdrop::package::Package;
mod support;
use support::TestDeck;

/// A deck in SI: a cylindrical envelope r 1 m from s 1.5 m to 3 m, a backbone disk of radius
/// `backbone_r` from s 2 m to 2.5 m (0.5 m of honeycomb under it at the end face), one
/// cross-core zone with the analytic law (eps_e 0.02, eps_L 0.6, k 20).
fn deck_with(strain: &str, backbone_r: &str) -> Package {
    let d = TestDeck {
        material: (
            "hc",
            "elastic_strain = 0.02\nlockup_strain = 0.6\nlockup_stiffness = 20.0\ntransverse_ratio = 1.0\ndynamic = { constant = 1.0 }".into(),
        ),
        backbone: Some(format!(
            "[[[\"2 m\", \"{backbone_r}\"], [\"2.5 m\", \"{backbone_r}\"]]]"
        )),
        extra: format!("[crush]\nstrain = \"{strain}\""),
        ..TestDeck::plastic(r#"[["1.5 m", "1 m"], ["3 m", "1 m"]]"#)
    };
    parse_deck(&d.text(), "test.toml", None).expect("test deck is valid")
}

/// The backbone as wide as the envelope: every column of the end face has 0.5 m of honeycomb.
fn deck(strain: &str) -> Package {
    deck_with(strain, "1 m")
}

fn curve(p: &Package, theta_deg: f64) -> CrushCurve {
    CrushCurve::compute(
        &p.limiters[0].geometry,
        &p.materials,
        theta_deg.to_radians(),
        CrushSettings::default(),
    )
    .expect("curve")
}

#[test]
fn the_deck_names_the_measure_and_refuses_an_unknown_one() {
    for m in StrainMeasure::ALL {
        assert_eq!(deck(m.text()).limiters[1].geometry.strain, m);
    }
    let src = r#"[crush]
strain = "mean""#;
    let text =
        caskdrop::deck::HISTAR100_START_TOML.replace("[package]", &format!("{src}\n[package]"));
    let e = parse_deck(&text, "x.toml", None).expect_err("unknown measure");
    let msg = e.to_string();
    assert!(msg.contains("crush.strain") && msg.contains("\"mean\"") && msg.contains("local"));
}

#[test]
fn local_is_total_for_a_flat_end_on_a_flat_core() {
    // end drop: every column has h_e = h_i = 0 and thickness 0.5 m, so eps_c = (d_ext + d_int) / T
    let total = curve(&deck("total"), 90.0);
    let local = curve(&deck("local"), 90.0);
    assert!((total.available - 0.5).abs() < 1e-12);
    // the curve runs through the elastic rise, the plateau and lock-up (p = 21 p_c at eps = 1)
    let end = *total.force.last().unwrap();
    assert!(end > 15.0 * total.force[total.force.len() / 2]);
    for k in 0..total.d.len() {
        let (a, b) = (total.force[k], local.force[k]);
        // (the interfaces have equal areas, so the inequality test ties and rounding may pick
        // the other site: the force is the same either way)
        assert!(
            (a - b).abs() <= 1e-12 * a.abs().max(1.0),
            "k {k}: total {a} N, local {b} N"
        );
    }
    // lock-up onset at eps_L T = 0.3 m in both (the local one on the 0.5 m / 400 grid)
    assert!((total.lockup_crush - 0.3).abs() < 1e-12);
    assert!((local.lockup_crush - 0.3).abs() <= 0.5 / 400.0 + 1e-12);
    // 10 % surcharge: 1 + 20 x^2 = 1.1, x = (eps - 0.6) / 0.4
    let eps = 0.6 + 0.4 * (0.1f64 / 20.0).sqrt();
    assert!((total.stiffening_crush - eps * 0.5).abs() <= 0.5 / 400.0 + 1e-12);
    assert!((local.stiffening_crush - total.stiffening_crush).abs() < 1e-12);
}

#[test]
fn per_interface_strain_is_each_interfaces_own_crush() {
    // end drop on a flat face: both interfaces have the end face's area pi R^2. Per interface,
    // the external one crushes (the inequality test keeps the site on a tie) until its own
    // strain passes eps_L = 0.6 and its force rises above the internal plateau; then the
    // internal one, still at strain 0, takes the rest (0.5 - 0.3 = 0.2 m, strain 0.4 < eps_L),
    // so lock-up never carries the force and the curve ends on the plateau
    let c = curve(&deck("per-interface"), 90.0);
    // (both interfaces first rise through the elastic part together, eps_e T = 0.01 m each:
    // the internal one holds up to 0.01 m when the external one reaches 0.3 m)
    let grid = 0.5 / 400.0;
    let elastic = 0.02 * 0.5;
    assert!(
        c.lockup_crush >= 0.3 && c.lockup_crush <= 0.3 + elastic + grid,
        "{}",
        c.lockup_crush
    );
    assert_eq!(c.stiffening_crush, c.available);
    let last = c.d.len() - 1;
    assert!(
        (c.d_int[last] - 0.2).abs() <= elastic + 3.0 * grid,
        "d_int {}",
        c.d_int[last]
    );
    let plateau = 1e6 * std::f64::consts::PI;
    assert!(
        (c.force[last] - plateau).abs() < 0.02 * plateau,
        "{} N",
        c.force[last]
    );
    // total: the same crush locks the whole face up, 21 p_c at d = T
    let t = curve(&deck("total"), 90.0);
    assert!((t.force[last] - 21.0 * plateau).abs() < 0.02 * 21.0 * plateau);
}

#[test]
fn local_strain_locks_up_later_in_a_side_drop() {
    // side drop: the column under the axis (thickness T, crush d) locks at eps_L T like the total
    // measure, but the columns off it are thicker and less crushed, so the footprint's force
    // stiffens later
    let total = curve(&deck_with("total", "0.5 m"), 0.0);
    let local = curve(&deck_with("local", "0.5 m"), 0.0);
    assert!((local.available - total.available).abs() < 1e-12);
    let grid = local.available / 400.0;
    // onset: the centre column reaches eps_L at total crush eps_L T (a few grid steps, the
    // sampled columns' centres lie off the axis)
    assert!(
        (local.lockup_crush - total.lockup_crush).abs() <= 0.02 * total.available + grid,
        "onset local {} m, total {} m",
        local.lockup_crush,
        total.lockup_crush
    );
    assert!(
        local.stiffening_crush > total.stiffening_crush + 0.05 * total.available,
        "stiffening local {} m, total {} m",
        local.stiffening_crush,
        total.stiffening_crush
    );
    // on the plateau (strain 0.3) the measures agree within the elastic rise of the entering
    // columns (their strain is below eps_e = 0.02 over a thin rim)
    let k = 120;
    let (a, b) = (total.force[k], local.force[k]);
    assert!(
        b <= a * (1.0 + 1e-9) && b > 0.9 * a,
        "k {k}: total {a} N, local {b} N"
    );
}

#[test]
fn the_preset_gives_the_lockup_strain_unless_the_deck_does() {
    use caskdrop::material::{preset, PressureLaw};
    let base = caskdrop::deck::HISTAR100_START_TOML;
    let with_preset = base.replacen(
        "lockup_strain = 0.65",
        "preset = \"al5052-honeycomb\"\nlockup_strain = 0.65",
        1,
    );
    // an explicit lockup_strain wins over the preset's
    let p = parse_deck(&with_preset, "x.toml", None).expect("deck");
    let lock = |p: &Package| match &p.materials[0].law {
        PressureLaw::Analytic { lockup_strain, .. } => *lockup_strain,
        _ => f64::NAN,
    };
    assert_eq!(lock(&p), 0.65);
    // without it, the preset's coupon value
    let only = with_preset.replacen("\nlockup_strain = 0.65", "", 1);
    let q = parse_deck(&only, "x.toml", None).expect("deck");
    let pr = preset("al5052-honeycomb").expect("preset");
    assert_eq!(lock(&q), pr.lockup_strain);
    assert!(pr.lockup_range.0 <= pr.lockup_strain && pr.lockup_strain <= pr.lockup_range.1);
    assert!(pr.source.contains("doi:"));
    // an unknown preset names the field, the value and the known ones
    let bad = only.replacen("al5052-honeycomb", "al3003", 1);
    let e = parse_deck(&bad, "x.toml", None)
        .expect_err("unknown")
        .to_string();
    assert!(
        e.contains("preset") && e.contains("al3003") && e.contains("al5052-honeycomb"),
        "{e}"
    );
}

#[test]
fn a_measurement_is_placed_in_the_slapdown_band() {
    use caskdrop::validation::DecelBand;
    // the band runs from the smaller to the larger of the CG's and the struck end's readings
    let b = DecelBand::new("D1", 20.0, 70.0, 49.0);
    assert_eq!((b.verdict, b.outside_percent), ("inside", 0.0));
    let b = DecelBand::new("D1", 70.0, 20.0, 10.0);
    assert_eq!(b.verdict, "below");
    assert!((b.outside_percent - (-50.0)).abs() < 1e-12);
    let b = DecelBand::new("D2", 20.0, 40.0, 50.0);
    assert_eq!(b.verdict, "above");
    assert!((b.outside_percent - 25.0).abs() < 1e-12);
}
