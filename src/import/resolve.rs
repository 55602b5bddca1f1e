//! A [`State`] made a [`Scene`]: the one resolver. The command line
//! (`--link`, `--preset`), the viewer's links and presets, and the browser's
//! bench page all go through [`resolve`]; what differs between them is only
//! where the user's file comes from.

use super::{Imported, LoadError, Resources, load_bytes};
use crate::scene::state::{ModelRef, State, StateError};
use std::sync::Arc;

use crate::scene::user_model::UserModel;
use crate::scene::{FileId, Scene, assets};

/// A state's scene, and what the caller should tell the user.
#[derive(Debug)]
pub struct Resolved {
    /// The scene.
    pub scene: Scene,
    /// The file given is not the one the state was made with: the given
    /// file's id (its values are applied anyway).
    pub other_file: Option<FileId>,
    /// The model given is not the one the state names: the state's
    /// reference (the given model is used, at its defaults where the
    /// parameters differ in number).
    pub other_model: Option<crate::scene::state::UserRef>,
}

/// Why a state can't become a scene.
#[derive(Debug, thiserror::Error)]
pub enum ResolveError {
    /// A built-in model this phong-lab does not have.
    #[error("it names built-in model {0}, and there is none")]
    NoSuchAsset(usize),
    /// The user's file, which was not given.
    #[error("it shows {0}, which was not given")]
    NeedsFile(String),
    /// Your model, which was not given.
    #[error("it shows {0}, which was not given")]
    NeedsModel(String),
    /// A hand-edited mesh, which no state can carry.
    #[error("it shows {0}")]
    Edited(String),
    /// A built-in model that did not load (a bug: they are tested).
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A value the state holds is outside the limits.
    #[error(transparent)]
    State(#[from] StateError),
}

/// The user's file, as the caller holds it.
#[derive(Debug)]
pub enum GivenFile {
    /// As loaded, not smoothed: smoothed here if the state says so.
    Loaded(Imported),
    /// Already a scene around the file's mesh (the one on screen, or one
    /// the caller built): used as it is.
    Scene(Scene),
}

/// The scene `state` describes. `file` is the user's file where the state
/// names one: a procedural or built-in model needs none, and one given for
/// them is ignored. `yours` is your model where the state names one, and
/// likewise ignored where it names none.
pub fn resolve(
    state: &State,
    file: Option<GivenFile>,
    yours: Option<&Arc<UserModel>>,
) -> Result<Resolved, ResolveError> {
    let model = state.model();
    let (mesh, other_file) = match model {
        ModelRef::Asset { index, smoothed } => (Some(builtin(index, smoothed)?), None),
        ModelRef::File(id) => {
            let scene = match file.ok_or_else(|| ResolveError::NeedsFile(model.describe()))? {
                GivenFile::Loaded(mut imported) => {
                    if id.smoothed {
                        imported.smooth()?;
                    }
                    Scene::from_import(imported)
                }
                GivenFile::Scene(scene) => scene,
            };
            let other = scene.file().filter(|f| !f.same_file(id));
            (Some(scene), other)
        }
        ModelRef::Edited => return Err(ResolveError::Edited(model.describe())),
        ModelRef::Seed | ModelRef::Sphere { .. } | ModelRef::Torus { .. } => (None, None),
    };
    let mut scene = state.scene(mesh)?;
    let (user, other_model) = match (&state.user, yours) {
        (None, _) => (None, None),
        (Some(r), None) => return Err(ResolveError::NeedsModel(r.describe())),
        (Some(r), Some(m)) => (
            Some(state.user_choice(r, m)?),
            (!r.names(m)).then(|| r.clone()),
        ),
    };
    scene.user = user;
    Ok(Resolved {
        scene,
        other_file,
        other_model,
    })
}

/// Built-in model `index` ([`assets::BUILTIN`]), loaded, and smoothed if asked.
pub fn builtin(index: usize, smoothed: bool) -> Result<Scene, ResolveError> {
    let (name, bytes) = assets::BUILTIN
        .get(index)
        .ok_or(ResolveError::NoSuchAsset(index))?;
    let mut imported = load_bytes(bytes, name, Resources::None, None)?;
    if smoothed {
        imported.smooth()?;
    }
    Ok(Scene::from_import(imported))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Shading, link};

    #[test]
    fn every_model_kind_resolves_or_says_what_it_needs() {
        let state = link::decode("v1&m=sphere:8&sh=flat").unwrap();
        let r = resolve(&state, None, None).unwrap();
        assert_eq!(r.scene.shading, Shading::Flat);
        assert!(r.other_file.is_none());
        let asset = link::decode("v1&m=asset:0:s").unwrap();
        let r = resolve(&asset, None, None).unwrap();
        assert!(r.scene.file().is_some_and(|f| f.smoothed));
        for (fragment, needle) in [
            ("v1&m=file:10:ab", "which was not given"),
            ("v1&m=edited", "an edited mesh"),
            ("v1&m=asset:999", "built-in model 999"),
        ] {
            let err = resolve(&link::decode(fragment).unwrap(), None, None).unwrap_err();
            assert!(err.to_string().contains(needle), "{fragment}: {err}");
        }
    }

    #[test]
    fn another_file_is_used_and_named() {
        let (name, bytes) = assets::BUILTIN[0];
        let load = || load_bytes(bytes, name, Resources::None, None);
        let state = link::decode("v1&m=file:10:ab&n=3").unwrap();
        let r = resolve(&state, Some(GivenFile::Loaded(load().unwrap())), None).unwrap();
        assert_eq!(r.scene.material.shininess, 3.0);
        assert_eq!(r.other_file, Some(load().unwrap().source));
        let shown = Scene::from_import(load().unwrap());
        let r = resolve(&state, Some(GivenFile::Scene(shown)), None).unwrap();
        assert_eq!(r.scene.material.shininess, 3.0);
        assert_eq!(r.other_file, Some(load().unwrap().source));
    }
}
