//! Your own model in the viewer: the model picker offers it (the panel's
//! `Readout::your_model`), and the file `view --model` named is watched and
//! reloaded when it changes. The watch is `notify`'s on the file's folder,
//! not on the file: an editor that saves by writing a new file and renaming
//! it over the old one replaces the watched inode, and only the folder sees
//! that. Events are debounced ([`QUIET`]) on a thread of the watch's own. A
//! file that no longer validates leaves the last good model on screen and
//! shows naga's message with its line and column.

use super::*;
use crate::scene::user_model::{ModelError, UserChoice, UserModel};

/// How long the folder must be quiet after an event before the file is
/// read: an editor's write-then-rename is one reload, and a save shows well
/// within a second.
#[cfg(not(target_arch = "wasm32"))]
pub const QUIET: std::time::Duration = std::time::Duration::from_millis(100);

/// What the watching thread sends: a model that validated, or why not.
pub(super) type Reloaded = Result<Arc<UserModel>, ModelError>;

/// The watch: `notify`'s watcher on the folder, and the thread that
/// debounces its events and validates the file. Dropping it drops the
/// watcher, which ends the thread's channel, and waits for the thread, so no
/// thread outlives the viewer that started it.
#[cfg(not(target_arch = "wasm32"))]
pub(super) struct ModelWatch {
    pub(super) rx: std::sync::mpsc::Receiver<Reloaded>,
    watcher: Option<notify::RecommendedWatcher>,
    thread: Option<std::thread::JoinHandle<()>>,
}

#[cfg(not(target_arch = "wasm32"))]
impl Drop for ModelWatch {
    fn drop(&mut self) {
        self.watcher.take();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Starts watching `path`; each change is validated on the watching thread
/// and sent, with a repaint asked of `ctx`. A watch that can't start sends
/// why, once.
#[cfg(not(target_arch = "wasm32"))]
pub(super) fn watch(path: std::path::PathBuf, ctx: egui::Context) -> ModelWatch {
    use notify::Watcher as _;
    let (tx, rx) = std::sync::mpsc::channel();
    let (events_tx, events) = std::sync::mpsc::channel::<notify::Result<notify::Event>>();
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let started = notify::recommended_watcher(events_tx).and_then(|mut w| {
        w.watch(&folder, notify::RecursiveMode::NonRecursive)
            .map(|()| w)
    });
    let watcher = match started {
        Ok(w) => Some(w),
        Err(e) => {
            let _ = tx.send(Err(ModelError {
                file: crate::scene::quote::quote(&path.display().to_string()),
                at: None,
                reason: format!("can't be watched ({e}); restart the viewer to reload it"),
            }));
            None
        }
    };
    let name = path.file_name().map(|n| n.to_os_string());
    let thread = std::thread::spawn(move || {
        let mut last = UserModel::read(&path).ok().map(|m| m.hash);
        // Ends when the watcher (the events' sender) is dropped.
        while let Ok(event) = events.recv() {
            let ours = |e: &notify::Result<notify::Event>| {
                e.as_ref()
                    .is_ok_and(|e| e.paths.iter().any(|p| p.file_name() == name.as_deref()))
            };
            if !ours(&event) {
                continue;
            }
            while events.recv_timeout(QUIET).is_ok() {}
            let checked = UserModel::read(&path)
                .and_then(|m| crate::render::shader::check_user(&m).map(|()| m));
            // A save that changed nothing (or a touch) is not a reload.
            let hash = checked.as_ref().ok().map(|m| m.hash);
            if hash.is_some() && hash == last {
                continue;
            }
            last = hash;
            if tx.send(checked).is_err() {
                return;
            }
            ctx.request_repaint();
        }
    });
    ModelWatch {
        rx,
        watcher,
        thread: Some(thread),
    }
}

/// How long after the editor's last keystroke its text is compiled.
pub const EDIT_PAUSE: std::time::Duration = std::time::Duration::from_millis(400);

/// `choice`'s model swapped for `model`, keeping the values of parameters
/// that are still declared with the same name.
pub(super) fn reloaded(old: Option<&UserChoice>, model: Arc<UserModel>) -> UserChoice {
    let mut next = model.choice();
    if let Some(old) = old {
        for (i, p) in model.params.iter().enumerate() {
            let kept = old.model.params.iter().position(|q| q.name == p.name);
            if let Some(v) = kept
                .map(|j| old.values[j])
                .filter(|v| (p.min..=p.max).contains(v))
            {
                next.values[i] = v;
            }
        }
    }
    next
}

impl PhongApp {
    /// Watches your model's file and reloads it when it changes (`view --model`).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn watching_model(mut self, path: Option<std::path::PathBuf>, ctx: &egui::Context) -> Self {
        self.model_watch = path.clone().map(|p| your_model::watch(p, ctx.clone()));
        self.model_path = path;
        self
    }

    /// A reload of your model, as the file watch delivers one (the tests' way in).
    pub fn reload_your_model(
        &mut self,
        r: Result<Arc<crate::scene::user_model::UserModel>, crate::scene::user_model::ModelError>,
    ) {
        self.apply_reload(r);
    }

    /// Replaces the model editor's text, as typing does (the tests' way in;
    /// the browser test types into the editor itself).
    pub fn edit_model_text(&mut self, text: &str) {
        self.view.model_text = text.to_string();
        self.editor_edit_at = Some(Instant::now());
    }

    /// The model editor's text.
    pub fn model_text(&self) -> &str {
        &self.view.model_text
    }

    /// Why the editor's text did not compile, if it did not.
    pub fn model_error(&self) -> Option<&str> {
        self.readout.model_error.as_deref()
    }

    /// Takes what the watch sent, and keeps the picker's copy of your model
    /// in step with the panel's slider edits.
    pub(super) fn poll_your_model(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        while let Some(r) = self.model_watch.as_ref().and_then(|w| w.rx.try_recv().ok()) {
            self.apply_reload(r);
        }
        if let Some(u) = &self.scene.user {
            self.readout.your_model = Some(u.clone());
        }
    }

    /// The editor's text, compiled once it has rested [`EDIT_PAUSE`]; a
    /// repaint is asked for then, so an idle viewer stays idle otherwise.
    pub(super) fn poll_editor(&mut self, ctx: &egui::Context, edited: bool) {
        if edited {
            self.editor_edit_at = Some(Instant::now());
        }
        let Some(at) = self.editor_edit_at else {
            return;
        };
        let rested = at.elapsed();
        if rested < EDIT_PAUSE {
            ctx.request_repaint_after(EDIT_PAUSE - rested);
            return;
        }
        self.editor_edit_at = None;
        let compiled = UserModel::new("editor.wgsl", &self.view.model_text)
            .and_then(|m| crate::render::shader::check_user(&m).map(|()| m));
        match compiled {
            Ok(m) => {
                let next = reloaded(self.readout.your_model.as_ref(), m);
                // Typing a model shows it.
                self.scene.user = Some(next.clone());
                self.readout.your_model = Some(next);
                self.readout.model_error = None;
            }
            Err(e) => self.readout.model_error = Some(format!("{e} (the last good model stays)")),
        }
    }

    /// A reload: the new model on screen where yours was, or the error.
    pub(super) fn apply_reload(&mut self, r: Reloaded) {
        match r {
            Ok(model) => {
                let next = reloaded(self.readout.your_model.as_ref(), model);
                if self.scene.user.is_some() {
                    self.scene.user = Some(next.clone());
                }
                self.readout.your_model = Some(next);
                self.readout.error = None;
            }
            Err(e) => {
                self.readout.error = Some(format!("your model: {e} (the last good one stays)"))
            }
        }
    }
}

/// The name a saved model gets when it has none yet.
const SAVE_NAME: &str = "my_model.wgsl";

impl PhongApp {
    /// The editor's "Open…" and "Save…".
    pub(super) fn model_file_actions(
        &mut self,
        ctx: &egui::Context,
        actions: &panel::PanelActions,
    ) {
        if actions.open_model_file {
            self.open_model_dialog(ctx);
        }
        if actions.save_model_file {
            self.save_model_file(ctx);
        }
        #[cfg(not(target_arch = "wasm32"))]
        self.poll_model_save(ctx);
    }

    /// Whether `name` is a model file (`.wgsl`): opened as your model, not as a mesh.
    pub(super) fn is_model_file(name: &str) -> bool {
        name.to_ascii_lowercase().ends_with(".wgsl")
    }

    /// Your model from a file the user opened: shown, put in the editor,
    /// and on the desktop watched from then on, as `view --model` does.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn open_model_path(&mut self, ctx: &egui::Context, path: &std::path::Path) {
        let checked =
            UserModel::read(path).and_then(|m| crate::render::shader::check_user(&m).map(|()| m));
        if let Ok(m) = &checked {
            self.view.model_text.clone_from(&m.source);
            self.model_watch = Some(watch(path.to_path_buf(), ctx.clone()));
            self.model_path = Some(path.to_path_buf());
        }
        self.show_opened_model(checked);
    }

    /// Your model from a file the browser read.
    #[cfg(target_arch = "wasm32")]
    pub(super) fn open_model_bytes(&mut self, name: &str, bytes: &[u8]) {
        let checked = std::str::from_utf8(bytes)
            .map_err(|_| ModelError {
                file: crate::scene::quote::quote(name),
                at: None,
                reason: "not UTF-8 text".into(),
            })
            .and_then(|text| UserModel::new(name, text))
            .and_then(|m| crate::render::shader::check_user(&m).map(|()| m));
        if let Ok(m) = &checked {
            self.view.model_text.clone_from(&m.source);
        }
        self.show_opened_model(checked);
    }

    /// An opened model on screen (picked under specular), or why not.
    fn show_opened_model(&mut self, checked: Reloaded) {
        match checked {
            Ok(model) => {
                let next = reloaded(self.readout.your_model.as_ref(), model);
                self.scene.user = Some(next.clone());
                self.readout.your_model = Some(next);
                self.readout.model_error = None;
                self.readout.error = None;
            }
            Err(e) => {
                self.readout.error = Some(format!("your model: {e} (the last good one stays)"))
            }
        }
    }

    fn open_model_dialog(&mut self, ctx: &egui::Context) {
        self.open_dialog_for(ctx, "your model (WGSL)", &["wgsl"]);
    }

    /// The editor's text saved: on the desktop to the watched file, or where
    /// a save dialog says (which is then watched); in the browser, a download.
    fn save_model_file(&mut self, ctx: &egui::Context) {
        #[cfg(not(target_arch = "wasm32"))]
        {
            if let Some(path) = self.model_path.clone() {
                self.write_model(ctx, &path);
                return;
            }
            if self.model_save.is_some() {
                return;
            }
            let (tx, rx) = std::sync::mpsc::channel();
            let ctx = ctx.clone();
            std::thread::spawn(move || {
                let chosen = rfd::FileDialog::new()
                    .add_filter("your model (WGSL)", &["wgsl"])
                    .set_file_name(SAVE_NAME)
                    .save_file();
                if let Some(path) = chosen {
                    let _ = tx.send(path);
                }
                ctx.request_repaint();
            });
            self.model_save = Some(rx);
        }
        #[cfg(target_arch = "wasm32")]
        {
            let _ = ctx;
            let name = self
                .readout
                .your_model
                .as_ref()
                .map_or(SAVE_NAME.to_string(), |c| c.model.name.clone());
            let name = if name == "editor.wgsl" {
                SAVE_NAME.into()
            } else {
                name
            };
            self.readout.link_note = Some(
                match web::download(&name, "text/plain", self.view.model_text.as_bytes()) {
                    Ok(()) => format!("your model downloaded as {name}"),
                    Err(e) => format!("your model not saved: {e}"),
                },
            );
        }
    }

    /// The save dialog's answer: the text written there, and watched.
    #[cfg(not(target_arch = "wasm32"))]
    fn poll_model_save(&mut self, ctx: &egui::Context) {
        let Some(rx) = &self.model_save else { return };
        match rx.try_recv() {
            Ok(path) => {
                self.model_save = None;
                self.write_model(ctx, &path);
                if self.model_path.as_deref() != Some(path.as_path()) {
                    self.model_watch = Some(watch(path.clone(), ctx.clone()));
                    self.model_path = Some(path);
                }
            }
            Err(std::sync::mpsc::TryRecvError::Disconnected) => self.model_save = None,
            Err(std::sync::mpsc::TryRecvError::Empty) => {}
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn write_model(&mut self, _ctx: &egui::Context, path: &std::path::Path) {
        let shown = crate::import::printable(&path.display().to_string());
        self.readout.link_note = Some(match std::fs::write(path, &self.view.model_text) {
            Ok(()) => format!("your model saved to {shown}"),
            Err(e) => format!("your model not saved: {shown}: {e}"),
        });
    }
}
