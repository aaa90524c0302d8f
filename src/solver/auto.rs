//! `auto`: stiffness switching. The explicit pair DOP853 ([`super::explicit`]) takes the steps
//! while the problem is not stiff (no Jacobian, no factorisation), and hands over to the
//! Rosenbrock method when DOP853's stiffness test (Hairer's `HLAMB > 6.1` on [`STIFF_TESTS`]
//! steps out of any run without 6 non-stiff ones, dop853.f) says its steps are limited by
//! stability; back when the Jacobian's spectral radius, estimated by power iteration on the
//! Jacobian the Rosenbrock step computes anyway, would let DOP853 take the Rosenbrock step size
//! with a margin of two on 6 steps in a row (the hysteresis of LSODA's switch, Petzold 1983).

use super::{explicit, Fsal, Goal, OdeSystem, Rosenbrock, StepError, Stepper, Stepping};
use nalgebra::{SMatrix, SVector};

/// Stiff tests (|h lambda| > 6.1 after an accepted DOP853 step) before the hand-over to the
/// Rosenbrock table. dop853.f waits for 15 (its IASTI), meant for a stiffness report; a stepper
/// that acts on it pays for each wasted explicit step on a stiff problem, so fewer tests hand
/// over sooner (examples/explicit_peer.rs measures the cost). A non-stiff problem never comes
/// near the threshold (at the paper's parameters |h lambda| stays well below it).
pub const STIFF_TESTS: u32 = 5;

/// The run of non-stiff checks that ends a stiffness count (dop853.f's NONSTI = 6 while DOP853
/// steps) and, while Rodas5P steps, hands back to DOP853.
pub const NONSTIFF_RUN: u32 = 6;

/// The switch's memory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Switch {
    /// DOP853 takes the steps now.
    pub explicit: bool,
    /// DOP853's stiff tests (IASTI) and the non-stiff run (NONSTI) while explicit; the run of
    /// steps that DOP853 could take while implicit.
    pub stiff_count: u32,
    pub nonstiff_count: u32,
    /// Switches so far, and (t, |h lambda|) at the last one (for the log).
    pub switches: u64,
    pub last_switch: Option<(f64, f64)>,
}

/// A Rosenbrock stepper, the DOP853 steps it is spared where they suffice, and the switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Auto<const N: usize> {
    pub rosenbrock: Rosenbrock<N>,
    pub switch: Switch,
}

impl<const N: usize> Auto<N> {
    /// Starting with DOP853 (the problem is taken as non-stiff until it shows otherwise).
    pub fn new(rosenbrock: Rosenbrock<N>) -> Self {
        Auto { rosenbrock, switch: Switch { explicit: true, ..Switch::default() } }
    }

    /// dop853.f's stiffness detection after an accepted DOP853 step: |h lambda| above 6.1 on
    /// STIFF_TESTS tests, with no run of 6 below it in between, hands the integration to the
    /// Rosenbrock table (its step size carries over; its controller starts afresh).
    fn stiffness_test(&mut self, h_lambda: f64) {
        let sw = &mut self.switch;
        if h_lambda > 6.1 {
            sw.nonstiff_count = 0;
            sw.stiff_count += 1;
            if sw.stiff_count >= STIFF_TESTS {
                self.hand_over(false, h_lambda);
            }
        } else {
            sw.nonstiff_count = (sw.nonstiff_count + 1).min(NONSTIFF_RUN);
            if sw.nonstiff_count >= NONSTIFF_RUN {
                sw.stiff_count = 0;
            }
        }
    }

    /// After an accepted Rosenbrock step (every fourth, to keep its cost small): h_next times
    /// the Jacobian's spectral radius rho, by power iteration started from the step's increment.
    fn h_rho(st: &Stepping<N>, jac: &SMatrix<f64, N, N>, increment: &SVector<f64, N>) -> Option<f64> {
        if !st.stats.accepted_steps.is_multiple_of(4) {
            return None;
        }
        let h_next = st.h_next.unwrap_or(0.0);
        // |trace J| / N bounds rho from below (the trace is the eigenvalues' sum): where it alone
        // says the step is far beyond DOP853's reach, as while a stiff mode dominates, the power
        // iteration (8 products with J every fourth step) is not needed (examples/explicit_peer.rs
        // measures what it saves).
        let bound = h_next * trace_bound(jac);
        Some(if bound >= 3.0 { bound } else { h_next * spectral_radius(jac, increment) })
    }

    /// When h_next rho stays below 3 (half DOP853's stiffness bound) on 6 checks in a row,
    /// DOP853 can take the Rosenbrock step size and goes on.
    fn consider_explicit(&mut self, h_rho: f64) {
        if h_rho < 3.0 {
            self.switch.nonstiff_count += 1;
            if self.switch.nonstiff_count >= NONSTIFF_RUN {
                self.hand_over(true, h_rho);
            }
        } else {
            self.switch.nonstiff_count = 0;
        }
    }

    fn hand_over(&mut self, to_explicit: bool, h_lambda: f64) {
        let t = self.rosenbrock.stepping.t;
        let sw = &mut self.switch;
        sw.explicit = to_explicit;
        sw.stiff_count = 0;
        sw.nonstiff_count = 0;
        sw.switches += 1;
        sw.last_switch = Some((t, h_lambda));
        self.rosenbrock.last_accepted = None;
    }
}

impl<const N: usize> Stepper<N> for Auto<N> {
    fn stepping(&self) -> &Stepping<N> {
        &self.rosenbrock.stepping
    }

    fn stepping_mut(&mut self) -> &mut Stepping<N> {
        &mut self.rosenbrock.stepping
    }

    fn step<S: OdeSystem<N>>(&mut self, sys: &S, goal: Goal, fsal: &mut Fsal<N>) -> Result<(), StepError> {
        if self.switch.explicit {
            let h_lambda = explicit::accepted_step(&mut self.rosenbrock.stepping, sys, goal, fsal)?;
            // The Rosenbrock controller's memory belongs to its own steps.
            self.rosenbrock.last_accepted = None;
            self.stiffness_test(h_lambda);
        } else {
            *fsal = None;
            let mut h_rho = None;
            self.rosenbrock.accepted_step(sys, goal, |st, jac, increment| {
                h_rho = Self::h_rho(st, jac, increment);
            })?;
            if let Some(h_rho) = h_rho {
                self.consider_explicit(h_rho);
            }
        }
        Ok(())
    }

    fn forget_history(&mut self) {
        self.rosenbrock.forget_history();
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
