//! Undefined parts of an expression as written: a divisor (or the base of a negative power)
//! that is identically zero, the argument of `log` or `unit` that is, once the caller's values
//! (a model's fixed coordinates) are put in and under the caller's assumptions.
//!
//! The tree is evaluated bottom-up with an explicit stack (no recursion over the input), the
//! values substituted at the leaves, so a divisor is tested as it is once they are in: `r - l`
//! with `r = l` is `l - l`, which the constructors would otherwise cancel against a numerator
//! `r - l` before anything could see it.

use std::collections::BTreeMap;

use super::{Ast, AstKind, BinOp, Callee, ParseError, ParseErrorKind, UndefinedPart};
use crate::{Assumptions, Expr, Func, Normalizer, Symbol};

/// Values put in for symbols before the parts of an expression are tested: each fixed
/// coordinate and its rates.
#[derive(Clone, Debug, Default)]
pub struct Substitution {
    values: BTreeMap<Symbol, Expr>,
}

impl Substitution {
    pub fn new<I: IntoIterator<Item = (Symbol, Expr)>>(values: I) -> Substitution {
        Substitution { values: values.into_iter().collect() }
    }

    pub fn get(&self, s: Symbol) -> Option<&Expr> {
        self.values.get(&s)
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// `r = l, z = 0`: the values of the symbols `part` names, in source order (each once),
    /// for a message about `part`.
    pub fn describe(&self, part: &Ast) -> String {
        let mut seen = Vec::new();
        for (s, _) in part.symbols_with_spans() {
            if let Some(v) = self.values.get(&s)
                && !seen.iter().any(|(t, _)| *t == s)
            {
                seen.push((s, v));
            }
        }
        seen.iter().map(|(s, v)| format!("{s} = {v}")).collect::<Vec<_>>().join(", ")
    }
}

/// The first undefined part of `ast` (innermost first, then left to right): a divisor `b` of
/// `a/b`, or a base `b` of `b^e` with `e` a negative constant, whose normal form under
/// `assumptions` is 0 (`1/0`, `x/(y - y)`, `1/(sqrt(x^2) - x)` with `x` positive), or an
/// argument of `log` or `unit` that is. Such an expression is undefined wherever its symbols
/// are, and [`Expr`]'s constructors would fold `0/0` or `0*(1/0)` to `0`: callers that take
/// expressions from users (the command line, model files) refuse it with this error.
/// [`parse`](super::parse) itself does not check (a printed `0^(-1)` reads back as written).
pub fn check_divisors(ast: &Ast, assumptions: &Assumptions) -> Result<(), ParseError> {
    check_divisors_where(ast, assumptions, &Substitution::default())
}

/// [`check_divisors`] with every symbol real (no assumptions).
pub fn check_divisors_real(ast: &Ast) -> Result<(), ParseError> {
    check_divisors(ast, &Assumptions::real())
}

/// [`check_divisors`] with `values` put in for their symbols first: a divisor `r - l` with
/// `r = l` is refused, with the values named in the message.
pub fn check_divisors_where(
    ast: &Ast,
    assumptions: &Assumptions,
    values: &Substitution,
) -> Result<(), ParseError> {
    let mut checker = Checker { assumptions, normalizer: None, values };
    checker.value(ast).map(drop)
}

/// Whether `e` is 0 wherever it is defined, under `assumptions`. `normalizer` is made on
/// the first test that needs it and kept for the next.
pub fn vanishes<'a>(e: &Expr, assumptions: &'a Assumptions, normalizer: &mut Option<Normalizer<'a>>) -> bool {
    if assumptions.positive_symbols().next().is_none() {
        return e.is_identically_zero();
    }
    if e.is_zero() {
        return true;
    }
    // Nonzero at one point where every symbol is positive (so the assumptions hold there):
    // nonzero under them. A value told from 0 by its error bound settles most divisors
    // without a normal form.
    let point = |s: Symbol| Some(1.0 + f64::from(s.order()) / 7.0 + (s.name().len() % 5) as f64 / 11.0);
    if let Ok((v, err)) = e.eval_with_error(&point)
        && v.abs() > err
    {
        return false;
    }
    // Zero as a real expression is zero under any assumption; declared signs make more
    // expressions vanish (`sqrt(x^2) - x` with `x` positive).
    normalizer.get_or_insert_with(|| Normalizer::new(assumptions)).normalize(e).is_zero()
}

struct Checker<'a> {
    assumptions: &'a Assumptions,
    /// Made on the first test that needs it (most divisors are told nonzero numerically).
    normalizer: Option<Normalizer<'a>>,
    values: &'a Substitution,
}

/// A step of the bottom-up walk.
enum Step<'a> {
    /// Push the node's children (or, for a leaf, its value).
    Enter(&'a Ast),
    /// The children's values are on the value stack: combine them.
    Exit(&'a Ast),
}

impl<'a> Checker<'a> {
    fn vanishes(&mut self, e: &Expr) -> bool {
        let assumptions = self.assumptions;
        vanishes(e, assumptions, &mut self.normalizer)
    }

    fn undefined(&self, part: &Ast, what: UndefinedPart) -> ParseError {
        ParseError {
            kind: ParseErrorKind::Undefined {
                what,
                part: if what == UndefinedPart::NoValue {
                    unfolded(part)
                } else {
                    part.to_expr().to_string()
                },
                at: self.values.describe(part),
            },
            span: part.span,
        }
    }

    /// `Err` when `part`, of value `value`, is zero.
    fn nonzero(&mut self, part: &Ast, value: &Expr, what: UndefinedPart) -> Result<(), ParseError> {
        if !self.vanishes(value) {
            return Ok(());
        }
        if what == UndefinedPart::Divisor && self.values.describe(part).is_empty() {
            // (the message of the common case, as it has always read)
            let divisor = part.to_expr().to_string();
            return Err(ParseError { kind: ParseErrorKind::DivisionByZero { divisor }, span: part.span });
        }
        Err(self.undefined(part, what))
    }

    /// The value of every node is settled here: the one place to refuse a value that is
    /// undefined in itself.
    fn settle(&mut self, node: &Ast, value: Expr) -> Result<Expr, ParseError> {
        // bottom-up, so the first node found undefined is the innermost one
        if value.contains_undefined() {
            return Err(self.undefined(node, UndefinedPart::NoValue));
        }
        Ok(value)
    }

    /// The value of `root` with the substitution made, each part tested on the way up.
    fn value(&mut self, root: &'a Ast) -> Result<Expr, ParseError> {
        let mut steps = vec![Step::Enter(root)];
        let mut values: Vec<Expr> = Vec::new();
        while let Some(step) = steps.pop() {
            let node = match step {
                Step::Enter(node) => {
                    let leaf = match &node.kind {
                        AstKind::Sym(s) => {
                            Some(self.values.get(*s).cloned().unwrap_or_else(|| node.to_expr()))
                        }
                        AstKind::Num(_) | AstKind::Pi => Some(node.to_expr()),
                        _ => None,
                    };
                    match leaf {
                        Some(v) => {
                            let v = self.settle(node, v)?;
                            values.push(v);
                        }
                        None => {
                            steps.push(Step::Exit(node));
                            let start = steps.len();
                            steps.extend(node.children().map(Step::Enter));
                            steps[start..].reverse();
                        }
                    }
                    continue;
                }
                Step::Exit(node) => node,
            };
            let n = node.children().count();
            let args = values.split_off(values.len() - n);
            let value = self.combine(node, args)?;
            let value = self.settle(node, value)?;
            values.push(value);
        }
        Ok(values.pop().expect("the root's value"))
    }

    /// The value of `node` from its children's values, testing divisors and arguments.
    fn combine(&mut self, node: &Ast, mut args: Vec<Expr>) -> Result<Expr, ParseError> {
        Ok(match &node.kind {
            AstKind::Num(_) | AstKind::Pi | AstKind::Sym(_) => unreachable!("leaves have no children"),
            AstKind::Neg(_) => Expr::neg(args.pop().expect("one operand")),
            AstKind::Sum(ops) => Expr::add(
                ops.iter()
                    .zip(args)
                    .map(|(o, v)| if o.op == BinOp::Sub { Expr::neg(v) } else { v })
                    .collect(),
            ),
            AstKind::Product(ops) => {
                let mut factors = Vec::with_capacity(ops.len());
                for (o, v) in ops.iter().zip(args) {
                    if o.op == BinOp::Div {
                        self.nonzero(&o.ast, &v, UndefinedPart::Divisor)?;
                        factors.push(Expr::powi(v, -1));
                    } else {
                        factors.push(v);
                    }
                }
                Expr::mul(factors)
            }
            AstKind::Pow(b, _) => {
                let exponent = args.pop().expect("an exponent");
                let base = args.pop().expect("a base");
                if exponent.as_num().is_some_and(|n| n < &num_rational::BigRational::from_integer(0.into())) {
                    self.nonzero(b, &base, UndefinedPart::Divisor)?;
                }
                Expr::pow(base, exponent)
            }
            AstKind::Call { func: Callee::Sqrt, .. } => Expr::sqrt(args.pop().expect("one argument")),
            AstKind::Call { func: Callee::Func(f), args: parts } => {
                match f {
                    Func::Log => self.nonzero(&parts[0], &args[0], UndefinedPart::LogArgument)?,
                    Func::Unit => self.nonzero(&parts[0], &args[0], UndefinedPart::UnitArgument)?,
                    _ => {}
                }
                Expr::call(*f, args)
            }
        })
    }
}

/// `node` as written one level down: its children folded (they have values), the node itself
/// not (its value is undefined, which says nothing of what was written).
fn unfolded(node: &Ast) -> String {
    let child = |a: &Ast| {
        let text = a.to_expr().to_string();
        if matches!(a.kind, AstKind::Num(_) | AstKind::Pi | AstKind::Sym(_) | AstKind::Call { .. }) {
            text
        } else {
            format!("({text})")
        }
    };
    match &node.kind {
        AstKind::Call { func, args } => {
            let args: Vec<String> = args.iter().map(|a| a.to_expr().to_string()).collect();
            format!("{}({})", func.name(), args.join(", "))
        }
        AstKind::Pow(b, e) => format!("{}^{}", child(b), child(e)),
        AstKind::Neg(a) => format!("-{}", child(a)),
        AstKind::Sum(ops) | AstKind::Product(ops) => {
            let mut text = String::new();
            for (i, o) in ops.iter().enumerate() {
                if i > 0 {
                    text.push_str(&format!(" {} ", o.op.symbol()));
                }
                text.push_str(&child(&o.ast));
            }
            text
        }
        AstKind::Num(_) | AstKind::Pi | AstKind::Sym(_) => node.to_expr().to_string(),
    }
}
