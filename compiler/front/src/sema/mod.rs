//! Semantic analysis (filled by the sema work).
