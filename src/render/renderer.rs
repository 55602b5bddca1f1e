//! The pass: the one renderer behind the viewer, the command line, the tests
//! and the benchmark. Scene → feature key ([`super::key`]) → pipeline
//! ([`super::cache`]) → this pass → the caller's texture.
//!
//! Long-lived state (pipelines, mesh buffers) lives here; per-frame state is
//! the `Scene` handed to `render`.

use std::sync::Arc;

use wgpu::util::DeviceExt;

use super::RenderError;
use super::cache::{Layouts, PipelineCache, VariantInfo, Wake};
use super::cost::{self, FrameCost};
use super::key::PipelineKey;
use super::pass;
use super::shader::{FeatureKey, Program, Specialization};
use super::uniforms::{FrameUniforms, Vertex};
use crate::scene::{Mesh, Scene};

/// Where one frame draws.
pub struct RenderTarget<'a> {
    /// Colour attachment.
    pub color: &'a wgpu::TextureView,
    /// Its format.
    pub format: wgpu::TextureFormat,
    /// Depth attachment (`DEPTH_FORMAT`, same size).
    pub depth: &'a wgpu::TextureView,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl<'a> From<&'a super::OffscreenTarget> for RenderTarget<'a> {
    fn from(t: &'a super::OffscreenTarget) -> Self {
        RenderTarget {
            color: &t.color_view,
            format: t.format,
            depth: &t.depth_view,
            width: t.width,
            height: t.height,
        }
    }
}

/// Options for one pass, used by the benchmark.
#[derive(Default)]
pub struct PassOptions<'a> {
    /// Draw the scheme's floor ([`Program::Floor`]) instead of the model.
    pub floor: bool,
    /// Which uniform slot the pass reads, below [`UNIFORM_SLOTS`]. Passes
    /// recorded into one submission need a slot each: a queue write is
    /// applied before the submission runs, so two passes sharing a slot
    /// would both see the later write.
    pub slot: u32,
    /// Write the model's raw intensities, unclamped (use a float target).
    pub raw_intensities: bool,
    /// Timestamp writes at the start and end of the pass.
    pub timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'a>>,
    /// A pipeline-statistics query to wrap the draw in: (set, index).
    pub statistics: Option<(&'a wgpu::QuerySet, u32)>,
}

struct GpuMesh {
    /// The CPU mesh this was uploaded from, for identity.
    source: Arc<Mesh>,
    vertices: wgpu::Buffer,
    colors: Option<wgpu::Buffer>,
    /// Texture coordinates and the texture's bind group, for a textured mesh.
    textured: Option<(wgpu::Buffer, wgpu::BindGroup)>,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// Which variant of a scene's pipeline a pass draws with.
#[derive(Clone, Copy)]
pub(super) struct Variant {
    /// The entry points.
    pub program: Program,
    /// The colour target's format.
    pub format: wgpu::TextureFormat,
    /// Raw intensities, unclamped.
    pub raw: bool,
    /// The probe variant.
    pub probe: bool,
}

/// A pass's pipelines and mesh, built ([`Renderer::prepare`]).
pub(super) struct Prepared {
    key: PipelineKey,
    /// The double-sided pipeline and the index its triangles start at.
    both: Option<(PipelineKey, u32)>,
    mesh: usize,
}

/// Uniform slots in the renderer's one uniform buffer, each bound through a
/// dynamic offset: how many differently configured passes one submission
/// can hold.
pub const UNIFORM_SLOTS: u32 = 64;

/// The byte offset of uniform slot `slot` for slots of `size` bytes aligned
/// to `alignment` (the device's `min_uniform_buffer_offset_alignment`).
pub fn slot_offset(slot: u32, size: u64, alignment: u32) -> u64 {
    u64::from(slot) * slot_stride(size, alignment)
}

fn slot_stride(size: u64, alignment: u32) -> u64 {
    size.div_ceil(u64::from(alignment)) * u64::from(alignment)
}

/// What a raster-cost estimate was made for: the mesh, the clip transform
/// and the target size. The estimate is kept while these stay the same, so
/// an unchanged view (a split view's second half, the bench's repeated
/// frames) isn't estimated again.
struct CostKey {
    mesh: Arc<Mesh>,
    clip_from_local: [f32; 16],
    size: (u32, u32),
}

impl CostKey {
    fn of(scene: &Scene, width: u32, height: u32) -> Self {
        let t = scene.transforms(width as f32 / height as f32);
        CostKey {
            mesh: scene.mesh().clone(),
            clip_from_local: t.clip_from_local.to_cols_array(),
            size: (width, height),
        }
    }

    fn same(&self, other: &CostKey) -> bool {
        Arc::ptr_eq(&self.mesh, &other.mesh)
            && self.clip_from_local == other.clip_from_local
            && self.size == other.size
    }
}

/// The pipeline cache, the uniforms and the mesh buffers: what a frame needs
/// on the GPU.
pub struct Renderer {
    cache: PipelineCache,
    uniforms: wgpu::Buffer,
    /// The device's uniform offset alignment.
    alignment: u32,
    bind_group: wgpu::BindGroup,
    /// Group 1's layout, for textured meshes.
    texture_layout: wgpu::BindGroupLayout,
    meshes: Vec<GpuMesh>,
    /// The last raster cost and what it was measured for.
    cost: Option<(CostKey, FrameCost)>,
    /// The most raster cost a frame may have on this device's adapter.
    frame_limit: f64,
}

impl Renderer {
    /// Creates the uniform buffer. Pipelines, one per scene feature key,
    /// are specialized and created on first need, never up front.
    pub fn new(device: &wgpu::Device) -> Self {
        Self::with_specialization(device, Specialization::Specialized)
    }

    /// A renderer whose pipelines use `mode` (the benchmark's uber baseline).
    pub fn with_specialization(device: &wgpu::Device, mode: Specialization) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("Renderer::bind_group_layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(
                        std::mem::size_of::<FrameUniforms>() as u64
                    ),
                },
                count: None,
            }],
        });
        let texture_layout = super::texture::bind_group_layout(device);
        let layouts = Layouts {
            plain: device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("Renderer::pipeline_layout"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            }),
            textured: device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("Renderer::textured_pipeline_layout"),
                bind_group_layouts: &[Some(&layout), Some(&texture_layout)],
                immediate_size: 0,
            }),
        };
        let alignment = device.limits().min_uniform_buffer_offset_alignment;
        let size = std::mem::size_of::<FrameUniforms>() as u64;
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("Renderer::uniforms"),
            size: slot_offset(UNIFORM_SLOTS, size, alignment),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("Renderer::bind_group"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &uniforms,
                    offset: 0,
                    size: wgpu::BufferSize::new(size),
                }),
            }],
        });
        Renderer {
            cache: PipelineCache::new(mode, layouts, bind_group.clone()),
            uniforms,
            alignment,
            bind_group,
            texture_layout,
            meshes: Vec::new(),
            cost: None,
            frame_limit: cost::frame_limit(device.adapter_info().device_type),
        }
    }

    /// Starts building `keys` ahead on worker threads (see [`PipelineCache::prebuild`]).
    pub fn prebuild(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, keys: &[PipelineKey]) {
        self.cache.prebuild(device, queue, keys);
    }

    /// Calls `wake` once whenever a background pipeline build finishes.
    pub fn set_wake(&mut self, wake: Wake) {
        self.cache.set_wake(wake);
    }

    /// Number of pipelines created so far.
    pub fn pipeline_count(&self) -> usize {
        self.cache.len()
    }

    /// The pipelines created so far, in creation order, with their cold creation times.
    pub fn variants(&self) -> &[VariantInfo] {
        self.cache.variants()
    }

    /// The specialization mode.
    pub fn specialization(&self) -> Specialization {
        self.cache.mode()
    }

    /// The cache key `scene` needs under `program` for a target of `format`.
    pub fn pipeline_key(
        &self,
        scene: &Scene,
        program: Program,
        format: wgpu::TextureFormat,
    ) -> PipelineKey {
        PipelineKey::of_scene(scene, program, self.cache.mode(), format)
    }

    /// Refuses a frame whose raster cost ([`crate::render::cost`]) is past
    /// this adapter's limit, before anything is submitted.
    pub(super) fn check_work(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<FrameCost, RenderError> {
        let key = CostKey::of(scene, width, height);
        let cost = match &self.cost {
            Some((k, cost)) if k.same(&key) => *cost,
            _ => {
                let cost = cost::frame_cost(scene, width, height);
                self.cost = Some((key, cost));
                cost
            }
        };
        if cost.total() > self.frame_limit {
            return Err(RenderError::TooMuchWork {
                cost,
                limit: self.frame_limit,
            });
        }
        Ok(cost)
    }

    /// The most raster cost one frame may have here ([`cost::frame_limit`]).
    pub fn frame_limit(&self) -> f64 {
        self.frame_limit
    }

    /// Creates the pipeline for `key` unless it exists; returns whether it was created.
    pub fn ensure_pipeline(
        &mut self,
        device: &wgpu::Device,
        key: PipelineKey,
    ) -> Result<bool, RenderError> {
        Ok(self.cache.ensure(device, key)?.1)
    }

    /// Uploads `mesh` unless it is already on the GPU: one copy for every
    /// scheme (Flat takes its face normals from the position's derivatives).
    fn mesh_index(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mesh: &Arc<Mesh>,
    ) -> Result<usize, RenderError> {
        if let Some(i) = self
            .meshes
            .iter()
            .position(|m| Arc::ptr_eq(&m.source, mesh))
        {
            return Ok(i);
        }
        let m: &Mesh = mesh;
        let vertices: Vec<Vertex> = m
            .positions
            .iter()
            .zip(&m.normals)
            .map(|(p, n)| Vertex {
                position: p.to_array(),
                normal: n.to_array(),
            })
            .collect();
        let max = device.limits().max_buffer_size;
        for needed in [
            std::mem::size_of_val(vertices.as_slice()) as u64,
            std::mem::size_of_val(m.indices.as_slice()) as u64,
        ] {
            if needed > max {
                return Err(RenderError::MeshTooLarge { needed, max });
            }
        }
        let gpu = GpuMesh {
            source: mesh.clone(),
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("GpuMesh::vertices"),
                contents: bytemuck::cast_slice(&vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            colors: m.colors.as_ref().map(|c| {
                let c: Vec<[f32; 3]> = c.iter().map(|c| c.to_array()).collect();
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("GpuMesh::colors"),
                    contents: bytemuck::cast_slice(&c),
                    usage: wgpu::BufferUsages::VERTEX,
                })
            }),
            textured: self.upload_texture(device, queue, m),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("GpuMesh::indices"),
                contents: bytemuck::cast_slice(&m.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: m.indices.len() as u32,
        };
        // Keep the current model alone; drop older ones.
        self.meshes.retain(|g| Arc::ptr_eq(&g.source, mesh));
        self.meshes.push(gpu);
        Ok(self.meshes.len() - 1)
    }

    /// A textured mesh's coordinates and texture on the GPU (none for others).
    fn upload_texture(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        m: &Mesh,
    ) -> Option<(wgpu::Buffer, wgpu::BindGroup)> {
        let (uvs, texture) = (m.uvs.as_ref()?, m.texture.as_ref()?);
        if !m.is_textured() {
            return None;
        }
        let uvs: Vec<[f32; 3]> = uvs.iter().map(|c| c.to_array()).collect();
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuMesh::uvs"),
            contents: bytemuck::cast_slice(&uvs),
            usage: wgpu::BufferUsages::VERTEX,
        });
        // Another version of the model (its smooth normals) shares the texture: upload it once.
        let shared = self.meshes.iter().find_map(|g| {
            let same = g
                .source
                .texture
                .as_ref()
                .is_some_and(|t| Arc::ptr_eq(t, texture));
            g.textured
                .as_ref()
                .filter(|_| same)
                .map(|(_, group)| group.clone())
        });
        let group = shared.unwrap_or_else(|| {
            super::texture::bind_group(device, queue, &self.texture_layout, texture)
        });
        Some((buffer, group))
    }

    /// Records one frame of `scene` into `encoder`, clearing the target to transparent black.
    pub fn encode(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        scene: &Scene,
        target: &RenderTarget,
        options: PassOptions,
    ) -> Result<(), RenderError> {
        super::target::check_size(device, target.width, target.height)?;
        self.check_work(scene, target.width, target.height)?;
        let size = (target.width, target.height);
        let offset = self.write_uniforms(queue, scene, size, options.slot, None)?;
        let program = if options.floor {
            Program::Floor
        } else {
            Program::Shaded(scene.shading)
        };
        let variant = Variant {
            program,
            format: target.format,
            raw: options.raw_intensities,
            probe: false,
        };
        let prepared = self.prepare(device, queue, scene, variant)?;
        let mut pass = pass::begin(
            encoder,
            target.color,
            target.depth,
            options.timestamp_writes,
        );
        if let Some((set, index)) = options.statistics {
            pass.begin_pipeline_statistics_query(set, index);
        }
        self.draw(&mut pass, &prepared, offset)?;
        if options.statistics.is_some() {
            pass.end_pipeline_statistics_query();
        }
        Ok(())
    }

    /// Writes `scene`'s uniforms into slot `slot` (below [`UNIFORM_SLOTS`]),
    /// with `probe` the probe pass's record slot, read raw (else the
    /// scene's view's output); returns the slot's dynamic offset.
    pub(super) fn write_uniforms(
        &self,
        queue: &wgpu::Queue,
        scene: &Scene,
        (width, height): (u32, u32),
        slot: u32,
        probe: Option<u32>,
    ) -> Result<u32, RenderError> {
        if slot >= UNIFORM_SLOTS {
            return Err(RenderError::NoSuchSlot {
                slot,
                slots: UNIFORM_SLOTS,
            });
        }
        let mut uniforms = FrameUniforms::new(scene, width, height);
        if let Some(k) = probe {
            uniforms.probe = [k, 0, 0, 0];
        }
        let size = std::mem::size_of::<FrameUniforms>() as u64;
        let offset = slot_offset(slot, size, self.alignment);
        queue.write_buffer(&self.uniforms, offset, bytemuck::bytes_of(&uniforms));
        // Below UNIFORM_SLOTS (checked above), so the offset fits in u32.
        Ok(offset as u32)
    }

    /// The mesh on the GPU and the pipelines `scene` needs for `variant`, built.
    pub(super) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        variant: Variant,
    ) -> Result<Prepared, RenderError> {
        let mesh = self.mesh_index(device, queue, scene.mesh())?;
        let mut key = self.pipeline_key(scene, variant.program, variant.format);
        key.features.unclamped = variant.raw;
        if variant.probe {
            // The probe records the scene's lobe's cosine, specular term or not.
            key.features.probe = true;
            key.features.lobe = scene.material.specular;
        }
        // The file's double-sided materials are the mesh's last triangles,
        // drawn with culling off, unless the scene makes every face double-sided.
        let split = (!scene.double_sided)
            .then(|| scene.mesh().double_sided_start())
            .filter(|&s| s < scene.mesh().triangle_count());
        let both = split.map(|t| {
            let both = PipelineKey {
                features: FeatureKey {
                    double_sided: true,
                    ..key.features
                },
                ..key
            };
            // Below the triangle count, so 3·t fits in the u32 index count.
            (both, 3 * t as u32)
        });
        if let Some((both, _)) = both {
            self.cache.ensure(device, both)?;
        }
        self.cache.ensure(device, key)?;
        Ok(Prepared { key, both, mesh })
    }

    /// Whether `p`'s mesh is still `mesh` (the renderer keeps one at a time).
    pub(super) fn holds(&self, p: &Prepared, mesh: &Arc<Mesh>) -> bool {
        self.meshes
            .get(p.mesh)
            .is_some_and(|g| Arc::ptr_eq(&g.source, mesh))
    }

    /// Draws what [`Renderer::prepare`] made ready into `pass`, with the
    /// uniforms at `offset`.
    pub(super) fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        p: &Prepared,
        offset: u32,
    ) -> Result<(), RenderError> {
        let mesh = &self.meshes[p.mesh];
        pass.set_pipeline(self.cache.get(p.key)?);
        pass.set_bind_group(0, &self.bind_group, &[offset]);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        if p.key.features.vertex_colors
            && let Some(colors) = &mesh.colors
        {
            pass.set_vertex_buffer(1, colors.slice(..));
        }
        if p.key.features.textured
            && let Some((uvs, group)) = &mesh.textured
        {
            pass.set_vertex_buffer(2, uvs.slice(..));
            pass.set_bind_group(1, group, &[]);
        }
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        match p.both {
            None => pass.draw_indexed(0..mesh.index_count, 0, 0..1),
            Some((both, at)) => {
                pass.draw_indexed(0..at, 0, 0..1);
                pass.set_pipeline(self.cache.get(both)?);
                pass.draw_indexed(at..mesh.index_count, 0, 0..1);
            }
        }
        Ok(())
    }

    /// Renders one frame of `scene` and submits it, reporting any GPU
    /// validation or out-of-memory error instead of panicking.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        target: &RenderTarget,
    ) -> Result<(), RenderError> {
        self.render_with(device, queue, scene, target, PassOptions::default())
    }

    /// `render` with pass options (raw intensities, the floor).
    pub fn render_with(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        target: &RenderTarget,
        options: PassOptions,
    ) -> Result<(), RenderError> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("Renderer::render"),
        });
        let result = self.encode(device, queue, &mut encoder, scene, target, options);
        queue.submit([encoder.finish()]);
        // Natively the scopes resolve at once and the error returns here.
        #[cfg(not(target_arch = "wasm32"))]
        {
            let oom = pollster::block_on(oom.pop());
            let validation = pollster::block_on(scope.pop());
            result?;
            if let Some(e) = validation.or(oom) {
                return Err(RenderError::Gpu(e.to_string()));
            }
        }
        // In the browser they resolve after the frame returns to the event
        // loop: they are logged (the console shows them) instead.
        #[cfg(target_arch = "wasm32")]
        {
            let (oom, validation) = (oom.pop(), scope.pop());
            wasm_bindgen_futures::spawn_local(async move {
                if let Some(e) = validation.await.or(oom.await) {
                    log::error!("GPU error while rendering: {e}");
                }
            });
            result?;
        }
        Ok(())
    }
}
