//! `phong-lab probe`: one pixel's computation, the GPU's values beside the
//! f64 model's ([`crate::bench::probe`]), as a table or JSON.

use clap::Args;

use super::values::{parse_pixel, parse_size};
use super::{CliError, SceneArgs};
use crate::render::{GpuContext, Renderer};

/// `phong-lab probe`'s flags.
#[derive(Args, Debug)]
pub struct ProbeArgs {
    /// The scene and its parameters.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The pixel, X,Y from the top left.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    pub pixel: (u32, u32),
    /// Image size as WIDTHxHEIGHT (as `render --size`).
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size, allow_hyphen_values = true)]
    pub size: (u32, u32),
    /// The report as JSON (docs/probe.md).
    #[arg(long)]
    pub json: bool,
}

/// What `phong-lab probe` prints.
pub fn probe_text(ctx: &GpuContext, args: &ProbeArgs) -> Result<String, CliError> {
    let scene = args.scene.build()?;
    let mut renderer = Renderer::new(&ctx.device);
    let p = crate::bench::probe::probe(ctx, &mut renderer, &scene, args.size, args.pixel)?;
    Ok(if args.json {
        serde_json::to_string_pretty(&p).unwrap_or_default() + "\n"
    } else {
        p.text()
    })
}
