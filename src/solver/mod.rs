//! An adaptive Rosenbrock (ROW) integrator for small dense systems.
//!
//! One integrator serves every table in [`tableau`]: the coefficients are data, and the step,
//! the error estimate, the step-size controller and the dense output read them. It knows nothing
//! of vibration tables: a system supplies `f(t, y)` and its Jacobian through [`OdeSystem`].
//!
//! - Error control: the embedded estimate `U_s` weighted per component by
//!   `atol_i + rtol_i max(|y0_i|, |y1_i|)`, RMS norm. A component with `rtol_i = 0` is controlled
//!   absolutely (the ever-growing shaft angle, model-notes section 6).
//! - Step size: Gustafsson's predictive controller as in Hairer and Wanner's RODAS
//!   (Solving ODE II, IV.8, eq. (8.21)), factors limited to [0.2, 6], safety 0.9.
//! - Steps land exactly on the requested end time; the proposed step size carries over.
//! - A rejected step reuses the Jacobian (only W is refactored).
//! - Dense output of the method's own continuous extension over the last step.

mod linalg;
pub mod tableau;

pub use linalg::{Factorisation, FullLu, SecondOrder};
use nalgebra::{SMatrix, SVector};
pub use tableau::Tableau;

/// A system of ODEs y' = f(t, y) with its Jacobian.
pub trait OdeSystem<const N: usize> {
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;
    /// d f / d y and d f / d t at (t, y); `f` is f(t, y), which the integrator has already
    /// evaluated (a system may reuse parts of it).
    fn jacobian(&self, t: f64, y: &SVector<f64, N>, f: &SVector<f64, N>) -> (SMatrix<f64, N, N>, SVector<f64, N>);
    /// How the step factorises W = I/(h gamma) - J: [`FullLu`] in general, [`SecondOrder`] for
    /// a system whose leading equations are q' = v.
    type Factorisation: Factorisation<N>;
}

/// Per-component tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances<const N: usize> {
    pub rtol: SVector<f64, N>,
    pub atol: SVector<f64, N>,
}

impl<const N: usize> Tolerances<N> {
    pub fn uniform(rtol: f64, atol: f64) -> Self {
        Tolerances { rtol: SVector::from_element(rtol), atol: SVector::from_element(atol) }
    }
}

/// Work counters, cumulative since construction.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    pub rhs_evaluations: u64,
    pub jacobian_evaluations: u64,
    pub lu_decompositions: u64,
}

/// Why the integrator stopped before the requested time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepError {
    /// The step size needed fell below what the time's precision can resolve.
    StepSizeUnderflow { t: f64, h: f64 },
    /// W = I/(h gamma) - J is singular even after step-size reductions.
    SingularMatrix { t: f64 },
    /// The state or its derivative stayed non-finite after step-size reductions.
    NonFinite { t: f64 },
    /// One call took more steps than `max_steps_per_call` allows.
    TooManySteps { t: f64, steps: u64 },
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::StepSizeUnderflow { t, h } => {
                write!(f, "step size underflow at t = {t}: h = {h:e} cannot meet the tolerance")
            }
            StepError::SingularMatrix { t } => write!(f, "singular iteration matrix at t = {t}"),
            StepError::NonFinite { t } => write!(f, "the state became non-finite at t = {t}"),
            StepError::TooManySteps { t, steps } => {
                write!(f, "{steps} steps in one call reached the limit at t = {t}")
            }
        }
    }
}

/// The continuous extension over the last accepted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseSegment<const N: usize> {
    pub t0: f64,
    pub h: f64,
    pub y0: SVector<f64, N>,
    pub y1: SVector<f64, N>,
    pub k: [SVector<f64, N>; tableau::MAX_DENSE],
}

impl<const N: usize> DenseSegment<N> {
    /// State at time t (meant for t in [t0, t0 + h]).
    pub fn value(&self, t: f64) -> SVector<f64, N> {
        let theta = (t - self.t0) / self.h;
        let poly = self.k[0] + (self.k[1] + self.k[2] * theta) * theta;
        self.y0 * (1.0 - theta) + (self.y1 + poly * (1.0 - theta)) * theta
    }

    /// Time derivative of the continuous extension at t.
    pub fn derivative(&self, t: f64) -> SVector<f64, N> {
        let theta = (t - self.t0) / self.h;
        let poly = self.k[0] + (self.k[1] + self.k[2] * theta) * theta;
        let dpoly = self.k[1] + self.k[2] * (2.0 * theta);
        (self.y1 - self.y0 + poly * (1.0 - 2.0 * theta) + dpoly * (theta * (1.0 - theta))) / self.h
    }
}

/// Default of `max_steps_per_call`: about a minute of work, far beyond any sensible
/// communication step (a 2 s start-up takes about 2000 steps).
pub const DEFAULT_MAX_STEPS_PER_CALL: u64 = 10_000_000;

/// Controller constants (RODAS defaults).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 6.0;

/// The integrator's whole memory: plain data, so it can be copied or serialized.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rosenbrock<const N: usize> {
    pub tableau: &'static Tableau,
    pub tol: Tolerances<N>,
    pub t: f64,
    pub y: SVector<f64, N>,
    /// Step size to try next; None until the first step picks one.
    pub h_next: Option<f64>,
    /// Upper bound of the step size (infinite by default).
    pub h_max: f64,
    /// Most steps one `advance_to` may take, so that an absurd request cannot hang the caller.
    pub max_steps_per_call: u64,
    /// Step size and error of the last accepted step, for the predictive controller.
    pub last_accepted: Option<(f64, f64)>,
    pub stats: Stats,
    pub dense: Option<DenseSegment<N>>,
}

/// `acc += a x`, element by element: the stage sums' inner loop, which the compiler unrolls and
/// vectorises for a fixed N (nalgebra's general `axpy` also scales `acc` by its beta).
#[inline]
fn add_scaled<const N: usize>(acc: &mut SVector<f64, N>, a: f64, x: &SVector<f64, N>) {
    for (o, xi) in acc.iter_mut().zip(x.iter()) {
        *o += a * xi;
    }
}

struct Attempt<const N: usize> {
    y1: SVector<f64, N>,
    err: f64,
    dense: [SVector<f64, N>; tableau::MAX_DENSE],
}

impl<const N: usize> Rosenbrock<N> {
    pub fn new(tableau: &'static Tableau, tol: Tolerances<N>, t0: f64, y0: SVector<f64, N>) -> Self {
        Rosenbrock {
            tableau,
            tol,
            t: t0,
            y: y0,
            h_next: None,
            h_max: f64::INFINITY,
            max_steps_per_call: DEFAULT_MAX_STEPS_PER_CALL,
            last_accepted: None,
            stats: Stats::default(),
            dense: None,
        }
    }

    /// Go back to (t, y) on the current solution (a point of the dense output): the step-size
    /// history stays valid, only the steps past t are dropped.
    pub fn rewind(&mut self, t: f64, y: SVector<f64, N>) {
        self.t = t;
        self.y = y;
        self.dense = None;
    }

    /// Go on from (t, y) after a jump of the system's inputs: the solution from here is smooth,
    /// but another one. Its error history (the predictive controller's memory) and the dense
    /// output describe the old solution and are forgotten; the step size to try next is kept,
    /// since an input that moves a little at every communication point (a drive or controller
    /// FMU) leaves the solution's time scales as they were, and the error test of the first step
    /// corrects it where the jump changed them. A fresh start would instead spend the starting
    /// step-size estimate and several short steps after every communication point.
    pub fn restart_after_jump(&mut self, t: f64, y: SVector<f64, N>) {
        self.t = t;
        self.y = y;
        self.last_accepted = None;
        self.dense = None;
    }

    fn error_norm(&self, err: &SVector<f64, N>, y0: &SVector<f64, N>, y1: &SVector<f64, N>) -> f64 {
        let mut sum = 0.0;
        for i in 0..N {
            let scale = self.tol.atol[i] + self.tol.rtol[i] * y0[i].abs().max(y1[i].abs());
            let e = err[i] / scale;
            sum += e * e;
        }
        (sum / N as f64).sqrt()
    }

    /// Initial step size after Hairer, Norsett and Wanner (Solving ODE I, II.4, "Starting step
    /// size"), with the method's order.
    fn initial_step<S: OdeSystem<N>>(&mut self, sys: &S, f0: &SVector<f64, N>, span: f64) -> f64 {
        let zero = SVector::<f64, N>::zeros();
        let d0 = self.error_norm(&self.y, &zero, &self.y);
        let d1 = self.error_norm(f0, &zero, &self.y);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(span);
        let f1 = sys.rhs(self.t + h0, &(self.y + f0 * h0));
        self.stats.rhs_evaluations += 1;
        let d2 = self.error_norm(&(f1 - f0), &zero, &self.y) / h0;
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            crate::math::powf(0.01 / dmax, 1.0 / (self.tableau.order as f64 + 1.0))
        };
        let h = (100.0 * h0).min(h1).min(self.h_max);
        if h.is_finite() && h > 0.0 {
            h
        } else {
            1e-6
        }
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
        let s = tab.stages;
        let lu = S::Factorisation::new(jac, 1.0 / (h * tab.gamma))?;
        self.stats.lu_decompositions += 1;
        let mut u = [SVector::<f64, N>::zeros(); tableau::MAX_STAGES];
        let mut stage_y = self.y;
        let inv_h = 1.0 / h;
        // Held inputs give df/dt = 0: skip its term in every stage.
        let ramped = dfdt.iter().any(|v| *v != 0.0);
        for i in 0..s {
            let f = if i == 0 {
                *f0
            } else {
                stage_y = self.y;
                for (uj, &a) in u[..i].iter().zip(&tab.a[i][..i]) {
                    if a != 0.0 {
                        add_scaled(&mut stage_y, a, uj);
                    }
                }
                self.stats.rhs_evaluations += 1;
                sys.rhs(self.t + tab.c[i] * h, &stage_y)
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
        let err = self.error_norm(&u[s - 1], &self.y, &y1);
        let err = if y1.iter().all(|v| v.is_finite()) { err } else { f64::INFINITY };
        Some(Attempt { y1, err, dense })
    }

    /// Integrate to exactly `t_end`. On error the integrator stays at the last accepted point.
    pub fn advance_to<S: OdeSystem<N>>(&mut self, sys: &S, t_end: f64) -> Result<(), StepError> {
        self.advance(sys, t_end, t_end, true)
    }

    /// Take steps until `t >= t_end`, shortening a step only to land exactly on `land_at`
    /// (`land_at >= t_end`; infinite: never). With `land_at > t_end` the last step may pass
    /// `t_end`, and the dense output covers it. Without `dense_output` the steps skip the
    /// continuous extension (`self.dense` stays None): a caller that never interpolates saves it.
    pub fn advance<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t_end: f64,
        land_at: f64,
        dense_output: bool,
    ) -> Result<(), StepError> {
        let q = self.tableau.embedded_order as f64 + 1.0;
        let mut steps = 0u64;
        while self.t < t_end {
            if steps >= self.max_steps_per_call {
                return Err(StepError::TooManySteps { t: self.t, steps });
            }
            steps += 1;
            let f0 = sys.rhs(self.t, &self.y);
            self.stats.rhs_evaluations += 1;
            if !f0.iter().all(|v| v.is_finite()) {
                return Err(StepError::NonFinite { t: self.t });
            }
            let (jac, dfdt) = sys.jacobian(self.t, &self.y, &f0);
            self.stats.jacobian_evaluations += 1;
            let mut h = match self.h_next {
                Some(h) => h,
                None => self.initial_step(sys, &f0, t_end - self.t),
            }
            .min(self.h_max);
            let mut rejected_before = false;
            loop {
                let remaining = land_at - self.t;
                // Land exactly on land_at; stretch by at most 1 % rather than leave a sliver.
                let planned = h;
                let last = remaining.is_finite() && h >= remaining * 0.99;
                if last {
                    h = remaining;
                }
                let h_min = 16.0 * f64::EPSILON * self.t.abs().max(1.0);
                if h < h_min && !last {
                    return Err(StepError::StepSizeUnderflow { t: self.t, h });
                }
                let Some(attempt) = self.attempt(sys, h, &jac, &dfdt, &f0, dense_output) else {
                    if rejected_before && h < h_min * 1e3 {
                        return Err(StepError::SingularMatrix { t: self.t });
                    }
                    self.stats.rejected_steps += 1;
                    rejected_before = true;
                    h *= FAC_MIN;
                    continue;
                };
                let err = attempt.err;
                if err <= 1.0 {
                    let mut fac = (crate::math::powf(err, 1.0 / q) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                    if let Some((h_acc, err_acc)) = self.last_accepted {
                        let gus = (h_acc / h) * crate::math::powf(err * err / err_acc, 1.0 / q) / SAFETY;
                        fac = fac.max(gus.clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN));
                    }
                    let mut h_new = h / fac;
                    if rejected_before {
                        h_new = h_new.min(h);
                    }
                    if last {
                        // The landing step was shortened; the planned size remains valid.
                        h_new = h_new.max(planned);
                    }
                    self.dense = dense_output.then_some(DenseSegment {
                        t0: self.t,
                        h,
                        y0: self.y,
                        y1: attempt.y1,
                        k: attempt.dense,
                    });
                    self.last_accepted = Some((h, err.max(1e-2)));
                    self.t = if last { land_at } else { self.t + h };
                    self.y = attempt.y1;
                    self.h_next = Some(h_new.min(self.h_max));
                    self.stats.accepted_steps += 1;
                    break;
                }
                self.stats.rejected_steps += 1;
                if !err.is_finite() {
                    if h < h_min * 1e3 {
                        return Err(StepError::NonFinite { t: self.t });
                    }
                    h *= FAC_MIN;
                } else {
                    let fac = (crate::math::powf(err, 1.0 / q) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                    h = if self.stats.accepted_steps == 0 && !rejected_before { h * 0.1 } else { h / fac };
                }
                rejected_before = true;
            }
        }
        Ok(())
    }

    /// Take exactly one step of size h, without error control (for convergence studies).
    pub fn fixed_step<S: OdeSystem<N>>(&mut self, sys: &S, h: f64) -> Result<f64, StepError> {
        let f0 = sys.rhs(self.t, &self.y);
        let (jac, dfdt) = sys.jacobian(self.t, &self.y, &f0);
        self.stats.rhs_evaluations += 1;
        self.stats.jacobian_evaluations += 1;
        let attempt = self.attempt(sys, h, &jac, &dfdt, &f0, true).ok_or(StepError::SingularMatrix { t: self.t })?;
        self.dense = Some(DenseSegment { t0: self.t, h, y0: self.y, y1: attempt.y1, k: attempt.dense });
        self.t += h;
        self.y = attempt.y1;
        self.stats.accepted_steps += 1;
        Ok(attempt.err)
    }
}

#[cfg(test)]
mod tests;
