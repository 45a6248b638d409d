//! Oracles: AR(1) series x_{n+1} = a x_n + e_n (e ~ N(0, 1), x_0 from the stationary
//! law N(0, 1/(1 − a²))), whose ρ(t) = a^t gives τ = (1 + a)/(1 − a) and the exact
//! variance of the mean of n values
//! Var(x̄) = σ²/n [τ − 2a(1 − aⁿ) / (n (1 − a)²)], σ² = 1/(1 − a²).

use super::*;
use crate::rng::SplitMix64;

fn ar1(a: f64, n: usize, seed: u64) -> Vec<f64> {
    let mut rng = SplitMix64::new(seed);
    let mut x = rng.normal() / (1.0 - a * a).sqrt();
    (0..n)
        .map(|_| {
            let v = x;
            x = a * x + rng.normal();
            v
        })
        .collect()
}

fn variance_of_mean(a: f64, n: usize) -> f64 {
    let sigma2 = 1.0 / (1.0 - a * a);
    let n_f = n as f64;
    sigma2 / n_f
        * ((1.0 + a) / (1.0 - a) - 2.0 * a * (1.0 - a.powi(n as i32)) / (n_f * (1.0 - a).powi(2)))
}

const REPLICAS: u64 = 40;

#[test]
fn the_autocorrelation_time_of_ar1_is_one_plus_a_over_one_minus_a() {
    // 40 series of 20 000: τ̂ scatters by √(2(2M+1)/n) ≈ 9.5 % each, 1.5 % on the mean.
    // The convention τ = 1/2 + Σρ would give 4.5 for a = 0.8, 50 % off.
    for a in [0.5, 0.8] {
        let exact = (1.0 + a) / (1.0 - a);
        let mean_tau = (0..REPLICAS)
            .map(|seed| integrated_time(&ar1(a, 20_000, seed)).tau)
            .sum::<f64>()
            / REPLICAS as f64;
        assert!(
            (mean_tau / exact - 1.0).abs() < 0.05,
            "a = {a}: τ = {mean_tau}, exact {exact}"
        );
    }
    let white = integrated_time(&ar1(0.0, 20_000, 7));
    assert!(
        (white.tau - 1.0).abs() < 0.1 && white.converged,
        "{white:?}"
    );
}

#[test]
fn the_batch_means_error_matches_the_exact_variance_of_the_mean_of_ar1() {
    // The mean of se² over 40 replicas scatters by ≈ 2 %; the batch-means bias at
    // b = max(2τ, √n) = 141 is 3 % low. Without the correlation (σ/√n) se² is 9× low
    // for a = 0.8; batches of only 2τ = 18 leave it 25 % low: both fail at 10 %.
    let a = 0.8;
    let (mut ratio, mut covered) = (0.0, 0);
    for seed in 0..REPLICAS {
        let x = ar1(a, 20_000, 100 + seed);
        let s = steady_state(&x).unwrap();
        assert!(s.batch_length as f64 >= 2.0 * s.tau, "{s:?}");
        ratio += s.std_error.powi(2) / variance_of_mean(a, s.len);
        covered += usize::from(s.mean.abs() <= 2.0 * s.std_error);
    }
    let ratio = ratio / REPLICAS as f64;
    assert!((ratio - 1.0).abs() < 0.10, "se² / exact variance = {ratio}");
    // About 95 % of the intervals mean ± 2 se hold the true mean 0.
    assert!(
        covered >= 34,
        "{covered} of {REPLICAS} intervals hold the mean"
    );
}

#[test]
fn mser5_cuts_an_exponential_transient() {
    // x = 10 σ e^{−n/500} + AR(1, a = 0.5): the transient adds 10 σ · 500 / n = 0.25 σ to
    // the whole series' mean, about 20 of its standard errors. MSER-5's cut balances the
    // bias left against the variance lost, so about one standard error of bias stays
    // (1.4 on average over these seeds, against 18 uncut); a cut at one e-fold leaves 7.
    let (a, n, decay): (f64, usize, f64) = (0.5, 20_000, 500.0);
    let sigma = 1.0 / (1.0 - a * a).sqrt();
    let seeds = 20;
    let mut bias = 0.0;
    for seed in 0..seeds {
        let x: Vec<f64> = ar1(a, n, 200 + seed)
            .iter()
            .enumerate()
            .map(|(k, v)| v + 10.0 * sigma * (-(k as f64) / decay).exp())
            .collect();
        let s = steady_state(&x).unwrap();
        let whole = x.iter().sum::<f64>() / n as f64;
        assert!(
            whole > 10.0 * s.std_error,
            "the test needs a biased whole mean"
        );
        // At two e-folds the transient is down to 1.4 σ of one value.
        assert!(
            s.start >= 2 * decay as usize && s.start < n / 2 && !s.cut_at_limit,
            "{s:?}"
        );
        assert!(s.mean.abs() < 4.0 * s.std_error, "seed {seed}: {s:?}");
        bias += s.mean / s.std_error;
    }
    let bias = bias / seeds as f64;
    assert!(bias < 2.0, "mean bias {bias} standard errors");
}

#[test]
fn successive_windows_disagree_on_a_drift() {
    // A ramp of 2 σ over the series after no transient: the windows' means differ by far
    // more than 3 standard errors.
    let x: Vec<f64> = ar1(0.5, 8000, 9)
        .iter()
        .enumerate()
        .map(|(k, v)| v + 4.0 * k as f64 / 8000.0)
        .collect();
    let s = steady_state(&x).unwrap();
    let w = successive_windows(&x, &s, 4).unwrap();
    assert!(!w.agree(), "{w:?}");
    let steady = ar1(0.5, 8000, 10);
    let s = steady_state(&steady).unwrap();
    assert!(successive_windows(&steady, &s, 4).unwrap().agree());
}

#[test]
fn short_and_constant_series() {
    assert!(
        steady_state(&[1.0; 10])
            .unwrap_err()
            .contains("at least 20")
    );
    let s = steady_state(&[2.5; 40]).unwrap();
    assert_eq!((s.mean, s.std_error, s.tau), (2.5, 0.0, 1.0));
    assert!(
        steady_state(&[f64::NAN; 40])
            .unwrap_err()
            .contains("not finite")
    );
}
