//! The front-end driver (filled by the driver work).
