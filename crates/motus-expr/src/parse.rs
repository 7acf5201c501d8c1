//! The expression parser: text in motus's expression language to [`Expr`], with diagnostics
//! that point at the offending bytes.
//!
//! # Language
//!
//! ```text
//! 9.81   1e-3   2.5E4      numbers, read as exact rationals (`0.1` is exactly 1/10)
//! x  e_r  phi''            names; each `'` is one time derivative (`phi''` is phi's second)
//! pi                       the constant π
//! sin(x)  atan2(y, x)      calls of sin cos tan asin acos atan atan2 sinh cosh tanh exp log
//!                          sqrt abs sign step min max dot cross norm unit
//! if(x < a and v > 0, p, q) a value chosen by a condition: comparisons `< <= > >=` of two
//!                          values, `and` (binding tighter) and `or` of them, parentheses;
//!                          allowed only as the first argument of `if`
//! a + b  a - b  a*b  a/b   arithmetic; `+ -` bind weakest, then `* /`
//! -a  +a                   signs bind tighter than `* /`, looser than `^`: `-x^2` is -(x^2)
//! a^b                      powers, right-associative (`a^b^c` is a^(b^c)); an exponent may
//!                          carry a sign: `2^-1`, `x^-y`
//! ( … )                    grouping
//! ```
//!
//! Vector names (`i`, `e_r`, `pos`, `vel`) are ordinary symbols here; the mechanics layer
//! gives them meaning.
//!
//! # API
//!
//! - [`parse`] reads an [`Expr`], built with the light-canonicalising constructors (so
//!   `a - b` is `a + (-1)*b` and `a/b` is `a*b^-1`). The text printer (`Display for Expr`)
//!   writes what [`parse`] reads back to the same expression.
//! - [`parse_ast`] reads an [`Ast`], which keeps the source shape and the byte [`Span`] of
//!   every node, for later layers that report errors about parts of an expression ("unknown
//!   symbol `q`" at the bytes of `q`): see [`Ast::symbols_with_spans`] and [`Ast::to_expr`].
//! - [`parse_condition`] reads a condition standing alone (the language of `if`'s first
//!   argument), and [`condition_value`] makes it one value whose sign says whether it holds.
//! - Errors come back as a list of [`ParseError`]s (every independent mistake, up to a
//!   limit), each with a [`ParseErrorKind`], a [`Span`], a [`message`](ParseError::message),
//!   an optional [`hint`](ParseError::hint) and a rendered [`report`](ParseError::report)
//!   that underlines the span.
//!
//! No input makes the parser panic, recurse without bound or allocate without bound:
//! nesting is limited to 256 levels ([`ParseErrorKind::TooDeep`]), numbers to 100000 digits and
//! decimal exponents to ±100000 ([`ParseErrorKind::InvalidNumber`]).

mod check;
mod condition;
mod lexer;
mod parser;
#[cfg(test)]
mod tests;

use num_rational::BigRational;
use std::fmt;
use std::ops::Range;

use crate::{Expr, Func, Symbol};

pub use check::{Substitution, check_divisors, check_divisors_real, check_divisors_where, vanishes};
pub use condition::{comparison_sides, condition_inclusive, condition_value, parse_condition};
pub use parser::MAX_DEPTH;

/// A range of bytes of the source: `start..end`, `end` exclusive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }

    /// Number of bytes covered.
    pub fn len(self) -> usize {
        self.end.saturating_sub(self.start)
    }

    pub fn is_empty(self) -> bool {
        self.len() == 0
    }

    /// The span moved `by` bytes to the right: for an expression that sits at byte `by` of a
    /// larger file.
    pub fn shifted(self, by: usize) -> Span {
        Span::new(self.start + by, self.end + by)
    }

    /// The source text covered (empty if the span does not fit `src`).
    pub fn text(self, src: &str) -> &str {
        src.get(self.start..self.end).unwrap_or("")
    }
}

impl From<Span> for Range<usize> {
    fn from(s: Span) -> Range<usize> {
        s.start..s.end
    }
}

impl From<Range<usize>> for Span {
    fn from(r: Range<usize>) -> Span {
        Span::new(r.start, r.end)
    }
}

impl fmt::Display for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..{}", self.start, self.end)
    }
}

// ----- syntax tree -----------------------------------------------------------------------

/// A binary operator as written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

impl BinOp {
    /// The operator's symbol in the text syntax.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
        }
    }
}

/// What a call calls: a [`Func`], or `sqrt` (which has no `Func`: it is the power `x^(1/2)`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Callee {
    Func(Func),
    Sqrt,
}

impl Callee {
    /// The name in the text syntax.
    pub fn name(self) -> &'static str {
        match self {
            Callee::Func(f) => f.name(),
            Callee::Sqrt => "sqrt",
        }
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Callee::Func(f) => f.arity(),
            Callee::Sqrt => 1,
        }
    }
}

/// A parsed expression in the shape it was written, every node with its [`Span`].
///
/// A node's span covers the node itself: a name's span is the name (with its primes), an
/// operation's span runs from its first operand to its last, including parentheses *inside*
/// it but not those around it (`(a + b)` gives the sum the span of `a + b`), a call's span
/// runs from the name to the closing parenthesis, a negation's from the `-`.
///
/// A chain of `+ -` (or of `* /`) is one n-ary node, so the tree is only as deep as the
/// nesting of parentheses, signs, powers and calls, which the parser bounds by [`MAX_DEPTH`]:
/// walks over a parsed tree may recurse, whatever the length of the input.
#[derive(Clone, Debug, PartialEq)]
pub struct Ast {
    pub kind: AstKind,
    pub span: Span,
}

/// An operand of a [`AstKind::Sum`] or [`AstKind::Product`] with the operator before it
/// (`Add` or `Mul` for the first).
#[derive(Clone, Debug, PartialEq)]
pub struct Operand {
    pub op: BinOp,
    pub ast: Ast,
    /// From the chain's first operand to the end of this one, parentheses included: the
    /// span of `a - b` in `a - b + c`, for messages about the chain so far.
    pub upto: Span,
}

/// The shape of an [`Ast`] node.
#[derive(Clone, Debug, PartialEq)]
pub enum AstKind {
    /// A number, exact.
    Num(BigRational),
    /// `pi`.
    Pi,
    /// A name, with its derivative order.
    Sym(Symbol),
    /// `-operand`.
    Neg(Box<Ast>),
    /// `a + b - c …`: two or more operands, each with `Add` or `Sub`.
    Sum(Vec<Operand>),
    /// `a * b / c …`: two or more operands, each with `Mul` or `Div`.
    Product(Vec<Operand>),
    /// `base ^ exponent`.
    Pow(Box<Ast>, Box<Ast>),
    /// `func(args…)`; the parser checks the number of arguments.
    Call { func: Callee, args: Vec<Ast> },
}

impl Ast {
    /// The expression, built with the light-canonicalising constructors of [`Expr`]: `-a` is
    /// [`Expr::neg`], `a - b` is [`Expr::sub`], `a / b` is [`Expr::div`], `sqrt(x)` is
    /// [`Expr::sqrt`]. (A chain `a - b + c` is built as one sum, which is what the nested
    /// constructors give, without their quadratic cost on long chains.)
    ///
    /// Panics if a call has the wrong number of arguments, which only a hand-built `Ast` can.
    pub fn to_expr(&self) -> Expr {
        match &self.kind {
            AstKind::Num(n) => Expr::num(n.clone()),
            AstKind::Pi => Expr::pi(),
            // the printed undefined value reads back as itself
            AstKind::Sym(s) if s.order() == 0 && s.name() == "undefined" => Expr::undefined(),
            AstKind::Sym(s) => Expr::sym(*s),
            AstKind::Neg(a) => Expr::neg(a.to_expr()),
            AstKind::Sum(terms) => Expr::add(
                terms
                    .iter()
                    .map(|t| if t.op == BinOp::Sub { Expr::neg(t.ast.to_expr()) } else { t.ast.to_expr() })
                    .collect(),
            ),
            AstKind::Product(factors) => {
                Expr::mul(
                    factors
                        .iter()
                        .map(|f| {
                            if f.op == BinOp::Div { Expr::powi(f.ast.to_expr(), -1) } else { f.ast.to_expr() }
                        })
                        .collect(),
                )
            }
            AstKind::Pow(b, e) => Expr::pow(b.to_expr(), e.to_expr()),
            AstKind::Call { func: Callee::Sqrt, args } => {
                assert_eq!(args.len(), 1, "sqrt takes 1 argument");
                Expr::sqrt(args[0].to_expr())
            }
            AstKind::Call { func: Callee::Func(f), args } => {
                Expr::call(*f, args.iter().map(Ast::to_expr).collect())
            }
        }
    }

    /// The node's children, in source order.
    pub fn children(&self) -> Children<'_> {
        match &self.kind {
            AstKind::Num(_) | AstKind::Pi | AstKind::Sym(_) => Children::Nodes([].iter()),
            AstKind::Neg(a) => Children::Nodes(std::slice::from_ref(&**a).iter()),
            AstKind::Sum(ops) | AstKind::Product(ops) => Children::Operands(ops.iter()),
            AstKind::Pow(b, e) => Children::Pair([&**b, &**e].into_iter()),
            AstKind::Call { args, .. } => Children::Nodes(args.iter()),
        }
    }

    /// Every node of the tree (this one first, then each child's nodes in source order).
    pub fn nodes(&self) -> impl Iterator<Item = &Ast> {
        let mut stack = vec![self];
        std::iter::from_fn(move || {
            let node = stack.pop()?;
            let start = stack.len();
            stack.extend(node.children());
            stack[start..].reverse();
            Some(node)
        })
    }

    /// Call `f` on every node of the tree (mutably, without recursion).
    pub fn for_each_node_mut(&mut self, f: &mut dyn FnMut(&mut Ast)) {
        let mut stack: Vec<&mut Ast> = vec![self];
        while let Some(node) = stack.pop() {
            f(node);
            match &mut node.kind {
                AstKind::Num(_) | AstKind::Pi | AstKind::Sym(_) => {}
                AstKind::Neg(a) => stack.push(a),
                AstKind::Sum(ops) | AstKind::Product(ops) => stack.extend(ops.iter_mut().map(|o| &mut o.ast)),
                AstKind::Pow(b, e) => {
                    stack.push(b);
                    stack.push(e);
                }
                AstKind::Call { args, .. } => stack.extend(args.iter_mut()),
            }
        }
    }

    /// Every occurrence of a symbol, in source order, with the span of its name (primes
    /// included). `pi` is a constant, not a symbol.
    pub fn symbols_with_spans(&self) -> Vec<(Symbol, Span)> {
        self.nodes()
            .filter_map(|n| match n.kind {
                AstKind::Sym(s) => Some((s, n.span)),
                _ => None,
            })
            .collect()
    }
}

/// The children of an [`Ast`] node: see [`Ast::children`].
pub enum Children<'a> {
    Nodes(std::slice::Iter<'a, Ast>),
    Operands(std::slice::Iter<'a, Operand>),
    Pair(std::array::IntoIter<&'a Ast, 2>),
}

impl<'a> Iterator for Children<'a> {
    type Item = &'a Ast;
    fn next(&mut self) -> Option<&'a Ast> {
        match self {
            Children::Nodes(it) => it.next(),
            Children::Operands(it) => it.next().map(|o| &o.ast),
            Children::Pair(it) => it.next(),
        }
    }
}

impl Drop for Ast {
    /// Dismantle the tree with an explicit stack: a hand-built tree may be deeper than a
    /// parsed one, and the default recursive drop would overflow the stack on it.
    fn drop(&mut self) {
        fn take_children(kind: &mut AstKind, out: &mut Vec<Ast>) {
            if matches!(kind, AstKind::Num(_) | AstKind::Pi | AstKind::Sym(_)) {
                return;
            }
            match std::mem::replace(kind, AstKind::Pi) {
                AstKind::Neg(a) => out.push(*a),
                AstKind::Sum(ops) | AstKind::Product(ops) => out.extend(ops.into_iter().map(|o| o.ast)),
                AstKind::Pow(l, r) => {
                    out.push(*l);
                    out.push(*r);
                }
                AstKind::Call { args, .. } => out.extend(args),
                AstKind::Num(_) | AstKind::Pi | AstKind::Sym(_) => {}
            }
        }
        let mut stack = Vec::new();
        take_children(&mut self.kind, &mut stack);
        while let Some(mut node) = stack.pop() {
            take_children(&mut node.kind, &mut stack);
        }
    }
}

// ----- errors ----------------------------------------------------------------------------

/// What is wrong with a number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NumberProblem {
    /// Not of the form `9.81`, `1e-3`, `2.5E4` (for example `3..4`).
    Malformed,
    /// A number glued to a name, as in `2x`: the first `number_len` bytes are the number.
    MissingOperator { number_len: usize },
    /// More than 100000 digits.
    TooManyDigits,
    /// A decimal exponent beyond ±100000.
    ExponentTooLarge,
}

/// The kinds of parse error. Each is its own variant, so callers and tests can tell them
/// apart without reading messages.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ParseErrorKind {
    /// A call of a name that is no function: `sinn(x)`. The span is the name.
    UnknownFunction { name: String },
    /// A call with the wrong number of arguments: `atan2(x)`. The span is the whole call.
    WrongArity { func: String, expected: usize, found: usize },
    /// A `(` without its `)`. The span is the `(`.
    UnclosedParen,
    /// A `)` without a `(`. The span is the `)`.
    UnmatchedCloseParen,
    /// More input after a complete expression: the `y` of `x y`. The span runs from the first
    /// extra token to the end of the input; `found` describes the first extra token.
    TrailingInput { found: String },
    /// Nothing but whitespace. The span is the whole input.
    Empty,
    /// A token where another was expected: ``expected an expression, found end of input``.
    /// The span is the token found (empty, at the end, for the end of input).
    UnexpectedToken { expected: String, found: String },
    /// A malformed or out-of-range number. The span is the number.
    InvalidNumber { text: String, problem: NumberProblem },
    /// A character that is not part of the language: the `$` of `x $ y`.
    UnexpectedChar { ch: char },
    /// Nesting deeper than `limit` levels (parentheses, signs, powers, calls).
    TooDeep { limit: usize },
    /// More primes on a name than a derivative order can hold (255).
    TooManyPrimes { count: usize },
    /// A divisor, or the base of a negative power, that is identically zero: the `x - x` of
    /// `1/(x - x)`. Not a syntax error: [`check_divisors`] finds it, not [`parse`]. The span is
    /// the divisor.
    DivisionByZero { divisor: String },
    /// A part that is zero where it must not be (a divisor, the argument of `log` or
    /// `unit`), once the caller's values are in (`at`: `r = l`, empty when there are none):
    /// the `r - l` of `(r - l)/(r - l)` with `r` fixed to `l`. Found by [`check_divisors`]
    /// and [`check_divisors_where`]. The span is the part.
    Undefined { what: UndefinedPart, part: String, at: String },
    /// A comparison (`<`, `<=`, `>`, `>=`) where a value is due: comparisons are only the
    /// condition of `if`. The span is the whole comparison.
    ComparisonOutsideIf { op: String },
}

/// What an undefined part of an expression is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UndefinedPart {
    /// A divisor, or the base of a negative power.
    Divisor,
    /// The argument of `log`.
    LogArgument,
    /// The argument of `unit`.
    UnitArgument,
    /// A part with no value in itself: a function outside its domain (`acos(2)`,
    /// `log(acos(1))`), or a quotient whose divisor the normal form finds to be 0.
    NoValue,
}

impl UndefinedPart {
    /// `division by `x``, `` `log` of `x` ``: the part in its role.
    pub fn describe(self, part: &str) -> String {
        match self {
            UndefinedPart::Divisor => format!("division by `{part}`"),
            UndefinedPart::LogArgument => format!("`log` of `{part}`"),
            UndefinedPart::UnitArgument => format!("`unit` of `{part}`"),
            UndefinedPart::NoValue => format!("`{part}` has no value"),
        }
    }
}

/// A parse error: what is wrong, and where (byte offsets into the parsed text).
#[derive(Clone, Debug, PartialEq, Eq, Hash, thiserror::Error)]
#[error("{}", self.message())]
pub struct ParseError {
    pub kind: ParseErrorKind,
    pub span: Span,
}

/// Names that can be called, for "did you mean" hints.
fn callable_names() -> impl Iterator<Item = &'static str> {
    Func::ALL.into_iter().filter(|f| !f.is_condition()).map(Func::name).chain(["sqrt"])
}

/// The known function closest to `name`: a common other spelling, or one within a third of
/// its length in edits.
fn nearest_function(name: &str) -> Option<&'static str> {
    let alias = match name {
        "ln" => Some("log"),
        "arcsin" => Some("asin"),
        "arccos" => Some("acos"),
        "arctan" => Some("atan"),
        "arctan2" => Some("atan2"),
        "sgn" | "signum" => Some("sign"),
        "mag" | "length" => Some("norm"),
        _ => None,
    };
    if alias.is_some() {
        return alias;
    }
    // Long names are not worth measuring (and are cut to a few dozen characters anyway).
    if name.len() > 64 {
        return None;
    }
    let allowed = (name.chars().count() / 3).max(1);
    callable_names()
        .map(|known| (crate::suggest::distance(name, known), known))
        .min_by_key(|(d, _)| *d)
        .filter(|(d, _)| *d <= allowed)
        .map(|(_, known)| known)
}

/// How a function is called, for arity hints.
fn usage(func: &str) -> String {
    match func {
        "atan2" => "atan2(y, x)".to_owned(),
        "dot" | "cross" | "min" | "max" => format!("{func}(a, b)"),
        "if" => "if(x < a, then, else)".to_owned(),
        _ => format!("{func}(x)"),
    }
}

fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

impl ParseError {
    /// One line saying what is wrong (no trailing period).
    pub fn message(&self) -> String {
        match &self.kind {
            ParseErrorKind::UnknownFunction { name } => format!("unknown function `{name}`"),
            ParseErrorKind::WrongArity { func, expected, found } => format!(
                "`{func}` takes {} but {} given",
                plural(*expected, "argument", "arguments"),
                plural(*found, "was", "were"),
            ),
            ParseErrorKind::UnclosedParen => "unclosed parenthesis".to_owned(),
            ParseErrorKind::UnmatchedCloseParen => "unmatched closing parenthesis".to_owned(),
            ParseErrorKind::TrailingInput { found } => {
                format!("unexpected {found} after a complete expression")
            }
            ParseErrorKind::Empty => "empty expression".to_owned(),
            ParseErrorKind::UnexpectedToken { expected, found } => {
                format!("expected {expected}, found {found}")
            }
            ParseErrorKind::InvalidNumber { text, problem } => match problem {
                NumberProblem::Malformed | NumberProblem::MissingOperator { .. } => {
                    format!("invalid number `{text}`")
                }
                NumberProblem::TooManyDigits => format!("number `{text}` has too many digits"),
                NumberProblem::ExponentTooLarge => {
                    format!("the exponent of number `{text}` is too large")
                }
            },
            ParseErrorKind::UnexpectedChar { ch } => {
                format!("unexpected character `{}`", ch.escape_debug())
            }
            ParseErrorKind::TooDeep { limit } => {
                format!("expression nested more than {limit} levels deep")
            }
            ParseErrorKind::TooManyPrimes { count } => {
                format!("{count} primes on a name; at most 255 are allowed")
            }
            ParseErrorKind::DivisionByZero { divisor } if divisor == "0" => "division by zero".to_owned(),
            ParseErrorKind::DivisionByZero { divisor } => {
                format!("division by zero: `{divisor}` is identically 0")
            }
            ParseErrorKind::Undefined { what: what @ UndefinedPart::NoValue, part, at } if at.is_empty() => {
                format!("undefined: {}", what.describe(part))
            }
            ParseErrorKind::Undefined { what: what @ UndefinedPart::NoValue, part, at } => {
                format!("undefined where {at}: {} there", what.describe(part))
            }
            ParseErrorKind::Undefined { what, part, at } if at.is_empty() => {
                format!("undefined: {}, which is identically 0", what.describe(part))
            }
            ParseErrorKind::Undefined { what, part, at } => {
                format!("undefined where {at}: {}, which is 0 there", what.describe(part))
            }
            ParseErrorKind::ComparisonOutsideIf { op } => {
                format!("a comparison (`{op}`) is not a value: comparisons are conditions of `if`")
            }
        }
    }

    /// A suggestion of what to write instead, where there is one.
    pub fn hint(&self) -> Option<String> {
        Some(match &self.kind {
            ParseErrorKind::UnknownFunction { name } => {
                if name == "pow" {
                    return Some("write powers with `^`, as in `x^y`".to_owned());
                }
                match nearest_function(name) {
                    Some(known) => format!("did you mean `{known}`?"),
                    None => {
                        let all: Vec<&str> = callable_names().collect();
                        format!("the functions are {}; to multiply, write `{name}*(…)`", all.join(", "))
                    }
                }
            }
            ParseErrorKind::WrongArity { func, .. } => format!("write `{}`", usage(func)),
            ParseErrorKind::UnclosedParen => "add the missing `)`".to_owned(),
            ParseErrorKind::UnmatchedCloseParen => {
                "remove it, or add the `(` it was meant to close".to_owned()
            }
            ParseErrorKind::TrailingInput { .. } => {
                "put an operator between the parts, such as `*` for a product".to_owned()
            }
            ParseErrorKind::Empty => "write an expression, such as `-k*x`".to_owned(),
            ParseErrorKind::UnexpectedToken { expected, found } => {
                if found == "`**`" {
                    "powers are written with `^`, as in `x^2`".to_owned()
                } else if found == "`=`" {
                    // only a condition reads `=` as a token (parse/condition.rs)
                    "a condition is crossed, not met exactly: write `x > 1` or `x < 1`, not `x = 1`".to_owned()
                } else if let Some(name) = expected.strip_prefix("`(` after the function name ") {
                    let bare = name.trim_matches('`');
                    format!("{name} is a function: call it as `{bare}(…)`")
                } else if found == "end of input" {
                    "the expression ends too early".to_owned()
                } else {
                    return None;
                }
            }
            ParseErrorKind::InvalidNumber { text, problem } => match problem {
                NumberProblem::Malformed => "numbers are written like `9.81`, `1e-3` or `2.5E4`".to_owned(),
                NumberProblem::MissingOperator { number_len } => {
                    match (text.get(..*number_len), text.get(*number_len..)) {
                        (Some(n), Some(rest)) if !rest.ends_with('…') => {
                            format!("to multiply, write `{n}*{rest}`")
                        }
                        _ => "to multiply, put `*` between the number and the name".to_owned(),
                    }
                }
                NumberProblem::TooManyDigits => {
                    format!("numbers have at most {} digits", lexer::MAX_DIGITS)
                }
                NumberProblem::ExponentTooLarge => {
                    format!("decimal exponents lie between -{0} and {0}", lexer::MAX_EXPONENT)
                }
            },
            ParseErrorKind::UnexpectedChar { ch } => return char_hint(*ch),
            ParseErrorKind::TooDeep { limit } => {
                format!("at most {limit} levels of parentheses, signs, powers and calls")
            }
            ParseErrorKind::TooManyPrimes { .. } => return None,
            ParseErrorKind::DivisionByZero { .. } => {
                "the expression is undefined for every value of its symbols: check the divisor".to_owned()
            }
            ParseErrorKind::Undefined { what: UndefinedPart::NoValue, .. } => {
                "a function outside its domain (`log(0)`, `acos(2)`, `tan(pi/2)`) or a division by zero has no value; motus reports it instead of folding it to a number".to_owned()
            }
            ParseErrorKind::Undefined { at, .. } if at.is_empty() => {
                "the expression is undefined for every value of its symbols: rewrite this part".to_owned()
            }
            ParseErrorKind::Undefined { .. } => "with these values put in, this part is 0 for every state, so the expression is undefined: rewrite it without this part, or free the coordinate".to_owned(),
            ParseErrorKind::ComparisonOutsideIf { .. } => {
                "choose a value by the condition, `if(x < a, then, else)`, or write `step(a - x)` for 1 where `x < a` and 0 where `x > a`".to_owned()
            }
        })
    }

    /// The short note under the underlined span.
    fn label(&self) -> String {
        match &self.kind {
            ParseErrorKind::UnknownFunction { .. } => "not a known function".to_owned(),
            ParseErrorKind::WrongArity { expected, .. } => {
                format!("expects {}", plural(*expected, "argument", "arguments"))
            }
            ParseErrorKind::UnclosedParen => "this `(` is never closed".to_owned(),
            ParseErrorKind::UnmatchedCloseParen => "this `)` closes nothing".to_owned(),
            ParseErrorKind::TrailingInput { .. } => "the expression is complete before this".to_owned(),
            ParseErrorKind::Empty => "no expression here".to_owned(),
            ParseErrorKind::UnexpectedToken { expected, .. } => format!("expected {expected}"),
            ParseErrorKind::InvalidNumber { problem, .. } => match problem {
                NumberProblem::Malformed | NumberProblem::MissingOperator { .. } => "not a number".to_owned(),
                NumberProblem::TooManyDigits | NumberProblem::ExponentTooLarge => "out of range".to_owned(),
            },
            ParseErrorKind::UnexpectedChar { .. } => "not part of an expression".to_owned(),
            ParseErrorKind::TooDeep { .. } => "too deep here".to_owned(),
            ParseErrorKind::TooManyPrimes { .. } => "too many primes".to_owned(),
            ParseErrorKind::DivisionByZero { .. } => "this is 0".to_owned(),
            ParseErrorKind::Undefined { what: UndefinedPart::NoValue, .. } => "this has no value".to_owned(),
            ParseErrorKind::Undefined { at, .. } if at.is_empty() => "this is 0".to_owned(),
            ParseErrorKind::Undefined { .. } => "this is 0 there".to_owned(),
            ParseErrorKind::ComparisonOutsideIf { .. } => "a condition, not a value".to_owned(),
        }
    }

    /// The error rendered as a diagnostic: the message, the file name, the source line with
    /// the span underlined, and the hint. Plain text (no colour), stable across runs.
    ///
    /// This indexes the lines of `source` first: to report many errors about one long
    /// source, index it once and use [`report_in`](ParseError::report_in).
    pub fn report(&self, file_name: &str, source: &str) -> String {
        self.report_in(file_name, &SourceLines::new(source))
    }

    /// [`report`](ParseError::report) against a source whose lines are already indexed: in
    /// time proportional to the lines shown, not to the source.
    pub fn report_in(&self, file_name: &str, source: &SourceLines<'_>) -> String {
        use ariadne::{Config, IndexType, Label, Report, ReportKind};
        let span = clamp(self.span, source.text);
        let config = Config::default().with_color(false).with_index_type(IndexType::Byte);
        let mut report = Report::build(ReportKind::Error, (file_name, span.clone()))
            .with_config(config)
            .with_message(self.message())
            .with_label(Label::new((file_name, span)).with_message(self.label()));
        if let Some(hint) = self.hint() {
            report = report.with_help(hint);
        }
        let mut out = Vec::new();
        match report.finish().write((file_name, &source.lines), &mut out) {
            Ok(()) => String::from_utf8_lossy(&out).into_owned(),
            // Writing to memory does not fail; should it, say the essentials.
            Err(_) => format!("error: {} at {file_name}:{}\n", self.message(), self.span),
        }
    }

    /// [`report`](ParseError::report) of each error, one after the other.
    pub fn report_all(errors: &[ParseError], file_name: &str, source: &str) -> String {
        let lines = SourceLines::new(source);
        errors.iter().map(|e| e.report_in(file_name, &lines)).collect()
    }

    /// The error with its span moved `by` bytes right: for an expression embedded at byte
    /// `by` of a larger file, to report against that file.
    pub fn shifted(mut self, by: usize) -> ParseError {
        self.span = self.span.shifted(by);
        self
    }
}

/// A source text with its lines indexed once, for rendering many diagnostics about it
/// (each renders in time proportional to its own lines).
pub struct SourceLines<'s> {
    text: &'s str,
    lines: ariadne::Source<&'s str>,
}

impl<'s> SourceLines<'s> {
    pub fn new(text: &'s str) -> SourceLines<'s> {
        SourceLines { text, lines: ariadne::Source::from(text) }
    }
}

/// `span` made to fit `source` and to start and end on character boundaries.
fn clamp(span: Span, source: &str) -> Range<usize> {
    let mut end = span.end.min(source.len());
    while !source.is_char_boundary(end) {
        end += 1;
    }
    let mut start = span.start.min(end);
    while !source.is_char_boundary(start) {
        start -= 1;
    }
    start..end
}

fn char_hint(ch: char) -> Option<String> {
    let hint = match ch {
        '×' | '·' | '⋅' | '∗' => "write products with `*`",
        '÷' => "write quotients with `/`",
        '−' | '–' | '—' => "write minus as `-`",
        '[' | ']' | '{' | '}' => "group with parentheses `(` and `)`",
        '=' | '<' | '>' | '!' => "this is an expression: it cannot contain `=` or comparisons",
        '\'' => "a prime (a time derivative) follows a name, as in `x'`",
        '.' => "a decimal point needs digits after it, as in `0.5`",
        '²' | '³' => "write powers with `^`, as in `x^2`",
        'π' => "write `pi`",
        '√' => "write `sqrt(x)`",
        c if c.is_alphabetic() => {
            "names are made of ASCII letters, digits and `_`; write Greek letters by name, as in `phi`"
        }
        _ => return None,
    };
    Some(hint.to_owned())
}

// ----- entry points ----------------------------------------------------------------------

/// Parse `src` into an [`Ast`] with spans, or every error found (at least one; at most a
/// handful, since later ones are mostly consequences of the first).
pub fn parse_ast(src: &str) -> Result<Ast, Vec<ParseError>> {
    let mut errors = Vec::new();
    let toks = lexer::lex(src, &mut errors);
    if errors.is_empty() && toks.len() == 1 {
        return Err(vec![ParseError { kind: ParseErrorKind::Empty, span: Span::new(0, src.len()) }]);
    }
    let mut parser = parser::Parser::new(src, toks, errors);
    let ast = parser.parse_all();
    let mut errors = std::mem::take(&mut parser.errors);
    // Lexical errors were found first; report everything in source order.
    errors.sort_by_key(|e| e.span.start);
    if errors.is_empty() {
        Ok(ast)
    } else {
        errors.truncate(parser::MAX_ERRORS);
        Err(errors)
    }
}

/// Parse `src` into an [`Expr`], or every error found. See the [module docs](self) for the
/// language.
pub fn parse(src: &str) -> Result<Expr, Vec<ParseError>> {
    parse_ast(src).map(|ast| ast.to_expr())
}
