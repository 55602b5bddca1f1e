//! A [`State`] as a URL fragment and back: `v1&key=value&…`, only the
//! values that differ from the seed's, floats in Rust's shortest
//! round-tripping form (so a round trip is bit-exact).
//!
//! Keys: `m` model (`sphere:64`, `torus:8`, `asset:1`, `file:BYTES:HASH`,
//! a trailing `:s` for smoothed, `edited`), `sh` scheme, `sp` specular
//! model, `ka` `kd` `ks` `ia` (r,g,b), `n`, `t` terms (letters of ADS), `l`
//! lights (`p|d:x,y,z:r,g,b[:intensity]`, `;` between lights), `at`
//! attenuation (kl,kq), `ds` double-sided, `vc` vertex colours (0/1), `eye`,
//! `tgt`, `fov`, `clip` (near,far), `xf` the object transform (16 floats,
//! column-major), `um` your model (`NAME:BYTES:HASH[:p1,p2,…]`, its
//! parameters' values last), `tv` the term view, `pr` the viewer's probed
//! pixel (x,y), the conventions `srgb`, `fr` (Fresnel), `pf` (physical
//! falloff's cutoff), and the mistakes `nrn` (no renormalization) and `mmn`
//! (model-matrix normals), each 0/1, and `gr` the viewer's grid
//! (`scheme:lobe:conventions` per pane, `;` between).

use std::fmt::Write as _;

use super::limits::{self, LimitError};
use super::quote::Quoted;
use super::state::{
    FileId, LightState, ModelRef, Origin, State, StateError, TERMS_EXPECTED, UserRef, VERSION,
    floats,
};
use super::{Field, Named, SceneError};
use crate::model::Terms;

fn model(m: ModelRef) -> String {
    let smooth = |s: bool| if s { ":s" } else { "" };
    match m {
        ModelRef::Seed => "seed".into(),
        ModelRef::Sphere { segments } => format!("sphere:{segments}"),
        ModelRef::Torus { segments } => format!("torus:{segments}"),
        ModelRef::Asset { index, smoothed } => format!("asset:{index}{}", smooth(smoothed)),
        ModelRef::File(id) => format!("file:{}:{:016x}{}", id.bytes, id.hash, smooth(id.smoothed)),
        ModelRef::Edited => "edited".into(),
    }
}

fn user(u: &UserRef) -> String {
    let mut out = format!("{}:{}:{:016x}", u.name, u.bytes, u.hash);
    if !u.params.is_empty() {
        let _ = write!(out, ":{}", floats(&u.params));
    }
    out
}

fn light(l: &LightState) -> String {
    let kind = if l.directional { 'd' } else { 'p' };
    let mut out = format!("{kind}:{}:{}", floats(&l.vector), floats(&l.color));
    if l.intensity != 1.0 {
        let _ = write!(out, ":{}", l.intensity);
    }
    out
}

/// The fragment of `state`, without the `#`.
pub fn encode(state: &State) -> String {
    let mut parts = vec![format!("v{VERSION}")];
    let mut put = |k: &str, v: Option<String>| {
        if let Some(v) = v {
            parts.push(format!("{k}={v}"));
        }
    };
    put("m", state.model.map(model));
    put("sh", state.shading.map(|s| s.name().into()));
    put("sp", state.specular.map(|s| s.name().into()));
    put("ka", state.ka.map(|v| floats(&v)));
    put("kd", state.kd.map(|v| floats(&v)));
    put("ks", state.ks.map(|v| floats(&v)));
    put("n", state.n.map(|n| n.to_string()));
    put("ia", state.ia.map(|v| floats(&v)));
    put("t", state.terms.clone());
    put(
        "l",
        state
            .lights
            .as_ref()
            .map(|l| l.iter().map(light).collect::<Vec<_>>().join(";")),
    );
    put("at", state.attenuation.map(|v| floats(&v)));
    put("ds", state.double_sided.map(|b| u8::from(b).to_string()));
    put("vc", state.vertex_colors.map(|b| u8::from(b).to_string()));
    put("eye", state.eye.map(|v| floats(&v)));
    put("tgt", state.target.map(|v| floats(&v)));
    put("fov", state.fov.map(|f| f.to_string()));
    put("clip", state.clip.map(|v| floats(&v)));
    put("xf", state.transform.map(|v| floats(&v)));
    put("um", state.user.as_ref().map(user));
    put("tv", state.view.map(|v| v.name().into()));
    put("pr", state.probe.map(|p| format!("{},{}", p[0], p[1])));
    let flag = |b: Option<bool>| b.map(|b| u8::from(b).to_string());
    put("srgb", flag(state.srgb));
    put("fr", flag(state.fresnel));
    put("pf", state.physical_falloff.map(|c| c.to_string()));
    put("nrn", flag(state.no_renormalize));
    put("mmn", flag(state.model_matrix_normals));
    put("gr", state.grid.clone());
    parts.join("&")
}

/// `%XX` escapes decoded (a fragment copied through a tool may have them).
fn percent_decoded(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        match (
            b[i],
            b.get(i + 1).copied().and_then(hex),
            b.get(i + 2).copied().and_then(hex),
        ) {
            (b'%', Some(h), Some(l)) => {
                out.push((h * 16 + l) as u8);
                i += 3;
            }
            (c, _, _) => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// One key's value, parsed; errors name the key and what was expected.
struct Value<'a> {
    key: &'a str,
    text: &'a str,
}

impl Value<'_> {
    fn bad(&self, expected: &'static str) -> StateError {
        StateError::BadValue {
            origin: Origin::Link,
            key: self.key.into(),
            value: self.text.into(),
            expected,
        }
    }

    fn floats<const N: usize>(
        &self,
        text: &str,
        expected: &'static str,
    ) -> Result<[f32; N], StateError> {
        let parts: Vec<&str> = text.split(',').collect();
        if parts.len() != N {
            return Err(self.bad(expected));
        }
        let mut out = [0.0; N];
        for (o, p) in out.iter_mut().zip(parts) {
            *o = p.parse().map_err(|_| self.bad(expected))?;
        }
        Ok(out)
    }

    fn vec3(&self) -> Result<[f32; 3], StateError> {
        self.floats(self.text, "three numbers x,y,z")
    }

    fn bool(&self) -> Result<bool, StateError> {
        match self.text {
            "0" => Ok(false),
            "1" => Ok(true),
            _ => Err(self.bad("0 or 1")),
        }
    }

    fn model(&self) -> Result<ModelRef, StateError> {
        let expected =
            "seed, sphere:N, torus:N, asset:I, file:BYTES:HASH (each may end in :s) or edited";
        let mut parts: Vec<&str> = self.text.split(':').collect();
        let smoothed = parts.len() > 1 && parts.last() == Some(&"s");
        if smoothed {
            parts.pop();
        }
        let num = |s: &str| s.parse::<u64>().map_err(|_| self.bad(expected));
        Ok(match parts.as_slice() {
            ["seed"] if !smoothed => ModelRef::Seed,
            ["edited"] if !smoothed => ModelRef::Edited,
            ["sphere", n] if !smoothed => ModelRef::Sphere {
                segments: segments(num(n)?)?,
            },
            ["torus", n] if !smoothed => ModelRef::Torus {
                segments: segments(num(n)?)?,
            },
            ["asset", i] => ModelRef::Asset {
                index: i.parse().map_err(|_| self.bad(expected))?,
                smoothed,
            },
            ["file", bytes, hash] => ModelRef::File(FileId {
                bytes: num(bytes)?,
                hash: u64::from_str_radix(hash, 16).map_err(|_| self.bad(expected))?,
                smoothed,
            }),
            _ => return Err(self.bad(expected)),
        })
    }

    fn user(&self) -> Result<UserRef, StateError> {
        let expected = "NAME:BYTES:HASH[:values], the name of letters, digits, '.', '_' and '-'";
        let parts: Vec<&str> = self.text.split(':').collect();
        let (name, bytes, hash, values) = match parts.as_slice() {
            [n, b, h] => (*n, *b, *h, None),
            [n, b, h, v] => (*n, *b, *h, Some(*v)),
            _ => return Err(self.bad(expected)),
        };
        if !UserRef::is_label(name) {
            return Err(self.bad(expected));
        }
        let params = match values {
            None => Vec::new(),
            Some(v) => v
                .split(',')
                .map(|x| x.parse::<f32>().map_err(|_| self.bad(expected)))
                .collect::<Result<_, _>>()?,
        };
        if params.len() > crate::scene::user_model::MAX_PARAMS {
            return Err(self.bad(expected));
        }
        Ok(UserRef {
            name: name.to_string(),
            bytes: bytes.parse().map_err(|_| self.bad(expected))?,
            hash: u64::from_str_radix(hash, 16).map_err(|_| self.bad(expected))?,
            params,
        })
    }

    fn lights(&self) -> Result<Vec<LightState>, StateError> {
        let expected = "lights p|d:x,y,z:r,g,b[:intensity] separated by ;";
        if self.text.is_empty() {
            return Ok(Vec::new());
        }
        self.text
            .split(';')
            .map(|l| {
                let parts: Vec<&str> = l.split(':').collect();
                let directional = match parts.first() {
                    Some(&"p") => false,
                    Some(&"d") => true,
                    _ => return Err(self.bad(expected)),
                };
                let (vector, color, intensity) = match parts.as_slice() {
                    [_, v, c] => (*v, *c, "1"),
                    [_, v, c, i] => (*v, *c, *i),
                    _ => return Err(self.bad(expected)),
                };
                Ok(LightState {
                    directional,
                    vector: self.floats(vector, expected)?,
                    color: self.floats(color, expected)?,
                    intensity: intensity.parse().map_err(|_| self.bad(expected))?,
                })
            })
            .collect()
    }

    /// A value named in a [`Named`] enum's one list of names.
    fn named<T: Named>(&self) -> Result<T, StateError> {
        T::from_name(self.text).ok_or_else(|| StateError::BadName {
            key: self.key.into(),
            value: self.text.into(),
            what: T::WHAT,
            expected: T::expected(),
        })
    }
}

/// A segment count as written. One past `u32` is refused here with its own
/// number, as the scene refuses one past [`limits::MAX_SEGMENTS`]: an
/// `as u32` once drew `sphere:4294967304` with 8 segments.
fn segments(n: u64) -> Result<u32, StateError> {
    u32::try_from(n).map_err(|_| StateError::Scene {
        origin: Origin::Link,
        error: SceneError {
            field: Field::Segments,
            source: LimitError::OutOfRange {
                value: n.to_string(),
                min: limits::MIN_SEGMENTS.to_string(),
                max: limits::MAX_SEGMENTS.to_string(),
            },
        },
    })
}

/// Sets one key of `state` from its value.
fn set(state: &mut State, v: &Value) -> Result<(), StateError> {
    let num = |v: &Value| v.text.parse::<f32>().map_err(|_| v.bad("a number"));
    match v.key {
        "m" => state.model = Some(v.model()?),
        "sh" => state.shading = Some(v.named()?),
        "sp" => state.specular = Some(v.named()?),
        "ka" => state.ka = Some(v.vec3()?),
        "kd" => state.kd = Some(v.vec3()?),
        "ks" => state.ks = Some(v.vec3()?),
        "n" => state.n = Some(num(v)?),
        "ia" => state.ia = Some(v.vec3()?),
        "t" => {
            let terms = Terms::from_letters(v.text).ok_or_else(|| v.bad(TERMS_EXPECTED))?;
            state.terms = Some(terms.letters())
        }
        "l" => state.lights = Some(v.lights()?),
        "at" => state.attenuation = Some(v.floats(v.text, "two numbers kl,kq")?),
        "ds" => state.double_sided = Some(v.bool()?),
        "vc" => state.vertex_colors = Some(v.bool()?),
        "eye" => state.eye = Some(v.vec3()?),
        "tgt" => state.target = Some(v.vec3()?),
        "fov" => state.fov = Some(num(v)?),
        "clip" => state.clip = Some(v.floats(v.text, "two numbers near,far")?),
        "xf" => state.transform = Some(v.floats(v.text, "16 numbers, column-major")?),
        "um" => state.user = Some(v.user()?),
        "tv" => state.view = Some(v.named()?),
        "srgb" => state.srgb = Some(v.bool()?),
        "fr" => state.fresnel = Some(v.bool()?),
        "pf" => state.physical_falloff = Some(num(v)?),
        "nrn" => state.no_renormalize = Some(v.bool()?),
        "mmn" => state.model_matrix_normals = Some(v.bool()?),
        "gr" => {
            // Names only: the viewer reads each pane's (`app/panel/grid.rs`).
            let ok = v.text.len() <= 400
                && v.text
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || ":;-".contains(c));
            if !ok {
                return Err(v.bad("grid panes scheme:lobe:conventions separated by ;"));
            }
            state.grid = Some(v.text.to_string());
        }
        "pr" => {
            let [x, y] = v.floats::<2>(v.text, "a pixel x,y")?;
            let whole = |f: f32| (f >= 0.0 && f.fract() == 0.0 && f < 65536.0).then_some(f as u32);
            state.probe = Some(match (whole(x), whole(y)) {
                (Some(x), Some(y)) => [x, y],
                _ => return Err(v.bad("a pixel x,y of whole numbers")),
            });
        }
        other => return Err(StateError::UnknownKey(other.into())),
    }
    Ok(())
}

/// The state in `fragment` (with or without its leading `#`). Values are
/// parsed here; whether they are within the scene's limits is
/// [`State::apply`]'s to say.
pub fn decode(fragment: &str) -> Result<State, StateError> {
    let text = percent_decoded(fragment.trim().trim_start_matches('#'));
    let mut parts = text.split('&');
    let version = parts.next().unwrap_or("");
    let Some(number) = version.strip_prefix('v') else {
        return Err(StateError::NoVersion(Quoted::within(&text, 40)));
    };
    if number != VERSION.to_string() {
        return Err(StateError::Version {
            origin: Origin::Link,
            found: Quoted::within(number, 20),
        });
    }
    let mut state = State {
        origin: Origin::Link,
        version: VERSION,
        ..State::default()
    };
    let mut seen: Vec<&str> = Vec::new();
    for part in parts.filter(|p| !p.is_empty()) {
        let (key, value) = part.split_once('=').unwrap_or((part, ""));
        if seen.contains(&key) {
            return Err(StateError::Repeated(key.into()));
        }
        seen.push(key);
        set(&mut state, &Value { key, text: value })?;
    }
    Ok(state)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::quote::MAX_VALUE_CHARS;

    /// The message of `link`'s refusal, by decode or by the scene it makes.
    fn refusal(link: &str) -> String {
        match decode(link).and_then(|s| s.scene(None)) {
            Ok(_) => panic!("{link:.60} was accepted"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn a_segment_count_past_u32_is_refused_with_its_own_number() {
        // Issue 24 item 13: `as u32` drew sphere:4294967304 (2³² + 8) with 8
        // segments, and said "2 is outside 3..=2048" of 4294967298.
        for (link, number) in [
            ("v1&m=sphere:4294967304", "4294967304"),
            ("v1&m=torus:4294967298", "4294967298"),
        ] {
            let err = decode(link).unwrap_err().to_string();
            assert!(
                err.contains(&format!("{number} is outside 3..=2048")),
                "{link}: {err}"
            );
        }
        // Inside u32 the scene's limit says it, with the same words.
        assert!(refusal("v1&m=sphere:5000").contains("5000 is outside 3..=2048"));
        let sphere = refusal("v1&m=sphere:4294967295");
        assert!(sphere.contains("4294967295 is outside"), "{sphere}");
        let state = decode("v1&m=torus:64").unwrap();
        assert_eq!(state.model, Some(ModelRef::Torus { segments: 64 }));
        // An index past u64 (and past usize on wasm32) is no index.
        assert!(matches!(
            decode("v1&m=asset:99999999999999999999"),
            Err(StateError::BadValue { .. })
        ));
    }

    /// The longest refusal of a link, in characters: two quoted texts (key
    /// and value) of at most `MAX_VALUE_CHARS` each plus the cut's note
    /// ("… (100000 bytes in all)", 23), and the longest fixed wording (the
    /// model's list of forms, about 130 with its frame) with room to spare.
    const MAX_REFUSAL_CHARS: usize = 2 * (MAX_VALUE_CHARS + 23) + 200;

    #[test]
    fn a_refusal_has_no_control_character_and_is_bounded() {
        // Issue 24 items 15 and 16: the values reached the terminal raw
        // (clear screen, an OSC title-set, BEL, a bidi override) and whole.
        let long = "x".repeat(100_000);
        let links = [
            "v1&%1b[2J%1b]0;owned%07=1".to_string(),
            "v1&sh=%1b[31mred%1b[0m".to_string(),
            "v1&n=%e2%80%aeevil".to_string(),
            "v1&m=%c2%9b31m".to_string(),
            "%1b[2J".to_string(),
            "v%1b[2J".to_string(),
            "v1&l=p%1b:1,2,3:1,1,1".to_string(),
            format!("v1&n={long}"),
            format!("v1&{long}=1"),
            format!("v1&sh={long}"),
            format!("v{long}"),
            format!("v1&t={long}"),
        ];
        for link in &links {
            let err = refusal(link);
            assert!(
                !err.chars().any(|c| c.is_control() || c == '\u{202e}'),
                "{link:.60}: {err:?}"
            );
            assert!(
                err.chars().count() <= MAX_REFUSAL_CHARS,
                "{link:.60}: {} characters: {err:.300}",
                err.chars().count()
            );
        }
        // The escapes are shown, not dropped.
        assert!(refusal(&links[0]).contains("\\u{1b}[2J\\u{1b}]0;owned\\u{7}"));
        assert!(refusal(&links[7]).contains("(100000 bytes in all)"));
    }

    #[test]
    fn a_link_s_errors_say_the_link() {
        for link in [
            "v1&xf=1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,inf",
            "v1&fov=0",
            "v1&ka=-1,0,0",
        ] {
            let err = refusal(link);
            assert!(err.starts_with("the link's"), "{link}: {err}");
        }
        // Values as the link wrote them, not as Rust debugs an Option.
        let err = refusal("v1&xf=1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,inf");
        assert!(err.contains("'1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,inf'"), "{err}");
    }
}
