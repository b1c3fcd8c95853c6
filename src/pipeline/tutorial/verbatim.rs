//! The tutorial's shaders as printed (`glsl/tutorial-verbatim/`), its corrections T0..T6 as
//! text edits, and the loop that compiles the printed program on the driver, maps each
//! error to the correction whose edit covers the line the driver names, applies it, and
//! compiles again until the program links (`blinn-phong tutorial verbatim`).

use std::sync::Arc;

use crate::gl::{Program, ShaderSource, Stage};

/// The vertex shader as printed: the tutorial's two code blocks, in order.
pub(crate) const VERT: &str = include_str!("../../../glsl/tutorial-verbatim/shader.vert");
/// The fragment shader as printed: the tutorial's two code blocks, in order.
pub(crate) const FRAG: &str = include_str!("../../../glsl/tutorial-verbatim/shader.frag");

/// What a correction does (the README's correction table says the same).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// The printed code does not compile without it.
    CompileError,
    /// The printed code compiles without it but does not compute what the text says.
    Meaning,
    /// The text, not the code, is wrong (the printed code has no such line).
    Text,
    /// A feature the tutorial does not have.
    Feature,
    /// The printed code departs from the text, and the project's shaders keep the code.
    Kept,
}

impl Kind {
    /// The kind in a few words.
    pub(crate) fn describe(self) -> &'static str {
        match self {
            Kind::CompileError => "fixes a compile error",
            Kind::Meaning => "fixes the meaning",
            Kind::Text => "corrects the text, not the code",
            Kind::Feature => "adds a feature",
            Kind::Kept => "kept as printed: the code departs from the text",
        }
    }
}

/// One correction of the tutorial's printed code.
#[derive(Debug)]
pub(crate) struct Correction {
    /// `T0` .. `T8`, as in the README and TUTORIAL.md.
    pub id: &'static str,
    /// What it does.
    pub kind: Kind,
    /// One line on what it corrects.
    pub summary: &'static str,
    /// The stage whose printed source it edits (`None`: no edit of the printed code).
    pub stage: Option<Stage>,
    /// Each edit: the printed text and its replacement, applied once each.
    pub edits: &'static [(&'static str, &'static str)],
}

/// The corrections, T0 to T8: every difference between the tutorial's text and its printed
/// code, and what the project's shaders (`glsl/tutorial/`) add. Numbered in the README's
/// order; `tutorial verbatim` applies them in the order the driver reports the errors.
pub(crate) const CORRECTIONS: &[Correction] = &[
    Correction {
        id: "T0",
        kind: Kind::CompileError,
        summary: "the stray, duplicated `out vec2 o_texcoords,` line is removed",
        stage: Some(Stage::Vertex),
        edits: &[("\nout vec2 o_texcoords,\n", "\n")],
    },
    Correction {
        id: "T1",
        kind: Kind::CompileError,
        summary: "`specularLighting` gets its `return`; the garbled second form \
                  (`pow(dot(N, L), u_specular shininess)`) is removed",
        stage: Some(Stage::Fragment),
        edits: &[(
            "    }\n}\n\n        specularTerm = pow(dot(N, L), u_specular shininess);\n    }\n    return",
            "    }\n    return",
        )],
    },
    Correction {
        id: "T2",
        kind: Kind::Meaning,
        summary: "`pow(dot(N, H), shininess)` clamps its base to [0, 1], as the text's \
                  equation says (GLSL's pow is undefined for a negative base)",
        stage: Some(Stage::Fragment),
        edits: &[(
            "pow(dot(N, H), u_matShininess)",
            "pow(clamp(dot(N, H), 0, 1), u_matShininess)",
        )],
    },
    Correction {
        id: "T3",
        kind: Kind::Text,
        summary: "the text's `R = reflect(L, N)` is `reflect(-L, N)` in GLSL (reflect takes \
                  the incident direction); the printed code has no Phong reflection, the \
                  project's branch is new code written from the text's equation",
        stage: None,
        edits: &[],
    },
    Correction {
        id: "T4",
        kind: Kind::Feature,
        summary: "a directional light (LIGHT_DIRECTIONAL) passes the direction to the light \
                  in u_lightPosition; the tutorial has point lights only",
        stage: None,
        edits: &[],
    },
    Correction {
        id: "T5",
        kind: Kind::CompileError,
        summary: "`layout(location = 0) uniform sampler2D` needs GLSL 4.30 or \
                  ARB_explicit_uniform_location: a plain uniform bound to unit 0",
        stage: Some(Stage::Fragment),
        edits: &[(
            "layout(location = 0) uniform sampler2D",
            "uniform sampler2D",
        )],
    },
    Correction {
        id: "T6",
        kind: Kind::CompileError,
        summary: "`float Iamb = ambientLighting();` (and Idif, Ispe) assign a vec3 to a \
                  float: they are vec3",
        stage: Some(Stage::Fragment),
        edits: &[
            ("float Iamb =", "vec3 Iamb ="),
            ("float Idif =", "vec3 Idif ="),
            ("float Ispe =", "vec3 Ispe ="),
        ],
    },
    Correction {
        id: "T7",
        kind: Kind::Feature,
        summary: "a mesh's vertex colours (USE_VERTEX_COLOR) replace the material's ambient \
                  and diffuse reflectance, as GL_COLOR_MATERIAL does; the tutorial has none",
        stage: None,
        edits: &[],
    },
    Correction {
        id: "T8",
        kind: Kind::Kept,
        summary: "`diffuseColor * (Iamb + Idif + Ispe)` multiplies the specular term by the \
                  diffuse texture too, where the text's C_final = K_amb M_amb I_amb + K_dif \
                  M_dif I_dif + K_spec M_spec I_spec has no texture; glsl/tutorial/ keeps \
                  the code's (glsl/corrected/ adds the specular term after the texture)",
        stage: None,
        edits: &[],
    },
];

/// Why the corrections come in the order they do (printed by `tutorial verbatim`).
pub(crate) const ORDER: &str = "\
The driver compiles the vertex shader, then the fragment shader, and stops at the first \
that fails. A syntax error stops its parser, so a compile reports only the first one; the \
errors of meaning (types, a layout qualifier) come only once the whole shader parses, all \
together. Each compile below answers the first error the driver names with the correction \
whose edit covers that line (or the nearest one before it: a parser gives up after the \
mistake), so the corrections come in the order the driver finds the errors: T0 (vertex), \
T1 (the fragment shader's syntax), then T5 and T6 (its meaning, T5's line 11 first). T2 \
compiles either way and is applied once the program links; T3, T4, T7 and T8 change no \
line of the printed code. Each error is given on the line of the printed file, and on the \
driver's line when an earlier correction moved it.";

/// Where the corrected shaders are (printed by `tutorial verbatim`).
pub(crate) const FIXED_FILES: &str = "\
The corrected shaders the project renders with are glsl/tutorial/: shader.vert and \
shader.frag (the printed shaders with T0..T6, and the defines for the other shading and \
reflection models), lighting.glsl (the lighting functions, shared by every stage) and \
shader.geom (flat shading's second method). The diff below is from the printed shaders to \
the printed shaders with T0, T1, T2, T5 and T6 applied.";

/// The correction with this id.
#[cfg(test)]
pub(crate) fn correction(id: &str) -> Option<&'static Correction> {
    CORRECTIONS.iter().find(|c| c.id == id)
}

impl Correction {
    /// The 1-based lines of `source` its edits cover, or `None` once they are applied
    /// (or when it edits no code).
    fn lines(&self, source: &str) -> Option<(usize, usize)> {
        let mut span: Option<(usize, usize)> = None;
        for (find, _) in self.edits {
            let at = source.find(find)?;
            // An edit starting with a newline covers the line after it.
            let skip = find.len() - find.trim_start_matches('\n').len();
            let first = source[..at + skip].matches('\n').count() + 1;
            let last = first + find.trim_matches('\n').matches('\n').count();
            span = Some(span.map_or((first, last), |(a, b)| (a.min(first), b.max(last))));
        }
        span
    }

    /// `source` with every edit applied once.
    fn apply(&self, source: &str) -> String {
        let mut s = source.to_owned();
        for (find, replace) in self.edits {
            s = s.replacen(find, replace, 1);
        }
        s
    }
}

/// A driver's log line split at its location: the location as written (Mesa's
/// `0:LINE(COL)`, NVIDIA's `0(LINE)`), its 1-based line, and the message after it.
pub(crate) fn location(line: &str) -> Option<(&str, usize, &str)> {
    let t = line.trim_start();
    let rest = t.strip_prefix('0')?;
    let (mesa, rest) = match rest.strip_prefix(':') {
        Some(r) => (true, r),
        None => (false, rest.strip_prefix('(')?),
    };
    let digits = rest.chars().take_while(char::is_ascii_digit).count();
    let number = rest[..digits].parse().ok()?;
    let mut after = &rest[digits..];
    if mesa {
        // `(COL)`
        if let Some(r) = after.strip_prefix('(') {
            after = r.split_once(')').map_or(r, |(_, r)| r);
        }
    } else {
        after = after.strip_prefix(')').unwrap_or(after);
    }
    let end = t.len() - after.len();
    let message = after.trim_start().trim_start_matches(':').trim_start();
    Some((&t[..end], number, message))
}

/// The 1-based source line of each error in a driver's info log: Mesa's `0:LINE(COL):`,
/// NVIDIA's `0(LINE) :`.
pub(crate) fn error_lines(log: &str) -> Vec<usize> {
    log.lines()
        .filter(|l| l.to_ascii_lowercase().contains("error"))
        .filter_map(|l| location(l).map(|(_, n, _)| n))
        .collect()
}

/// The 1-based line of `printed` that line `line` of `current` (the printed text after
/// some corrections) comes from: the same line where it is unchanged, else the printed
/// line the edit replaced (or, for an inserted line, the printed line after it).
pub(crate) fn printed_line(printed: &str, current: &str, line: usize) -> usize {
    let a: Vec<&str> = printed.lines().collect();
    let b: Vec<&str> = current.lines().collect();
    let ops = edit_script(&a, &b);
    let at = line.saturating_sub(1);
    let mut last_removed = None;
    for &(op, ia, ib) in &ops {
        match op {
            ' ' if ib == at => return ia + 1,
            ' ' => last_removed = None,
            '-' => last_removed = Some(ia),
            _ if ib == at => return last_removed.unwrap_or(ia) + 1,
            _ => {}
        }
    }
    // Past the end (a driver's line after the last one).
    line + a.len().saturating_sub(b.len())
}

/// The correction that answers an error at `line` of `stage`'s `source`: among the
/// corrections not yet applied to it, the one whose edit covers the line, else the
/// nearest one before it (a syntax error is reported where the parser gives up).
fn answering(stage: Stage, source: &str, line: usize) -> Option<&'static Correction> {
    let spans = CORRECTIONS
        .iter()
        .filter(|c| c.stage == Some(stage) && c.kind == Kind::CompileError)
        .filter_map(|c| c.lines(source).map(|s| (c, s)));
    let covering = spans.clone().find(|(_, (a, b))| (*a..=*b).contains(&line));
    covering
        .or_else(|| {
            spans
                .filter(|(_, (a, _))| *a <= line)
                .max_by_key(|(_, (a, _))| *a)
        })
        .map(|(c, _)| c)
}

/// One compile of the program and what was done about it.
#[derive(Debug)]
pub(crate) struct Attempt {
    /// The stage that failed (`None`: the link failed, or it linked).
    pub stage: Option<Stage>,
    /// The driver's info log (empty when it linked).
    pub log: String,
    /// The failing stage's source as compiled (the printed one after the corrections
    /// before it; empty when it linked), to which the log's line numbers refer.
    pub compiled: String,
    /// The correction applied in answer (`None` when it linked or nothing answers).
    pub applied: Option<&'static Correction>,
}

/// What compiling the printed shaders and correcting them gave.
#[derive(Debug)]
pub(crate) struct Outcome {
    /// Every compile, in order: each failure with the correction applied in answer, then
    /// the one that linked (if one did).
    pub attempts: Vec<Attempt>,
    /// Whether the corrected program linked.
    pub linked: bool,
    /// The corrections of the meaning applied after it linked (then linked again).
    pub meaning: Vec<&'static Correction>,
    /// The corrected vertex and fragment shaders.
    pub vert: String,
    /// See `vert`.
    pub frag: String,
}

fn compile(gl: &Arc<glow::Context>, vert: &str, frag: &str) -> Result<(), (Option<Stage>, String)> {
    let sources = [
        (Stage::Vertex, "glsl/tutorial-verbatim/shader.vert", vert),
        (Stage::Fragment, "glsl/tutorial-verbatim/shader.frag", frag),
    ]
    .map(|(stage, file, source)| ShaderSource {
        stage,
        file: file.to_owned(),
        source: source.to_owned(),
    });
    Program::new(gl, &sources)
        .map(drop)
        .map_err(|e| (e.stage, e.log))
}

/// Compiles the printed shaders on `gl`'s driver and, after each failure, applies the
/// correction that answers the first error the driver names, until the program links
/// (at most once per correction); then applies the corrections of the meaning and links
/// again.
pub(crate) fn correct(gl: &Arc<glow::Context>) -> Outcome {
    let (mut vert, mut frag) = (VERT.to_owned(), FRAG.to_owned());
    let mut attempts = Vec::new();
    let mut linked = false;
    for _ in 0..=CORRECTIONS.len() {
        match compile(gl, &vert, &frag) {
            Ok(()) => {
                attempts.push(Attempt {
                    stage: None,
                    log: String::new(),
                    compiled: String::new(),
                    applied: None,
                });
                linked = true;
                break;
            }
            Err((stage, log)) => {
                let source = match stage {
                    Some(Stage::Vertex) => Some(&mut vert),
                    Some(Stage::Fragment) => Some(&mut frag),
                    _ => None,
                };
                let compiled = source.as_deref().cloned().unwrap_or_default();
                let applied = stage.zip(source).and_then(|(stage, source)| {
                    let c = error_lines(&log)
                        .into_iter()
                        .find_map(|line| answering(stage, source, line))?;
                    *source = c.apply(source);
                    Some(c)
                });
                let stop = applied.is_none();
                attempts.push(Attempt {
                    stage,
                    log,
                    compiled,
                    applied,
                });
                if stop {
                    break;
                }
            }
        }
    }
    let mut meaning = Vec::new();
    if linked {
        for c in CORRECTIONS.iter().filter(|c| c.kind == Kind::Meaning) {
            let source = match c.stage {
                Some(Stage::Vertex) => &mut vert,
                _ => &mut frag,
            };
            if c.lines(source).is_some() {
                *source = c.apply(source);
                meaning.push(c);
            }
        }
        linked = compile(gl, &vert, &frag).is_ok();
    }
    Outcome {
        attempts,
        linked,
        meaning,
        vert,
        frag,
    }
}

/// A unified diff (3 lines of context) from `old` to `new`, headed `--- a/NAME` and
/// `+++ b/NAME`; empty when they are equal.
pub(crate) fn unified_diff(name: &str, old: &str, new: &str) -> String {
    let a: Vec<&str> = old.lines().collect();
    let b: Vec<&str> = new.lines().collect();
    let ops = edit_script(&a, &b);
    let changed: Vec<usize> = (0..ops.len()).filter(|&k| ops[k].0 != ' ').collect();
    hunks(name, &a, &b, &ops, &changed)
}

/// The edit script from `a` to `b` by their longest common subsequence: (' ' | '-' | '+',
/// line in a, line in b).
fn edit_script(a: &[&str], b: &[&str]) -> Vec<(char, usize, usize)> {
    // Longest common subsequence table, from the ends.
    let mut lcs = vec![vec![0u32; b.len() + 1]; a.len() + 1];
    for i in (0..a.len()).rev() {
        for j in (0..b.len()).rev() {
            lcs[i][j] = if a[i] == b[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let (mut i, mut j, mut ops) = (0, 0, Vec::new());
    while i < a.len() || j < b.len() {
        if i < a.len() && j < b.len() && a[i] == b[j] {
            ops.push((' ', i, j));
            i += 1;
            j += 1;
        } else if i < a.len() && (j == b.len() || lcs[i + 1][j] >= lcs[i][j + 1]) {
            ops.push(('-', i, j));
            i += 1;
        } else {
            ops.push(('+', i, j));
            j += 1;
        }
    }
    ops
}

/// The hunks of [`unified_diff`], headed by the file names.
fn hunks(
    name: &str,
    a: &[&str],
    b: &[&str],
    ops: &[(char, usize, usize)],
    changed: &[usize],
) -> String {
    if changed.is_empty() {
        return String::new();
    }
    let mut out = format!("--- a/{name}\n+++ b/{name}\n");
    let mut k = 0;
    while k < changed.len() {
        let start = changed[k].saturating_sub(3);
        let mut end = changed[k];
        while k < changed.len() && changed[k] <= end + 7 {
            end = changed[k];
            k += 1;
        }
        let end = (end + 4).min(ops.len());
        let hunk = &ops[start..end];
        let (a0, b0) = (hunk[0].1, hunk[0].2);
        let a_len = hunk.iter().filter(|o| o.0 != '+').count();
        let b_len = hunk.iter().filter(|o| o.0 != '-').count();
        out += &format!("@@ -{},{a_len} +{},{b_len} @@\n", a0 + 1, b0 + 1);
        for &(op, ia, ib) in hunk {
            let line = if op == '+' { b[ib] } else { a[ia] };
            out += &format!("{op}{line}\n");
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_lines_of_mesa_and_nvidia_logs() {
        let log = "0:27(1): error: syntax error, unexpected VOID\n0:3(2): warning: x\n\
                   0(12) : error C0000: syntax error";
        assert_eq!(error_lines(log), vec![27, 12]);
    }

    #[test]
    fn locations_of_mesa_and_nvidia_lines() {
        assert_eq!(
            location("0:69(2): error: initializer"),
            Some(("0:69(2)", 69, "error: initializer"))
        );
        assert_eq!(
            location("0(12) : error C0000: syntax error"),
            Some(("0(12)", 12, "error C0000: syntax error"))
        );
        assert_eq!(location("warning: x"), None);
    }

    #[test]
    fn printed_lines_of_a_corrected_text() {
        let printed = "a\nb\nx\ny\nc\nd\n";
        // x and y removed, c changed: current line 3 (C) is printed line 5 (c).
        let current = "a\nb\nC\nd\n";
        assert_eq!(printed_line(printed, current, 1), 1);
        assert_eq!(printed_line(printed, current, 3), 5);
        assert_eq!(printed_line(printed, current, 4), 6);
        // T1 removes four lines before `float Iamb`: the driver's 69 is the print's 73.
        let t1 = correction("T1").unwrap();
        let after = t1.apply(FRAG);
        let iamb = |s: &str| s.lines().position(|l| l.contains("float Iamb")).unwrap() + 1;
        assert_eq!((iamb(FRAG), iamb(&after)), (73, 69));
        assert_eq!(printed_line(FRAG, &after, 69), 73);
    }

    #[test]
    fn every_edit_is_in_the_printed_source_once() {
        for c in CORRECTIONS {
            let source = match c.stage {
                Some(Stage::Vertex) => VERT,
                Some(_) => FRAG,
                None => continue,
            };
            for (find, _) in c.edits {
                assert_eq!(source.matches(find).count(), 1, "{}: {find:?}", c.id);
            }
        }
    }

    #[test]
    fn a_syntax_error_after_an_edit_maps_to_it() {
        // T0's stray line is line 24 of the printed vertex shader; the parser gives up at
        // `void main` four lines later.
        let c = answering(Stage::Vertex, VERT, 28).unwrap();
        assert_eq!(c.id, "T0");
        assert_eq!(correction("T0").unwrap().lines(VERT), Some((24, 24)));
        assert!(answering(Stage::Vertex, VERT, 3).is_none());
    }

    #[test]
    fn unified_diff_of_one_changed_line() {
        let old = "a\nb\nc\nd\ne\nf\ng\nh\n";
        let new = "a\nb\nc\nd\nE\nf\ng\nh\n";
        let d = unified_diff("x", old, new);
        assert_eq!(
            d,
            "--- a/x\n+++ b/x\n@@ -2,7 +2,7 @@\n b\n c\n d\n-e\n+E\n f\n g\n h\n"
        );
        assert_eq!(unified_diff("x", old, old), "");
    }
}
