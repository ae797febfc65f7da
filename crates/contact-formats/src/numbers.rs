//! Numbers as text, fast and exactly as the standard library does it:
//! [`parse_f64`] accepts what `str::parse::<f64>` accepts and gives the
//! same value (through `fast-float2`, on bytes, so no UTF-8 check first);
//! [`push_f64`] writes the text of `format!("{v}")` (the shortest digits
//! that read back to `v`, in plain decimal notation: `1`, `0.25`,
//! `0.0000001`) from the digits of `ryu`; [`push_u64`] writes an integer.
//! The tests compare each with the standard library.
//!
//! Where two texts of the shortest length are equally near the value,
//! `ryu` takes the even last digit and the standard library the larger
//! one (`705615113317196.25` is `...196.2` in one, `...196.3` in the
//! other). Such a tie needs a value whose exact decimal expansion is at
//! most 18 significant digits, so a binary fraction of at most 25 bits
//! (5^26 has 19 digits); [`push_f64`] hands those values (small dyadic
//! fractions such as 0.5, whole numbers, numbers above about 3e7) to the
//! standard library and the rest to `ryu`. The same bound keeps the two
//! apart from the edges of the rounding interval, where they could
//! disagree about which texts read back to the value.

/// `text` as an `f64`, exactly as `str::parse::<f64>` reads it (so also
/// `inf`, `NaN`, `1e5`, `.5`, `+1.`); `None` where that fails, which is
/// also every text that is not ASCII.
pub fn parse_f64(text: &[u8]) -> Option<f64> {
    fast_float2::parse(text).ok()
}

/// Append `v` in decimal digits.
pub fn push_u64(out: &mut Vec<u8>, v: u64) {
    let mut b = itoa::Buffer::new();
    out.extend_from_slice(b.format(v).as_bytes());
}

/// Append the text of `format!("{v}")`: the same bytes.
pub fn push_f64(out: &mut Vec<u8>, v: f64) {
    if !v.is_finite() {
        out.extend_from_slice(if v.is_nan() {
            b"NaN"
        } else if v > 0.0 {
            b"inf"
        } else {
            b"-inf"
        });
        return;
    }
    let bits = v.to_bits();
    let (fraction, biased) = (bits & ((1 << 52) - 1), ((bits >> 52) & 0x7ff) as i32);
    let (mantissa, exp2) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased - 1075)
    };
    if mantissa == 0 {
        out.extend_from_slice(if v.is_sign_negative() { b"-0" } else { b"0" });
        return;
    }
    // v = odd * 2^exp2, exactly
    if exp2 + (mantissa.trailing_zeros() as i32) > -27 {
        // a tie of two shortest texts is possible: the standard library's
        use std::io::Write as _;
        let _ = write!(out, "{v}");
        return;
    }
    let mut b = ryu::Buffer::new();
    let text = b.format_finite(v).as_bytes();
    let Some(e) = text.iter().rposition(|&c| c == b'e') else {
        // plain decimal notation already, as `{}` writes it but for the
        // `.0` of a whole number (whole numbers took the path above)
        out.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text));
        return;
    };
    // `[-]d[.ddd]e-x`: the shortest digits, the first before the point (a
    // positive exponent is a whole number, which took the path above)
    let exp = parse_exp(&text[e + 1..]);
    if exp >= 0 {
        use std::io::Write as _;
        let _ = write!(out, "{v}");
        return;
    }
    let mantissa = match text[..e].split_first() {
        Some((b'-', rest)) => {
            out.push(b'-');
            rest
        }
        _ => &text[..e],
    };
    out.extend_from_slice(b"0.");
    out.extend(std::iter::repeat_n(b'0', (-exp - 1) as usize));
    if let Some((first, rest)) = mantissa.split_first() {
        out.push(*first);
        // `.ddd` or nothing
        out.extend_from_slice(rest.get(1..).unwrap_or_default());
    }
}

/// The exponent ryu wrote after `e`.
fn parse_exp(text: &[u8]) -> i32 {
    let (neg, digits) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    let v = digits
        .iter()
        .fold(0i32, |a, &c| a * 10 + i32::from(c - b'0'));
    if neg { -v } else { v }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn display(v: f64) -> String {
        let mut out = Vec::new();
        push_f64(&mut out, v);
        String::from_utf8(out).expect("ascii")
    }

    #[test]
    fn the_text_of_display_on_edge_values() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.25,
            1e-7,
            1.5e-7,
            123.456,
            1e15,
            1e16,
            1.2345e20,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -2.2250738585072014e-308,
            0.009999999999999998,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            9007199254740993.0,
            0.3,
            100.0,
            -705615113317196.2,
            65537.0 / 131072.0,
            (1u64 << 40) as f64 + 0.5,
            33554431.999999996,
            1.0 / 3.0,
        ] {
            assert_eq!(display(v), format!("{v}"), "{v:e}");
        }
    }

    #[test]
    fn parses_what_the_standard_library_parses() {
        for t in [
            "1",
            "+1",
            "-1",
            "1.",
            ".5",
            "+.5",
            "-.5e1",
            "1e5",
            "1E+5",
            "1e-5",
            "1.e5",
            "inf",
            "-inf",
            "+inf",
            "infinity",
            "-Infinity",
            "INF",
            "nan",
            "NaN",
            "-nan",
            "+nan",
            "",
            ".",
            "e5",
            ".e5",
            "1e",
            "1e+",
            "+",
            "-",
            "1.2.3",
            "0x10",
            "1_0",
            " 1",
            "1 ",
            "infx",
            "infinit",
            "nan1",
            "1e400",
            "1e-400",
            "00001",
            "1,5",
            "١",
            "é",
            "--1",
            "+-1",
            "2.2250738585072011e-308",
            "179769313486231580793728971405301e276",
            "0.000000000000000000000000000000000000000000001e-280",
        ] {
            let want = t.parse::<f64>().ok();
            let got = parse_f64(t.as_bytes());
            assert_eq!(
                got.map(f64::to_bits),
                want.map(f64::to_bits),
                "{t:?}: {got:?} vs {want:?}"
            );
        }
        assert_eq!(parse_f64(&[0xff, b'1']), None);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20000))]
        #[test]
        fn display_of_any_bits(bits in any::<u64>()) {
            let v = f64::from_bits(bits);
            prop_assert_eq!(display(v), format!("{v}"));
        }

        #[test]
        fn display_of_probabilities(v in 0.0f64..1.0, k in 0i32..40) {
            let v = v * 10f64.powi(-k);
            prop_assert_eq!(display(v), format!("{v}"));
        }

        #[test]
        fn parse_of_any_float_text(bits in any::<u64>()) {
            let v = f64::from_bits(bits);
            for t in [format!("{v}"), format!("{v:e}"), format!("{v:.3}"), format!("{v:E}")] {
                let want = t.parse::<f64>().ok().map(f64::to_bits);
                prop_assert_eq!(parse_f64(t.as_bytes()).map(f64::to_bits), want, "{}", t);
            }
        }

        /// Strings of float characters, valid or not: the same answer.
        #[test]
        fn parse_of_float_like_text(t in "[-+]?[0-9]{0,25}(\\.[0-9]{0,25})?([eE][-+]?[0-9]{0,4})?|[-+.eE0-9naifINAFty ]{0,12}") {
            let want = t.parse::<f64>().ok().map(f64::to_bits);
            prop_assert_eq!(parse_f64(t.as_bytes()).map(f64::to_bits), want, "{}", t);
        }
    }

    #[test]
    fn integers() {
        let mut out = Vec::new();
        for v in [0, 7, 10, 12345678901234567890u64, u64::MAX] {
            out.clear();
            push_u64(&mut out, v);
            assert_eq!(out, v.to_string().as_bytes());
        }
    }
}
