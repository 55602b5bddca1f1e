//! The presets that reproduce an engine's conventions, shipped in
//! `assets/presets/`: the one list the panel's picker and `--preset NAME`
//! read. Each is a preset file like any other (`phong-lab render --preset
//! assets/presets/threejs.json` reads the same text).

/// A shipped preset: its name (`--preset NAME`), its title, its JSON.
pub struct Preset {
    /// The name on the command line.
    pub name: &'static str,
    /// The panel's title.
    pub title: &'static str,
    /// The preset file's text.
    pub json: &'static str,
}

/// Every shipped preset.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "seed",
        title: "the seed (textbook Phong, values written as they are)",
        json: include_str!("../../assets/presets/seed.json"),
    },
    Preset {
        name: "threejs",
        title: "three.js MeshPhongMaterial (r187)",
        json: include_str!("../../assets/presets/threejs.json"),
    },
    Preset {
        name: "babylon",
        title: "Babylon.js StandardMaterial (8.x)",
        json: include_str!("../../assets/presets/babylon.json"),
    },
];

/// The shipped preset named `name`.
pub fn named(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}
