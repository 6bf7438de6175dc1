//! Binomial intervals and the a90 and a90/95 of a probability-of-detection curve.

/// P(X <= x) for X ~ Binomial(n, p), summed in logs so that n in the thousands stays exact to
/// rounding.
fn binomial_cdf(x: usize, n: usize, p: f64) -> f64 {
    if p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return if x >= n { 1.0 } else { 0.0 };
    }
    let (lp, lq) = (p.ln(), (1.0 - p).ln());
    let mut log_choose = 0.0;
    let mut sum = 0.0;
    for k in 0..=x.min(n) {
        if k > 0 {
            log_choose += ((n - k + 1) as f64).ln() - (k as f64).ln();
        }
        sum += (log_choose + k as f64 * lp + (n - k) as f64 * lq).exp();
    }
    sum.min(1.0)
}

/// The p at which the decreasing function `f` of p crosses `target`, by bisection on [0, 1].
fn solve_decreasing(f: impl Fn(f64) -> f64, target: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The one-sided lower confidence bound, at level `confidence`, of a proportion with `x`
/// successes in `n` trials (Clopper-Pearson: the p at which x or more successes have
/// probability 1 - confidence).
pub fn clopper_pearson_lower(x: usize, n: usize, confidence: f64) -> f64 {
    if x == 0 || n == 0 {
        return 0.0;
    }
    // P(X >= x | p) = 1 - cdf(x - 1) rises with p; 1 - that falls.
    solve_decreasing(|p| binomial_cdf(x - 1, n, p), confidence)
}

/// The one-sided upper bound: the p at which x or fewer successes have probability
/// 1 - confidence.
pub fn clopper_pearson_upper(x: usize, n: usize, confidence: f64) -> f64 {
    if x >= n {
        return 1.0;
    }
    solve_decreasing(|p| binomial_cdf(x, n, p), 1.0 - confidence)
}

/// The two-sided 95 % Clopper-Pearson interval.
pub fn clopper_pearson(x: usize, n: usize) -> [f64; 2] {
    [
        clopper_pearson_lower(x, n, 0.975),
        clopper_pearson_upper(x, n, 0.975),
    ]
}

/// The smallest severity at which `values` (one per severity, ascending severities) reaches
/// `level`, interpolated linearly between the sweep's points; `None` if it never does. A curve
/// that dips below the level again after reaching it is read at its last crossing, so that a
///90 % point means 90 % from there on.
pub fn crossing(severities: &[f64], values: &[f64], level: f64) -> Option<f64> {
    let last_below = values.iter().rposition(|v| *v < level);
    match last_below {
        None => severities.first().copied(),
        Some(i) if i + 1 >= values.len() => None,
        Some(i) => {
            let (s0, s1, v0, v1) = (severities[i], severities[i + 1], values[i], values[i + 1]);
            Some(s0 + (level - v0) / (v1 - v0) * (s1 - s0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clopper_pearson_matches_the_beta_quantiles() {
        // scipy.stats.beta.ppf: (0.025, 5, 6), (0.975, 6, 5), (0.05, 45, 6), (0.95, 3, 198).
        let [lo, hi] = clopper_pearson(5, 10);
        assert!((lo - 0.187_086_028_447).abs() < 1e-9, "{lo}");
        assert!((hi - 0.812_913_971_553).abs() < 1e-9, "{hi}");
        let lower = clopper_pearson_lower(45, 50, 0.95);
        assert!((lower - 0.801_166_997_484).abs() < 1e-9, "{lower}");
        let upper = clopper_pearson_upper(2, 200, 0.95);
        assert!((upper - 0.031_142_599_414).abs() < 1e-9, "{upper}");
        // The edges in closed form: 0 of 10 has upper 1 - 0.025^(1/10).
        assert_eq!(clopper_pearson(0, 10)[0], 0.0);
        assert!((clopper_pearson(0, 10)[1] - (1.0 - 0.025f64.powf(0.1))).abs() < 1e-9);
        assert_eq!(clopper_pearson(10, 10)[1], 1.0);
        assert!((clopper_pearson(10, 10)[0] - 0.025f64.powf(0.1)).abs() < 1e-9);
    }

    #[test]
    fn the_crossing_interpolates_after_the_last_point_below() {
        let s = [0.01, 0.02, 0.05];
        let cross = crossing(&s, &[0.2, 0.8, 1.0], 0.9).unwrap();
        assert!((cross - 0.035).abs() < 1e-12, "{cross}");
        assert_eq!(crossing(&s, &[0.95, 0.97, 1.0], 0.9), Some(0.01));
        assert_eq!(crossing(&s, &[0.2, 0.8, 0.85], 0.9), None);
        // A dip below the level after reaching it: read at the last crossing.
        let cross = crossing(&s, &[0.95, 0.5, 1.0], 0.9).unwrap();
        assert!((cross - (0.02 + 0.4 / 0.5 * 0.03)).abs() < 1e-12, "{cross}");
    }
}
