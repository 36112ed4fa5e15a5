//! Every parameter and input at its extremes is refused or simulates promptly.

use super::*;

/// Simulated time per sweep case, s (ten steps of 10 ms).
const SWEEP_STEPS: u32 = 10;
/// Wall time one case may take, s: a legal setting that makes the model so stiff that the
/// event solver crawls is a hang for a master, and fails here.
const SWEEP_CASE_WALL: f64 = 2.0;

#[test]
fn every_parameter_and_input_at_its_extremes_is_refused_or_simulates_promptly() {
    use vibratory_wrist::fmi::{Instance, State};
    use vibratory_wrist::simulation::Configuration;
    use vibratory_wrist::variables::{Causality, ValueKind};
    let (mut cases, mut legal) = (0, 0);
    for v in variables::table() {
        if !matches!(v.causality(), Causality::Parameter | Causality::Input) {
            continue;
        }
        let inside = |x: f64| x + 1e-9 * x.abs().max(1e-9);
        let values = [
            v.min,
            v.max,
            inside(v.min),
            v.max * (1.0 - 1e-6),
            0.0,
            1.0,
            -1.0,
            1e300,
            -1e300,
            1e-300,
            1e12,
            1e-12,
        ];
        for x in values {
            if !x.is_finite() || (v.kind == ValueKind::Integer && x.fract() != 0.0) {
                continue;
            }
            cases += 1;
            let mut instance = Instance::new(Configuration::default());
            if instance.set(v.value_reference, v.kind, x).is_err()
                || instance.exit_initialization().is_err()
            {
                continue;
            }
            legal += 1;
            instance.state = State::StepMode;
            let start = Instant::now();
            for k in 0..SWEEP_STEPS {
                let t = f64::from(k) * 0.01;
                instance
                    .do_step(t, 0.01)
                    .unwrap_or_else(|e| panic!("{} = {x}: step at {t} s: {e}", v.name));
            }
            let wall = start.elapsed().as_secs_f64();
            assert!(
                wall < SWEEP_CASE_WALL,
                "{} = {x}: {wall:.1} s wall for 0.1 s",
                v.name
            );
            let outputs = instance.outputs();
            for output in variables::of_causality(Causality::Output) {
                let value = output.output(&outputs).expect("an output");
                assert!(
                    value.is_finite(),
                    "{} = {x}: {} = {value}",
                    v.name,
                    output.name
                );
            }
        }
    }
    println!("parameter sweep: {cases} settings, {legal} accepted and simulated, the rest refused");
}
