//! Light gizmos: each light drawn in the viewport where it is (a point
//! light at its position, a directional light on a sphere of directions
//! around the camera's target) and dragged there. A point light turns about
//! the target at its distance from it; a directional light's direction
//! turns on its sphere. A drag that starts on a gizmo moves the light, not
//! the camera; the panel's fields and the link follow, since the drag edits
//! the one scene.

use super::*;
use crate::scene::LightKind;
use glam::Vec3;

/// How close (points) a press must be to a gizmo to take it.
const GRAB: f32 = 10.0;

impl PhongApp {
    /// A drag on a gizmo: moves its light; returns whether it took the drag.
    pub(super) fn gizmo_drag(&mut self, response: &egui::Response, rect: egui::Rect) -> bool {
        if !self.view.light_gizmos {
            return false;
        }
        // Where the press was: a drag starts only once the pointer has moved.
        let pressed_at = response.ctx.input(|i| i.pointer.press_origin());
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(pos) = pressed_at
        {
            self.dragging_light = (0..self.scene.lights.len())
                .filter_map(|i| gizmo_at(&self.scene, rect, i).map(|g| (i, g.distance(pos))))
                .filter(|(_, d)| *d <= GRAB)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i);
        }
        let Some(i) = self.dragging_light else {
            return false;
        };
        if response.drag_stopped() || !response.dragged() {
            self.dragging_light = None;
        }
        let d = response.drag_delta();
        let h = rect.height().max(1.0);
        // A light on the eye's side of the target follows the pointer: right
        // turns it about up towards +x, down about right towards −y.
        let (yaw, pitch) = (
            d.x / h * std::f32::consts::PI,
            d.y / h * std::f32::consts::PI,
        );
        turn_light(&mut self.scene, i, yaw, pitch);
        true
    }

    /// Every light's gizmo, in its colour, over `rect`.
    pub(super) fn paint_gizmos(&self, painter: &egui::Painter, rect: egui::Rect) {
        if !self.view.light_gizmos {
            return;
        }
        for (i, l) in self.scene.lights.iter().enumerate() {
            let Some(at) = gizmo_at(&self.scene, rect, i) else {
                continue;
            };
            let c = (l.color.clamp(Vec3::ZERO, Vec3::ONE) * 255.0)
                .to_array()
                .map(|v| v as u8);
            let fill = egui::Color32::from_rgb(c[0], c[1], c[2]);
            painter.circle(at, 6.0, fill, egui::Stroke::new(1.5, egui::Color32::WHITE));
            if l.kind == LightKind::Directional {
                painter.circle_stroke(at, 9.0, egui::Stroke::new(1.0, egui::Color32::WHITE));
            }
        }
    }
}

/// Where light `i`'s gizmo is drawn: a point light at its position, a
/// directional light at the target plus its direction times a radius of
/// 0.8 of the view's half-height there. `None` behind the eye.
pub fn gizmo_at(scene: &Scene, rect: egui::Rect, i: usize) -> Option<egui::Pos2> {
    let l = scene.lights.get(i)?;
    let p = match l.kind {
        LightKind::Point => l.vector,
        LightKind::Directional => {
            scene.camera.target + l.vector.normalize_or_zero() * sphere_radius(scene)
        }
    };
    super::probe::project(scene, rect, p.as_dvec3())
}

fn sphere_radius(scene: &Scene) -> f32 {
    let distance = (scene.camera.eye - scene.camera.target).length();
    0.8 * distance * (scene.camera.fov_y_deg.to_radians() / 2.0).tan()
}

/// Turns light `i` by `yaw` about the camera's up axis and `pitch` about
/// its right axis: about the target for a point light (its distance kept),
/// the direction itself for a directional light.
pub fn turn_light(scene: &mut Scene, i: usize, yaw: f32, pitch: f32) {
    let view = scene.camera.view_from_world();
    // The rows of the view rotation are the camera's axes in world space.
    let right = Vec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
    let up = Vec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
    let turn = glam::Quat::from_axis_angle(up, yaw) * glam::Quat::from_axis_angle(right, pitch);
    let target = scene.camera.target;
    let Some(l) = scene.lights.get_mut(i) else {
        return;
    };
    l.vector = match l.kind {
        LightKind::Point => target + turn * (l.vector - target),
        LightKind::Directional => turn * l.vector,
    };
}
