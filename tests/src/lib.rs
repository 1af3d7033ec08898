//! Helpers shared by the end-to-end tests (the tests live in `tests/tests/`), and the
//! generator of large realistic programs ([`generator`]) that benchmarks and later stages reuse.
//!
//! This library has no dependencies on purpose: `irl-compiler` (and later the IR,
//! back-end and VM crates) take it as a dev-dependency for their benches.

pub mod generator;
