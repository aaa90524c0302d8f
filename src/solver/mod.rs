//! Adaptive steppers for small dense systems, each a type behind one stepping trait,
//! [`Stepper`]: [`Rosenbrock`] (the ROW methods of [`tableau`], Rodas5P, Rodas4, Rodas4P: the
//! coefficients are data, read by one step, error estimate, controller and dense output),
//! and [`Auto`], which holds a Rosenbrock stepper and the stiffness switch and takes the steps
//! of DOP853 (the explicit pair of [`explicit`]) where the problem is not stiff (the tests also
//! run DOP853 alone, as `Dop853`). What every
//! stepper keeps between steps (the point reached, tolerances, the step size to try, counters,
//! the dense output) is one [`Stepping`]. They know nothing of vibration tables: a system
//! supplies `f(t, y)` and its Jacobian through [`OdeSystem`].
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

mod auto;
pub mod explicit;
mod linalg;
mod rosenbrock;
pub mod tableau;

pub use auto::{spectral_radius, trace_bound, Auto, Switch, NONSTIFF_RUN, STIFF_TESTS};
#[cfg(test)]
pub use explicit::Dop853;
pub use linalg::{Factorisation, FullLu, SecondOrder};
use nalgebra::{SMatrix, SVector};
pub use rosenbrock::Rosenbrock;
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

/// Most DOP853 steps to a landing point over which `Stepping::spread` divides the interval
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

/// What every stepper keeps between steps: plain data, so it can be copied or serialized.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepping<const N: usize> {
    pub tol: Tolerances<N>,
    pub t: f64,
    pub y: SVector<f64, N>,
    /// Step size to try next; None until the first step picks one.
    pub h_next: Option<f64>,
    /// Upper bound of the step size (infinite by default).
    pub h_max: f64,
    /// Most steps one `advance` may take, so that an absurd request cannot hang the caller.
    pub max_steps_per_call: u64,
    pub stats: Stats,
    pub dense: Option<DenseSegment<N>>,
}

/// `acc += a x`, element by element: the stage sums' inner loop, which the compiler unrolls and
/// vectorises for a fixed N (nalgebra's general `axpy` also scales `acc` by its beta).
#[inline]
pub(crate) fn add_scaled<const N: usize>(acc: &mut SVector<f64, N>, a: f64, x: &SVector<f64, N>) {
    for (o, xi) in acc.iter_mut().zip(x.iter()) {
        *o += a * xi;
    }
}

/// Where steps go: until `t >= t_end`, shortening a step only to land exactly on `land_at`
/// (`land_at >= t_end`; infinite: never). With `land_at > t_end` the last step may pass `t_end`,
/// and the dense output covers it. Without `dense_output` the steps skip the continuous
/// extension (the dense output stays None): a caller that never interpolates saves it.
#[derive(Debug, Clone, Copy)]
pub struct Goal {
    pub t_end: f64,
    pub land_at: f64,
    pub dense_output: bool,
}

/// f at the current point, carried from one step to the next where the method's last stage is
/// the next step's first (first same as last), else None.
pub type Fsal<const N: usize> = Option<SVector<f64, N>>;

/// One stepping trait: a stepper takes accepted steps from its [`Stepping`]; the loop to an end
/// time, the rewind to a point of the solution and the restart after an input jump are shared.
pub trait Stepper<const N: usize> {
    fn stepping(&self) -> &Stepping<N>;
    fn stepping_mut(&mut self) -> &mut Stepping<N>;

    /// One accepted step (after any rejected attempts) toward the goal. `fsal` holds f at the
    /// current point when the previous step of this call computed it (first same as last), and
    /// on return f at the new point or None.
    fn step<S: OdeSystem<N>>(&mut self, sys: &S, goal: Goal, fsal: &mut Fsal<N>) -> Result<(), StepError>;

    /// Forget the step-size controller's error history (it describes the old solution).
    fn forget_history(&mut self);

    /// Take steps to the goal. On error the stepper stays at the last accepted point.
    fn advance<S: OdeSystem<N>>(&mut self, sys: &S, goal: Goal) -> Result<(), StepError> {
        let mut steps = 0u64;
        // Not kept across calls: the caller may change the state or the inputs between them.
        let mut fsal = None;
        while self.stepping().t < goal.t_end {
            if steps >= self.stepping().max_steps_per_call {
                return Err(StepError::TooManySteps { t: self.stepping().t, steps });
            }
            steps += 1;
            self.step(sys, goal, &mut fsal)?;
        }
        Ok(())
    }

    /// Go back to (t, y) on the current solution (a point of the dense output): the step-size
    /// history stays valid, only the steps past t are dropped.
    fn rewind(&mut self, t: f64, y: SVector<f64, N>) {
        let s = self.stepping_mut();
        s.t = t;
        s.y = y;
        s.dense = None;
    }

    /// Go on from (t, y) after a jump of the system's inputs: the solution from here is smooth,
    /// but another one. Its error history (the predictive controller's memory) and the dense
    /// output describe the old solution and are forgotten; the step size to try next is kept,
    /// since an input that moves a little at every communication point (a drive or controller
    /// FMU) leaves the solution's time scales as they were, and the error test of the first step
    /// corrects it where the jump changed them. A fresh start would instead spend the starting
    /// step-size estimate and several short steps after every communication point.
    fn restart_after_jump(&mut self, t: f64, y: SVector<f64, N>) {
        self.rewind(t, y);
        self.forget_history();
    }
}

impl<const N: usize> Stepping<N> {
    pub fn new(tol: Tolerances<N>, t0: f64, y0: SVector<f64, N>) -> Self {
        Stepping {
            tol,
            t: t0,
            y: y0,
            h_next: None,
            h_max: f64::INFINITY,
            max_steps_per_call: DEFAULT_MAX_STEPS_PER_CALL,
            stats: Stats::default(),
            dense: None,
        }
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
}

/// The table's stepper, as `solver_method` picks it: one of the Rosenbrock tables, or `auto`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator<const N: usize> {
    Rosenbrock(Rosenbrock<N>),
    Auto(Auto<N>),
}

impl<const N: usize> Integrator<N> {
    /// The Rosenbrock stepper: the whole integrator, or the one `auto` hands stiff parts to.
    pub fn rosenbrock(&self) -> &Rosenbrock<N> {
        match self {
            Integrator::Rosenbrock(r) => r,
            Integrator::Auto(a) => &a.rosenbrock,
        }
    }

    /// The stiffness switch's state, for `auto`.
    pub fn switch(&self) -> Option<&Switch> {
        match self {
            Integrator::Rosenbrock(_) => None,
            Integrator::Auto(a) => Some(&a.switch),
        }
    }
}

impl<const N: usize> Stepper<N> for Integrator<N> {
    fn stepping(&self) -> &Stepping<N> {
        &self.rosenbrock().stepping
    }

    fn stepping_mut(&mut self) -> &mut Stepping<N> {
        match self {
            Integrator::Rosenbrock(r) => &mut r.stepping,
            Integrator::Auto(a) => &mut a.rosenbrock.stepping,
        }
    }

    fn step<S: OdeSystem<N>>(&mut self, sys: &S, goal: Goal, fsal: &mut Fsal<N>) -> Result<(), StepError> {
        match self {
            Integrator::Rosenbrock(r) => r.step(sys, goal, fsal),
            Integrator::Auto(a) => a.step(sys, goal, fsal),
        }
    }

    fn forget_history(&mut self) {
        match self {
            Integrator::Rosenbrock(r) => r.forget_history(),
            Integrator::Auto(a) => a.forget_history(),
        }
    }

    /// The stepper's own loop, chosen once per call rather than at every step: each loop then
    /// holds one stepper's code, which the compiler optimises as a whole
    /// (scripts/step_instructions.sh measures the difference).
    fn advance<S: OdeSystem<N>>(&mut self, sys: &S, goal: Goal) -> Result<(), StepError> {
        match self {
            Integrator::Rosenbrock(r) => r.advance(sys, goal),
            Integrator::Auto(a) => a.advance(sys, goal),
        }
    }
}

#[cfg(test)]
mod tests;
