//! Statistics of estimates: batch means (mean and standard error of
//! batch estimates), the median, and the correlation coefficient of a
//! sequence with its index (the 0-1 test's `K_c`).

/// Mean and standard error of the mean of batch estimates (0 for fewer
/// than two).
pub(crate) fn mean_and_error(b: &[f64]) -> (f64, f64) {
    let n = b.len() as f64;
    let mean = b.iter().sum::<f64>() / n;
    if b.len() < 2 {
        return (mean, 0.0);
    }
    let var = b.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// The correlation coefficient of `(1, 2, …, len)` and `d`; 0 when `d` is
/// numerically constant (standard deviation at most `1e-10 · scale`).
pub(crate) fn correlation_with_index(d: &[f64], scale: f64) -> f64 {
    let len = d.len() as f64;
    let xi_mean = (len + 1.0) / 2.0;
    let d_mean = d.iter().sum::<f64>() / len;
    let (mut cov, mut var_xi, mut var_d) = (0.0, 0.0, 0.0);
    for (k, &v) in d.iter().enumerate() {
        let x = (k + 1) as f64 - xi_mean;
        let y = v - d_mean;
        cov += x * y;
        var_xi += x * x;
        var_d += y * y;
    }
    let sd_d = (var_d / len).sqrt();
    if sd_d <= 1e-10 * scale || var_d == 0.0 {
        return 0.0;
    }
    cov / (var_xi * var_d).sqrt()
}

/// The median (mean of the two middle values for an even count) of a
/// non-empty list of finite values.
pub(crate) fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}
