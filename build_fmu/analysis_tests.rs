//! Tests of the figures of a run (build_fmu/analysis.rs), compiled once with the packager
//! rather than in every test crate that includes the module.

// Test problems and references with the platform's own functions (an independent
// implementation); the FMU's code uses vibtable::math.
#![allow(clippy::disallowed_methods)]
use crate::analysis::*;

#[test]
fn harmonic_fit_recovers_a_known_signal() {
    let t: Vec<f64> = (0..2000).map(|i| 1.8 + i as f64 * 1e-4).collect();
    let x: Vec<f64> = t.iter().map(|&t| 0.5 + 0.1 * t + 3.2e-4 * (300.0 * t + 0.4).sin()).collect();
    let amp = first_harmonic_amplitude(&t, &x, 300.0);
    assert!((amp - 3.2e-4).abs() < 1e-9, "{amp}");
}

#[test]
fn settling_and_mean() {
    let t: Vec<f64> = (0..=100).map(|i| i as f64 * 0.01).collect();
    let x: Vec<f64> = t.iter().map(|&t| if t < 0.5 { 0.0 } else { 1.0 }).collect();
    assert_eq!(settling_time(&t, &x, 1.0, 0.01), 0.5);
    assert!((time_mean(&t, &x, 0.6) - 1.0).abs() < 1e-12);
}

#[test]
fn slow_period_of_a_sine_with_fast_ripple() {
    let t: Vec<f64> = (0..40000).map(|i| i as f64 * 1e-4).collect();
    let x: Vec<f64> =
        t.iter().map(|&t| (2.0 * std::f64::consts::PI * t / 1.465).sin() + 0.3 * (300.0 * t).sin()).collect();
    let period = slow_swing_period(&t, &x, 2.0 * std::f64::consts::PI / 300.0, 0.2, 0.2);
    assert!((period - 1.465).abs() < 1e-3, "{period}");
}
