//! Numbers for people (messages, statuses, readouts): three significant digits, plain between
//! 1e-3 and 1e4 and scientific outside (`4.13`, `0.0125`, `1.2e-5`, `2.5e4`), with their unit.
//! Values a user edits keep their full precision elsewhere; these are for reading.

/// `v` to three significant digits: plain for 1e-3 ≤ |v| < 1e4, else `1.2e-5`; `∞`, `-∞`, `NaN`.
pub fn number(v: f64) -> String {
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "∞" } else { "-∞" }.into();
    }
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e4).contains(&a) {
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{exponent}", trim_zeros(mantissa));
    }
    // Digits after the point for three significant ones (a in [1e-3, 1e4)).
    let decimals = [100.0, 10.0, 1.0, 0.1, 0.01]
        .iter()
        .position(|&p| a >= p)
        .unwrap_or(5);
    trim_zeros(&format!("{v:.decimals$}")).to_string()
}

/// `v` exactly, for files other programs read (scripts, URDF): Rust's shortest decimal that
/// reads back as `v`, never with an exponent (so a literal in any language), `-0` as `0`.
pub fn exact(v: f64) -> String {
    format!("{}", v + 0.0)
}

/// `v` and its unit: `4.13 m`, `0.5 rad`, `12.5°` (no space before a degree sign).
pub fn quantity(v: f64, unit: &str) -> String {
    if unit == "°" {
        format!("{}°", number(v))
    } else {
        format!("{} {unit}", number(v))
    }
}

/// `s` in double quotes, with quotes, backslashes and control characters escaped, as messages
/// quote what a user typed (written out, not with `{:?}`, which the web builds compile to
/// nothing: `-Z fmt-debug=none`, scripts/trunk.sh).
pub fn quoted(s: &str) -> String {
    format!("\"{}\"", s.escape_debug())
}

/// `1.50` → `1.5`, `2.00` → `2`, `-0.0` → `0` (only after a decimal point).
fn trim_zeros(s: &str) -> &str {
    let t = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    };
    if t == "-0" {
        "0"
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_text_escapes_what_debug_would() {
        for s in [
            "plain",
            "say \"hi\"",
            "back\\slash",
            "tab\tnew\nline",
            "ünï",
        ] {
            assert_eq!(quoted(s), format!("{s:?}"));
        }
    }

    #[test]
    fn three_significant_digits_plain_in_the_middle_scientific_outside() {
        for (v, s) in [
            (4.129, "4.13"),
            (0.0125, "0.0125"),
            (0.001, "0.001"),
            (12.0, "12"),
            (999.94, "1000"),
            (1234.6, "1235"),
            (-0.5, "-0.5"),
            (0.0, "0"),
            (1.2e-5, "1.2e-5"),
            (0.00099, "9.9e-4"),
            (25_000.0, "2.5e4"),
            (-3.0e7, "-3e7"),
            (f64::INFINITY, "∞"),
            (f64::NAN, "NaN"),
        ] {
            assert_eq!(number(v), s, "{v}");
        }
    }

    #[test]
    fn quantities_carry_their_unit() {
        assert_eq!(quantity(4.129, "m"), "4.13 m");
        assert_eq!(quantity(12.5, "°"), "12.5°");
        assert_eq!(quantity(3e-9, "rad"), "3e-9 rad");
    }
}
