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
];

pub fn find(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}
