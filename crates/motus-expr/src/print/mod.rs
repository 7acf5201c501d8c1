//! Printers, one per target, outside the expression type.

pub mod code;
pub mod escape;
pub mod latex;
mod layout;
pub mod mathml;
pub mod sympy;
pub mod text;
