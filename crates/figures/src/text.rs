//! Every number rendered as text, in one place: [`num`] and [`tick`] for
//! captions and axes (up to n significant figures, no trailing zeros);
//! [`sig`], [`complex`] and [`bounded`] for tables and snapshots (exactly n
//! significant figures, so small values are never rounded to zero and
//! round-off noise never reaches the text); [`value_pm`], [`fixed`],
//! [`decimals_for`] and [`magnitude_bound`] for statistical estimates
//! (rounded to their uncertainty); [`md_row`] and [`md_table`] for
//! Markdown tables; [`nan_aware_max`], [`missing`] and [`json_num`] for
//! values that may not be finite (a non-finite value is never printed as
//! `NaN` or `inf`: it is a missing value with its reason).

use analysis::Complex;
use serde_json::{json, Value};

/// Why a value is not finite, in words (never the tokens `NaN`/`inf`).
pub fn non_finite_kind(v: f64) -> &'static str {
    if v.is_nan() {
        "undefined (0/0, ∞ − ∞ or the root of a negative number)"
    } else {
        "overflow"
    }
}

/// A missing value with its reason: `— (not finite: reason)`.
pub fn missing(reason: &str) -> String {
    format!("— (not finite: {reason})")
}

/// The largest of `values` (0 for none), propagating NaN: a maximum over
/// computed differences that met a NaN is NaN, never the largest of the
/// others (`fold(0.0, f64::max)` silently drops NaN).
pub fn nan_aware_max(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, |m, v| {
        if m.is_nan() || v.is_nan() {
            f64::NAN
        } else {
            m.max(v)
        }
    })
}

/// `v` as JSON: the number if finite, else `{"missing": "not finite: …"}`
/// (serde_json would write `null`).
pub fn json_num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        json!({ "missing": format!("not finite: {}", non_finite_kind(v)) })
    }
}

/// A list of numbers as JSON, each through [`json_num`].
pub fn json_nums(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| json_num(*x)).collect())
}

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
        return missing(non_finite_kind(v));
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

/// `v ± err` with `v` to the decimal of `err`'s leading digit and `err`
/// to one significant figure (`0.2503 ± 0.006` → `0.250 ± 0.006`); `v`
/// alone to 6 figures when `err` is zero or not finite.
pub fn at_error(v: f64, err: f64) -> String {
    if !(err.is_finite() && err > 0.0 && v.is_finite()) {
        return sig(v, 6);
    }
    let decimals = (-err.log10().floor()).max(0.0) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    };
    format!("{s} ± {}", sig(err, 1))
}

/// A complex number as `a ± bi` with `n` significant figures per part
/// (`a` alone when the imaginary part is exactly zero).
pub fn complex(z: &Complex, n: usize) -> String {
    if !(z.re.is_finite() && z.im.is_finite()) {
        let bad = if z.re.is_finite() { z.im } else { z.re };
        return missing(non_finite_kind(bad));
    }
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
    if !v.is_finite() {
        sig(v, n)
    } else if v.abs() < floor {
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
        return missing(non_finite_kind(v));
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
    if !value.is_finite() {
        return missing(non_finite_kind(value));
    }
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
    if !value.is_finite() {
        return missing(non_finite_kind(value));
    }
    if !uncertainty.is_finite() {
        return format!(
            "{} ± {}",
            fixed(value, MAX_DECIMALS),
            missing(non_finite_kind(uncertainty))
        );
    }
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
    if !x.is_finite() {
        missing(non_finite_kind(x))
    } else if x == 0.0 {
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
    fn values_at_their_error() {
        assert_eq!(at_error(0.25031, 0.006), "0.250 ± 0.006");
        assert_eq!(at_error(1.2, 0.04), "1.20 ± 0.04");
        assert_eq!(at_error(-0.0001, 0.01), "0.00 ± 0.01");
        assert_eq!(at_error(12.34, 3.0), "12 ± 3");
        assert_eq!(at_error(0.5, 0.0), "0.500000");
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

    /// No formatter ever writes the tokens `NaN` or `inf`.
    #[test]
    fn non_finite_values_are_missing_with_a_reason() {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for s in [
                sig(v, 6),
                num(v, 4),
                tick(v),
                bounded(v, 1e-12, 3),
                fixed(v, 3),
                value_pm(v, 0.1),
                value_pm(0.5, v),
                magnitude_bound(v),
                complex(&Complex::new(-2.0, v), 6),
                complex(&Complex::new(v, 1.0), 6),
            ] {
                assert!(
                    s.starts_with("— (not finite: ") || s.contains("± — (not finite: "),
                    "{s}"
                );
                assert!(!s.contains("NaN") && !s.contains("inf"), "{s}");
            }
        }
        assert!(sig(f64::NAN, 6).contains("undefined"));
        assert!(sig(f64::INFINITY, 6).contains("overflow"));
        // bounded never hides a NaN under "< floor"
        assert_ne!(bounded(f64::NAN, 1e-12, 6), "< 1e-12");
    }

    #[test]
    fn the_maximum_propagates_nan() {
        assert_eq!(nan_aware_max([]), 0.0);
        assert_eq!(nan_aware_max([1.0, 3.0, 2.0]), 3.0);
        assert!(nan_aware_max([1.0, f64::NAN, 2.0]).is_nan());
        assert!(nan_aware_max([f64::NAN]).is_nan());
        assert!(nan_aware_max([f64::NAN, f64::INFINITY]).is_nan());
        assert_eq!(nan_aware_max([1.0, f64::INFINITY]), f64::INFINITY);
        // the old fold dropped it
        assert_eq!([1.0, f64::NAN].into_iter().fold(0.0, f64::max), 1.0);
    }

    #[test]
    fn json_numbers_are_never_null() {
        assert_eq!(json_num(1.5), json!(1.5));
        for v in [f64::NAN, f64::INFINITY] {
            let j = json_num(v);
            assert!(j["missing"].as_str().unwrap().starts_with("not finite: "));
        }
        assert!(!json_nums(&[1.0, f64::NAN]).to_string().contains("null"));
    }
}
