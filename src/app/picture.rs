//! "Save image": what the viewport shows, at its own pixels, as a PNG. The
//! targets are read back asynchronously (the browser resolves a read only
//! after the frame returns), composed on the CPU as the viewport paints
//! them (the heat-map; else the main image with the split's right half; the
//! NaN overlay over either; with the grid on, its panes side by side as
//! painted, or the one pane the Share section names), then written: through the file dialog or to
//! the path field on the desktop, as a download in the browser.

use image::RgbaImage;

use crate::render::target::PendingRead;

use super::PhongApp;
use super::panel::HeatmapMode;

/// Where the picture goes once it is composed.
#[derive(Clone, Debug, PartialEq)]
pub enum Destination {
    /// The desktop's save dialog.
    Dialog,
    /// A path typed in the panel.
    Path(String),
    /// The browser's download.
    Download,
}

/// A picture on its way, and where it goes.
pub struct PictureRead {
    what: Reading,
    destination: Destination,
    /// The file's name in the dialog or the download.
    name: String,
}

/// What is being read: the single or split view with its layers, or grid panes.
enum Reading {
    View(Box<ViewRead>),
    Tiles(TilesRead),
}

/// The view's reads under way, what has arrived, and the CPU-side layers
/// captured when it was asked for.
struct ViewRead {
    main: PendingRead,
    second: Option<(PendingRead, f32)>,
    got_main: Option<RgbaImage>,
    got_second: Option<RgbaImage>,
    heat: Option<egui::ColorImage>,
    overlay: Option<egui::ColorImage>,
    /// The probe's arrows in the image's pixels, where asked for.
    arrows: Vec<Arrow>,
}

/// Grid panes on their way back: each pane's read, where its top-left
/// corner goes, and its pixels once arrived; the picture's size.
pub struct TilesRead {
    /// Each pane's read and its corner in the picture.
    pub tiles: Vec<(PendingRead, (u32, u32))>,
    got: Vec<Option<RgbaImage>>,
    /// The picture's width and height.
    pub size: (u32, u32),
}

impl TilesRead {
    /// The reads of `tiles` into a picture of `size`.
    pub fn new(tiles: Vec<(PendingRead, (u32, u32))>, size: (u32, u32)) -> Self {
        let got = tiles.iter().map(|_| None).collect();
        TilesRead { tiles, got, size }
    }
}

/// A read's state: waiting, failed with why, or the picture.
enum Progress {
    Waiting,
    Failed(PictureError),
    Done(RgbaImage),
}

/// Why a picture's read gave no image.
#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    /// A target's pixels did not come back.
    #[error(transparent)]
    Read(#[from] crate::render::RenderError),
    /// The pixels that came back are not the target's size.
    #[error("a read of {got} bytes for a {width}×{height} target")]
    Size {
        /// Bytes read.
        got: usize,
        /// The target's width.
        width: u32,
        /// The target's height.
        height: u32,
    },
}

/// `read`'s pixels as an image once arrived.
fn collect_image(
    read: &PendingRead,
    device: &wgpu::Device,
) -> Option<Result<RgbaImage, PictureError>> {
    read.collect(device).map(|r| {
        let bytes = r?;
        let got = bytes.len();
        RgbaImage::from_raw(read.width, read.height, bytes).ok_or(PictureError::Size {
            got,
            width: read.width,
            height: read.height,
        })
    })
}

/// Fills `got` with `read`'s image once it has arrived.
fn fill(
    got: &mut Option<RgbaImage>,
    read: &PendingRead,
    device: &wgpu::Device,
) -> Result<(), PictureError> {
    if got.is_none() {
        match collect_image(read, device) {
            Some(Ok(image)) => *got = Some(image),
            Some(Err(e)) => return Err(e),
            None => {}
        }
    }
    Ok(())
}

impl ViewRead {
    /// Collects what has arrived; once both have, the composed picture.
    fn poll(&mut self, device: &wgpu::Device) -> Progress {
        if let Err(e) = fill(&mut self.got_main, &self.main, device) {
            return Progress::Failed(e);
        }
        if let Some((read, _)) = &self.second
            && let Err(e) = fill(&mut self.got_second, read, device)
        {
            return Progress::Failed(e);
        }
        let Some(main) = &self.got_main else {
            return Progress::Waiting;
        };
        if self.second.is_some() && self.got_second.is_none() {
            return Progress::Waiting;
        }
        let second = self
            .got_second
            .as_ref()
            .zip(self.second.as_ref().map(|(_, s)| *s));
        let mut image = compose(main, second, self.heat.as_ref(), self.overlay.as_ref());
        draw_arrows(&mut image, &self.arrows);
        Progress::Done(image)
    }
}

impl TilesRead {
    /// Collects what has arrived; once every pane has, the tiled picture.
    fn poll(&mut self, device: &wgpu::Device) -> Progress {
        for ((read, _), got) in self.tiles.iter().zip(&mut self.got) {
            if let Err(e) = fill(got, read, device) {
                return Progress::Failed(e);
            }
        }
        let got: Option<Vec<&RgbaImage>> = self.got.iter().map(Option::as_ref).collect();
        let Some(got) = got else {
            return Progress::Waiting;
        };
        let placed: Vec<(&RgbaImage, (u32, u32))> = got
            .into_iter()
            .zip(self.tiles.iter().map(|(_, at)| *at))
            .collect();
        Progress::Done(tile(self.size, &placed))
    }
}

/// One picture of `size` with each image's top-left corner at its place
/// (black where none lands; what would fall outside is cut).
pub fn tile((w, h): (u32, u32), images: &[(&RgbaImage, (u32, u32))]) -> RgbaImage {
    let mut out = RgbaImage::from_pixel(w, h, image::Rgba([0, 0, 0, 255]));
    for (image, (x0, y0)) in images {
        for (x, y, p) in image.enumerate_pixels() {
            if x0 + x < w && y0 + y < h {
                out.put_pixel(x0 + x, y0 + y, *p);
            }
        }
    }
    out
}

/// An arrow drawn into a picture: from, to (pixels) and its colour.
pub type Arrow = ([f32; 2], [f32; 2], [u8; 3]);

/// Draws each arrow's shaft, 2 px wide, over `out` (the head is the
/// viewport's; the picture keeps the shaft, which ends where the vector points).
pub fn draw_arrows(out: &mut RgbaImage, arrows: &[Arrow]) {
    let (w, h) = out.dimensions();
    for &(a, b, c) in arrows {
        let steps =
            ((b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil() as usize).clamp(1, 1 << 14);
        for i in 0..=steps {
            let t = i as f32 / steps as f32;
            let (x, y) = (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t);
            for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                let (px, py) = ((x + dx - 0.5).floor(), (y + dy - 0.5).floor());
                if px >= 0.0 && py >= 0.0 && (px as u32) < w && (py as u32) < h {
                    out.put_pixel(px as u32, py as u32, image::Rgba([c[0], c[1], c[2], 255]));
                }
            }
        }
    }
}

/// One image from the viewport's layers, as `paint` draws them: `heat`
/// replaces the picture; else `second` shows from `split_at` of the width
/// on (a column whose centre lies past the divider, as nearest filtering
/// samples it); `overlay` is drawn over either with its alpha.
pub fn compose(
    main: &RgbaImage,
    second: Option<(&RgbaImage, f32)>,
    heat: Option<&egui::ColorImage>,
    overlay: Option<&egui::ColorImage>,
) -> RgbaImage {
    let (w, h) = main.dimensions();
    let mut out = main.clone();
    if let Some((second, split_at)) = second.filter(|(s, _)| s.dimensions() == (w, h)) {
        for (x, y, p) in out.enumerate_pixels_mut() {
            if x as f32 + 0.5 >= split_at * w as f32 {
                *p = *second.get_pixel(x, y);
            }
        }
    }
    let same = |c: &egui::ColorImage| c.size == [w as usize, h as usize];
    if let Some(heat) = heat.filter(|c| same(c)) {
        for (i, p) in out.pixels_mut().enumerate() {
            let c = heat.pixels[i];
            *p = image::Rgba([c.r(), c.g(), c.b(), 255]);
        }
    }
    if let Some(overlay) = overlay.filter(|c| same(c)) {
        for (i, p) in out.pixels_mut().enumerate() {
            // egui's colours are premultiplied: over = src + (1 − a)·dst.
            let c = overlay.pixels[i];
            let keep = 255 - u16::from(c.a());
            let over =
                |s: u8, d: u8| (u16::from(s) + (u16::from(d) * keep + 127) / 255).min(255) as u8;
            *p = image::Rgba([over(c.r(), p[0]), over(c.g(), p[1]), over(c.b(), p[2]), 255]);
        }
    }
    out
}

/// The PNG file of `image`.
pub fn png(image: &RgbaImage) -> Result<Vec<u8>, image::ImageError> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image.write_to(&mut bytes, image::ImageFormat::Png)?;
    Ok(bytes.into_inner())
}

impl PhongApp {
    /// Starts reading the viewport's targets back for a picture.
    pub(super) fn start_picture(
        &mut self,
        rs: &eframe::egui_wgpu::RenderState,
        destination: Destination,
    ) {
        if self.view.grid > 0 {
            return self.start_grid_picture(rs, destination);
        }
        let Some(main) = &self.main else {
            self.readout.link_note = Some("no image yet: the viewport has not drawn".into());
            return;
        };
        let started = main.target.start_read(&rs.device, &rs.queue).and_then(|m| {
            let heat_on = self.view.heatmap != HeatmapMode::Off;
            let second = match (&self.second, self.view.split && !heat_on) {
                (Some(s), true) => Some((
                    s.target.start_read(&rs.device, &rs.queue)?,
                    self.view.split_at,
                )),
                _ => None,
            };
            Ok((m, second))
        });
        match started {
            Ok((main, second)) => {
                let view = ViewRead {
                    main,
                    second,
                    got_main: None,
                    got_second: None,
                    heat: (self.view.heatmap != HeatmapMode::Off)
                        .then(|| self.heat_image.clone())
                        .flatten(),
                    overlay: self
                        .view
                        .nan_overlay
                        .then(|| self.overlay_image.clone())
                        .flatten(),
                    arrows: self.picture_arrows(),
                };
                self.picture = Some(PictureRead {
                    what: Reading::View(Box::new(view)),
                    destination,
                    name: "phong-lab.png".into(),
                });
                self.readout.link_note = Some("reading the picture back…".into());
            }
            Err(e) => self.readout.link_note = Some(format!("image not saved: {e}")),
        }
    }

    /// Starts reading the grid's panes back: the whole grid, or the pane
    /// the Share section names.
    fn start_grid_picture(
        &mut self,
        rs: &eframe::egui_wgpu::RenderState,
        destination: Destination,
    ) {
        let pane = self.view.shared_pane();
        match self.start_pane_reads(rs, pane) {
            Ok(Some(tiles)) => {
                let name = match pane {
                    Some(i) => format!("phong-lab-pane-{}.png", i + 1),
                    None => "phong-lab-grid.png".into(),
                };
                self.picture = Some(PictureRead {
                    what: Reading::Tiles(tiles),
                    destination,
                    name,
                });
                self.readout.link_note = Some("reading the picture back…".into());
            }
            Ok(None) => {
                self.readout.link_note = Some("no image yet: the grid has not drawn".into());
            }
            Err(e) => self.readout.link_note = Some(format!("image not saved: {e}")),
        }
    }

    /// Collects a picture's reads; once all have arrived, composes and writes it.
    pub(super) fn poll_picture(
        &mut self,
        ctx: &egui::Context,
        rs: &eframe::egui_wgpu::RenderState,
    ) {
        let Some(p) = &mut self.picture else { return };
        let progress = match &mut p.what {
            Reading::View(v) => v.poll(&rs.device),
            Reading::Tiles(t) => t.poll(&rs.device),
        };
        let image = match progress {
            // The map resolves on a later poll: come back next frame.
            Progress::Waiting => return ctx.request_repaint(),
            Progress::Failed(e) => {
                self.picture = None;
                self.readout.link_note = Some(format!("image not saved: {e}"));
                return;
            }
            Progress::Done(image) => image,
        };
        let Some(p) = self.picture.take() else { return };
        let note = match png(&image) {
            Ok(bytes) => self.write_picture(ctx, bytes, p.destination, &p.name),
            Err(e) => format!("image not saved: {e}"),
        };
        self.readout.link_note = Some(note);
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn write_picture(
        &mut self,
        ctx: &egui::Context,
        bytes: Vec<u8>,
        destination: Destination,
        name: &str,
    ) -> String {
        match destination {
            Destination::Path(path) => match std::fs::write(&path, &bytes) {
                Ok(()) => format!("image saved to {}", crate::import::printable(&path)),
                Err(e) => format!("image not saved: {}: {e}", crate::import::printable(&path)),
            },
            Destination::Dialog | Destination::Download => {
                let (tx, rx) = std::sync::mpsc::channel();
                let ctx = ctx.clone();
                let name = name.to_string();
                // The dialog blocks its own thread, never the UI's.
                std::thread::spawn(move || {
                    let chosen = rfd::FileDialog::new()
                        .add_filter("PNG", &["png"])
                        .set_file_name(name)
                        .save_file();
                    let note = match chosen {
                        Some(path) => match std::fs::write(&path, &bytes) {
                            Ok(()) => format!("image saved to {}", path.display()),
                            Err(e) => format!("image not saved: {}: {e}", path.display()),
                        },
                        None => "no file chosen (or no file dialog here): type a path and use \"Save to path\"".into(),
                    };
                    let _ = tx.send(note);
                    ctx.request_repaint();
                });
                self.picture_note = Some(rx);
                "choosing where to save the image…".into()
            }
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn write_picture(
        &mut self,
        _ctx: &egui::Context,
        bytes: Vec<u8>,
        _destination: Destination,
        name: &str,
    ) -> String {
        match super::web::download(name, "image/png", &bytes) {
            Ok(()) => format!("image downloaded as {name}"),
            Err(e) => format!("image not saved: {e}"),
        }
    }

    /// The save dialog's answer, once it has one.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn poll_picture_note(&mut self) {
        if let Some(rx) = &self.picture_note
            && let Ok(note) = rx.try_recv()
        {
            self.readout.link_note = Some(note);
            self.picture_note = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, v: u8) -> RgbaImage {
        RgbaImage::from_pixel(w, h, image::Rgba([v, v, v, 255]))
    }

    #[test]
    fn an_arrow_is_drawn_from_its_start_to_where_it_points_and_nowhere_else() {
        let mut out = solid(20, 10, 0);
        draw_arrows(&mut out, &[([2.5, 5.5], [17.5, 5.5], [255, 210, 60])]);
        let lit = |x: u32, y: u32| out.get_pixel(x, y).0 == [255, 210, 60, 255];
        assert!((2..=17).all(|x| lit(x, 5)), "the shaft along row 5");
        assert!(!lit(1, 5) && !lit(19, 5) && !lit(10, 2), "nothing off it");
        // Off the image: clipped, no panic.
        draw_arrows(&mut out, &[([-50.0, -50.0], [500.0, 500.0], [1, 2, 3])]);
    }

    #[test]
    fn the_split_takes_the_columns_past_the_divider_from_the_second_image() {
        let out = compose(
            &solid(10, 2, 10),
            Some((&solid(10, 2, 200), 0.3)),
            None,
            None,
        );
        // Column centres 0.5, 1.5, 2.5 are left of 3.0; 3.5 on are right.
        let row: Vec<u8> = (0..10).map(|x| out.get_pixel(x, 1)[0]).collect();
        assert_eq!(row, [10, 10, 10, 200, 200, 200, 200, 200, 200, 200]);
    }

    #[test]
    fn the_heat_map_replaces_the_picture_and_the_overlay_blends_over_it() {
        let heat = egui::ColorImage::new([4, 1], vec![egui::Color32::from_rgb(0, 0, 255); 4]);
        let mut overlay = egui::ColorImage::new([4, 1], vec![egui::Color32::TRANSPARENT; 4]);
        overlay.pixels[2] = egui::Color32::from_rgb(255, 0, 255);
        let out = compose(&solid(4, 1, 50), None, Some(&heat), Some(&overlay));
        assert_eq!(out.get_pixel(0, 0).0, [0, 0, 255, 255]);
        assert_eq!(out.get_pixel(2, 0).0, [255, 0, 255, 255]);
        // Layers of another size (a resize between frames) are left out.
        let out = compose(&solid(5, 1, 50), None, Some(&heat), None);
        assert_eq!(out.get_pixel(0, 0).0, [50, 50, 50, 255]);
    }
}
