//! Following the tutorial: its printed shaders on the driver, and its sections one step at
//! a time (assets/scenes/tutorial/).

mod steps;
mod verbatim;
