//! porofrac application library: case schema, units, output, drivers.
pub mod output;
pub mod units; pub mod config;
