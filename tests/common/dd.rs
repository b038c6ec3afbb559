//! Double-double arithmetic (an unevaluated sum `hi + lo` of two f64, about 106 bits), enough
//! for reference values of the equations: the four operations, integer powers, square roots,
//! sine and cosine, and a linear solve. Error-free transformations after Dekker and Knuth; the
//! accurate (not the "sloppy") addition, since the sums evaluated here cancel.

use std::ops::{Add, Div, Mul, Neg, Sub};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl Dd {
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    pub const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };
    pub const PI: Dd = Dd {
        hi: std::f64::consts::PI,
        lo: 1.2246467991473532e-16,
    };
    const FRAC_PI_2: Dd = Dd {
        hi: std::f64::consts::FRAC_PI_2,
        lo: 6.123233995736766e-17,
    };
    /// The next 53 bits of pi/2 after [`Dd::FRAC_PI_2`], for the argument reduction.
    const FRAC_PI_2_TAIL: f64 = -1.4973849048591698e-33;

    fn renorm(hi: f64, lo: f64) -> Dd {
        let (hi, lo) = quick_two_sum(hi, lo);
        Dd { hi, lo }
    }

    pub fn from_i128(v: i128) -> Dd {
        let hi = v as f64;
        // The remainder is exact in i128 and, below 2^64 in size, rounds once.
        let lo = (v - hi as i128) as f64;
        Dd::renorm(hi, lo)
    }

    pub fn abs(self) -> Dd {
        if self.hi < 0.0 { -self } else { self }
    }

    pub fn powi(self, e: i32) -> Dd {
        let mut result = Dd::ONE;
        let mut base = self;
        let mut k = e.unsigned_abs();
        while k > 0 {
            if k & 1 == 1 {
                result = result * base;
            }
            base = base * base;
            k >>= 1;
        }
        if e < 0 { Dd::ONE / result } else { result }
    }

    pub fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::from(self.hi.sqrt());
        }
        let x = Dd::from(self.hi.sqrt());
        // One Newton step from the f64 root doubles its ~53 bits.
        x + (self - x * x) / (x * Dd::from(2.0))
    }

    /// `(sin r, cos r)` by Taylor series, for `|r| <= pi/4`.
    fn sin_cos_reduced(r: Dd) -> (Dd, Dd) {
        let r2 = r * r;
        let (mut s, mut c) = (r, Dd::ONE);
        let (mut ts, mut tc) = (r, Dd::ONE);
        // (pi/4)^30 / 30! is below 1e-35: far past the last bit.
        for k in 1..=15 {
            let k = k as f64;
            ts = -(ts * r2) / Dd::from((2.0 * k) * (2.0 * k + 1.0));
            tc = -(tc * r2) / Dd::from((2.0 * k - 1.0) * (2.0 * k));
            s = s + ts;
            c = c + tc;
        }
        (s, c)
    }

    fn sin_cos(self) -> (Dd, Dd) {
        // Reduction by quarter turns with pi/2 to about 160 bits, so that the reduced argument
        // keeps its relative accuracy even next to a zero of sin or cos, for arguments of a few
        // hundred radians.
        let k = (self.hi / std::f64::consts::FRAC_PI_2).round();
        let r = self - Dd::FRAC_PI_2 * Dd::from(k) - Dd::from(Dd::FRAC_PI_2_TAIL * k);
        let (s, c) = Dd::sin_cos_reduced(r);
        match (k as i64).rem_euclid(4) {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        }
    }

    pub fn sin(self) -> Dd {
        self.sin_cos().0
    }

    pub fn cos(self) -> Dd {
        self.sin_cos().1
    }
}

impl From<f64> for Dd {
    fn from(hi: f64) -> Dd {
        Dd { hi, lo: 0.0 }
    }
}

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, o: Dd) -> Dd {
        let (s1, s2) = two_sum(self.hi, o.hi);
        let (t1, t2) = two_sum(self.lo, o.lo);
        let (s1, s2) = quick_two_sum(s1, s2 + t1);
        Dd::renorm(s1, s2 + t2)
    }
}

impl Sub for Dd {
    type Output = Dd;
    fn sub(self, o: Dd) -> Dd {
        self + (-o)
    }
}

impl Mul for Dd {
    type Output = Dd;
    fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, o.hi);
        Dd::renorm(p, e + (self.hi * o.lo + self.lo * o.hi))
    }
}

impl Div for Dd {
    type Output = Dd;
    fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self - o * Dd::from(q1);
        let q2 = r.hi / o.hi;
        let r = r - o * Dd::from(q2);
        let q3 = r.hi / o.hi;
        let (q1, q2) = quick_two_sum(q1, q2);
        Dd { hi: q1, lo: q2 } + Dd::from(q3)
    }
}

/// Solves `a x = b` in place (`b` becomes `x`) by Gaussian elimination with partial pivoting.
pub fn solve(a: &mut [Vec<Dd>], b: &mut [Dd]) {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i][col].hi.abs().total_cmp(&a[j][col].hi.abs()))
            .unwrap_or(col);
        a.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            let (upper, lower) = a.split_at_mut(row);
            for (x, p) in lower[0][col..].iter_mut().zip(&upper[col][col..]) {
                *x = *x - f * *p;
            }
            let v = b[col];
            b[row] = b[row] - f * v;
        }
    }
    for row in (0..n).rev() {
        let mut v = b[row];
        for k in row + 1..n {
            v = v - a[row][k] * b[k];
        }
        b[row] = v / a[row][row];
    }
}
