//! The f64 model and the f64 reference image, with no GPU: the numbers
//! phong-lab measures every GPU image against.
//!
//! ```text
//! cargo run --example reference -- reference.png
//! ```
//!
//! Prints the model at one point of the seed's torus, term by term, and
//! writes the seed's reference image (ray-cast against the same triangles
//! the GPU draws, shaded in f64, under the scene's scheme).

use phong_lab::glam::DVec3;
use phong_lab::model::{self, NormalHandling};
use phong_lab::{Scene, reference};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "reference.png".into());
    let scene = Scene::seed();
    let (material, lighting) = (scene.reference_material(), scene.reference_lighting());

    // The model at the top of the tube, facing the camera: (10, 0, 3), N = +z.
    let (p, n) = (DVec3::new(10.0, 0.0, 3.0), DVec3::Z);
    let c = model::phong(p, n, &material, &lighting, NormalHandling::Renormalize);
    println!(
        "seed at {p}, N = {n}: intensity {c:.6}, display {:.6}",
        model::display(c)
    );

    // The reference image: one f64 colour per covered pixel.
    let (width, height) = (640, 480);
    let hits = reference::raycast::cast(&scene, width, height)?;
    let image = hits.shade(
        scene.shading,
        &material,
        &lighting,
        NormalHandling::Renormalize,
    );
    let mut png = image::RgbImage::new(width, height);
    for (i, c) in image.iter().enumerate() {
        let c = c.map_or([0; 3], |c| {
            (c * 255.0)
                .round()
                .to_array()
                .map(|v| v.clamp(0.0, 255.0) as u8)
        });
        png.put_pixel(i as u32 % width, i as u32 / width, image::Rgb(c));
    }
    png.save(&out)?;
    let covered = image.iter().flatten().count();
    println!("wrote {out} ({width}x{height}, {covered} pixels covered)");
    Ok(())
}
