//! The tutorial's shaders as printed fail on the driver with the errors the README lists,
//! and the corrections, applied one at a time in answer to the driver's errors, make them
//! link.

use crate::gl::{HeadlessContext, Stage};
use crate::pipeline::tutorial::verbatim::{self, Kind, correction, error_lines};
use crate::tests::common;

fn context() -> HeadlessContext {
    HeadlessContext::new(&common::device()).unwrap_or_else(|e| {
        panic!("no EGL OpenGL 3.3 context ({e}); this test needs EGL and does not skip")
    })
}

#[test]
fn the_printed_shaders_fail_and_the_corrections_answer_each_error_until_they_link() {
    let ctx = context();
    let o = verbatim::correct(ctx.gl());
    let applied: Vec<&str> = o
        .attempts
        .iter()
        .filter_map(|a| a.applied.map(|c| c.id))
        .collect();
    assert_eq!(applied, ["T0", "T1", "T5", "T6"], "{:#?}", o.attempts);
    for id in &applied {
        assert_eq!(correction(id).unwrap().kind, Kind::CompileError);
    }
    assert!(o.linked);
    let stages: Vec<Option<Stage>> = o.attempts.iter().map(|a| a.stage).collect();
    assert_eq!(
        stages,
        [
            Some(Stage::Vertex),
            Some(Stage::Fragment),
            Some(Stage::Fragment),
            Some(Stage::Fragment),
            None
        ]
    );
    assert!(o.attempts[4].log.is_empty());
    // The meaning correction is applied after the link, and links too.
    let meaning: Vec<&str> = o.meaning.iter().map(|c| c.id).collect();
    assert_eq!(meaning, ["T2"]);
    assert!(
        o.frag
            .contains("pow(clamp(dot(N, H), 0, 1), u_matShininess)")
    );
    assert!(!o.frag.contains("u_specular shininess") && !o.vert.contains("o_texcoords,"));
    // The lines of the printed source the driver names: the stray line's parse error
    // where `void main` starts (line 28), the garbled second form (60), the explicit
    // uniform location (11) and the three float declarations (69..71, after T1 removed
    // four lines).
    let lines: Vec<Vec<usize>> = o.attempts.iter().map(|a| error_lines(&a.log)).collect();
    assert_eq!(lines[0], [28]);
    assert_eq!(lines[1], [60]);
    assert_eq!(lines[2], [11, 69, 70, 71]);
    assert_eq!(lines[3], [69, 70, 71]);
    if ctx.info().renderer.contains("llvmpipe") {
        let log = |i: usize| o.attempts[i].log.as_str();
        assert!(
            log(0).contains("syntax error, unexpected VOID_TOK"),
            "{}",
            log(0)
        );
        assert!(
            log(1).contains("syntax error, unexpected NEW_IDENTIFIER"),
            "{}",
            log(1)
        );
        assert!(
            log(2).contains("uniform explicit location requires"),
            "{}",
            log(2)
        );
        assert!(
            log(3)
                .contains("initializer of type vec3 cannot be assigned to variable of type float"),
            "{}",
            log(3)
        );
    }
}
