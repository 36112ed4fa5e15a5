//! Time-to-find geometry: the first time a sampled x-y path comes within a radius of a point.
//!
//! The path between two samples is the straight segment between them, traversed at constant
//! speed (linear interpolation in time), so the first hit on a segment is the smaller root of
//! a quadratic. Many query points are answered against one path with a uniform grid over the
//! plane: each cell lists, in time order, every segment whose bounding box grown by the radius
//! touches the cell. Every segment that can reach a point is in that point's cell, so the
//! first segment of the list that hits is the first hit of the whole path, and most queries
//! stop after a few segments. Building the grid is linear in the path; a query costs the
//! segments of its cell up to the first hit, not the whole path.

use rayon::prelude::*;

/// A point or a vector in the plane, m.
pub type Point = [f64; 2];

/// A path sampled at increasing times: the wrist's (x, y) position, m.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SampledPath {
    pub times: Vec<f64>,
    pub points: Vec<Point>,
}

impl SampledPath {
    /// `times` non-decreasing, one point per time.
    pub fn new(times: Vec<f64>, points: Vec<Point>) -> Self {
        assert_eq!(times.len(), points.len(), "one point per time");
        assert!(
            times.windows(2).all(|w| w[1] >= w[0]),
            "path times must not decrease"
        );
        Self { times, points }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The part of the path with `t0 <= t <= t1` (samples only, no interpolation).
    pub fn window(&self, t0: f64, t1: f64) -> SampledPath {
        let (times, points) = self
            .times
            .iter()
            .zip(&self.points)
            .filter(|(&t, _)| t >= t0 && t <= t1)
            .map(|(&t, &p)| (t, p))
            .unzip();
        SampledPath { times, points }
    }
}

fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// First parameter `s` in [0, 1] at which `a + s (b - a)` is within `radius` of `q`, if any.
pub fn segment_first_hit(a: Point, b: Point, q: Point, radius: f64) -> Option<f64> {
    let r = sub(a, q);
    let c = dot(r, r) - radius * radius;
    if c <= 0.0 {
        return Some(0.0);
    }
    let d = sub(b, a);
    let aa = dot(d, d);
    let half_b = dot(r, d);
    // Starting outside the circle and not approaching its centre: the distance only grows.
    if aa == 0.0 || half_b >= 0.0 {
        return None;
    }
    let discriminant = half_b * half_b - aa * c;
    if discriminant < 0.0 {
        return None;
    }
    // Smaller root of aa s^2 + 2 half_b s + c = 0, in the form that does not cancel.
    let s = c / (-half_b + discriminant.sqrt());
    (s <= 1.0).then_some(s)
}

/// First time at which `path` comes within `radius` of `q`, by scanning every segment. The
/// reference the grid is tested against; use [`HitIndex`] for many points.
pub fn first_hit_brute_force(path: &SampledPath, q: Point, radius: f64) -> Option<f64> {
    match path.points.len() {
        0 => None,
        1 => {
            let r = sub(path.points[0], q);
            (dot(r, r) <= radius * radius).then_some(path.times[0])
        }
        _ => (0..path.points.len() - 1).find_map(|k| segment_time(path, k, q, radius)),
    }
}

/// First hit time on segment `k` of `path`.
#[inline]
fn segment_time(path: &SampledPath, k: usize, q: Point, radius: f64) -> Option<f64> {
    let s = segment_first_hit(path.points[k], path.points[k + 1], q, radius)?;
    let (t0, t1) = (path.times[k], path.times[k + 1]);
    Some(t0 + s * (t1 - t0))
}

/// Most cells the grid may have: bounds memory for a tiny radius on a long path.
const MAX_CELLS: usize = 1 << 22;

/// A uniform grid of a path's segments for first-hit queries at one radius.
#[derive(Debug, Clone)]
pub struct HitIndex<'a> {
    path: &'a SampledPath,
    radius: f64,
    origin: Point,
    cell: f64,
    columns: usize,
    rows: usize,
    /// Compressed rows: the segments of cell `i` are `segments[starts[i]..starts[i + 1]]`,
    /// in increasing order (time order).
    starts: Vec<u32>,
    segments: Vec<u32>,
}

impl<'a> HitIndex<'a> {
    /// Builds the grid of `path` for hits within `radius` (> 0 or 0).
    pub fn new(path: &'a SampledPath, radius: f64) -> Self {
        assert!(radius >= 0.0 && radius.is_finite(), "radius must be >= 0");
        assert!(
            path.points.len() < u32::MAX as usize,
            "path too long for the grid"
        );
        let (lo, hi) = bounds(&path.points, radius);
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
        // A cell about as large as a segment's reach: each segment lands in a few cells and a
        // cell holds few segments per pass of the path over it.
        let segments = path.points.len().saturating_sub(1);
        let mean_length = if segments > 0 {
            path.points
                .windows(2)
                .map(|w| dot(sub(w[1], w[0]), sub(w[1], w[0])).sqrt())
                .sum::<f64>()
                / segments as f64
        } else {
            0.0
        };
        let mut cell = (2.0 * radius).max(mean_length).max(extent / 2048.0);
        let cells_for = |cell: f64| {
            let n = |k: usize| ((hi[k] - lo[k]) / cell).floor() as usize + 1;
            (n(0), n(1))
        };
        while {
            let (c, r) = cells_for(cell);
            c.saturating_mul(r) > MAX_CELLS
        } {
            cell *= 2.0;
        }
        let (columns, rows) = cells_for(cell);
        let mut index = Self {
            path,
            radius,
            origin: lo,
            cell,
            columns,
            rows,
            starts: vec![0; columns * rows + 1],
            segments: Vec::new(),
        };
        index.fill();
        index
    }

    /// Counting pass, prefix sums, then a filling pass in segment order (so each cell's list
    /// comes out sorted by time without sorting).
    fn fill(&mut self) {
        let n = self.path.points.len();
        let mut counts = vec![0u32; self.columns * self.rows];
        for k in 0..n.saturating_sub(1) {
            self.for_cells_of(k, |i| counts[i] += 1);
        }
        let mut total = 0u32;
        for (i, &c) in counts.iter().enumerate() {
            self.starts[i] = total;
            total += c;
        }
        self.starts[counts.len()] = total;
        let mut cursor: Vec<u32> = self.starts[..counts.len()].to_vec();
        let mut segments = vec![0u32; total as usize];
        for k in 0..n.saturating_sub(1) {
            self.for_cells_of(k, |i| {
                segments[cursor[i] as usize] = k as u32;
                cursor[i] += 1;
            });
        }
        self.segments = segments;
    }

    /// Calls `f` with every cell touched by segment `k`'s bounding box grown by the radius.
    fn for_cells_of(&self, k: usize, mut f: impl FnMut(usize)) {
        let (a, b) = (self.path.points[k], self.path.points[k + 1]);
        let lo = [a[0].min(b[0]) - self.radius, a[1].min(b[1]) - self.radius];
        let hi = [a[0].max(b[0]) + self.radius, a[1].max(b[1]) + self.radius];
        let (c0, r0) = self.cell_of(lo);
        let (c1, r1) = self.cell_of(hi);
        for r in r0..=r1 {
            for c in c0..=c1 {
                f(r * self.columns + c);
            }
        }
    }

    /// Cell of a point inside the grid's bounds (clamped at the edges).
    fn cell_of(&self, p: Point) -> (usize, usize) {
        let at = |k: usize, n: usize| {
            (((p[k] - self.origin[k]) / self.cell).floor().max(0.0) as usize).min(n - 1)
        };
        (at(0, self.columns), at(1, self.rows))
    }

    /// First time the path comes within the radius of `q`, or `None`.
    pub fn first_hit(&self, q: Point) -> Option<f64> {
        let points = &self.path.points;
        if points.len() == 1 {
            return first_hit_brute_force(self.path, q, self.radius);
        }
        let local = sub(q, self.origin);
        let width = [
            self.columns as f64 * self.cell,
            self.rows as f64 * self.cell,
        ];
        if !(local[0] >= 0.0 && local[1] >= 0.0 && local[0] < width[0] && local[1] < width[1]) {
            return None;
        }
        let (c, r) = self.cell_of(q);
        let i = r * self.columns + c;
        let (start, end) = (self.starts[i] as usize, self.starts[i + 1] as usize);
        self.segments[start..end]
            .iter()
            .find_map(|&k| segment_time(self.path, k as usize, q, self.radius))
    }

    /// First hit times of many points, in parallel, in the order given.
    pub fn first_hits(&self, queries: &[Point]) -> Vec<Option<f64>> {
        queries
            .par_iter()
            .with_min_len(1024)
            .map(|&q| self.first_hit(q))
            .collect()
    }
}

/// Bounding box of `points` grown by `margin`.
fn bounds(points: &[Point], margin: f64) -> (Point, Point) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if points.is_empty() {
        return ([0.0; 2], [0.0; 2]);
    }
    (
        [lo[0] - margin, lo[1] - margin],
        [hi[0] + margin, hi[1] + margin],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Dense sampling of the segment: the first sampled parameter within the radius.
    fn sampled_first_hit(a: Point, b: Point, q: Point, radius: f64) -> Option<f64> {
        let n = 200_000;
        (0..=n).map(|i| i as f64 / n as f64).find(|&s| {
            let p = [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
            let r = sub(p, q);
            dot(r, r) <= radius * radius
        })
    }

    #[test]
    fn segment_hit_matches_dense_sampling_on_random_cases() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut hits = 0;
        for _ in 0..300 {
            let mut p = || [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
            let (a, b, q) = (p(), p(), p());
            let radius = rng.random_range(0.05..0.6);
            let exact = segment_first_hit(a, b, q, radius);
            let sampled = sampled_first_hit(a, b, q, radius);
            match (exact, sampled) {
                (Some(s), Some(t)) => {
                    hits += 1;
                    assert!(s <= t + 1e-12, "exact {s} after the sampled hit {t}");
                    assert!(t - s <= 1e-5, "exact {s}, sampled {t}");
                }
                // A tangent graze can fall between samples; then the exact hit is a touch.
                (Some(s), None) => {
                    let p = [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
                    let d = dot(sub(p, q), sub(p, q)).sqrt();
                    assert!((d - radius).abs() < 1e-6, "missed hit at distance {d}");
                }
                (None, Some(t)) => panic!("exact solution missed a hit at s = {t}"),
                (None, None) => {}
            }
        }
        assert!(hits > 50, "too few hitting cases ({hits}) to test anything");
    }

    #[test]
    fn grid_matches_brute_force_on_random_paths() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for case in 0..20 {
            let n = rng.random_range(2..60);
            let mut t = 0.0;
            let mut times = Vec::new();
            let mut points = Vec::new();
            let scale = if case % 2 == 0 { 1.0 } else { 1e-3 };
            for _ in 0..n {
                times.push(t);
                t += rng.random_range(0.0..0.1);
                points.push([
                    scale * rng.random_range(-1.0..1.0),
                    scale * rng.random_range(-1.0..1.0),
                ]);
            }
            let path = SampledPath::new(times, points);
            let radius = scale * rng.random_range(0.0..0.3);
            let index = HitIndex::new(&path, radius);
            let queries: Vec<Point> = (0..400)
                .map(|_| {
                    [
                        scale * rng.random_range(-1.5..1.5),
                        scale * rng.random_range(-1.5..1.5),
                    ]
                })
                .collect();
            let fast = index.first_hits(&queries);
            for (q, got) in queries.iter().zip(fast) {
                assert_eq!(got, first_hit_brute_force(&path, *q, radius), "query {q:?}");
            }
        }
    }

    #[test]
    fn start_point_is_hit_at_the_first_time() {
        let path = SampledPath::new(vec![0.5, 1.0], vec![[0.0, 0.0], [1.0, 0.0]]);
        assert_eq!(HitIndex::new(&path, 0.1).first_hit([0.0, 0.05]), Some(0.5));
        // Half way along the segment in time, since the path is interpolated linearly.
        let t = HitIndex::new(&path, 0.0).first_hit([0.5, 0.0]).unwrap();
        assert!((t - 0.75).abs() < 1e-12);
        assert_eq!(HitIndex::new(&path, 0.1).first_hit([0.5, 0.2]), None);
    }
}
