//! PNG plots of a friction-rig identification: friction against velocity with the baseline
//! and the extended law per pressure level, the residual against pressure, and the residual
//! autocorrelation before and after with its 99 % band. Each PNG is drawn to a temporary
//! file beside its target and renamed into place, so no half-drawn plot is left.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::identify::friction_rig::{Identification, Sample};
use crate::identify::residual;
use crate::io::{FileError, Location};
use crate::plot::{padded_range, PALETTE};

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;
type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Draws `draw` into `path` (1000 x 600), written whole or not at all
/// ([`crate::io::drawn_atomically`]).
fn atomic_png(path: &Path, draw: impl FnOnce(&Area) -> DrawResult) -> Result<(), FileError> {
    crate::io::drawn_atomically(path, |temporary| {
        let drawn = (|| -> DrawResult {
            let root = BitMapBackend::new(temporary, (1000, 600)).into_drawing_area();
            draw(&root)?;
            root.present()?;
            Ok(())
        })();
        drawn.map_err(|e| FileError::new(path, Location::File, format!("cannot draw: {e}")))
    })
}

/// Every `step`-th used sample (keeps the scatter plots readable and small).
fn thinned(samples: &[Sample]) -> impl Iterator<Item = (usize, &Sample)> {
    let used = samples.iter().filter(|s| s.used).count();
    let step = (used / 4000).max(1);
    samples
        .iter()
        .enumerate()
        .filter(|(_, s)| s.used)
        .step_by(step)
}

/// Writes the three plots into `dir` (created if needed); returns their paths.
pub fn write(dir: &Path, id: &Identification) -> Result<Vec<PathBuf>, FileError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| FileError::new(dir, Location::File, format!("cannot create: {e}")))?;
    let paths = [
        dir.join("friction_vs_velocity.png"),
        dir.join("residual_vs_pressure.png"),
        dir.join("residual_autocorrelation.png"),
    ];
    atomic_png(&paths[0], |a| friction_vs_velocity(a, id))?;
    atomic_png(&paths[1], |a| residual_vs_pressure(a, id))?;
    atomic_png(&paths[2], |a| autocorrelation(a, id))?;
    Ok(paths.to_vec())
}

fn level_index(levels: &[f64], p: f64) -> usize {
    (0..levels.len())
        .min_by(|&a, &b| (levels[a] - p).abs().total_cmp(&(levels[b] - p).abs()))
        .unwrap_or(0)
}

fn friction_vs_velocity(area: &Area, id: &Identification) -> DrawResult {
    area.fill(&WHITE)?;
    let points: Vec<(usize, f64, f64)> = thinned(&id.samples)
        .map(|(_, s)| {
            (
                level_index(&id.pressure_levels, s.pressure),
                s.velocity * 1e3,
                s.friction,
            )
        })
        .collect();
    let x_range = padded_range(points.iter().map(|p| p.1));
    let y_range = padded_range(points.iter().map(|p| p.2));
    let effect = effects_name(&id.after);
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("Friction vs velocity: baseline (black) and extended ({effect}, colours)"),
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    chart
        .configure_mesh()
        .x_desc("velocity (mm/s)")
        .y_desc("friction F - pA (N)")
        .draw()?;
    let color = |i: usize| PALETTE[i % PALETTE.len()];
    chart.draw_series(
        points
            .iter()
            .map(|&(i, v, f)| Circle::new((v, f), 1, color(i).mix(0.35).filled())),
    )?;
    // Model curves against velocity at each level's mean pressure and the mid position.
    let grid: Vec<f64> = (0..=400)
        .map(|k| x_range.0 + (x_range.1 - x_range.0) * k as f64 / 400.0)
        .filter(|v| v.abs() * 1e-3 >= id.min_speed * 0.5)
        .collect();
    let curve = |model: &crate::identify::friction_rig::Fitted, p: f64| -> Vec<Vec<(f64, f64)>> {
        let value = |v: f64| {
            let sample = Sample {
                velocity: v * 1e-3,
                pressure: p,
                position: id.mid_position,
                ..id.samples[0]
            };
            (
                v,
                crate::identify::friction_rig::prediction(model, &sample, id.mid_position),
            )
        };
        // Draw the two branches separately (the law jumps at v = 0).
        let negative = grid
            .iter()
            .filter(|v| **v < 0.0)
            .map(|&v| value(v))
            .collect();
        let positive = grid
            .iter()
            .filter(|v| **v > 0.0)
            .map(|&v| value(v))
            .collect();
        vec![negative, positive]
    };
    for branch in curve(&id.baseline, 0.0) {
        chart.draw_series(LineSeries::new(branch, BLACK.stroke_width(3)))?;
    }
    for (i, &p) in id.pressure_levels.iter().enumerate() {
        let mut first = true;
        for branch in curve(&id.after, p) {
            let series = chart.draw_series(LineSeries::new(branch, color(i).stroke_width(2)))?;
            if first {
                series
                    .label(format!("{:.1} bar", p * 1e-5))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color(i).stroke_width(2))
                    });
                first = false;
            }
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

fn residual_vs_pressure(area: &Area, id: &Identification) -> DrawResult {
    area.fill(&WHITE)?;
    let panels = area.split_evenly((1, 2));
    let effect = effects_name(&id.after);
    for (panel, (title, residual)) in panels.iter().zip([
        ("baseline (Fig. 4 + Bv)".to_string(), &id.baseline.residual),
        (format!("extended ({effect})"), &id.after.residual),
    ]) {
        let points: Vec<(f64, f64, bool)> = thinned(&id.samples)
            .map(|(i, s)| (s.pressure * 1e-5, residual[i], s.velocity > 0.0))
            .collect();
        let x_range = padded_range(points.iter().map(|p| p.0));
        let y_range = padded_range(
            id.samples
                .iter()
                .zip(id.baseline.residual.iter())
                .filter(|(s, _)| s.used)
                .map(|(_, r)| *r),
        );
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("Residual: {title}"), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
        chart
            .configure_mesh()
            .x_desc("gauge pressure (bar)")
            .y_desc("measured - model (N)")
            .draw()?;
        for (up, color, label) in [(true, PALETTE[0], "v > 0"), (false, PALETTE[3], "v < 0")] {
            chart
                .draw_series(
                    points
                        .iter()
                        .filter(|p| p.2 == up)
                        .map(|&(p, r, _)| Circle::new((p, r), 1, color.mix(0.4).filled())),
                )?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}

fn autocorrelation(area: &Area, id: &Identification) -> DrawResult {
    area.fill(&WHITE)?;
    let column = crate::identify::friction_rig::COLUMN;
    let before = &id.report.baseline.residual_autocorrelation[column];
    let after = &id.report.after.residual_autocorrelation[column];
    let n = id.report.validation_samples;
    let band = residual::band_99(n);
    let lags = before.len().saturating_sub(1) as f64;
    let mut chart = ChartBuilder::on(area)
        .caption(
            "Validation residual autocorrelation, 99 % band +-2.576/sqrt(N)",
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..lags + 0.5, -1.05..1.05)?;
    chart
        .configure_mesh()
        .x_desc("lag (samples, 10 ms)")
        .y_desc("autocorrelation")
        .draw()?;
    let effect = effects_name(&id.after);
    for (values, color, label) in [
        (before, PALETTE[3], "baseline".to_string()),
        (after, PALETTE[0], format!("extended ({effect})")),
    ] {
        chart
            .draw_series(LineSeries::new(
                values.iter().enumerate().map(|(k, r)| (k as f64, *r)),
                color.stroke_width(2),
            ))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    for sign in [-1.0, 1.0] {
        chart.draw_series(LineSeries::new(
            [(-0.5, sign * band), (lags + 0.5, sign * band)],
            BLACK.stroke_width(1),
        ))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// The effects of a friction-rig model joined by "+", or "none".
fn effects_name(model: &crate::identify::friction_rig::Fitted) -> String {
    if model.effects.is_empty() {
        "none".to_string()
    } else {
        model
            .effects
            .iter()
            .map(|e| e.name())
            .collect::<Vec<_>>()
            .join(" + ")
    }
}
