//! A lost GPU device (a driver reset, the browser's watchdog) gives a
//! message and a recovered viewer, not a dead window. eframe can't swap its
//! device at run time, so the viewer starts again on a new one with the same
//! scene, carried by its link: natively a new process (`phong-lab view
//! --link … [--scene FILE]`, the file from the path it was opened from),
//! in the browser a reload of the page, whose address holds the link.

use super::PhongApp;

/// The command line that reopens the viewer on `link`, with the file at
/// `path` when the link names one.
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
pub fn relaunch_args(
    link: &str,
    path: Option<&std::path::Path>,
    model: Option<&std::path::Path>,
) -> Vec<std::ffi::OsString> {
    let mut args: Vec<std::ffi::OsString> = vec!["view".into(), "--link".into(), link.into()];
    if let Some(m) = model {
        args.push("--model".into());
        args.push(m.as_os_str().to_owned());
    }
    if let Some(p) = path {
        args.push("--scene".into());
        args.push(p.as_os_str().to_owned());
    }
    args
}

impl PhongApp {
    /// What the lost device said, if it is lost.
    pub(super) fn lost_reason(&self) -> Option<String> {
        self.lost.lock().ok().and_then(|l| l.clone())
    }

    /// The frame after the device was lost: no GPU work, a message, and
    /// (where the app was started to recover) a new viewer on the same scene.
    pub(super) fn lost_ui(&mut self, ui: &mut egui::Ui, reason: &str) {
        if self.recover && !self.recovering {
            self.recovering = true;
            self.readout.link_note = Some(self.restart());
        }
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("The GPU device was lost");
            ui.label(reason);
            ui.label(format!("The scene: #{}", self.readout.link));
            if let Some(note) = &self.readout.link_note {
                ui.label(note);
            }
        });
    }

    /// Starts the viewer again on a new device, with this scene.
    #[cfg(not(target_arch = "wasm32"))]
    fn restart(&self) -> String {
        let path = self
            .scene
            .file()
            .and_then(|id| self.file_paths.get(&id.hash));
        // Your model, where it is on screen, from the file it is watched in;
        // the editor's, from a copy of its text (the link names it by hash).
        let mut link = self.readout.link.clone();
        let model = match (&self.scene.user, &self.model_path) {
            (Some(_), Some(p)) => Some(p.clone()),
            (Some(u), None) => {
                let copy = std::env::temp_dir()
                    .join(format!("phong-lab-editor-{}.wgsl", std::process::id()));
                match std::fs::write(&copy, &u.model.source) {
                    Ok(()) => Some(copy),
                    Err(_) => {
                        let mut without = self.scene.clone();
                        without.user = None;
                        link =
                            crate::scene::link::encode(&crate::scene::state::State::of(&without));
                        None
                    }
                }
            }
            (None, _) => None,
        };
        let args = relaunch_args(&link, path.map(|p| p.as_path()), model.as_deref());
        let spawned = std::env::current_exe()
            .and_then(|exe| std::process::Command::new(exe).args(&args).spawn());
        match spawned {
            Ok(_) => {
                eprintln!(
                    "phong-lab: the GPU device was lost; the viewer starts again on a new one"
                );
                "a new viewer is starting with this scene; this window can be closed".into()
            }
            Err(e) => format!(
                "could not start a new viewer ({e}): run `phong-lab view --link '{}'`",
                self.readout.link
            ),
        }
    }

    /// Reloads the page: its address holds the scene's link.
    #[cfg(target_arch = "wasm32")]
    fn restart(&self) -> String {
        match web_sys::window().map(|w| w.location().reload()) {
            Some(Ok(())) => "reloading the page with this scene".into(),
            _ => "reload the page: its address holds this scene".into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_relaunch_carries_the_link_and_the_file() {
        let args = relaunch_args("v1&n=3", Some(std::path::Path::new("/m/a b.glb")), None);
        assert_eq!(args, ["view", "--link", "v1&n=3", "--scene", "/m/a b.glb"]);
        assert_eq!(relaunch_args("v1", None, None), ["view", "--link", "v1"]);
        let with_model = relaunch_args("v1", None, Some(std::path::Path::new("/m/mine.wgsl")));
        assert_eq!(
            with_model,
            ["view", "--link", "v1", "--model", "/m/mine.wgsl"]
        );
    }
}
