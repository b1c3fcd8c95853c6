//! Following the tutorial: its printed shaders on the driver, and its sections one step at
//! a time (assets/scenes/tutorial/).

mod claims;
mod flicker;
mod large_triangle;
mod preprocessed;
mod steps;
mod verbatim;
