//! LU factorisation with partial pivoting for fixed-size matrices.
//!
//! nalgebra's `LU` needs type-level dimension bounds that a const-generic integrator cannot
//! name, so the integrator carries this small in-place version: no allocation, N^3/3 flops.

use nalgebra::{SMatrix, SVector};

pub struct Lu<const N: usize> {
    /// Row-major L (unit diagonal, below) and U (on and above the diagonal), leading n x n.
    lu: [[f64; N]; N],
    pivots: [usize; N],
    /// The factorised block is the leading n x n one (n <= N).
    n: usize,
}

impl<const N: usize> Lu<N> {
    /// Factorise; None if a pivot is zero or not finite (singular or poisoned matrix).
    #[cfg(test)]
    pub fn new(a: SMatrix<f64, N, N>) -> Option<Self> {
        Self::leading(std::array::from_fn(|i| std::array::from_fn(|j| a[(i, j)])), N)
    }

    /// Factorise the leading n x n block of the row-major `a` (the rest is ignored).
    pub fn leading(mut a: [[f64; N]; N], n: usize) -> Option<Self> {
        let mut pivots = [0usize; N];
        for k in 0..n {
            let mut p = k;
            let mut best = a[k][k].abs();
            for (i, row) in a.iter().enumerate().take(n).skip(k + 1) {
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
            let pivot_row = &upper[k][..n];
            let inv = 1.0 / pivot_row[k];
            for row in lower.iter_mut().take(n - k - 1) {
                let factor = row[k] * inv;
                row[k] = factor;
                if factor != 0.0 {
                    for (x, &u) in row[k + 1..n].iter_mut().zip(&pivot_row[k + 1..n]) {
                        *x -= factor * u;
                    }
                }
            }
        }
        Some(Lu { lu: a, pivots, n })
    }

    /// Solve in place for the first n entries of x (the others are left alone).
    fn solve_in_place(&self, x: &mut [f64; N]) {
        let n = self.n;
        for k in 0..n {
            x.swap(k, self.pivots[k]);
        }
        for i in 1..n {
            let dot: f64 = self.lu[i][..i].iter().zip(&x[..i]).map(|(a, b)| a * b).sum();
            x[i] -= dot;
        }
        for i in (0..n).rev() {
            let dot: f64 = self.lu[i][i + 1..n].iter().zip(&x[i + 1..n]).map(|(a, b)| a * b).sum();
            x[i] = (x[i] - dot) / self.lu[i][i];
        }
    }

    #[cfg(test)]
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x: [f64; N] = std::array::from_fn(|i| b[i]);
        self.solve_in_place(&mut x);
        SVector::from(x)
    }
}

/// The iteration matrix W = alpha I - J of a Rosenbrock step (alpha = 1/(h gamma)), factorised
/// for its solves.
///
/// For a system whose first m equations are q' = v (J = [[0, I, 0], [Jq, Jv, Jz]] in blocks of
/// m, m and N - 2m columns), W x = b splits: the first m rows say alpha x_q - x_v = b_q, so
/// x_q = (b_q + x_v)/alpha, and the other N - m rows become the Schur complement system
/// (alpha I - [Jv Jz] - [Jq 0]/alpha) [x_v; x_z] = b_rest + Jq b_q/alpha of size N - m: a 7 x 7
/// LU instead of 12 x 12 here (Hairer and Wanner, Solving ODE II, IV.7, "second order
/// systems"; the M1/M2 option of their RODAS code).
pub struct WMatrix<const N: usize> {
    lu: Lu<N>,
    /// m, the number of leading q' = v rows (0: a plain LU of W).
    m: usize,
    inv_alpha: f64,
    /// Jq / alpha, row-major, in its leading (N - m) x m block.
    jq: [[f64; N]; N],
}

impl<const N: usize> WMatrix<N> {
    /// Factorise alpha I - jac; `second_order` is m (0: no such structure). None if W is singular.
    pub fn new(jac: &SMatrix<f64, N, N>, alpha: f64, second_order: usize) -> Option<Self> {
        let m = if 2 * second_order <= N { second_order } else { 0 };
        let n = N - m;
        let inv_alpha = 1.0 / alpha;
        let mut s = [[0.0; N]; N];
        let mut jq = [[0.0; N]; N];
        for (r, (srow, jrow)) in s.iter_mut().zip(jq.iter_mut()).take(n).enumerate() {
            for c in 0..m {
                jrow[c] = jac[(m + r, c)] * inv_alpha;
                srow[c] = -jac[(m + r, m + c)] - jrow[c];
            }
            for c in m..n {
                srow[c] = -jac[(m + r, m + c)];
            }
            srow[r] += alpha;
        }
        Some(WMatrix { lu: Lu::leading(s, n)?, m, inv_alpha, jq })
    }

    /// x with W x = b.
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let (m, n) = (self.m, N - self.m);
        let b = b.as_slice();
        let (bq, brest) = b.split_at(m);
        let mut x = [0.0; N];
        for ((xr, &br), jrow) in x.iter_mut().zip(brest).zip(&self.jq) {
            *xr = br + jrow[..m].iter().zip(bq).map(|(a, b)| a * b).sum::<f64>();
        }
        self.lu.solve_in_place(&mut x);
        // x holds [x_v; x_z] in its first n entries: move them behind x_q.
        let mut out = SVector::<f64, N>::zeros();
        out.as_mut_slice()[m..].copy_from_slice(&x[..n]);
        for c in 0..m {
            out[c] = (bq[c] + x[c]) * self.inv_alpha;
        }
        out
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
        let solved = Lu::new(a).unwrap().solve(&(a * x));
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
            let x = WMatrix::new(&jac, alpha, 5).unwrap().solve(&b);
            let residual = (w * x - b).amax() / (w.amax() * x.amax() + b.amax());
            assert!(residual < 1e-14, "alpha {alpha}: residual {residual}");
            let plain = WMatrix::new(&jac, alpha, 0).unwrap().solve(&b);
            assert!((x - plain).amax() < 1e-12 * plain.amax(), "alpha {alpha}");
        }
    }

    #[test]
    fn refuses_singular_and_nan_matrices() {
        assert!(Lu::new(Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0)).is_none());
        assert!(Lu::new(Matrix3::from_element(f64::NAN)).is_none());
    }
}
