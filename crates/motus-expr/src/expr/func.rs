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
    /// Switching functions (issue 15 item 4). `step(u)`: 0 for `u < 0`, 1 for `u > 0`, and
    /// 1/2 at `u = 0`, so that `step(u) = (1 + sign(u))/2` and `step(u) + step(-u) = 1` hold
    /// at every point (the value at the switch itself is never integrated over: the solver
    /// stops there).
    Step,
    Min,
    Max,
    /// `if(cond, a, b)`: `a` where the condition holds, else `b`; only the chosen branch is
    /// evaluated, so `if(x > 0, 1/x, 0)` is 0 at `x = 0`.
    If,
    /// Conditions, only the first argument of `if` (the parser allows them nowhere else):
    /// `a < b` (`a > b` is `b < a`), `a <= b`, and `and`/`or` of conditions.
    Less,
    LessEq,
    And,
    Or,
    /// Vector functions: parsed here, given meaning by the mechanics layer.
    Dot,
    Cross,
    Norm,
    Unit,
}

impl Func {
    /// Every function, in a fixed order.
    pub const ALL: [Func; 26] = [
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
        Func::Step,
        Func::Min,
        Func::Max,
        Func::If,
        Func::Less,
        Func::LessEq,
        Func::And,
        Func::Or,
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
            Func::Step => "step",
            Func::Min => "min",
            Func::Max => "max",
            Func::If => "if",
            Func::Less => "<",
            Func::LessEq => "<=",
            Func::And => "and",
            Func::Or => "or",
            Func::Dot => "dot",
            Func::Cross => "cross",
            Func::Norm => "norm",
            Func::Unit => "unit",
        }
    }

    /// Look a function up by its name in the text syntax (the callable ones: conditions are
    /// written with operators).
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| !f.is_condition() && f.name() == name)
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Func::Atan2 | Func::Dot | Func::Cross => 2,
            Func::Min | Func::Max | Func::Less | Func::LessEq | Func::And | Func::Or => 2,
            Func::If => 3,
            _ => 1,
        }
    }

    /// Whether this is a condition (a comparison, `and`, `or`): true or false, only ever the
    /// first argument of `if`.
    pub fn is_condition(self) -> bool {
        matches!(self, Func::Less | Func::LessEq | Func::And | Func::Or)
    }

    /// Whether the function switches (jumps, or has a kink) where an argument crosses a
    /// value: the solver must stop there (`sign` included; `abs`, continuous, is not).
    pub fn is_switching(self) -> bool {
        matches!(self, Func::Step | Func::Min | Func::Max | Func::If | Func::Sign)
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
