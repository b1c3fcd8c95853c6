//! The measurement lab: image comparison, benchmarks, the numerical stress suite, the
//! accuracy study, and the report writers that turn their figures into Markdown.

pub(crate) mod accuracy;
pub(crate) mod batch;
pub(crate) mod bench;
pub(crate) mod check;
pub(crate) mod claims;
pub(crate) mod compare;
pub(crate) mod flicker;
pub(crate) mod framing;
pub(crate) mod label;
pub(crate) mod legacy_report;
pub(crate) mod markdown;
pub(crate) mod quality;
pub(crate) mod stress;
