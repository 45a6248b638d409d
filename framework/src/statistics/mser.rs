//! MSER-5 (White 1997; White, Cobb & Spratt 2000): average the series in batches of 5,
//! Z_1..Z_k, and cut the first d* batches, d* minimising the marginal standard error
//! MSER(d) = Σ_{j>d} (Z_j − Z̄_d)² / (k − d)² over 0 ≤ d ≤ k/2. The cut trades the bias
//! left by the transient against the variance lost with the values removed.

/// Values per MSER batch.
pub const MSER_BATCH: usize = 5;

/// Where MSER-5 cuts a series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truncation {
    /// Index of the first kept value (5 d*).
    pub start: usize,
    /// d* is k/2, the largest cut allowed: the transient may not be over.
    pub at_limit: bool,
}

/// The MSER-5 cut of `x` (at least 2 batches; shorter series are not cut).
pub fn mser5_truncation(x: &[f64]) -> Truncation {
    let k = x.len() / MSER_BATCH;
    if k < 2 {
        return Truncation {
            start: 0,
            at_limit: false,
        };
    }
    let z: Vec<f64> = x[..k * MSER_BATCH]
        .chunks_exact(MSER_BATCH)
        .map(|c| c.iter().sum::<f64>() / MSER_BATCH as f64)
        .collect();
    // Suffix sums of Z and Z² give each MSER(d) in O(1): Σ (Z − Z̄)² = S2 − S1² / m.
    let (mut s1, mut s2) = (0.0, 0.0);
    let mut best = (f64::INFINITY, 0);
    let limit = k / 2;
    let mut scores = vec![0.0; limit + 1];
    for d in (0..k).rev() {
        s1 += z[d];
        s2 += z[d] * z[d];
        if d <= limit {
            let m = (k - d) as f64;
            scores[d] = (s2 - s1 * s1 / m).max(0.0) / (m * m);
        }
    }
    for (d, &score) in scores.iter().enumerate() {
        if score < best.0 {
            best = (score, d);
        }
    }
    Truncation {
        start: best.1 * MSER_BATCH,
        at_limit: best.1 == limit && limit > 0,
    }
}
