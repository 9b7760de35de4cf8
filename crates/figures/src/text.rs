//! Numbers rendered for tables and snapshots: a fixed number of
//! significant figures, so small values are never rounded to zero and
//! round-off noise never reaches the text.

use analysis::Complex;

/// `v` with exactly `n` significant figures: plain notation for
/// `1e-4 ≤ |v| < 1e6`, scientific otherwise; `0` for zero; never `-0`.
pub fn sig(v: f64, n: usize) -> String {
    let n = n.max(1);
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    let s = if (-4..6).contains(&mag) {
        let decimals = (n as i32 - 1 - mag).max(0) as usize;
        let s = format!("{v:.decimals$}");
        // rounding may carry into a new digit (9.99995 → 10.0000): redo
        let digits = s.chars().filter(char::is_ascii_digit).collect::<String>();
        if digits.trim_start_matches('0').len() > n && decimals > 0 {
            format!("{v:.prec$}", prec = decimals - 1)
        } else {
            s
        }
    } else {
        format!("{:.*e}", n - 1, v)
    };
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// A complex number as `a ± bi` with `n` significant figures per part
/// (`a` alone when the imaginary part is exactly zero).
pub fn complex(z: &Complex, n: usize) -> String {
    if z.im == 0.0 {
        sig(z.re, n)
    } else {
        format!(
            "{} {} {}i",
            sig(z.re, n),
            if z.im < 0.0 { '-' } else { '+' },
            sig(z.im.abs(), n)
        )
    }
}

/// `v` to `n` significant figures, or `< floor` when below it (for
/// residuals at round-off level, whose digits differ across platforms).
pub fn bounded(v: f64, floor: f64, n: usize) -> String {
    if v.abs() < floor {
        format!("< {}", sig(floor, 1))
    } else {
        sig(v, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_figures() {
        assert_eq!(sig(0.881917103688, 6), "0.881917");
        assert_eq!(sig(-0.0125, 6), "-0.0125000");
        assert_eq!(sig(2.043, 6), "2.04300");
        assert_eq!(sig(1.23456789e-7, 6), "1.23457e-7");
        assert_eq!(sig(-1e-20, 6), "-1.00000e-20");
        assert_eq!(sig(-0.0, 6), "0");
        assert_eq!(sig(9.999996, 6), "10.0000");
        assert_eq!(sig(123456.7, 6), "123457");
        assert_eq!(bounded(3e-17, 1e-12, 6), "< 1e-12");
        assert_eq!(
            complex(&Complex::new(-0.0125, -2.043), 4),
            "-0.01250 - 2.043i"
        );
    }
}
