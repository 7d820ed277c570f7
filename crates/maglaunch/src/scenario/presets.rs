//! Built-in scenarios, embedded in the binary; each is also a file under `scenarios/` (the
//! tests load and run every file there).

/// One built-in scenario.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    pub name: &'static str,
    pub summary: &'static str,
    pub toml: &'static str,
}

pub const PRESETS: &[Preset] = &[
    Preset {
        name: "paper-longitudinal",
        summary: "paper 4.1: CoM 0.1 m forward, +20 N for 1 s then -20 N, stator-guided, 2 s",
        toml: include_str!("../../../../scenarios/paper-longitudinal.toml"),
    },
    Preset {
        name: "paper-lateral",
        summary: "paper 4.2: detached from the stator, field-cooled at 3 mm, 2 mm lateral offset, 2 s",
        toml: include_str!("../../../../scenarios/paper-lateral.toml"),
    },
    Preset {
        name: "paper-takeoff-calm",
        summary: "paper 5.1: UAV takeoff in calm air (50 N, separation on lift), 6 s",
        toml: include_str!("../../../../scenarios/paper-takeoff-calm.toml"),
    },
    Preset {
        name: "paper-takeoff-headwind",
        summary: "paper 5.1: UAV takeoff into a 5 m/s headwind, 6 s",
        toml: include_str!("../../../../scenarios/paper-takeoff-headwind.toml"),
    },
    Preset {
        name: "paper-takeoff-tailwind",
        summary: "paper 5.1: UAV takeoff with a 5 m/s tailwind, 6 s",
        toml: include_str!("../../../../scenarios/paper-takeoff-tailwind.toml"),
    },
    Preset {
        name: "paper-gust-headwind",
        summary: "paper 5.2: UAV takeoff in a half-sine 5 m/s headwind gust at 2.3 s, 6 s",
        toml: include_str!("../../../../scenarios/paper-gust-headwind.toml"),
    },
    Preset {
        name: "paper-gust-tailwind",
        summary: "paper 5.2: UAV takeoff in a half-sine 5 m/s tailwind gust at 2.3 s, 6 s",
        toml: include_str!("../../../../scenarios/paper-gust-tailwind.toml"),
    },
    Preset {
        name: "free-flight-glide",
        summary: "the Bullit alone, gliding from 100 m near trim in calm air, 20 s",
        toml: include_str!("../../../../scenarios/free-flight-glide.toml"),
    },
];

pub fn find(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}
