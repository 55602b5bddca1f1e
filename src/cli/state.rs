//! `--link` and `--preset`: the state a scene's flags start from, resolved
//! with the files the other flags give; and `phong-lab link`, which prints
//! a scene's state.

use clap::Args;

use super::{CliError, SceneArgs, SceneName, say_notes};
use crate::import;
use crate::import::resolve::{GivenFile, ResolveError, resolve};
use crate::scene::Scene;
use crate::scene::link;
use crate::scene::state::{ModelRef, State};
use crate::scene::user_model::UserModel;

/// `phong-lab link`'s flags.
#[derive(Args, Debug)]
pub struct LinkArgs {
    /// The scene and its parameters.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Print the preset (JSON) instead of the link.
    #[arg(long)]
    pub json: bool,
}

/// What `phong-lab link` prints: the fragment (or the preset) of the scene.
pub fn link_text(args: &LinkArgs) -> Result<String, CliError> {
    let state = State::of(&args.scene.build()?);
    Ok(if args.json {
        state.to_json() + "\n"
    } else {
        format!("{}\n", link::encode(&state))
    })
}

impl SceneArgs {
    /// The state --link or --preset gives, if either is.
    pub(super) fn state(&self) -> Result<Option<(&'static str, State)>, CliError> {
        if let Some(l) = &self.link {
            let state = link::decode(l).map_err(|source| CliError::State {
                flag: "--link",
                source,
            })?;
            return Ok(Some(("--link", state)));
        }
        let Some(path) = &self.preset else {
            return Ok(None);
        };
        let shown = import::printable(&path.display().to_string());
        // A shipped preset by name (`--preset threejs`), where no such file is.
        let shipped = (!path.exists())
            .then(|| path.to_str().and_then(crate::scene::presets::named))
            .flatten();
        let text = match shipped {
            Some(p) => p.json.as_bytes().to_vec(),
            None => crate::import::read::read_regular(path, 1 << 20).map_err(|e| {
                CliError::PresetFile {
                    path: shown.clone(),
                    reason: e.to_string(),
                }
            })?,
        };
        let state = State::from_json(&String::from_utf8_lossy(&text)).map_err(|source| {
            CliError::State {
                flag: "--preset",
                source,
            }
        })?;
        Ok(Some(("--preset", state)))
    }

    /// The scene of `state` ([`resolve`]), with --scene FILE as the user's
    /// file where it names one (a different file is used with a warning on
    /// stderr).
    pub(super) fn scene_of_state(
        &self,
        flag: &'static str,
        state: &State,
        yours: Option<&std::sync::Arc<UserModel>>,
    ) -> Result<Scene, CliError> {
        let model = state.model();
        let file = match (&self.scene, model) {
            (SceneName::File(path), ModelRef::File(_)) => {
                let imported = import::load_file(path, None)?;
                say_notes(path, &imported);
                Some((path, imported))
            }
            _ => None,
        };
        let shown = file
            .as_ref()
            .map(|(p, _)| import::printable(&p.display().to_string()));
        let resolved = resolve(state, file.map(|(_, i)| GivenFile::Loaded(i)), yours).map_err(
            |e| match e {
                ResolveError::NeedsFile(what) => CliError::StateModel {
                    flag,
                    reason: format!("shows {what}; give that file with --scene FILE"),
                },
                ResolveError::NeedsModel(what) => CliError::StateModel {
                    flag,
                    reason: format!("shows {what}; give that file with --model FILE"),
                },
                ResolveError::State(source) => CliError::State { flag, source },
                other => CliError::StateModel {
                    flag,
                    reason: other.to_string(),
                },
            },
        )?;
        if let (Some(given), ModelRef::File(id), Some(path)) = (resolved.other_file, model, shown) {
            eprintln!(
                "warning: {path} is not the file the link was made with ({} bytes, hash {:016x}; the link's: {} bytes, {:016x})",
                given.bytes, given.hash, id.bytes, id.hash
            );
        }
        if let (Some(r), Some(m)) = (&resolved.other_model, yours) {
            eprintln!(
                "warning: --model {} is not the model {flag} was made with ({}; given: {} bytes, hash {:016x})",
                crate::scene::quote::quote(&m.name),
                r.describe(),
                m.source.len(),
                m.hash
            );
        }
        Ok(resolved.scene)
    }
}
