//! Printers, one per target, outside the expression type.

pub mod text;
