//! The lobe plot beside the probe: the specular factor at the probed point
//! over outgoing directions in the plane of L and N (`model::lobe_curve`),
//! as a polar plot and against the angle, each built-in lobe at the
//! scene's n and Blinn-Phong at 4n, each with its switch, and V marked.
//! Before a probe it shows the seed's light at 45° over a flat surface.

use super::*;
use crate::model::lobe_curve::{LobePlane, angles};

/// One curve of the plot: a lobe at a multiple of the scene's n.
#[derive(Clone, Copy)]
struct Curve {
    lobe: Lobe,
    times_n: f64,
}

impl Curve {
    fn label(self) -> String {
        if self.times_n == 1.0 {
            self.lobe.title().to_string()
        } else {
            format!("{} at {}n", self.lobe.title(), self.times_n)
        }
    }
}

/// Every built-in lobe at n, then Blinn-Phong at 4n: `ViewOptions::lobe_shown`'s order.
fn curves() -> Vec<Curve> {
    let mut c: Vec<Curve> = Lobe::ALL
        .iter()
        .map(|&lobe| Curve { lobe, times_n: 1.0 })
        .collect();
    c.push(Curve {
        lobe: Lobe::Blinn,
        times_n: 4.0,
    });
    c
}

/// How many switches the plot has.
pub fn curve_count() -> usize {
    Lobe::ALL.len() + 1
}

/// The plane, V and the light's label: the probe's first light, or the seed at 45°.
fn plane_of(probe: Option<&crate::bench::probe::Probe>) -> (LobePlane, glam::DVec3, String) {
    let steps = probe.and_then(|p| p.reference.as_ref()).map(|r| &r.steps);
    match steps.and_then(|s| s.lights.first().map(|l| (s, l))) {
        Some((s, l)) => (
            LobePlane::new(s.normal, l.l),
            s.v,
            "at the probed point, its first light".into(),
        ),
        None => {
            let p = LobePlane::seed_at_45();
            (
                p,
                p.n,
                "no probe: a flat surface, the light at 45°, V along N".into(),
            )
        }
    }
}

/// The plot's section under the probe.
pub(super) fn lobe_plot(ui: &mut Ui, p: &mut PanelCtx<'_>) {
    use egui_plot::{Line, Plot, PlotPoints, VLine};
    let (plane, v, what) = plane_of(p.readout.probe.as_ref());
    let n = f64::from(p.scene.material.shininess);
    p.view.lobe_shown.resize(curve_count(), false);
    ui.label(format!("The specular lobe, {what}"));
    for (i, c) in curves().into_iter().enumerate() {
        let r = ui.checkbox(&mut p.view.lobe_shown[i], c.label());
        if c.times_n != 1.0 {
            r.on_hover_text("Blinn-Phong's N·H is about half Phong's R·V angle: about 4n gives Phong's width at n");
        }
    }
    ui.checkbox(&mut p.view.lobe_log, "log scale (against the angle)");
    let thetas = angles(361);
    let shown: Vec<(String, Vec<[f64; 2]>)> = curves()
        .into_iter()
        .zip(&p.view.lobe_shown)
        .filter(|(_, on)| **on)
        .map(|(c, _)| (c.label(), plane.curve(c.lobe, n * c.times_n, &thetas)))
        .collect();
    let theta_v = plane.angle_of(v);
    let peak = shown
        .iter()
        .flat_map(|(_, c)| c.iter().map(|p| p[1]))
        .fold(1e-9, f64::max);
    Plot::new("lobe polar")
        .height(160.0)
        .data_aspect(1.0)
        .legend(egui_plot::Legend::default().position(egui_plot::Corner::LeftBottom))
        .allow_drag(false)
        .allow_scroll(false)
        .show(ui, |plot| {
            for (name, c) in &shown {
                let pts: Vec<[f64; 2]> = c
                    .iter()
                    .map(|&[th, f]| [f * th.sin(), f * th.cos()])
                    .collect();
                plot.line(Line::new(name.clone(), PlotPoints::from(pts)));
            }
            let ray = |th: f64| vec![[0.0, 0.0], [peak * th.sin(), peak * th.cos()]];
            plot.line(
                Line::new("V", PlotPoints::from(ray(theta_v))).color(probe::Vector::V.color()),
            );
            let theta_l = plane.angle_of(plane.l);
            plot.line(
                Line::new("L", PlotPoints::from(ray(theta_l))).color(probe::Vector::L.color()),
            );
        });
    let log = p.view.lobe_log;
    Plot::new("lobe cartesian")
        .height(140.0)
        .x_axis_label("angle from N, degrees (positive towards L)")
        .y_axis_label(if log { "log10 factor" } else { "factor" })
        .allow_drag(false)
        .allow_scroll(false)
        .show(ui, |plot| {
            for (name, c) in &shown {
                let pts: Vec<[f64; 2]> = c
                    .iter()
                    .map(|&[th, f]| [th.to_degrees(), if log { f.max(1e-6).log10() } else { f }])
                    .collect();
                plot.line(Line::new(name.clone(), PlotPoints::from(pts)));
            }
            plot.vline(VLine::new("V", theta_v.to_degrees()).color(probe::Vector::V.color()));
        });
}
