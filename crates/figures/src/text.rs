//! Every number rendered as text, in one place: [`num`] and [`tick`] for
//! captions and axes (up to n significant figures, no trailing zeros);
//! [`sig`], [`complex`] and [`bounded`] for tables and snapshots (exactly n
//! significant figures, so small values are never rounded to zero and
//! round-off noise never reaches the text); [`value_pm`], [`fixed`],
//! [`decimals_for`] and [`magnitude_bound`] for statistical estimates
//! (rounded to their uncertainty); [`md_row`] and [`md_table`] for
//! Markdown tables.

use analysis::Complex;

/// One row of a Markdown table: `| a | b |` and a newline.
pub fn md_row<S: AsRef<str>>(cells: &[S]) -> String {
    let cells: Vec<&str> = cells.iter().map(AsRef::as_ref).collect();
    format!("| {} |\n", cells.join(" | "))
}

/// A Markdown table: the `header` row (its cells separated by `" | "`),
/// the rule, and one row per item.
pub fn md_table<T>(
    header: &str,
    items: impl IntoIterator<Item = T>,
    row: impl Fn(T) -> Vec<String>,
) -> String {
    let header: Vec<&str> = header.split(" | ").collect();
    let mut s = md_row(&header);
    s += &format!("|{}\n", "---|".repeat(header.len()));
    for item in items {
        s += &md_row(&row(item));
    }
    s
}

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

/// A number for captions: up to `sig` significant figures, no trailing
/// zeros, plain notation for moderate magnitudes.
pub fn num(v: f64, sig: usize) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{:.*e}", sig.saturating_sub(1), v);
    }
    let decimals = (sig as i32 - 1 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Axis tick label: like [`num`] with 4 significant figures, and never
/// `-0`.
pub fn tick(v: f64) -> String {
    // tick positions are computed in floating point: 0 may arrive as 1e-17
    let s = num(if v.abs() < 1e-12 { 0.0 } else { v }, 4);
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Values are never shown with more decimals than this (an uncertainty
/// below `0.5e-6` is shown as `<1e-6`).
pub const MAX_DECIMALS: usize = 6;

/// Decimal places supported by an uncertainty: those of its first
/// significant figure (after rounding it to one figure), at most
/// [`MAX_DECIMALS`].
pub fn decimals_for(uncertainty: f64) -> usize {
    if !(uncertainty.is_finite() && uncertainty > 0.0) {
        return MAX_DECIMALS;
    }
    let mut e = uncertainty.log10().floor() as i32;
    if (uncertainty / 10f64.powi(e)).round() >= 10.0 {
        e += 1;
    }
    (-e).clamp(0, MAX_DECIMALS as i32) as usize
}

/// `value` rounded to `decimals`, with `-0.000…` written `0.000…` (the sign
/// of a value that rounds to zero is noise).
pub fn fixed(value: f64, decimals: usize) -> String {
    let s = format!("{value:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// `value ± uncertainty`, both to the decimal place of the uncertainty's
/// first significant figure: `value_pm(0.15981, 0.0023) = "0.160 ± 0.002"`.
/// An uncertainty below half a unit of the last of [`MAX_DECIMALS`]
/// decimals is written `<1e-6`.
pub fn value_pm(value: f64, uncertainty: f64) -> String {
    let d = decimals_for(uncertainty);
    let u = fixed(uncertainty, d);
    if u.chars().all(|c| c == '0' || c == '.') {
        format!("{} ± <1e-{MAX_DECIMALS}", fixed(value, d))
    } else {
        format!("{} ± {u}", fixed(value, d))
    }
}

/// An order-of-magnitude bound `< 1eN` for a small accuracy check, stable
/// under rounding noise (`0` only if exactly zero).
pub fn magnitude_bound(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("< 1e{}", x.abs().log10().ceil() as i32)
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

    #[test]
    fn numbers_for_captions() {
        assert_eq!(num(0.02, 6), "0.02");
        assert_eq!(num(1.0, 6), "1");
        assert_eq!(num(8.545064, 4), "8.545");
        assert_eq!(num(-0.3266, 3), "-0.327");
        assert_eq!(num(1e-7, 3), "1.00e-7");
        assert_eq!(tick(-5.551e-17), "0");
        assert_eq!(tick(-0.2), "-0.2");
    }

    #[test]
    fn values_are_rounded_to_their_uncertainty() {
        assert_eq!(value_pm(0.15981, 0.0023), "0.160 ± 0.002");
        assert_eq!(value_pm(0.15981, 0.0096), "0.16 ± 0.01"); // 0.0096 rounds to 0.01
        assert_eq!(value_pm(-14.5707, 0.48), "-14.6 ± 0.5");
        assert_eq!(value_pm(123.4, 12.0), "123 ± 12");
        assert_eq!(value_pm(-0.00002, 0.0004), "0.0000 ± 0.0004");
        assert_eq!(value_pm(-0.0204, 1e-9), "-0.020400 ± <1e-6");
        assert_eq!(decimals_for(0.0), MAX_DECIMALS);
        assert_eq!(magnitude_bound(3.3e-10), "< 1e-9");
        assert_eq!(magnitude_bound(-2e-4), "< 1e-3");
    }
}
