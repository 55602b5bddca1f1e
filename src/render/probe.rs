//! The pixel probe on the GPU: one pixel's intermediates as the shader
//! computes them, from the probe variant (feature PROBE,
//! `shaders/probe.wgsl`).
//!
//! The probe draws the scene once per slot, each pass scissored to the
//! probed pixel of a full-size `Rgba32Float` target, so the pixel is
//! rasterized exactly as in the frame, and copies that pixel out. A storage
//! buffer would need one pass, but WebGL2 has none in the fragment stage;
//! this way is the same on every backend. The passes cost up to one frame
//! each, and are counted so.

use super::RenderError;
use super::cost::FrameCost;
use super::readback::{AsyncRead, read_blocking};
use super::renderer::{RenderTarget, UNIFORM_SLOTS, Variant};
use super::shader::{MAX_LIGHTS, PROBE_SLOTS, Program};
use super::target::OffscreenTarget;
use super::{Renderer, pass};
use crate::scene::Scene;

/// The target format the probe writes.
pub const PROBE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// Bytes between slots in the readback buffer (a copy's offset alignment).
const SLOT_STRIDE: u64 = 256;

/// The slots of `shaders/probe.wgsl`'s record that are not per light.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// The surface point (view space), w = 1 where the pixel was covered.
    Point = 0,
    /// The normal as it arrived, w = its length.
    NormalIn = 1,
    /// The normal the model used.
    Normal = 2,
    /// V.
    View = 3,
    /// The ambient term.
    Ambient = 4,
    /// The sum, unclamped.
    Sum = 5,
    /// The sum clamped to [0, 1].
    Display = 6,
    /// The tint.
    Tint = 7,
}

/// A light's slots, after [`Slot`]'s: `8 + 6·i + offset`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightSlot {
    /// L, w = 1.
    L = 0,
    /// R or H, w = the cosine before clamping.
    LobeVector = 1,
    /// (N·L, max(N·L, 0), the cosine clamped, the cosine^n).
    Dots = 2,
    /// The diffuse term.
    Diffuse = 3,
    /// The specular term.
    Specular = 4,
    /// I_p after attenuation.
    Radiance = 5,
}

/// What the GPU recorded at one pixel: every slot's vec4.
#[derive(Clone, Debug, PartialEq)]
pub struct GpuProbe {
    /// One vec4 per slot, [`PROBE_SLOTS`] of them.
    pub slots: Vec<[f32; 4]>,
}

impl GpuProbe {
    /// A slot's value.
    pub fn get(&self, s: Slot) -> [f32; 4] {
        self.slots[s as usize]
    }

    /// Light `i`'s (in the shader's order: point lights, then directional) slot.
    pub fn light(&self, i: usize, s: LightSlot) -> [f32; 4] {
        self.slots[8 + 6 * i.min(MAX_LIGHTS - 1) + s as usize]
    }

    /// Whether the pixel was covered.
    pub fn covered(&self) -> bool {
        self.get(Slot::Point)[3] == 1.0
    }
}

/// A probe on its way back ([`Renderer::start_probe`]).
pub struct PendingProbe {
    read: AsyncRead,
}

impl PendingProbe {
    /// The record, once it has arrived; `None` until then. Never blocks.
    pub fn collect(&self, device: &wgpu::Device) -> Option<Result<GpuProbe, RenderError>> {
        self.read.collect(device).map(|r| r.map(|b| record(&b)))
    }
}

fn record(bytes: &[u8]) -> GpuProbe {
    let slots = (0..PROBE_SLOTS as usize)
        .map(|k| {
            let at = k * SLOT_STRIDE as usize;
            bytes
                .get(at..at + 16)
                .map_or([f32::NAN; 4], bytemuck::pod_read_unaligned)
        })
        .collect();
    GpuProbe { slots }
}

/// The slots a probe of `scene` draws: the point's and its lights'.
fn slots_of(scene: &Scene) -> u32 {
    8 + 6 * scene.lights.len().min(MAX_LIGHTS) as u32
}

impl Renderer {
    /// Probes pixel (`x`, `y`) of `scene` drawn at `width`×`height`, and
    /// waits for the record.
    pub fn probe(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        (width, height): (u32, u32),
        (x, y): (u32, u32),
    ) -> Result<GpuProbe, RenderError> {
        let (buffer, index) = self.encode_probe(device, queue, scene, (width, height), (x, y))?;
        Ok(record(&read_blocking(device, &buffer, Some(index))?))
    }

    /// [`Renderer::probe`] without waiting: the viewer collects it on a later frame.
    pub fn start_probe(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        size: (u32, u32),
        pixel: (u32, u32),
    ) -> Result<PendingProbe, RenderError> {
        let (buffer, _) = self.encode_probe(device, queue, scene, size, pixel)?;
        let read = AsyncRead::new(buffer);
        read.start();
        Ok(PendingProbe { read })
    }

    /// Draws and copies out every slot; returns the buffer and the last submission.
    fn encode_probe(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        (width, height): (u32, u32),
        (x, y): (u32, u32),
    ) -> Result<(wgpu::Buffer, wgpu::SubmissionIndex), RenderError> {
        super::target::check_size(device, width, height)?;
        if x >= width || y >= height {
            return Err(RenderError::ProbeOutside {
                x,
                y,
                width,
                height,
            });
        }
        let slots = slots_of(scene);
        self.check_probe_work(scene, width, height, slots)?;
        let target = OffscreenTarget::new(device, width, height, PROBE_FORMAT)?;
        let view = RenderTarget::from(&target);
        let mut scene = scene.clone();
        // The probe shows the model's steps: in a term view (the term
        // switches) those of the term shown, in a quantity view all of them.
        if scene.view.quantity() {
            scene.view = crate::model::views::TermView::Model;
        }
        let scene = &scene;
        let variant = Variant {
            program: Program::Shaded(scene.shading),
            format: PROBE_FORMAT,
            raw: true,
            probe: true,
        };
        let prepared = self.prepare(device, queue, scene, variant)?;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("probe readback"),
            size: SLOT_STRIDE * PROBE_SLOTS as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut last = None;
        let all: Vec<u32> = (0..slots).collect();
        // A uniform slot per pass, and no more passes to a submission than slots.
        for chunk in all.chunks(UNIFORM_SLOTS as usize) {
            let mut encoder = device.create_command_encoder(&Default::default());
            for (j, &k) in chunk.iter().enumerate() {
                let offset = self.write_uniforms(
                    queue,
                    scene,
                    (view.width, view.height),
                    j as u32,
                    Some(k),
                )?;
                {
                    let mut p = pass::begin(&mut encoder, view.color, view.depth, None);
                    p.set_scissor_rect(x, y, 1, 1);
                    self.draw(&mut p, &prepared, offset)?;
                }
                encoder.copy_texture_to_buffer(
                    wgpu::TexelCopyTextureInfo {
                        texture: &target.color,
                        mip_level: 0,
                        origin: wgpu::Origin3d { x, y, z: 0 },
                        aspect: wgpu::TextureAspect::All,
                    },
                    wgpu::TexelCopyBufferInfo {
                        buffer: &buffer,
                        layout: wgpu::TexelCopyBufferLayout {
                            offset: SLOT_STRIDE * k as u64,
                            bytes_per_row: None,
                            rows_per_image: None,
                        },
                    },
                    wgpu::Extent3d {
                        width: 1,
                        height: 1,
                        depth_or_array_layers: 1,
                    },
                );
            }
            last = Some(queue.submit([encoder.finish()]));
        }
        let last = last.ok_or_else(|| RenderError::Readback("a probe of no slots".into()))?;
        Ok((buffer, last))
    }

    /// The probe's passes each cost at most a frame: refused past the limit as a frame is.
    fn check_probe_work(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        slots: u32,
    ) -> Result<(), RenderError> {
        let frame = self.check_work(scene, width, height)?;
        let cost = FrameCost {
            triangles: frame.triangles * slots as u64,
            pixels: frame.pixels * slots as f64,
        };
        if cost.total() > self.frame_limit() {
            return Err(RenderError::TooMuchWork {
                cost,
                limit: self.frame_limit(),
            });
        }
        Ok(())
    }
}
