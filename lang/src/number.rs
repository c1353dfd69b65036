//! CLIPS's printed form of numbers and strings, shared by the reader's pretty-printer and the
//! runtime's value printer.

/// A float as CLIPS prints it: C's `%.15g`, with `.0` appended when the result shows neither a
/// fraction nor an exponent (`2.0`, `1e+20`, `0.333333333333333`, `inf.0`).
pub fn format_float(x: f64) -> String {
    let mut s = format_g15(x);
    if !s.contains('.') && !s.contains('e') {
        s.push_str(".0");
    }
    s
}

/// C's `printf("%.15g", x)`.
fn format_g15(x: f64) -> String {
    const PRECISION: i32 = 15;
    if x.is_nan() {
        return if x.is_sign_negative() {
            "-nan".into()
        } else {
            "nan".into()
        };
    }
    if x.is_infinite() {
        return if x < 0.0 { "-inf".into() } else { "inf".into() };
    }
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    // Round to 15 significant digits first: the exponent is that of the rounded value.
    let sci = format!("{:.*e}", (PRECISION - 1) as usize, x);
    let (mantissa, exponent) = sci.split_once('e').expect("`{:e}` always has an exponent");
    let exponent: i32 = exponent.parse().expect("exponent is an integer");
    if exponent < -4 || exponent >= PRECISION {
        let mantissa = strip_fraction_zeros(mantissa);
        let sign = if exponent < 0 { '-' } else { '+' };
        format!("{mantissa}e{sign}{:02}", exponent.abs())
    } else {
        let decimals = (PRECISION - 1 - exponent) as usize;
        strip_fraction_zeros(&format!("{x:.decimals$}")).to_string()
    }
}

fn strip_fraction_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// A string as CLIPS prints it in source form: quoted, with `"` and `\` escaped.
pub fn string_print_form(contents: &str) -> String {
    let mut out = String::with_capacity(contents.len() + 2);
    out.push('"');
    for c in contents.chars() {
        if c == '"' || c == '\\' {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_print_like_clips() {
        let cases = [
            (1.0 / 3.0, "0.333333333333333"),
            (2.0, "2.0"),
            (10000000000.0, "10000000000.0"),
            (123456789.0, "123456789.0"),
            (1.5e20, "1.5e+20"),
            (3e-5, "3e-05"),
            (0.0001, "0.0001"),
            (-2.5, "-2.5"),
            (1e15, "1e+15"),
            (999999999999999.0, "999999999999999.0"),
            (0.1 + 0.2, "0.3"),
            (f64::INFINITY, "inf.0"),
            (0.0, "0.0"),
            (1.0e100, "1e+100"),
        ];
        for (x, want) in cases {
            assert_eq!(format_float(x), want, "{x:e}");
        }
    }

    #[test]
    fn strings_are_requoted() {
        assert_eq!(string_print_form(r#"a"b\c"#), r#""a\"b\\c""#);
    }
}
