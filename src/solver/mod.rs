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
//! - Optionally (`auto`), stiffness switching: the explicit pair DOP853 ([`explicit`]) takes the
//!   steps while the problem is not stiff (no Jacobian, no factorisation), and hands over to the
//!   Rosenbrock method when DOP853's stiffness test (Hairer's `HLAMB > 6.1` on [`STIFF_TESTS`] steps out of
//!   any run without 6 non-stiff ones, dop853.f) says its steps are limited by stability; back
//!   when the Jacobian's spectral radius, estimated by power iteration on the Jacobian the
//!   Rosenbrock step computes anyway, would let DOP853 take the Rosenbrock step size with a
//!   margin of two on 6 steps in a row (the hysteresis of LSODA's switch, Petzold 1983).

pub mod explicit;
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

/// Coefficient vectors a dense-output segment holds: 3 for the Rosenbrock tables (their `h`
/// rows), 6 for DOP853 (dop853.f's RCONT3..RCONT8).
pub const DENSE_ROWS: usize = 6;

/// The continuous extension over the last accepted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseSegment<const N: usize> {
    pub t0: f64,
    pub h: f64,
    pub y0: SVector<f64, N>,
    pub y1: SVector<f64, N>,
    pub k: [SVector<f64, N>; DENSE_ROWS],
    /// Made by DOP853 (its extension of order 7), else by the Rosenbrock table (k[3..] zero).
    pub explicit: bool,
}

impl<const N: usize> DenseSegment<N> {
    /// State at time t (meant for t in [t0, t0 + h]).
    pub fn value(&self, t: f64) -> SVector<f64, N> {
        let theta = (t - self.t0) / self.h;
        if self.explicit {
            return self.contd8(theta).0;
        }
        let k = &self.k;
        let poly = k[0] + (k[1] + k[2] * theta) * theta;
        self.y0 * (1.0 - theta) + (self.y1 + poly * (1.0 - theta)) * theta
    }

    /// Time derivative of the continuous extension at t.
    pub fn derivative(&self, t: f64) -> SVector<f64, N> {
        let theta = (t - self.t0) / self.h;
        if self.explicit {
            return self.contd8(theta).1;
        }
        let k = &self.k;
        let poly = k[0] + (k[1] + k[2] * theta) * theta;
        let dpoly = k[1] + k[2] * (2.0 * theta);
        (self.y1 - self.y0 + poly * (1.0 - 2.0 * theta) + dpoly * (theta * (1.0 - theta))) / self.h
    }

    /// DOP853's extension at theta and its time derivative.
    fn contd8(&self, theta: f64) -> (SVector<f64, N>, SVector<f64, N>) {
        // dop853.f's CONTD8, y0 + s (ydiff + s1 (r3 + s (r4 + s1 (r5 + s (r6 + s1 (r7 + s r8)))))),
        // s1 = 1 - s, differentiated level by level.
        let k = &self.k;
        let s1 = 1.0 - theta;
        let c5 = k[4] + k[5] * theta;
        let d5 = k[5];
        let c4 = k[3] + c5 * s1;
        let d4 = d5 * s1 - c5;
        let c3 = k[2] + c4 * theta;
        let d3 = c4 + d4 * theta;
        let c2 = k[1] + c3 * s1;
        let d2 = d3 * s1 - c3;
        let c1 = k[0] + c2 * theta;
        let d1 = c2 + d2 * theta;
        let c0 = (self.y1 - self.y0) + c1 * s1;
        let d0 = d1 * s1 - c1;
        (self.y0 + c0 * theta, (c0 + d0 * theta) / self.h)
    }
}

/// Default of `max_steps_per_call`: about a minute of work, far beyond any sensible
/// communication step (a 2 s start-up takes about 2000 steps).
pub const DEFAULT_MAX_STEPS_PER_CALL: u64 = 10_000_000;

/// Stiff tests (|h lambda| > 6.1 after an accepted DOP853 step) before the hand-over to the
/// Rosenbrock table. dop853.f waits for 15 (its IASTI), meant for a stiffness report; a stepper
/// that acts on it pays each wasted step: 15 of them cost a short stiff run 40 % more than Rodas5P
/// alone (examples/explicit_peer.rs), 5 cost 5-10 %. A non-stiff problem never comes near it
/// (at the paper's parameters |h lambda| stays near 1.3).
pub const STIFF_TESTS: u32 = 5;

/// The run of non-stiff checks that ends a stiffness count (dop853.f's NONSTI = 6 while DOP853
/// steps) and, while Rodas5P steps, hands back to DOP853.
pub const NONSTIFF_RUN: u32 = 6;

/// Most DOP853 steps to a landing point over which [`Rosenbrock::spread`] divides the interval
/// evenly (further away the steps keep the controller's size).
pub const SPREAD_STEPS: f64 = 16.0;

/// How much longer than the controller's size an evenly divided step may be when that saves a
/// step: 3 %, within the controller's safety factor 0.9 (longer stretches fail more error tests;
/// the Performance chapter has the measurement).
pub const SPREAD_STRETCH: f64 = 1.03;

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
    /// Stiffness switching between DOP853 and the Rosenbrock table (solver_method auto).
    pub auto: bool,
    /// DOP853 takes the steps now (only with `auto`).
    pub explicit: bool,
    /// The switch's memory: DOP853's stiff tests (IASTI) and the non-stiff run (NONSTI) while
    /// explicit; the run of steps that DOP853 could take while implicit.
    pub stiff_count: u32,
    pub nonstiff_count: u32,
    /// Switches so far, and |h lambda| at the last one (for the log).
    pub switches: u64,
    pub last_switch: Option<(f64, f64)>,
}

/// `acc += a x`, element by element: the stage sums' inner loop, which the compiler unrolls and
/// vectorises for a fixed N (nalgebra's general `axpy` also scales `acc` by its beta).
#[inline]
pub(crate) fn add_scaled<const N: usize>(acc: &mut SVector<f64, N>, a: f64, x: &SVector<f64, N>) {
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
            auto: false,
            explicit: false,
            stiff_count: 0,
            nonstiff_count: 0,
            switches: 0,
            last_switch: None,
        }
    }

    /// With stiffness switching, starting with DOP853 (the problem is taken as non-stiff until
    /// it shows otherwise).
    pub fn with_auto_switching(mut self) -> Self {
        self.auto = true;
        self.explicit = true;
        self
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
    /// size"), for a method of the given order.
    fn initial_step<S: OdeSystem<N>>(&mut self, sys: &S, f0: &SVector<f64, N>, span: f64, order: u32) -> f64 {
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
            crate::math::powf(0.01 / dmax, 1.0 / (order as f64 + 1.0))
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
        let mut steps = 0u64;
        // f at the current point when the last DOP853 step computed it (first same as last);
        // not kept across calls, since the caller may change the state or the inputs between.
        let mut fsal: Option<SVector<f64, N>> = None;
        while self.t < t_end {
            if steps >= self.max_steps_per_call {
                return Err(StepError::TooManySteps { t: self.t, steps });
            }
            steps += 1;
            if self.explicit {
                fsal = Some(self.explicit_step(sys, t_end, land_at, dense_output, fsal)?);
            } else {
                fsal = None;
                self.implicit_step(sys, t_end, land_at, dense_output)?;
            }
        }
        Ok(())
    }

    /// The step size to try from `h` so that steps land exactly on `land_at`, stretching by at
    /// most 1 % rather than leave a sliver: (h, is it the landing step).
    fn landing(&self, h: f64, land_at: f64) -> (f64, bool) {
        let remaining = land_at - self.t;
        if remaining.is_finite() && h >= remaining * 0.99 {
            (remaining, true)
        } else {
            (h, false)
        }
    }

    /// DOP853's step size from the controller's `h` when the steps must land on `land_at`
    /// within [`SPREAD_STEPS`] steps: the remaining interval in equal parts, each at most
    /// [`SPREAD_STRETCH`] h, instead of full steps and a short last one: the step after a short
    /// one starts from the controller's size again and often fails its error test
    /// (examples/step_cost.rs measures it). The Rosenbrock steps keep their sizes: the default
    /// method's results stay bit for bit as released.
    fn spread(&self, h: f64, land_at: f64) -> f64 {
        let remaining = land_at - self.t;
        if !(remaining.is_finite() && h < remaining * 0.99) {
            return h;
        }
        let parts = (remaining / (h * SPREAD_STRETCH)).ceil();
        if parts <= SPREAD_STEPS {
            remaining / parts
        } else {
            h
        }
    }

    fn h_min(&self) -> f64 {
        16.0 * f64::EPSILON * self.t.abs().max(1.0)
    }

    /// The step size a step starts from: the one carried over, or the starting estimate for a
    /// method of `order`; at most `h_max`.
    fn first_size<S: OdeSystem<N>>(&mut self, sys: &S, f0: &SVector<f64, N>, span: f64, order: u32) -> f64 {
        match self.h_next {
            Some(h) => h,
            None => self.initial_step(sys, f0, span, order),
        }
        .min(self.h_max)
    }

    /// An attempt's size from `h`: (the size, the landing step?, the smallest size the time
    /// resolves), or underflow.
    fn attempt_size(&self, h: f64, land_at: f64) -> Result<(f64, bool, f64), StepError> {
        let (size, last) = self.landing(h, land_at);
        let h_min = self.h_min();
        if size < h_min && !last {
            return Err(StepError::StepSizeUnderflow { t: self.t, h: size });
        }
        Ok((size, last, h_min))
    }

    /// After a rejected attempt of size h with error `err`: the size to try next, `controlled(h)`
    /// for a finite error, a fifth of h for a non-finite one, which ends in an error once h is
    /// near the smallest size the time resolves.
    fn rejected(
        &mut self,
        err: f64,
        h: f64,
        h_min: f64,
        controlled: impl FnOnce(f64) -> f64,
    ) -> Result<f64, StepError> {
        self.stats.rejected_steps += 1;
        if err.is_finite() {
            Ok(controlled(h))
        } else if h < h_min * 1e3 {
            Err(StepError::NonFinite { t: self.t })
        } else {
            Ok(h * FAC_MIN)
        }
    }

    /// Take an accepted step of size h to `y1`: the controller's proposal `h_new` kept no larger
    /// than h after a rejection, and no smaller than the planned size after a shortened landing.
    #[allow(clippy::too_many_arguments)]
    fn accept(
        &mut self,
        h: f64,
        h_new: f64,
        planned: f64,
        last: bool,
        rejected_before: bool,
        land_at: f64,
        y1: SVector<f64, N>,
    ) {
        let mut h_new = h_new;
        if rejected_before {
            h_new = h_new.min(h);
        }
        if last {
            // The landing step was shortened; the planned size remains valid.
            h_new = h_new.max(planned);
        }
        self.t = if last { land_at } else { self.t + h };
        self.y = y1;
        self.h_next = Some(h_new.min(self.h_max));
        self.stats.accepted_steps += 1;
    }

    /// f(t, y), counted and checked.
    fn f_here<S: OdeSystem<N>>(&mut self, sys: &S) -> Result<SVector<f64, N>, StepError> {
        let f0 = sys.rhs(self.t, &self.y);
        self.stats.rhs_evaluations += 1;
        if f0.iter().all(|v| v.is_finite()) {
            Ok(f0)
        } else {
            Err(StepError::NonFinite { t: self.t })
        }
    }

    /// One accepted Rosenbrock step (after any rejected attempts).
    fn implicit_step<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t_end: f64,
        land_at: f64,
        dense_output: bool,
    ) -> Result<(), StepError> {
        let q = self.tableau.embedded_order as f64 + 1.0;
        let f0 = self.f_here(sys)?;
        let (jac, dfdt) = sys.jacobian(self.t, &self.y, &f0);
        self.stats.jacobian_evaluations += 1;
        let mut h = self.first_size(sys, &f0, t_end - self.t, self.tableau.order);
        let mut rejected_before = false;
        loop {
            // The size planned before landing: what the controller proposed.
            let planned = h;
            let (size, last, h_min) = self.attempt_size(h, land_at)?;
            h = size;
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
                let mut k = [SVector::zeros(); DENSE_ROWS];
                k[..tableau::MAX_DENSE].copy_from_slice(&attempt.dense);
                self.dense = dense_output.then_some(DenseSegment {
                    t0: self.t,
                    h,
                    y0: self.y,
                    y1: attempt.y1,
                    k,
                    explicit: false,
                });
                let increment = attempt.y1 - self.y;
                self.last_accepted = Some((h, err.max(1e-2)));
                self.accept(h, h / fac, planned, last, rejected_before, land_at, attempt.y1);
                if self.auto {
                    let h_next = self.h_next.unwrap_or(h);
                    self.consider_explicit(&jac, &increment, h_next);
                }
                return Ok(());
            }
            // The very first attempt failing says the starting estimate was far off: a tenth.
            let first_attempt = self.stats.accepted_steps == 0 && !rejected_before;
            h = self.rejected(err, h, h_min, |h| {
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

    /// One accepted DOP853 step; returns f at the new point (the next step's first stage). The
    /// step-size control is dop853.f's with its defaults (beta = 0: exponent 1/8, factors
    /// limited to [1/3, 6] ... 0.333 and 6, safety 0.9).
    fn explicit_step<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t_end: f64,
        land_at: f64,
        dense_output: bool,
        fsal: Option<SVector<f64, N>>,
    ) -> Result<SVector<f64, N>, StepError> {
        const FAC1: f64 = 0.333;
        const FAC2: f64 = 6.0;
        let f0 = match fsal {
            Some(f) => f,
            None => self.f_here(sys)?,
        };
        let tab = &explicit::DOP853;
        let mut h = self.first_size(sys, &f0, t_end - self.t, tab.order);
        let mut rejected_before = false;
        loop {
            let planned = h;
            let (size, last, h_min) = self.attempt_size(self.spread(h, land_at), land_at)?;
            h = size;
            let step = explicit::step(tab, sys, self.t, &self.y, &f0, h, &self.tol, dense_output);
            self.stats.rhs_evaluations += step.evaluations;
            let err = step.err;
            if err <= 1.0 {
                let fac = (crate::math::powf(err, 1.0 / 8.0) / SAFETY).clamp(1.0 / FAC2, 1.0 / FAC1);
                self.dense =
                    step.dense.map(|k| DenseSegment { t0: self.t, h, y0: self.y, y1: step.y1, k, explicit: true });
                // The Rosenbrock controller's memory belongs to its own steps.
                self.last_accepted = None;
                self.accept(h, h / fac, planned, last, rejected_before, land_at, step.y1);
                self.stiffness_test(step.h_lambda);
                return Ok(step.f1);
            }
            h = self.rejected(err, h, h_min, |h| h / (crate::math::powf(err, 1.0 / 8.0) / SAFETY).min(1.0 / FAC1))?;
            rejected_before = true;
        }
    }

    /// dop853.f's stiffness detection after an accepted DOP853 step: |h lambda| above 6.1 on STIFF_TESTS
    /// tests, with no run of 6 below it in between, hands the integration to the Rosenbrock
    /// table (its step size carries over; its controller starts afresh).
    fn stiffness_test(&mut self, h_lambda: f64) {
        if h_lambda > 6.1 {
            self.nonstiff_count = 0;
            self.stiff_count += 1;
            if self.stiff_count >= STIFF_TESTS {
                self.switch(false, h_lambda);
            }
        } else {
            self.nonstiff_count = (self.nonstiff_count + 1).min(NONSTIFF_RUN);
            if self.nonstiff_count >= NONSTIFF_RUN {
                self.stiff_count = 0;
            }
        }
    }

    /// After an accepted Rosenbrock step in auto mode (every fourth, to keep its cost small): the
    /// Jacobian's spectral radius rho by power iteration, started from the step's increment; when
    /// h_next rho stays below 3 (half DOP853's stiffness bound) on 6 checks in a row, DOP853 can
    /// take the Rosenbrock step size and goes on.
    fn consider_explicit(&mut self, jac: &SMatrix<f64, N, N>, increment: &SVector<f64, N>, h_next: f64) {
        if !self.stats.accepted_steps.is_multiple_of(4) {
            return;
        }
        // |trace J| / N bounds rho from below (the trace is the eigenvalues' sum): where it alone
        // says the step is far beyond DOP853's reach, as while a stiff mode dominates, the power
        // iteration (8 products with J every fourth step) is not needed (examples/explicit_peer.rs
        // measures what it saves).
        let bound = h_next * trace_bound(jac);
        let h_rho = if bound >= 3.0 { bound } else { h_next * spectral_radius(jac, increment) };
        if h_rho < 3.0 {
            self.nonstiff_count += 1;
            if self.nonstiff_count >= NONSTIFF_RUN {
                self.switch(true, h_rho);
            }
        } else {
            self.nonstiff_count = 0;
        }
    }

    fn switch(&mut self, to_explicit: bool, h_lambda: f64) {
        self.explicit = to_explicit;
        self.stiff_count = 0;
        self.nonstiff_count = 0;
        self.switches += 1;
        self.last_switch = Some((self.t, h_lambda));
        self.last_accepted = None;
    }

    /// Take exactly one step of size h, without error control (for convergence studies).
    pub fn fixed_step<S: OdeSystem<N>>(&mut self, sys: &S, h: f64) -> Result<f64, StepError> {
        let f0 = sys.rhs(self.t, &self.y);
        let (jac, dfdt) = sys.jacobian(self.t, &self.y, &f0);
        self.stats.rhs_evaluations += 1;
        self.stats.jacobian_evaluations += 1;
        let attempt = self.attempt(sys, h, &jac, &dfdt, &f0, true).ok_or(StepError::SingularMatrix { t: self.t })?;
        let mut k = [SVector::zeros(); DENSE_ROWS];
        k[..tableau::MAX_DENSE].copy_from_slice(&attempt.dense);
        self.dense = Some(DenseSegment { t0: self.t, h, y0: self.y, y1: attempt.y1, k, explicit: false });
        self.t += h;
        self.y = attempt.y1;
        self.stats.accepted_steps += 1;
        Ok(attempt.err)
    }
}

/// |trace(jac)| / N, a lower bound of the spectral radius: the trace is the sum of the N
/// eigenvalues, none of modulus above rho.
pub fn trace_bound<const N: usize>(jac: &SMatrix<f64, N, N>) -> f64 {
    jac.trace().abs() / N as f64
}

/// The spectral radius of `jac` (the largest eigenvalue modulus), estimated by 8 steps of the
/// power iteration from `start`: (|J^8 v| / |J^4 v|)^(1/4), which also converges for a dominant
/// complex pair (the oscillating modes of a mechanical system).
pub fn spectral_radius<const N: usize>(jac: &SMatrix<f64, N, N>, start: &SVector<f64, N>) -> f64 {
    let mut v = if start.iter().any(|x| *x != 0.0) && start.iter().all(|x| x.is_finite()) {
        *start
    } else {
        SVector::from_element(1.0)
    };
    let mut log_growth = [0.0; 8];
    for g in log_growth.iter_mut() {
        let n0 = v.norm();
        if n0 == 0.0 || !n0.is_finite() {
            return 0.0;
        }
        v /= n0;
        v = jac * v;
        *g = v.norm();
    }
    // |J^8 v| / |J^4 v| from the per-step growth factors of the last four steps.
    let product: f64 = log_growth[4..].iter().product();
    if product > 0.0 && product.is_finite() {
        crate::math::powf(product, 0.25)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests;
