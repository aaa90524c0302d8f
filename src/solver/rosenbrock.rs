//! The Rosenbrock (ROW) stepper: one step, error estimate and controller for every table of
//! [`super::tableau`].
//!
//! - Error control: the embedded estimate `U_s` weighted per component by
//!   `atol_i + rtol_i max(|y0_i|, |y1_i|)`, RMS norm. A component with `rtol_i = 0` is controlled
//!   absolutely (the ever-growing shaft angle, model-notes section 6).
//! - Step size: Gustafsson's predictive controller as in Hairer and Wanner's RODAS
//!   (Solving ODE II, IV.8, eq. (8.21)), factors limited to [0.2, 6], safety 0.9.
//! - A rejected step reuses the Jacobian (only W is refactored).

use super::{
    add_scaled, tableau, DenseSegment, Factorisation, Fsal, Goal, OdeSystem, StepError, Stepper, Stepping, Tableau,
    Tolerances, DENSE_ROWS, FAC_MAX, FAC_MIN, SAFETY,
};
use nalgebra::{SMatrix, SVector};

/// A Rosenbrock method and its controller's memory on a [`Stepping`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rosenbrock<const N: usize> {
    pub tableau: &'static Tableau,
    pub stepping: Stepping<N>,
    /// Step size and error of the last accepted step, for the predictive controller.
    pub last_accepted: Option<(f64, f64)>,
}

struct Attempt<const N: usize> {
    y1: SVector<f64, N>,
    err: f64,
    dense: [SVector<f64, N>; tableau::MAX_DENSE],
}

impl<const N: usize> Rosenbrock<N> {
    pub fn new(tableau: &'static Tableau, tol: Tolerances<N>, t0: f64, y0: SVector<f64, N>) -> Self {
        Rosenbrock { tableau, stepping: Stepping::new(tol, t0, y0), last_accepted: None }
    }

    /// One step attempt of size h from (t, y) with the Jacobian, df/dt and f(t, y) given.
    fn attempt<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        h: f64,
        jac: &SMatrix<f64, N, N>,
        dfdt: &SVector<f64, N>,
        f0: &SVector<f64, N>,
        dense_output: bool,
    ) -> Option<Attempt<N>> {
        let tab = self.tableau;
        let st = &mut self.stepping;
        let s = tab.stages;
        let lu = S::Factorisation::new(jac, 1.0 / (h * tab.gamma))?;
        st.stats.lu_decompositions += 1;
        let mut u = [SVector::<f64, N>::zeros(); tableau::MAX_STAGES];
        let mut stage_y = st.y;
        let inv_h = 1.0 / h;
        // Held inputs give df/dt = 0: skip its term in every stage.
        let ramped = dfdt.iter().any(|v| *v != 0.0);
        for i in 0..s {
            let f = if i == 0 {
                *f0
            } else {
                stage_y = st.y;
                for (uj, &a) in u[..i].iter().zip(&tab.a[i][..i]) {
                    if a != 0.0 {
                        add_scaled(&mut stage_y, a, uj);
                    }
                }
                st.stats.rhs_evaluations += 1;
                sys.rhs(st.t + tab.c[i] * h, &stage_y)
            };
            let mut rhs = f;
            if ramped {
                add_scaled(&mut rhs, tab.d[i] * h, dfdt);
            }
            for (uj, &c) in u[..i].iter().zip(&tab.c_mat[i][..i]) {
                add_scaled(&mut rhs, c * inv_h, uj);
            }
            u[i] = lu.solve(&rhs);
        }
        // Stiffly accurate: the last stage's input plus its increment is the solution.
        let y1 = stage_y + u[s - 1];
        let mut dense = [SVector::<f64, N>::zeros(); tableau::MAX_DENSE];
        for (r, k) in dense.iter_mut().enumerate().take(if dense_output { tab.dense_rows } else { 0 }) {
            for (uj, &c) in u[..s].iter().zip(&tab.h[r][..s]) {
                if c != 0.0 {
                    add_scaled(k, c, uj);
                }
            }
        }
        let err = st.error_norm(&u[s - 1], &st.y, &y1);
        let err = if y1.iter().all(|v| v.is_finite()) { err } else { f64::INFINITY };
        Some(Attempt { y1, err, dense })
    }

    /// The segment of an accepted attempt from (t0, y0) of size h.
    fn segment(t0: f64, h: f64, y0: SVector<f64, N>, attempt: &Attempt<N>) -> DenseSegment<N> {
        let mut k = [SVector::zeros(); DENSE_ROWS];
        k[..tableau::MAX_DENSE].copy_from_slice(&attempt.dense);
        DenseSegment { t0, h, y0, y1: attempt.y1, k, explicit: false }
    }

    /// One accepted step (after any rejected attempts); then `after` sees the point reached,
    /// the Jacobian the step used and its increment (what the stiffness switch reads; a
    /// callback, so that a stepper without one copies nothing).
    pub(super) fn accepted_step<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        goal: Goal,
        after: impl FnOnce(&Stepping<N>, &SMatrix<f64, N, N>, &SVector<f64, N>),
    ) -> Result<(), StepError> {
        let Goal { t_end, land_at, dense_output } = goal;
        let q = self.tableau.embedded_order as f64 + 1.0;
        let f0 = self.stepping.f_here(sys)?;
        let st = &mut self.stepping;
        let (jac, dfdt) = sys.jacobian(st.t, &st.y, &f0);
        st.stats.jacobian_evaluations += 1;
        let mut h = st.first_size(sys, &f0, t_end - st.t, self.tableau.order);
        let mut rejected_before = false;
        loop {
            // The size planned before landing: what the controller proposed.
            let planned = h;
            let (size, last, h_min) = self.stepping.attempt_size(h, land_at)?;
            h = size;
            let Some(attempt) = self.attempt(sys, h, &jac, &dfdt, &f0, dense_output) else {
                if rejected_before && h < h_min * 1e3 {
                    return Err(StepError::SingularMatrix { t: self.stepping.t });
                }
                self.stepping.stats.rejected_steps += 1;
                rejected_before = true;
                h *= FAC_MIN;
                continue;
            };
            let err = attempt.err;
            let st = &mut self.stepping;
            if err <= 1.0 {
                let mut fac = (crate::math::powf(err, 1.0 / q) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                if let Some((h_acc, err_acc)) = self.last_accepted {
                    let gus = (h_acc / h) * crate::math::powf(err * err / err_acc, 1.0 / q) / SAFETY;
                    fac = fac.max(gus.clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN));
                }
                st.dense = dense_output.then(|| Self::segment(st.t, h, st.y, &attempt));
                let increment = attempt.y1 - st.y;
                self.last_accepted = Some((h, err.max(1e-2)));
                st.accept(h, h / fac, planned, last, rejected_before, land_at, attempt.y1);
                after(st, &jac, &increment);
                return Ok(());
            }
            // The very first attempt failing says the starting estimate was far off: a tenth.
            let first_attempt = st.stats.accepted_steps == 0 && !rejected_before;
            h = st.rejected(err, h, h_min, |h| {
                let fac = (crate::math::powf(err, 1.0 / q) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                if first_attempt {
                    h * 0.1
                } else {
                    h / fac
                }
            })?;
            rejected_before = true;
        }
    }
}

impl<const N: usize> Stepper<N> for Rosenbrock<N> {
    fn stepping(&self) -> &Stepping<N> {
        &self.stepping
    }

    fn stepping_mut(&mut self) -> &mut Stepping<N> {
        &mut self.stepping
    }

    fn step<S: OdeSystem<N>>(&mut self, sys: &S, goal: Goal, fsal: &mut Fsal<N>) -> Result<(), StepError> {
        *fsal = None;
        self.accepted_step(sys, goal, |_, _, _| {})
    }

    fn forget_history(&mut self) {
        self.last_accepted = None;
    }
}

#[cfg(test)]
mod fixed {
    use super::*;

    impl<const N: usize> Rosenbrock<N> {
        /// Take exactly one step of size h, without error control (for convergence studies).
        pub fn fixed_step<S: OdeSystem<N>>(&mut self, sys: &S, h: f64) -> Result<f64, StepError> {
            let (t, y) = (self.stepping.t, self.stepping.y);
            let f0 = sys.rhs(t, &y);
            let (jac, dfdt) = sys.jacobian(t, &y, &f0);
            self.stepping.stats.rhs_evaluations += 1;
            self.stepping.stats.jacobian_evaluations += 1;
            let attempt = self.attempt(sys, h, &jac, &dfdt, &f0, true).ok_or(StepError::SingularMatrix { t })?;
            let st = &mut self.stepping;
            st.dense = Some(Self::segment(t, h, y, &attempt));
            st.t += h;
            st.y = attempt.y1;
            st.stats.accepted_steps += 1;
            Ok(attempt.err)
        }
    }
}
