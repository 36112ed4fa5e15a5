//! The signals a baseline residual is compared with (issue 4 step 3): per measured axis the
//! inputs (reference, load), the measured velocity, the reconstructed valve states and the
//! PWM duty, and the residual's own spectrum.
//!
//! A missing effect leaves its trace in what it depends on: a leak follows the pressure
//! difference, a line or a valve lag the valve switching, friction the velocity, a load the
//! reference; a line in the residual's spectrum at the carrier frequency points at the
//! switching, a low-frequency one at the slow dynamics (supply, heat). The report lists the
//! correlations and the strongest spectral lines; the candidates are ranked by the score
//! test of `pipeline/rank.rs`, which asks the same question of each candidate's own sensitivity.

use super::smoothing::local_quadratic;
use super::valves::reconstruct;
use crate::identify::residual;
use crate::io::data::Record;
use crate::model::WristParams;
use crate::variables::AXIS_NAMES;

/// Each signal by name (`x.ref`, `x.load`, `x.velocity`, `x.valve1`, `x.valve2`, `x.duty`),
/// on the joined sample numbering of the records (`records.rs`), for every axis whose
/// position the first record measures.
pub fn of_records(
    records: &[(&Record, WristParams)],
    half_window: usize,
    comparator_grid: f64,
) -> Vec<(String, Vec<f64>)> {
    let Some((first, _)) = records.first() else {
        return Vec::new();
    };
    let axes: Vec<usize> = (0..2)
        .filter(|&i| first.column(&position_column(i)).is_some())
        .collect();
    let mut out: Vec<(String, Vec<f64>)> = Vec::new();
    for (record, params) in records {
        let mut own = Vec::new();
        for &i in &axes {
            own.extend(axis_signals(
                record,
                params,
                i,
                half_window,
                comparator_grid,
            ));
        }
        if out.is_empty() {
            out = own;
        } else {
            for ((_, all), (_, more)) in out.iter_mut().zip(own) {
                all.extend(more);
            }
        }
    }
    out
}

fn position_column(axis: usize) -> String {
    format!("{}.position", AXIS_NAMES[axis])
}

/// The signals of axis `i` of one record (empty if the record lacks its position).
fn axis_signals(
    record: &Record,
    params: &WristParams,
    i: usize,
    half_window: usize,
    comparator_grid: f64,
) -> Vec<(String, Vec<f64>)> {
    let prefix = AXIS_NAMES[i];
    let Some(position) = record.column(&position_column(i)) else {
        return Vec::new();
    };
    let times = &record.times;
    let reference: Vec<f64> = record.inputs.iter().map(|u| u.axes[i].reference).collect();
    let load: Vec<f64> = record.inputs.iter().map(|u| u.axes[i].load).collect();
    let velocity: Vec<f64> = local_quadratic(times, position, half_window)
        .iter()
        .map(|l| l.rate)
        .collect();
    let track = reconstruct(times, &reference, position, params.axis(i), comparator_grid);
    let valve = |side: usize| -> Vec<f64> {
        track
            .open
            .iter()
            .map(|o| if o[side] { 1.0 } else { 0.0 })
            .collect()
    };
    let valve1 = valve(0);
    let duty = carrier_average(times, &valve1, params.axis(i).carrier_frequency);
    vec![
        (format!("{prefix}.ref"), reference),
        (format!("{prefix}.load"), load),
        (format!("{prefix}.velocity"), velocity),
        (format!("{prefix}.valve1"), valve1),
        (format!("{prefix}.valve2"), valve(1)),
        (format!("{prefix}.duty"), duty),
    ]
}

/// The PWM duty: the share of valve 1's open time over the carrier period centred on each
/// sample (eq. 2 makes it the comparator's duty cycle).
fn carrier_average(times: &[f64], open: &[f64], carrier_frequency: f64) -> Vec<f64> {
    let half = 0.5 / carrier_frequency;
    let (mut lo, mut hi, mut sum) = (0, 0, 0.0);
    times
        .iter()
        .map(|&t| {
            while hi < times.len() && times[hi] <= t + half {
                sum += open[hi];
                hi += 1;
            }
            while times[lo] < t - half {
                sum -= open[lo];
                lo += 1;
            }
            sum / (hi - lo) as f64
        })
        .collect()
}

/// One line of a residual's spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Hz.
    pub frequency: f64,
    /// Share of the residual's power in this bin.
    pub share: f64,
}

/// The `count` strongest local maxima of the periodogram of `residual` (sampled every
/// `dt`; restart samples left out of a prediction are few, and the samples are taken as
/// uniformly spaced), strongest first.
pub fn strongest_lines(residual: &[f64], dt: f64, count: usize) -> Vec<Line> {
    let spectrum = residual::periodogram(residual, dt, SPECTRUM_BINS);
    let total: f64 = spectrum.iter().map(|p| p.1).sum();
    if total <= 0.0 {
        return Vec::new();
    }
    let mut peaks: Vec<Line> = (1..spectrum.len().saturating_sub(1))
        .filter(|&b| spectrum[b].1 >= spectrum[b - 1].1 && spectrum[b].1 > spectrum[b + 1].1)
        .map(|b| Line {
            frequency: spectrum[b].0,
            share: spectrum[b].1 / total,
        })
        .collect();
    peaks.sort_by(|a, b| b.share.total_cmp(&a.share));
    peaks.truncate(count);
    peaks
}

/// Frequency bins from 0 to Nyquist: ~0.2 Hz apart at the paper's 3 ms sampling, enough to
/// tell the carrier (14-16 Hz) from its neighbours.
pub const SPECTRUM_BINS: usize = 801;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_strongest_line_of_a_sine_in_noise_is_its_frequency() {
        let dt = 3e-3;
        let r: Vec<f64> = (0..1000)
            .map(|k| {
                let t = k as f64 * dt;
                (2.0 * std::f64::consts::PI * 14.0 * t).sin() + 0.1 * ((k * 7919) % 13) as f64
            })
            .collect();
        let lines = strongest_lines(&r, dt, 3);
        assert!((lines[0].frequency - 14.0).abs() < 0.3, "{lines:?}");
        assert!(lines[0].share > 0.3, "{lines:?}");
    }

    #[test]
    fn the_duty_of_a_valve_open_a_quarter_of_each_period_is_a_quarter() {
        let dt = 1e-3;
        let f = 10.0;
        let times: Vec<f64> = (0..2000).map(|k| k as f64 * dt).collect();
        let open: Vec<f64> = times
            .iter()
            .map(|t| if (t * f).fract() < 0.25 { 1.0 } else { 0.0 })
            .collect();
        let duty = carrier_average(&times, &open, f);
        for d in &duty[200..1800] {
            assert!((d - 0.25).abs() < 0.02, "{d}");
        }
    }
}
