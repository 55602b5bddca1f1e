//! The perspective camera and orbit controls in the manner of three.js OrbitControls.

use glam::{DMat4, DVec3, Mat4, Vec3};

/// A perspective camera looking from `eye` at `target`, +Y up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position in world space.
    pub eye: Vec3,
    /// The point looked at (and orbited around).
    pub target: Vec3,
    /// Vertical field of view in degrees.
    pub fov_y_deg: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
}

impl Camera {
    /// The seed's camera: fov 75°, near 0.1, far 1000, at (0,0,25) looking at the origin.
    pub fn seed() -> Self {
        Camera {
            eye: super::seed::EYE,
            target: Vec3::ZERO,
            fov_y_deg: super::seed::FOV_Y_DEG,
            near: 0.1,
            far: 1000.0,
        }
    }

    /// World to view (right-handed, looking down −Z), +Y up. Built in f64,
    /// so an eye 10⁻³⁰ from its target still has a direction.
    pub fn view_from_world(&self) -> Mat4 {
        let (eye, target) = (self.eye.as_dvec3(), self.target.as_dvec3());
        DMat4::look_at_rh(eye, target, up(target - eye)).as_mat4()
    }

    /// View to clip, with wgpu's depth range [0, 1].
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(self.fov_y_deg.to_radians(), aspect, self.near, self.far)
    }
}

/// The up vector for a view along `forward`: +Y, except along ±Y itself,
/// where +Y has no side to it. There it is the limit from an eye nudged
/// towards +Z, as three.js's `lookAt` nudges: −Z looking down, +Z looking up.
fn up(forward: DVec3) -> DVec3 {
    let f = forward / forward.abs().max_element();
    if f.x == 0.0 && f.z == 0.0 {
        DVec3::Z * f.y.signum()
    } else {
        DVec3::Y
    }
}

/// Orbit controls: drag to rotate around the target, wheel to dolly, right or
/// middle drag to pan. Angles follow three.js's spherical coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The camera being driven.
    pub camera: Camera,
}

impl OrbitCamera {
    /// Rotates by a drag of (dx, dy) pixels in a viewport `height` pixels tall.
    /// A drag across the full height turns the camera by one full turn, as in three.js.
    pub fn rotate(&mut self, dx: f32, dy: f32, height: f32) {
        let c = &mut self.camera;
        let offset = c.eye - c.target;
        let radius = offset.length();
        if radius <= 0.0 || height <= 0.0 {
            return;
        }
        let mut theta = offset.x.atan2(offset.z);
        let mut phi = (offset.y / radius).clamp(-1.0, 1.0).acos();
        theta -= std::f32::consts::TAU * dx / height;
        phi -= std::f32::consts::TAU * dy / height;
        // Keep away from the poles, where the up vector would be parallel to the view.
        phi = phi.clamp(1e-3, std::f32::consts::PI - 1e-3);
        let offset =
            Vec3::new(phi.sin() * theta.sin(), phi.cos(), phi.sin() * theta.cos()) * radius;
        c.eye = c.target + offset;
    }

    /// Dollies in (`steps` > 0) or out by 5% a step, like three.js's zoomSpeed 1.
    pub fn dolly(&mut self, steps: f32) {
        let c = &mut self.camera;
        let offset = c.eye - c.target;
        let scale = 0.95f32.powf(steps);
        let new = offset * scale;
        // Stay well inside the near and far planes.
        let len = new.length();
        if len > c.near * 2.0 && len < c.far * 0.5 {
            c.eye = c.target + new;
        }
    }

    /// Pans by a drag of (dx, dy) pixels: the point under the cursor follows it.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let c = &mut self.camera;
        if height <= 0.0 {
            return;
        }
        let offset = c.eye - c.target;
        let dist = offset.length() * (c.fov_y_deg.to_radians() / 2.0).tan();
        let forward = (-offset).normalize_or_zero();
        let right = forward
            .cross(up(forward.as_dvec3()).as_vec3())
            .normalize_or_zero();
        let up = right.cross(forward);
        let delta = (-right * dx + up * dy) * (2.0 * dist / height);
        c.eye += delta;
        c.target += delta;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_keeps_distance_and_full_height_drag_is_one_turn() {
        let mut o = OrbitCamera {
            camera: Camera::seed(),
        };
        o.rotate(100.0, 0.0, 400.0);
        assert!(((o.camera.eye - o.camera.target).length() - 25.0).abs() < 1e-3);
        assert!(
            o.camera.eye.x < 0.0,
            "dragging right moves the eye left: {}",
            o.camera.eye
        );
        o.rotate(300.0, 0.0, 400.0);
        assert!(
            (o.camera.eye - Camera::seed().eye).length() < 1e-3,
            "{}",
            o.camera.eye
        );
    }

    #[test]
    fn pan_moves_eye_and_target_together() {
        let mut o = OrbitCamera {
            camera: Camera::seed(),
        };
        o.pan(10.0, 0.0, 100.0);
        assert!(o.camera.target.x < 0.0);
        assert_eq!(o.camera.eye - o.camera.target, Camera::seed().eye);
    }
}
