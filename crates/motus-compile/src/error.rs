//! The one error type of the crate.

use motus_expr::{BigRational, Func, Symbol};

/// Why a tape, a system or native code could not be built.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CompileError {
    /// A symbol of an output that is not an input (nor bound to a computed value).
    #[error(
        "unknown symbol `{symbol}` in {output}: it is neither the time, a state nor a parameter{}",
        suggestion.map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default()
    )]
    UnknownSymbol {
        symbol: Symbol,
        /// Which output names it: `the equation of phi''`, `output 2`, …
        output: String,
        /// The nearest input by name, if one is near.
        suggestion: Option<Symbol>,
        /// Whether `symbol` is a time derivative of a state of higher order than the states
        /// (`x''` where only `x` and `x'` are states), for the hint.
        higher_derivative: bool,
    },
    /// The same symbol declared twice among the inputs (as time, state or parameter).
    #[error("`{0}` is declared twice among the inputs")]
    DuplicateInput(Symbol),
    /// A vector function, which has no scalar value.
    #[error("vector function `{0}` has no scalar value; project it onto a basis first")]
    VectorFunction(Func),
    /// A constant beyond the range of `f64`.
    #[error("constant {0} is out of the range of f64")]
    OutOfRange(BigRational),
    /// More slots than the tape's 32-bit indices can address.
    #[error("the tape would need more than 2^32 slots")]
    TooLarge,
    /// A value given for a symbol that is not a parameter of the system.
    #[error("`{0}` is not a parameter of the system")]
    NotAParameter(Symbol),
    /// A slice of the wrong length given where the tape's shape is fixed.
    #[error("expected {expected} {what}, got {got}")]
    Shape { what: &'static str, expected: usize, got: usize },
    /// A name for exported code that is not an identifier.
    #[error("`{0}` is not an identifier")]
    InvalidName(String),
    /// A free coordinate without an equation of motion.
    #[error("no equation of motion for the free coordinate `{0}`")]
    MissingEquation(Symbol),
    /// Cranelift failed (an unsupported host, or a code generation error).
    #[error("native code generation failed ({stage}): {message}")]
    Jit { stage: &'static str, message: String },
}

impl CompileError {
    /// A hint for the user, when there is more to say than the message.
    pub fn hint(&self) -> Option<String> {
        match self {
            CompileError::UnknownSymbol { symbol, higher_derivative: true, .. } => Some(format!(
                "the states are the free coordinates and their rates; `{symbol}` is a higher \
                 derivative, which no equation gives"
            )),
            CompileError::UnknownSymbol { symbol, suggestion: None, .. } => {
                Some(format!("declare `{symbol}` as a parameter (with its value), or remove it"))
            }
            _ => None,
        }
    }
}
