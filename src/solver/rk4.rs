//! The paper's integrator: classical 4th order Runge-Kutta with a fixed step (0.2 ms in
//! section 3). The discrete state is held over a step, so every switch lands on the grid.

/// One RK4 step of `dy/dt = f(t, y)` from `t` over `h`, in place. Four evaluations of `f`,
/// no allocation.
#[inline]
pub fn step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N], &mut [f64; N]),
    t: f64,
    y: &mut [f64; N],
    h: f64,
) {
    let mut k1 = [0.0; N];
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut stage = [0.0; N];
    f(t, y, &mut k1);
    for i in 0..N {
        stage[i] = y[i] + 0.5 * h * k1[i];
    }
    f(t + 0.5 * h, &stage, &mut k2);
    for i in 0..N {
        stage[i] = y[i] + 0.5 * h * k2[i];
    }
    f(t + 0.5 * h, &stage, &mut k3);
    for i in 0..N {
        stage[i] = y[i] + h * k3[i];
    }
    f(t + h, &stage, &mut k4);
    for i in 0..N {
        y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

/// Number of equal steps no longer than `h_max` that cover `span`.
pub fn steps_for(span: f64, h_max: f64) -> usize {
    // A span that is a multiple of h_max up to rounding takes exactly that many steps.
    ((span / h_max) * (1.0 - 1e-12)).ceil().max(1.0) as usize
}
