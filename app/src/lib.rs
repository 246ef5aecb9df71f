//! porofrac application library: case schema, units, output, drivers.
