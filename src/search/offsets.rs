//! Initial position errors e0 (the hole's unknown offset): random, uniform over a disc, or a
//! deterministic grid over the disc.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha12Rng;

use super::geometry::Point;

/// `n` offsets uniform over the disc of radius `radius` about 0, from a seeded ChaCha12
/// stream (the same seed gives the same offsets on every platform). Uniform in area: the
/// radius is `R sqrt(u)` (the area inside r grows as r^2) and the angle uniform.
pub fn uniform_on_disc(n: usize, radius: f64, seed: u64) -> Vec<Point> {
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let r = radius * rng.random::<f64>().sqrt();
            let angle = std::f64::consts::TAU * rng.random::<f64>();
            [r * angle.cos(), r * angle.sin()]
        })
        .collect()
}

/// The centres of the cells of a square grid with `per_radius` cells per radius that lie
/// inside the disc of radius `radius`: a deterministic, equal-area sample of the disc.
pub fn grid_on_disc(radius: f64, per_radius: usize) -> Vec<Point> {
    let h = radius / per_radius as f64;
    let n = 2 * per_radius;
    let mut points = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let p = [
                -radius + (i as f64 + 0.5) * h,
                -radius + (j as f64 + 0.5) * h,
            ];
            if p[0] * p[0] + p[1] * p[1] <= radius * radius {
                points.push(p);
            }
        }
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disc_samples_are_uniform_in_area() {
        let r = 2.0;
        let points = uniform_on_disc(40_000, r, 3);
        assert!(points.iter().all(|p| p[0].hypot(p[1]) <= r));
        // The inner disc of radius R/2 holds a quarter of the area.
        let inner = points
            .iter()
            .filter(|p| p[0].hypot(p[1]) <= r / 2.0)
            .count();
        let fraction = inner as f64 / points.len() as f64;
        assert!((fraction - 0.25).abs() < 0.01, "inner fraction {fraction}");
        // Each quadrant a quarter.
        let first = points.iter().filter(|p| p[0] > 0.0 && p[1] > 0.0).count();
        assert!((first as f64 / points.len() as f64 - 0.25).abs() < 0.01);
        assert_eq!(points, uniform_on_disc(40_000, r, 3), "seeded");
    }

    #[test]
    fn grid_fills_the_disc_area() {
        let points = grid_on_disc(1.0, 200);
        let area = points.len() as f64 * (1.0 / 200.0f64).powi(2);
        assert!((area - std::f64::consts::PI).abs() < 2e-3, "area {area}");
    }
}
