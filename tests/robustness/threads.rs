//! Several instances in several threads give the sequential runs bit for bit.

use super::*;

/// One run of 2 s (the span of Fig. 7) with 10 ms communication steps, carrier frequencies
/// `f` (x and y), every output after every step.
fn run_with_carriers(fmu: &Fmu, f: [f64; 2]) -> Vec<Vec<f64>> {
    let (c, _) = fmu.new_instance();
    let carriers = [
        fmi2::vr("x.carrier_frequency"),
        fmi2::vr("y.carrier_frequency"),
    ];
    assert_eq!(fmu.set_real(c, &carriers, &f), OK);
    assert_eq!(fmu.setup(c, Some(2.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    let result = fmu.run(c, 0.0, 2.0, 0.01);
    fmu.free(c);
    result
}

fn bits(run: &[Vec<f64>]) -> Vec<Vec<u64>> {
    run.iter()
        .map(|row| row.iter().map(|v| v.to_bits()).collect())
        .collect()
}

#[test]
fn four_instances_in_four_threads_match_four_sequential_runs_bit_for_bit() {
    let fmu = fmu2();
    let carriers = [[14.0, 16.0], [10.0, 12.0], [20.0, 8.0], [16.0, 14.0]];
    let sequential: Vec<_> = carriers
        .iter()
        .map(|&f| run_with_carriers(fmu, f))
        .collect();
    let threaded: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = carriers
            .iter()
            .map(|&f| scope.spawn(move || run_with_carriers(fmu, f)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (k, (s, t)) in sequential.iter().zip(&threaded).enumerate() {
        assert_eq!(s.len(), 200);
        assert_eq!(
            bits(s),
            bits(t),
            "instance {k} (carriers {:?})",
            carriers[k]
        );
    }
    // The parameters reached the instances: different carriers, different runs.
    assert_ne!(bits(&sequential[0]), bits(&sequential[1]));
    println!(
        "threads: {} instances in {} threads, bit-identical to sequential runs",
        4, 4
    );
}
