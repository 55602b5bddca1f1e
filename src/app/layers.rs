//! The heat-map and the NaN overlay, read back asynchronously: a frame
//! starts the copies, a later one collects them (the browser resolves a map
//! only after the frame returns; the desktop's UI thread never waits on the
//! GPU either). A new read starts only when what the layer shows has
//! changed, so an idle viewer with a layer on stays idle.

use crate::metric::{self, CoverageImage};
use crate::reference::analytic;
use crate::render::renderer::PassOptions;
use crate::render::target::PendingRead;
use crate::render::uniforms::FrameUniforms;
use crate::render::{OffscreenTarget, RenderError};
use crate::scene::Shading;

use super::panel::HeatmapMode;
use super::{PhongApp, Viewport, Which, accuracy, set_texture, with_shading};
use eframe::egui_wgpu;

/// How soon to look again for a read under way.
const POLL: std::time::Duration = std::time::Duration::from_millis(8);

/// What a heat-map compares the main image with.
enum Against {
    /// Phong's image, on its way back.
    Image(PendingRead),
    /// The f64 reference, computed on the CPU.
    Reference(CoverageImage),
}

/// A heat-map on its way.
struct HeatRead {
    main: PendingRead,
    against: Against,
    main_image: Option<CoverageImage>,
}

/// The layers' reads under way, and the keys of what they show.
#[derive(Default)]
pub struct Layers {
    heat: Option<HeatRead>,
    heat_key: Option<Vec<u8>>,
    nan: Option<PendingRead>,
    nan_key: Option<Vec<u8>>,
}

impl Layers {
    /// Whether a heat-map and an overlay read are under way (for the browser test's hook).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    pub fn pending(&self) -> (bool, bool) {
        (self.heat.is_some(), self.nan.is_some())
    }
}

/// Everything an image of `s` depends on: the uniforms (material, lights,
/// camera, transform, terms), the mesh, your model, the scheme, switches,
/// view and conventions, the size, and which layer (or pane) it is.
pub(super) fn scene_key(s: &crate::scene::Scene, width: u32, height: u32, layer: u8) -> Vec<u8> {
    let mut key = bytemuck::bytes_of(&FrameUniforms::new(s, width, height)).to_vec();
    key.extend_from_slice(&(std::sync::Arc::as_ptr(s.mesh()) as usize).to_le_bytes());
    // Your model's identity: a reload with the same values is a new image.
    let model = s.user.as_ref().map_or(0, |u| u.model.hash);
    key.extend_from_slice(&model.to_le_bytes());
    key.extend_from_slice(&[
        s.shading as u8,
        u8::from(s.double_sided),
        u8::from(s.vertex_colors),
        layer,
    ]);
    // The compiled-in switches the uniforms do not carry.
    key.extend_from_slice(format!("{:?}{:?}", s.view, s.conventions).as_bytes());
    key.extend_from_slice(&width.to_le_bytes());
    key.extend_from_slice(&height.to_le_bytes());
    key
}

impl PhongApp {
    /// Everything a layer's picture depends on ([`scene_key`]).
    fn layer_key(&self, width: u32, height: u32, layer: u8) -> Vec<u8> {
        scene_key(&self.scene, width, height, layer)
    }

    /// The difference heat-map of the main image against Phong or the f64 reference.
    pub(super) fn heatmap(
        &mut self,
        ctx: &egui::Context,
        rs: &egui_wgpu::RenderState,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        if self.view.heatmap == HeatmapMode::Off {
            self.readout.heat = None;
            self.layers.heat = None;
            self.layers.heat_key = None;
            return Ok(());
        }
        let key = self.layer_key(width, height, self.view.heatmap as u8);
        if self.layers.heat.is_none() && self.layers.heat_key.as_ref() != Some(&key) {
            self.start_heat(rs, width, height)?;
            self.layers.heat_key = Some(key);
        }
        self.collect_heat(ctx, rs, width)
    }

    fn start_heat(
        &mut self,
        rs: &egui_wgpu::RenderState,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        let main = self.main.as_ref().expect("ensured by draw_all");
        let main = main.target.start_read(&rs.device, &rs.queue)?;
        let against = match self.view.heatmap {
            HeatmapMode::VsReference => match self.analytic_reference(width, height) {
                Ok(img) => Against::Reference(img),
                Err(why) => {
                    self.readout.auto_message = Some(format!("no f64 reference: {why}"));
                    self.view.heatmap = HeatmapMode::Off;
                    return Ok(());
                }
            },
            _ => {
                Viewport::ensure(&mut self.second, rs, width, height)?;
                let phong = with_shading(&self.scene, Shading::Phong);
                self.draw(rs, &phong, Which::Second, false)?;
                let second = self.second.as_ref().expect("ensured above");
                Against::Image(second.target.start_read(&rs.device, &rs.queue)?)
            }
        };
        self.layers.heat = Some(HeatRead {
            main,
            against,
            main_image: None,
        });
        Ok(())
    }

    fn collect_heat(
        &mut self,
        ctx: &egui::Context,
        rs: &egui_wgpu::RenderState,
        width: u32,
    ) -> Result<(), RenderError> {
        let Some(read) = &mut self.layers.heat else {
            return Ok(());
        };
        if read.main_image.is_none()
            && let Some(bytes) = read.main.collect(&rs.device)
        {
            read.main_image = Some(rgba8_coverage(&read.main, bytes?)?);
        }
        let reference = match &read.against {
            Against::Reference(img) => Some(img.clone()),
            Against::Image(r) => match r.collect(&rs.device) {
                Some(bytes) => Some(rgba8_coverage(r, bytes?)?),
                None => None,
            },
        };
        let (Some(image), Some(reference)) = (read.main_image.as_ref(), reference) else {
            ctx.request_repaint_after(POLL);
            return Ok(());
        };
        let (img, mean, max) = accuracy::heatmap(image, &reference, width as usize);
        self.readout.heat = Some((mean, max));
        self.heat_image = Some(img.clone());
        set_texture(ctx, &mut self.heat, "heatmap", img);
        self.layers.heat = None;
        Ok(())
    }

    /// The NaN / out-of-range overlay: the raw intensities, unclamped, with
    /// NaN, Inf and negative pixels painted magenta. It needs a float
    /// target: WebGL2 has one only with `EXT_color_buffer_float`.
    pub(super) fn nan_overlay(
        &mut self,
        ctx: &egui::Context,
        rs: &egui_wgpu::RenderState,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        if !self.view.nan_overlay {
            self.readout.nan_pixels = None;
            self.layers.nan = None;
            self.layers.nan_key = None;
            return Ok(());
        }

        if !float_target(&rs.adapter) {
            self.view.nan_overlay = false;
            self.readout.auto_message = Some(
                "no float render target here (WebGL2 without EXT_color_buffer_float): no NaN overlay".into(),
            );
            return Ok(());
        }
        let key = self.layer_key(width, height, 100);
        if self.layers.nan.is_none() && self.layers.nan_key.as_ref() != Some(&key) {
            self.start_nan(rs, width, height)?;
            self.layers.nan_key = Some(key);
        }
        let Some(read) = &self.layers.nan else {
            return Ok(());
        };
        let Some(bytes) = read.collect(&rs.device) else {
            ctx.request_repaint_after(POLL);
            return Ok(());
        };
        self.layers.nan = None;
        let pixels = bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(&bytes?);
        let (img, bad) = accuracy::nan_overlay(&pixels, width as usize);
        self.readout.nan_pixels = Some(bad);
        self.overlay_image = Some(img.clone());
        set_texture(ctx, &mut self.overlay, "nan_overlay", img);
        Ok(())
    }

    fn start_nan(
        &mut self,
        rs: &egui_wgpu::RenderState,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        if self
            .raw
            .as_ref()
            .is_none_or(|t| t.width != width || t.height != height)
        {
            self.raw = Some(OffscreenTarget::new(
                &rs.device,
                width,
                height,
                wgpu::TextureFormat::Rgba32Float,
            )?);
        }
        let raw = self.raw.as_ref().expect("created above");
        let options = PassOptions {
            raw_intensities: true,
            ..Default::default()
        };
        self.renderer
            .render_with(&rs.device, &rs.queue, &self.scene, &raw.into(), options)?;
        self.layers.nan = Some(raw.start_read(&rs.device, &rs.queue)?);
        Ok(())
    }

    /// The analytic f64 reference at this size (of the scene's own
    /// surface, if it has one), recomputed only when the scene's uniforms,
    /// surface or size change.
    pub(super) fn analytic_reference(
        &mut self,
        width: u32,
        height: u32,
    ) -> Result<CoverageImage, analytic::Unavailable> {
        let mut key = bytemuck::bytes_of(&FrameUniforms::new(&self.scene, width, height)).to_vec();
        key.extend_from_slice(&width.to_le_bytes());
        key.extend_from_slice(&height.to_le_bytes());
        key.extend_from_slice(format!("{:?}", self.scene.surface()).as_bytes());
        if let Some((k, img)) = &self.reference
            && *k == key
        {
            return Ok(img.clone());
        }
        let img = analytic::reference_image(&self.scene, width, height)?;
        self.reference = Some((key, img.clone()));
        Ok(img)
    }
}

/// An `Rgba8Unorm` read as a coverage image.
fn rgba8_coverage(read: &PendingRead, bytes: Vec<u8>) -> Result<CoverageImage, RenderError> {
    image::RgbaImage::from_raw(read.width, read.height, bytes)
        .map(|img| metric::from_rgba8(&img))
        .ok_or_else(|| RenderError::Readback("readback has the wrong length".into()))
}

/// Whether `Rgba32Float` can be rendered to and copied out here.
pub fn float_target(adapter: &wgpu::Adapter) -> bool {
    let f = adapter.get_texture_format_features(wgpu::TextureFormat::Rgba32Float);
    f.allowed_usages
        .contains(wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC)
}
