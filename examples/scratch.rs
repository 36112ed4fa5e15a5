use vibratory_wrist::cli::bench::{max_position_difference, run_once};
use vibratory_wrist::solver::SolverSettings;
fn main() {
    let ev = |tolerance| SolverSettings { tolerance, ..SolverSettings::default() };
    let (r, _, _) = run_once(ev(1e-12), 2.0, 1e-3);
    for tol in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9] {
        let (p, n, e) = run_once(ev(tol), 2.0, 1e-3);
        println!("{tol:e}: {:.2e} evals {n} events {e}", max_position_difference(&r, &p));
    }
}
