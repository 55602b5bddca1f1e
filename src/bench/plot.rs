//! The accuracy-against-time plot of a sweep, as SVG.

use std::path::Path;

use super::BenchError;
use super::picks::frontier;
use super::sweep::{Row, Scheme};
use crate::model::Lobe;
use crate::scene::Shading;

/// Error against time as an SVG, one panel per model at the largest
/// resolution swept, with the frontier (no other point is both faster and
/// more accurate) drawn as a line. Both axes are logarithmic.
/// The plotting library's error, as a [`BenchError::Plot`] naming the file.
fn plot_error<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> BenchError + '_ {
    move |e| BenchError::Plot {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

/// Writes the accuracy-versus-time plot of `rows` to `path`, as SVG.
pub fn plot(rows: &[Row], path: &Path) -> Result<(), BenchError> {
    use plotters::prelude::*;
    let largest = rows.iter().map(|r| r.width * r.height).max().unwrap_or(0);
    let mut models: Vec<&'static str> = rows.iter().map(|r| r.model.name()).collect();
    models.dedup();
    models.sort();
    models.dedup();
    let root = SVGBackend::new(path, (560 * models.len().max(1) as u32, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    let panels = root.split_evenly((1, models.len().max(1)));
    for (panel, model) in panels.iter().zip(&models) {
        let pts: Vec<&Row> = rows
            .iter()
            .filter(|r| {
                r.model.name() == *model && r.width * r.height == largest && r.error.is_some()
            })
            .collect();
        let Some(r0) = pts.first() else { continue };
        let xmin = pts
            .iter()
            .map(|r| r.timing.median_ms)
            .fold(f64::INFINITY, f64::min)
            * 0.8;
        let xmax = pts.iter().map(|r| r.timing.median_ms).fold(0.0, f64::max) * 1.25;
        // Error axis is log scale; 0.1 levels stands in for 0.
        let y = |r: &Row| r.error.map_or(0.1, |e| e.shading.p99.max(0.1));
        let ymax = pts.iter().map(|r| y(r)).fold(1.0, f64::max) * 2.0;
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("{model} at {}x{}", r0.width, r0.height),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d((xmin..xmax).log_scale(), (0.1..ymax).log_scale())
            .map_err(plot_error(path))?;
        chart
            .configure_mesh()
            .x_desc("GPU time per frame, median (ms)")
            .y_desc("shading error p99 (8-bit levels)")
            .draw()
            .map_err(plot_error(path))?;
        for (shading, color) in [
            (Shading::Flat, RGBColor(200, 60, 40)),
            (Shading::Gouraud, RGBColor(40, 120, 200)),
            (Shading::Phong, RGBColor(30, 150, 60)),
        ] {
            let scheme = Scheme::Shaded(shading);
            // The first lobe filled, the others hollow, each a line wider.
            let style = move |r: &Row| match Lobe::ALL.iter().position(|&l| l == r.specular) {
                Some(0) | None => color.filled(),
                Some(i) => color.stroke_width(1 + i as u32),
            };
            chart
                .draw_series(
                    pts.iter()
                        .filter(|r| r.scheme == scheme)
                        .map(|r| Circle::new((r.timing.median_ms, y(r)), 4, style(r))),
                )
                .map_err(plot_error(path))?
                .label(shading.name())
                .legend(move |(x, yy)| Circle::new((x, yy), 4, color.filled()));
        }
        let front: Vec<(f64, f64)> = frontier(&pts)
            .into_iter()
            .map(|i| (pts[i].timing.median_ms, y(pts[i])))
            .collect();
        chart
            .draw_series(LineSeries::new(front, BLACK.stroke_width(1)))
            .map_err(plot_error(path))?
            .label("frontier")
            .legend(|(x, yy)| PathElement::new(vec![(x - 8, yy), (x + 8, yy)], BLACK));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error(path))?;
    }
    root.present().map_err(plot_error(path))?;
    Ok(())
}
