//! Your own model in the viewer: the model picker offers it (the panel's
//! `Readout::your_model`), and the file `view --model` named is watched and
//! reloaded when it changes. The watch polls the file's length and
//! modification time every [`POLL`] on a thread of its own (std only, no
//! watcher crate): a save that writes a new file and renames it over the old
//! one is seen like any other. A file that no longer validates leaves the last
//! good model on screen and shows naga's message with its line and column.

use super::*;
use crate::scene::user_model::{ModelError, UserChoice, UserModel};

/// How often the watched file is looked at: a save shows within a second.
#[cfg(not(target_arch = "wasm32"))]
pub const POLL: std::time::Duration = std::time::Duration::from_millis(250);

/// What the watching thread sends: a model that validated, or why not.
pub(super) type Reloaded = Result<Arc<UserModel>, ModelError>;

/// The watching thread: what it sends, and the means to stop it. Dropping
/// the watch stops the thread and waits for it (at most one [`POLL`]), so no
/// thread outlives the viewer that started it.
#[cfg(not(target_arch = "wasm32"))]
pub(super) struct ModelWatch {
    pub(super) rx: std::sync::mpsc::Receiver<Reloaded>,
    stop: Arc<std::sync::atomic::AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

#[cfg(not(target_arch = "wasm32"))]
impl Drop for ModelWatch {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Starts watching `path`; each change is validated on the watching thread
/// and sent, with a repaint asked of `ctx`.
#[cfg(not(target_arch = "wasm32"))]
pub(super) fn watch(path: std::path::PathBuf, ctx: egui::Context) -> ModelWatch {
    use std::sync::atomic::{AtomicBool, Ordering};
    let (tx, rx) = std::sync::mpsc::channel();
    let stop = Arc::new(AtomicBool::new(false));
    let stopped = stop.clone();
    let stamp = |p: &std::path::Path| {
        std::fs::metadata(p)
            .ok()
            .map(|m| (m.len(), m.modified().ok()))
    };
    let thread = std::thread::spawn(move || {
        let mut last = stamp(&path);
        while !stopped.load(Ordering::Relaxed) {
            std::thread::sleep(POLL);
            let now = stamp(&path);
            // A half-written file (an editor between truncate and write) is
            // seen again at the next poll, when its stamp moves on.
            if now == last || now.is_none() {
                continue;
            }
            last = now;
            let checked = UserModel::read(&path)
                .and_then(|m| crate::render::shader::check_user(&m).map(|()| m));
            if tx.send(checked).is_err() {
                return;
            }
            ctx.request_repaint();
        }
    });
    ModelWatch {
        rx,
        stop,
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
