//! Built-in scenarios, embedded in the binary; each is also a file under `scenarios/` (the
//! tests load and run every file there).

/// One built-in scenario.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    pub name: &'static str,
    pub summary: &'static str,
    pub toml: &'static str,
}

/// A preset named after its file in `scenarios/`.
macro_rules! preset {
    ($name:literal, $summary:literal) => {
        Preset {
            name: $name,
            summary: $summary,
            toml: include_str!(concat!("../../../../scenarios/", $name, ".toml")),
        }
    };
}

pub const PRESETS: &[Preset] = &[
    preset!(
        "paper-longitudinal",
        "paper 4.1: CoM 0.1 m forward, +20 N for 1 s then -20 N, stator-guided, 2 s"
    ),
    preset!(
        "paper-lateral",
        "paper 4.2: detached from the stator, field-cooled at 3 mm, 2 mm lateral offset, 2 s"
    ),
    preset!(
        "lateral-stabilised",
        "beyond the paper: 4.2's 2 mm lateral case with active lateral stabilisation by the linear motor, 2 s"
    ),
    preset!("paper-takeoff-calm", "paper 5.1: UAV takeoff in calm air (50 N, separation on lift), 6 s"),
    preset!("paper-takeoff-headwind", "paper 5.1: UAV takeoff into a 5 m/s headwind, 6 s"),
    preset!("paper-takeoff-tailwind", "paper 5.1: UAV takeoff with a 5 m/s tailwind, 6 s"),
    preset!("paper-gust-headwind", "paper 5.2: UAV takeoff in a half-sine 5 m/s headwind gust at 2.3 s, 6 s"),
    preset!("paper-gust-tailwind", "paper 5.2: UAV takeoff in a half-sine 5 m/s tailwind gust at 2.3 s, 6 s"),
    preset!(
        "takeoff-rough-track",
        "beyond the paper: the calm takeoff on magnet joints and a random rail irregularity, with motor normal force and ripple"
    ),
    preset!(
        "takeoff-autopilot-calm",
        "beyond the paper: the calm takeoff, the UAV powered and under an autopilot after release, 12 s"
    ),
    preset!(
        "takeoff-autopilot-designed",
        "beyond the paper: takeoff-autopilot-calm with its pitch loop placed on the linearisation, 12 s"
    ),
    preset!(
        "takeoff-autopilot-tailwind",
        "beyond the paper: the takeoff in a 5 m/s tailwind, the UAV powered and under an autopilot, 12 s"
    ),
    preset!(
        "landing-calm",
        "beyond the paper: the UAV's approach under its autopilot to the cart that tracks it, calm air: touchdown, capture, braking"
    ),
    preset!(
        "landing-headwind",
        "beyond the paper: landing-calm into a 5 m/s headwind: the capture at 13 m/s and the stop"
    ),
    preset!(
        "landing-crosswind",
        "beyond the paper: landing-calm in a 3 m/s crosswind from 5 m off the line: the lateral offset at the touchdown"
    ),
    preset!(
        "mc-landing-dispersions",
        "Monte Carlo of the landing: sink rate, tracking start, lateral offset, wind and turbulence scatter"
    ),
    preset!(
        "mc-takeoff-dispersions",
        "Monte Carlo of the calm takeoff: mass, CoM, incidence, thrust, height, wind scatter"
    ),
    preset!(
        "mc-takeoff-autopilot",
        "Monte Carlo of the powered takeoff under an autopilot, with mc-takeoff-dispersions' scatter"
    ),
    preset!(
        "sweep-com-thrust",
        "sweep of the calm takeoff over cart CoM offset (-20..20 mm) and thrust (40..60 N)"
    ),
    preset!("free-flight-glide", "the Bullit alone, gliding from 100 m near trim in calm air, 20 s"),
];

pub fn find(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

/// The preset whose name is nearest `name`, if one is near enough to be a misspelling.
pub fn closest(name: &str) -> Option<&'static str> {
    PRESETS
        .iter()
        .map(|p| (strsim::damerau_levenshtein(name, p.name), p.name))
        .filter(|(d, p)| *d <= 3.max(p.len() / 5))
        .min()
        .map(|(_, p)| p)
}
