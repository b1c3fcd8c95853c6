//! OBJ text formatted by hand, not through `format!`: unsigned integers, fixed 6-decimal
//! floats, a `tag x y z` line and an `f a/a/a b/b/b c/c/c` face, appended to a byte buffer.

/// Appends `n` in decimal.
fn push_uint(out: &mut Vec<u8>, mut n: u64) {
    let mut buf = [0u8; 20];
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend_from_slice(&buf[i..]);
}

/// Appends `v` with 6 decimals (`-0.707107`, `1.000000`); `v` is finite.
fn push_fixed(out: &mut Vec<u8>, v: f32) {
    let scaled = (f64::from(v) * 1e6).round() as i64;
    if scaled < 0 {
        out.push(b'-');
    }
    let a = scaled.unsigned_abs();
    push_uint(out, a / 1_000_000);
    out.push(b'.');
    let mut frac = a % 1_000_000;
    let mut digits = [b'0'; 6];
    for d in digits.iter_mut().rev() {
        *d = b'0' + (frac % 10) as u8;
        frac /= 10;
    }
    out.extend_from_slice(&digits);
}

/// Appends `tag x y z...\n`.
pub(super) fn push_line(out: &mut Vec<u8>, tag: &[u8], values: &[f32]) {
    out.extend_from_slice(tag);
    for &v in values {
        out.push(b' ');
        push_fixed(out, v);
    }
    out.push(b'\n');
}

/// Appends `f a/a/a b/b/b c/c/c\n` (0-based indices given, 1-based written).
pub(super) fn push_face(out: &mut Vec<u8>, t: [u32; 3]) {
    out.push(b'f');
    for i in t {
        let i = u64::from(i) + 1;
        for k in 0..3 {
            out.push(if k == 0 { b' ' } else { b'/' });
            push_uint(out, i);
        }
    }
    out.push(b'\n');
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_formatted_as_format_does() {
        for v in [
            0.0f32,
            -0.0,
            1.0,
            -1.0,
            0.5,
            -0.707_106_77,
            123.456_79,
            1e-7,
            -3e-7,
        ] {
            let mut out = Vec::new();
            push_fixed(&mut out, v);
            let expected = format!("{:.6}", f64::from(v));
            let expected = if expected == "-0.000000" {
                "0.000000".to_owned()
            } else {
                expected
            };
            assert_eq!(String::from_utf8(out).unwrap(), expected, "{v}");
        }
        let mut out = Vec::new();
        push_face(&mut out, [0, 9, 1_000_000]);
        assert_eq!(out, b"f 1/1/1 10/10/10 1000001/1000001/1000001\n");
    }
}
