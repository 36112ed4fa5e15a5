//! PNG plots with plotters: axes labelled with units, no Python needed.

use std::path::Path;

pub mod friction_rig;
pub mod search;
pub mod wrist_identification;

use plotters::prelude::*;

use crate::io::{FileError, Location};
use crate::simulation::Trajectory;

/// One curve: label, points, colour.
pub struct Series<'a> {
    pub label: &'a str,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
}

/// Colours for successive series.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// A plot that could not be drawn, as the error of its file.
pub(crate) fn plot_error(path: &Path, e: impl std::fmt::Display) -> FileError {
    FileError::new(path, Location::File, format!("cannot draw the plot: {e}"))
}

/// Range of the values with a small margin; never empty.
pub fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let margin = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-12)
    };
    (lo - margin, hi + margin)
}

/// Line plot of several series in one panel.
pub fn lines(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), FileError> {
    let root = BitMapBackend::new(path, (1000, 600)).into_drawing_area();
    draw_lines(&root, title, x_label, y_label, series).map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}

/// One panel of a figure: its title, axis labels and curves.
pub struct Panel<'a> {
    pub title: String,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub series: Vec<Series<'a>>,
}

/// A figure of `size` pixels with `panels` laid out in `(rows, columns)`, row by row.
pub fn panels(
    path: &Path,
    size: (u32, u32),
    layout: (usize, usize),
    panels: &[Panel],
) -> Result<(), FileError> {
    let root = BitMapBackend::new(path, size).into_drawing_area();
    for (area, p) in root.split_evenly(layout).iter().zip(panels) {
        draw_lines(area, &p.title, p.x_label, p.y_label, &p.series)
            .map_err(|e| plot_error(path, e))?;
    }
    root.present().map_err(|e| plot_error(path, e))
}

/// Draws series into an area (one panel).
pub fn draw_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let x_range = padded_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let y_range = padded_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()?;
    for s in series {
        let color = s.color;
        let drawn = chart.draw_series(LineSeries::new(
            s.points.iter().copied(),
            color.stroke_width(2),
        ))?;
        // A series without a label (the second line of a band) has no legend entry.
        if !s.label.is_empty() {
            drawn.label(s.label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
    }
    if series.len() > 1 {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}

/// Positions (mm) and chamber pressures (kPa) of both axes over time.
pub fn time_responses(path: &Path, trajectory: &Trajectory) -> Result<(), FileError> {
    let root = BitMapBackend::new(path, (1000, 800)).into_drawing_area();
    let panels = root.split_evenly((2, 1));
    let t = &trajectory.times;
    let curve =
        |label, axis, pick: fn(&crate::simulation::AxisOutputs) -> f64, scale: f64, color| Series {
            label,
            points: t
                .iter()
                .zip(trajectory.signal(axis, pick))
                .map(|(&t, v)| (t, v * scale))
                .collect(),
            color,
        };
    let positions = [
        curve("x", 0, |o| o.position, 1e3, PALETTE[0]),
        curve("y", 1, |o| o.position, 1e3, PALETTE[1]),
    ];
    let pressures = [
        curve("x.p1", 0, |o| o.p1, 1e-3, PALETTE[0]),
        curve("x.p2", 0, |o| o.p2, 1e-3, PALETTE[2]),
        curve("y.p1", 1, |o| o.p1, 1e-3, PALETTE[1]),
        curve("y.p2", 1, |o| o.p2, 1e-3, PALETTE[3]),
    ];
    draw_lines(
        &panels[0],
        "Piston positions",
        "time (s)",
        "position (mm)",
        &positions,
    )
    .map_err(|e| plot_error(path, e))?;
    draw_lines(
        &panels[1],
        "Chamber pressures (absolute)",
        "time (s)",
        "pressure (kPa)",
        &pressures,
    )
    .map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}

/// A table of counts as a heat map (e.g. a confusion matrix: rows the truth, columns the
/// answer), each cell shaded by its share of its row and labelled with its count.
pub fn count_table(
    path: &Path,
    title: &str,
    rows: &[&str],
    columns: &[&str],
    counts: &[Vec<usize>],
) -> Result<(), FileError> {
    let cell = 70i32;
    let (left, top) = (230i32, 200i32);
    let width = left + cell * columns.len() as i32 + 20;
    let height = top + cell * rows.len() as i32 + 20;
    let root = BitMapBackend::new(path, (width as u32, height as u32)).into_drawing_area();
    draw_count_table(&root, title, rows, columns, counts, (left, top, cell))
        .map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}

fn draw_count_table<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    rows: &[&str],
    columns: &[&str],
    counts: &[Vec<usize>],
    (left, top, cell): (i32, i32, i32),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let font = ("sans-serif", 16).into_font();
    area.draw(&Text::new(title, (10, 10), ("sans-serif", 22).into_font()))?;
    for (j, label) in columns.iter().enumerate() {
        let x = left + cell * j as i32 + cell / 2;
        let style = font.clone().transform(FontTransform::Rotate270);
        area.draw(&Text::new(*label, (x - 8, top - 8), style))?;
    }
    for (i, label) in rows.iter().enumerate() {
        let y = top + cell * i as i32;
        area.draw(&Text::new(*label, (10, y + cell / 2 - 8), font.clone()))?;
        let total: usize = counts[i].iter().sum();
        for (j, &n) in counts[i].iter().enumerate() {
            let x = left + cell * j as i32;
            let share = if total == 0 {
                0.0
            } else {
                n as f64 / total as f64
            };
            let shade = (255.0 * (1.0 - 0.8 * share)) as u8;
            area.draw(&Rectangle::new(
                [(x, y), (x + cell, y + cell)],
                RGBColor(shade, shade, 255).filled(),
            ))?;
            area.draw(&Rectangle::new([(x, y), (x + cell, y + cell)], BLACK))?;
            if n > 0 {
                let text = n.to_string();
                area.draw(&Text::new(
                    text,
                    (x + cell / 2 - 8, y + cell / 2 - 8),
                    font.clone(),
                ))?;
            }
        }
    }
    Ok(())
}
