//! Tolerance cases (paper section 2, step 6): every combination of crush-strength factors, weight
//! factors and temperatures, applied to the package.

use super::spec::{DesignSpec, ZoneCoupling, ZERO_CELSIUS};
use super::DesignError;
use crate::package::Package;
use serde::Serialize;

/// One tolerance case: a factor on each zone's crush strength (in the order of the top
/// limiter's zones), a factor on the weight and a temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceCase {
    /// index of the strength set (crush factors x temperature): cases sharing it share F-d curves
    pub strength_set: usize,
    /// factor on each zone's nominal crush strength, by zone (top limiter order)
    pub zone_factors: Vec<f64>,
    /// the common crush factor when all zones take the same one, else None
    pub crush_factor: Option<f64>,
    /// factor on the package mass and inertia
    pub weight_factor: f64,
    /// temperature (K)
    pub temperature: f64,
    /// short label, e.g. "crush x1.10, weight x0.95, -29 C"
    pub label: String,
}

/// Zone names of the package (top limiter order; the bottom limiter's zones are matched by name).
pub fn zone_names(p: &Package) -> Vec<String> {
    p.limiters[0]
        .geometry
        .zones
        .zones
        .iter()
        .map(|z| z.name.clone())
        .collect()
}

/// The crush-factor vectors (one factor per zone): "together" takes the k-th factor of every
/// list, "independent" the Cartesian product of the lists.
pub fn crush_sets(spec: &DesignSpec, zones: &[String]) -> Vec<Vec<f64>> {
    let list = |z: &str| -> &[f64] {
        spec.zone_factors
            .iter()
            .find(|f| f.zone == z)
            .map_or(spec.crush_factors.as_slice(), |f| f.factors.as_slice())
    };
    match spec.coupling {
        ZoneCoupling::Together => (0..spec.crush_factors.len())
            .map(|k| zones.iter().map(|z| list(z)[k]).collect())
            .collect(),
        ZoneCoupling::Independent => {
            let mut out: Vec<Vec<f64>> = vec![Vec::new()];
            for z in zones {
                out = out
                    .into_iter()
                    .flat_map(|v| {
                        list(z).iter().map(move |&f| {
                            let mut w = v.clone();
                            w.push(f);
                            w
                        })
                    })
                    .collect();
            }
            out
        }
    }
}

/// Temperature in Celsius for labels: T\[C\] = T\[K\] - 273.15.
pub fn celsius(t_kelvin: f64) -> f64 {
    t_kelvin - ZERO_CELSIUS
}

/// All tolerance cases, in the order crush set x temperature x weight. Checks that every zone's
/// crush strength stays positive in every case (zone factor x the material's temperature
/// factor) and that every zone named in the spec exists, before any computation.
pub fn tolerance_cases(p: &Package, spec: &DesignSpec) -> Result<Vec<ToleranceCase>, DesignError> {
    spec.validate()?;
    let zones = zone_names(p);
    for z in &spec.zone_factors {
        if !zones.contains(&z.zone) {
            return Err(DesignError::Spec(format!(
                "design.zone_factors.{}: no such zone; the package's zones are {}",
                z.zone,
                zones.join(", ")
            )));
        }
    }
    let sets = crush_sets(spec, &zones);
    let mut out = Vec::new();
    let mut set = 0;
    for factors in &sets {
        for &t in &spec.temperatures {
            for &w in &spec.weight_factors {
                let common = factors
                    .iter()
                    .all(|f| *f == factors[0])
                    .then_some(factors[0]);
                let crush = match common {
                    Some(c) => format!("crush x{c:.2}"),
                    None => format!(
                        "crush {}",
                        zones
                            .iter()
                            .zip(factors)
                            .map(|(z, f)| format!("{z} x{f:.2}"))
                            .collect::<Vec<_>>()
                            .join(" ")
                    ),
                };
                let case = ToleranceCase {
                    strength_set: set,
                    zone_factors: factors.clone(),
                    crush_factor: common,
                    weight_factor: w,
                    temperature: t,
                    label: format!("{crush}, weight x{w:.2}, {:.0} C", celsius(t)),
                };
                apply_case(p, &case)?;
                out.push(case);
            }
            set += 1;
        }
    }
    Ok(out)
}

/// The package of a tolerance case:
///
/// ```text
///   p_c(zone) = p_c,nominal(zone) x f_zone x f_T(material, T)      (crush strengths)
///   M = M_nominal x f_w,   I = I_nominal x f_w                      (weight)
/// ```
///
/// The limiters' own masses are unchanged (the weight tolerance is on the cask and contents).
/// Errors when a crush strength would not be positive and finite.
pub fn apply_case(p: &Package, case: &ToleranceCase) -> Result<Package, DesignError> {
    let names = zone_names(p);
    let mut q = p.clone();
    for lim in q.limiters.iter_mut() {
        for z in lim.geometry.zones.zones.iter_mut() {
            let f = names
                .iter()
                .position(|n| *n == z.name)
                .and_then(|i| case.zone_factors.get(i).copied())
                .unwrap_or(1.0);
            let ft = p
                .materials
                .get(z.material)
                .map_or(1.0, |m| m.temperature_factor_at(case.temperature));
            let s = z.crush_strength * f * ft;
            if !(s.is_finite() && s > 0.0) {
                return Err(DesignError::NonPositiveStrength {
                    case: case.label.clone(),
                    zone: z.name.clone(),
                    value: s,
                });
            }
            z.crush_strength = s;
        }
    }
    q.mass *= case.weight_factor;
    q.inertia *= case.weight_factor;
    let limiters: f64 = q.limiters.iter().map(|l| l.mass).sum();
    if q.mass.is_nan() || q.mass <= limiters {
        return Err(DesignError::Spec(format!(
            "{}: the package mass {} kg would not exceed the limiters' {} kg",
            case.label, q.mass, limiters
        )));
    }
    Ok(q)
}

/// The nominal case: every factor 1, ambient temperature.
pub fn nominal_case(p: &Package, spec: &DesignSpec) -> ToleranceCase {
    ToleranceCase {
        strength_set: usize::MAX,
        zone_factors: vec![1.0; zone_names(p).len()],
        crush_factor: Some(1.0),
        weight_factor: 1.0,
        temperature: spec.ambient,
        label: format!(
            "nominal (crush x1.00, weight x1.00, {:.0} C)",
            celsius(spec.ambient)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::spec::ZoneFactors;

    #[test]
    fn together_takes_the_kth_factor_and_independent_the_product() {
        let zones: Vec<String> = ["E", "K", "S"].iter().map(|s| s.to_string()).collect();
        let mut spec = DesignSpec {
            zone_factors: vec![ZoneFactors {
                zone: "K".into(),
                factors: vec![0.8, 1.0, 1.2],
            }],
            ..DesignSpec::default()
        };
        let t = crush_sets(&spec, &zones);
        assert_eq!(
            t,
            vec![
                vec![0.9, 0.8, 0.9],
                vec![1.0, 1.0, 1.0],
                vec![1.1, 1.2, 1.1]
            ]
        );
        spec.coupling = ZoneCoupling::Independent;
        let i = crush_sets(&spec, &zones);
        assert_eq!(i.len(), 27);
        assert!(i.contains(&vec![0.9, 1.2, 1.1]));
        // every combination once
        let mut j = i.clone();
        j.sort_by(|a, b| a.partial_cmp(b).unwrap());
        j.dedup();
        assert_eq!(j.len(), 27);
    }

    #[test]
    fn a_case_scales_strengths_by_zone_and_temperature_and_the_weight() {
        let mut p = crate::deck::builtin_example().unwrap();
        // a temperature table: factor 1.2 at 244.15 K (-29 C), 1.0 at 311.15 K (38 C), on every
        // material (a zone with its own lock-up strain has its own copy of the material)
        for m in p.materials.iter_mut() {
            m.temperature_factor = vec![(244.15, 1.2), (311.15, 1.0)];
        }
        let case = ToleranceCase {
            strength_set: 0,
            zone_factors: vec![1.1, 1.0, 0.9],
            crush_factor: None,
            weight_factor: 1.05,
            temperature: 244.15,
            label: "x".into(),
        };
        let q = apply_case(&p, &case).unwrap();
        for (l0, l1) in p.limiters.iter().zip(&q.limiters) {
            for (k, (a, b)) in l0
                .geometry
                .zones
                .zones
                .iter()
                .zip(&l1.geometry.zones.zones)
                .enumerate()
            {
                let f = [1.1, 1.0, 0.9][k] * 1.2;
                assert!((b.crush_strength - a.crush_strength * f).abs() < 1e-9 * a.crush_strength);
            }
            assert_eq!(l0.mass, l1.mass);
        }
        assert!((q.mass - 1.05 * p.mass).abs() < 1e-9 * p.mass);
        assert!((q.inertia - 1.05 * p.inertia).abs() < 1e-9 * p.inertia);
    }
}
