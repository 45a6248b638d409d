//! The integrated autocorrelation time τ = 1 + 2 Σ_{t=1}^{M} ρ(t) with Sokal's automatic
//! window: the smallest M with M ≥ c τ(M), c = 5 (Sokal, "Monte Carlo methods in
//! statistical mechanics", 1997, §3; Madras & Sokal 1988). The autocovariance is the
//! biased estimator C(t) = (1/n) Σ_{i<n−t} (x_i − x̄)(x_{i+t} − x̄).

/// Sokal's c: the window stops at M ≥ c τ(M).
pub const SOKAL_WINDOW_FACTOR: f64 = 5.0;

/// An integrated autocorrelation time and how it was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegratedTime {
    /// τ in samples (1 for an uncorrelated series).
    pub tau: f64,
    /// The window M.
    pub window: usize,
    /// False when M reached n/4 before M ≥ c τ(M): τ is then a lower estimate.
    pub converged: bool,
}

/// τ of `x` by Sokal's windowing. A constant series has τ = 1.
pub fn integrated_time(x: &[f64]) -> IntegratedTime {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let d: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let c0 = autocovariance(&d, 0);
    if c0 <= 0.0 || n < 4 {
        return IntegratedTime {
            tau: 1.0,
            window: 0,
            converged: true,
        };
    }
    let mut tau = 1.0;
    let cap = n / 4;
    for m in 1..=cap {
        tau += 2.0 * autocovariance(&d, m) / c0;
        if m as f64 >= SOKAL_WINDOW_FACTOR * tau {
            return IntegratedTime {
                tau,
                window: m,
                converged: true,
            };
        }
    }
    IntegratedTime {
        tau,
        window: cap,
        converged: false,
    }
}

fn autocovariance(d: &[f64], lag: usize) -> f64 {
    let n = d.len();
    d[..n - lag]
        .iter()
        .zip(&d[lag..])
        .map(|(a, b)| a * b)
        .sum::<f64>()
        / n as f64
}
