//! IRL (DIN 66312) lexer, grammar and syntax tree with spans
