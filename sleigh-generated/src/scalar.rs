//! Scalars for forward-mode differentiation of straight-line programs.
//!
//! A structured model (see [`crate::structured`]) evaluates its generated pieces over any
//! [`Scalar`]: `f64` for values, [`Dual`] for one directional derivative. A dual number
//! `a + b e` with `e^2 = 0` carries `f(a + b e) = f(a) + f'(a) b e` exactly through every
//! operation (Griewank and Walther, *Evaluating Derivatives*, 2nd ed., SIAM 2008, ch. 3), so the
//! tangent is the derivative of the program as written, to rounding, with no step size. Nesting
//! (`Dual<Dual<f64>>`, hyper-dual numbers) gives mixed second derivatives: the `e1 e2`
//! coefficient of `f(x + e1 u + e2 v + e1 e2 w)` is `f''[u, v] + f'[w]`. [`Lanes`] carries
//! `W` tangents at once (vector forward mode, Griewank and Walther sec. 3.2): one evaluation of
//! the program gives `W` directional derivatives, with every value (and every sine and cosine)
//! computed once instead of once per direction.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number the generated pieces of a structured model compute with: the operations of
/// `lower::Op` in the code generator, each rounding as the `f64` operation of the same name.
pub trait Scalar:
    Copy
    + Default
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The constant `x` (zero tangent).
    fn from_f64(x: f64) -> Self;
    /// The value, without tangents.
    fn value(self) -> f64;
    /// `self^e` for a constant `e`.
    fn powf(self, e: f64) -> Self;
    /// The square root.
    fn sqrt(self) -> Self;
    /// The absolute value (its derivative at 0 taken as 0).
    fn abs(self) -> Self;
    /// The sine.
    fn sin(self) -> Self;
    /// The cosine.
    fn cos(self) -> Self;
    /// The tangent.
    fn tan(self) -> Self;
    /// The exponential.
    fn exp(self) -> Self;
    /// The natural logarithm.
    fn ln(self) -> Self;
    /// Whether the value and every tangent are exactly zero (a structural zero of a sparse
    /// product, which the assembly skips).
    fn is_zero(self) -> bool;
}

impl Scalar for f64 {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn powf(self, e: f64) -> Self {
        f64::powf(self, e)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline(always)]
    fn tan(self) -> Self {
        f64::tan(self)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline(always)]
    fn ln(self) -> Self {
        f64::ln(self)
    }
    #[inline(always)]
    fn is_zero(self) -> bool {
        self == 0.0
    }
}

/// The value and the elementary functions of a first-order scalar with a value `re` and a method
/// `chain(value, slope)` that scales every tangent by `slope`: the chain rule, written once for
/// [`Dual`] and [`Lanes`].
macro_rules! chain_rules {
    () => {
        #[inline(always)]
        fn value(self) -> f64 {
            self.re.value()
        }
        #[inline(always)]
        fn powf(self, e: f64) -> Self {
            self.chain(self.re.powf(e), T::from_f64(e) * self.re.powf(e - 1.0))
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            let r = self.re.sqrt();
            self.chain(r, T::from_f64(0.5) / r)
        }
        #[inline(always)]
        fn abs(self) -> Self {
            self.chain(self.re.abs(), T::from_f64(sign(self.re.value())))
        }
        #[inline(always)]
        fn sin(self) -> Self {
            self.chain(self.re.sin(), self.re.cos())
        }
        #[inline(always)]
        fn cos(self) -> Self {
            self.chain(self.re.cos(), -self.re.sin())
        }
        #[inline(always)]
        fn tan(self) -> Self {
            let t = self.re.tan();
            self.chain(t, T::from_f64(1.0) + t * t)
        }
        #[inline(always)]
        fn exp(self) -> Self {
            let e = self.re.exp();
            self.chain(e, e)
        }
        #[inline(always)]
        fn ln(self) -> Self {
            self.chain(self.re.ln(), T::from_f64(1.0) / self.re)
        }
    };
}

/// The derivative of `|v|`, taken as 0 at 0.
#[inline(always)]
fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `re + eps e` with `e^2 = 0`: a value and one directional derivative.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dual<T> {
    /// The value.
    pub re: T,
    /// The derivative along the seeded direction.
    pub eps: T,
}

impl<T: Scalar> Dual<T> {
    /// `re + eps e`.
    #[inline(always)]
    pub fn new(re: T, eps: T) -> Self {
        Dual { re, eps }
    }

    /// `f(re) + f'(re) eps e` for `f(re) = value`, `f'(re) = slope`.
    #[inline(always)]
    fn chain(self, value: T, slope: T) -> Self {
        Dual::new(value, slope * self.eps)
    }
}

impl<T: Scalar> Add for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Dual::new(self.re + o.re, self.eps + o.eps)
    }
}

impl<T: Scalar> Sub for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Dual::new(self.re - o.re, self.eps - o.eps)
    }
}

impl<T: Scalar> Mul for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Dual::new(self.re * o.re, self.re * o.eps + self.eps * o.re)
    }
}

impl<T: Scalar> Div for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        Dual::new(q, (self.eps - q * o.eps) / o.re)
    }
}

impl<T: Scalar> Neg for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Dual::new(-self.re, -self.eps)
    }
}

impl<T: Scalar> Scalar for Dual<T> {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Dual::new(T::from_f64(x), T::default())
    }
    chain_rules!();
    #[inline(always)]
    fn is_zero(self) -> bool {
        self.re.is_zero() && self.eps.is_zero()
    }
}

/// `re + sum_j d_j e_j` with `e_i e_j = 0`: a value and `W` directional derivatives, each
/// propagated exactly as the tangent of a [`Dual`] (the same operations, lane by lane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<T, const W: usize> {
    /// The value.
    pub re: T,
    /// The derivatives along the `W` seeded directions.
    pub d: [T; W],
}

impl<T: Scalar, const W: usize> Default for Lanes<T, W> {
    #[inline(always)]
    fn default() -> Self {
        Lanes::constant(T::default())
    }
}

impl<T: Scalar, const W: usize> Lanes<T, W> {
    /// `re` with every tangent zero.
    #[inline(always)]
    pub fn constant(re: T) -> Self {
        Lanes {
            re,
            d: [T::default(); W],
        }
    }

    #[inline(always)]
    fn chain(self, value: T, slope: T) -> Self {
        let mut d = self.d;
        for x in &mut d {
            *x = slope * *x;
        }
        Lanes { re: value, d }
    }

    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(T, T) -> T) -> [T; W] {
        let mut d = self.d;
        for (x, y) in d.iter_mut().zip(o.d) {
            *x = f(*x, y);
        }
        d
    }
}

impl<T: Scalar, const W: usize> Add for Lanes<T, W> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Lanes {
            re: self.re + o.re,
            d: self.zip(o, |x, y| x + y),
        }
    }
}

impl<T: Scalar, const W: usize> Sub for Lanes<T, W> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Lanes {
            re: self.re - o.re,
            d: self.zip(o, |x, y| x - y),
        }
    }
}

impl<T: Scalar, const W: usize> Mul for Lanes<T, W> {
    type Output = Self;
    // The product rule adds inside a product.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let (a, b) = (self.re, o.re);
        Lanes {
            re: a * b,
            d: self.zip(o, |x, y| a * y + x * b),
        }
    }
}

impl<T: Scalar, const W: usize> Div for Lanes<T, W> {
    type Output = Self;
    // The quotient rule subtracts and multiplies inside a quotient.
    #[allow(clippy::suspicious_arithmetic_impl)]
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let q = self.re / o.re;
        let b = o.re;
        Lanes {
            re: q,
            d: self.zip(o, |x, y| (x - q * y) / b),
        }
    }
}

impl<T: Scalar, const W: usize> Neg for Lanes<T, W> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut d = self.d;
        for x in &mut d {
            *x = -*x;
        }
        Lanes { re: -self.re, d }
    }
}

impl<T: Scalar, const W: usize> Scalar for Lanes<T, W> {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Lanes::constant(T::from_f64(x))
    }
    chain_rules!();
    #[inline(always)]
    fn is_zero(self) -> bool {
        self.re.is_zero() && self.d.iter().all(|x| x.is_zero())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `f(x) = x^2.5 sin(x) / (1 + exp(x)) + ln(x) tan(x) sqrt(|x|)`, generic.
    fn f<T: Scalar>(x: T) -> T {
        let one = T::from_f64(1.0);
        x.powf(2.5) * x.sin() / (one + x.exp()) + x.ln() * x.tan() * x.abs().sqrt() - x.cos()
    }

    #[test]
    fn duals_give_the_derivative_and_hyper_duals_the_second() {
        let x = 0.7;
        let h = 1e-5;
        let d = f(Dual::new(x, 1.0));
        assert_eq!(d.re, f(x));
        let central = (f(x + h) - f(x - h)) / (2.0 * h);
        assert!((d.eps - central).abs() < 1e-8, "{} vs {central}", d.eps);
        // e1 e2 coefficient of f(x + e1 + e2): f''(x).
        let hd = f(Dual::new(Dual::new(x, 1.0), Dual::new(1.0, 0.0)));
        assert_eq!(hd.re.eps, hd.eps.re, "both first derivatives are f'");
        let second = (f(x + h) - 2.0 * f(x) + f(x - h)) / (h * h);
        assert!((hd.eps.eps - second).abs() < 1e-4, "{} vs {second}", hd.eps.eps);
    }

    /// `g(x, y) = f(x y) / (x + y)`: each lane of one evaluation equals the tangent of a dual
    /// evaluation seeded on the same direction, to the bit.
    #[test]
    fn each_lane_is_the_dual_tangent_of_its_direction() {
        fn g<T: Scalar>(x: T, y: T) -> T {
            f(x * y) / (x + y)
        }
        let (x, y) = (0.9, 0.8);
        let l = g(
            Lanes {
                re: x,
                d: [1.0, 0.0, 0.5],
            },
            Lanes {
                re: y,
                d: [0.0, 1.0, -2.0],
            },
        );
        for (lane, (dx, dy)) in [(1.0, 0.0), (0.0, 1.0), (0.5, -2.0)].into_iter().enumerate() {
            let d = g(Dual::new(x, dx), Dual::new(y, dy));
            assert_eq!(l.re, d.re);
            assert_eq!(l.d[lane], d.eps, "lane {lane}");
        }
        assert!(!l.is_zero() && Lanes::<f64, 3>::default().is_zero());
    }
}
