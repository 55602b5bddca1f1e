//! Drawing into a render pass the host began, on the host's device: the
//! entry point for a wgpu program that embeds phong-lab
//! (`examples/embed_pass.rs`). [`Renderer::encode`] stays for phong-lab's own
//! callers, which let the renderer begin and clear its pass.
//!
//! The host's pass must be compatible with the pipelines phong-lab builds:
//! - a colour attachment of a renderable format that is **not** sRGB: the
//!   model writes display values (or, with the sRGB-output convention,
//!   values it encoded itself), so a view that encodes again would darken
//!   every mid-tone. Give an sRGB texture a non-sRGB view
//!   (`view_formats: &[format.remove_srgb_suffix()]`);
//! - a depth attachment of [`DEPTH_FORMAT`], which phong-lab tests and
//!   writes with `Less` (clear it to 1.0);
//! - one sample per pixel.
//!
//! [`Renderer::prepare_frame`] checks these and names what does not fit.

use super::RenderError;
use super::renderer::{Prepared, Renderer, Variant};
use super::shader::Program;
use super::target::DEPTH_FORMAT;
use crate::scene::Scene;

/// The host's pass, described: what phong-lab needs to know to build
/// pipelines that fit it.
#[derive(Clone, Copy, Debug)]
pub struct HostPass {
    /// The colour attachment's format.
    pub format: wgpu::TextureFormat,
    /// The depth attachment's format, if the pass has one.
    pub depth_format: Option<wgpu::TextureFormat>,
    /// Samples per pixel of the attachments.
    pub sample_count: u32,
    /// The attachments' width in pixels (for the aspect ratio and the work
    /// check).
    pub width: u32,
    /// Their height in pixels.
    pub height: u32,
}

/// Why a host's pass does not fit phong-lab's pipelines.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HostPassError {
    /// No depth attachment, or one of another format.
    #[error(
        "phong-lab draws with a depth test: the host's pass needs a {DEPTH_FORMAT:?} depth \
         attachment, and it has {}",
        match .0 { Some(f) => format!("{f:?}"), None => "none".to_string() }
    )]
    Depth(Option<wgpu::TextureFormat>),
    /// An sRGB colour format, which would encode the display values again.
    #[error(
        "the host's colour format {0:?} is sRGB: phong-lab writes display values, which it \
         would encode a second time; draw into a non-sRGB view of it ({view:?})",
        view = .0.remove_srgb_suffix()
    )]
    Srgb(wgpu::TextureFormat),
    /// A format phong-lab cannot render colour into.
    #[error("the host's colour format {0:?} is not a colour format every adapter can render to")]
    Format(wgpu::TextureFormat),
    /// A multisampled pass.
    #[error("the host's pass has {0} samples per pixel: phong-lab's pipelines take 1")]
    Samples(u32),
    /// A frame prepared for a mesh the renderer has dropped since.
    #[error(
        "this frame was prepared for a mesh the renderer has since let go (it keeps one mesh \
         at a time): prepare it again after preparing or rendering another scene"
    )]
    Stale,
}

impl HostPass {
    /// Whether phong-lab's pipelines fit this pass: the first thing that
    /// does not.
    pub fn check(&self) -> Result<(), HostPassError> {
        if self.depth_format != Some(DEPTH_FORMAT) {
            return Err(HostPassError::Depth(self.depth_format));
        }
        if self.format.is_srgb() {
            return Err(HostPassError::Srgb(self.format));
        }
        let usages = self
            .format
            .guaranteed_format_features(wgpu::Features::empty())
            .allowed_usages;
        // The fragment stages write vec4<f32>: a float (or normalized) format.
        let float = matches!(
            self.format.sample_type(None, None),
            Some(wgpu::TextureSampleType::Float { .. })
        );
        if self.format.is_depth_stencil_format()
            || !float
            || !usages.contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
        {
            return Err(HostPassError::Format(self.format));
        }
        if self.sample_count != 1 {
            return Err(HostPassError::Samples(self.sample_count));
        }
        Ok(())
    }
}

/// One frame of a scene made ready for a host's pass
/// ([`Renderer::prepare_frame`]), drawn by [`Renderer::draw_frame`].
pub struct PreparedFrame {
    prepared: Prepared,
    offset: u32,
    mesh: std::sync::Arc<crate::scene::Mesh>,
}

impl Renderer {
    /// Gets `scene` ready to draw into the host's pass `host`: checks that
    /// the pass fits, that the frame is within the adapter's work limit, and
    /// builds the pipelines and uploads the mesh and the uniforms (into
    /// uniform slot `slot`, below [`super::renderer::UNIFORM_SLOTS`]: frames
    /// recorded into one submission need a slot each). Call it before the
    /// host begins its pass; the queue's writes land before the submission.
    pub fn prepare_frame(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        host: &HostPass,
        slot: u32,
    ) -> Result<PreparedFrame, RenderError> {
        host.check()?;
        super::target::check_size(device, host.width, host.height)?;
        self.check_work(scene, host.width, host.height)?;
        let offset = self.write_uniforms(queue, scene, (host.width, host.height), slot, None)?;
        let variant = Variant {
            program: Program::Shaded(scene.shading),
            format: host.format,
            raw: false,
            probe: false,
        };
        let prepared = self.prepare(device, queue, scene, variant)?;
        Ok(PreparedFrame {
            prepared,
            offset,
            mesh: scene.mesh().clone(),
        })
    }

    /// Draws a prepared frame into the host's pass, over whatever the host
    /// drew before it (phong-lab neither clears nor ends the pass). The
    /// renderer keeps one mesh at a time: a frame prepared before another
    /// scene's is refused ([`HostPassError::Stale`]), not drawn wrong.
    pub fn draw_frame(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &PreparedFrame,
    ) -> Result<(), RenderError> {
        if !self.holds(&frame.prepared, &frame.mesh) {
            return Err(HostPassError::Stale.into());
        }
        self.draw(pass, &frame.prepared, frame.offset)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pass(format: wgpu::TextureFormat) -> HostPass {
        HostPass {
            format,
            depth_format: Some(DEPTH_FORMAT),
            sample_count: 1,
            width: 64,
            height: 64,
        }
    }

    #[test]
    fn a_compatible_pass_passes_and_each_misfit_is_named() {
        use wgpu::TextureFormat as F;
        for ok in [F::Rgba8Unorm, F::Bgra8Unorm, F::Rgba16Float, F::Rgba32Float] {
            assert_eq!(pass(ok).check(), Ok(()), "{ok:?}");
        }
        let srgb = pass(F::Bgra8UnormSrgb).check().unwrap_err();
        assert_eq!(srgb, HostPassError::Srgb(F::Bgra8UnormSrgb));
        assert!(srgb.to_string().contains("Bgra8Unorm)"), "{srgb}");
        let no_depth = HostPass {
            depth_format: None,
            ..pass(F::Rgba8Unorm)
        };
        assert_eq!(no_depth.check(), Err(HostPassError::Depth(None)));
        assert!(no_depth.check().unwrap_err().to_string().contains("none"));
        let other_depth = HostPass {
            depth_format: Some(F::Depth24Plus),
            ..pass(F::Rgba8Unorm)
        };
        assert_eq!(
            other_depth.check(),
            Err(HostPassError::Depth(Some(F::Depth24Plus)))
        );
        assert_eq!(
            HostPass {
                sample_count: 4,
                ..pass(F::Rgba8Unorm)
            }
            .check(),
            Err(HostPassError::Samples(4))
        );
        assert_eq!(
            pass(F::Depth32Float).check(),
            Err(HostPassError::Format(F::Depth32Float))
        );
        // The shaders write floats: an integer target is refused too.
        assert_eq!(
            pass(F::Rgba8Uint).check(),
            Err(HostPassError::Format(F::Rgba8Uint))
        );
    }
}
