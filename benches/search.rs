//! Cost of the search: the time-to-find of 100 000 offsets against one 5 s trajectory
//! (grid index), against a brute-force scan of every segment, and the simulation of the
//! trajectory itself.

use criterion::{criterion_group, criterion_main, Criterion};
use vibratory_wrist::search::geometry::first_hit_brute_force;
use vibratory_wrist::search::{offsets, search_path, times_to_find, SurfaceFriction};
use vibratory_wrist::simulation::Configuration;

const CLEARANCE: f64 = 20e-6;
const ERROR_RADIUS: f64 = 0.5e-3;

fn search(c: &mut Criterion) {
    let configuration = Configuration::default();
    let free = SurfaceFriction::default();
    let path = search_path(&configuration, &free, 0.0, 5.0);
    let many = offsets::uniform_on_disc(100_000, ERROR_RADIUS, 1);
    let mut group = c.benchmark_group("search");
    group.sample_size(10);
    group.bench_function("time_to_find_100k_offsets_5s_path", |b| {
        b.iter(|| times_to_find(&path, &many, CLEARANCE))
    });
    group.bench_function("brute_force_1k_offsets_5s_path", |b| {
        b.iter(|| {
            many[..1000]
                .iter()
                .map(|e| first_hit_brute_force(&path, [-e[0], -e[1]], CLEARANCE))
                .filter(Option::is_some)
                .count()
        })
    });
    group.bench_function("simulate_5s_search_path", |b| {
        b.iter(|| search_path(&configuration, &free, 0.0, 5.0))
    });
    group.finish();
}

criterion_group!(benches, search);
criterion_main!(benches);
