//! The mathematical functions the FMU computes with, from one pure-Rust implementation on every
//! target: the `libm` crate (the Rust project's port of musl's libm). The platforms' own
//! libraries (glibc on Linux, the MinGW/UCRT functions on Windows, Apple's libm on macOS) differ
//! in the last bit of sin, cos and pow, which made a run on Windows drift from the same run on
//! Linux by 1e-12 after 2 s (issue 24). With these, linux64, win64 and both darwin64 slices
//! compute the same bits: the functions below use no platform-dependent branch (libm's only
//! architecture-specific code is `sqrt`, `fma` and `rint`, which IEEE 754 rounds exactly, and
//! none of these functions calls `fma`); Rust never contracts `a * b + c` into a fused
//! multiply-add on its own, and the crate calls `mul_add` nowhere. `clippy.toml` forbids the
//! standard library's methods that would reach the platform's libm, so a new call cannot slip in.

/// sin(x).
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos(x).
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// x^y.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// sqrt(x^2 + y^2) without overflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// A number with its first partial derivatives by `N` independent variables: forward-mode
/// automatic differentiation (Griewank and Walther, "Evaluating Derivatives", 2nd ed., SIAM
/// 2008, chapter 3). Each operation applies the chain rule, so a function written once in these
/// numbers gives its value and its exact Jacobian (the companions' equations do).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    pub value: f64,
    pub partials: [f64; N],
}

impl<const N: usize> Dual<N> {
    pub const fn constant(value: f64) -> Self {
        Dual { value, partials: [0.0; N] }
    }

    /// The independent variable `i` at `value`.
    pub fn variable(value: f64, i: usize) -> Self {
        let mut d = Self::constant(value);
        d.partials[i] = 1.0;
        d
    }

    /// `value`, whose derivative by this number is `slope`.
    fn chain(self, value: f64, slope: f64) -> Self {
        Dual { value, partials: self.partials.map(|p| p * slope) }
    }

    /// The square root; where its argument is a constant 0, a constant 0 (not 0/0).
    pub fn sqrt(self) -> Self {
        let root = self.value.sqrt();
        Dual { value: root, partials: self.partials.map(|p| if p == 0.0 { 0.0 } else { p / (2.0 * root) }) }
    }

    /// The larger of this and `bound`: this, or the constant `bound` (where they are equal too,
    /// so that a square root of it has a derivative there).
    pub fn max(self, bound: f64) -> Self {
        if self.value > bound {
            self
        } else {
            Self::constant(bound)
        }
    }

    /// Within [lo, hi]: this, or the bound it passes as a constant.
    pub fn clamp(self, lo: f64, hi: f64) -> Self {
        if self.value < lo {
            Self::constant(lo)
        } else if self.value > hi {
            Self::constant(hi)
        } else {
            self
        }
    }
}

impl<const N: usize> From<f64> for Dual<N> {
    fn from(value: f64) -> Self {
        Self::constant(value)
    }
}

/// The arithmetic of dual numbers, with each other and with plain numbers on either side.
macro_rules! dual_ops {
    ($($op:ident $f:ident: |$a:ident, $b:ident| $value:expr, $da:expr, $db:expr;)*) => {$(
        impl<const N: usize> std::ops::$op for Dual<N> {
            type Output = Self;
            // The chain rule: d(a op b) = (d op / d a) da + (d op / d b) db.
            #[allow(clippy::suspicious_arithmetic_impl)]
            fn $f(self, other: Self) -> Self {
                let ($a, $b) = (self.value, other.value);
                let (da, db) = ($da, $db);
                let partials = std::array::from_fn(|i| self.partials[i] * da + other.partials[i] * db);
                Dual { value: $value, partials }
            }
        }
        impl<const N: usize> std::ops::$op<f64> for Dual<N> {
            type Output = Self;
            fn $f(self, other: f64) -> Self {
                let ($a, $b) = (self.value, other);
                self.chain($value, $da)
            }
        }
        impl<const N: usize> std::ops::$op<Dual<N>> for f64 {
            type Output = Dual<N>;
            fn $f(self, other: Dual<N>) -> Dual<N> {
                let ($a, $b) = (self, other.value);
                other.chain($value, $db)
            }
        }
    )*};
}

dual_ops! {
    Add add: |a, b| a + b, 1.0, 1.0;
    Sub sub: |a, b| a - b, 1.0, -1.0;
    Mul mul: |a, b| a * b, b, a;
    Div div: |a, b| a / b, 1.0 / b, -a / (b * b);
}

impl<const N: usize> std::ops::Neg for Dual<N> {
    type Output = Self;
    fn neg(self) -> Self {
        self.chain(-self.value, -1.0)
    }
}

/// What the motor's equations compute with: plain numbers (the table) or dual numbers (the
/// drive, for its exact derivatives).
pub trait Scalar:
    Copy
    + From<f64>
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
    + std::ops::Mul<f64, Output = Self>
    + std::ops::Div<f64, Output = Self>
{
}

impl Scalar for f64 {}
impl<const N: usize> Scalar for Dual<N> {}

#[cfg(test)]
mod tests {
    #![allow(clippy::disallowed_methods)]
    use super::*;

    /// Against the platform's own libm (an independent implementation): within one unit in the
    /// last place, which both promise (musl's and glibc's sin, cos and pow are within 1 ulp).
    #[test]
    fn agrees_with_the_platform_libm_to_one_ulp() {
        let ulp = |a: f64, b: f64| (a - b).abs() <= f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        for k in -2000..=2000 {
            let x = k as f64 * 0.01237;
            assert!(ulp(sin(x), x.sin()), "sin {x}");
            assert!(ulp(cos(x), x.cos()), "cos {x}");
            assert_eq!(sin_cos(x), (sin(x), cos(x)));
            let y = x.abs() + 1e-3;
            assert!(ulp(powf(y, 1.0 / 6.0), y.powf(1.0 / 6.0)), "pow {y}");
            assert!(ulp(hypot(x, 0.7), x.hypot(0.7)), "hypot {x}");
        }
    }

    /// Fixed bits of this implementation, the same on every target (the values are musl's:
    /// correctly rounded here, checked against the closed forms sin(pi/6) = 1/2, cos(pi/3) = 1/2
    /// within the rounding of the argument, and 2^0.5 = sqrt 2 exactly rounded).
    #[test]
    fn closed_forms() {
        let pi = std::f64::consts::PI;
        assert!((sin(pi / 6.0) - 0.5).abs() <= f64::EPSILON);
        assert!((cos(pi / 3.0) - 0.5).abs() <= f64::EPSILON);
        assert_eq!(powf(2.0, 0.5), std::f64::consts::SQRT_2);
        assert_eq!(hypot(3.0, 4.0), 5.0);
    }

    /// The partials of a rational function and a square root against their derivatives by
    /// hand: f = (x y - 3) / (x + y^2) + sqrt(x) at (2, 0.5), df/dx = (y (x + y^2) - (x y - 3))
    /// / (x + y^2)^2 + 1 / (2 sqrt x), df/dy = (x (x + y^2) - 2 y (x y - 3)) / (x + y^2)^2.
    #[test]
    fn dual_numbers_carry_the_exact_partials() {
        let (x, y) = (Dual::<2>::variable(2.0, 0), Dual::<2>::variable(0.5, 1));
        let f = (x * y - 3.0) / (x + y * y) + x.sqrt();
        let (a, b, d) = (2.0f64, 0.5f64, 2.0f64 + 0.25);
        assert!((f.value - ((a * b - 3.0) / d + a.sqrt())).abs() < 1e-15);
        let dx = (b * d - (a * b - 3.0)) / (d * d) + 0.5 / a.sqrt();
        let dy = (a * d - 2.0 * b * (a * b - 3.0)) / (d * d);
        assert!((f.partials[0] - dx).abs() < 1e-14 && (f.partials[1] - dy).abs() < 1e-14, "{f:?}");
        assert_eq!((2.0 - x).partials, [-1.0, 0.0]);
        assert_eq!((-y * 4.0).partials, [0.0, -4.0]);
        assert_eq!(Dual::<2>::constant(0.0).sqrt().partials, [0.0, 0.0]);
        assert_eq!(x.clamp(0.0, 1.0), Dual::constant(1.0));
    }
}
