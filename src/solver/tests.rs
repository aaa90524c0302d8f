//! Tests of the integrator on problems with known solutions.

// Test problems and references with the platform's own functions (an independent
// implementation); the FMU's code uses crate::math.
#![allow(clippy::disallowed_methods)]

use super::*;
use nalgebra::{Matrix2, Vector1, Vector2};

/// Integrate to exactly `t_end` with dense output: a stepper on its own, as these tests drive
/// it (the library's callers advance to a `Goal` of their own).
fn advance_to<const N: usize, S: OdeSystem<N>, T: Stepper<N>>(
    stepper: &mut T,
    sys: &S,
    t_end: f64,
) -> Result<(), StepError> {
    stepper.advance(sys, Goal { t_end, land_at: t_end, dense_output: true })
}

impl<const N: usize> Tolerances<N> {
    fn uniform(rtol: f64, atol: f64) -> Self {
        Tolerances { rtol: SVector::from_element(rtol), atol: SVector::from_element(atol) }
    }
}

/// u' = -v (u^2 + v^2), v' = u (u^2 + v^2): a nonlinear rotation; from (1, 0) the radius stays 1
/// and the solution is (cos t, sin t).
struct NonlinearRotation;

impl OdeSystem<2> for NonlinearRotation {
    type Factorisation = super::FullLu<2>;
    fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        let r2 = y[0] * y[0] + y[1] * y[1];
        Vector2::new(-y[1] * r2, y[0] * r2)
    }
    fn jacobian(&self, _t: f64, y: &Vector2<f64>, _f: &Vector2<f64>) -> (Matrix2<f64>, Vector2<f64>) {
        let (u, v) = (y[0], y[1]);
        let r2 = u * u + v * v;
        (Matrix2::new(-2.0 * u * v, -r2 - 2.0 * v * v, r2 + 2.0 * u * u, 2.0 * u * v), Vector2::zeros())
    }
}

/// Prothero-Robinson: y' = lambda (y - sin t) + cos t, solution sin t from y(0) = 0. It depends
/// on time, so it checks the df/dt term; with lambda = -1e6 it is very stiff.
struct ProtheroRobinson {
    lambda: f64,
}

impl OdeSystem<1> for ProtheroRobinson {
    type Factorisation = super::FullLu<1>;
    fn rhs(&self, t: f64, y: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(self.lambda * (y[0] - t.sin()) + t.cos())
    }
    fn jacobian(&self, t: f64, _y: &Vector1<f64>, _f: &Vector1<f64>) -> (SMatrix<f64, 1, 1>, Vector1<f64>) {
        (SMatrix::<f64, 1, 1>::new(self.lambda), Vector1::new(-self.lambda * t.cos() - t.sin()))
    }
}

fn fixed_step_error<const N: usize, S: OdeSystem<N>>(
    tab: &'static Tableau,
    sys: &S,
    y0: SVector<f64, N>,
    t_end: f64,
    steps: usize,
    exact: &SVector<f64, N>,
) -> f64 {
    let mut integ = Rosenbrock::new(tab, Tolerances::uniform(1e-6, 1e-6), 0.0, y0);
    let h = t_end / steps as f64;
    for _ in 0..steps {
        integ.fixed_step(sys, h).unwrap();
    }
    (integ.stepping().y - exact).amax()
}

/// Observed orders from halving the step, log2(e(h) / e(h/2)), for step counts from `base`
/// up to 64 * base, keeping only pairs whose errors stand above round-off (1e-12): the last one
/// is the most asymptotic estimate.
fn observed_orders<F: Fn(usize) -> f64>(err: F, base: usize) -> Vec<f64> {
    let errors: Vec<f64> = (0..7).map(|k| err(base << k)).collect();
    errors.windows(2).filter(|w| w[1] > 1e-12).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn every_tableau_shows_its_order_on_a_nonlinear_problem() {
    for tab in tableau::ALL {
        let exact = Vector2::new(2.0f64.cos(), 2.0f64.sin());
        let orders =
            observed_orders(|n| fixed_step_error(tab, &NonlinearRotation, Vector2::new(1.0, 0.0), 2.0, n, &exact), 16);
        // Asymptotic order p shows as p +- 0.3 once the steps are small enough.
        let last = *orders.last().unwrap();
        assert!((last - tab.order as f64).abs() < 0.3, "{}: observed orders {orders:?}", tab.name);
    }
}

#[test]
fn every_tableau_shows_its_order_with_time_dependence() {
    for tab in tableau::ALL {
        let sys = ProtheroRobinson { lambda: -1.0 };
        let exact = Vector1::new(1.0f64.sin());
        let orders = observed_orders(|n| fixed_step_error(tab, &sys, Vector1::new(0.0), 1.0, n, &exact), 4);
        let last = *orders.last().unwrap();
        // A wrong d_i (the df/dt coefficients) drops the order to 1 or 2.
        assert!(last > tab.order as f64 - 0.3, "{}: observed orders {orders:?}", tab.name);
    }
}

#[test]
fn stiff_linear_problem_is_solved_with_large_steps() {
    // lambda h = -1e5 per step: an explicit method would explode; an L-stable stiffly accurate
    // Rosenbrock method follows the slow solution sin t with the accuracy of the non-stiff one.
    for tab in tableau::ALL {
        let sys = ProtheroRobinson { lambda: -1e6 };
        let err = fixed_step_error(tab, &sys, Vector1::new(0.0), 1.0, 10, &Vector1::new(1.0f64.sin()));
        assert!(err < 1e-6, "{}: error {err:e}", tab.name);
    }
}

#[test]
fn adaptive_error_follows_the_tolerance() {
    for tab in tableau::ALL {
        let mut errors = vec![];
        for tol in [1e-4, 1e-6, 1e-8] {
            let mut integ = Rosenbrock::new(tab, Tolerances::uniform(tol, tol), 0.0, Vector2::new(1.0, 0.0));
            advance_to(&mut integ, &NonlinearRotation, 10.0).unwrap();
            assert_eq!(integ.stepping().t, 10.0, "lands exactly on the end time");
            let err = (integ.stepping().y - Vector2::new(10.0f64.cos(), 10.0f64.sin())).amax();
            errors.push(err);
            // Global error within two orders of the local tolerance over 1.6 revolutions.
            assert!(err < 100.0 * tol, "{} tol {tol:e}: error {err:e}", tab.name);
        }
        assert!(errors[2] < errors[0] * 1e-2, "{}: {errors:?}", tab.name);
    }
}

#[test]
fn stiff_adaptive_run_needs_few_steps() {
    let sys = ProtheroRobinson { lambda: -1e6 };
    let mut integ = Rosenbrock::new(&tableau::RODAS5P, Tolerances::uniform(1e-6, 1e-8), 0.0, Vector1::new(0.0));
    advance_to(&mut integ, &sys, 10.0).unwrap();
    assert!((integ.stepping().y[0] - 10.0f64.sin()).abs() < 1e-5);
    // Stability does not limit the step: the count is that of the smooth solution.
    assert!(integ.stepping().stats.accepted_steps < 200, "{:?}", integ.stepping().stats);
}

#[test]
fn dense_output_is_accurate_inside_the_step() {
    for tab in tableau::ALL {
        // Dense output of order q (Rodas4, Rodas4P: 3, Rodas5P: 4, the tables' dense_order, from
        // their sources) has a local error O(h^(q+1)) inside a step and its derivative O(h^q):
        // the observed orders at small h must be those, to 0.1.
        let mid_error = |h: f64| {
            let mut integ = Rosenbrock::new(tab, Tolerances::uniform(1e-6, 1e-6), 0.0, Vector2::new(1.0, 0.0));
            integ.fixed_step(&NonlinearRotation, h).unwrap();
            let d = integ.stepping().dense.unwrap();
            let t = 0.37 * h;
            let value_err = (d.value(t) - Vector2::new(t.cos(), t.sin())).amax();
            let deriv_err = (d.derivative(t) - Vector2::new(-t.sin(), t.cos())).amax();
            (value_err, deriv_err)
        };
        let (e1, d1) = mid_error(0.05);
        let (e2, d2) = mid_error(0.025);
        let (value_order, derivative_order) = ((e1 / e2).log2(), (d1 / d2).log2());
        let q = tab.dense_order as f64;
        assert!((value_order - (q + 1.0)).abs() < 0.1, "{}: dense value order {value_order}", tab.name);
        assert!((derivative_order - q).abs() < 0.1, "{}: dense derivative order {derivative_order}", tab.name);
        // The ends of the segment are the step's own points.
        let mut integ = Rosenbrock::new(tab, Tolerances::uniform(1e-6, 1e-6), 0.0, Vector2::new(1.0, 0.0));
        integ.fixed_step(&NonlinearRotation, 0.1).unwrap();
        let d = integ.stepping().dense.unwrap();
        assert!((d.value(0.0) - d.y0).amax() < 1e-15 && (d.value(0.1) - d.y1).amax() < 1e-15);
    }
}

#[test]
fn step_size_carries_over_between_calls() {
    let mut one = Rosenbrock::new(&tableau::RODAS5P, Tolerances::uniform(1e-8, 1e-8), 0.0, Vector2::new(1.0, 0.0));
    advance_to(&mut one, &NonlinearRotation, 2.0).unwrap();
    let mut many = Rosenbrock::new(&tableau::RODAS5P, Tolerances::uniform(1e-8, 1e-8), 0.0, Vector2::new(1.0, 0.0));
    for k in 1..=20 {
        advance_to(&mut many, &NonlinearRotation, 0.1 * k as f64).unwrap();
    }
    // Landing on 20 intermediate points costs at most those 20 extra steps, not a restart each.
    let extra = many.stepping().stats.accepted_steps as i64 - one.stepping().stats.accepted_steps as i64;
    assert!(extra <= 20, "one call {:?}, twenty calls {:?}", one.stepping().stats, many.stepping().stats);
}

#[test]
fn a_blow_up_ends_in_an_error_not_a_hang() {
    // y' = y^2 from y(0) = 1 blows up at t = 1: the stepper must stop there with an error.
    struct BlowUp;
    impl OdeSystem<1> for BlowUp {
        type Factorisation = super::FullLu<1>;
        fn rhs(&self, _t: f64, y: &Vector1<f64>) -> Vector1<f64> {
            Vector1::new(y[0] * y[0])
        }
        fn jacobian(&self, _t: f64, y: &Vector1<f64>, _f: &Vector1<f64>) -> (SMatrix<f64, 1, 1>, Vector1<f64>) {
            (SMatrix::<f64, 1, 1>::new(2.0 * y[0]), Vector1::zeros())
        }
    }
    let mut integ = Rosenbrock::new(&tableau::RODAS5P, Tolerances::uniform(1e-6, 1e-6), 0.0, Vector1::new(1.0));
    let err = advance_to(&mut integ, &BlowUp, 2.0).unwrap_err();
    // The numerical solution runs into its own singularity within a hair of t = 1.
    assert!((integ.stepping().t - 1.0).abs() < 1e-2, "stopped at {}: {err}", integ.stepping().t);
    assert!(matches!(err, StepError::StepSizeUnderflow { .. } | StepError::NonFinite { .. }), "{err}");
}

#[test]
fn the_step_limit_per_call_is_enforced() {
    let mut integ = Rosenbrock::new(&tableau::RODAS5P, Tolerances::uniform(1e-8, 1e-8), 0.0, Vector2::new(1.0, 0.0));
    integ.stepping.max_steps_per_call = 10;
    let err = advance_to(&mut integ, &NonlinearRotation, 100.0).unwrap_err();
    assert!(matches!(err, StepError::TooManySteps { steps: 10, .. }), "{err}");
    assert_eq!(integ.stepping().stats.accepted_steps, 10);
}

// ---- DOP853 and the stiffness switch ---------------------------------------------------------

/// The order conditions a Runge-Kutta method of order p must meet, written from the theory
/// (Butcher; Hairer, Norsett and Wanner I, section II.2, Table 2.2): here the row-sum condition
/// c_i = sum_j a_ij, the quadrature conditions sum b_i c_i^(q-1) = 1/q for q = 1..8, and the
/// simplest non-quadrature ones up to order 4 (sum b_i a_ij c_j = 1/6, sum b_i c_i a_ij c_j = 1/8,
/// sum b_i a_ij c_j^2 = 1/12, sum b_i a_ij a_jk c_k = 1/24). They are not the code's own tables,
/// so a mistyped coefficient shows here.
#[test]
fn dop853_meets_the_order_conditions() {
    let tab = &explicit::DOP853;
    for i in 0..explicit::STAGES {
        let row_sum: f64 = tab.a[i].iter().sum();
        assert!((row_sum - tab.c[i]).abs() < 1e-13, "stage {i}: sum a = {row_sum}, c = {}", tab.c[i]);
    }
    let b = &tab.b;
    let c = &tab.c[..explicit::METHOD_STAGES];
    for q in 1..=8 {
        let sum: f64 = b.iter().zip(c).map(|(bi, ci)| bi * ci.powi(q - 1)).sum();
        assert!((sum - 1.0 / q as f64).abs() < 1e-13, "quadrature order {q}: {sum}");
    }
    let a = |i: usize, j: usize| tab.a[i][j];
    let m = explicit::METHOD_STAGES;
    let (mut t6, mut t8, mut t12, mut t24) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..m {
        for j in 0..m {
            t6 += b[i] * a(i, j) * c[j];
            t8 += b[i] * c[i] * a(i, j) * c[j];
            t12 += b[i] * a(i, j) * c[j] * c[j];
            for (k, ck) in c.iter().enumerate() {
                t24 += b[i] * a(i, j) * a(j, k) * ck;
            }
        }
    }
    for (got, want) in [(t6, 1.0 / 6.0), (t8, 1.0 / 8.0), (t12, 1.0 / 12.0), (t24, 1.0 / 24.0)] {
        assert!((got - want).abs() < 1e-13, "{got} vs {want}");
    }
    // The FSAL stage's row is b.
    assert_eq!(&tab.a[12][..m], &b[..]);
}

/// DOP853 with fixed steps on the nonlinear rotation: the observed order is 8.
#[test]
fn dop853_shows_order_8_and_its_dense_output_order_7() {
    let tol = Tolerances::uniform(1.0, 1.0);
    let run = |n: usize, dense_at: Option<f64>| {
        let h = 2.0 / n as f64;
        let (mut t, mut y) = (0.0, Vector2::new(1.0, 0.0));
        let mut at = None;
        for _ in 0..n {
            let f0 = NonlinearRotation.rhs(t, &y);
            let st = explicit::step(&explicit::DOP853, &NonlinearRotation, t, &y, &f0, h, &tol, true);
            if let (Some(tq), Some(rows)) = (dense_at, st.dense) {
                if tq > t && tq <= t + h && at.is_none() {
                    let seg = DenseSegment { t0: t, h, y0: y, y1: st.y1, k: rows, explicit: true };
                    at = Some((seg.value(tq) - Vector2::new(tq.cos(), tq.sin())).amax());
                }
            }
            t += h;
            y = st.y1;
        }
        (y, at)
    };
    let exact = Vector2::new(2.0f64.cos(), 2.0f64.sin());
    let orders = observed_orders(|n| (run(n, None).0 - exact).amax(), 4);
    let last = *orders.last().unwrap();
    assert!((last - 8.0).abs() < 0.4, "observed orders {orders:?}");
    // The continuous extension inside the first step (theta = 0.4 of it): local error h^8, so
    // halving the step divides it by 2^8 (order 7 globally).
    let local = |n: usize| run(n, Some(0.4 * 2.0 / n as f64)).1.unwrap();
    let ratios: Vec<f64> = (2..6).map(|k| (local(1 << k) / local(1 << (k + 1))).log2()).collect();
    assert!(ratios.iter().any(|r| (r - 8.0).abs() < 0.5), "local dense-output orders {ratios:?}");
}

/// A linear test system y' = A y with A = diag(lambda_fast, -1) mixed by a rotation: stiff when
/// lambda_fast is large. Its solution is known in closed form.
struct TwoModes {
    fast: f64,
}

impl TwoModes {
    fn matrix(&self) -> Matrix2<f64> {
        // Q diag(fast, -1) Q^T with Q the rotation by 30 degrees.
        let (s, c) = (0.5f64, 0.75f64.sqrt());
        let q = Matrix2::new(c, -s, s, c);
        q * Matrix2::new(self.fast, 0.0, 0.0, -1.0) * q.transpose()
    }
    fn exact(&self, t: f64, y0: &Vector2<f64>) -> Vector2<f64> {
        let (s, c) = (0.5f64, 0.75f64.sqrt());
        let q = Matrix2::new(c, -s, s, c);
        let z0 = q.transpose() * y0;
        q * Vector2::new(z0[0] * (self.fast * t).exp(), z0[1] * (-t).exp())
    }
}

impl OdeSystem<2> for TwoModes {
    type Factorisation = super::FullLu<2>;
    fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        self.matrix() * y
    }
    fn jacobian(&self, _t: f64, _y: &Vector2<f64>, _f: &Vector2<f64>) -> (Matrix2<f64>, Vector2<f64>) {
        (self.matrix(), Vector2::zeros())
    }
}

fn auto_run(sys: &TwoModes, t_end: f64, tol: f64) -> (Auto<2>, Vector2<f64>) {
    let y0 = Vector2::new(1.0, 0.5);
    let mut integ = Auto::new(Rosenbrock::new(&tableau::RODAS5P, Tolerances::uniform(tol, tol), 0.0, y0));
    for k in 1..=20 {
        advance_to(&mut integ, sys, t_end * k as f64 / 20.0).unwrap();
    }
    let exact = sys.exact(t_end, &y0);
    (integ, exact)
}

#[test]
fn auto_stays_explicit_where_the_problem_is_not_stiff() {
    let sys = TwoModes { fast: -3.0 };
    let (integ, exact) = auto_run(&sys, 5.0, 1e-8);
    assert!(integ.switch.explicit && integ.switch.switches == 0, "switches {}", integ.switch.switches);
    assert_eq!(integ.stepping().stats.jacobian_evaluations, 0, "no Jacobian while explicit");
    assert!((integ.stepping().y - exact).amax() < 1e-7, "{:?} vs {exact:?}", integ.stepping().y);
}

#[test]
fn auto_hands_a_stiff_problem_to_rodas5p_and_matches_it() {
    let sys = TwoModes { fast: -1e5 };
    let (integ, exact) = auto_run(&sys, 5.0, 1e-6);
    assert!(
        !integ.switch.explicit && integ.switch.switches == 1,
        "explicit {}, switches {}",
        integ.switch.explicit,
        integ.switch.switches
    );
    // The switch came early: DOP853 took at most a few dozen steps at its stability limit.
    let (t_switch, h_lambda) = integ.switch.last_switch.unwrap();
    assert!(t_switch < 0.01 && h_lambda > 6.1, "switched at t = {t_switch} with |h lambda| = {h_lambda}");
    assert!(
        (integ.stepping().y - exact).amax() < 1e-5 * exact.amax().max(1e-3),
        "{:?} vs {exact:?}",
        integ.stepping().y
    );
    // Rodas5P alone on the same problem: the same solution to the tolerance, about as many steps.
    let mut rodas = Rosenbrock::new(&tableau::RODAS5P, Tolerances::uniform(1e-6, 1e-6), 0.0, Vector2::new(1.0, 0.5));
    for k in 1..=20 {
        advance_to(&mut rodas, &sys, 5.0 * k as f64 / 20.0).unwrap();
    }
    assert!((integ.stepping().y - rodas.stepping().y).amax() < 1e-5 * exact.amax().max(1e-3));
    assert!(
        integ.stepping().stats.accepted_steps < rodas.stepping().stats.accepted_steps + 60,
        "{:?} vs {:?}",
        integ.stepping().stats,
        rodas.stepping().stats
    );
}

#[test]
fn auto_goes_back_to_dop853_when_the_stiffness_is_gone() {
    // Stiff up to t = 1 (the fast mode decays at once), then a problem whose stiff mode is gone:
    // modelled by switching the system between calls, as a master's input jump would.
    let y0 = Vector2::new(1.0, 0.5);
    let mut integ = Auto::new(Rosenbrock::new(&tableau::RODAS5P, Tolerances::uniform(1e-6, 1e-6), 0.0, y0));
    advance_to(&mut integ, &TwoModes { fast: -1e5 }, 1.0).unwrap();
    assert!(!integ.switch.explicit);
    let (t, y) = (integ.stepping().t, integ.stepping().y);
    integ.restart_after_jump(t, y);
    let mild = TwoModes { fast: -2.0 };
    for k in 1..=40 {
        advance_to(&mut integ, &mild, 1.0 + k as f64 * 0.25).unwrap();
    }
    assert!(
        integ.switch.explicit && integ.switch.switches == 2,
        "explicit {}, switches {}",
        integ.switch.explicit,
        integ.switch.switches
    );
}

#[test]
fn the_spectral_radius_estimate_finds_real_and_complex_dominant_modes() {
    let real = TwoModes { fast: -400.0 }.matrix();
    let rho = spectral_radius(&real, &Vector2::new(1.0, 0.0));
    assert!((rho - 400.0).abs() < 4.0, "{rho}");
    // A rotation-dominated matrix: eigenvalues -1 +- 300 i, modulus 300.0017.
    let complex = Matrix2::new(-1.0, 300.0, -300.0, -1.0);
    let rho = spectral_radius(&complex, &Vector2::new(0.3, 1.0));
    assert!((rho - 300.0).abs() < 3.0, "{rho}");
}

/// y'' = -w^2 y as a first-order system: y = (cos w t, -w sin w t) from (1, 0).
struct Oscillator {
    w: f64,
}

impl OdeSystem<2> for Oscillator {
    type Factorisation = super::FullLu<2>;
    fn rhs(&self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(y[1], -self.w * self.w * y[0])
    }
    fn jacobian(&self, _t: f64, _y: &Vector2<f64>, _f: &Vector2<f64>) -> (Matrix2<f64>, Vector2<f64>) {
        (Matrix2::new(0.0, 1.0, -self.w * self.w, 0.0), Vector2::zeros())
    }
}

/// Landing on communication points, DOP853 divides each interval into about equal steps (not
/// full steps and a short last one): one step per call (advance to just past the current time,
/// landing on the next point) shows each step's size. The run lands on every point, stays within the
/// tolerance of the closed form, and hardly ever fails an error test.
#[test]
fn auto_divides_a_communication_interval_into_about_equal_steps() {
    let sys = Oscillator { w: 2.0 * std::f64::consts::PI * 50.0 };
    let tol = 1e-8;
    let mut integ =
        Auto::new(Rosenbrock::new(&tableau::RODAS5P, Tolerances::uniform(tol, tol), 0.0, Vector2::new(1.0, 0.0)));
    let interval = 0.01;
    let mut max_error: f64 = 0.0;
    let mut split_intervals = 0;
    for k in 1..=200 {
        let point = k as f64 * interval;
        let mut sizes = vec![];
        while integ.stepping().t < point {
            let t = integ.stepping().t;
            integ.advance(&sys, Goal { t_end: t + 1e-12, land_at: point, dense_output: false }).unwrap();
            sizes.push(integ.stepping().t - t);
        }
        assert_eq!(integ.stepping().t, point, "lands exactly on {point}");
        if sizes.len() > 1 {
            split_intervals += 1;
        }
        // Past the first intervals (the step grows from the starting estimate), no step of an
        // interval is less than half its longest: no full steps and a short last one. (The
        // controller's size moves from step to step and the rest is divided anew each time, so
        // the parts are about, not exactly, equal.)
        if k > 2 {
            let longest = sizes.iter().copied().fold(0.0, f64::max);
            assert!(sizes.iter().all(|h| *h >= 0.5 * longest), "interval {k}: steps {sizes:?}");
        }
        let wt = sys.w * point;
        let exact = Vector2::new(wt.cos(), -sys.w * wt.sin());
        max_error = max_error.max((integ.stepping().y[0] - exact[0]).abs());
    }
    assert!(integ.switch.explicit && integ.switch.switches == 0);
    assert!(
        split_intervals > 100,
        "the tolerance needs several steps per interval ({split_intervals} intervals split)"
    );
    assert!(max_error < 100.0 * tol, "largest deviation from cos(w t): {max_error:e}");
    let stats = integ.stepping().stats;
    assert!(stats.rejected_steps * 50 <= stats.accepted_steps, "{stats:?}");
}

/// The trace bound never exceeds the spectral radius, computed here from the eigenvalues of
/// matrices built with known ones (Q diag(l) Q^T and a rotation block with -a +- b i), and it
/// is close to it where one large real mode dominates (the case it serves).
#[test]
fn the_trace_bound_is_below_the_spectral_radius() {
    use super::trace_bound;
    for fast in [-1e5, -400.0, -3.0, 2.0] {
        let m = TwoModes { fast }.matrix();
        let rho = fast.abs().max(1.0);
        let bound = trace_bound(&m);
        assert!(bound <= rho * (1.0 + 1e-12), "{fast}: {bound} > {rho}");
        assert!((bound - (fast - 1.0).abs() / 2.0).abs() <= 1e-9 * rho, "{fast}: trace/2 = {bound}");
    }
    // -1 +- 300 i: modulus 300.0017, trace -2: the bound 1 says nothing, as it should.
    let rotation = Matrix2::new(-1.0, 300.0, -300.0, -1.0);
    assert!((trace_bound(&rotation) - 1.0).abs() < 1e-12);
}

/// DOP853 as a stepper of its own follows the closed form of the nonlinear rotation to its
/// tolerance, never evaluating a Jacobian, and lands on every requested point.
#[test]
fn dop853_alone_follows_the_closed_form() {
    let mut integ = Dop853::new(Tolerances::uniform(1e-10, 1e-10), 0.0, Vector2::new(1.0, 0.0));
    for k in 1..=40 {
        let t = 0.25 * k as f64;
        advance_to(&mut integ, &NonlinearRotation, t).unwrap();
        assert_eq!(integ.stepping().t, t);
        let exact = Vector2::new(t.cos(), t.sin());
        assert!((integ.stepping().y - exact).amax() < 1e-8, "t = {t}: {:?} vs {exact:?}", integ.stepping().y);
    }
    assert_eq!(integ.stepping().stats.jacobian_evaluations, 0);
    assert!(integ.stepping().stats.accepted_steps > 40);
}
