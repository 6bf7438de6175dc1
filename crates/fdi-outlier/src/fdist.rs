//! Quantiles of the F distribution, for the variance-ratio test of mode excitation.

/// ln Gamma(x) for x > 0 (Lanczos, g = 7, n = 9; relative error below 1e-14).
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection keeps the series in its accurate range.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Continued fraction of the incomplete beta function (modified Lentz).
fn beta_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    // Lentz keeps the running numerator and denominator away from zero.
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 / guard(1.0 - qab * x / qap);
    let mut h = d;
    // One term of the fraction: the factor it multiplies the value by.
    let mut term = |aa: f64| {
        d = 1.0 / guard(1.0 + aa * d);
        c = guard(1.0 + aa / c);
        d * c
    };
    for m in 1..500 {
        let m = m as f64;
        let m2 = 2.0 * m;
        h *= term(m * (b - m) * x / ((qam + m2) * (a + m2)));
        let del = term(-(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)));
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function I_x(a, b).
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_fraction(b, a, 1.0 - x) / b
    }
}

/// P(F <= f) for an F distribution with (d1, d2) degrees of freedom.
pub fn f_cdf(f: f64, d1: f64, d2: f64) -> f64 {
    if f <= 0.0 {
        return 0.0;
    }
    incomplete_beta(d1 / 2.0, d2 / 2.0, d1 * f / (d1 * f + d2))
}

/// The p-quantile of the F distribution with (d1, d2) degrees of freedom, by bisection on a
/// log scale (to a relative 1e-10).
pub fn f_quantile(p: f64, d1: f64, d2: f64) -> f64 {
    let (mut lo, mut hi) = (1e-12f64, 1e12f64);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if f_cdf(mid, d1, d2) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi / lo < 1.0 + 1e-10 {
            break;
        }
    }
    (lo * hi).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_published_tables() {
        // Standard F tables (e.g. NIST/SEMATECH e-Handbook, section 1.3.6.7.3).
        for (p, d1, d2, want) in [
            (0.95, 1.0, 1.0, 161.448),
            (0.95, 5.0, 10.0, 3.326),
            (0.99, 10.0, 20.0, 3.368),
            (0.95, 2.0, 30.0, 3.316),
            (0.99, 1.0, 4.0, 21.198),
        ] {
            let got = f_quantile(p, d1, d2);
            assert!(
                (got - want).abs() < 2e-3 * want,
                "F({p}; {d1}, {d2}) = {got}, table {want}"
            );
        }
        // Closed form for d1 = d2 = 2: P(F <= f) = f / (1 + f).
        for f in [0.1, 1.0, 7.0] {
            assert!((f_cdf(f, 2.0, 2.0) - f / (1.0 + f)).abs() < 1e-12);
        }
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
    }

    #[test]
    fn ln_gamma_matches_scipy_on_both_sides_of_the_reflection() {
        // scipy.special.gammaln.
        for (x, want) in [
            (0.1, 2.252_712_651_734_206),
            (0.25, 1.288_022_524_698_077_4),
            (0.3, 1.095_797_994_818_075_6),
            (0.45, 0.677_087_105_477_464_8),
            (0.5, 0.572_364_942_924_7),
            (7.3, 7.147_892_523_022_249),
        ] {
            let err = (ln_gamma(x) - want).abs() / want.abs();
            assert!(
                err < TOL_GAMMA,
                "ln Gamma({x}) = {}, scipy {want}",
                ln_gamma(x)
            );
        }
    }

    #[test]
    fn the_incomplete_beta_matches_scipy_on_both_branches() {
        // scipy.special.betainc; x below and above (a + 1) / (a + b + 2).
        for (a, b, x, want) in [
            (0.5, 0.5, 0.3, 0.369_010_119_565_545_36),
            (2.5, 4.0, 0.2, 0.163_859_061_391_184_64),
            (1.0, 10.0, 0.05, 0.401_263_060_761_621_1),
            (5.0, 1.5, 0.9, 0.776_172_134_316_215_9),
            (50.0, 50.0, 0.5, 0.5),
        ] {
            let got = incomplete_beta(a, b, x);
            let err = (got - want).abs() / want;
            assert!(err < TOL_BETA, "I_{x}({a}, {b}) = {got}, scipy {want}");
        }
    }

    #[test]
    fn quantiles_match_scipy_where_the_excitation_rule_uses_them() {
        // scipy.stats.f.ppf: the 0.999 quantiles of the poorly-excited rule (2 against 5
        // realizations gives (1, 4); 100 against 100 gives (99, 99)) and two others.
        for (p, d1, d2, want) in [
            (0.999, 1.0, 4.0, 74.137_293_322_302_4),
            (0.999, 99.0, 99.0, 1.873_410_508_680_710_7),
            (0.5, 3.0, 7.0, 0.870_944_253_187_285),
            (0.999, 4.0, 39.0, 5.729_651_042_157_082),
        ] {
            let got = f_quantile(p, d1, d2);
            let err = (got - want).abs() / want;
            assert!(
                err < TOL_QUANTILE,
                "F({p}; {d1}, {d2}) = {got}, scipy {want}"
            );
        }
    }

    // Measured: 7.8e-16, 2.3e-14 and 1.5e-11 relative (the last the bisection's 1e-10 stop).
    const TOL_GAMMA: f64 = 5e-14;
    const TOL_BETA: f64 = 1e-12;
    const TOL_QUANTILE: f64 = 1e-9;
}
