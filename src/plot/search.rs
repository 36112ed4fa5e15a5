//! PNG plots of a search: the x-y path with found and missed holes, the coverage map, and
//! the design heat map. Lengths in mm, times in s.

use std::path::Path;

use plotters::prelude::*;

use crate::io::FileError;
use crate::plot::{padded_range, plot_error, PALETTE};
use crate::search::design::Candidate;
use crate::search::{CoverageMap, Point, SampledPath};

/// A colour for `s` in [0, 1] (dark blue -> green -> yellow, after viridis).
pub fn colour(s: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = s.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let w = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + w * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Most holes drawn on the trajectory plot (the first ones; more only hide the path).
const MAX_HOLES_DRAWN: usize = 3000;

/// The wrist's x-y path (wrist frame) and the holes of the offsets, at -e0 (see the module
/// docs of `search`), green when found and red when missed.
pub fn trajectory(
    file: &Path,
    path: &SampledPath,
    offsets: &[Point],
    times: &[Option<f64>],
    title: &str,
) -> Result<(), FileError> {
    let root = BitMapBackend::new(file, (900, 900)).into_drawing_area();
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let mm = |p: &Point| (p[0] * 1e3, p[1] * 1e3);
        let holes: Vec<(f64, f64)> = offsets
            .iter()
            .take(MAX_HOLES_DRAWN)
            .map(|e| mm(&[-e[0], -e[1]]))
            .collect();
        let all = path.points.iter().map(mm).chain(holes.iter().copied());
        let (xs, ys): (Vec<f64>, Vec<f64>) = all.unzip();
        let (x0, x1) = padded_range(xs.iter().copied());
        let (y0, y1) = padded_range(ys.iter().copied());
        // Equal scales on both axes.
        let half = 0.5 * (x1 - x0).max(y1 - y0);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)?;
        chart
            .configure_mesh()
            .x_desc("x (mm)")
            .y_desc("y (mm)")
            .draw()?;
        chart
            .draw_series(LineSeries::new(
                path.points.iter().map(mm),
                PALETTE[0].mix(0.6).stroke_width(1),
            ))?
            .label("wrist path p(t)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], PALETTE[0]));
        let found = RGBColor(44, 160, 44);
        let missed = RGBColor(214, 39, 40);
        for (want, colour, label) in [(true, found, "hole found"), (false, missed, "hole missed")] {
            chart
                .draw_series(
                    holes
                        .iter()
                        .zip(times)
                        .filter(|(_, t)| t.is_some() == want)
                        .map(|(&p, _)| Circle::new(p, 2, colour.filled())),
                )?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| plot_error(file, e))
}

/// The coverage map over the offsets e0: each grid cell coloured by its time-to-find
/// (light grey: not found within the duration).
pub fn coverage(
    file: &Path,
    map: &CoverageMap,
    duration: f64,
    title: &str,
) -> Result<(), FileError> {
    let root = BitMapBackend::new(file, (1000, 880)).into_drawing_area();
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let (main, bar) = root.split_horizontally(880);
        let r = map.error_radius * 1e3;
        let h = r / map.per_radius as f64;
        let mut chart = ChartBuilder::on(&main)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(-r..r, -r..r)?;
        chart
            .configure_mesh()
            .x_desc("offset e0, x (mm)")
            .y_desc("offset e0, y (mm)")
            .draw()?;
        let grey = RGBColor(225, 225, 225);
        let hi = coverage_scale(&map.times, duration);
        chart.draw_series(map.offsets.iter().zip(&map.times).map(|(e, t)| {
            let (x, y) = (e[0] * 1e3, e[1] * 1e3);
            let fill = match t {
                Some(t) => colour(t / hi),
                None => grey,
            };
            Rectangle::new(
                [(x - 0.5 * h, y - 0.5 * h), (x + 0.5 * h, y + 0.5 * h)],
                fill.filled(),
            )
        }))?;
        // The legend entry for the grey cells (an empty series carries it).
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label(format!("not found within {duration} s"))
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 12, y + 6)], grey.filled()));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        colour_bar(&bar, 0.0, hi, "time to find (s)")?;
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| plot_error(file, e))
}

/// The top of the coverage map's colour scale: the longest time-to-find among the cells
/// found (so the colours spread over the times that occur, not over a duration most cells
/// never need), or the duration when none is found.
pub fn coverage_scale(times: &[Option<f64>], duration: f64) -> f64 {
    let longest = times.iter().flatten().copied().fold(0.0, f64::max);
    if longest > 0.0 {
        longest
    } else {
        duration
    }
}

/// A vertical colour bar from `lo` to `hi`.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    lo: f64,
    hi: f64,
    label: &str,
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin_top(45)
        .margin_bottom(57)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .y_desc(label)
        .y_label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .draw()?;
    let n = 100;
    chart.draw_series((0..n).map(|i| {
        let (a, b) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
            colour(a).filled(),
        )
    }))?;
    Ok(())
}

/// Edges of the cell of grid value `x` among the sorted values `v` (midpoints between
/// neighbours).
fn cell_edges(v: &[f64], x: f64) -> (f64, f64) {
    let i = v.iter().position(|&a| a == x).expect("a grid value");
    let left = if i > 0 {
        x - v[i - 1]
    } else if v.len() > 1 {
        v[1] - v[0]
    } else {
        1.0
    };
    let right = if i + 1 < v.len() { v[i + 1] - x } else { left };
    (x - 0.5 * left, x + 0.5 * right)
}

/// One heat-map panel over the (fx, fy) grid with its colour bar; `value` None is grey.
#[allow(clippy::too_many_arguments)]
fn heat_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    fx: &[f64],
    fy: &[f64],
    value: &dyn Fn(f64, f64) -> Option<f64>,
    (lo, hi): (f64, f64),
    title: &str,
    bar_label: &str,
    best: Option<(f64, f64)>,
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let (main, bar) = area.split_horizontally(area.dim_in_pixel().0 as i32 - 110);
    let (x0, x1) = (cell_edges(fx, fx[0]).0, cell_edges(fx, fx[fx.len() - 1]).1);
    let (y0, y1) = (cell_edges(fy, fy[0]).0, cell_edges(fy, fy[fy.len() - 1]).1);
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x carrier frequency fx (Hz)")
        .y_desc("y carrier frequency fy (Hz)")
        .draw()?;
    let grey = RGBColor(200, 200, 200);
    let mut cells = Vec::new();
    for &x in fx {
        for &y in fy {
            let ((a, b), (c, d)) = (cell_edges(fx, x), cell_edges(fy, y));
            let fill = value(x, y).map_or(grey, |v| colour((v - lo) / (hi - lo)));
            cells.push(Rectangle::new([(a, c), (b, d)], fill.filled()));
        }
    }
    chart.draw_series(cells)?;
    if let Some((x, y)) = best {
        let ((a, b), (c, d)) = (cell_edges(fx, x), cell_edges(fy, y));
        chart.draw_series([Rectangle::new([(a, c), (b, d)], RED.stroke_width(3))])?;
    }
    colour_bar(&bar, lo, hi, bar_label)
}

/// Two heat maps over (fx, fy): the p90 time-to-find (grey: not reached) and the
/// probability of finding the hole within the duration, each the best over the orifice
/// areas at that frequency pair; the best candidate outlined in red.
pub fn design_heat_map(
    file: &Path,
    candidates: &[Candidate],
    best: Option<&Candidate>,
    title: &str,
) -> Result<(), FileError> {
    let root = BitMapBackend::new(file, (1800, 820)).into_drawing_area();
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let root = root.titled(title, ("sans-serif", 22))?;
        let panels = root.split_evenly((1, 2));
        let sorted = |pick: fn(&Candidate) -> f64| {
            let mut v: Vec<f64> = candidates.iter().map(pick).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        };
        let (fx, fy) = (sorted(|c| c.fx), sorted(|c| c.fy));
        let at = |x: f64, y: f64| candidates.iter().filter(move |c| c.fx == x && c.fy == y);
        let p90 = |x: f64, y: f64| {
            at(x, y)
                .filter_map(|c| c.summary.p90_time_s)
                .reduce(f64::min)
        };
        let probability = |x: f64, y: f64| at(x, y).map(|c| c.summary.probability).reduce(f64::max);
        let reached: Vec<f64> = candidates
            .iter()
            .filter_map(|c| c.summary.p90_time_s)
            .collect();
        let lo = reached.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = reached.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let range = if lo.is_finite() {
            (lo, hi.max(lo * 1.0001 + 1e-9))
        } else {
            (0.0, 1.0)
        };
        let best = best.map(|b| (b.fx, b.fy));
        heat_panel(
            &panels[0],
            &fx,
            &fy,
            &p90,
            range,
            "p90 time to find (grey: fewer than 90 % found)",
            "p90 time to find (s)",
            best,
        )?;
        heat_panel(
            &panels[1],
            &fx,
            &fy,
            &probability,
            (0.0, 1.0),
            "probability of finding the hole",
            "probability",
            best,
        )?;
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| plot_error(file, e))
}

#[cfg(test)]
mod tests {
    use super::coverage_scale;

    #[test]
    fn the_coverage_colours_span_the_times_that_occur() {
        assert_eq!(coverage_scale(&[Some(0.2), None, Some(0.7)], 5.0), 0.7);
        assert_eq!(coverage_scale(&[None, None], 5.0), 5.0);
        assert_eq!(coverage_scale(&[Some(0.0)], 5.0), 5.0);
    }
}
