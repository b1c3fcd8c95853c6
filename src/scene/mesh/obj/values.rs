//! The numbers of an OBJ statement: a line split into its keyword and the rest, the
//! rest's numbers (leniently for `v`, `vt`, `vn`: an exponent's sign before the `e` is
//! read with a warning; strictly for MTL values), and the `v`, `vt` and `vn` values made
//! from them. Both parsers and the MTL reader use these.

use glam::{DVec3, Vec2, Vec3};

/// A line without its comment, split into its keyword and the (trimmed) rest.
pub(super) fn statement(raw: &str) -> (&str, &str) {
    let line = raw.split('#').next().unwrap_or("").trim();
    match line.split_once(char::is_whitespace) {
        Some((kw, rest)) => (kw, rest.trim()),
        None => (line, ""),
    }
}

/// `t` when it writes its exponent's sign before the `e` (`3.1+e2`, `2-E5`, as some
/// exporters do): read as `3.1e+2` (what assimp reads), `None` for anything else.
fn sign_before_exponent<F: std::str::FromStr>(t: &str) -> Option<F> {
    let at = t.char_indices().skip(1).find_map(|(i, c)| {
        (matches!(c, '+' | '-') && matches!(t.as_bytes().get(i + 1), Some(b'e' | b'E')))
            .then_some(i)
    })?;
    let (mantissa, sign, digits) = (&t[..at], &t[at..=at], &t[at + 2..]);
    let plain = !mantissa.contains(['e', 'E']) && mantissa.parse::<F>().is_ok();
    let exponent = !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit());
    (plain && exponent)
        .then(|| format!("{mantissa}e{sign}{digits}").parse().ok())
        .flatten()
}

/// Parses whitespace-separated `F`s that pass `finite`. With `lenient`, a number that
/// writes its exponent's sign before the `e` is read (see [`sign_before_exponent`]) and
/// the first such token is left in `quirk`.
fn read_numbers<F: std::str::FromStr + Copy>(
    rest: &str,
    what: &str,
    finite: fn(F) -> bool,
    lenient: Option<&mut Option<String>>,
) -> std::result::Result<Vec<F>, String> {
    let mut quirk = lenient;
    rest.split_whitespace()
        .map(|t| {
            let x = match t.parse::<F>() {
                Ok(x) => x,
                Err(_) => match (&mut quirk, sign_before_exponent::<F>(t)) {
                    (Some(q), Some(x)) => {
                        q.get_or_insert_with(|| format!("{t:?}"));
                        x
                    }
                    _ => return Err(format!("{what} {t:?} is not a number")),
                },
            };
            if finite(x) {
                Ok(x)
            } else {
                Err(format!("{what} {t:?} is not finite"))
            }
        })
        .collect()
}

/// Parses whitespace-separated finite `f32`s (MTL values: strict).
pub(super) fn numbers(rest: &str, what: &str) -> std::result::Result<Vec<f32>, String> {
    read_numbers(rest, what, f32::is_finite, None)
}

/// `v x y z [w | r g b]` from its numbers (parsed in f64): the position divided by `w`,
/// and the colour.
pub(super) fn vertex_values(vals: &[f64]) -> std::result::Result<(DVec3, Option<Vec3>), String> {
    let p = DVec3::new(
        *vals.first().unwrap_or(&0.0),
        *vals.get(1).unwrap_or(&0.0),
        *vals.get(2).unwrap_or(&0.0),
    );
    let (p, color) = match vals.len() {
        3 => (p, None),
        6 => (p, Some(DVec3::new(vals[3], vals[4], vals[5]).as_vec3())),
        4 if vals[3] != 0.0 => (p / vals[3], None),
        4 => return Err("vertex w is zero".into()),
        k => {
            return Err(format!(
                "a vertex needs x y z, optionally followed by w or by r g b \
                 ({k} numbers given)"
            ));
        }
    };
    if !p.as_vec3().is_finite() {
        return Err("vertex x/w, y/w, z/w is not finite".into());
    }
    if let Some(c) = color
        && c.min_element() < 0.0
    {
        return Err(format!("vertex colour {c} is negative"));
    }
    Ok((p, color))
}

/// `vt u [v [w]]` from its numbers (`v` is 0 when absent).
pub(super) fn texcoord_values(vals: &[f32]) -> std::result::Result<Vec2, String> {
    if !(1..=3).contains(&vals.len()) {
        return Err(format!(
            "a texcoord needs u [v [w]] ({} numbers given)",
            vals.len()
        ));
    }
    Ok(Vec2::new(vals[0], vals.get(1).copied().unwrap_or(0.0)))
}

/// `vn x y z` from its numbers.
pub(super) fn normal_values(vals: &[f32]) -> std::result::Result<Vec3, String> {
    let [x, y, z] = vals[..] else {
        return Err(format!(
            "a normal needs x y z ({} numbers given)",
            vals.len()
        ));
    };
    Ok(Vec3::new(x, y, z))
}

/// Which of `v`, `vt`, `vn` a statement defines.
#[derive(Clone, Copy)]
pub(super) enum Attribute {
    Position,
    Texcoord,
    Normal,
}

/// A `v`/`vt`/`vn` statement's value, read from its `rest` by the `str` path.
pub(super) enum Value {
    Position(DVec3, Option<Vec3>),
    Texcoord(Vec2),
    Normal(Vec3),
}

/// Reads the `v`, `vt` or `vn` statement `rest`; `quirk` gets the first number written
/// with its exponent's sign before the `e`.
pub(super) fn attribute(
    what: Attribute,
    rest: &str,
    quirk: &mut Option<String>,
) -> std::result::Result<Value, String> {
    let finite32 = f32::is_finite;
    Ok(match what {
        Attribute::Position => {
            let finite = |x: f64| (x as f32).is_finite();
            let vals = read_numbers(rest, "vertex coordinate", finite, Some(quirk))?;
            let (p, c) = vertex_values(&vals)?;
            Value::Position(p, c)
        }
        Attribute::Texcoord => {
            let vals = read_numbers(rest, "texcoord", finite32, Some(quirk))?;
            Value::Texcoord(texcoord_values(&vals)?)
        }
        Attribute::Normal => {
            let vals = read_numbers(rest, "normal component", finite32, Some(quirk))?;
            Value::Normal(normal_values(&vals)?)
        }
    })
}
