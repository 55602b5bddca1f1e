//! Small glTF models compiled into phong-lab (see `assets/LICENSES.md`).

/// (name, GLB bytes) of each built-in model.
pub const BUILTIN: &[(&str, &[u8])] = &[
    (
        "Suzanne (968 tris)",
        include_bytes!("../../assets/suzanne.glb"),
    ),
    ("Spot (5856 tris)", include_bytes!("../../assets/spot.glb")),
    (
        "Fandisk, flat (12946 tris)",
        include_bytes!("../../assets/fandisk-flat.glb"),
    ),
    ("Box (12 tris)", include_bytes!("../../assets/Box.glb")),
];
