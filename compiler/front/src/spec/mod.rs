//! The system specification (filled by the driver work).
