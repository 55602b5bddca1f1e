//! Links and presets: the fuzzer's bytes as a link fragment and as a preset
//! (JSON). Either must parse or be refused with a message that holds no
//! control character and stays short; what parses must build a scene or be
//! refused by name, and a scene's own link must read back to the same link.
#![no_main]

use libfuzzer_sys::fuzz_target;
use phong_lab::scene::link;
use phong_lab::scene::quote::MAX_MESSAGE_CHARS;
use phong_lab::scene::state::{State, StateError};

/// A refusal's message: printable and bounded, whatever the input held.
fn check_message(e: &StateError) {
    let text = e.to_string();
    assert!(!text.chars().any(char::is_control), "{text:?}");
    // The quoted values are cut at MAX_MESSAGE_CHARS; the fixed words of
    // the longest message are under 400 more.
    assert!(text.chars().count() <= MAX_MESSAGE_CHARS + 400, "{}", text.len());
}

fn check(parsed: Result<State, StateError>) {
    let state = match parsed {
        Ok(state) => state,
        Err(e) => return check_message(&e),
    };
    match state.scene(None) {
        Ok(scene) => {
            let again = link::encode(&State::of(&scene));
            let back = link::decode(&again).expect("a scene's own link reads back");
            let scene2 = back.scene(None).expect("and builds the same scene");
            assert_eq!(link::encode(&State::of(&scene2)), again);
        }
        Err(e) => check_message(&e),
    }
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    check(link::decode(&text));
    check(State::from_json(&text));
});
