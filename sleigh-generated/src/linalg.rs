//! Small dense LU factorization with partial pivoting, for the per-call solve `N x = b`.
//!
//! `P A = L U` is computed in place (unit lower `L` below the diagonal, `U` on and above it),
//! row-major, `n x n`. Written on slices with `#[inline]` so that a call with a constant `n`
//! (as generated code makes) is specialised and unrolled by the compiler. A zero pivot is not an
//! error here: the solve then yields non-finite values, which callers report as a singular mass
//! matrix where it happened.

/// Factor `a` (n x n, row-major) in place; `piv[k]` is the row swapped into row `k`.
/// Returns `false` when a pivot is exactly zero (the matrix is singular).
#[inline(always)]
pub fn lu_factor(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    let mut regular = true;
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in (k + 1)..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        piv[k] = p;
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let pivot = a[k * n + k];
        if pivot == 0.0 {
            regular = false;
        }
        let inv = 1.0 / pivot;
        for i in (k + 1)..n {
            let l = a[i * n + k] * inv;
            a[i * n + k] = l;
            for j in (k + 1)..n {
                a[i * n + j] -= l * a[k * n + j];
            }
        }
    }
    regular
}

/// Solve `A x = b` in place for one right-hand side, given the output of [`lu_factor`].
#[inline]
pub fn lu_solve(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    lu_solve_mapped(lu, n, piv, b, 1, |a| a);
}

/// Solve `A X = B` in place for `m` right-hand sides stored as the columns of the row-major
/// `n x m` matrix `b`.
#[inline]
pub fn lu_solve_columns(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64], m: usize) {
    lu_solve_mapped(lu, n, piv, b, m, |a| a);
}

/// Solve `A X = B` where row `a` of the unknowns and right-hand sides is row `row(a)` of the
/// row-major matrix `b` (`cols` columns): the other rows of `b` are left alone. This is how a
/// block of a larger system (the velocity rows of a reduced model) is solved in place.
#[inline(always)]
pub fn lu_solve_mapped(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64], cols: usize, row: impl Fn(usize) -> usize) {
    for c in 0..cols {
        let at = |a: usize| row(a) * cols + c;
        for (a, &p) in piv[..n].iter().enumerate() {
            if p != a {
                b.swap(at(a), at(p));
            }
        }
        for a in 0..n {
            let mut s = b[at(a)];
            for j in 0..a {
                s -= lu[a * n + j] * b[at(j)];
            }
            b[at(a)] = s;
        }
        for a in (0..n).rev() {
            let mut s = b[at(a)];
            for j in (a + 1)..n {
                s -= lu[a * n + j] * b[at(j)];
            }
            b[at(a)] = s / lu[a * n + a];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn matmul(a: &[f64], x: &[f64], n: usize, m: usize) -> Vec<f64> {
        let mut out = vec![0.0; n * m];
        for i in 0..n {
            for c in 0..m {
                out[i * m + c] = (0..n).map(|k| a[i * n + k] * x[k * m + c]).sum();
            }
        }
        out
    }

    #[test]
    fn solves_a_pivoting_system_exactly_enough() {
        // Zero leading pivot forces a row exchange.
        let a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0];
        let x = [1.0, -2.0, 0.5];
        let b = matmul(&a, &x, 3, 1);
        let mut lu = a;
        let mut piv = [0; 3];
        assert!(lu_factor(&mut lu, 3, &mut piv));
        let mut sol = b.clone();
        lu_solve(&lu, 3, &piv, &mut sol);
        for (s, e) in sol.iter().zip(x) {
            assert!((s - e).abs() < 1e-14);
        }
        let xs = [1.0, 0.0, -2.0, 1.0, 0.5, 3.0];
        let bs = matmul(&a, &xs, 3, 2);
        let mut sols = bs.clone();
        lu_solve_columns(&lu, 3, &piv, &mut sols, 2);
        for (s, e) in sols.iter().zip(xs) {
            assert!((s - e).abs() < 1e-14);
        }
    }

    #[test]
    fn reports_singular_matrices() {
        let mut a = [1.0, 2.0, 2.0, 4.0];
        let mut piv = [0; 2];
        assert!(!lu_factor(&mut a, 2, &mut piv));
    }
}
