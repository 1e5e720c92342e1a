//! f64 values as text in frames, in the form of Rust's `{:e}` (`d.ddde±x`, the
//! shortest digits that read back to the same value), from the digits of the
//! `ryu` crate, which finds them in a fraction of the time: frames of a few
//! thousand particles every few hundred steps otherwise cost a second core more
//! than the steps between them. The text is `{:e}`'s, character for character,
//! except where the value lies exactly halfway between two shortest digit
//! strings (e.g. 1658206780088562.25): ryu rounds the tie to even, `{:e}` up.
//! Both read back to the same value.

/// Append `v` to `s` as `format!("{v:e}")` would.
#[inline]
pub fn push_exp(s: &mut String, v: f64) {
    if !v.is_finite() || v == 0.0 {
        use std::fmt::Write;
        let _ = write!(s, "{v:e}");
        return;
    }
    let mut buf = ryu::Buffer::new();
    let text = buf.format_finite(v);
    let (negative, text) = match text.strip_prefix('-') {
        Some(t) => (true, t),
        None => (false, text),
    };
    let (mantissa, exp) = match text.split_once('e') {
        Some((m, e)) => (m, parse_exponent(e)),
        None => (text, 0),
    };
    // the mantissa's digits and how many stand before its point
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let mut before = int.len() as i32;
    let digits = int.bytes().chain(frac.bytes());
    let mut d: [u8; 32] = [0; 32];
    let mut n = 0;
    for c in digits {
        if n == 0 && c == b'0' {
            before -= 1; // a leading zero
            continue;
        }
        d[n] = c;
        n += 1;
    }
    while n > 1 && d[n - 1] == b'0' {
        n -= 1;
    }
    if negative {
        s.push('-');
    }
    s.push(d[0] as char);
    if n > 1 {
        s.push('.');
        // ASCII digits
        s.extend(d[1..n].iter().map(|&c| c as char));
    }
    s.push('e');
    push_int(s, before - 1 + exp);
}

/// ryu's exponent digits (`-5`, `17`) as an integer.
fn parse_exponent(e: &str) -> i32 {
    let (sign, digits) = match e.strip_prefix('-') {
        Some(d) => (-1, d),
        None => (1, e),
    };
    sign * digits.bytes().fold(0i32, |acc, c| 10 * acc + (c - b'0') as i32)
}

/// Append a decimal exponent (|e| < 1000) as `{}` would.
fn push_int(s: &mut String, e: i32) {
    if e < 0 {
        s.push('-');
    }
    let u = e.unsigned_abs();
    if u >= 100 {
        s.push((b'0' + (u / 100) as u8) as char);
    }
    if u >= 10 {
        s.push((b'0' + (u / 10 % 10) as u8) as char);
    }
    s.push((b'0' + (u % 10) as u8) as char);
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
