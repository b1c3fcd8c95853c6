//! The JUnit XML file: one `testsuite`, one `testcase` per scene, a `failure` for a scene
//! that fails or has no baseline, an `error` for one that could not be checked. It follows
//! the schema Jenkins reads (`tests/schema/junit-10.xsd`); GitHub and GitLab read the same.

use std::fmt::Write as _;
use std::time::Duration;

use super::{Outcome, Summary, Verdict};

/// `s` with XML's five special characters escaped (and control characters, which XML 1.0
/// does not allow, as `?`), for text and attribute values.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' | '\t' => out.push(c),
            c if c.is_control() => out.push('?'),
            c => out.push(c),
        }
    }
    out
}

/// Seconds with three decimals (the schema's `SUREFIRE_TIME` allows at most three).
fn seconds(t: Duration) -> String {
    format!("{:.3}", t.as_secs_f64())
}

/// The JUnit XML for `outcomes` (in their order); `suite` names the test suite.
pub(crate) fn write(suite: &str, outcomes: &[Outcome]) -> String {
    let s = Summary::of(outcomes);
    let total: Duration = outcomes.iter().map(|o| o.time).sum();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    // Writing to a String cannot fail.
    let _ = writeln!(
        x,
        "<testsuites name=\"{n}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" time=\"{t}\">",
        s.scenes,
        s.failed,
        s.errors,
        n = escape(suite),
        t = seconds(total)
    );
    let _ = writeln!(
        x,
        "  <testsuite name=\"{n}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"0\" \
         time=\"{t}\">",
        s.scenes,
        s.failed,
        s.errors,
        n = escape(suite),
        t = seconds(total)
    );
    for o in outcomes {
        let _ = write!(
            x,
            "    <testcase name=\"{}\" classname=\"{}\" time=\"{}\"",
            escape(&o.name),
            escape(suite),
            seconds(o.time)
        );
        let (element, kind) = match &o.verdict {
            Verdict::Pass => {
                x.push_str("/>\n");
                continue;
            }
            Verdict::Fail => (
                "failure",
                match (o.size_mismatch.is_some(), o.failures().next()) {
                    (true, _) | (false, None) => "image-size",
                    (false, Some(c)) => c.metric,
                },
            ),
            Verdict::Missing => ("failure", "missing-baseline"),
            Verdict::Error(_) => ("error", "error"),
        };
        let reason = escape(&o.reason());
        let _ = writeln!(
            x,
            ">\n      <{element} type=\"{kind}\" message=\"{reason}\">{}</{element}>\n    \
             </testcase>",
            escape(&details(o))
        );
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}

/// The body of a failure: the scene, the baseline and every judged metric.
fn details(o: &Outcome) -> String {
    let mut d = format!(
        "scene: {}\nbaseline: {}\n{}\n",
        o.scene.display(),
        o.baseline_path.display(),
        o.reason()
    );
    for c in &o.checks {
        let _ = writeln!(d, "  {}", c.describe());
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup_and_controls() {
        assert_eq!(
            escape("a<b>&\"c'\u{1}\n"),
            "a&lt;b&gt;&amp;&quot;c&apos;?\n"
        );
    }

    #[test]
    fn times_have_three_decimals() {
        assert_eq!(seconds(Duration::from_millis(1234)), "1.234");
        assert_eq!(seconds(Duration::ZERO), "0.000");
    }
}
