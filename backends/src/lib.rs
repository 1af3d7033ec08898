//! Table-driven post-processors from the IR to controller languages
