//! motus-expr: the expressions motus derives with.
//!
//! - [`Symbol`]: interned names with a time-derivative order (`x`, `x'`, `x''`).
//! - [`Expr`]: hash-consed expression trees over exact rationals, `pi`, symbols, sums,
//!   products, powers and the functions of [`Func`].
//! - Text printer (`Display`), which the parser reads back to the same expression.

mod expr;
pub mod print;
mod symbol;

pub use expr::{Expr, Func, Kind, MapCache};
pub use print::code::{CodegenError, default_name, to_c, to_rust};
pub use print::latex::to_latex;
pub use symbol::Symbol;

pub use num_bigint::BigInt;
pub use num_rational::BigRational;

mod assume;
mod coeff;
mod eval;
mod hash;

pub use assume::Assumptions;
pub use eval::EvalError;

pub mod normal;
pub use normal::{NormalForm, Normalizer, Poly};

// Exact linear solves and determinants over normal forms (derive and analyze share them).
pub mod linsolve;

mod diff;
pub use diff::{DiffError, TimeDerivative};

pub mod parse;
pub use parse::{
    Ast, AstKind, BinOp, Callee, NumberProblem, Operand, ParseError, ParseErrorKind, SourceLines, Span,
    Substitution, UndefinedPart, check_divisors, check_divisors_real, check_divisors_where, parse, parse_ast,
    parse_condition, vanishes,
};

#[cfg(any(test, feature = "proptest"))]
pub mod strategy;

pub mod suggest;
