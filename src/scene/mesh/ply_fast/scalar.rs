//! The PLY scalar types as the fast path reads them: each type's size, its value read
//! from binary data (either byte order), and a token of ASCII data checked against
//! `ply-rs-bw`'s number grammar and parsed as Rust's `FromStr` parses it (with an exact
//! shortcut for short decimals).

use ply_rs_bw::ply::ScalarType;

/// A scalar type of the file.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Ty {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Ty {
    pub(super) fn of(s: &ScalarType) -> Ty {
        match s {
            ScalarType::Char => Ty::I8,
            ScalarType::UChar => Ty::U8,
            ScalarType::Short => Ty::I16,
            ScalarType::UShort => Ty::U16,
            ScalarType::Int => Ty::I32,
            ScalarType::UInt => Ty::U32,
            ScalarType::Float => Ty::F32,
            ScalarType::Double => Ty::F64,
        }
    }

    pub(super) fn size(self) -> usize {
        match self {
            Ty::I8 | Ty::U8 => 1,
            Ty::I16 | Ty::U16 => 2,
            Ty::I32 | Ty::U32 | Ty::F32 => 4,
            Ty::F64 => 8,
        }
    }

    pub(super) fn is_int(self) -> bool {
        !matches!(self, Ty::F32 | Ty::F64)
    }

    /// The value at the start of `b` (at least `size` bytes), as f64 (exact for every type).
    #[inline(always)]
    pub(super) fn read(self, b: &[u8], big: bool) -> f64 {
        macro_rules! get {
            ($t:ty, $n:expr) => {{
                let a: [u8; $n] = b[..$n].try_into().expect("size checked");
                if big {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }
            }};
        }
        match self {
            Ty::I8 => f64::from(b[0] as i8),
            Ty::U8 => f64::from(b[0]),
            Ty::I16 => f64::from(get!(i16, 2)),
            Ty::U16 => f64::from(get!(u16, 2)),
            Ty::I32 => f64::from(get!(i32, 4)),
            Ty::U32 => f64::from(get!(u32, 4)),
            Ty::F32 => f64::from(get!(f32, 4)),
            Ty::F64 => get!(f64, 8),
        }
    }

    /// An integer value at the start of `b`, as i64 (`self` is an integer type).
    #[inline(always)]
    pub(super) fn read_int(self, b: &[u8], big: bool) -> i64 {
        self.read(b, big) as i64
    }

    /// The token `t` (already checked to be a PLY number) as this type, parsed as Rust's
    /// `FromStr` does (what `ply-rs-bw` uses); `None` where that fails.
    pub(super) fn parse(self, t: &[u8]) -> Option<f64> {
        let s = std::str::from_utf8(t).ok()?;
        Some(match self {
            Ty::I8 => s.parse::<i8>().ok()?.into(),
            Ty::U8 => s.parse::<u8>().ok()?.into(),
            Ty::I16 => s.parse::<i16>().ok()?.into(),
            Ty::U16 => s.parse::<u16>().ok()?.into(),
            Ty::I32 => s.parse::<i32>().ok()?.into(),
            Ty::U32 => s.parse::<u32>().ok()?.into(),
            Ty::F32 => parse_f32(t)
                .map_or_else(|| s.parse::<f32>().ok(), Some)?
                .into(),
            Ty::F64 => s.parse::<f64>().ok()?,
        })
    }
}

/// A decimal token of at most 7 significant digits and a small exponent, exactly (both
/// operands are exact f32s, so the one division or multiplication rounds correctly, as
/// `str::parse` does); `None` for anything else.
fn parse_f32(t: &[u8]) -> Option<f32> {
    let (neg, rest) = match t.first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let mut m: u32 = 0;
    let mut digits = 0;
    let mut scale = 0i32;
    let mut seen_dot = false;
    for &c in rest {
        match c {
            b'0'..=b'9' => {
                if m == 0 && c == b'0' {
                    // Leading zeros do not count as significant digits.
                } else {
                    digits += 1;
                }
                m = m.checked_mul(10)?.checked_add(u32::from(c - b'0'))?;
                if seen_dot {
                    scale -= 1;
                }
            }
            b'.' if !seen_dot => seen_dot = true,
            _ => return None,
        }
    }
    if digits > 7 || m >= 1 << 24 || scale < -10 {
        return None;
    }
    const POW: [f32; 11] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];
    let v = m as f32 / POW[(-scale) as usize];
    Some(if neg { -v } else { v })
}

/// Whether `t` is a number as `ply-rs-bw`'s data grammar has it:
/// `[-+]?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?`.
pub(super) fn is_number(t: &[u8]) -> bool {
    let mut i = 0;
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < t.len() && t[*i].is_ascii_digit() {
            *i += 1;
        }
        *i > s
    };
    if matches!(t.first(), Some(b'-' | b'+')) {
        i += 1;
    }
    if !digits(&mut i) {
        return false;
    }
    if t.get(i) == Some(&b'.') {
        i += 1;
        if !digits(&mut i) {
            return false;
        }
    }
    if matches!(t.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(t.get(i), Some(b'-' | b'+')) {
            i += 1;
        }
        if !digits(&mut i) {
            return false;
        }
    }
    i == t.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn numbers_parse_as_rust_parses_them() {
        for t in [
            "0",
            "-0",
            "1",
            "0.5",
            "-12.25",
            "3.1415927",
            "16777215",
            "16777217",
            "0.1",
            "1e5",
            "2.5E-3",
            "+7",
            "0.0000001",
            "123456.7",
            "9999999.9",
        ] {
            let b = t.as_bytes();
            assert!(is_number(b), "{t}");
            assert_eq!(
                Ty::F32.parse(b),
                Some(f64::from(t.parse::<f32>().unwrap())),
                "{t}"
            );
            assert_eq!(Ty::F64.parse(b), Some(t.parse::<f64>().unwrap()), "{t}");
        }
        for t in [
            ".5", "5.", "1e", "--1", "1.2.3", "nan", "inf", "0x10", "1,5", "",
        ] {
            assert!(!is_number(t.as_bytes()), "{t}");
        }
        assert_eq!(Ty::U8.parse(b"256"), None);
        assert_eq!(Ty::U8.parse(b"-1"), None);
        assert_eq!(Ty::I32.parse(b"1.5"), None);
        assert_eq!(Ty::I8.parse(b"-128"), Some(-128.0));
    }
}
