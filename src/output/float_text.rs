//! f64 values as text in frames, in the form of Rust's `{:e}` (`d.ddde±x`, the
//! shortest digits that read back to the same value), from the digits of the
//! `zmij` crate (Schubfach and xjb), which finds them in a fraction of the time:
//! frames of a few thousand particles every few hundred steps otherwise cost a
//! second core more than the steps between them. The text is `{:e}`'s,
//! character for character, except where the value lies exactly halfway between
//! two shortest digit strings (e.g. 1658206780088562.25): zmij rounds the tie to
//! even, `{:e}` up. Both read back to the same value.

/// Append `v` to `s` as `format!("{v:e}")` would. The text is assembled as
/// bytes in a buffer on the stack and appended once (a `char` pushed at a time
/// cost more than the digits).
#[inline]
pub fn push_exp(s: &mut String, v: f64) {
    if v == 0.0 {
        s.push_str(if v.is_sign_negative() { "-0e0" } else { "0e0" });
        return;
    }
    if !v.is_finite() {
        use std::fmt::Write;
        let _ = write!(s, "{v:e}");
        return;
    }
    let mut buf = zmij::Buffer::new();
    let text = buf.format_finite(v).as_bytes();
    let (negative, text) = match text.split_first() {
        Some((b'-', t)) => (true, t),
        _ => (false, text),
    };
    // zmij writes `ddd.ddd` or `d[.ddd]e±x`
    let (mantissa, exp) = match text.iter().position(|&c| c == b'e') {
        Some(k) => (&text[..k], parse_exponent(&text[k + 1..])),
        None => (text, 0),
    };
    let (int, frac) = match mantissa.iter().position(|&c| c == b'.') {
        Some(k) => (&mantissa[..k], &mantissa[k + 1..]),
        None => (mantissa, &[][..]),
    };
    // the significant digits (int, then frac) without leading or trailing
    // zeros, and how many of them stand before the point
    let mut d = [0u8; 40];
    let (mut n, before) = if int == b"0" {
        let lead = frac.iter().take_while(|&&c| c == b'0').count();
        let digits = &frac[lead..];
        d[..digits.len()].copy_from_slice(digits);
        (digits.len(), -(lead as i32))
    } else {
        d[..int.len()].copy_from_slice(int);
        d[int.len()..int.len() + frac.len()].copy_from_slice(frac);
        (int.len() + frac.len(), int.len() as i32)
    };
    while n > 1 && d[n - 1] == b'0' {
        n -= 1;
    }
    let mut out = [0u8; 48];
    let mut len = 0;
    let mut put = |bytes: &[u8]| {
        out[len..len + bytes.len()].copy_from_slice(bytes);
        len += bytes.len();
    };
    if negative {
        put(b"-");
    }
    put(&d[..1]);
    if n > 1 {
        put(b".");
        put(&d[1..n]);
    }
    put(b"e");
    push_int(&mut put, before - 1 + exp);
    // ASCII digits, signs, '.' and 'e' only
    s.push_str(std::str::from_utf8(&out[..len]).unwrap_or_default());
}

/// The exponent's digits (`-5`, `+17`) as an integer.
fn parse_exponent(e: &[u8]) -> i32 {
    let (sign, digits) = match e.split_first() {
        Some((b'-', d)) => (-1, d),
        Some((b'+', d)) => (1, d),
        _ => (1, e),
    };
    sign * digits.iter().fold(0i32, |acc, &c| 10 * acc + (c - b'0') as i32)
}

/// Put a decimal exponent (|e| < 1000) as `{}` would write it.
fn push_int(put: &mut impl FnMut(&[u8]), e: i32) {
    if e < 0 {
        put(b"-");
    }
    let u = e.unsigned_abs();
    if u >= 100 {
        put(&[b'0' + (u / 100) as u8]);
    }
    if u >= 10 {
        put(&[b'0' + (u / 10 % 10) as u8]);
    }
    put(&[b'0' + (u % 10) as u8]);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `{:e}`'s text, or (a tie) one of as many digits beside it that reads back to `v`.
    fn same(v: f64) -> bool {
        let mut s = String::new();
        push_exp(&mut s, v);
        let std = format!("{v:e}");
        if s == std {
            return false;
        }
        let digits = |t: &str| t.split('e').next().unwrap().bytes().filter(u8::is_ascii_digit).count();
        let back: f64 = s.parse().unwrap();
        assert!(back.to_bits() == v.to_bits() && digits(&s) == digits(&std) && s.len() == std.len(), "{s} against {std} (bits {:#x})", v.to_bits());
        true
    }

    #[test]
    fn writes_what_the_standard_library_writes() {
        for v in [0.0, -0.0, 1.0, -1.0, 10.0, 1000.0, 0.015, 1.5e-2, 123.456, 1e300, 5e-324, f64::MAX, f64::MIN_POSITIVE, 1e16, 1e15, 1e-5, 1e-4, 0.1, 0.3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1004.9147325795013, 19570.949999999688, 9.81] {
            same(v);
        }
        // random bit patterns (every exponent) and values of a frame's magnitudes
        let mut x = 0x9e3779b97f4a7c15u64;
        let (mut ties, mut frame_ties) = (0, 0);
        for k in 0..400_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            ties += same(f64::from_bits(x)) as usize;
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            frame_ties += same((u - 0.5) * 10f64.powi((k % 12) as i32 - 4)) as usize;
            frame_ties += same(1000.0 * (1.0 + 0.01 * (u - 0.5))) as usize;
        }
        // a tie needs a value whose exact decimal expansion ends right after its
        // shortest digits: 113 of the 400 000 bit patterns (large numbers with
        // few fraction bits), none of the 800 000 values of a frame's magnitudes
        assert!(ties < 400, "{ties} ties");
        assert_eq!(frame_ties, 0);
    }
}
