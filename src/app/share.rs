//! The whole state in a link and a preset, in the viewer: "Copy link",
//! presets saved and opened, the page's address kept current in the
//! browser, and a link that names the user's file waiting for that file.

use crate::import::Imported;
use crate::import::resolve::{GivenFile, resolve};
use crate::scene::link;
use crate::scene::state::{ModelRef, State};
use crate::scene::{FileId, Scene};

use super::panel::PanelActions;
use super::{ModelSource, PhongApp};

/// What a link or preset does when it can't be shown.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum OnFailure {
    /// Show the seed (a page opened from a bad link).
    Seed,
    /// Keep the scene on screen (a bad preset opened later).
    Keep,
}

impl PhongApp {
    /// Shows the scene `state` describes ([`resolve`]). A built-in model is
    /// loaded; the user's file is taken from the files opened this session
    /// or the scene on screen (a file given on the command line is in no
    /// list), or asked for (the state waits in `pending_link`, and is
    /// resolved with the file when it is opened); an edited mesh can't be.
    pub(super) fn apply_state(&mut self, state: State, what: &str, on_failure: OnFailure) {
        let model = state.model();
        // The load notes the scene will show: the file's own, none else.
        let mut notes = None;
        let file = match model {
            ModelRef::File(id) => match self.loaded_index(id) {
                Some(i) => {
                    let imported = self.loaded(i);
                    notes = imported.as_ref().and_then(Imported::notes);
                    imported.map(GivenFile::Loaded)
                }
                None if self.scene.file().is_some_and(|f| f.same_file(id)) => {
                    notes = self.readout.load_note.clone();
                    Some(GivenFile::Scene(self.scene.clone()))
                }
                None => {
                    self.pending_link = Some(state);
                    self.readout.link_note = Some(format!(
                        "{what} shows {}: open that file (Open file…, a drop or the path field), \
                         and it is checked against {what}",
                        model.describe()
                    ));
                    return;
                }
            },
            _ => None,
        };
        let yours = self.readout.your_model.as_ref().map(|c| c.model.clone());
        if let Some([x, y]) = state.probe {
            self.probe_pixel((x, y));
        }
        let grid = state.grid.as_deref().map(super::panel::grid::decode);
        match resolve(&state, file, yours.as_ref()) {
            Ok(resolved) => {
                self.show_resolved(model, resolved.scene);
                self.readout.load_note = notes;
                let mut note = format!("{what}: {}", model.describe());
                if let (Some(r), Some(m)) = (&resolved.other_model, &yours) {
                    note.push_str(&format!(
                        "; it was made with {}, and yours ({} bytes, hash {:016x}) is shown",
                        r.describe(),
                        m.source.len(),
                        m.hash
                    ));
                }
                match grid {
                    Some(Ok(panes)) => self.show_grid(panes),
                    Some(Err(e)) => note.push_str(&format!("; {e}, the grid left as it was")),
                    None => {}
                }
                self.readout.link_note = Some(note);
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

    /// The grid a link gives.
    fn show_grid(&mut self, mut panes: Vec<super::panel::grid::Pane>) {
        use super::panel::grid::{MAX_PANES, default_panes};
        self.view.grid = panes.len();
        panes.resize(MAX_PANES, default_panes()[0]);
        self.view.panes = panes;
    }

    /// Shows a resolved scene, with the model picker and smoothing switch
    /// set to its model.
    fn show_resolved(&mut self, model: ModelRef, scene: Scene) {
        self.current_model = match model {
            ModelRef::Asset { index, .. } => Some(index),
            ModelRef::File(id) => self.loaded_index(id),
            _ => None,
        };
        if let Some(f) = scene.file() {
            self.view.smooth_normals = f.smoothed;
        }
        if let Some((name, _)) = self.current_model.and_then(|i| self.models.get(i)) {
            self.readout.model_name = name.clone();
        }
        self.load_scene(scene);
        self.readout.hard_case = None;
    }

    /// The index in the model list of the file opened this session that
    /// `id` names.
    fn loaded_index(&self, id: FileId) -> Option<usize> {
        self.models.iter().position(
            |(_, source)| matches!(source, ModelSource::Loaded(i) if i.source.same_file(id)),
        )
    }

    /// Model `i` of the list as loaded, if it is a file opened this session.
    fn loaded(&self, i: usize) -> Option<Imported> {
        match self.models.get(i) {
            Some((_, ModelSource::Loaded(imported))) => Some((**imported).clone()),
            _ => None,
        }
    }

    /// A file was opened: if a link waits for one, the link's scene on that
    /// file, saying whether it is the link's file; else `None`.
    pub(super) fn resolve_pending_link(&mut self, imported: &Imported) -> Option<Scene> {
        let state = self.pending_link.take()?;
        let ModelRef::File(wanted) = state.model() else {
            return None;
        };
        let yours = self.readout.your_model.as_ref().map(|c| c.model.clone());
        let given = Some(GivenFile::Loaded(imported.clone()));
        let resolved = match resolve(&state, given, yours.as_ref()) {
            Ok(r) => r,
            Err(e) => {
                self.readout.link_note =
                    Some(format!("the file opened can't take the link's values: {e}"));
                return None;
            }
        };
        // The switch shows what the link asked for, which resolve applied.
        self.view.smooth_normals = wanted.smoothed;
        self.readout.link_note = Some(match resolved.other_file {
            None => "the file opened is the link's file".to_string(),
            Some(f) => format!(
                "the file opened is not the file the link was made with ({} bytes, hash {:016x}; the link's: {} bytes, {:016x}): its values are applied anyway",
                f.bytes, f.hash, wanted.bytes, wanted.hash
            ),
        });
        Some(resolved.scene)
    }

    /// Acts on "Copy link", "Save preset" and "Open preset".
    pub(super) fn share_actions(&mut self, ctx: &egui::Context, actions: &PanelActions) {
        if let Some(p) = actions
            .shipped_preset
            .and_then(|i| crate::scene::presets::PRESETS.get(i))
        {
            self.open_preset_text(p.json, p.name);
        }
        if actions.copy_link {
            let link = self.share_link();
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

    /// What "Copy link" copies: the whole state, or with the grid on and
    /// one pane named in Share, that pane's scene alone (no grid).
    pub fn share_link(&self) -> String {
        let pane = self.view.shared_pane();
        match pane.and_then(|i| self.pane_scene(i)) {
            Some(scene) => link::encode(&State::of(&scene)),
            None => self.readout.link.clone(),
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn save_preset(&self, json: &str) -> String {
        let path = self.view.preset_path.trim();
        match std::fs::write(path, json) {
            Ok(()) => format!("preset saved to {}", crate::import::printable(path)),
            Err(e) => format!("preset not saved: {}: {e}", crate::import::printable(path)),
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
        let shown = crate::import::printable(&path.display().to_string());
        match crate::import::read::read_regular(&path, 1 << 20) {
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
        let mut state = State::of(&self.scene);
        state.probe = self.probed_pixel().map(|(x, y)| [x, y]);
        state.grid = (self.view.grid > 0).then(|| {
            super::panel::grid::encode(
                &self.view.panes[..self.view.grid.min(self.view.panes.len())],
            )
        });
        self.readout.link = link::encode(&state);
        #[cfg(target_arch = "wasm32")]
        super::web::keep_address(&mut self.web.address, &self.readout.link, _ctx);
    }
}
