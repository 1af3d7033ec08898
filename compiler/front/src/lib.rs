//! IRL semantic analysis, data list and system specification loading, lowering to IR, the driver
