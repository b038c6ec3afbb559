//! The small dense helpers of the crate on row-major slices (`a[i * n + j]`): products,
//! transposes, dot products and Euclidean norms, written once. Each sums in index order, so
//! that results do not depend on which caller computes them. (The variational equations keep
//! their own in-place product, specialised for the constant small sizes of the hot loop.)

/// `a b` for row-major `n x n` matrices.
pub fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            let aik = a[i * n + k];
            for j in 0..n {
                c[i * n + j] += aik * b[k * n + j];
            }
        }
    }
    c
}

/// `a^T` for a row-major `n x n` matrix.
pub fn transpose(a: &[f64], n: usize) -> Vec<f64> {
    let mut t = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            t[j * n + i] = a[i * n + j];
        }
    }
    t
}

/// `a . b` over the shorter of the two.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `|a|_2`, unscaled (the vectors of the crate are far from overflow).
pub fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// A work vector of `len` reals, on the stack when `len <= N`: the small systems of Newton
/// iterations and condition estimates then allocate nothing.
pub(crate) enum Work<const N: usize> {
    Stack([f64; N], usize),
    Heap(Vec<f64>),
}

impl<const N: usize> Work<N> {
    /// `len` copies of `value`.
    pub(crate) fn filled(len: usize, value: f64) -> Self {
        if len <= N {
            Work::Stack([value; N], len)
        } else {
            Work::Heap(vec![value; len])
        }
    }
}

impl<const N: usize> std::ops::Deref for Work<N> {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        match self {
            Work::Stack(a, len) => &a[..*len],
            Work::Heap(v) => v,
        }
    }
}

impl<const N: usize> std::ops::DerefMut for Work<N> {
    fn deref_mut(&mut self) -> &mut [f64] {
        match self {
            Work::Stack(a, len) => &mut a[..*len],
            Work::Heap(v) => v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_transposes_and_norms_of_small_matrices() {
        let (a, b) = ([1.0, 2.0, 3.0, 4.0], [0.0, 1.0, -1.0, 0.5]);
        assert_eq!(matmul(&a, &b, 2), vec![-2.0, 2.0, -4.0, 5.0]);
        // (a b)^T = b^T a^T.
        assert_eq!(
            transpose(&matmul(&a, &b, 2), 2),
            matmul(&transpose(&b, 2), &transpose(&a, 2), 2)
        );
        assert_eq!(dot(&a, &b), 1.0);
        assert_eq!(norm(&[3.0, 4.0]), 5.0);
    }
}
