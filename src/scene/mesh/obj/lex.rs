//! Byte-level reading for the chunked parser's fast path: whitespace as `char::is_whitespace`
//! has it for ASCII, numbers with `fast_float2` straight from the bytes, integers by hand.
//!
//! Everything here only recognizes the common, well-formed case; anything else returns
//! `None` and the caller re-reads the line with the `str`-based functions of the parent
//! module, which give the exact warnings and errors.

/// Whether `b` is ASCII whitespace as `char::is_whitespace` defines it (`\t`, `\n`, `\x0b`,
/// `\x0c`, `\r`, space; `u8::is_ascii_whitespace` lacks `\x0b`).
#[inline]
pub(super) fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\x0b' | b'\x0c' | b'\r')
}

/// Whether a token may end before `s`: at the end, at whitespace or at a comment.
#[inline]
pub(super) fn ends_token(s: &[u8]) -> bool {
    s.first().is_none_or(|&b| is_space(b) || b == b'#')
}

/// `s` without its leading ASCII whitespace.
#[inline]
pub(super) fn skip_space(s: &[u8]) -> &[u8] {
    let n = s.iter().position(|&b| !is_space(b)).unwrap_or(s.len());
    &s[n..]
}

/// Reads up to `N` numbers (whitespace-separated, then the end of the line or a `#`) into
/// `out`; returns how many, or `None` when a token is not a plain number, there are more
/// than `N`, or a value is not finite as `f32` (the caller then takes the slow path).
#[inline]
pub(super) fn floats<F: fast_float2::FastFloat + Copy + Into<f64>, const N: usize>(
    mut s: &[u8],
    out: &mut [F; N],
) -> Option<usize> {
    let mut k = 0;
    loop {
        s = skip_space(s);
        if s.first().is_none_or(|&b| b == b'#') {
            return Some(k);
        }
        if k == N {
            return None;
        }
        let (x, n) = fast_float2::parse_partial::<F, _>(s).ok()?;
        if n == 0 || !ends_token(&s[n..]) || !((x.into()) as f32).is_finite() {
            return None;
        }
        out[k] = x;
        k += 1;
        s = &s[n..];
    }
}

/// An integer at the start of `s`: `[+-]?[0-9]+` that fits an `i64` (as `str::parse`
/// reads it); the value and its length.
#[inline]
pub(super) fn int(s: &[u8]) -> Option<(i64, usize)> {
    let (neg, start) = match s.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let mut v: u64 = 0;
    let mut i = start;
    while let Some(&b) = s.get(i) {
        let d = b.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        v = v.checked_mul(10)?.checked_add(u64::from(d))?;
        i += 1;
    }
    if i == start {
        return None;
    }
    let x = if neg {
        0i64.checked_sub_unsigned(v)?
    } else {
        i64::try_from(v).ok()?
    };
    Some((x, i))
}

/// One face reference at the start of `s`: `v`, `v/vt`, `v//vn` or `v/vt/vn` with plain
/// integers, followed by the end of the token; the raw indices and the token's length.
#[inline]
pub(super) fn reference(s: &[u8]) -> Option<([i64; 3], [bool; 2], usize)> {
    let (v, mut i) = int(s)?;
    if ends_token(&s[i..]) {
        return Some(([v, 0, 0], [false, false], i));
    }
    if s[i] != b'/' {
        return None;
    }
    i += 1;
    if s.get(i) == Some(&b'/') {
        let (n, k) = int(&s[i + 1..])?;
        i += 1 + k;
        return ends_token(&s[i..]).then_some(([v, 0, n], [false, true], i));
    }
    let (t, k) = int(&s[i..])?;
    i += k;
    if ends_token(&s[i..]) {
        return Some(([v, t, 0], [true, false], i));
    }
    if s[i] != b'/' {
        return None;
    }
    let (n, k) = int(&s[i + 1..])?;
    i += 1 + k;
    ends_token(&s[i..]).then_some(([v, t, n], [true, true], i))
}

/// A 1-based or negative OBJ index resolved against `count` definitions, when it is in
/// range (the slow path words the other cases).
#[inline]
pub(super) fn index(x: i64, count: usize) -> Option<u32> {
    let i = if x > 0 {
        let i = usize::try_from(x - 1).ok()?;
        (i < count).then_some(i)?
    } else {
        let back = usize::try_from(x.unsigned_abs()).ok()?;
        (back > 0 && back <= count).then(|| count - back)?
    };
    u32::try_from(i).ok().filter(|&i| i != u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_floats_agree_with_std_on_every_form() {
        for t in [
            "0",
            "1",
            "-1",
            "+1",
            "1.",
            ".5",
            "-.5",
            "+.5",
            "1e5",
            "1E5",
            "1e+5",
            "1e-5",
            "1.e5",
            "1.5e-07",
            "0.000001",
            "123456789012345678901234567890",
            "3.4028235e38",
            "1e-45",
            "2.2250738585072014e-308",
            "0.1",
            "0.30000000000000004",
            "-0",
            "00012.5000",
            "9007199254740993",
        ] {
            let mut out = [0f64; 1];
            let fast = floats::<f64, 1>(t.as_bytes(), &mut out).map(|_| out[0]);
            let std: f64 = t.parse().unwrap();
            assert_eq!(fast.map(f64::to_bits), Some(std.to_bits()), "{t}");
            let mut out = [0f32; 1];
            let fast = floats::<f32, 1>(t.as_bytes(), &mut out).map(|_| out[0]);
            let std: f32 = t.parse().unwrap();
            assert_eq!(fast.map(f32::to_bits), Some(std.to_bits()), "{t}");
        }
        // Not plain numbers, or not finite: the slow path decides.
        for t in [
            "nan", "inf", "1e39", "1,0", "1e", "e5", ".", "-", "3.1+e2", "0x10", "1..2",
        ] {
            let mut out = [0f64; 1];
            assert_eq!(floats::<f64, 1>(t.as_bytes(), &mut out), None, "{t}");
        }
    }

    #[test]
    fn integers_and_references_agree_with_std() {
        for t in [
            "0",
            "1",
            "-1",
            "+7",
            "9223372036854775807",
            "-9223372036854775808",
        ] {
            assert_eq!(
                int(t.as_bytes()),
                Some((t.parse().unwrap(), t.len())),
                "{t}"
            );
        }
        for t in [
            "",
            "-",
            "+",
            "9223372036854775808",
            "-9223372036854775809",
            "x",
        ] {
            assert_eq!(int(t.as_bytes()), None, "{t}");
        }
        assert_eq!(reference(b"3 "), Some(([3, 0, 0], [false, false], 1)));
        assert_eq!(reference(b"3/-1"), Some(([3, -1, 0], [true, false], 4)));
        assert_eq!(reference(b"3//2#"), Some(([3, 0, 2], [false, true], 4)));
        assert_eq!(reference(b"3/4/5"), Some(([3, 4, 5], [true, true], 5)));
        for t in ["3/", "3//", "3/4/", "/1", "3/4/5/6", "3x", "3/x"] {
            assert_eq!(reference(t.as_bytes()), None, "{t}");
        }
        assert_eq!(index(1, 1), Some(0));
        assert_eq!(index(-1, 3), Some(2));
        assert_eq!((index(0, 3), index(4, 3), index(-4, 3)), (None, None, None));
        assert_eq!(index(i64::MIN, 3), None);
    }
}
