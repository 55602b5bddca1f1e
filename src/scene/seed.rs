//! The seed scene's constants: the three.js assignment phong-lab started from,
//! defined once and named everywhere else.

use glam::Vec3;

/// The torus ring radius (three.js `TorusGeometry(10, 3, 16, 25)`).
pub const TORUS_RADIUS: f32 = 10.0;
/// The torus tube radius.
pub const TORUS_TUBE: f32 = 3.0;
/// Radial segments (around the tube).
pub const TORUS_RADIAL: u32 = 16;
/// Tubular segments (around the ring).
pub const TORUS_TUBULAR: u32 = 25;
/// The procedural sphere's radius (the same size as the seed's ring).
pub const SPHERE_RADIUS: f32 = 10.0;
/// The point light's position in world space.
pub const LIGHT_POSITION: Vec3 = Vec3::new(-20.0, 10.0, 10.0);
/// The point light's intensity I_p (grey).
pub const LIGHT_INTENSITY: f32 = 0.7;
/// The ambient intensity I_a (grey).
pub const AMBIENT_INTENSITY: f32 = 0.3;
/// k_a and k_d.
pub const ALBEDO: Vec3 = Vec3::new(0.25, 0.25, 0.85);
/// k_s.
pub const SPECULAR: Vec3 = Vec3::ONE;
/// The shininess n.
pub const SHININESS: f32 = 16.0;
/// The camera's vertical field of view in degrees.
pub const FOV_Y_DEG: f32 = 75.0;
/// The camera's position (looking at the origin).
pub const EYE: Vec3 = Vec3::new(0.0, 0.0, 25.0);
/// The torus' outer radius: the size the seed's camera and light are placed for.
pub const OUTER_RADIUS: f32 = TORUS_RADIUS + TORUS_TUBE;

/// The seed light's colour: I_p as a grey.
pub fn light_color() -> Vec3 {
    Vec3::splat(LIGHT_INTENSITY)
}
