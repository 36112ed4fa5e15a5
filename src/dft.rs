//! The project's one discrete Fourier transform: a real signal's DFT at the frequencies
//! `k / (L dt)`, `k = 0 ..= L / 2`, for any record length `n` and any grid of `L` points per
//! sampling frequency, by a real FFT (`realfft`) of length `L`.
//!
//! `exp(-2 pi i k j / L)` has period `L` in the sample index `j`, so the DFT of the signal at
//! those frequencies equals the FFT of the signal folded modulo `L` (`x_j + x_{j+L} + ...`;
//! a signal shorter than `L` is zero-padded): exact, and `O(n + L log L)` where a direct DFT
//! at the same frequencies costs `O(n L)`.

use realfft::num_complex::Complex;
use realfft::RealFftPlanner;

/// The DFT `sum_j x_j exp(-2 pi i k j / period)` of `signal` at `k = 0 ..= period / 2`.
/// `period` must be at least 2.
pub fn on_grid(signal: &[f64], period: usize) -> Vec<Complex<f64>> {
    assert!(
        period >= 2,
        "a DFT grid of {period} points per sampling frequency"
    );
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(period);
    let mut folded = fft.make_input_vec();
    for (j, x) in signal.iter().enumerate() {
        folded[j % period] += x;
    }
    let mut spectrum = fft.make_output_vec();
    fft.process(&mut folded, &mut spectrum)
        .expect("buffers made by the plan itself");
    spectrum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The direct sum, the definition the folded FFT must reproduce.
    fn direct(signal: &[f64], period: usize, k: usize) -> Complex<f64> {
        signal
            .iter()
            .enumerate()
            .map(|(j, &x)| {
                let phase = -std::f64::consts::TAU * (k * j) as f64 / period as f64;
                Complex::from_polar(x, phase)
            })
            .sum()
    }

    #[test]
    fn folding_gives_the_direct_dft_for_signals_longer_and_shorter_than_the_grid() {
        let signal: Vec<f64> = (0..1003).map(|j| ((j * j) % 17) as f64 - 8.0).collect();
        for (n, period) in [(1003, 64), (1003, 2000), (40, 40), (7, 2)] {
            let s = &signal[..n];
            let fast = on_grid(s, period);
            assert_eq!(fast.len(), period / 2 + 1);
            for (k, value) in fast.iter().enumerate() {
                let d = direct(s, period, k);
                assert!(
                    (value - d).norm() < 1e-9 * (1.0 + d.norm()),
                    "n {n}, L {period}, k {k}"
                );
            }
        }
    }
}
