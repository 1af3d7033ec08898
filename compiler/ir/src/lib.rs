//! The three-address IR of the IRL toolchain: types, validator, text form
