//! A numerical evaluator of spec expressions that shares nothing with the symbolic core: it walks
//! the resolved `model_spec::Expr` trees in complex floating point, so that a refusal of the
//! generator can be checked against values computed another way.
//!
//! Complex arithmetic is there for the complex step, `f'(x) = Im f(x + i h) / h`, which has no
//! cancellation and so gives first derivatives to rounding. It serves for one derivative only
//! (the outermost); derivatives inside it are central differences with Richardson extrapolation,
//! or exact differences where the function is known affine or quadratic in that variable.

use model_spec::{BinOp, Expr, ExprKind, Func, Kinetic, Name, RawExpr, RawKind, Spec};
use num_traits::ToPrimitive;
use std::ops::{Add, Div, Mul, Neg, Sub};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C {
    pub re: f64,
    pub im: f64,
}

pub fn c(re: f64) -> C {
    C { re, im: 0.0 }
}

impl Add for C {
    type Output = C;
    fn add(self, o: C) -> C {
        C {
            re: self.re + o.re,
            im: self.im + o.im,
        }
    }
}
impl Sub for C {
    type Output = C;
    fn sub(self, o: C) -> C {
        C {
            re: self.re - o.re,
            im: self.im - o.im,
        }
    }
}
impl Mul for C {
    type Output = C;
    fn mul(self, o: C) -> C {
        C {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
}
impl Div for C {
    type Output = C;
    fn div(self, o: C) -> C {
        let d = o.re * o.re + o.im * o.im;
        C {
            re: (self.re * o.re + self.im * o.im) / d,
            im: (self.im * o.re - self.re * o.im) / d,
        }
    }
}
impl Neg for C {
    type Output = C;
    fn neg(self) -> C {
        C {
            re: -self.re,
            im: -self.im,
        }
    }
}

impl C {
    pub fn scale(self, k: f64) -> C {
        C {
            re: self.re * k,
            im: self.im * k,
        }
    }
    fn exp(self) -> C {
        let r = self.re.exp();
        C {
            re: r * self.im.cos(),
            im: r * self.im.sin(),
        }
    }
    fn ln(self) -> C {
        C {
            re: self.re.hypot(self.im).ln(),
            im: self.im.atan2(self.re),
        }
    }
    fn sin(self) -> C {
        C {
            re: self.re.sin() * self.im.cosh(),
            im: self.re.cos() * self.im.sinh(),
        }
    }
    fn cos(self) -> C {
        C {
            re: self.re.cos() * self.im.cosh(),
            im: -self.re.sin() * self.im.sinh(),
        }
    }
    fn sqrt(self) -> C {
        if self.im == 0.0 {
            // A real square root of a negative number is outside the domain: NaN, as in f64.
            return c(self.re.sqrt());
        }
        let r = self.re.hypot(self.im);
        let re = ((r + self.re) / 2.0).sqrt();
        let im = ((r - self.re) / 2.0).sqrt().copysign(self.im);
        C { re, im }
    }
    /// |x| continued analytically near a real point off zero, which is what the complex step
    /// needs: the sign of the real part decides.
    fn abs(self) -> C {
        if self.re < 0.0 { -self } else { self }
    }
    fn powi(self, n: i64) -> C {
        let mut out = c(1.0);
        for _ in 0..n.unsigned_abs() {
            out = out * self;
        }
        if n < 0 { c(1.0) / out } else { out }
    }
    fn pow(self, e: C) -> C {
        if e.im == 0.0 && e.re.fract() == 0.0 && e.re.abs() <= 64.0 {
            return self.powi(e.re as i64);
        }
        if self.im == 0.0 && e.im == 0.0 {
            return c(self.re.powf(e.re));
        }
        (e * self.ln()).exp()
    }
}

/// Values of every kind of name; definitions are evaluated from them.
#[derive(Clone, Debug)]
pub struct Point {
    pub params: Vec<C>,
    pub q: Vec<C>,
    pub qdot: Vec<C>,
    pub nu: Vec<C>,
    pub shape: Vec<C>,
    pub t: C,
}

/// A variable of a [`Point`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Slot {
    Param(usize),
    Q(usize),
    Qdot(usize),
    Nu(usize),
    Shape(usize),
    T,
}

impl Point {
    pub fn get_mut(&mut self, s: Slot) -> &mut C {
        match s {
            Slot::Param(i) => &mut self.params[i],
            Slot::Q(i) => &mut self.q[i],
            Slot::Qdot(i) => &mut self.qdot[i],
            Slot::Nu(i) => &mut self.nu[i],
            Slot::Shape(i) => &mut self.shape[i],
            Slot::T => &mut self.t,
        }
    }
    pub fn with(&self, s: Slot, v: C) -> Point {
        let mut p = self.clone();
        *p.get_mut(s) = v;
        p
    }
}

/// Every variable that a name of a witness may denote. A shape variable may share its name with
/// a coordinate (`shape = { x = "x" }`); then both get the value.
pub fn slots_named(spec: &Spec, name: &str) -> Vec<Slot> {
    let mut out = Vec::new();
    let r = &spec.reduction;
    out.extend(spec.parameters.iter().position(|p| p.name == name).map(Slot::Param));
    out.extend(spec.coordinates.iter().position(|p| p.name == name).map(Slot::Q));
    out.extend(spec.coordinate_rates.iter().position(|p| p == name).map(Slot::Qdot));
    out.extend(r.velocities.iter().position(|p| p.name == name).map(Slot::Nu));
    out.extend(r.shape.iter().position(|p| p.name == name).map(Slot::Shape));
    if name == "t" {
        out.push(Slot::T);
    }
    out
}

pub fn eval(spec: &Spec, e: &Expr, p: &Point) -> C {
    match &e.kind {
        ExprKind::Number(r) => c(r.to_f64().expect("a finite literal")),
        ExprKind::Name(n) => match *n {
            Name::Parameter(i) => p.params[i],
            Name::Definition(i) => eval(spec, &spec.definitions[i].expr, p),
            Name::Coordinate(i) => p.q[i],
            Name::CoordinateRate(i) => p.qdot[i],
            Name::Velocity(i) => p.nu[i],
            Name::Shape(i) => p.shape[i],
            Name::Time => p.t,
            Name::Pi => c(std::f64::consts::PI),
        },
        ExprKind::Neg(a) => -eval(spec, a, p),
        ExprKind::Binary(op, a, b) => {
            let (x, y) = (eval(spec, a, p), eval(spec, b, p));
            match op {
                BinOp::Add => x + y,
                BinOp::Sub => x - y,
                BinOp::Mul => x * y,
                BinOp::Div => x / y,
                BinOp::Pow => x.pow(y),
            }
        }
        ExprKind::Call(f, a) => {
            let x = eval(spec, a, p);
            match f {
                Func::Sin => x.sin(),
                Func::Cos => x.cos(),
                Func::Tan => x.sin() / x.cos(),
                Func::Exp => x.exp(),
                Func::Ln => x.ln(),
                Func::Sqrt => x.sqrt(),
                Func::Abs => x.abs(),
            }
        }
    }
}

const STEP: f64 = 1e-30;

/// `d f / d slot` at a real point, by the complex step.
pub fn complex_step(p: &Point, s: Slot, f: impl Fn(&Point) -> C) -> f64 {
    let mut q = p.clone();
    q.get_mut(s).im += STEP;
    f(&q).im / STEP
}

/// `d/de f(e)` at `e = 0` by central differences, Richardson-extrapolated over three halvings
/// (error of order h^6 plus rounding of order eps / h); `f` may be complex, so that the result can
/// itself be differentiated by a complex step.
pub fn richardson(f: impl Fn(f64) -> C) -> C {
    let h = 1e-2;
    let d = |h: f64| (f(h) - f(-h)).scale(0.5 / h);
    let (d1, d2, d3) = (d(h), d(h / 2.0), d(h / 4.0));
    let r1 = (d2.scale(4.0) - d1).scale(1.0 / 3.0);
    let r2 = (d3.scale(4.0) - d2).scale(1.0 / 3.0);
    (r2.scale(16.0) - r1).scale(1.0 / 15.0)
}

/// `q_dot_i` of the kinematics at `p` (its `nu` and `q`).
pub fn rate(spec: &Spec, i: usize, p: &Point) -> C {
    eval(spec, &spec.reduction.kinematics[i], p)
}

/// Column `a` of `S` at `p`: exact differences, the kinematics being affine in `nu` (the
/// generator refuses them otherwise, before anything that uses this).
pub fn s_column(spec: &Spec, a: usize, p: &Point) -> Vec<C> {
    let n = spec.coordinates.len();
    let up = p.with(Slot::Nu(a), p.nu[a] + c(1.0));
    let down = p.with(Slot::Nu(a), p.nu[a] - c(1.0));
    (0..n)
        .map(|i| (rate(spec, i, &up) - rate(spec, i, &down)).scale(0.5))
        .collect()
}

/// The kinetic energy at `p` with the coordinate rates `qdot`, in any of the three forms.
pub fn kinetic(spec: &Spec, p: &Point, qdot: &[C]) -> C {
    let at = Point {
        qdot: qdot.to_vec(),
        ..p.clone()
    };
    let n = spec.coordinates.len();
    match &spec.kinetic {
        Kinetic::Expression(e) => eval(spec, e, &at),
        Kinetic::MassMatrix { rows, .. } => {
            let mut t = c(0.0);
            for i in 0..n {
                for j in 0..n {
                    t = t + qdot[i] * eval(spec, &rows[i][j], &at) * qdot[j];
                }
            }
            t.scale(0.5)
        }
        Kinetic::Bodies(bodies) => {
            // d r/dt = sum_k (d r/d q_k) q_dot_k, the partials by Richardson.
            let along = |e: &Expr| {
                (0..n).fold(c(0.0), |acc, k| {
                    let d = richardson(|h| eval(spec, e, &at.with(Slot::Q(k), at.q[k] + c(h))));
                    acc + d * qdot[k]
                })
            };
            bodies.iter().fold(c(0.0), |acc, b| {
                let vx = along(&b.position[0]);
                let vy = along(&b.position[1]);
                let w = along(&b.angle);
                let m = eval(spec, &b.mass, &at);
                let i = eval(spec, &b.inertia, &at);
                acc + (m * (vx * vx + vy * vy) + i * w * w).scale(0.5)
            })
        }
    }
}

/// The rows of `[E_group; C]` and the offsets `[0; s0]` of the system `[E_group; C] q = [g; s - s0]`
/// that the affine shape definitions `s = C q + s0` and the group coordinates `g` make, read off
/// by evaluating the shapes at `q = 0` and at the unit vectors.
pub fn shape_system(spec: &Spec, p: &Point) -> (Vec<Vec<f64>>, Vec<f64>) {
    let n = spec.coordinates.len();
    let red = &spec.reduction;
    let zero = Point {
        q: vec![c(0.0); n],
        ..p.clone()
    };
    let mut rows: Vec<Vec<f64>> = red
        .group
        .iter()
        .map(|(g, _)| (0..n).map(|j| if j == *g { 1.0 } else { 0.0 }).collect())
        .collect();
    let mut offsets = vec![0.0; red.group.len()];
    for shape in &red.shape {
        let offset = eval(spec, &shape.expr, &zero).re;
        let at_unit = |j: usize| eval(spec, &shape.expr, &zero.with(Slot::Q(j), c(1.0))).re;
        rows.push((0..n).map(|j| at_unit(j) - offset).collect());
        offsets.push(offset);
    }
    (rows, offsets)
}

/// `q(g, s)`: the coordinates from the group coordinates (their entries of `p.q`) and the shape
/// variables, solving [`shape_system`] numerically (the generator solves it exactly). Returns
/// `p` with its `q` replaced.
pub fn coordinates_of_shapes(spec: &Spec, p: &Point) -> Point {
    let n = spec.coordinates.len();
    let red = &spec.reduction;
    let (mut a, offsets) = shape_system(spec, p);
    let mut rhs: Vec<C> = red.group.iter().map(|(g, _)| p.q[*g]).collect();
    rhs.extend(p.shape.iter().zip(&offsets[red.group.len()..]).map(|(s, o)| *s - c(*o)));
    // Gauss-Jordan with partial pivoting; the generator has already found the system regular.
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
            .unwrap();
        a.swap(col, pivot);
        rhs.swap(col, pivot);
        let pivot_row = a[col].clone();
        for r in 0..n {
            if r != col {
                let f = a[r][col] / pivot_row[col];
                a[r].iter_mut().zip(&pivot_row).for_each(|(x, p)| *x -= f * p);
                rhs[r] = rhs[r] - rhs[col].scale(f);
            }
        }
    }
    Point {
        q: (0..n).map(|i| rhs[i].scale(1.0 / a[i][i])).collect(),
        ..p.clone()
    }
}

/// The rank of real vectors by twice-orthogonalised Gram-Schmidt, a vector counting when more
/// than `1e-8` of it is left.
pub fn rank(vectors: &[Vec<f64>]) -> usize {
    let mut basis: Vec<Vec<f64>> = Vec::new();
    for v in vectors {
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut r = v.clone();
        for _ in 0..2 {
            for b in &basis {
                let d: f64 = r.iter().zip(b).map(|(x, y)| x * y).sum();
                r.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
            }
        }
        let rest = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > 0.0 && rest > 1e-8 * norm {
            r.iter_mut().for_each(|x| *x /= rest);
            basis.push(r);
        }
    }
    basis.len()
}

/// An expression printed in a message (names as the spec declares them, no definitions), as a
/// resolved tree of `spec` to evaluate; `None` when it does not parse or names something else.
pub fn printed_expression(spec: &Spec, text: &str) -> Option<Expr> {
    let raw = model_spec::parse_expression(text).ok()?;
    resolve(spec, &raw)
}

fn name_of(spec: &Spec, n: &str) -> Option<Name> {
    let r = &spec.reduction;
    let find = |names: Vec<&str>| names.iter().position(|x| *x == n);
    find(spec.parameters.iter().map(|p| p.name.as_str()).collect())
        .map(Name::Parameter)
        .or_else(|| find(spec.coordinates.iter().map(|p| p.name.as_str()).collect()).map(Name::Coordinate))
        .or_else(|| find(spec.coordinate_rates.iter().map(String::as_str).collect()).map(Name::CoordinateRate))
        .or_else(|| find(r.velocities.iter().map(|p| p.name.as_str()).collect()).map(Name::Velocity))
        .or_else(|| find(r.shape.iter().map(|p| p.name.as_str()).collect()).map(Name::Shape))
        .or_else(|| (n == "t").then_some(Name::Time))
        .or_else(|| (n == "pi").then_some(Name::Pi))
}

fn resolve(spec: &Spec, raw: &RawExpr) -> Option<Expr> {
    let kind = match &raw.kind {
        RawKind::Number(r) => ExprKind::Number(r.clone()),
        RawKind::Name(n) => ExprKind::Name(name_of(spec, n)?),
        RawKind::Neg(a) => ExprKind::Neg(Box::new(resolve(spec, a)?)),
        RawKind::Binary(op, a, b) => ExprKind::Binary(*op, Box::new(resolve(spec, a)?), Box::new(resolve(spec, b)?)),
        RawKind::Call(f, a) => ExprKind::Call(*f, Box::new(resolve(spec, a)?)),
    };
    Some(Expr { kind, span: raw.span })
}
