//! A Draco stream → decoded attributes: `phong_lab::import::draco::decode`
//! must return Ok or Err for any bytes, never panic (the browser aborts on
//! one) nor allocate past its limits. Seeded with the streams of the Draco
//! files in `tests/` (`corpus/draco_stream/`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The attributes gltf-transform writes (ids 0..3), and limits as a
    // small primitive's accessors would give them: 2^16 points and
    // triangles, 32 bytes of attributes a point.
    let wanted = [
        ("POSITION".to_string(), 0, 3),
        ("NORMAL".to_string(), 1, 3),
        ("TEXCOORD_0".to_string(), 2, 2),
    ];
    let _ = phong_lab::import::draco::decode(data, &wanted, (1 << 16, 1 << 16), 32 << 16);
});
