//! Orifice flow, eq. (8) of the paper, in SI.
//!
//! The paper writes the *weight* flow W (kgf/s) as
//! `W = 1.532 Ae Pu/sqrt(Ts) (Pd/Pu)^(1/k) sqrt(1 - (Pd/Pu)^((k-1)/k))` for Pd/Pu >= 0.528 and
//! `W = 0.3965 Ae Pu/sqrt(Ts)` below, with Ae in cm^2 and P in kgf/cm^2. Those constants are
//! `sqrt(2 g^2 k / (R (k-1)))` and the subsonic branch evaluated at the critical ratio, for
//! R in kgf m/(kg K). Here the flow is the *mass* flow (kg/s) with SI Ae and P, so the constants
//! are `sqrt(2k / (R (k-1)))` and its value at the critical ratio; the paper's constants come
//! back by multiplying with `g * 1e-4 * 98066.5 / g = 9.80665` (tested in `tests/model/paper_equations.rs`).

use super::dual::Real;
use super::gas::Gas;

/// Constants of eq. (8) for one gas, computed once per parameter set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrificeLaw {
    /// `sqrt(2k / (R (k-1)))`, the subsonic coefficient (the paper's 1.532 in SI).
    pub subsonic: f64,
    /// Flow coefficient of the choked branch (the paper's 0.3965 in SI).
    pub choked: f64,
    /// Critical pressure ratio `(2/(k+1))^(k/(k-1))`, 0.528 for k = 1.4.
    pub critical_ratio: f64,
    inv_sqrt_ts: f64,
    /// The subsonic shape's smooth factor as a polynomial ([`ShapePolynomial`]).
    shape: ShapePolynomial,
}

impl OrificeLaw {
    pub fn new(gas: &Gas) -> Self {
        let k = gas.heat_capacity_ratio;
        let subsonic = (2.0 * k / (gas.gas_constant * (k - 1.0))).sqrt();
        let critical_ratio = (2.0 / (k + 1.0)).powf(k / (k - 1.0));
        // The choked coefficient is the subsonic branch at the critical ratio, so the two
        // branches of eq. (8) meet exactly (the paper rounds both to four digits).
        let choked = subsonic * subsonic_shape(critical_ratio, 1.0 / k);
        Self {
            subsonic,
            choked,
            critical_ratio,
            inv_sqrt_ts: 1.0 / gas.supply_temperature.sqrt(),
            shape: ShapePolynomial::fit(critical_ratio, 1.0 / k),
        }
    }

    /// Mass flow (kg/s) through an orifice of effective area `ae` (m^2) from `p_a` to `p_b`
    /// (Pa absolute), eq. (8). Negative when `p_b > p_a`: the flow reverses, with the roles of
    /// upstream and downstream swapped (back-flow). Both sides are taken at the stagnation
    /// temperature Ts, as the paper does.
    #[inline]
    pub fn mass_flow<S: Real>(&self, ae: S, p_a: S, p_b: S) -> S {
        if p_a.value() >= p_b.value() {
            self.forward_flow(ae, p_a, p_b)
        } else {
            -self.forward_flow(ae, p_b, p_a)
        }
    }

    /// Eq. (8) for `pu >= pd`.
    #[inline]
    fn forward_flow<S: Real>(&self, ae: S, pu: S, pd: S) -> S {
        if pu.value() <= 0.0 {
            return S::constant(0.0);
        }
        let ratio = pd / pu;
        let coefficient = if ratio.value() < self.critical_ratio {
            S::constant(self.choked)
        } else {
            self.shape.eval(ratio) * self.subsonic
        };
        coefficient * ae * pu * self.inv_sqrt_ts
    }
}

/// `r^(1/k) sqrt(1 - r^((k-1)/k))`, the subsonic branch's shape, to full precision up to
/// r = 1: `1 - r^((k-1)/k) = -expm1((k-1)/k ln_1p(r - 1))` does not cancel (`r - 1` is
/// exact for r in [1/2, 1]). The right-hand side uses [`ShapePolynomial`]; this fits it
/// and is its reference.
fn subsonic_shape(ratio: f64, inv_k: f64) -> f64 {
    let ln_r = (ratio - 1.0).ln_1p();
    let deficit = -((1.0 - inv_k) * ln_r).exp_m1();
    (inv_k * ln_r).exp() * deficit.max(0.0).sqrt()
}

/// Degree of [`ShapePolynomial`]: the least for which the shape meets
/// [`SHAPE_TOLERANCE`] over the subsonic range for every k from 1.05 to 1.67 (test).
const SHAPE_DEGREE: usize = 13;
// `ShapePolynomial::eval` groups the fourteen coefficients for this degree.
const _: () = assert!(SHAPE_DEGREE == 13);

/// Largest relative error of [`ShapePolynomial`] against [`subsonic_shape`] on
/// `[critical ratio, 1]`: far below the event solver's tolerances (1e-4 by default, 1e-9 the
/// tightest `wrist bench` runs) and the rounding of eq. (8)'s own constants in the paper
/// (four digits).
pub const SHAPE_TOLERANCE: f64 = 1e-12;

/// The subsonic shape of eq. (8) as `sqrt(1 - r) q(r)`, `q` a polynomial: `q(r) = shape(r) /
/// sqrt(1 - r)` is smooth on `[critical ratio, 1]` (`1 - r^((k-1)/k)` vanishes like
/// `(k-1)/k (1 - r)` at `r = 1`, and the nearest singularity, the branch point of `r^(1/k)`
/// at 0, is a full interval width away), so its interpolant at Chebyshev nodes converges
/// geometrically. Evaluated by Horner's rule in the interval's own variable `t` in
/// [-1, 1]: one `sqrt` and `SHAPE_DEGREE` multiply-adds where the exact shape takes a
/// `ln` and an `exp` (the right-hand side's largest cost, issue "Speed").
#[derive(Debug, Clone, Copy, PartialEq)]
struct ShapePolynomial {
    /// `t = (r - centre) * inv_half_width`.
    centre: f64,
    inv_half_width: f64,
    /// Monomial coefficients in `t`, constant first.
    coefficients: [f64; SHAPE_DEGREE + 1],
}

impl ShapePolynomial {
    /// The interpolant of `q` at the `SHAPE_DEGREE + 1` Chebyshev points of
    /// `[critical_ratio, 1]` (interior points: `q`'s removable point r = 1 is never
    /// sampled).
    fn fit(critical_ratio: f64, inv_k: f64) -> Self {
        const N: usize = SHAPE_DEGREE + 1;
        let centre = 0.5 * (1.0 + critical_ratio);
        let half_width = 0.5 * (1.0 - critical_ratio);
        let nodes: [f64; N] =
            std::array::from_fn(|j| (std::f64::consts::PI * (j as f64 + 0.5) / N as f64).cos());
        let values = nodes.map(|t| {
            let r = centre + half_width * t;
            subsonic_shape(r, inv_k) / (1.0 - r).sqrt()
        });
        // Chebyshev coefficients c_n = (2/N) sum_j q_j T_n(t_j) (c_0 halved), and the sum
        // c_n T_n(t) in powers of t: T_0 = 1, T_1 = t, T_{n+1} = 2 t T_n - T_{n-1}, the
        // same recurrence for the values at the nodes (`at_nodes`) and for the powers
        // (`t_n`): a parameter set is made at every restart of a multiple-shooting fit, so
        // the fit takes no trigonometry beyond the nodes' own cosines.
        let mut coefficients = [0.0; N];
        let (mut t_previous, mut t_n) = ([0.0; N], [0.0; N]);
        t_n[0] = 1.0;
        // (T_{-1} = T_1 makes the recurrence give T_1 = t from T_0 = 1.)
        let (mut at_nodes_previous, mut at_nodes) = (nodes, [1.0; N]);
        for n in 0..N {
            let weight = if n == 0 { 1.0 } else { 2.0 } / N as f64;
            let c_n = weight
                * at_nodes
                    .iter()
                    .zip(&values)
                    .map(|(a, q)| a * q)
                    .sum::<f64>();
            let following: [f64; N] =
                std::array::from_fn(|j| 2.0 * nodes[j] * at_nodes[j] - at_nodes_previous[j]);
            (at_nodes_previous, at_nodes) = (at_nodes, following);
            for (a, power) in coefficients.iter_mut().zip(&t_n) {
                *a += c_n * power;
            }
            let next: [f64; N] = std::array::from_fn(|i| match (n, i) {
                (0, 1) => 1.0,
                (0, _) => 0.0,
                (_, 0) => -t_previous[0],
                _ => 2.0 * t_n[i - 1] - t_previous[i],
            });
            (t_previous, t_n) = (t_n, next);
        }
        Self {
            centre,
            inv_half_width: 1.0 / half_width,
            coefficients,
        }
    }

    /// The shape at `ratio` in `[critical ratio, 1]`.
    #[inline]
    fn eval<S: Real>(&self, ratio: S) -> S {
        let t = (ratio - self.centre) * self.inv_half_width;
        // Estrin's scheme: pairs, then pairs of pairs in t^2, t^4 and t^8, a chain of five
        // dependent multiply-adds where Horner's has fourteen (the evaluation's latency is
        // most of eq. 8's cost, four flows of it in every right-hand side).
        let c = &self.coefficients;
        let pair = |k: usize| t * c[k + 1] + c[k];
        let t2 = t * t;
        let t4 = t2 * t2;
        let quad = |k: usize| pair(k + 2) * t2 + pair(k);
        let low = quad(4) * t4 + quad(0);
        let high = pair(12) * t4 + quad(8);
        let q = high * (t4 * t4) + low;
        q * (S::constant(1.0) - ratio).max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polynomial shape against the exact one on a fine grid of the subsonic range,
    /// both ends included, for the air of Table 1 and gases from nearly isothermal to
    /// monatomic.
    #[test]
    fn the_polynomial_shape_meets_its_tolerance_over_the_subsonic_range() {
        for k in [1.05_f64, 1.2, 1.3, 1.4, 1.5, 1.67] {
            let critical_ratio = (2.0 / (k + 1.0)).powf(k / (k - 1.0));
            let polynomial = ShapePolynomial::fit(critical_ratio, 1.0 / k);
            let mut worst = 0.0_f64;
            for i in 0..=20_000 {
                let r = critical_ratio + (1.0 - critical_ratio) * i as f64 / 20_000.0;
                let exact = subsonic_shape(r, 1.0 / k);
                let error = (polynomial.eval(r) - exact).abs();
                worst = worst.max(if exact > 0.0 { error / exact } else { error });
            }
            assert!(worst < SHAPE_TOLERANCE, "k = {k}: relative error {worst:e}");
        }
    }

    /// Eq. (8) through the polynomial: no flow without a pressure difference, and the
    /// subsonic branch meets the choked one at the critical ratio (its coefficient is the
    /// exact shape's there).
    #[test]
    fn the_shape_at_r_one_is_zero_and_at_the_critical_ratio_meets_the_choked_branch() {
        let law = OrificeLaw::new(&Gas::default());
        let pu = 6e5;
        assert_eq!(law.mass_flow(1e-6, pu, pu), 0.0);
        let at_critical = law.mass_flow(1e-6, pu, law.critical_ratio * pu * (1.0 + 1e-12));
        let choked = law.mass_flow(1e-6, pu, 0.5 * law.critical_ratio * pu);
        assert!(
            (at_critical / choked - 1.0).abs() < 1e-11,
            "{at_critical} vs {choked}"
        );
    }
}
