//! The whole state in a link and a preset, in the viewer: "Copy link",
//! presets saved and opened, the page's address kept current in the
//! browser, and a link that names the user's file waiting for that file.

use crate::scene::link;
use crate::scene::state::{ModelRef, State};
use crate::scene::{Scene, assets, gltf_import};

use super::PhongApp;
use super::panel::PanelActions;

/// What a link or preset does when it can't be shown.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum OnFailure {
    /// Show the seed (a page opened from a bad link).
    Seed,
    /// Keep the scene on screen (a bad preset opened later).
    Keep,
}

impl PhongApp {
    /// Shows the scene `state` describes. A built-in model is loaded; the
    /// user's file is asked for (the state waits in `pending_link`, and is
    /// applied to the file when it is opened); an edited mesh can't be.
    pub(super) fn apply_state(&mut self, state: State, what: &str, on_failure: OnFailure) {
        let model = state.model();
        let result = match model {
            ModelRef::Asset { index, smoothed } => self.state_on_asset(&state, index, smoothed),
            ModelRef::File(id) if self.scene.file().is_some_and(|f| f.same_file(id)) => {
                let mut scene = self.scene.clone();
                state
                    .apply(&mut scene)
                    .map(|()| scene)
                    .map_err(|e| e.to_string())
            }
            ModelRef::File(_) => {
                self.pending_link = Some(state);
                self.readout.link_note = Some(format!(
                    "{what} shows {}: open that file (Open file…, a drop or the path field), \
                     and it is checked against the {what}",
                    model.describe()
                ));
                return;
            }
            ModelRef::Edited => Err(format!("it shows {}", model.describe())),
            _ => state.scene(None).map_err(|e| e.to_string()),
        };
        match result {
            Ok(scene) => {
                if model.procedural().is_some() {
                    self.current_model = None;
                }
                self.load_scene(scene);
                self.readout.hard_case = None;
                self.readout.link_note = Some(format!("{what}: {}", model.describe()));
            }
            Err(e) => {
                if on_failure == OnFailure::Seed {
                    self.load_scene(Scene::seed());
                }
                let shown = match on_failure {
                    OnFailure::Seed => "showing the seed",
                    OnFailure::Keep => "the scene on screen stays",
                };
                self.readout.link_note = Some(format!("{what} can't be shown ({e}); {shown}"));
            }
        }
    }

    /// `state` on built-in model `index`, which it selects in the picker.
    fn state_on_asset(
        &mut self,
        state: &State,
        index: usize,
        smoothed: bool,
    ) -> Result<Scene, String> {
        let (name, bytes) = assets::BUILTIN
            .get(index)
            .ok_or_else(|| format!("it names built-in model {index}, and there is none"))?;
        let mut imported = gltf_import::load_bytes(bytes, name, gltf_import::Resources::None, None)
            .map_err(|e| e.to_string())?;
        if smoothed {
            imported.smooth();
        }
        let scene = state
            .scene(Some(Scene::from_import(imported)))
            .map_err(|e| e.to_string())?;
        self.current_model = Some(index);
        self.view.smooth_normals = smoothed;
        self.readout.model_name = name.to_string();
        Ok(scene)
    }

    /// A file was opened: if a link waits for one, say whether this is its
    /// file, and give the new scene the link's values.
    pub(super) fn take_pending_link(&mut self, scene: &mut Scene) {
        let Some(state) = self.pending_link.take() else {
            return;
        };
        let ModelRef::File(wanted) = state.model() else {
            return;
        };
        let verdict = match scene.file() {
            Some(f) if f.same_file(wanted) => "is the link's file".to_string(),
            Some(f) => format!(
                "is not the file the link was made with ({} bytes, hash {:016x}; the link's: {} bytes, {:016x}): its values are applied anyway",
                f.bytes, f.hash, wanted.bytes, wanted.hash
            ),
            None => "has no file to compare".to_string(),
        };
        let applied = state.apply(scene).map_err(|e| e.to_string());
        self.readout.link_note = Some(match applied {
            Ok(()) => format!("the file opened {verdict}"),
            Err(e) => format!("the file opened {verdict}, but the link can't be applied: {e}"),
        });
    }

    /// Acts on "Copy link", "Save preset" and "Open preset".
    pub(super) fn share_actions(&mut self, ctx: &egui::Context, actions: &PanelActions) {
        if actions.copy_link {
            let link = self.readout.link.clone();
            #[cfg(target_arch = "wasm32")]
            let text = super::web::page_address(&link);
            #[cfg(not(target_arch = "wasm32"))]
            let text = format!("#{link}");
            ctx.copy_text(text.clone());
            self.readout.link_note = Some(format!(
                "copied {text} (after the web page's address, or `phong-lab view --link '{link}'`)"
            ));
        }
        if actions.save_preset {
            let json = State::of(&self.scene).to_json();
            self.readout.link_note = Some(self.save_preset(&json));
        }
        if actions.open_preset {
            self.open_preset(ctx);
        }
        use super::picture::Destination;
        if actions.save_image {
            self.picture_requested = Some(if cfg!(target_arch = "wasm32") {
                Destination::Download
            } else {
                Destination::Dialog
            });
            ctx.request_repaint();
        }
        if actions.save_image_to_path {
            self.picture_requested =
                Some(Destination::Path(self.view.image_path.trim().to_string()));
            ctx.request_repaint();
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn save_preset(&self, json: &str) -> String {
        let path = self.view.preset_path.trim();
        match std::fs::write(path, json) {
            Ok(()) => format!("preset saved to {}", gltf_import::printable(path)),
            Err(e) => format!("preset not saved: {}: {e}", gltf_import::printable(path)),
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn save_preset(&self, json: &str) -> String {
        match super::web::download("phong-lab-preset.json", "application/json", json.as_bytes()) {
            Ok(()) => "preset downloaded as phong-lab-preset.json".into(),
            Err(e) => format!("preset not saved: {e}"),
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn open_preset(&mut self, _ctx: &egui::Context) {
        let path = std::path::PathBuf::from(self.view.preset_path.trim());
        let shown = gltf_import::printable(&path.display().to_string());
        match crate::scene::read::read_regular(&path, 1 << 20) {
            Ok(bytes) => self.open_preset_text(&String::from_utf8_lossy(&bytes), &shown),
            Err(e) => self.readout.link_note = Some(format!("preset {shown}: {e}")),
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn open_preset(&mut self, ctx: &egui::Context) {
        super::web::open_file_dialog(&self.web.picked, ctx, ".json");
    }

    /// Opens the scene of a link fragment (the page's address on load, or
    /// `view --link` natively): a bad one says why and shows the seed.
    pub fn open_link(&mut self, fragment: &str) {
        match link::decode(fragment) {
            Ok(state) => self.apply_state(state, "the link", OnFailure::Seed),
            Err(e) => {
                self.load_scene(Scene::seed());
                self.readout.link_note = Some(format!("{e}; showing the seed"));
            }
        }
    }

    /// A preset's text, from a file or the browser's picker.
    pub(super) fn open_preset_text(&mut self, text: &str, name: &str) {
        match State::from_json(text) {
            Ok(state) => self.apply_state(state, &format!("preset {name}"), OnFailure::Keep),
            Err(e) => self.readout.link_note = Some(format!("preset {name}: {e}")),
        }
    }

    /// The readout's link, and in the browser the page's address, kept current.
    pub(super) fn update_link(&mut self, _ctx: &egui::Context) {
        self.readout.link = link::encode(&State::of(&self.scene));
        #[cfg(target_arch = "wasm32")]
        super::web::keep_address(&mut self.web.address, &self.readout.link, _ctx);
    }
}
