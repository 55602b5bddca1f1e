//! The Accuracy section: GPU time, the split view, the heat-map, the NaN
//! overlay, "Measure this scene".

use super::*;

pub(super) fn gpu_time_plot(ui: &mut Ui, readout: &Readout) {
    if readout.gpu_ms.is_empty() {
        ui.label("GPU time: no timestamp queries on this adapter");
        return;
    }
    let last = readout.gpu_ms.last().copied().unwrap_or_default();
    ui.label(format!("GPU time: {last:.3} ms (pass, timestamps)"));
    let points: Vec<[f64; 2]> = readout
        .gpu_ms
        .iter()
        .enumerate()
        .map(|(i, v)| [i as f64, *v])
        .collect();
    egui_plot::Plot::new("gpu_ms")
        .height(70.0)
        .include_y(0.0)
        .show_axes([false, true])
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show(ui, |p| p.line(egui_plot::Line::new("GPU ms", points)));
}

/// One half's scheme and specular model.
pub(super) fn half_picker(ui: &mut Ui, i: usize, side: &str, half: &mut Half) {
    ui.horizontal(|ui| {
        ui.label(side);
        egui::ComboBox::from_id_salt(("half scheme", i))
            .selected_text(half.shading.title())
            .show_ui(ui, |ui| {
                for &s in Shading::ALL {
                    ui.selectable_value(&mut half.shading, s, s.title());
                }
            });
        egui::ComboBox::from_id_salt(("half specular", i))
            .selected_text(half.specular.title())
            .show_ui(ui, |ui| {
                for &m in Lobe::ALL {
                    ui.selectable_value(&mut half.specular, m, m.title());
                }
            });
    });
}

pub(super) fn accuracy_body(
    ui: &mut Ui,
    view: &mut ViewOptions,
    readout: &Readout,
    actions: &mut PanelActions,
) {
    gpu_time_plot(ui, readout);
    let [left, right] = view.halves;
    ui.checkbox(
        &mut view.split,
        format!(
            "split: {} | {} (drag the divider)",
            left.label(),
            right.label()
        ),
    );
    if view.split {
        for (i, (half, side)) in view.halves.iter_mut().zip(["left", "right"]).enumerate() {
            half_picker(ui, i, side, half);
            // Your model | built-in: either half may show the built-in lobe.
            if readout.your_model.is_some() {
                ui.checkbox(
                    &mut half.builtin,
                    format!("{side}: the built-in lobe, not your model"),
                );
            }
        }
    }
    super::grid::grid_ui(ui, view, actions);
    ui.horizontal(|ui| {
        ui.label("heat-map");
        ui.selectable_value(&mut view.heatmap, HeatmapMode::Off, "off");
        let r = ui.selectable_value(&mut view.heatmap, HeatmapMode::VsPhong, "vs Phong");
        track(ui, "vs Phong", r.rect);
        ui.selectable_value(&mut view.heatmap, HeatmapMode::VsReference, "vs f64");
    });
    if let Some((mean, max)) = readout.heat {
        ui.label(format!(
            "error: mean {mean:.2}, max {max:.1} levels (16+ = yellow, cyan = coverage)"
        ));
    }
    let r = ui.checkbox(&mut view.nan_overlay, "NaN / out-of-range overlay");
    track(ui, "NaN overlay", r.rect);
    if let Some(n) = readout.nan_pixels {
        ui.label(format!("{n} pixels NaN, Inf or negative"));
    }
    measure_ui(ui, readout, actions);
    ui.horizontal(|ui| {
        actions.auto |= ui
            .button("auto")
            .on_hover_text("the measured cheapest scheme and tessellation within the budget")
            .clicked();
        ui.add(
            egui::DragValue::new(&mut view.budget)
                .range(0.1..=64.0)
                .speed(0.1)
                .prefix("budget "),
        );
    });
    if let Some(m) = &readout.auto_message {
        ui.label(m);
    }
}

/// The "Measure this scene" button, its progress and its plot.
pub(super) fn measure_ui(ui: &mut Ui, readout: &Readout, actions: &mut PanelActions) {
    let running = readout
        .measure
        .as_ref()
        .is_some_and(|m| m.progress.is_some());
    actions.measure |= ui
        .add_enabled(!running, egui::Button::new("Measure this scene"))
        .on_hover_text("GPU time and error against the f64 reference of every scheme (and tessellation) of this scene, at this size")
        .clicked();
    let Some(m) = &readout.measure else { return };
    if let Some((done, total)) = m.progress {
        let f = if total == 0 {
            0.0
        } else {
            done as f32 / total as f32
        };
        ui.add(egui::ProgressBar::new(f).text(format!("{done}/{total} rows")));
        return;
    }
    if let Some(e) = &m.error {
        ui.colored_label(egui::Color32::from_rgb(255, 90, 90), e);
        return;
    }
    ui.label(format!("{}: p99 error against GPU ms", m.label));
    measure_plot(ui, m);
}

pub(super) fn measure_plot(ui: &mut Ui, m: &MeasureReadout) {
    use egui_plot::{Line, Plot, PlotPoints, Points};
    // Log axes by hand: log10 of both; 0.1 levels stands in for 0.
    let xy = |p: &MeasurePoint| [p.ms.max(1e-6).log10(), p.p99.max(0.1).log10()];
    Plot::new("measure")
        .height(160.0)
        .x_axis_label("log10 GPU ms")
        .y_axis_label("log10 p99 levels")
        .legend(egui_plot::Legend::default())
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show(ui, |plot| {
            let with_yours = m.points.iter().any(|p| p.yours);
            for yours in [false, true] {
                for &shading in Shading::ALL {
                    let pts: Vec<[f64; 2]> = m
                        .points
                        .iter()
                        .filter(|p| p.shading == shading && p.yours == yours)
                        .map(xy)
                        .collect();
                    if pts.is_empty() {
                        continue;
                    }
                    let name = match (yours, with_yours) {
                        (true, _) => format!("{} (your model)", shading.name()),
                        (false, true) => format!("{} (built-in)", shading.name()),
                        (false, false) => shading.name().to_string(),
                    };
                    let shape = if yours {
                        egui_plot::MarkerShape::Diamond
                    } else {
                        egui_plot::MarkerShape::Circle
                    };
                    plot.points(
                        Points::new(name, PlotPoints::from(pts))
                            .radius(3.0)
                            .shape(shape),
                    );
                }
            }
            let front: Vec<[f64; 2]> = m.frontier.iter().map(|&i| xy(&m.points[i])).collect();
            plot.line(Line::new("frontier", PlotPoints::from(front)));
            let current: Vec<[f64; 2]> = m.points.iter().filter(|p| p.current).map(xy).collect();
            plot.points(
                Points::new("on screen", PlotPoints::from(current))
                    .radius(6.0)
                    .filled(false),
            );
        });
}

/// The Accuracy section, collapsed until opened (its state is the view's).
pub(super) struct Accuracy;

impl Section for Accuracy {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        let accuracy = egui::CollapsingHeader::new("Accuracy")
            .show(ui, |ui| accuracy_body(ui, p.view, p.readout, p.actions));
        track(ui, "Accuracy", accuracy.header_response.rect);
        p.view.accuracy_open = accuracy.body_returned.is_some();
    }
}
