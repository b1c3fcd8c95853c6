//! The shader sets' uniform tables against the compiled programs: every variant builds
//! with exactly the active uniforms its set declares, and a table that names a uniform the
//! program does not have (or leaves out one it has) is an error, not a silent no-op.

use crate::tests::common;

use crate::Error;
use crate::gl::{Program, Uniform};
use crate::pipeline::{Variant, corrected, fixed_function, tutorial};

#[test]
fn every_variant_has_exactly_the_uniforms_its_set_declares() {
    let mut r = common::renderer();
    let mut failures = Vec::new();
    let all = Variant::all();
    for v in &all {
        if let Err(e) = r.program(*v) {
            failures.push(format!("{}: {e}", v.name()));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} variants:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
}

/// A name no shader has.
#[derive(Clone, Copy)]
struct Bogus;

impl Uniform for Bogus {
    fn name(self) -> &'static str {
        "u_noSuchUniform"
    }
    fn slot(self) -> usize {
        0
    }
}

#[test]
fn a_uniform_the_program_lacks_or_an_undeclared_one_is_an_error() {
    let r = common::renderer();
    let gl = r.headless().expect("a headless renderer").gl();
    let v = Variant::all()[0];
    let mut p = Program::new(gl, &v.sources()).unwrap();
    let e = p.resolve(&[(Bogus, true)]).unwrap_err();
    assert_eq!(e.missing, ["u_noSuchUniform"]);
    // Every active uniform is then undeclared.
    assert_eq!(e.unexpected.len(), p.uniform_names().len(), "{e}");
    let e: Error = e.into();
    assert!(e.to_string().contains("u_noSuchUniform"), "{e}");

    // A table that declares one of the program's uniforms unused.
    let Variant::Tutorial(key) = v else {
        panic!("the first variant is the tutorial set's")
    };
    let mut table = key.uniform_table();
    p.resolve(&table).unwrap();
    table[0].1 = false;
    let e = p.resolve(&table).unwrap_err();
    assert_eq!(e.unexpected, [tutorial::Uniform::ALL[0].name()]);
    assert!(e.missing.is_empty());
}

#[test]
fn the_tables_name_each_uniform_once() {
    fn unique<U: Uniform>(all: &[U]) {
        let mut names: Vec<&str> = all.iter().map(|u| u.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), all.len());
        for (i, u) in all.iter().enumerate() {
            assert_eq!(u.slot(), i);
        }
    }
    unique(tutorial::Uniform::ALL);
    unique(corrected::Uniform::ALL);
    unique(fixed_function::Uniform::ALL);
}
