//! LU factorisation with partial pivoting for fixed-size matrices.
//!
//! nalgebra's `LU` needs type-level dimension bounds that a const-generic integrator cannot
//! name, so the integrator carries this small in-place version: no allocation, N^3/3 flops.

use nalgebra::{SMatrix, SVector};

pub struct Lu<const N: usize> {
    /// Row-major L (unit diagonal, below) and U (on and above the diagonal).
    lu: [[f64; N]; N],
    pivots: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factorise the row-major `a`; None if a pivot is zero or not finite (singular or poisoned).
    pub fn new(mut a: [[f64; N]; N]) -> Option<Self> {
        let mut pivots = [0usize; N];
        for k in 0..N {
            let mut p = k;
            let mut best = a[k][k].abs();
            for (i, row) in a.iter().enumerate().skip(k + 1) {
                if row[k].abs() > best {
                    best = row[k].abs();
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return None;
            }
            pivots[k] = p;
            a.swap(p, k);
            let (upper, lower) = a.split_at_mut(k + 1);
            let pivot_row = &upper[k];
            let inv = 1.0 / pivot_row[k];
            for row in lower.iter_mut() {
                let factor = row[k] * inv;
                row[k] = factor;
                if factor != 0.0 {
                    for (x, &u) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                        *x -= factor * u;
                    }
                }
            }
        }
        Some(Lu { lu: a, pivots })
    }

    /// Solve A x = b in place.
    pub fn solve_in_place(&self, x: &mut [f64; N]) {
        for k in 0..N {
            x.swap(k, self.pivots[k]);
        }
        for i in 1..N {
            let dot: f64 = self.lu[i][..i].iter().zip(&x[..i]).map(|(a, b)| a * b).sum();
            x[i] -= dot;
        }
        for i in (0..N).rev() {
            let dot: f64 = self.lu[i][i + 1..].iter().zip(&x[i + 1..]).map(|(a, b)| a * b).sum();
            x[i] = (x[i] - dot) / self.lu[i][i];
        }
    }
}

/// The iteration matrix W = alpha I - J of a Rosenbrock step (alpha = 1/(h gamma)), factorised
/// for its solves. A system chooses the factorisation that fits its structure
/// ([`super::OdeSystem::Factorisation`]).
pub trait Factorisation<const N: usize>: Sized {
    /// Factorise alpha I - jac; None if it is singular.
    fn new(jac: &SMatrix<f64, N, N>, alpha: f64) -> Option<Self>;
    /// x with W x = b.
    fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N>;
}

/// W by a plain LU with partial pivoting, for systems without structure.
pub struct FullLu<const N: usize>(Lu<N>);

impl<const N: usize> Factorisation<N> for FullLu<N> {
    fn new(jac: &SMatrix<f64, N, N>, alpha: f64) -> Option<Self> {
        let mut w: [[f64; N]; N] = std::array::from_fn(|i| std::array::from_fn(|j| -jac[(i, j)]));
        for (i, row) in w.iter_mut().enumerate() {
            row[i] += alpha;
        }
        Lu::new(w).map(FullLu)
    }

    fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x: [f64; N] = b.as_slice().try_into().expect("N entries");
        self.0.solve_in_place(&mut x);
        SVector::from(x)
    }
}

/// W of a system whose first M equations are q' = v, by its Schur complement of size R = N - M.
///
/// With J = [[0, I, 0], [Jq, Jv, Jz]] (blocks of M, M and N - 2M columns), the first M rows of
/// W x = b say alpha x_q - x_v = b_q, so x_q = (b_q + x_v)/alpha, and the other R rows become
/// (alpha I - [Jv Jz] - [Jq 0]/alpha) [x_v; x_z] = b_rest + Jq b_q/alpha: a 7 x 7 LU instead of
/// 12 x 12 for the vibration table (Hairer and Wanner, Solving ODE II, IV.7 on second-order
/// systems; the M1/M2 option of their RODAS code). The sizes are compile-time constants, so the
/// loops unroll.
pub struct SecondOrder<const N: usize, const M: usize, const R: usize> {
    lu: Lu<R>,
    inv_alpha: f64,
    /// Jq / alpha, row-major R x M.
    jq: [[f64; M]; R],
}

impl<const N: usize, const M: usize, const R: usize> Factorisation<N> for SecondOrder<N, M, R> {
    fn new(jac: &SMatrix<f64, N, N>, alpha: f64) -> Option<Self> {
        const { assert!(M + R == N && M <= R, "SecondOrder<N, M, R> needs R = N - M >= M") };
        debug_assert!((0..M).all(|i| (0..N).all(|j| jac[(i, j)] == if j == i + M { 1.0 } else { 0.0 })));
        let inv_alpha = 1.0 / alpha;
        let jq: [[f64; M]; R] = std::array::from_fn(|r| std::array::from_fn(|c| jac[(M + r, c)] * inv_alpha));
        let mut s: [[f64; R]; R] = std::array::from_fn(|r| std::array::from_fn(|c| -jac[(M + r, M + c)]));
        for (r, row) in s.iter_mut().enumerate() {
            for (x, q) in row.iter_mut().zip(&jq[r]) {
                *x -= q;
            }
            row[r] += alpha;
        }
        Some(SecondOrder { lu: Lu::new(s)?, inv_alpha, jq })
    }

    fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let (bq, brest) = b.as_slice().split_at(M);
        let mut x: [f64; R] =
            std::array::from_fn(|r| brest[r] + self.jq[r].iter().zip(bq).map(|(a, b)| a * b).sum::<f64>());
        self.lu.solve_in_place(&mut x);
        SVector::from_fn(|i, _| if i < M { (bq[i] + x[i]) * self.inv_alpha } else { x[i - M] })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        let a = Matrix3::new(0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0);
        let x = Vector3::new(1.0, -2.0, 0.5);
        let solved = FullLu::new(&-a, 0.0).unwrap().solve(&(a * x));
        assert!((solved - x).amax() < 1e-14);
    }

    /// A 12 x 12 system with the structure of the vibration table (q' = v in the first 5 rows):
    /// the Schur-complement solve satisfies W x = b to round-off, and agrees with the plain LU.
    #[test]
    fn schur_complement_solves_the_second_order_system() {
        use nalgebra::{SMatrix, SVector};
        let mut jac = SMatrix::<f64, 12, 12>::from_fn(|i, j| (((i * 7 + j * 13) % 17) as f64 - 8.0) * 10.0);
        for i in 0..5 {
            for j in 0..12 {
                jac[(i, j)] = if j == i + 5 { 1.0 } else { 0.0 };
            }
        }
        let b = SVector::<f64, 12>::from_fn(|i, _| 1.0 + i as f64 * 0.25 - (i % 3) as f64);
        for alpha in [1e2, 1e4, 1e6] {
            let mut w = -jac;
            for i in 0..12 {
                w[(i, i)] += alpha;
            }
            let x = SecondOrder::<12, 5, 7>::new(&jac, alpha).unwrap().solve(&b);
            let residual = (w * x - b).amax() / (w.amax() * x.amax() + b.amax());
            assert!(residual < 1e-14, "alpha {alpha}: residual {residual}");
            let plain = FullLu::new(&jac, alpha).unwrap().solve(&b);
            assert!((x - plain).amax() < 1e-12 * plain.amax(), "alpha {alpha}");
        }
    }

    #[test]
    fn refuses_singular_and_nan_matrices() {
        assert!(FullLu::new(&Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0), 0.0).is_none());
        assert!(FullLu::new(&Matrix3::from_element(f64::NAN), 0.0).is_none());
    }
}
