use vibratory_wrist::model::*;
use vibratory_wrist::simulation::*;
use vibratory_wrist::solver::SolverSettings;
fn main() {
    let p = WristParams::default();
    let tr = simulate(p, SolverSettings::default(), &Inputs::default(), 2.0, 1e-3);
    for ax in 0..2 {
        let x = tr.signal(ax, |o| o.position);
        let tail = &x[1000..];
        let mx = tail.iter().cloned().fold(f64::MIN, f64::max);
        let mn = tail.iter().cloned().fold(f64::MAX, f64::min);
        let p1 = tr.signal(ax, |o| o.p1);
        println!(
            "axis {ax}: pp {:.3} mm  mean {:.4} mm p1 range {:.0}..{:.0}",
            (mx - mn) * 1e3,
            tail.iter().sum::<f64>() / tail.len() as f64 * 1e3,
            p1[1000..].iter().cloned().fold(f64::MAX, f64::min),
            p1[1000..].iter().cloned().fold(f64::MIN, f64::max)
        );
    }
    for k in (1500..1600).step_by(5) {
        let o = &tr.outputs[k].axes[0];
        println!(
            "{:.3} x={:.4}mm v={:.4} p1={:.0} p2={:.0} u={:.3} v1={} v2={} fr={:.2}",
            tr.times[k],
            o.position * 1e3,
            o.velocity,
            o.p1,
            o.p2,
            o.control,
            o.valve1,
            o.valve2,
            o.friction
        );
    }
}
