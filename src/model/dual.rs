//! The scalar the right-hand side is written in: `f64` for simulation, or a forward-mode
//! dual number [`Dual`] (a value and one tangent) for exact directional derivatives of the
//! state derivatives (FMI's `GetDirectionalDerivative`).
//!
//! Forward-mode automatic differentiation carries, beside every intermediate value `u`, its
//! derivative `u'` along one direction of the inputs, and applies the chain rule to each
//! elementary operation (A. Griewank, A. Walther, *Evaluating Derivatives*, 2nd ed., SIAM
//! 2008, section 3.1 "Forward propagation of tangents", and Table 3.3 of the elementary
//! derivatives used below). One pass gives `J s` for the seed direction `s`.
//!
//! Parameters stay `f64`: they enter as constants (zero tangent). Branches (flow direction,
//! choked or subsonic, friction branch) are chosen on the value alone, so the derivative is
//! that of the branch taken, as the event solver holds it between events. The `f64`
//! implementation of [`Real`] is the plain arithmetic, so the simulation computes exactly
//! what it did before the model was made generic.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// What the right-hand side needs of its scalar: the field operations among scalars and
/// with `f64` constants on the right, and the few functions the model calls. A constant on
/// the left of a non-commutative operation is written `S::constant(c) - s` (exact for
/// `f64`: `c - s` is the same operation).
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A parameter or a literal as a scalar (zero tangent).
    fn constant(c: f64) -> Self;
    /// The value, on which every branch of the model is taken.
    fn value(self) -> f64;
    fn sqrt(self) -> Self;
    fn exp(self) -> Self;
    fn powf(self, n: f64) -> Self;
    /// `max(self, c)` as `f64::max` has it.
    fn max(self, c: f64) -> Self;
    /// `self` clamped to `[lo, hi]` as `f64::clamp` has it.
    fn clamp(self, lo: f64, hi: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn constant(c: f64) -> Self {
        c
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline(always)]
    fn powf(self, n: f64) -> Self {
        f64::powf(self, n)
    }
    #[inline(always)]
    fn max(self, c: f64) -> Self {
        f64::max(self, c)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        f64::clamp(self, lo, hi)
    }
}

/// A dual number `re + eps ε` with `ε² = 0`: a value and its derivative along one direction.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dual {
    pub re: f64,
    pub eps: f64,
}

impl Dual {
    pub fn new(re: f64, eps: f64) -> Self {
        Self { re, eps }
    }

    /// `f(self)` for an elementary `f` with value `value` and derivative `slope` at `re`.
    /// A zero tangent stays zero even where the slope is infinite (`sqrt` at 0, `powf`
    /// below 1 at 0): the direction does not move the argument, so it does not move `f`.
    #[inline]
    fn chain(self, value: f64, slope: f64) -> Self {
        let eps = if self.eps == 0.0 {
            0.0
        } else {
            self.eps * slope
        };
        Self::new(value, eps)
    }
}

impl Add for Dual {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.eps + o.eps)
    }
}

impl Sub for Dual {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.eps - o.eps)
    }
}

/// Product rule `(uv)' = u'v + uv'`.
impl Mul for Dual {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(self.re * o.re, self.eps * o.re + self.re * o.eps)
    }
}

/// Quotient rule `(u/v)' = (u' - (u/v) v') / v`.
impl Div for Dual {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        Self::new(q, (self.eps - q * o.eps) / o.re)
    }
}

impl Neg for Dual {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.re, -self.eps)
    }
}

impl Add<f64> for Dual {
    type Output = Self;
    #[inline]
    fn add(self, c: f64) -> Self {
        Self::new(self.re + c, self.eps)
    }
}

impl Sub<f64> for Dual {
    type Output = Self;
    #[inline]
    fn sub(self, c: f64) -> Self {
        Self::new(self.re - c, self.eps)
    }
}

impl Mul<f64> for Dual {
    type Output = Self;
    #[inline]
    fn mul(self, c: f64) -> Self {
        Self::new(self.re * c, self.eps * c)
    }
}

impl Div<f64> for Dual {
    type Output = Self;
    #[inline]
    fn div(self, c: f64) -> Self {
        Self::new(self.re / c, self.eps / c)
    }
}

impl Real for Dual {
    fn constant(c: f64) -> Self {
        Self::new(c, 0.0)
    }
    fn value(self) -> f64 {
        self.re
    }
    /// `sqrt' = 1 / (2 sqrt)`.
    fn sqrt(self) -> Self {
        let root = self.re.sqrt();
        self.chain(root, 0.5 / root)
    }
    /// `exp' = exp`.
    fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e)
    }
    /// `(u^n)' = n u^(n-1)` for a constant exponent.
    fn powf(self, n: f64) -> Self {
        self.chain(self.re.powf(n), n * self.re.powf(n - 1.0))
    }
    /// The argument where it is the larger (its tangent), else the constant.
    fn max(self, c: f64) -> Self {
        if self.re >= c {
            self
        } else {
            Self::constant(self.re.max(c))
        }
    }
    /// The argument inside the interval (its tangent), else the bound it is held at.
    fn clamp(self, lo: f64, hi: f64) -> Self {
        let held = self.re.clamp(lo, hi);
        if held == self.re {
            self
        } else {
            Self::constant(held)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A function in dual numbers and the same in `f64`.
    type Case = (fn(Dual) -> Dual, fn(f64) -> f64);

    /// Each elementary rule against a central difference of the `f64` function.
    #[test]
    fn the_elementary_rules_match_central_differences() {
        let x = 0.7;
        let h = 1e-6;
        let d = Dual::new(x, 1.0);
        let c = Dual::constant(1.3);
        let cases: [Case; 7] = [
            (|u| u * u / (u + 2.0), |u| u * u / (u + 2.0)),
            (|u| (u - 0.1).sqrt(), |u| (u - 0.1).sqrt()),
            (|u| (-u * 3.0).exp(), |u| (-u * 3.0).exp()),
            (|u| u.powf(0.8), |u| u.powf(0.8)),
            (|u| (u * 2.0).max(0.5), |u| (u * 2.0).max(0.5)),
            (|u| u.clamp(0.0, 1.0), |u| u.clamp(0.0, 1.0)),
            (|u| Dual::constant(1.0) - u / 4.0, |u| 1.0 - u / 4.0),
        ];
        for (i, (dual, real)) in cases.iter().enumerate() {
            let fd = (real(x + h) - real(x - h)) / (2.0 * h);
            let ad = dual(d);
            assert_eq!(ad.re, real(x), "case {i}");
            assert!((ad.eps - fd).abs() < 1e-8, "case {i}: {} vs {fd}", ad.eps);
        }
        assert_eq!((c * d).eps, 1.3);
        assert_eq!(
            Dual::new(0.0, 0.0).sqrt().eps,
            0.0,
            "zero tangent at sqrt(0)"
        );
    }
}
