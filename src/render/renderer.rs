//! The one renderer behind the viewer, the command line, the tests and the benchmark.
//!
//! Long-lived state (pipelines, mesh buffers) lives here; per-frame state is
//! the `Scene` handed to `render`.

use std::collections::HashMap;
use std::sync::Arc;

use wgpu::util::DeviceExt;

use super::RenderError;
use super::shader::{self, FeatureKey, MAX_LIGHTS, Program, Specialization};
use super::target::DEPTH_FORMAT;
use super::uniforms::{COLOR_LAYOUT, FrameUniforms, Vertex};
use crate::scene::{LightKind, Mesh, Scene, Shading};

/// What a pipeline is built for: the scene's features and the target format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// What the shader computes.
    pub features: FeatureKey,
    /// The colour target's format.
    pub format: wgpu::TextureFormat,
}

/// A pipeline built so far, for the variant inspector and the benchmark.
#[derive(Clone, Debug)]
pub struct VariantInfo {
    /// Its key.
    pub key: PipelineKey,
    /// Wall time to specialize, compile and create it (cold).
    pub created_in: web_time::Duration,
}

/// The feature key a scene needs under `program`.
pub fn feature_key(scene: &Scene, program: Program) -> FeatureKey {
    let terms = scene.active_terms();
    let count = |kind| {
        scene
            .lights
            .iter()
            .filter(|l| l.kind == kind)
            .count()
            .min(MAX_LIGHTS) as u8
    };
    let point_lights = count(LightKind::Point);
    let directional_lights = count(LightKind::Directional).min(MAX_LIGHTS as u8 - point_lights);
    FeatureKey {
        program,
        point_lights,
        directional_lights,
        ambient: terms.ambient,
        diffuse: terms.diffuse,
        specular: terms.specular,
        attenuation: scene.attenuation != [0.0, 0.0] && point_lights > 0,
        vertex_colors: scene.uses_vertex_colors(),
        double_sided: scene.double_sided,
        mirrored: scene.mirrored(),
        unclamped: false,
    }
}

/// The key under which a pipeline is cached: features a variant ignores
/// are normalized away, so that, e.g., every lighting setup shares the one uber pipeline.
fn cache_key(mut k: FeatureKey, mode: Specialization) -> FeatureKey {
    if k.program == Program::Null || mode == Specialization::Uber {
        k.point_lights = 0;
        k.directional_lights = 0;
        k.ambient = false;
        k.diffuse = false;
        k.specular = false;
        k.attenuation = false;
    }
    k
}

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
    /// Draw with the constant-colour fragment shader instead of the model.
    pub null_fragment: bool,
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
    flat: bool,
    vertices: wgpu::Buffer,
    colors: Option<wgpu::Buffer>,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// Pipelines, uniforms and mesh buffers.
pub struct Renderer {
    mode: Specialization,
    pipeline_layout: wgpu::PipelineLayout,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    variants: Vec<VariantInfo>,
    meshes: Vec<GpuMesh>,
    /// Pipelines being built ahead on worker threads (`prebuild`).
    #[cfg(not(target_arch = "wasm32"))]
    pending: HashMap<PipelineKey, std::sync::mpsc::Receiver<Built>>,
}

/// A pipeline built on a worker thread, with its build time.
#[cfg(not(target_arch = "wasm32"))]
type Built = Result<(wgpu::RenderPipeline, web_time::Duration), RenderError>;

/// The keys one panel edit away from `key`: k_s switched on or off, the two
/// other schemes, one point light more, attenuation switched. The viewer
/// builds these ahead so that such an edit finds its pipeline ready.
pub fn neighbours(key: PipelineKey, mode: Specialization) -> Vec<PipelineKey> {
    let f = key.features;
    let Program::Shaded(shading) = f.program else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut push = |g: FeatureKey| {
        let k = PipelineKey {
            features: cache_key(g, mode),
            format: key.format,
        };
        if k != key && !out.contains(&k) {
            out.push(k);
        }
    };
    push(FeatureKey {
        specular: !f.specular,
        ..f
    });
    for s in Shading::ALL {
        if s != shading {
            push(FeatureKey {
                program: Program::Shaded(s),
                ..f
            });
        }
    }
    if usize::from(f.point_lights) + usize::from(f.directional_lights) < MAX_LIGHTS {
        push(FeatureKey {
            point_lights: f.point_lights + 1,
            ..f
        });
    }
    if f.point_lights > 0 {
        push(FeatureKey {
            attenuation: !f.attenuation,
            ..f
        });
    }
    out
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
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(
                        std::mem::size_of::<FrameUniforms>() as u64
                    ),
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("Renderer::pipeline_layout"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("Renderer::uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("Renderer::bind_group"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        Renderer {
            mode,
            pipeline_layout,
            uniforms,
            bind_group,
            pipelines: HashMap::new(),
            variants: Vec::new(),
            meshes: Vec::new(),
            #[cfg(not(target_arch = "wasm32"))]
            pending: HashMap::new(),
        }
    }

    /// Starts building `keys` on worker threads, each unless it exists or is
    /// under way; `ensure_pipeline` takes them when they are needed. In the
    /// browser (no threads) this does nothing.
    ///
    /// Each worker also draws one triangle with its pipeline into a 1×1
    /// target: drivers that compile at first draw (lavapipe does) pay that
    /// there too, not on the frame that needs the variant.
    pub fn prebuild(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, keys: &[PipelineKey]) {
        #[cfg(not(target_arch = "wasm32"))]
        for &key in keys {
            if self.pipelines.contains_key(&key) || self.pending.contains_key(&key) {
                continue;
            }
            let (tx, rx) = std::sync::mpsc::channel();
            let (device, queue) = (device.clone(), queue.clone());
            let (layout, bind_group, mode) = (
                self.pipeline_layout.clone(),
                self.bind_group.clone(),
                self.mode,
            );
            let spawned = std::thread::Builder::new()
                .name("phong-lab pipeline".into())
                .spawn(move || {
                    let built = build_pipeline(&device, &layout, mode, key);
                    if let Ok((pipeline, _)) = &built {
                        warm_up(&device, &queue, pipeline, &bind_group, key);
                    }
                    let _ = tx.send(built);
                });
            if spawned.is_ok() {
                self.pending.insert(key, rx);
            }
        }
        #[cfg(target_arch = "wasm32")]
        let _ = (device, queue, keys);
    }

    /// Moves finished background builds into the cache.
    #[cfg(not(target_arch = "wasm32"))]
    fn collect_built(&mut self) {
        let mut done = Vec::new();
        for (k, rx) in &self.pending {
            match rx.try_recv() {
                Ok(built) => done.push((*k, built.ok())),
                Err(std::sync::mpsc::TryRecvError::Empty) => {}
                Err(std::sync::mpsc::TryRecvError::Disconnected) => done.push((*k, None)),
            }
        }
        for (k, built) in done {
            self.pending.remove(&k);
            if let Some((pipeline, took)) = built {
                self.adopt(k, pipeline, took);
            }
        }
    }

    /// Caches a created pipeline and records it for the variant inspector.
    fn adopt(
        &mut self,
        key: PipelineKey,
        pipeline: wgpu::RenderPipeline,
        took: web_time::Duration,
    ) {
        self.pipelines.insert(key, pipeline);
        self.variants.push(VariantInfo {
            key,
            created_in: took,
        });
    }

    /// Number of pipelines created so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    /// The pipelines created so far, in creation order, with their cold creation times.
    pub fn variants(&self) -> &[VariantInfo] {
        &self.variants
    }

    /// The specialization mode.
    pub fn specialization(&self) -> Specialization {
        self.mode
    }

    /// The cache key `scene` needs under `program` for a target of `format`.
    pub fn pipeline_key(
        &self,
        scene: &Scene,
        program: Program,
        format: wgpu::TextureFormat,
    ) -> PipelineKey {
        PipelineKey {
            features: cache_key(feature_key(scene, program), self.mode),
            format,
        }
    }

    /// Creates the pipeline for `key` unless it exists; returns whether it was created.
    pub fn ensure_pipeline(
        &mut self,
        device: &wgpu::Device,
        key: PipelineKey,
    ) -> Result<bool, RenderError> {
        if self.pipelines.contains_key(&key) {
            return Ok(false);
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.collect_built();
            if self.pipelines.contains_key(&key) {
                return Ok(false);
            }
            // Under way on a worker: waiting for it is never longer than
            // building it again here.
            if let Some(rx) = self.pending.remove(&key)
                && let Ok(Ok((pipeline, took))) = rx.recv()
            {
                self.adopt(key, pipeline, took);
                return Ok(true);
            }
        }
        let (pipeline, took) = build_pipeline(device, &self.pipeline_layout, self.mode, key)?;
        self.adopt(key, pipeline, took);
        Ok(true)
    }

    /// Uploads `mesh` (flattened for flat shading) unless it is already on the GPU.
    fn mesh_index(
        &mut self,
        device: &wgpu::Device,
        mesh: &Arc<Mesh>,
        flat: bool,
    ) -> Result<usize, RenderError> {
        if let Some(i) = self
            .meshes
            .iter()
            .position(|m| m.flat == flat && Arc::ptr_eq(&m.source, mesh))
        {
            return Ok(i);
        }
        let flattened;
        let m: &Mesh = if flat {
            flattened = mesh.flattened();
            &flattened
        } else {
            mesh
        };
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
            flat,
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
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("GpuMesh::indices"),
                contents: bytemuck::cast_slice(&m.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: m.indices.len() as u32,
        };
        // Keep the smooth and flat versions of the current model; drop older ones.
        self.meshes.retain(|g| Arc::ptr_eq(&g.source, mesh));
        self.meshes.push(gpu);
        Ok(self.meshes.len() - 1)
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
        let uniforms = FrameUniforms::new(scene, target.width as f32 / target.height as f32);
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let mesh = self.mesh_index(device, &scene.mesh, scene.shading == Shading::Flat)?;
        let program = if options.null_fragment {
            Program::Null
        } else {
            Program::Shaded(scene.shading)
        };
        let mut key = self.pipeline_key(scene, program, target.format);
        key.features.unclamped = options.raw_intensities;
        self.ensure_pipeline(device, key)?;
        let pipeline = &self.pipelines[&key];
        let mesh = &self.meshes[mesh];
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("Renderer::pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target.color,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    // Alpha 0 marks uncovered pixels, so readback can tell coverage from black.
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: target.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: options.timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        if key.features.vertex_colors
            && let Some(colors) = &mesh.colors
        {
            pass.set_vertex_buffer(1, colors.slice(..));
        }
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        if let Some((set, index)) = options.statistics {
            pass.begin_pipeline_statistics_query(set, index);
        }
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
        if options.statistics.is_some() {
            pass.end_pipeline_statistics_query();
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

    /// `render` with pass options (raw intensities, the null shader).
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

/// Specializes, compiles and creates the pipeline for `key`: on the render
/// thread, or on a worker for `Renderer::prebuild`.
fn build_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    mode: Specialization,
    key: PipelineKey,
) -> Result<(wgpu::RenderPipeline, web_time::Duration), RenderError> {
    let started = web_time::Instant::now();
    let source =
        shader::compose(&key.features, mode).map_err(|e| RenderError::Gpu(e.to_string()))?;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("Renderer::module"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let (vs, fs) = key.features.program.entry_points();
    let f = &key.features;
    let buffers = [
        Some(Vertex::LAYOUT),
        f.vertex_colors.then_some(COLOR_LAYOUT),
    ];
    let buffers = if f.vertex_colors {
        &buffers[..]
    } else {
        &buffers[..1]
    };
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("Renderer::pipeline"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some(vs),
            compilation_options: Default::default(),
            buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: if f.mirrored {
                wgpu::FrontFace::Cw
            } else {
                wgpu::FrontFace::Ccw
            },
            cull_mode: if f.double_sided {
                None
            } else {
                Some(wgpu::Face::Back)
            },
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some(fs),
            compilation_options: Default::default(),
            targets: &[Some(key.format.into())],
        }),
        multiview_mask: None,
        cache: None,
    });
    Ok((pipeline, started.elapsed()))
}

/// One degenerate triangle drawn with `pipeline` into a 1×1 target of its
/// format, so a driver that compiles at first draw does so now.
#[cfg(not(target_arch = "wasm32"))]
fn warm_up(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    pipeline: &wgpu::RenderPipeline,
    bind_group: &wgpu::BindGroup,
    key: PipelineKey,
) {
    let size = wgpu::Extent3d {
        width: 1,
        height: 1,
        depth_or_array_layers: 1,
    };
    let texture = |format, label| {
        device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                view_formats: &[],
            })
            .create_view(&Default::default())
    };
    let color = texture(key.format, "warm-up colour");
    let depth = texture(DEPTH_FORMAT, "warm-up depth");
    let zeros = vec![0u8; 3 * std::mem::size_of::<Vertex>()];
    let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("warm-up vertices"),
        contents: &zeros,
        usage: wgpu::BufferUsages::VERTEX,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("warm-up"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Discard,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.set_vertex_buffer(0, vertices.slice(..));
        if key.features.vertex_colors {
            // Colours are 12 bytes a vertex: the zeros serve for both.
            pass.set_vertex_buffer(1, vertices.slice(..));
        }
        pass.draw(0..3, 0..1);
    }
    queue.submit([encoder.finish()]);
}
