//! Test decks shared by the tests of the library and of the CLI (the CLI's tests include this
//! file by path): a rigid overpack cylinder (r 0.4 m, s -2 m to 2 m), 10 t, dropped 9 m, with a
//! limiter of one honeycomb zone at each end, in SI, so that closed forms apply.
#![allow(dead_code)] // each test binary uses a part of it

/// A perfectly plastic law: plateau from eps = 1e-6 to 0.99, rate-independent.
pub const PLASTIC: &str = "elastic_strain = 1e-6
lockup_strain = 0.99
lockup_stiffness = 1.0
transverse_ratio = 1.0
dynamic = { constant = 1.0 }";

/// One tolerance case at the ambient temperature: a design study of the nominal package alone.
pub const ONE_CASE: &str = "[design]
crush_factors = [1.0]
weight_factors = [1.0]
temperatures = [\"21 C\"]
ambient = \"21 C\"";

/// A test deck's parts; [`TestDeck::text`] writes it.
#[derive(Debug, Clone)]
pub struct TestDeck {
    /// the package's name
    pub name: &'static str,
    /// roll inertia about the CG, kg m^2
    pub inertia: f64,
    /// acceptance peak deceleration, g
    pub limit_g: f64,
    /// the material's table body (`[materials.NAME]` is written before it)
    pub material: (&'static str, String),
    /// limiter mass, kg, and unloading stiffness, N/m
    pub limiter: (f64, f64),
    /// the envelope profile, TOML
    pub envelope: String,
    /// the backbone profiles, TOML, if any
    pub backbone: Option<String>,
    /// the one zone: name and crush strength (with its unit)
    pub zone: (&'static str, String),
    /// more tables at the end of the deck (`[crush]`, `[design]`...)
    pub extra: String,
}

impl TestDeck {
    /// A plastic zone "H" of 1 MPa in the given envelope (no backbone), limiter 500 kg.
    pub fn plastic(envelope: &str) -> TestDeck {
        TestDeck {
            name: "test",
            inertia: 50_000.0,
            limit_g: 60.0,
            material: ("plastic", PLASTIC.to_string()),
            limiter: (500.0, 1e9),
            envelope: envelope.to_string(),
            backbone: None,
            zone: ("H", "1 MPa".to_string()),
            extra: String::new(),
        }
    }

    /// An end pad: a cylinder of radius `r` from `start` to `end` (TOML lengths), one plastic
    /// zone "P" of `strength`, on a 200 kg limiter with a 1e10 N/m unloading line, the g limit
    /// `limit_g`; the overpack's end face is its rigid core.
    pub fn end_pad(start: &str, end: &str, r: &str, strength: &str, limit_g: f64) -> TestDeck {
        TestDeck {
            name: "end pads",
            inertia: 15_000.0,
            limit_g,
            limiter: (200.0, 1e10),
            zone: ("P", strength.to_string()),
            envelope: format!("[[\"{start}\", \"{r}\"], [\"{end}\", \"{r}\"]]"),
            ..TestDeck::plastic("")
        }
    }

    /// The deck's TOML text.
    pub fn text(&self) -> String {
        let (mat, law) = &self.material;
        let (zone, strength) = &self.zone;
        let backbone = self
            .backbone
            .as_ref()
            .map_or(String::new(), |b| format!("backbone = {b}\n"));
        format!(
            r#"[package]
name = "{name}"
mass = "10000 kg"
cg = "0 m"
inertia = "{inertia} kg m^2"
drop_height = "9 m"
[acceptance]
peak_g = "{limit} g"
[overpack]
profile = [["-2 m", "0.4 m"], ["2 m", "0.4 m"]]
[materials.{mat}]
{law}
[limiters.top]
mass = "{lm} kg"
unloading_stiffness = "{k:e} N/m"
envelope = {envelope}
{backbone}[[limiters.top.zones]]
name = "{zone}"
material = "{mat}"
cells = "cross-core"
crush_strength = "{strength}"
rest = true
[limiters.bottom]
same_as = "top"
{extra}
"#,
            name = self.name,
            inertia = self.inertia,
            limit = self.limit_g,
            lm = self.limiter.0,
            k = self.limiter.1,
            envelope = self.envelope,
            extra = self.extra,
        )
    }
}
