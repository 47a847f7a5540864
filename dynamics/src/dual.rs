//! The scalar the physics is written over: [`Real`], implemented by `f64` (simulation) and by the
//! forward-mode dual number [`Dual`] (exact directional derivatives, model §13.1).
//!
//! Why an own dual type rather than a crate: the one release of `num-dual` built on our nalgebra
//! (0.16 on nalgebra 0.35) needs a newer Rust than the workspace's `rust-version`, and it would
//! make the physics generic over simba's `RealField`, whose sixty-odd methods for `f64` are simba's
//! and not necessarily the calls the physics makes today. [`Real`] has only the dozen operations
//! the physics uses, and its `f64` implementation forwards each to the very `f64` method the
//! code called before it was generic, so the simulation's results stay bit for bit what they were.
//! [`Dual`] keeps its derivative part as a plain `[f64; N]` (`Copy`, no allocation, no `Option`),
//! so one pass with `N` = 29 seeds gives the whole Jacobian.
//!
//! Branches follow the real part: a comparison, `clamp`, `min` or `abs` looks at the value only
//! and passes on the derivative of the branch taken (a clamped value beyond its limit has
//! derivative 0).

use nalgebra::{
    ClosedAddAssign, ClosedDivAssign, ClosedMulAssign, ClosedSubAssign, Matrix3, Scalar, Vector3,
};
use num_traits::{One, Zero};
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar the physics can be evaluated in: `f64`, or a [`Dual`] that carries derivatives.
///
/// Arithmetic with a plain `f64` parameter is written `x * c`, `x + c` (the scalar on the right),
/// which costs a dual number one pass over its derivatives instead of the two of a product of
/// two duals; IEEE addition and multiplication commute exactly, so for `f64` it is the same
/// operation as `c * x`.
pub trait Real:
    Scalar
    + Copy
    + Zero
    + One
    + ClosedAddAssign
    + ClosedSubAssign
    + ClosedMulAssign
    + ClosedDivAssign
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant (zero derivative).
    fn cst(x: f64) -> Self;
    /// The value (the real part).
    fn re(self) -> f64;
    /// Whether the value and every derivative are zero: a term skipped for a zero input is
    /// skipped only when its derivative vanishes too.
    fn is_exact_zero(self) -> bool;
    /// |x|.
    fn abs(self) -> Self;
    /// √x.
    fn sqrt(self) -> Self;
    /// eˣ.
    fn exp(self) -> Self;
    /// tanh x.
    fn tanh(self) -> Self;
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
    /// cos x.
    fn cos(self) -> Self;
    /// atan2(self, x), the angle of (x, self).
    fn atan2(self, x: Self) -> Self;
    /// asin x.
    fn asin(self) -> Self;
    /// x clamped to [lo, hi].
    fn clamp(self, lo: f64, hi: f64) -> Self;
    /// min(x, c) with a constant c.
    fn min(self, c: f64) -> Self;

    /// The product m v. The default is nalgebra's, which `f64` keeps, so that the simulation
    /// computes exactly what it did; [`Dual`] overrides it with sums of products in one pass over
    /// the derivatives (nalgebra's generic product multiplies every term by α = 1 and β, which
    /// costs a dual number two more products each).
    #[inline(always)]
    fn mat_vec(m: &Matrix3<Self>, v: &Vector3<Self>) -> Vector3<Self> {
        m * v
    }

    /// The product −m v, as [`Real::mat_vec`] (the default negates m first, as the code did).
    #[inline(always)]
    fn neg_mat_vec(m: &Matrix3<Self>, v: &Vector3<Self>) -> Vector3<Self> {
        -m * v
    }

    /// The product a b, as [`Real::mat_vec`].
    #[inline(always)]
    fn mat_mat(a: &Matrix3<Self>, b: &Matrix3<Self>) -> Matrix3<Self> {
        a * b
    }
}

impl Real for f64 {
    #[inline(always)]
    fn cst(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn is_exact_zero(self) -> bool {
        self == 0.0
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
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
    fn tanh(self) -> Self {
        f64::tanh(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    #[inline(always)]
    fn asin(self) -> Self {
        f64::asin(self)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn min(self, c: f64) -> Self {
        f64::min(self, c)
    }
}

/// A forward-mode dual number x + Σ εᵢ dᵢ with `N` directions (ε² = 0): the value `re` and its
/// derivatives `eps[i]` along `N` seed directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub re: f64,
    /// The derivatives along the seed directions.
    pub eps: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A constant: value `re`, every derivative zero.
    #[inline]
    pub fn constant(re: f64) -> Self {
        Dual { re, eps: [0.0; N] }
    }

    /// The independent variable of direction `k`: value `re`, derivative 1 along `k` only.
    #[inline]
    pub fn variable(re: f64, k: usize) -> Self {
        let mut eps = [0.0; N];
        eps[k] = 1.0;
        Dual { re, eps }
    }

    /// The value `re` with the chain rule's factor `d` (f(x) for f' = d): eps = d · x.eps.
    #[inline(always)]
    fn chain(mut self, re: f64, d: f64) -> Self {
        for i in 0..N {
            self.eps[i] *= d;
        }
        self.re = re;
        self
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, b: Self) -> Self {
        self += b;
        self
    }
}

impl<const N: usize> AddAssign for Dual<N> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        self.re += b.re;
        for i in 0..N {
            self.eps[i] += b.eps[i];
        }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, b: Self) -> Self {
        self -= b;
        self
    }
}

impl<const N: usize> SubAssign for Dual<N> {
    #[inline(always)]
    fn sub_assign(&mut self, b: Self) {
        self.re -= b.re;
        for i in 0..N {
            self.eps[i] -= b.eps[i];
        }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(mut self, b: Self) -> Self {
        self *= b;
        self
    }
}

impl<const N: usize> MulAssign for Dual<N> {
    #[inline(always)]
    fn mul_assign(&mut self, b: Self) {
        // (a + a'ε)(b + b'ε) = ab + (a'b + ab')ε
        for i in 0..N {
            self.eps[i] = self.eps[i] * b.re + self.re * b.eps[i];
        }
        self.re *= b.re;
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(mut self, b: Self) -> Self {
        self /= b;
        self
    }
}

impl<const N: usize> DivAssign for Dual<N> {
    #[inline(always)]
    fn div_assign(&mut self, b: Self) {
        // (a/b)' = (a' − (a/b) b') / b
        let q = self.re / b.re;
        let inv = 1.0 / b.re;
        for i in 0..N {
            self.eps[i] = (self.eps[i] - q * b.eps[i]) * inv;
        }
        self.re = q;
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(mut self) -> Self {
        self.re = -self.re;
        for i in 0..N {
            self.eps[i] = -self.eps[i];
        }
        self
    }
}

impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, c: f64) -> Self {
        self.re += c;
        self
    }
}

impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, c: f64) -> Self {
        self.re -= c;
        self
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, c: f64) -> Self {
        self.chain(self.re * c, c)
    }
}

impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, c: f64) -> Self {
        self.chain(self.re / c, 1.0 / c)
    }
}

impl<const N: usize> Zero for Dual<N> {
    #[inline(always)]
    fn zero() -> Self {
        Self::constant(0.0)
    }
    #[inline(always)]
    fn is_zero(&self) -> bool {
        self.is_exact_zero()
    }
}

impl<const N: usize> One for Dual<N> {
    #[inline(always)]
    fn one() -> Self {
        Self::constant(1.0)
    }
}

impl<const N: usize> Real for Dual<N> {
    #[inline(always)]
    fn cst(x: f64) -> Self {
        Self::constant(x)
    }
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline(always)]
    fn is_exact_zero(self) -> bool {
        self.re == 0.0 && self.eps.iter().all(|&e| e == 0.0)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        let d = if self.re < 0.0 { -1.0 } else { 1.0 };
        self.chain(self.re.abs(), d)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        self.chain(s, 0.5 / s)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e)
    }
    #[inline(always)]
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        self.chain(t, 1.0 - t * t)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline(always)]
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy − y dx) / (x² + y²)
        let (y, xr) = (self.re, x.re);
        let r2 = xr * xr + y * y;
        let (a, b) = (xr / r2, -y / r2);
        let mut out = self;
        for i in 0..N {
            out.eps[i] = a * self.eps[i] + b * x.eps[i];
        }
        out.re = y.atan2(xr);
        out
    }
    #[inline(always)]
    fn asin(self) -> Self {
        self.chain(self.re.asin(), 1.0 / (1.0 - self.re * self.re).sqrt())
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        if self.re < lo {
            Self::constant(lo)
        } else if self.re > hi {
            Self::constant(hi)
        } else {
            self
        }
    }
    #[inline(always)]
    fn min(self, c: f64) -> Self {
        if self.re <= c {
            self
        } else {
            Self::constant(c)
        }
    }
    #[inline]
    fn mat_vec(m: &Matrix3<Self>, v: &Vector3<Self>) -> Vector3<Self> {
        Vector3::from_fn(|i, _| dot3([&m[(i, 0)], &m[(i, 1)], &m[(i, 2)]], [&v.x, &v.y, &v.z]))
    }
    #[inline]
    fn neg_mat_vec(m: &Matrix3<Self>, v: &Vector3<Self>) -> Vector3<Self> {
        Vector3::from_fn(|i, _| -dot3([&m[(i, 0)], &m[(i, 1)], &m[(i, 2)]], [&v.x, &v.y, &v.z]))
    }
    #[inline]
    fn mat_mat(a: &Matrix3<Self>, b: &Matrix3<Self>) -> Matrix3<Self> {
        Matrix3::from_fn(|i, j| {
            dot3(
                [&a[(i, 0)], &a[(i, 1)], &a[(i, 2)]],
                [&b[(0, j)], &b[(1, j)], &b[(2, j)]],
            )
        })
    }
}

/// a₀b₀ + a₁b₁ + a₂b₂ of dual numbers, the derivatives in one pass.
#[inline(always)]
fn dot3<const N: usize>(a: [&Dual<N>; 3], b: [&Dual<N>; 3]) -> Dual<N> {
    let mut out = Dual::constant(a[0].re * b[0].re + a[1].re * b[1].re + a[2].re * b[2].re);
    for i in 0..N {
        out.eps[i] = a[0].re * b[0].eps[i]
            + a[0].eps[i] * b[0].re
            + a[1].re * b[1].eps[i]
            + a[1].eps[i] * b[1].re
            + a[2].re * b[2].eps[i]
            + a[2].eps[i] * b[2].re;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each operation's derivative against a central difference of its `f64` form.
    #[test]
    fn each_operation_differentiates_like_its_f64_form() {
        type D = Dual<2>;
        type Unary = (&'static str, fn(D) -> D, fn(f64) -> f64);
        type Binary = (&'static str, fn(D, D) -> D, fn(f64, f64) -> f64);
        let h = 1e-6;
        let close = |ad: f64, fd: f64| (ad - fd).abs() < 1e-7 * (1.0 + fd.abs());
        let unary: [Unary; 9] = [
            ("abs", |x| x.abs(), f64::abs),
            ("sqrt", |x| x.sqrt(), f64::sqrt),
            ("exp", |x| x.exp(), f64::exp),
            ("tanh", |x| x.tanh(), f64::tanh),
            ("sin", |x| x.sin_cos().0, f64::sin),
            ("cos", |x| x.sin_cos().1, f64::cos),
            ("cos", |x| x.cos(), f64::cos),
            ("asin", |x| x.asin(), f64::asin),
            ("clamp", |x| x.clamp(-0.2, 0.5), |x| x.clamp(-0.2, 0.5)),
        ];
        for x0 in [0.31, 0.77, -0.45] {
            for (name, f, g) in unary {
                let x0 = if name == "sqrt" { x0.abs() } else { x0 };
                let ad = f(D::variable(x0, 0));
                assert_eq!(ad.re.to_bits(), g(x0).to_bits(), "{name} value");
                let fd = (g(x0 + h) - g(x0 - h)) / (2.0 * h);
                assert!(close(ad.eps[0], fd), "{name}({x0}): {} vs {fd}", ad.eps[0]);
                assert_eq!(ad.eps[1], 0.0);
            }
        }
        // Binary operations in both directions at once.
        let (a, b) = (D::variable(0.7, 0), D::variable(-1.3, 1));
        let binary: [Binary; 5] = [
            ("+", |a, b| a + b, |a, b| a + b),
            ("-", |a, b| a - b, |a, b| a - b),
            ("*", |a, b| a * b, |a, b| a * b),
            ("/", |a, b| a / b, |a, b| a / b),
            ("atan2", |a, b| a.atan2(b), f64::atan2),
        ];
        for (name, f, g) in binary {
            let ad = f(a, b);
            assert_eq!(ad.re.to_bits(), g(a.re, b.re).to_bits(), "{name} value");
            let da = (g(a.re + h, b.re) - g(a.re - h, b.re)) / (2.0 * h);
            let db = (g(a.re, b.re + h) - g(a.re, b.re - h)) / (2.0 * h);
            assert!(close(ad.eps[0], da) && close(ad.eps[1], db), "{name}");
        }
        // Mixed with a constant, and the branches that follow the value.
        assert_eq!((a * 3.0).eps, [3.0, 0.0]);
        assert_eq!((a / 2.0).eps, [0.5, 0.0]);
        assert_eq!((a + 2.0).eps, a.eps);
        assert_eq!((b - 2.0).re, -3.3);
        assert_eq!(a.min(0.0), D::constant(0.0));
        assert_eq!(b.min(0.0), b);
        assert_eq!(a.clamp(0.0, 0.5), D::constant(0.5));
        assert!(!D::variable(0.0, 1).is_exact_zero() && D::constant(0.0).is_exact_zero());
    }

    /// The dual number's own matrix products against nalgebra's generic ones, which `f64` uses.
    #[test]
    fn the_lean_matrix_products_are_nalgebras() {
        type D = Dual<3>;
        let d = |k: usize| {
            let mut x = D::variable(0.3 * k as f64 - 1.1, k % 3);
            x.eps[(k + 1) % 3] = 0.1 * k as f64;
            x
        };
        let a = Matrix3::from_fn(|i, j| d(3 * i + j));
        let b = Matrix3::from_fn(|i, j| d(2 * i + j + 4));
        let v = Vector3::from_fn(|i, _| d(i + 5));
        let close = |x: &D, y: &D| {
            (x.re - y.re).abs() < 1e-14
                && x.eps.iter().zip(y.eps).all(|(p, q)| (p - q).abs() < 1e-14)
        };
        let pairs = [
            (D::mat_vec(&a, &v), a * v),
            (D::neg_mat_vec(&a, &v), -a * v),
        ];
        for (lean, generic) in pairs {
            assert!(lean.iter().zip(generic.iter()).all(|(x, y)| close(x, y)));
        }
        let (lean, generic) = (D::mat_mat(&a, &b), a * b);
        assert!(lean.iter().zip(generic.iter()).all(|(x, y)| close(x, y)));
    }
}
