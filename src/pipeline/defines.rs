//! Typed shader defines (in the spirit of bevy's `ShaderDefVal`), turned into `#define`
//! lines here and nowhere else.

use std::fmt;

/// One define of a variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Define {
    /// `#define NAME` when true; nothing when false.
    Bool(&'static str, bool),
    /// `#define NAME value`.
    Int(&'static str, u32),
}

impl Define {
    /// Whether the define gives a line.
    pub(crate) fn is_defined(&self) -> bool {
        !matches!(self, Define::Bool(_, false))
    }
}

impl fmt::Display for Define {
    /// The text after `#define ` (empty for a false [`Define::Bool`]).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Define::Bool(name, true) => f.write_str(name),
            Define::Bool(_, false) => Ok(()),
            Define::Int(name, value) => write!(f, "{name} {value}"),
        }
    }
}

/// The `#version 330 core` line and one `#define` line per defined entry, in order.
pub(crate) fn header(defines: &[Define]) -> String {
    let mut out = String::from("#version 330 core\n");
    for d in defines.iter().filter(|d| d.is_defined()) {
        out += &format!("#define {d}\n");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_lines() {
        let h = header(&[
            Define::Bool("A", true),
            Define::Bool("B", false),
            Define::Int("LIGHT_COUNT", 8),
        ]);
        assert_eq!(h, "#version 330 core\n#define A\n#define LIGHT_COUNT 8\n");
    }
}
