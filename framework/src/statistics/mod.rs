//! Steady-state statistics of a time series (a `series.csv` column sampled at the output
//! times):
//! - the steady window: the initial transient cut by MSER-5 (White 1997; White, Cobb &
//!   Spratt 2000), [`mser5_truncation`];
//! - the integrated autocorrelation time τ = 1 + 2 Σ ρ(t), with Sokal's automatic window
//!   (Sokal 1997, §3: the smallest M with M ≥ 5 τ(M)), [`integrated_time`];
//! - the standard error of the mean from non-overlapping batch means, with the batch
//!   length at least 2 τ and at least √n ([`steady_state`]);
//! - the check that the means of successive windows agree within 3 of their combined
//!   standard errors ([`successive_windows`]).
//!
//! Under this convention an AR(1) series x' = a x + noise has τ = (1 + a) / (1 − a), and
//! the variance of the mean of n values is ≈ τ σ² / n.

mod autocorrelation;
mod mser;
#[cfg(test)]
mod tests;

pub use autocorrelation::{IntegratedTime, SOKAL_WINDOW_FACTOR, integrated_time};
pub use mser::{MSER_BATCH, Truncation, mser5_truncation};

/// Fewest values a series needs (four MSER-5 batches).
pub const MIN_VALUES: usize = 4 * MSER_BATCH;

/// Sigmas within which the means of successive windows must agree.
pub const WINDOW_AGREEMENT: f64 = 3.0;

/// The statistics of a series' steady part.
#[derive(Clone, Debug, PartialEq)]
pub struct Steady {
    /// Index of the first value of the steady window (the transient cut by MSER-5).
    pub start: usize,
    /// Values in the steady window (to the series' end).
    pub len: usize,
    /// Mean over the steady window.
    pub mean: f64,
    /// Standard error of the mean from batch means.
    pub std_error: f64,
    /// Integrated autocorrelation time, in samples.
    pub tau: f64,
    /// False when Sokal's window condition was not met before a quarter of the window:
    /// τ is then a lower estimate, the series is too short for its correlations.
    pub tau_converged: bool,
    /// The batch length: max(⌈2 τ⌉, ⌊√len⌋).
    pub batch_length: usize,
    pub batches: usize,
    /// True when MSER-5's minimum fell on the last allowed cut (half the series): the
    /// transient may not be over, and the rule asks for a longer series.
    pub cut_at_limit: bool,
}

/// The steady window, mean, autocorrelation time and batch-means standard error of `x`.
/// An error says why there are too few values for them.
pub fn steady_state(x: &[f64]) -> Result<Steady, String> {
    if x.len() < MIN_VALUES {
        return Err(format!(
            "{} values: the statistics need at least {MIN_VALUES}",
            x.len()
        ));
    }
    if let Some(k) = x.iter().position(|v| !v.is_finite()) {
        return Err(format!("value {k} is not finite ({})", x[k]));
    }
    let cut = mser5_truncation(x);
    let window = &x[cut.start..];
    let time = integrated_time(window);
    let batch_length = batch_length(time.tau, window.len());
    let (std_error, batches) = batch_means_error(window, batch_length).ok_or_else(|| {
        format!(
            "the autocorrelation time ({:.1} samples) is too long for the {} values of the steady window: batches of {batch_length} leave fewer than 2",
            time.tau,
            window.len()
        )
    })?;
    Ok(Steady {
        start: cut.start,
        len: window.len(),
        mean: mean(window),
        std_error,
        tau: time.tau,
        tau_converged: time.converged,
        batch_length,
        batches,
        cut_at_limit: cut.at_limit,
    })
}

/// The batch length for `len` values of autocorrelation time `tau`: at least 2 τ, so that
/// batch means are nearly independent, and at least √len, so that the bias of the
/// batch-means variance (≈ τ/b for an exponential correlation) falls as the series grows.
pub fn batch_length(tau: f64, len: usize) -> usize {
    let by_tau = (2.0 * tau).ceil().max(1.0) as usize;
    by_tau.max((len as f64).sqrt().floor() as usize).max(1)
}

/// The standard error of the mean of `x` from batches of `length` (the remainder at the
/// start dropped, nearest the transient) and the number of batches; None below 2.
pub fn batch_means_error(x: &[f64], length: usize) -> Option<(f64, usize)> {
    let batches = x.len() / length.max(1);
    if batches < 2 {
        return None;
    }
    let tail = &x[x.len() - batches * length..];
    let means: Vec<f64> = tail.chunks_exact(length).map(mean).collect();
    let grand = mean(&means);
    let squares: f64 = means.iter().map(|m| (m - grand).powi(2)).sum();
    Some(((squares / (batches * (batches - 1)) as f64).sqrt(), batches))
}

/// The mean and batch-means standard error of each of `count` successive windows of the
/// steady part of `x`, with the batch length of the whole window.
#[derive(Clone, Debug)]
pub struct Windows {
    pub means: Vec<f64>,
    pub std_errors: Vec<f64>,
    /// The largest |m_i − m_{i+1}| / √(se_i² + se_{i+1}²) over successive windows.
    pub max_z: f64,
}

impl Windows {
    /// The means agree within [`WINDOW_AGREEMENT`] of their combined standard errors.
    pub fn agree(&self) -> bool {
        self.max_z <= WINDOW_AGREEMENT
    }
}

/// Splits the steady window of `steady` in `x` into up to `count` successive windows of
/// at least 2 batches each (fewer windows when it is short; None below 2).
pub fn successive_windows(x: &[f64], steady: &Steady, count: usize) -> Option<Windows> {
    let window = &x[steady.start..];
    let b = steady.batch_length;
    let count = count.min(window.len() / (2 * b));
    if count < 2 {
        return None;
    }
    let size = window.len() / count;
    let mut means = Vec::with_capacity(count);
    let mut std_errors = Vec::with_capacity(count);
    for k in 0..count {
        let part = &window[k * size..(k + 1) * size];
        means.push(mean(part));
        std_errors.push(batch_means_error(part, b)?.0);
    }
    let max_z = (1..count)
        .map(|k| {
            let combined = (std_errors[k].powi(2) + std_errors[k - 1].powi(2)).sqrt();
            let gap = (means[k] - means[k - 1]).abs();
            match combined > 0.0 {
                true => gap / combined,
                false if gap == 0.0 => 0.0,
                false => f64::INFINITY,
            }
        })
        .fold(0.0, f64::max);
    Some(Windows {
        means,
        std_errors,
        max_z,
    })
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}
