//! The model list: built-in models and files opened this session, loads
//! on worker threads (natively) or from the page's picker and drops (in the
//! browser), and showing what they load.

use super::*;

impl PhongApp {
    pub(super) fn load_scene(&mut self, scene: Scene) {
        self.scene = scene;
        self.orbit.camera = self.scene.camera;
        self.home = self.scene.camera;
        self.readout.error = None;
    }

    /// Shows model `i` of the list; on failure the error goes to the panel
    /// and the current scene stays.
    pub(super) fn open_model(&mut self, i: usize) {
        let Some((name, source)) = self.models.get(i) else {
            return;
        };
        let name = name.clone();
        let imported = match source {
            ModelSource::Builtin(bytes) => {
                import::load_bytes(bytes, &name, import::Resources::None, None)
            }
            ModelSource::Loaded(imported) => Ok((**imported).clone()),
        };
        match imported {
            Ok(imported) => self.show_import(imported, &name),
            Err(e) => self.readout.error = Some(e.to_string()),
        }
    }

    pub(super) fn show_import(&mut self, mut imported: import::Imported, name: &str) {
        let note = imported.notes();
        let scene = match self.resolve_pending_link(&imported) {
            Some(scene) => scene,
            None => {
                if self.view.smooth_normals
                    && let Err(e) = imported.smooth()
                {
                    // Past the budget: say so, keep the scene on screen.
                    self.readout.error = Some(format!("{name}: {e}"));
                    return;
                }
                let shading = self.scene.shading;
                let mut scene = Scene::from_import(imported);
                scene.shading = shading;
                scene
            }
        };
        // A file's own values outside the limits: say so, keep the scene on screen.
        if let Err(e) = scene.validate() {
            self.readout.error = Some(format!("{name}: the file's {e}"));
            return;
        }
        self.load_scene(scene);
        self.readout.model_name = name.to_string();
        self.readout.load_note = note;
        self.readout.hard_case = None;
    }

    /// Loads a file (from the path field or a drop) into the list and shows it.
    pub(super) fn open_loaded(&mut self, result: LoadResult, name: String) {
        match result {
            Ok(imported) => {
                self.models
                    .push((name.clone(), ModelSource::Loaded(Box::new(imported))));
                self.readout.models.push(name);
                self.current_model = Some(self.models.len() - 1);
                self.open_model(self.models.len() - 1);
            }
            Err(e) => self.readout.error = Some(e.to_string()),
        }
    }

    /// The name the model picker shows for a file given on the command line
    /// (`view FILE`), which is in no list.
    pub fn with_model_name(mut self, name: Option<String>) -> Self {
        if let Some(n) = name {
            self.readout.model_name = n;
        }
        self
    }

    /// Loads a file from disk (a drop, the dialog or the path field) on a
    /// worker thread, so the UI never waits on it; the worker wakes the UI
    /// once when it is done, and the file joins the list then.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn open_file(&mut self, ctx: &egui::Context, path: &std::path::Path) {
        if Self::is_model_file(&path.to_string_lossy()) {
            return self.open_model_path(ctx, path);
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let name = file_label(path);
        let (path, ctx) = (path.to_path_buf(), ctx.clone());
        let worker_path = path.clone();
        let spawned = std::thread::Builder::new()
            .name("phong-lab load".into())
            .spawn(move || {
                let _ = tx.send(import::load_file(&worker_path, None));
                ctx.request_repaint();
            });
        match spawned {
            Ok(_) => self.loading.push((name, path, rx)),
            Err(e) => self.readout.error = Some(format!("could not start a load: {e}")),
        }
        self.readout.loading = self.loading.iter().map(|(n, _, _)| n.clone()).collect();
    }

    /// Takes the loads that have finished into the list (the last one is shown).
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn collect_loads(&mut self) {
        let mut done = Vec::new();
        self.loading.retain(|(name, path, rx)| match rx.try_recv() {
            Ok(result) => {
                done.push((name.clone(), path.clone(), result));
                false
            }
            Err(std::sync::mpsc::TryRecvError::Empty) => true,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => false,
        });
        self.readout.loading = self.loading.iter().map(|(n, _, _)| n.clone()).collect();
        for (name, path, result) in done {
            if let Ok(imported) = &result {
                self.file_paths.insert(imported.source.hash, path);
            }
            self.open_loaded(result, name);
        }
    }

    /// Files dropped on the window (or the page), opened dialogs, and on
    /// the web the files read since the last frame.
    pub(super) fn handle_files(&mut self, ctx: &egui::Context) {
        #[cfg(not(target_arch = "wasm32"))]
        self.collect_loads();
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        for f in dropped {
            #[cfg(not(target_arch = "wasm32"))]
            self.open_file(ctx, f.path());
            #[cfg(target_arch = "wasm32")]
            {
                let name = file_label(f.path());
                // The browser reads a dropped file asynchronously: it joins
                // the picked files and loads on a later frame.
                let picked = self.web.picked.clone();
                let ctx = ctx.clone();
                wasm_bindgen_futures::spawn_local(async move {
                    let bytes = f.bytes_async().await.map_err(web::ReadFailed);
                    picked.borrow_mut().push((name, bytes));
                    ctx.request_repaint();
                });
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(rx) = &self.dialog {
            match rx.try_recv() {
                Ok(path) => {
                    self.dialog = None;
                    self.open_file(ctx, &path);
                }
                Err(std::sync::mpsc::TryRecvError::Disconnected) => self.dialog = None,
                Err(std::sync::mpsc::TryRecvError::Empty) => {}
            }
        }
        #[cfg(target_arch = "wasm32")]
        {
            let picked = std::mem::take(&mut *self.web.picked.borrow_mut());
            for (name, bytes) in picked {
                if Self::is_model_file(&name) {
                    match &bytes {
                        Ok(b) => self.open_model_bytes(&name, b),
                        Err(e) => self.readout.error = Some(e.to_string()),
                    }
                    continue;
                }
                if name.to_ascii_lowercase().ends_with(".json") {
                    match &bytes {
                        Ok(b) if b.len() <= 1 << 20 => {
                            self.open_preset_text(&String::from_utf8_lossy(b), &name)
                        }
                        Ok(_) => {
                            self.readout.link_note =
                                Some(format!("{name}: more than 1 MiB, not a preset"))
                        }
                        Err(e) => self.readout.link_note = Some(e.to_string()),
                    }
                    continue;
                }
                let result = bytes
                    .map_err(|e| import::LoadError::Io {
                        file: name.clone(),
                        what: "the file".into(),
                        reason: e.to_string(),
                    })
                    .and_then(|b| {
                        // Dropped files arrive already read: refuse the large ones here.
                        let limit = import::MAX_FILE_BYTES_WEB;
                        if b.len() as u64 > limit {
                            return Err(import::LoadError::Io {
                                file: name.clone(),
                                what: "the file".into(),
                                reason: format!(
                                    "{} bytes is more than the {limit} a page can load",
                                    b.len()
                                ),
                            });
                        }
                        import::load_bytes(&b, &name, import::Resources::None, None)
                    });
                self.open_loaded(result, name);
            }
        }
    }

    /// The file dialog for glTF files.
    pub(super) fn open_dialog(&mut self, ctx: &egui::Context) {
        self.open_dialog_for(ctx, "glTF 2.0", &["glb", "gltf"]);
    }

    /// A file dialog for files ending in `extensions` (named `what`): the
    /// system's on the desktop (on its own thread, so the viewer keeps
    /// drawing; the path arrives in `dialog`), the browser's on the web.
    pub(super) fn open_dialog_for(&mut self, ctx: &egui::Context, what: &str, extensions: &[&str]) {
        #[cfg(not(target_arch = "wasm32"))]
        {
            if self.dialog.is_some() {
                return;
            }
            let (tx, rx) = std::sync::mpsc::channel();
            let ctx = ctx.clone();
            let (what, extensions): (String, Vec<String>) = (
                what.into(),
                extensions.iter().map(|e| e.to_string()).collect(),
            );
            std::thread::spawn(move || {
                let picked = rfd::FileDialog::new()
                    .add_filter(what, &extensions)
                    .pick_file();
                if let Some(path) = picked {
                    let _ = tx.send(path);
                }
                ctx.request_repaint();
            });
            self.dialog = Some(rx);
        }
        #[cfg(target_arch = "wasm32")]
        {
            let _ = what;
            let accept: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
            web::open_file_dialog(&self.web.picked, ctx, &accept.join(","));
        }
    }
}

/// A file's name for the model list: its last component, else the whole path.
fn file_label(path: &std::path::Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}
