//! The math: plant, controllers, metrics. No FFI, no logging, no I/O.
