//! Bytes → scene: `phong_lab::fuzz_gltf_bytes` must return Ok or Err for any
//! input, never panic, hang or allocate without bound.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = phong_lab::fuzz_gltf_bytes(data);
});
