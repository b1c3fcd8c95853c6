//! clap value parsers for the flags whose values have a structure of their own. Their errors
//! are this crate's [`Error`]: [`super::main`] prints them as it prints every other error.

use std::convert::Infallible;

use crate::gl::DeviceSelector;
use crate::scene::MAX_SIZE;
use crate::{Error, Result};

/// `--device`: every text names a device (`auto`, `software`, `hardware`, an index, else
/// a fragment of a name), so only running can tell whether one matches.
pub(crate) fn device(text: &str) -> Result<DeviceSelector, Infallible> {
    Ok(DeviceSelector::parse(text))
}

/// `--size`: `WIDTHxHEIGHT` such as `1024x768`, each in `1..=16384`.
pub(crate) fn size(s: &str) -> Result<(u32, u32)> {
    let bad = |why: &str| {
        Error::invalid(
            "size",
            format!("{why}: expected WIDTHxHEIGHT such as 1024x768, got {s:?}"),
        )
    };
    let (w, h) = s
        .trim()
        .split_once(['x', 'X'])
        .ok_or_else(|| bad("no `x` separator"))?;
    let parse = |part: &str, name: &str| -> Result<u32> {
        let part = part.trim();
        if part.is_empty() || !part.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad(&format!("the {name} is not a whole number")));
        }
        let v: u32 = part
            .parse()
            .map_err(|_| bad(&format!("the {name} is too large")))?;
        if v == 0 {
            return Err(bad(&format!("the {name} is 0")));
        }
        if v > MAX_SIZE {
            return Err(bad(&format!("the {name} exceeds {MAX_SIZE}")));
        }
        Ok(v)
    };
    Ok((parse(w, "width")?, parse(h, "height")?))
}

/// `--point-size`: a number of pixels in `1..=64` ([`crate::scene::PointSize`]).
pub(crate) fn point_size(text: &str) -> Result<f32> {
    use crate::scene::PointSize;
    let bad = |why: String| Error::invalid("--point-size", why);
    let v: f32 = text
        .trim()
        .parse()
        .map_err(|_| bad(format!("expected a number of pixels, got {text:?}")))?;
    if !(PointSize::MIN..=PointSize::MAX).contains(&v) {
        return Err(bad(format!(
            "must be a number of pixels in {}..={}, got {text}",
            PointSize::MIN,
            PointSize::MAX
        )));
    }
    Ok(v)
}

/// `--shininess`: the specular exponent, a finite number >= 0.
pub(crate) fn shininess(text: &str) -> Result<f32> {
    let bad = |why: String| Error::invalid("--shininess", why);
    let v: f32 = text
        .trim()
        .parse()
        .map_err(|_| bad(format!("expected a number, got {text:?}")))?;
    if !v.is_finite() || v < 0.0 {
        return Err(bad(format!("must be a finite number >= 0, got {text}")));
    }
    Ok(v)
}

/// `--up`: an axis, `+x`, `-x`, `+y`, `-y`, `+z` or `-z` (the sign may be left out for +).
pub(crate) fn up_axis(text: &str) -> Result<UpArg> {
    let t = text.trim().to_ascii_lowercase();
    if t == "auto" {
        return Ok(UpArg::Auto);
    }
    let (sign, axis) = match t.strip_prefix('-') {
        Some(rest) => (-1.0, rest),
        None => (1.0, t.strip_prefix('+').unwrap_or(&t)),
    };
    let mut v = [0.0; 3];
    let i = ["x", "y", "z"]
        .iter()
        .position(|a| *a == axis)
        .ok_or_else(|| {
            Error::invalid(
                "--up",
                format!("expected auto or an axis: +x, -x, +y, -y, +z or -z, got {text:?}"),
            )
        })?;
    v[i] = sign;
    Ok(UpArg::Axis(v))
}

/// `--up`: decided per model, or an axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum UpArg {
    /// `auto`: see `crate::scene::up`.
    Auto,
    /// `+x` ... `-z`.
    Axis([f32; 3]),
}

/// `--background`: `R,G,B`, each 0-255.
pub(crate) fn rgb(text: &str) -> Result<[u8; 3]> {
    let bad = || {
        Error::invalid(
            "--background",
            format!("expected R,G,B with 0-255 each, got {text:?}"),
        )
    };
    let parts: Vec<u8> = text
        .split(',')
        .map(|p| p.trim().parse().map_err(|_| bad()))
        .collect::<Result<_>>()?;
    parts.try_into().map_err(|_| bad())
}

/// `--shard`: `K/N` with 1 <= K <= N.
pub(crate) fn shard(text: &str) -> Result<crate::lab::batch::Shard> {
    crate::lab::batch::Shard::parse(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_cases() {
        assert_eq!(size("1024x768").unwrap(), (1024, 768));
        assert_eq!(size("1X1").unwrap(), (1, 1));
        assert_eq!(size(" 16384x16384 ").unwrap(), (16384, 16384));
        for bad in [
            "",
            "1024",
            "x768",
            "1024x",
            "0x768",
            "1024x0",
            "axb",
            "-1x5",
            "+1x5",
            "1.5x2",
            "16385x10",
            "99999999999x1",
            "1024x768x2",
            "10 x 10x",
        ] {
            let e = size(bad).expect_err(bad);
            let s = e.to_string();
            assert!(
                s.starts_with("size: ") && s.contains("WIDTHxHEIGHT") && !s.contains('\n'),
                "{bad}: {s}"
            );
        }
        assert!(
            size("0x768")
                .unwrap_err()
                .to_string()
                .contains("width is 0")
        );
    }

    #[test]
    fn rgb_cases() {
        assert_eq!(rgb("0,128,255").unwrap(), [0, 128, 255]);
        assert_eq!(rgb(" 1, 2 ,3 ").unwrap(), [1, 2, 3]);
        for bad in [
            "", "1,2", "1,2,3,4", "256,0,0", "-1,0,0", "a,b,c", "1.5,2,3",
        ] {
            let e = rgb(bad).expect_err(bad).to_string();
            assert!(
                e.starts_with("--background: ") && e.contains("R,G,B") && !e.contains('\n'),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn device_takes_any_text() {
        assert_eq!(device("").unwrap(), DeviceSelector::Auto);
        assert_eq!(device("hw").unwrap(), DeviceSelector::Hardware);
        assert_eq!(device(" 3 ").unwrap(), DeviceSelector::Index(3));
        assert_eq!(
            device("nvidia").unwrap(),
            DeviceSelector::Name("nvidia".into())
        );
    }
}
