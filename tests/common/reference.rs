//! Hand-written reduced equations, typed in from docs/model.md (two-link sleigh) and
//! from the textbook (single-link Chaplygin sleigh), independently of the generator. Tests and
//! benchmarks compare the generated models against these.

/// The two-link sleigh in the study's scaling. Parameter order as in models/two_link_sleigh.toml:
/// eps, gamma, r, alpha, c, A, Omega.
pub mod two_link {
    pub struct Geometry {
        pub m1: f64,
        pub m2: f64,
        pub m: f64,
        pub a: f64,
        pub b: f64,
        pub d: f64,
        pub i1: f64,
        pub i2: f64,
        pub k: f64,
        pub c: f64,
        pub amp: f64,
        pub omega: f64,
    }

    impl Geometry {
        pub fn from_params(p: &[f64]) -> Self {
            let (eps, gamma, r, alpha, c, amp, omega) = (p[0], p[1], p[2], p[3], p[4], p[5], p[6]);
            let m1 = eps;
            let m2 = 1.0 - eps;
            Geometry {
                m1,
                m2,
                m: m1 + m2,
                a: 2.0 * eps,
                b: eps,
                d: 1.0 - eps,
                i1: gamma * m1 * (16.0 * eps * eps + r * r),
                i2: gamma * m2 * (16.0 * (1.0 - eps) * (1.0 - eps) + r * r),
                k: alpha * alpha,
                c,
                amp,
                omega,
            }
        }
    }

    pub fn mass_matrix(p: &[f64], s: &[f64]) -> [[f64; 4]; 4] {
        let q = Geometry::from_params(p);
        let delta = s[3];
        let n12 = -q.m2 * q.d * delta.sin();
        let n22 =
            q.i1 + q.i2 + q.m1 * q.b * q.b + q.m2 * (q.a * q.a + q.d * q.d) + 2.0 * q.m2 * q.a * q.d * delta.cos();
        let n23 = q.i2 + q.m2 * q.d * q.d + q.m2 * q.a * q.d * delta.cos();
        let n33 = q.i2 + q.m2 * q.d * q.d;
        [
            [q.m, n12, n12, 0.0],
            [n12, n22, n23, 0.0],
            [n12, n23, n33, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }

    pub fn g(p: &[f64], s: &[f64]) -> [f64; 4] {
        let q = Geometry::from_params(p);
        let (u, w1, w2, delta) = (s[0], s[1], s[2], s[3]);
        let (sd, cd) = delta.sin_cos();
        let mb = q.m1 * q.b + q.m2 * q.a;
        [
            mb * w1 * w1 + q.m2 * q.d * cd * (w1 + w2) * (w1 + w2) - q.c * u,
            q.m2 * q.a * q.d * sd * w2 * (2.0 * w1 + w2) - (mb + q.m2 * q.d * cd) * w1 * u - q.c * w1,
            -q.m2 * q.d * cd * w1 * u - q.m2 * q.a * q.d * sd * w1 * w1 - q.k * delta - q.c * w2,
            w2,
        ]
    }

    pub fn f(p: &[f64], t: f64) -> [f64; 4] {
        let q = Geometry::from_params(p);
        [0.0, 0.0, q.amp * (q.omega * t).sin(), 0.0]
    }

    pub fn rhs(p: &[f64], t: f64, s: &[f64]) -> [f64; 4] {
        let n = mass_matrix(p, s);
        let g = g(p, s);
        let f = f(p, t);
        let b = [g[0] + f[0], g[1] + f[1], g[2] + f[2], g[3] + f[3]];
        super::solve(n, b)
    }

    pub fn energy(p: &[f64], s: &[f64]) -> f64 {
        let q = Geometry::from_params(p);
        let (u, w1, w2, delta) = (s[0], s[1], s[2], s[3]);
        let w = w1 + w2;
        0.5 * q.m * u * u
            + 0.5 * (q.i1 + q.m1 * q.b * q.b + q.m2 * q.a * q.a) * w1 * w1
            + 0.5 * (q.i2 + q.m2 * q.d * q.d) * w * w
            + q.m2 * q.a * q.d * delta.cos() * w1 * w
            - q.m2 * q.d * delta.sin() * u * w
            + 0.5 * q.k * delta * delta
    }

    pub fn power(p: &[f64], t: f64, s: &[f64]) -> f64 {
        let q = Geometry::from_params(p);
        let (u, w1, w2) = (s[0], s[1], s[2]);
        -q.c * (u * u + w1 * w1 + w2 * w2) + q.amp * (q.omega * t).sin() * w2
    }
}

/// The classic Chaplygin sleigh (Bloch, Nonholonomic Mechanics and Control): parameters
/// m, I, a, c; state (u, w).
pub mod chaplygin {
    pub fn mass_matrix(p: &[f64], _s: &[f64]) -> [[f64; 2]; 2] {
        let (m, i, a) = (p[0], p[1], p[2]);
        [[m, 0.0], [0.0, i + m * a * a]]
    }

    pub fn g(p: &[f64], s: &[f64]) -> [f64; 2] {
        let (m, a, c) = (p[0], p[2], p[3]);
        let (u, w) = (s[0], s[1]);
        [m * a * w * w - c * u, -m * a * u * w - c * w]
    }

    pub fn rhs(p: &[f64], s: &[f64]) -> [f64; 2] {
        let n = mass_matrix(p, s);
        let g = g(p, s);
        [g[0] / n[0][0], g[1] / n[1][1]]
    }

    pub fn energy(p: &[f64], s: &[f64]) -> f64 {
        let (m, i, a) = (p[0], p[1], p[2]);
        let (u, w) = (s[0], s[1]);
        0.5 * m * u * u + 0.5 * (i + m * a * a) * w * w
    }

    pub fn power(p: &[f64], s: &[f64]) -> f64 {
        let c = p[3];
        -c * (s[0] * s[0] + s[1] * s[1])
    }
}

/// Gaussian elimination with partial pivoting, written out separately from the library's LU.
pub fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> [f64; N] {
    for k in 0..N {
        let p = (k..N)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap_or(k);
        a.swap(k, p);
        b.swap(k, p);
        for i in (k + 1)..N {
            let l = a[i][k] / a[k][k];
            for j in k..N {
                a[i][j] -= l * a[k][j];
            }
            b[i] -= l * b[k];
        }
    }
    let mut x = [0.0; N];
    for i in (0..N).rev() {
        let s: f64 = ((i + 1)..N).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    x
}
