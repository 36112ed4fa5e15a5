//! The PNG plots of a wrist identification (feature `cli`): per measured column the
//! measured, baseline and extended predictions on the validation window, the residuals
//! before and after, and their autocorrelations; on a position-only axis, the chamber
//! pressures the state estimator finds with the identified model.

use std::path::{Path, PathBuf};

use crate::identify::residual;
use crate::identify::wrist::pipeline::Identification;
use crate::io::{FileError, Location};
use crate::plot::{lines, Series, PALETTE};

/// Writes the plots into `dir`: per measured position column, measured, baseline and
/// extended on the validation window; the residuals before and after; their
/// autocorrelations with the 99 % band.
pub fn write_plots(dir: &Path, id: &Identification) -> Result<Vec<PathBuf>, FileError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| FileError::new(dir, Location::File, format!("cannot create: {e}")))?;
    let mut paths = Vec::new();
    let after = id.after();
    let effect = id.effect().unwrap_or("none");
    let lags = residual::DEFAULT_LAGS;
    for (c, column) in id.columns.iter().enumerate() {
        let (scale, unit) = if column.ends_with("position") {
            (1e3, "mm")
        } else {
            (1e-3, "kPa")
        };
        let v = &id.baseline.validation;
        let a = &after.validation;
        let series = |p: &crate::identify::wrist::shooting::Prediction,
                      values: &[Vec<f64>]|
         -> Vec<(f64, f64)> {
            (0..p.samples.len())
                .map(|k| (id.times[p.samples[k]], values[c][k] * scale))
                .collect()
        };
        let measured_values: Vec<Vec<f64>> = v
            .predicted
            .iter()
            .zip(&v.residuals)
            .map(|(p, r)| p.iter().zip(r).map(|(p, r)| p - r).collect())
            .collect();
        let measured = series(v, &measured_values);
        let path = dir.join(format!("{column}_validation.png"));
        lines(
            &path,
            &format!("{column}: measured, baseline and extended ({effect}), validation window"),
            "time (s)",
            &format!("{column} ({unit})"),
            &[
                Series {
                    label: "measured",
                    points: measured,
                    color: PALETTE[0],
                },
                Series {
                    label: "baseline (calibrated)",
                    points: series(v, &v.predicted),
                    color: PALETTE[1],
                },
                Series {
                    label: "extended",
                    points: series(a, &a.predicted),
                    color: PALETTE[2],
                },
            ],
        )?;
        paths.push(path);
        let path = dir.join(format!("{column}_residual.png"));
        lines(
            &path,
            &format!("{column}: prediction residual before and after ({effect})"),
            "time (s)",
            &format!("residual ({unit})"),
            &[
                Series {
                    label: "baseline",
                    points: series(v, &v.residuals),
                    color: PALETTE[1],
                },
                Series {
                    label: "extended",
                    points: series(a, &a.residuals),
                    color: PALETTE[2],
                },
            ],
        )?;
        paths.push(path);
        let acf = |p: &crate::identify::wrist::shooting::Prediction| -> Vec<(f64, f64)> {
            residual::autocorrelation(&p.segments(c), lags)
                .into_iter()
                .enumerate()
                .map(|(k, r)| (k as f64, r))
                .collect()
        };
        let band = residual::band_99(v.samples.len());
        let path = dir.join(format!("{column}_autocorrelation.png"));
        lines(
            &path,
            &format!("{column}: residual autocorrelation, 99 % band +-{band:.3}"),
            "lag (samples)",
            "r_k",
            &[
                Series {
                    label: "baseline",
                    points: acf(v),
                    color: PALETTE[1],
                },
                Series {
                    label: "extended",
                    points: acf(a),
                    color: PALETTE[2],
                },
                Series {
                    label: "99 % band",
                    points: vec![(0.0, band), (lags as f64, band)],
                    color: PALETTE[3],
                },
                Series {
                    label: "",
                    points: vec![(0.0, -band), (lags as f64, -band)],
                    color: PALETTE[3],
                },
            ],
        )?;
        paths.push(path);
        let dt = crate::identify::wrist::output::sampling_interval(&id.times);
        let power = |p: &crate::identify::wrist::shooting::Prediction| -> Vec<(f64, f64)> {
            residual::periodogram(
                &p.residuals[c],
                dt,
                crate::identify::wrist::signals::SPECTRUM_BINS,
            )
        };
        let path = dir.join(format!("{column}_residual_spectrum.png"));
        lines(
            &path,
            &format!("{column}: fit-window residual spectrum before and after ({effect})"),
            "frequency (Hz)",
            &format!("power density ({}^2/Hz)", column_unit(column)),
            &[
                Series {
                    label: "baseline",
                    points: power(&id.baseline.fit),
                    color: PALETTE[1],
                },
                Series {
                    label: "extended",
                    points: power(&after.fit),
                    color: PALETTE[2],
                },
            ],
        )?;
        paths.push(path);
    }
    Ok(paths)
}

/// Seconds at the end of the record the estimated pressures are shown over.
const SHOWN: f64 = 0.5;

/// Writes `{axis}.pressures_estimated.png` into `dir` for every axis of `estimates`: the
/// chamber pressures estimated from the position alone (`observed_pressures` with the
/// Kalman filter and the identified model) over the record's last [`SHOWN`] seconds, with
/// their two-standard-deviation band.
pub fn write_estimated_pressures(
    dir: &Path,
    times: &[f64],
    estimates: &[crate::identify::wrist::shooting::ObservedPressures],
    effect: &str,
) -> Result<Vec<PathBuf>, FileError> {
    let mut paths = Vec::new();
    for e in estimates {
        let axis = crate::variables::AXIS_NAMES[e.axis];
        // The last half second: some carrier periods, each switching readable.
        let from = times.last().map_or(0.0, |t| t - SHOWN);
        let curve = |values: &[f64], sigmas: f64, chamber: usize| -> Vec<(f64, f64)> {
            times
                .iter()
                .zip(values)
                .zip(&e.sigma)
                .filter(|((&t, v), s)| t >= from && v.is_finite() && s[chamber].is_finite())
                .map(|((&t, &v), s)| (t, 1e-3 * (v + sigmas * s[chamber])))
                .collect()
        };
        let mut bands = Vec::new();
        let mut means = Vec::new();
        for (chamber, (name, values)) in [("p1", &e.p1), ("p2", &e.p2)].into_iter().enumerate() {
            means.push(Series {
                label: name,
                points: curve(values, 0.0, chamber),
                color: PALETTE[chamber],
            });
            for (label, k) in [("+-2 sigma", 2.0), ("", -2.0)] {
                bands.push(Series {
                    label: if chamber == 0 { label } else { "" },
                    points: curve(values, k, chamber),
                    color: PALETTE[5],
                });
            }
        }
        // The means over their bands.
        let series: Vec<Series> = bands.into_iter().chain(means).collect();
        let path = dir.join(format!("{axis}.pressures_estimated.png"));
        lines(
            &path,
            &format!(
                "{axis}: chamber pressures estimated from the position (Kalman filter, {effect})"
            ),
            "time (s)",
            "pressure (kPa, absolute)",
            &series,
        )?;
        paths.push(path);
    }
    Ok(paths)
}

/// The SI unit of a measured column.
fn column_unit(column: &str) -> &'static str {
    if column.ends_with("position") {
        "m"
    } else {
        "Pa"
    }
}
