//! The pipeline cache: one pipeline per key, created on first need or ahead
//! of time on worker threads (`prebuild`), each recorded with its cold
//! creation time for the variant inspector and the bench.

use std::collections::HashMap;
use std::sync::Arc;

#[cfg(not(target_arch = "wasm32"))]
use wgpu::util::DeviceExt;

use super::RenderError;
use super::key::PipelineKey;
#[cfg(not(target_arch = "wasm32"))]
use super::pass;
use super::shader::{self, Specialization};
use super::target::DEPTH_FORMAT;
use super::uniforms::{COLOR_LAYOUT, UV_LAYOUT, Vertex};

/// A pipeline built so far, for the variant inspector and the benchmark.
#[derive(Clone, Debug)]
pub struct VariantInfo {
    /// Its key.
    pub key: PipelineKey,
    /// Wall time to specialize, compile and create it (cold).
    pub created_in: web_time::Duration,
}

/// Called once each time a worker finishes a pipeline (the viewer passes
/// one that requests a repaint).
pub type Wake = Arc<dyn Fn() + Send + Sync>;

/// A pipeline built on a worker thread, with its build time.
#[cfg(not(target_arch = "wasm32"))]
type Built = Result<(wgpu::RenderPipeline, web_time::Duration), RenderError>;

/// Pipelines by key, and the builds under way.
pub struct PipelineCache {
    mode: Specialization,
    layouts: Layouts,
    /// The uniforms' bind group, for the workers' warm-up draw.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    bind_group: wgpu::BindGroup,
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    variants: Vec<VariantInfo>,
    wake: Option<Wake>,
    #[cfg(not(target_arch = "wasm32"))]
    pending: HashMap<PipelineKey, std::sync::mpsc::Receiver<Built>>,
}

/// The two pipeline layouts: the uniforms alone, and the uniforms with the
/// base-colour texture and its sampler (group 1) for textured keys.
#[derive(Clone)]
pub struct Layouts {
    /// Group 0: the frame's uniforms.
    pub plain: wgpu::PipelineLayout,
    /// Groups 0 and 1: the uniforms, then the texture and sampler.
    pub textured: wgpu::PipelineLayout,
}

impl Layouts {
    fn of(&self, key: PipelineKey) -> &wgpu::PipelineLayout {
        if key.features.textured {
            &self.textured
        } else {
            &self.plain
        }
    }
}

impl PipelineCache {
    /// An empty cache for pipelines of `layouts` under `mode`.
    pub fn new(mode: Specialization, layouts: Layouts, bind_group: wgpu::BindGroup) -> Self {
        PipelineCache {
            mode,
            layouts,
            bind_group,
            pipelines: HashMap::new(),
            variants: Vec::new(),
            wake: None,
            #[cfg(not(target_arch = "wasm32"))]
            pending: HashMap::new(),
        }
    }

    /// The specialization mode.
    pub fn mode(&self) -> Specialization {
        self.mode
    }

    /// Calls `wake` once whenever a background build finishes.
    pub fn set_wake(&mut self, wake: Wake) {
        self.wake = Some(wake);
    }

    /// Starts building `keys` on worker threads, each unless it exists or is
    /// under way; `ensure` takes them when they are needed. In the browser
    /// (no threads) this does nothing.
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
            let (layouts, bind_group, mode) =
                (self.layouts.clone(), self.bind_group.clone(), self.mode);
            let wake = self.wake.clone();
            let spawned = std::thread::Builder::new()
                .name("phong-lab pipeline".into())
                .spawn(move || {
                    let built = build_pipeline(&device, layouts.of(key), mode, key);
                    // A textured pipeline's draw needs a texture bound: it
                    // warms up at its first frame instead.
                    if let Ok((pipeline, _)) = &built
                        && !key.features.textured
                    {
                        warm_up(&device, &queue, pipeline, &bind_group, key);
                    }
                    let _ = tx.send(built);
                    if let Some(wake) = wake {
                        wake();
                    }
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
    pub fn len(&self) -> usize {
        self.pipelines.len()
    }

    /// Whether no pipeline has been created yet.
    pub fn is_empty(&self) -> bool {
        self.pipelines.is_empty()
    }

    /// The pipelines created so far, in creation order, with their cold creation times.
    pub fn variants(&self) -> &[VariantInfo] {
        &self.variants
    }

    /// The pipeline for `key`, once [`PipelineCache::ensure`] made it.
    pub fn get(&self, key: PipelineKey) -> Result<&wgpu::RenderPipeline, RenderError> {
        self.pipelines
            .get(&key)
            .ok_or_else(|| RenderError::Gpu("a pipeline vanished from the cache".into()))
    }

    /// The pipeline for `key`, created now unless it exists or a worker has it.
    pub fn ensure(
        &mut self,
        device: &wgpu::Device,
        key: PipelineKey,
    ) -> Result<(&wgpu::RenderPipeline, bool), RenderError> {
        let created = self.make(device, key)?;
        Ok((self.get(key)?, created))
    }

    fn make(&mut self, device: &wgpu::Device, key: PipelineKey) -> Result<bool, RenderError> {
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
        let (pipeline, took) = build_pipeline(device, self.layouts.of(key), self.mode, key)?;
        self.adopt(key, pipeline, took);
        Ok(true)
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
    let source = shader::compose(&key.features, mode)?;
    // naga first, so that a WGSL error is reported as a shader error with
    // naga's message, not as "the GPU reported an error".
    shader::validate(&source)?;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("Renderer::module"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let (vs, fs) = key.features.program.entry_points();
    let f = &key.features;
    // Fixed slots: 0 positions and normals, 1 colours, 2 texture
    // coordinates; trailing unused slots are left off.
    let buffers = [
        Some(Vertex::LAYOUT),
        f.vertex_colors.then_some(COLOR_LAYOUT),
        f.textured.then_some(UV_LAYOUT),
    ];
    let used = if f.textured {
        3
    } else if f.vertex_colors {
        2
    } else {
        1
    };
    let buffers = &buffers[..used];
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
/// format, so a driver that compiles at first draw does so now. It goes
/// through the same pass setup as every frame ([`pass::begin`]).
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
        let mut pass = pass::begin(&mut encoder, &color, &depth, None);
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind_group, &[0]);
        pass.set_vertex_buffer(0, vertices.slice(..));
        if key.features.vertex_colors {
            // Colours are 12 bytes a vertex: the zeros serve for both.
            pass.set_vertex_buffer(1, vertices.slice(..));
        }
        pass.draw(0..3, 0..1);
    }
    queue.submit([encoder.finish()]);
}
