//! `Func`: the named functions of the expression language.

use std::fmt;

/// A named function of the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Log,
    Abs,
    Sign,
    /// Vector functions: parsed here, given meaning by the mechanics layer.
    Dot,
    Cross,
    Norm,
    Unit,
}

impl Func {
    /// Every function, in a fixed order.
    pub const ALL: [Func; 18] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Atan2,
        Func::Sinh,
        Func::Cosh,
        Func::Tanh,
        Func::Exp,
        Func::Log,
        Func::Abs,
        Func::Sign,
        Func::Dot,
        Func::Cross,
        Func::Norm,
        Func::Unit,
    ];

    /// The name in the text syntax.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Atan2 => "atan2",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Exp => "exp",
            Func::Log => "log",
            Func::Abs => "abs",
            Func::Sign => "sign",
            Func::Dot => "dot",
            Func::Cross => "cross",
            Func::Norm => "norm",
            Func::Unit => "unit",
        }
    }

    /// Look a function up by its name in the text syntax.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Func::Atan2 | Func::Dot | Func::Cross => 2,
            _ => 1,
        }
    }

    /// Whether the function takes or yields vectors (no numeric meaning in this crate).
    pub fn is_vector(self) -> bool {
        matches!(self, Func::Dot | Func::Cross | Func::Norm | Func::Unit)
    }
}

impl fmt::Display for Func {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
