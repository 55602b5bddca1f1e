//! The pixel probe: one pixel's computation in the model's own terms, the
//! GPU's values (the probe variant, `render::probe`) beside the f64 model's
//! at the same surface point (the single-pixel ray-cast), each step with
//! its difference. `phong-lab probe` prints it, and the viewer's panel
//! shows the same numbers.
//!
//! Everything is in world space: the GPU works in view space, and its
//! vectors are turned back by the camera's (rigid) view matrix.

use glam::{DMat4, DVec3, Vec4Swizzles as _};
use serde::Serialize;

use crate::model::NormalHandling;
use crate::model::probe::{self, LightSteps, Steps};
use crate::reference::raycast::{self, SurfacePoint};
use crate::render::probe::{GpuProbe, LightSlot, Slot};
use crate::render::{GpuContext, RenderError, Renderer};
use crate::scene::{LightKind, Scene, Shading};

/// One light's steps as the GPU took them (world space).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GpuLight {
    /// L.
    pub l: [f64; 3],
    /// R or H.
    pub lobe_vector: [f64; 3],
    /// N·L before clamping, and after.
    pub n_dot_l: [f64; 2],
    /// R·V or N·H before clamping, and after.
    pub cosine: [f64; 2],
    /// The clamped cosine raised to n.
    pub power: f64,
    /// The diffuse term.
    pub diffuse: [f64; 3],
    /// The specular term.
    pub specular: [f64; 3],
    /// I_p after attenuation.
    pub radiance: [f64; 3],
}

/// The GPU's steps at the pixel (world space). Under Gouraud only `point`,
/// `sum` and `display` are the fragment's; the rest are zero.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GpuSteps {
    /// The surface point.
    pub point: [f64; 3],
    /// The normal as it arrived, and its length.
    pub normal_in: [f64; 3],
    /// Its length.
    pub normal_length: f64,
    /// The normal used.
    pub normal: [f64; 3],
    /// V.
    pub v: [f64; 3],
    /// The tint.
    pub tint: [f64; 3],
    /// The ambient term.
    pub ambient: [f64; 3],
    /// Each light, in the scene's order.
    pub lights: Vec<GpuLight>,
    /// The sum, unclamped.
    pub sum: [f64; 3],
    /// Clamped to [0, 1].
    pub display: [f64; 3],
    /// The 8-bit value written.
    pub levels: [u8; 3],
}

/// A vertex of the probed triangle under Gouraud: the model there, in f64.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VertexColor {
    /// Its position.
    pub position: [f64; 3],
    /// Its normal.
    pub normal: [f64; 3],
    /// The model's colour there, unclamped.
    pub color: [f64; 3],
    /// The pixel's barycentric weight of it.
    pub weight: f64,
}

/// The probe of one pixel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Probe {
    /// The pixel (column, row from the top).
    pub pixel: [u32; 2],
    /// The image size.
    pub size: [u32; 2],
    /// The scheme.
    pub shading: Shading,
    /// The lobe's name and its cosine's ("R·V" or "N·H").
    pub lobe: &'static str,
    /// R·V or N·H.
    pub cosine: &'static str,
    /// The GPU's steps, `None` where the pixel shows no surface.
    pub gpu: Option<GpuSteps>,
    /// The f64 model's steps at the ray-cast's surface point; under
    /// Gouraud, the interpolation of `vertices`' colours.
    pub reference: Option<ReferenceSteps>,
    /// Under Gouraud, the triangle's vertices.
    pub vertices: Option<[VertexColor; 3]>,
    /// Under Flat, the triangle's geometric normal.
    pub face_normal: Option<[f64; 3]>,
    /// How each light is named, in the scene's order.
    pub lights: Vec<String>,
}

/// The f64 steps, as the probe reports them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReferenceSteps {
    /// The steps at the surface point (under Gouraud: at the point, with
    /// the pixel's own normal, for reading; the value is `sum`).
    #[serde(serialize_with = "steps_json")]
    pub steps: Steps,
    /// The value the scheme gives: the steps' sum, or under Gouraud the
    /// vertices' colours interpolated.
    pub sum: [f64; 3],
    /// Clamped to [0, 1].
    pub display: [f64; 3],
    /// The 8-bit value.
    pub levels: [u8; 3],
}

/// The GPU's and the f64 model's steps at pixel `pixel` of `scene` at `size`.
pub fn probe(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    size: (u32, u32),
    pixel: (u32, u32),
) -> Result<Probe, RenderError> {
    let record = renderer.probe(&ctx.device, &ctx.queue, scene, size, pixel)?;
    Ok(compare(scene, size, pixel, &record))
}

/// The report of `record` (the GPU's) beside the f64 model at the same pixel.
pub fn compare(scene: &Scene, size: (u32, u32), pixel: (u32, u32), record: &GpuProbe) -> Probe {
    let surface = raycast::cast_pixel(scene, size.0, size.1, pixel.0, pixel.1);
    let lobe = scene.material.specular;
    Probe {
        pixel: [pixel.0, pixel.1],
        size: [size.0, size.1],
        shading: scene.shading,
        lobe: lobe.name(),
        cosine: lobe.cosine().name(),
        gpu: record.covered().then(|| gpu_steps(scene, size, record)),
        reference: surface.map(|s| reference(scene, &s)),
        vertices: surface
            .filter(|_| scene.shading == Shading::Gouraud)
            .map(|s| vertex_colors(scene, &s)),
        face_normal: surface
            .filter(|_| scene.shading == Shading::Flat)
            .map(|s| s.face_normal.to_array()),
        lights: (0..scene.lights.len())
            .map(|j| light_label(scene, j))
            .collect(),
    }
}

fn gpu_steps(scene: &Scene, size: (u32, u32), r: &GpuProbe) -> GpuSteps {
    let aspect = size.0 as f32 / size.1 as f32;
    let world_from_view: DMat4 = scene
        .transforms(aspect)
        .view_from_world
        .as_dmat4()
        .inverse();
    let v3 = |v: [f32; 4]| glam::Vec4::from_array(v).xyz().as_dvec3();
    let point = |s: Slot| world_from_view.transform_point3(v3(r.get(s))).to_array();
    let dir = |v: [f32; 4]| world_from_view.transform_vector3(v3(v)).to_array();
    let rgb = |v: [f32; 4]| v3(v).to_array();
    let lights = (0..scene.lights.len().min(crate::scene::MAX_LIGHTS))
        .map(|j| {
            let i = scene.shader_light_index(j);
            let (lobe, dots) = (
                r.light(i, LightSlot::LobeVector),
                r.light(i, LightSlot::Dots),
            );
            GpuLight {
                l: dir(r.light(i, LightSlot::L)),
                lobe_vector: dir(lobe),
                n_dot_l: [dots[0] as f64, dots[1] as f64],
                cosine: [lobe[3] as f64, dots[2] as f64],
                power: dots[3] as f64,
                diffuse: rgb(r.light(i, LightSlot::Diffuse)),
                specular: rgb(r.light(i, LightSlot::Specular)),
                radiance: rgb(r.light(i, LightSlot::Radiance)),
            }
        })
        .collect();
    let display = v3(r.get(Slot::Display));
    GpuSteps {
        point: point(Slot::Point),
        normal_in: dir(r.get(Slot::NormalIn)),
        normal_length: r.get(Slot::NormalIn)[3] as f64,
        normal: dir(r.get(Slot::Normal)),
        v: dir(r.get(Slot::View)),
        tint: rgb(r.get(Slot::Tint)),
        ambient: rgb(r.get(Slot::Ambient)),
        lights,
        sum: rgb(r.get(Slot::Sum)),
        display: display.to_array(),
        levels: probe::levels(display),
    }
}

/// The f64 steps at the surface the ray-cast found, by the scheme's normal.
fn reference(scene: &Scene, s: &SurfacePoint) -> ReferenceSteps {
    let (m, l) = (scene.reference_material(), scene.reference_lighting());
    let normal = match scene.shading {
        Shading::Flat => s.face_normal,
        Shading::Gouraud | Shading::Phong => s.normal,
    };
    let steps = probe::steps(
        s.position,
        normal,
        s.tint,
        &m,
        &l,
        NormalHandling::Renormalize,
    );
    let sum = match scene.shading {
        Shading::Gouraud => vertex_colors(scene, s).iter().fold(DVec3::ZERO, |a, v| {
            a + DVec3::from_array(v.color) * v.weight
        }),
        Shading::Flat | Shading::Phong => steps.sum,
    };
    let display = scene.reference_lighting().display(sum);
    ReferenceSteps {
        steps,
        sum: sum.to_array(),
        display: display.to_array(),
        levels: probe::levels(display),
    }
}

/// The triangle's vertices with the model's colour at each (f64), and the
/// pixel's weights.
fn vertex_colors(scene: &Scene, s: &SurfacePoint) -> [VertexColor; 3] {
    let (m, l) = (scene.reference_material(), scene.reference_lighting());
    let weights = s.bary.to_array();
    std::array::from_fn(|k| {
        let (p, n) = s.vertices[k];
        let c = crate::model::phong_tinted(
            p,
            n,
            s.vertex_tints[k],
            &m,
            &l,
            NormalHandling::Renormalize,
        );
        VertexColor {
            position: p.to_array(),
            normal: n.to_array(),
            color: c.to_array(),
            weight: weights[k],
        }
    })
}

/// The f64 steps as JSON: the same fields as [`GpuSteps`] where they exist.
fn steps_json<S: serde::Serializer>(s: &Steps, ser: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Light {
        l: [f64; 3],
        lobe_vector: [f64; 3],
        n_dot_l: [f64; 2],
        cosine: [f64; 2],
        power: f64,
        diffuse: [f64; 3],
        specular: [f64; 3],
        radiance: [f64; 3],
    }
    #[derive(Serialize)]
    struct Out {
        point: [f64; 3],
        normal_in: [f64; 3],
        normal_length: f64,
        normal: [f64; 3],
        v: [f64; 3],
        tint: [f64; 3],
        ambient: [f64; 3],
        lights: Vec<Light>,
    }
    let light = |l: &LightSteps| Light {
        l: l.l.to_array(),
        lobe_vector: l.lobe_vector.to_array(),
        n_dot_l: [l.n_dot_l, l.n_dot_l.max(0.0)],
        cosine: [l.cosine, l.cosine.clamp(0.0, 1.0)],
        power: l.power,
        diffuse: l.diffuse.to_array(),
        specular: l.specular.to_array(),
        radiance: l.radiance.to_array(),
    };
    Out {
        point: s.point.to_array(),
        normal_in: s.normal_in.to_array(),
        normal_length: s.normal_in.length(),
        normal: s.normal.to_array(),
        v: s.v.to_array(),
        tint: s.tint.to_array(),
        ambient: s.ambient.to_array(),
        lights: s.lights.iter().map(light).collect(),
    }
    .serialize(ser)
}

/// How the report names scene light `j`.
fn light_label(scene: &Scene, j: usize) -> String {
    let l = &scene.lights[j];
    let v = l.vector;
    match l.kind {
        LightKind::Point => format!(
            "light {} (point at {:.4}, {:.4}, {:.4})",
            j + 1,
            v.x,
            v.y,
            v.z
        ),
        LightKind::Directional => {
            format!(
                "light {} (directional, towards {:.4}, {:.4}, {:.4})",
                j + 1,
                v.x,
                v.y,
                v.z
            )
        }
    }
}

/// A vector's or colour's largest difference between the GPU's and the f64 value.
fn diff(a: [f64; 3], b: DVec3) -> f64 {
    (DVec3::from_array(a) - b).abs().max_element()
}

fn v3(v: [f64; 3]) -> String {
    format!("({:+.6}, {:+.6}, {:+.6})", v[0], v[1], v[2])
}

/// One step of the report: its name, the GPU's value, the f64 model's and
/// their largest difference, as text. A light's heading has empty values.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The step ("N·L -> clamped"); indented under its light.
    pub name: String,
    /// The GPU's value.
    pub gpu: String,
    /// The f64 model's.
    pub reference: String,
    /// The largest difference (colours in 8-bit levels).
    pub diff: String,
}

/// The rows of one report, built in order.
struct Rows {
    rows: Vec<Row>,
    /// The GPU has these steps (not under Gouraud, whose fragment has only its colour).
    gpu: bool,
}

/// What the GPU column says where the GPU's fragment has no such step.
const PER_VERTEX: &str = "per vertex (below)";

impl Rows {
    fn push(&mut self, name: &str, gpu: String, reference: String, diff: String) {
        let (gpu, diff) = if self.gpu || gpu.is_empty() {
            (gpu, diff)
        } else {
            (PER_VERTEX.to_string(), String::new())
        };
        self.rows.push(Row {
            name: name.to_string(),
            gpu,
            reference,
            diff,
        });
    }
    fn vector(&mut self, name: &str, a: [f64; 3], b: DVec3) {
        self.push(name, v3(a), v3(b.to_array()), format!("{:.2e}", diff(a, b)));
    }
    fn colour(&mut self, name: &str, a: [f64; 3], b: DVec3) {
        let d = format!("{:.3} levels", diff(a, b) * 255.0);
        self.push(name, v3(a), v3(b.to_array()), d);
    }
    fn scalar(&mut self, name: &str, a: f64, b: f64) {
        let d = format!("{:.2e}", (a - b).abs());
        self.push(name, format!("{a:.6e}"), format!("{b:.6e}"), d);
    }
    fn clamped(&mut self, name: &str, a: [f64; 2], b: [f64; 2]) {
        let pair = |a: [f64; 2]| format!("{:+.6} -> {:.6}", a[0], a[1]);
        let d = format!("{:.2e}", (a[0] - b[0]).abs());
        self.push(name, pair(a), pair(b), d);
    }
}

impl Probe {
    /// The steps, GPU beside f64, in the model's order; empty where the
    /// pixel shows a surface to one side only (see [`Probe::text`]). Under
    /// Gouraud the f64 steps at the point are listed for reading, and the
    /// GPU's column says they were taken per vertex.
    pub fn rows(&self) -> Vec<Row> {
        let (Some(g), Some(r)) = (&self.gpu, &self.reference) else {
            return Vec::new();
        };
        let mut rows = Rows {
            rows: Vec::new(),
            gpu: true,
        };
        let s = &r.steps;
        rows.vector("surface point", g.point, s.point);
        rows.gpu = self.shading != Shading::Gouraud;
        {
            rows.vector("normal as it arrived", g.normal_in, s.normal_in);
            rows.scalar("  its length", g.normal_length, s.normal_in.length());
            rows.vector("N (renormalized)", g.normal, s.normal);
            rows.vector("V", g.v, s.v);
            rows.colour("tint", g.tint, s.tint);
            rows.colour("ambient I_a·k_a", g.ambient, s.ambient);
            for (j, (gl, sl)) in g.lights.iter().zip(&s.lights).enumerate() {
                rows.push(&self.lights[j], String::new(), String::new(), String::new());
                rows.vector("  L", gl.l, sl.l);
                rows.vector(
                    &format!("  {}", &self.cosine[..1]),
                    gl.lobe_vector,
                    sl.lobe_vector,
                );
                rows.clamped(
                    "  N·L -> clamped",
                    gl.n_dot_l,
                    [sl.n_dot_l, sl.n_dot_l.max(0.0)],
                );
                let c = [sl.cosine, sl.cosine.clamp(0.0, 1.0)];
                rows.clamped(&format!("  {} -> clamped", self.cosine), gl.cosine, c);
                rows.scalar("  cosine^n", gl.power, sl.power);
                rows.colour("  I_p (attenuated)", gl.radiance, sl.radiance);
                rows.colour("  diffuse", gl.diffuse, sl.diffuse);
                rows.colour("  specular", gl.specular, sl.specular);
            }
        }
        rows.gpu = true;
        rows.colour("sum", g.sum, DVec3::from_array(r.sum));
        rows.colour("clamped", g.display, DVec3::from_array(r.display));
        let lv = |l: [u8; 3]| format!("({}, {}, {})", l[0], l[1], l[2]);
        rows.push(
            "8-bit value written",
            lv(g.levels),
            lv(r.levels),
            format!("{} levels", self.level_diff()),
        );
        rows.rows
    }

    /// The largest difference of the 8-bit values, GPU against f64 (0 where either is missing).
    pub fn level_diff(&self) -> i32 {
        match (&self.gpu, &self.reference) {
            (Some(g), Some(r)) => (0..3)
                .map(|k| (g.levels[k] as i32 - r.levels[k] as i32).abs())
                .max()
                .unwrap_or(0),
            _ => 0,
        }
    }

    /// The first line: the pixel, the scheme and the lobe.
    pub fn heading(&self) -> String {
        format!(
            "pixel {},{} of {}x{}: {} scheme, {} lobe ({}); GPU (f32) beside the f64 model, world space",
            self.pixel[0],
            self.pixel[1],
            self.size[0],
            self.size[1],
            self.shading.name(),
            self.lobe,
            self.cosine
        )
    }

    /// Why there are no rows, where there are none.
    pub fn missing(&self) -> Option<&'static str> {
        match (&self.gpu, &self.reference) {
            (Some(_), Some(_)) => None,
            (None, None) => Some("no surface at this pixel"),
            (Some(_), None) => {
                Some("the GPU drew a surface here, the ray-cast found none (a silhouette pixel)")
            }
            (None, Some(_)) => {
                Some("the ray-cast found a surface here, the GPU drew none (a silhouette pixel)")
            }
        }
    }

    /// The lines after the table: Gouraud's vertices, Flat's face normal.
    pub fn notes(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(vs) = &self.vertices {
            out.push("Gouraud: the model ran at the triangle's vertices (f64), and the pixel interpolates them:".into());
            for (k, v) in vs.iter().enumerate() {
                out.push(format!(
                    "  vertex {}: at {}, normal {}, colour {}, weight {:.6}",
                    k + 1,
                    v3(v.position),
                    v3(v.normal),
                    v3(v.color),
                    v.weight
                ));
            }
        }
        if let Some(n) = self.face_normal {
            out.push(format!("Flat: the face normal is {}", v3(n)));
        }
        out
    }

    /// The table `phong-lab probe` prints: [`Probe::rows`] between the heading and the notes.
    pub fn text(&self) -> String {
        let mut out = self.heading() + "\n";
        if let Some(why) = self.missing() {
            return out + why + "\n";
        }
        let line = |n: &str, g: &str, r: &str, d: &str| {
            format!("{n:<24} {g:<44} {r:<44} {d}")
                .trim_end()
                .to_string()
                + "\n"
        };
        out.push_str(&line("", "GPU", "f64", "largest difference"));
        for r in self.rows() {
            out.push_str(&line(&r.name, &r.gpu, &r.reference, &r.diff));
        }
        for n in self.notes() {
            out.push_str(&n);
            out.push('\n');
        }
        out
    }
}
