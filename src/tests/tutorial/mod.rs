//! Following the tutorial: its printed shaders on the driver.

mod verbatim;
