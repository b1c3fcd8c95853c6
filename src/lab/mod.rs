//! The measurement lab: image comparison, benchmarks, the numerical stress suite, the
//! accuracy study, and the report writers that turn their figures into Markdown.

pub mod accuracy;
pub mod bench;
pub mod compare;
pub mod legacy_report;
pub(crate) mod markdown;
pub mod stress;
