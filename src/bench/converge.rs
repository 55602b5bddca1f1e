//! When to stop timing: sample rounds until each row's ratio to its floor
//! is known to within [`TARGET`], or the schedule's time budget runs out.
//!
//! The interval is the distribution-free 95% confidence interval of the
//! median of the per-round ratios (each round's median time of the row over
//! its floor's in the same round): the order statistics `x_(k)` and
//! `x_(n+1-k)` with the largest `k` for which `P(B(n, ½) < k) ≤ 2.5%`. It
//! needs no assumption about the noise's shape, which on a shared software
//! rasterizer is anything but normal; it needs at least 6 rounds (with 5 the
//! widest interval, the range, covers only 93.75%).

/// A row's ratio is converged once its interval lies within ±5% of its
/// median ratio: half the 10% by which two runs must agree.
pub const TARGET: f64 = 0.05;

/// Fewest rounds with a 95% interval for the median.
pub const MIN_ROUNDS: usize = 6;

/// The 95% interval of the median of `values` (any order): `None` with
/// fewer than [`MIN_ROUNDS`] values or any that is not finite and positive.
pub fn median_interval(values: &[f64]) -> Option<(f64, f64)> {
    let n = values.len();
    if n < MIN_ROUNDS || values.iter().any(|v| !v.is_finite() || *v <= 0.0) {
        return None;
    }
    let mut s = values.to_vec();
    s.sort_by(f64::total_cmp);
    // The largest k with P(B(n, 1/2) ≤ k − 1) ≤ 0.025, by summing the
    // binomial terms (n is at most a few hundred rounds).
    let mut k = 0;
    let mut below = 0.0; // P(B ≤ k − 1)
    let mut term = 0.5f64.powi(n as i32); // P(B = k)
    while k < n / 2 && below + term <= 0.025 {
        below += term;
        term *= (n - k) as f64 / (k + 1) as f64;
        k += 1;
    }
    // 1-based x_(k) and x_(n+1-k); k ≥ 1 from n = 6 on.
    let k = k.max(1);
    Some((s[k - 1], s[n - k]))
}

/// A ratio's interval, relative: the larger of hi/median − 1 and
/// 1 − lo/median. `None` where there is no interval.
pub fn relative_half_width(values: &[f64]) -> Option<f64> {
    let (lo, hi) = median_interval(values)?;
    let mut s = values.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let median = if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    };
    Some((hi / median - 1.0).max(1.0 - lo / median))
}

/// Per round, `row`'s median over `floor`'s.
pub fn ratios(row: &[f64], floor: &[f64]) -> Vec<f64> {
    row.iter().zip(floor).map(|(r, f)| r / f).collect()
}

/// Whether every pair's (row, floor) ratio, or every configuration's own
/// time where there are no pairs, is known to within [`TARGET`].
pub fn converged(round_medians: &[Vec<f64>], pairs: &[(usize, usize)]) -> bool {
    let within = |v: &[f64]| relative_half_width(v).is_some_and(|w| w <= TARGET);
    if pairs.is_empty() {
        return round_medians.iter().all(|m| within(m));
    }
    pairs
        .iter()
        .all(|&(r, f)| within(&ratios(&round_medians[r], &round_medians[f])))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interval_is_the_known_order_statistics() {
        // Tables of the sign test: n = 6 → (x1, x6) at 96.9%; n = 9 →
        // (x2, x8) at 96.1%; n = 20 → (x6, x15) at 95.9%.
        let v = |n: usize| (1..=n).map(|i| i as f64).collect::<Vec<_>>();
        assert_eq!(median_interval(&v(6)), Some((1.0, 6.0)));
        assert_eq!(median_interval(&v(9)), Some((2.0, 8.0)));
        assert_eq!(median_interval(&v(20)), Some((6.0, 15.0)));
        assert_eq!(median_interval(&v(5)), None);
        assert_eq!(median_interval(&[1.0, 2.0, 3.0, 4.0, 5.0, f64::NAN]), None);
    }

    #[test]
    fn steady_ratios_converge_and_noisy_ones_do_not() {
        let steady: Vec<f64> = (0..6).map(|i| 1.0 + 0.001 * i as f64).collect();
        let noisy: Vec<f64> = (0..6).map(|i| 1.0 + 0.2 * (i % 2) as f64).collect();
        assert!(converged(&[steady.clone(), vec![1.0; 6]], &[(0, 1)]));
        assert!(!converged(&[noisy.clone(), vec![1.0; 6]], &[(0, 1)]));
        // A row and its floor that drift together (the clock) converge.
        let floor: Vec<f64> = (0..6).map(|i| 1.0 + 0.3 * i as f64).collect();
        let row: Vec<f64> = floor.iter().map(|f| 2.0 * f).collect();
        assert!(converged(&[row, floor], &[(0, 1)]));
        // Without pairs, each time on its own.
        assert!(!converged(&[noisy], &[]));
        assert!(converged(&[steady], &[]));
    }
}
