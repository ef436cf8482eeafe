//! Quantities with units at the boundary, SI `f64` inside.
//!
//! A dimensioned value is written as a number followed by a unit expression, for example
//! `"128 in"`, `"2500 psi"`, `"282000 lb"`, `"9 m"`, `"17.2 MPa"`, `"127 t"`,
//! `"1.443e9 lb in^2"`, `"5e6 lbf/in"`. A unit expression is a product of unit symbols, each with
//! an optional integer power (`in^2`, `s^-1`), with at most one `/` (everything after it is in the
//! denominator). The value is converted to SI with the unit's exact factor and its dimension is
//! checked against the [`Quantity`] expected: `"12 psi"` where a length is expected is an error.
//!
//! Temperatures are affine and handled on their own: `"-29 C"`, `"100 F"`, `"300 K"`.

use std::fmt;

/// Standard acceleration of gravity g0 = 9.80665 m/s^2 (exact, by definition).
pub const G0: f64 = 9.806_65;
/// One inch in metres (exact).
pub const INCH: f64 = 0.0254;
/// One foot in metres (exact).
pub const FOOT: f64 = 0.3048;
/// One pound mass in kilograms (exact).
pub const POUND_MASS: f64 = 0.453_592_37;
/// One pound force in newtons: lbf = lb x g0 (exact).
pub const POUND_FORCE: f64 = POUND_MASS * G0;
/// One psi in pascals: lbf / in^2.
pub const PSI: f64 = POUND_FORCE / (INCH * INCH);

/// Physical dimension as exponents of mass, length and time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dim {
    /// exponent of mass
    pub m: i8,
    /// exponent of length
    pub l: i8,
    /// exponent of time
    pub t: i8,
}

impl Dim {
    const fn new(m: i8, l: i8, t: i8) -> Self {
        Dim { m, l, t }
    }
    // saturating: an absurd power (in^127 in^127) gives a dimension no quantity has, not a panic
    fn pow(self, p: i8) -> Self {
        Dim::new(
            self.m.saturating_mul(p),
            self.l.saturating_mul(p),
            self.t.saturating_mul(p),
        )
    }
    fn mul(self, o: Dim) -> Self {
        Dim::new(
            self.m.saturating_add(o.m),
            self.l.saturating_add(o.l),
            self.t.saturating_add(o.t),
        )
    }
}

/// The kinds of quantity a deck or a command line can hold, each with its SI unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// length, m
    Length,
    /// mass, kg
    Mass,
    /// pressure or stress, Pa
    Pressure,
    /// force, N
    Force,
    /// mass moment of inertia, kg m^2
    Inertia,
    /// stiffness, N/m
    Stiffness,
    /// velocity, m/s
    Velocity,
    /// acceleration, m/s^2 (`g` means g0 here)
    Acceleration,
    /// time, s
    Time,
    /// frequency, Hz
    Frequency,
    /// inverse velocity, s/m (slope of the dynamic multiplier z = a + b v)
    InverseVelocity,
    /// plane angle, rad (`deg` or `rad`)
    Angle,
    /// temperature, K (`C`, `F`, `K`)
    Temperature,
}

impl Quantity {
    /// The dimension of the quantity (angles and temperatures are special-cased).
    pub fn dim(self) -> Dim {
        match self {
            Quantity::Length => Dim::new(0, 1, 0),
            Quantity::Mass => Dim::new(1, 0, 0),
            Quantity::Pressure => Dim::new(1, -1, -2),
            Quantity::Force => Dim::new(1, 1, -2),
            Quantity::Inertia => Dim::new(1, 2, 0),
            Quantity::Stiffness => Dim::new(1, 0, -2),
            Quantity::Velocity => Dim::new(0, 1, -1),
            Quantity::Acceleration => Dim::new(0, 1, -2),
            Quantity::Time => Dim::new(0, 0, 1),
            Quantity::Frequency => Dim::new(0, 0, -1),
            Quantity::InverseVelocity => Dim::new(0, -1, 1),
            Quantity::Angle | Quantity::Temperature => Dim::new(0, 0, 0),
        }
    }

    /// Human name with SI unit and US customary examples, used in error messages.
    pub fn expected(self) -> &'static str {
        match self {
            Quantity::Length => "a length, e.g. \"128 in\", \"3.25 m\", \"10 ft\", \"250 mm\"",
            Quantity::Mass => "a mass, e.g. \"282000 lb\", \"127 t\", \"1500 kg\"",
            Quantity::Pressure => "a pressure, e.g. \"2500 psi\", \"17.2 MPa\", \"2 ksi\"",
            Quantity::Force => "a force, e.g. \"1e6 lbf\", \"4.5 MN\", \"200 kip\"",
            Quantity::Inertia => {
                "a mass moment of inertia, e.g. \"1.443e9 lb in^2\", \"4.2e5 kg m^2\""
            }
            Quantity::Stiffness => "a stiffness, e.g. \"5e7 lbf/in\", \"9e9 N/m\", \"2 MN/mm\"",
            Quantity::Velocity => "a velocity, e.g. \"13.3 m/s\", \"44 ft/s\"",
            Quantity::Acceleration => "an acceleration, e.g. \"60 g\", \"9.81 m/s^2\"",
            Quantity::Time => "a time, e.g. \"40 ms\", \"0.04 s\"",
            Quantity::Frequency => "a frequency, e.g. \"300 Hz\", \"1 kHz\"",
            Quantity::InverseVelocity => "an inverse velocity, e.g. \"0.01 s/m\", \"0.003 s/ft\"",
            Quantity::Angle => "an angle, e.g. \"67.5 deg\", \"1.178 rad\"",
            Quantity::Temperature => "a temperature, e.g. \"-29 C\", \"100 F\", \"300 K\"",
        }
    }

    /// SI unit symbol.
    pub fn si_unit(self) -> &'static str {
        match self {
            Quantity::Length => "m",
            Quantity::Mass => "kg",
            Quantity::Pressure => "Pa",
            Quantity::Force => "N",
            Quantity::Inertia => "kg m^2",
            Quantity::Stiffness => "N/m",
            Quantity::Velocity => "m/s",
            Quantity::Acceleration => "m/s^2",
            Quantity::Time => "s",
            Quantity::Frequency => "Hz",
            Quantity::InverseVelocity => "s/m",
            Quantity::Angle => "rad",
            Quantity::Temperature => "K",
        }
    }
}

/// Why a quantity string could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// The text does not start with a number.
    #[error("'{text}' does not start with a number; expected {expected}")]
    NoNumber {
        /// the text
        text: String,
        /// what was expected
        expected: &'static str,
    },
    /// A number without a unit.
    #[error("'{text}' has no unit; expected {expected}")]
    NoUnit {
        /// the text
        text: String,
        /// what was expected
        expected: &'static str,
    },
    /// An unknown unit symbol.
    #[error("unknown unit '{unit}' in '{text}'; expected {expected}")]
    UnknownUnit {
        /// the unit symbol
        unit: String,
        /// the text
        text: String,
        /// what was expected
        expected: &'static str,
    },
    /// The unit's dimension does not fit the quantity.
    #[error("'{text}' is not {expected}")]
    WrongDimension {
        /// the text
        text: String,
        /// what was expected
        expected: &'static str,
    },
    /// The value is not finite (or overflows, or underflows to zero, in SI units).
    #[error("'{text}' is not a finite number (or is out of range once converted to SI); expected {expected}")]
    NotFinite {
        /// the text
        text: String,
        /// what was expected
        expected: &'static str,
    },
}

/// Factor to SI and dimension of one unit symbol (no power), given the quantity expected
/// (the symbol `g` is g0 for an acceleration and the gram otherwise).
fn unit_symbol(sym: &str, q: Quantity) -> Option<(f64, Dim)> {
    let len = Dim::new(0, 1, 0);
    let mass = Dim::new(1, 0, 0);
    let time = Dim::new(0, 0, 1);
    let force = Dim::new(1, 1, -2);
    let pres = Dim::new(1, -1, -2);
    let none = Dim::new(0, 0, 0);
    let acc = Dim::new(0, 1, -2);
    Some(match sym {
        "m" => (1.0, len),
        "mm" => (1e-3, len),
        "cm" => (1e-2, len),
        "km" => (1e3, len),
        "in" | "inch" | "inches" => (INCH, len),
        "ft" | "foot" | "feet" => (FOOT, len),
        "kg" => (1.0, mass),
        "t" | "tonne" => (1e3, mass),
        "lb" | "lbm" => (POUND_MASS, mass),
        "kip_m" => (1e3 * POUND_MASS, mass),
        "ton" => (2000.0 * POUND_MASS, mass),
        "g" if q == Quantity::Acceleration => (G0, acc),
        "g" => (1e-3, mass),
        "s" => (1.0, time),
        "ms" => (1e-3, time),
        "us" => (1e-6, time),
        "min" => (60.0, time),
        "Hz" => (1.0, Dim::new(0, 0, -1)),
        "kHz" => (1e3, Dim::new(0, 0, -1)),
        "MHz" => (1e6, Dim::new(0, 0, -1)),
        "N" => (1.0, force),
        "kN" => (1e3, force),
        "MN" => (1e6, force),
        "lbf" => (POUND_FORCE, force),
        "kip" | "kips" => (1e3 * POUND_FORCE, force),
        "Pa" => (1.0, pres),
        "kPa" => (1e3, pres),
        "MPa" => (1e6, pres),
        "GPa" => (1e9, pres),
        "bar" => (1e5, pres),
        "psi" => (PSI, pres),
        "ksi" => (1e3 * PSI, pres),
        "psf" => (POUND_FORCE / (FOOT * FOOT), pres),
        "g0" => (G0, acc),
        "1" => (1.0, none),
        _ => return None,
    })
}

/// Parse a unit expression such as `lb in^2`, `lbf/in`, `m/s^2`, `kg*m^2` into (factor, dim).
fn parse_unit_expr(expr: &str, text: &str, q: Quantity) -> Result<(f64, Dim), UnitError> {
    let mut factor = 1.0;
    let mut dim = Dim::new(0, 0, 0);
    let mut parts = expr.splitn(2, '/');
    let num = parts.next().unwrap_or("");
    let den = parts.next();
    for (side, sign) in [(Some(num), 1i8), (den, -1i8)] {
        let Some(side) = side else { continue };
        if side.contains('/') {
            return Err(UnitError::UnknownUnit {
                unit: expr.to_string(),
                text: text.to_string(),
                expected: q.expected(),
            });
        }
        for tok in side.split(|c: char| c == '*' || c == '.' || c.is_whitespace()) {
            if tok.is_empty() {
                continue;
            }
            let (sym, pow) = match tok.split_once('^') {
                Some((s, p)) => {
                    let p: i8 = p.parse().map_err(|_| UnitError::UnknownUnit {
                        unit: tok.to_string(),
                        text: text.to_string(),
                        expected: q.expected(),
                    })?;
                    (s, p)
                }
                None => (tok, 1),
            };
            let (f, d) = unit_symbol(sym, q).ok_or_else(|| UnitError::UnknownUnit {
                unit: sym.to_string(),
                text: text.to_string(),
                expected: q.expected(),
            })?;
            let p = pow.saturating_mul(sign);
            factor *= f.powi(p as i32);
            dim = dim.mul(d.pow(p));
        }
    }
    Ok((factor, dim))
}

/// Split `"128 in"` into the number and the unit expression.
fn split_number(text: &str, q: Quantity) -> Result<(f64, &str), UnitError> {
    let s = text.trim();
    let end = s
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '+'
                || c == '-'
                || ((c == 'e' || c == 'E')
                    && s[i + 1..]
                        .chars()
                        .next()
                        .is_some_and(|n| n.is_ascii_digit() || n == '-' || n == '+')))
        })
        .map(|(i, _)| i)
        .unwrap_or(s.len());
    let value: f64 = s[..end].parse().map_err(|_| UnitError::NoNumber {
        text: text.to_string(),
        expected: q.expected(),
    })?;
    if !value.is_finite() {
        return Err(UnitError::NotFinite {
            text: text.to_string(),
            expected: q.expected(),
        });
    }
    Ok((value, s[end..].trim()))
}

/// Parse `text` as the quantity `q` and return its value in SI units.
///
/// Temperatures return kelvin: T\[K\] = T\[C\] + 273.15 = (T\[F\] - 32) 5/9 + 273.15.
pub fn parse_quantity(text: &str, q: Quantity) -> Result<f64, UnitError> {
    let (value, unit) = split_number(text, q)?;
    if unit.is_empty() {
        return Err(UnitError::NoUnit {
            text: text.to_string(),
            expected: q.expected(),
        });
    }
    match q {
        Quantity::Temperature => {
            let k = match unit {
                "C" | "degC" | "°C" => value + 273.15,
                "F" | "degF" | "°F" => (value - 32.0) * 5.0 / 9.0 + 273.15,
                "K" => value,
                _ => {
                    return Err(UnitError::UnknownUnit {
                        unit: unit.to_string(),
                        text: text.to_string(),
                        expected: q.expected(),
                    })
                }
            };
            Ok(k)
        }
        Quantity::Angle => match unit {
            "deg" | "°" | "degree" | "degrees" => Ok(value.to_radians()),
            "rad" => Ok(value),
            _ => Err(UnitError::UnknownUnit {
                unit: unit.to_string(),
                text: text.to_string(),
                expected: q.expected(),
            }),
        },
        _ => {
            let (f, d) = parse_unit_expr(unit, text, q)?;
            if d != q.dim() {
                return Err(UnitError::WrongDimension {
                    text: text.to_string(),
                    expected: q.expected(),
                });
            }
            let si = value * f;
            if !si.is_finite() || (si == 0.0 && value != 0.0) {
                return Err(UnitError::NotFinite {
                    text: text.to_string(),
                    expected: q.expected(),
                });
            }
            Ok(si)
        }
    }
}

/// The system of units used for output tables and plots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UnitSystem {
    /// inches, pounds (force lbf, mass lb), psi, ms, g
    #[default]
    Us,
    /// metres (mm for crush), kN or MN, MPa, ms, g
    Si,
}

impl UnitSystem {
    /// Length for crush and dimensions: value in display units and its label.
    pub fn length(self, m: f64) -> f64 {
        match self {
            UnitSystem::Us => m / INCH,
            UnitSystem::Si => m * 1e3,
        }
    }
    /// Label of [`UnitSystem::length`].
    pub fn length_unit(self) -> &'static str {
        match self {
            UnitSystem::Us => "in",
            UnitSystem::Si => "mm",
        }
    }
    /// Force for F-d curves.
    pub fn force(self, n: f64) -> f64 {
        match self {
            UnitSystem::Us => n / (1e3 * POUND_FORCE),
            UnitSystem::Si => n / 1e3,
        }
    }
    /// Label of [`UnitSystem::force`].
    pub fn force_unit(self) -> &'static str {
        match self {
            UnitSystem::Us => "kip",
            UnitSystem::Si => "kN",
        }
    }
    /// Area.
    pub fn area(self, m2: f64) -> f64 {
        match self {
            UnitSystem::Us => m2 / (INCH * INCH),
            UnitSystem::Si => m2,
        }
    }
    /// Label of [`UnitSystem::area`].
    pub fn area_unit(self) -> &'static str {
        match self {
            UnitSystem::Us => "in^2",
            UnitSystem::Si => "m^2",
        }
    }
    /// Energy.
    pub fn energy(self, j: f64) -> f64 {
        match self {
            UnitSystem::Us => j / (1e3 * POUND_FORCE * INCH),
            UnitSystem::Si => j / 1e3,
        }
    }
    /// Label of [`UnitSystem::energy`].
    pub fn energy_unit(self) -> &'static str {
        match self {
            UnitSystem::Us => "kip in",
            UnitSystem::Si => "kJ",
        }
    }
    /// Stiffness.
    pub fn stiffness(self, n_per_m: f64) -> f64 {
        match self {
            UnitSystem::Us => n_per_m / (POUND_FORCE / INCH),
            UnitSystem::Si => n_per_m / 1e3,
        }
    }
    /// Label of [`UnitSystem::stiffness`].
    pub fn stiffness_unit(self) -> &'static str {
        match self {
            UnitSystem::Us => "lbf/in",
            UnitSystem::Si => "kN/m",
        }
    }
    /// Mass.
    pub fn mass(self, kg: f64) -> f64 {
        match self {
            UnitSystem::Us => kg / POUND_MASS,
            UnitSystem::Si => kg,
        }
    }
    /// Label of [`UnitSystem::mass`].
    pub fn mass_unit(self) -> &'static str {
        match self {
            UnitSystem::Us => "lb",
            UnitSystem::Si => "kg",
        }
    }
    /// Pressure.
    pub fn pressure(self, pa: f64) -> f64 {
        match self {
            UnitSystem::Us => pa / PSI,
            UnitSystem::Si => pa / 1e6,
        }
    }
    /// Label of [`UnitSystem::pressure`].
    pub fn pressure_unit(self) -> &'static str {
        match self {
            UnitSystem::Us => "psi",
            UnitSystem::Si => "MPa",
        }
    }
    /// Velocity.
    pub fn velocity(self, ms: f64) -> f64 {
        match self {
            UnitSystem::Us => ms / FOOT,
            UnitSystem::Si => ms,
        }
    }
    /// Label of [`UnitSystem::velocity`].
    pub fn velocity_unit(self) -> &'static str {
        match self {
            UnitSystem::Us => "ft/s",
            UnitSystem::Si => "m/s",
        }
    }
}

/// A quantity as a table or plot shows it: which conversion, which unit and how many decimals.
/// The decimals are the precision rule of every output: about the same resolution in both
/// systems (0.001 in = 0.025 mm against 0.1 mm; 0.1 psi against 1 kPa; 0.1 kip against 0.1 kN;
/// 0.01 in^2 = 6.5 mm^2 against 10 mm^2), never more digits than the model's accuracy warrants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shown {
    /// a crush or a dimension: in (3 decimals) or mm (1)
    Length,
    /// a position or a large dimension of the package: in (2 decimals) or mm (0)
    Position,
    /// a drop height: ft (2 decimals) or m (3)
    Height,
    /// an area: in^2 (2 decimals) or m^2 (5)
    Area,
    /// a force: kip (1 decimal) or kN (1)
    Force,
    /// an energy: kip in (1 decimal) or kJ (2)
    Energy,
    /// a stiffness: lbf/in or kN/m, 4 significant decimals in scientific notation
    Stiffness,
    /// a mass: lb or kg (0 decimals)
    Mass,
    /// a moment of inertia: lb in^2 or kg m^2, scientific
    Inertia,
    /// a pressure: psi (1 decimal) or MPa (3)
    Pressure,
    /// a velocity: ft/s or m/s (3 decimals)
    Velocity,
    /// a deceleration in g (2 decimals), either system
    Decel,
    /// a time in ms (2 decimals), either system
    TimeMs,
    /// an angle in deg (3 decimals), either system
    AngleDeg,
    /// a ratio without unit (3 decimals)
    Ratio,
    /// a percentage (1 decimal)
    Percent,
    /// a temperature in C (1 decimal), either system
    Celsius,
}

impl Shown {
    /// Every kind (for tests).
    pub const ALL: [Shown; 17] = [
        Shown::Length,
        Shown::Position,
        Shown::Height,
        Shown::Area,
        Shown::Force,
        Shown::Energy,
        Shown::Stiffness,
        Shown::Mass,
        Shown::Inertia,
        Shown::Pressure,
        Shown::Velocity,
        Shown::Decel,
        Shown::TimeMs,
        Shown::AngleDeg,
        Shown::Ratio,
        Shown::Percent,
        Shown::Celsius,
    ];
}

/// How a shown quantity is written: fixed decimals or scientific notation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// this many decimals
    Fixed(usize),
    /// scientific notation, this many decimals of the mantissa
    Sci(usize),
}

impl UnitSystem {
    /// The value in this system's unit of `what`, from the value the library holds: SI for the
    /// dimensioned quantities (s for [`Shown::TimeMs`], K for [`Shown::Celsius`]), g for
    /// [`Shown::Decel`] and degrees for [`Shown::AngleDeg`] (unchanged), ratios and percentages
    /// unchanged.
    pub fn value(self, what: Shown, si: f64) -> f64 {
        match what {
            Shown::Length => self.length(si),
            Shown::Position => self.length(si),
            Shown::Height => match self {
                UnitSystem::Us => si / FOOT,
                UnitSystem::Si => si,
            },
            Shown::Area => self.area(si),
            Shown::Force => self.force(si),
            Shown::Energy => self.energy(si),
            Shown::Stiffness => self.stiffness(si),
            Shown::Mass => self.mass(si),
            Shown::Inertia => match self {
                UnitSystem::Us => si / (POUND_MASS * INCH * INCH),
                UnitSystem::Si => si,
            },
            Shown::Pressure => self.pressure(si),
            Shown::Velocity => self.velocity(si),
            Shown::TimeMs => si * 1e3,
            Shown::Decel | Shown::AngleDeg | Shown::Ratio | Shown::Percent => si,
            Shown::Celsius => si - 273.15,
        }
    }

    /// The unit of `what` in this system ("-" for ratios).
    pub fn unit(self, what: Shown) -> &'static str {
        match what {
            Shown::Length | Shown::Position => self.length_unit(),
            Shown::Height => match self {
                UnitSystem::Us => "ft",
                UnitSystem::Si => "m",
            },
            Shown::Area => self.area_unit(),
            Shown::Force => self.force_unit(),
            Shown::Energy => self.energy_unit(),
            Shown::Stiffness => self.stiffness_unit(),
            Shown::Mass => self.mass_unit(),
            Shown::Inertia => match self {
                UnitSystem::Us => "lb in^2",
                UnitSystem::Si => "kg m^2",
            },
            Shown::Pressure => self.pressure_unit(),
            Shown::Velocity => self.velocity_unit(),
            Shown::Decel => "g",
            Shown::TimeMs => "ms",
            Shown::AngleDeg => "deg",
            Shown::Ratio => "-",
            Shown::Percent => "%",
            Shown::Celsius => "C",
        }
    }

    /// The precision rule: how `what` is written in this system.
    pub fn precision(self, what: Shown) -> Precision {
        use Precision::{Fixed, Sci};
        let us = self == UnitSystem::Us;
        match what {
            Shown::Length => Fixed(if us { 3 } else { 1 }),
            Shown::Position => Fixed(if us { 2 } else { 0 }),
            Shown::Height => Fixed(if us { 2 } else { 3 }),
            Shown::Area => Fixed(if us { 2 } else { 5 }),
            Shown::Force => Fixed(1),
            Shown::Energy => Fixed(if us { 1 } else { 2 }),
            Shown::Stiffness | Shown::Inertia => Sci(4),
            Shown::Mass => Fixed(0),
            Shown::Pressure => Fixed(if us { 1 } else { 3 }),
            Shown::Velocity => Fixed(3),
            Shown::Decel | Shown::TimeMs => Fixed(2),
            Shown::AngleDeg | Shown::Ratio => Fixed(3),
            Shown::Percent | Shown::Celsius => Fixed(1),
        }
    }

    /// `what` as text with its unit, e.g. "16.000 in", "406.4 mm" (non-finite: "-").
    pub fn show(self, what: Shown, si: f64) -> String {
        let v = self.value(what, si);
        if !v.is_finite() {
            return "-".into();
        }
        let s = match self.precision(what) {
            Precision::Fixed(d) => format!("{v:.d$}"),
            Precision::Sci(d) => format!("{v:.d$e}"),
        };
        // a rounded tiny negative is a zero
        let s = match s.strip_prefix('-') {
            Some(r) if r.chars().all(|c| c == '0' || c == '.') => r.to_string(),
            _ => s,
        };
        match self.unit(what) {
            "-" => s,
            u => format!("{s} {u}"),
        }
    }

    /// The header of a column of `what`: "name [unit]".
    pub fn header(self, name: &str, what: Shown) -> String {
        format!("{name} [{}]", self.unit(what))
    }
}

impl fmt::Display for UnitSystem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            UnitSystem::Us => "US customary",
            UnitSystem::Si => "SI",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn lengths_masses_pressures() {
        assert_relative_eq!(parse_quantity("128 in", Quantity::Length).unwrap(), 3.2512);
        assert_relative_eq!(parse_quantity("9 m", Quantity::Length).unwrap(), 9.0);
        assert_relative_eq!(parse_quantity("30 ft", Quantity::Length).unwrap(), 9.144);
        assert_relative_eq!(
            parse_quantity("282000 lb", Quantity::Mass).unwrap(),
            127_913.048_34,
            max_relative = 1e-9
        );
        assert_relative_eq!(parse_quantity("127 t", Quantity::Mass).unwrap(), 127_000.0);
        // 1 psi = 6894.757 Pa
        assert_relative_eq!(
            parse_quantity("2500 psi", Quantity::Pressure).unwrap(),
            17_236_893.0,
            max_relative = 1e-6
        );
        assert_relative_eq!(
            parse_quantity("17.2 MPa", Quantity::Pressure).unwrap(),
            17.2e6
        );
        assert_relative_eq!(
            parse_quantity("1 lbf/in^2", Quantity::Pressure).unwrap(),
            PSI,
            max_relative = 1e-12
        );
    }

    #[test]
    fn compound_units() {
        // 1 lb in^2 = 0.45359237 * 0.0254^2 kg m^2
        assert_relative_eq!(
            parse_quantity("1.443e9 lb in^2", Quantity::Inertia).unwrap(),
            1.443e9 * POUND_MASS * INCH * INCH,
            max_relative = 1e-12
        );
        assert_relative_eq!(parse_quantity("2 kg m^2", Quantity::Inertia).unwrap(), 2.0);
        assert_relative_eq!(
            parse_quantity("1 lbf/in", Quantity::Stiffness).unwrap(),
            POUND_FORCE / INCH,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            parse_quantity("9.80665 m/s^2", Quantity::Acceleration).unwrap(),
            G0
        );
        assert_relative_eq!(
            parse_quantity("60 g", Quantity::Acceleration).unwrap(),
            60.0 * G0
        );
        assert_relative_eq!(
            parse_quantity("0.01 s/m", Quantity::InverseVelocity).unwrap(),
            0.01
        );
        assert_relative_eq!(parse_quantity("40 ms", Quantity::Time).unwrap(), 0.04);
    }

    #[test]
    fn angles_and_temperatures() {
        assert_relative_eq!(
            parse_quantity("90 deg", Quantity::Angle).unwrap(),
            std::f64::consts::FRAC_PI_2
        );
        assert_relative_eq!(
            parse_quantity("-29 C", Quantity::Temperature).unwrap(),
            244.15
        );
        assert_relative_eq!(
            parse_quantity("100 F", Quantity::Temperature).unwrap(),
            310.927_777_8,
            max_relative = 1e-9
        );
    }

    #[test]
    fn wrong_dimension_and_garbage_are_errors() {
        let e = parse_quantity("12 psi", Quantity::Length).unwrap_err();
        assert!(matches!(e, UnitError::WrongDimension { .. }));
        assert!(e.to_string().contains("a length"));
        assert!(matches!(
            parse_quantity("12", Quantity::Length),
            Err(UnitError::NoUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("in 12", Quantity::Length),
            Err(UnitError::NoNumber { .. })
        ));
        assert!(matches!(
            parse_quantity("12 furlong", Quantity::Length),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(parse_quantity("nan m", Quantity::Length).is_err());
        assert!(parse_quantity("1e999 m", Quantity::Length).is_err());
    }

    proptest::proptest! {
        #[test]
        fn parser_never_panics(s in "\\PC*") {
            for q in [Quantity::Length, Quantity::Pressure, Quantity::Inertia, Quantity::Angle, Quantity::Temperature] {
                let _ = parse_quantity(&s, q);
            }
        }

        #[test]
        fn inches_round_trip(v in -1e6f64..1e6) {
            let text = format!("{v} in");
            let m = parse_quantity(&text, Quantity::Length).unwrap();
            proptest::prop_assert!((m / INCH - v).abs() <= 1e-9 * v.abs().max(1.0));
        }
    }
}
