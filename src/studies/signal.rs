//! Signal analysis for the studies: vibration magnitude, dominant frequency, area coverage.

/// Mean peak-to-peak excursion per carrier period of `values` sampled at `times`, over the
/// whole periods that start at or after `from` (s). The vibration magnitude of Fig. 6:
/// per-period, so a slow drift of the mean does not inflate it.
pub fn peak_to_peak_per_period(times: &[f64], values: &[f64], from: f64, period: f64) -> f64 {
    let end = *times.last().unwrap_or(&0.0);
    let periods = ((end - from) / period).floor() as usize;
    if periods == 0 {
        return f64::NAN;
    }
    let total: f64 = (0..periods)
        .map(|k| {
            let (a, b) = (from + k as f64 * period, from + (k + 1) as f64 * period);
            let window = times
                .iter()
                .zip(values)
                .filter(|(&t, _)| t >= a && t < b)
                .map(|(_, &v)| v);
            let (lo, hi) = window.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
            hi - lo
        })
        .sum();
    total / periods as f64
}

/// Frequency (Hz) of the largest line of the amplitude spectrum (mean removed, Hann window,
/// `dft.rs`) of `values`, sampled every `dt`, between `f_min` and `f_max`, on the grid of
/// `resolution` Hz from 0 (rounded to `1 / (L dt)` with a whole number `L` of points).
pub fn dominant_frequency(values: &[f64], dt: f64, f_min: f64, f_max: f64, resolution: f64) -> f64 {
    let n = values.len();
    if n < 2 {
        return f_min;
    }
    let period = ((1.0 / (resolution * dt)).round() as usize).max(2);
    let spacing = 1.0 / (period as f64 * dt);
    let mean = values.iter().sum::<f64>() / n as f64;
    let windowed: Vec<f64> = values
        .iter()
        .enumerate()
        .map(|(k, &v)| {
            let hann = 0.5 - 0.5 * (std::f64::consts::TAU * k as f64 / (n as f64 - 1.0)).cos();
            hann * (v - mean)
        })
        .collect();
    let spectrum = crate::dft::on_grid(&windowed, period);
    let lowest = (f_min / spacing - 1e-9).ceil() as usize;
    let highest = ((f_max / spacing + 1e-9).floor() as usize).min(spectrum.len() - 1);
    (lowest..=highest)
        .max_by(|&a, &b| spectrum[a].norm().total_cmp(&spectrum[b].norm()))
        .map_or(f_min, |k| k as f64 * spacing)
}

/// Fraction of the cells of an `n` x `n` grid over the bounding box of the path that the
/// path passes through (segments between samples walked in steps shorter than a cell).
pub fn bounding_box_coverage(xs: &[f64], ys: &[f64], n: usize) -> f64 {
    let range = |v: &[f64]| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &a| {
                (lo.min(a), hi.max(a))
            })
    };
    let ((x0, x1), (y0, y1)) = (range(xs), range(ys));
    let (wx, wy) = ((x1 - x0).max(1e-15), (y1 - y0).max(1e-15));
    let cell = |v: f64, lo: f64, w: f64| (((v - lo) / w * n as f64) as usize).min(n - 1);
    let mut visited = vec![false; n * n];
    for i in 1..xs.len() {
        let (dx, dy) = ((xs[i] - xs[i - 1]) / wx, (ys[i] - ys[i - 1]) / wy);
        let pieces = ((dx.abs().max(dy.abs()) * n as f64 * 4.0).ceil() as usize).max(1);
        for p in 0..=pieces {
            let s = p as f64 / pieces as f64;
            let x = xs[i - 1] + s * (xs[i] - xs[i - 1]);
            let y = ys[i - 1] + s * (ys[i] - ys[i - 1]);
            visited[cell(y, y0, wy) * n + cell(x, x0, wx)] = true;
        }
    }
    visited.iter().filter(|&&v| v).count() as f64 / (n * n) as f64
}
