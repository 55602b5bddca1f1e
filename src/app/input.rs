//! The viewer's hands and keys: orbit, pan and zoom by mouse or touch, and
//! the keyboard shortcuts, declared once in [`SHORTCUTS`] (the `?` list,
//! docs/viewer.md and the tests read it).
//!
//! Touch: one finger orbits (the platform turns it into a pointer, as a
//! mouse drag), two fingers pinch to zoom and drag to pan, and a double tap
//! resets the camera (a double click). While two fingers are down the
//! pointer's drag is not an orbit.

use super::PhongApp;
use super::panel::{HeatmapMode, PanelActions};
use crate::model::Lobe;
use crate::scene::Shading;

/// What a shortcut does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyAction {
    /// Pick this scheme.
    Scheme(Shading),
    /// The next specular model (lobe).
    NextLobe,
    /// The split view on or off.
    Split,
    /// The heat-map against f64 on or off.
    Heatmap,
    /// The camera back to where the scene put it.
    ResetCamera,
    /// Save the picture (a dialog natively, a download in the browser).
    SaveImage,
    /// Copy the link to the clipboard.
    CopyLink,
    /// Show or hide the list of shortcuts.
    Help,
}

/// One shortcut: a key with no Ctrl, Cmd or Alt, so none of them takes a
/// key the browser keeps for itself (Ctrl+L, Ctrl+S).
pub struct Shortcut {
    /// The key.
    pub key: egui::Key,
    /// What it does.
    pub action: KeyAction,
}

/// Every shortcut.
pub const SHORTCUTS: &[Shortcut] = &[
    Shortcut {
        key: egui::Key::Num1,
        action: KeyAction::Scheme(Shading::Flat),
    },
    Shortcut {
        key: egui::Key::Num2,
        action: KeyAction::Scheme(Shading::Gouraud),
    },
    Shortcut {
        key: egui::Key::Num3,
        action: KeyAction::Scheme(Shading::Phong),
    },
    Shortcut {
        key: egui::Key::B,
        action: KeyAction::NextLobe,
    },
    Shortcut {
        key: egui::Key::S,
        action: KeyAction::Split,
    },
    Shortcut {
        key: egui::Key::H,
        action: KeyAction::Heatmap,
    },
    Shortcut {
        key: egui::Key::R,
        action: KeyAction::ResetCamera,
    },
    Shortcut {
        key: egui::Key::P,
        action: KeyAction::SaveImage,
    },
    Shortcut {
        key: egui::Key::L,
        action: KeyAction::CopyLink,
    },
    Shortcut {
        key: egui::Key::Questionmark,
        action: KeyAction::Help,
    },
];

impl KeyAction {
    /// What the `?` list says it does; the scheme's and the lobe's names
    /// come from their declarations.
    pub fn describe(self) -> String {
        match self {
            KeyAction::Scheme(s) => format!("{} shading", s.title()),
            KeyAction::NextLobe => format!(
                "next specular model ({})",
                Lobe::ALL
                    .iter()
                    .map(|l| l.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            KeyAction::Split => "split view on or off".into(),
            KeyAction::Heatmap => "heat-map against f64 on or off".into(),
            KeyAction::ResetCamera => "reset the camera".into(),
            KeyAction::SaveImage => "save the picture".into(),
            KeyAction::CopyLink => "copy the link".into(),
            KeyAction::Help => "this list".into(),
        }
    }
}

/// The shortcut's key as the `?` list writes it.
pub fn key_label(key: egui::Key) -> &'static str {
    key.symbol_or_name()
}

/// The shortcuts pressed this frame, unless a text field has the keyboard
/// (the model editor, a path): then none fires.
fn pressed(ctx: &egui::Context) -> Vec<KeyAction> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    ctx.input_mut(|i| {
        if i.modifiers.ctrl || i.modifiers.command || i.modifiers.alt || i.modifiers.mac_cmd {
            return Vec::new();
        }
        SHORTCUTS
            .iter()
            .filter(|s| i.consume_key(egui::Modifiers::NONE, s.key))
            .map(|s| s.action)
            .collect()
    })
}

impl PhongApp {
    /// How the viewport shows the scene (what the shortcuts switch).
    pub fn view(&self) -> &super::panel::ViewOptions {
        &self.view
    }

    /// The view's options to change, as the panel does (for tests and hosts).
    pub fn view_mut(&mut self) -> &mut super::panel::ViewOptions {
        &mut self.view
    }

    /// Applies this frame's shortcuts: the ones a panel button also has go
    /// through the same actions.
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context, actions: &mut PanelActions) {
        for action in pressed(ctx) {
            match action {
                KeyAction::Scheme(s) => self.scene.shading = s,
                KeyAction::NextLobe => {
                    let all = Lobe::ALL;
                    let at = all.iter().position(|&l| l == self.scene.material.specular);
                    self.scene.material.specular = all[at.map_or(0, |i| (i + 1) % all.len())];
                }
                KeyAction::Split => self.view.split = !self.view.split,
                KeyAction::Heatmap => {
                    self.view.heatmap = match self.view.heatmap {
                        HeatmapMode::Off => HeatmapMode::VsReference,
                        _ => HeatmapMode::Off,
                    }
                }
                KeyAction::ResetCamera => {
                    self.orbit.camera = self.home;
                    self.scene.camera = self.home;
                }
                KeyAction::SaveImage => actions.save_image = true,
                KeyAction::CopyLink => actions.copy_link = true,
                KeyAction::Help => self.view.shortcuts_shown = !self.view.shortcuts_shown,
            }
        }
    }

    /// The `?` list, while it is shown.
    pub(super) fn shortcuts_window(&mut self, ctx: &egui::Context) {
        let mut open = self.view.shortcuts_shown;
        egui::Window::new("Keyboard shortcuts")
            .open(&mut open)
            .collapsible(false)
            .resizable(false)
            .show(ctx, |ui| {
                egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                    for s in SHORTCUTS {
                        ui.monospace(key_label(s.key));
                        ui.label(s.action.describe());
                        ui.end_row();
                    }
                });
                ui.small("Not while a text field has the keyboard; no Ctrl, Cmd or Alt.");
            });
        self.view.shortcuts_shown = open;
    }

    /// Mouse and touch on the viewport: orbit, pan, zoom, reset.
    pub(super) fn handle_orbit(&mut self, ui: &egui::Ui, response: &egui::Response) {
        let h = response.rect.height();
        let delta = response.drag_delta();
        // Two fingers or more: pinch zooms, their common drag pans.
        let touch = ui.input(|i| i.multi_touch()).filter(|t| t.num_touches >= 2);
        if let Some(t) = touch {
            if response.contains_pointer() || response.dragged() {
                // 0.95 a step (`dolly`): a pinch to twice the spread halves the distance.
                self.orbit.dolly((1.0 / t.zoom_delta).ln() / 0.95f32.ln());
                self.orbit
                    .pan(t.translation_delta.x, t.translation_delta.y, h);
            }
        } else if response.dragged_by(egui::PointerButton::Primary) {
            self.orbit.rotate(delta.x, delta.y, h);
        } else if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            self.orbit.pan(delta.x, delta.y, h);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                // One wheel notch is about 50 points of scroll.
                self.orbit.dolly(scroll / 50.0);
            }
        }
        if response.double_clicked() {
            self.orbit.camera = self.home;
        }
        self.scene.camera = self.orbit.camera;
    }
}
