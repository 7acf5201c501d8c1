//! motus-expr: the expressions motus derives with.
//!
//! - [`Symbol`]: interned names with a time-derivative order (`x`, `x'`, `x''`).
//! - [`Expr`]: hash-consed expression trees over exact rationals, `pi`, symbols, sums,
//!   products, powers and the functions of [`Func`].
//! - Text printer (`Display`), which the parser reads back to the same expression.

mod expr;
mod print;
mod symbol;

pub use expr::{Expr, Func, Kind};
pub use symbol::Symbol;

pub use num_bigint::BigInt;
pub use num_rational::BigRational;
