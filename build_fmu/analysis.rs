//! Figures of a start-up run (model-notes section 5), computed from sampled time series.

use nalgebra::{Matrix4, Vector4};

/// Least-squares fit of `x(t) ~ a + b t + c cos(omega t) + d sin(omega t)` over the samples;
/// returns the first-harmonic amplitude sqrt(c^2 + d^2). The linear term absorbs slow drift
/// (the pendulum's swing) so that it does not leak into the amplitude.
pub fn first_harmonic_amplitude(t: &[f64], x: &[f64], omega: f64) -> f64 {
    let mut normal = Matrix4::<f64>::zeros();
    let mut rhs = Vector4::<f64>::zeros();
    let t0 = t.first().copied().unwrap_or(0.0);
    for (&ti, &xi) in t.iter().zip(x) {
        let tau = ti - t0;
        let (s, c) = vibtable::math::sin_cos(omega * tau);
        let basis = Vector4::new(1.0, tau, c, s);
        normal += basis * basis.transpose();
        rhs += basis * xi;
    }
    match normal.cholesky() {
        Some(chol) => {
            let coef = chol.solve(&rhs);
            vibtable::math::hypot(coef[2], coef[3])
        }
        None => f64::NAN,
    }
}

/// Mean of `x` over the samples with t >= t_from (trapezoidal in time).
pub fn time_mean(t: &[f64], x: &[f64], t_from: f64) -> f64 {
    let mut integral = 0.0;
    let mut span = 0.0;
    for i in 1..t.len() {
        if t[i - 1] >= t_from {
            let dt = t[i] - t[i - 1];
            integral += 0.5 * (x[i] + x[i - 1]) * dt;
            span += dt;
        }
    }
    integral / span
}

/// The time after which `x` stays within `band` (relative) of `target` to the end of the run.
pub fn settling_time(t: &[f64], x: &[f64], target: f64, band: f64) -> f64 {
    let limit = band * target.abs();
    for i in (0..t.len()).rev() {
        if (x[i] - target).abs() > limit {
            return t.get(i + 1).copied().unwrap_or(f64::NAN);
        }
    }
    t.first().copied().unwrap_or(f64::NAN)
}

/// Period of the slow pendulum swing: twice the mean spacing of the extrema of the slowly
/// varying part of `x`. Two passes of a moving average over `window` (one shaft revolution)
/// remove the fast part; an extremum must dominate its neighbourhood of +-`guard` seconds, and
/// only extrema after `t_from` count (the run-up kicks the pendulum).
pub fn slow_swing_period(t: &[f64], x: &[f64], window: f64, guard: f64, t_from: f64) -> f64 {
    let smooth = moving_average(t, &moving_average(t, x, window), window);
    let t_last = t[t.len() - 1];
    let mut extrema = vec![];
    let (mut lo, mut hi) = (0usize, 0usize);
    for i in 0..t.len() {
        while t[lo] < t[i] - guard {
            lo += 1;
        }
        while hi + 1 < t.len() && t[hi + 1] <= t[i] + guard {
            hi += 1;
        }
        if t[i] < t_from || t[i] + guard > t_last {
            continue;
        }
        let neighbourhood = &smooth[lo..=hi];
        let is_max = neighbourhood.iter().all(|&v| v <= smooth[i]);
        let is_min = neighbourhood.iter().all(|&v| v >= smooth[i]);
        if is_max || is_min {
            extrema.push(t[i]);
        }
    }
    if extrema.len() < 2 {
        return f64::NAN;
    }
    2.0 * (extrema[extrema.len() - 1] - extrema[0]) / (extrema.len() - 1) as f64
}

fn moving_average(t: &[f64], x: &[f64], window: f64) -> Vec<f64> {
    // Prefix sums of the trapezoid integral make each window O(1).
    let mut cumulative = vec![0.0; t.len()];
    for i in 1..t.len() {
        cumulative[i] = cumulative[i - 1] + 0.5 * (x[i] + x[i - 1]) * (t[i] - t[i - 1]);
    }
    let mut out = vec![0.0; t.len()];
    let (mut lo, mut hi) = (0usize, 0usize);
    for i in 0..t.len() {
        while t[lo] < t[i] - window / 2.0 {
            lo += 1;
        }
        while hi + 1 < t.len() && t[hi + 1] <= t[i] + window / 2.0 {
            hi += 1;
        }
        out[i] = if hi > lo { (cumulative[hi] - cumulative[lo]) / (t[hi] - t[lo]) } else { x[i] };
    }
    out
}

/// Sampled time series of a start-up run.
#[derive(Debug, Clone, Default)]
pub struct Series {
    pub t: Vec<f64>,
    pub x1: Vec<f64>,
    pub y1: Vec<f64>,
    pub phi1: Vec<f64>,
    pub phi2: Vec<f64>,
    pub phi3: Vec<f64>,
    pub phi2_dot: Vec<f64>,
    pub torque: Vec<f64>,
    pub p_motor: Vec<f64>,
    /// Dissipation: isolators x, isolators y, rocking, bearing 1-2, bearing 2-3.
    pub losses: [Vec<f64>; 5],
}

/// The figures of model-notes section 5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    pub shaft_speed: f64,
    pub run_up_time: f64,
    pub y1_amplitude: f64,
    pub x1_amplitude: f64,
    pub phi1_amplitude: f64,
    pub overload: f64,
    pub pendulum_period: f64,
    pub torque: f64,
    pub motor_power: f64,
    pub losses: [f64; 5],
}

/// Length of the steady window at the end of the run, s (model-notes section 5).
pub const STEADY_WINDOW: f64 = 0.2;

impl Figures {
    /// Evaluate a run that ends in steady operation; `g` for the overload.
    pub fn of(s: &Series, g: f64) -> Figures {
        let t_end = *s.t.last().expect("a non-empty series");
        let from = s.t.iter().position(|&t| t >= t_end - STEADY_WINDOW - 1e-12).unwrap_or(0);
        let window = |x: &[f64]| x[from..].to_vec();
        let tw = window(&s.t);
        let shaft_speed = time_mean(&s.t, &s.phi2_dot, tw[0]);
        let amp = |x: &[f64]| first_harmonic_amplitude(&tw, &window(x), shaft_speed);
        let y1_amplitude = amp(&s.y1);
        let mean = |x: &[f64]| time_mean(&s.t, x, tw[0]);
        let revolution = 2.0 * std::f64::consts::PI / shaft_speed;
        Figures {
            shaft_speed,
            run_up_time: settling_time(&s.t, &s.phi2_dot, shaft_speed, 0.01),
            y1_amplitude,
            x1_amplitude: amp(&s.x1),
            phi1_amplitude: amp(&s.phi1),
            overload: y1_amplitude * shaft_speed * shaft_speed / g,
            pendulum_period: slow_swing_period(&s.t, &s.phi3, revolution, 0.2, 0.5),
            torque: mean(&s.torque),
            motor_power: mean(&s.p_motor),
            losses: s.losses.each_ref().map(|l| mean(l)),
        }
    }

    /// Rows of (quantity, paper's value, reference model's value, this run's value, unit), with
    /// the paper's and the reference values of model-notes section 5 (NaN where none is given).
    pub fn table(&self) -> Vec<(&'static str, f64, f64, f64, &'static str)> {
        let n = f64::NAN;
        vec![
            ("steady shaft speed Omega", 305.0, 300.19, self.shaft_speed, "rad/s"),
            ("run-up, speed within +-1 %", 1.7, 0.83, self.run_up_time, "s"),
            ("vertical amplitude y1", 0.32, 0.3225, self.y1_amplitude * 1e3, "mm"),
            ("horizontal amplitude x1", 0.09, 0.0949, self.x1_amplitude * 1e3, "mm"),
            ("rocking amplitude phi1", 2.1, 2.166, self.phi1_amplitude * 1e4, "1e-4 rad"),
            ("overload xi = y1 Omega^2 / g", 3.0, 2.96, self.overload, "1"),
            ("pendulum slow swing period", 1.5, 1.465, self.pendulum_period, "s"),
            ("steady motor torque", n, 3.682, self.torque, "N m"),
            ("motor power", n, 1105.0, self.motor_power, "W"),
            ("loss, bearing table-shaft", n, 631.0, self.losses[3], "W"),
            ("loss, bearing shaft-pendulum", n, 315.0, self.losses[4], "W"),
            ("loss, isolators vertical", n, 140.5, self.losses[1], "W"),
            ("loss, isolators horizontal", n, 12.2, self.losses[0], "W"),
            ("loss, isolators rocking", n, 6.4, self.losses[2], "W"),
        ]
    }

    /// The table as aligned text.
    pub fn render_table(&self) -> String {
        let fmt = |v: f64| if v.is_nan() { "-".to_string() } else { format!("{v:.4}") };
        let mut out = format!(
            "{:<32} {:>10} {:>12} {:>12} {:>9}  {}\n",
            "quantity", "paper", "reference", "this FMU", "vs ref", "unit"
        );
        for (name, paper, reference, value, unit) in self.table() {
            let dev =
                if reference.is_nan() { "-".into() } else { format!("{:+.2} %", 100.0 * (value / reference - 1.0)) };
            out +=
                &format!("{name:<32} {:>10} {:>12} {:>12} {dev:>9}  {unit}\n", fmt(paper), fmt(reference), fmt(value));
        }
        out
    }
}
