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

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::disallowed_methods)]
    use super::*;

    /// Against the platform's own libm (an independent implementation): within one unit in the
    /// last place, which both promise (musl's and glibc's sin, cos, pow, exp are within 1 ulp).
    #[test]
    fn agrees_with_the_platform_libm_to_one_ulp() {
        let ulp = |a: f64, b: f64| (a - b).abs() <= f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        for k in -2000..=2000 {
            let x = k as f64 * 0.01237;
            assert!(ulp(sin(x), x.sin()), "sin {x}");
            assert!(ulp(cos(x), x.cos()), "cos {x}");
            assert_eq!(sin_cos(x), (sin(x), cos(x)));
            assert!(ulp(exp(x / 100.0), (x / 100.0).exp()), "exp {x}");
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
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(hypot(3.0, 4.0), 5.0);
    }
}
