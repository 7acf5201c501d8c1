//! The e-graph language: motus expressions with binary `+` and `*`, and the conversions from
//! and to [`Expr`].
//!
//! A sum or product of n operands becomes a right-leaning chain of n-1 binary nodes; `-x` is
//! `(* -1 x)` and `x/y` is `(* x (pow y -1))`, exactly as motus represents them. The way back
//! goes through the motus constructors, so the result is canonical again (flattened, sorted,
//! constants folded).

use std::collections::HashMap;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::str::FromStr;

use egg::{Id, RecExpr, define_language};
use motus_expr::{BigInt, BigRational, Expr, Func, Kind, Symbol};
use num_traits::{Signed, Zero};

/// An exact rational constant, written `3`, `-1` or `3/2` in patterns.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Constant(pub BigRational);

impl FromStr for Constant {
    type Err = ();

    fn from_str(s: &str) -> Result<Constant, ()> {
        let (numer, denom) = match s.split_once('/') {
            Some((n, d)) => (n, d),
            None => (s, "1"),
        };
        let digits = |t: &str| {
            let t = t.strip_prefix('-').unwrap_or(t);
            !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit())
        };
        if !digits(numer) || !digits(denom) {
            return Err(());
        }
        let numer: BigInt = numer.parse().map_err(|_| ())?;
        let denom: BigInt = denom.parse().map_err(|_| ())?;
        if denom.is_zero() {
            return Err(());
        }
        Ok(Constant(BigRational::new(numer, denom)))
    }
}

impl fmt::Display for Constant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// A motus symbol as an e-graph leaf, written `phi''`.
///
/// Hashed by name and derivative order rather than by the process-local id of the symbol, so
/// that hashing is the same in every process, whatever order the symbols were created in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Sym(pub Symbol);

impl Hash for Sym {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.0.name().hash(state);
        self.0.order().hash(state);
    }
}

impl FromStr for Sym {
    type Err = ();

    fn from_str(s: &str) -> Result<Sym, ()> {
        let name = s.trim_end_matches('\'');
        let order = u8::try_from(s.len() - name.len()).map_err(|_| ())?;
        let mut chars = name.chars();
        let starts_well = chars.next().is_some_and(|c| c.is_alphabetic() || c == '_');
        if !starts_well || !chars.all(|c| c.is_alphanumeric() || c == '_') {
            return Err(());
        }
        Ok(Sym(Symbol::with_order(name, order)))
    }
}

impl fmt::Display for Sym {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

define_language! {
    /// Nodes of the e-graph. Every function of [`Func`] has its own node; the vector ones are
    /// opaque (no rule looks inside them), and so are the switching functions and conditions
    /// (no rule has them on either side; their arguments are rewritten like any value, which
    /// keeps every point where a branch is defined).
    pub enum Math {
        "+" = Add([Id; 2]),
        "*" = Mul([Id; 2]),
        "pow" = Pow([Id; 2]),
        "sin" = Sin(Id),
        "cos" = Cos(Id),
        "tan" = Tan(Id),
        "asin" = Asin(Id),
        "acos" = Acos(Id),
        "atan" = Atan(Id),
        "atan2" = Atan2([Id; 2]),
        "sinh" = Sinh(Id),
        "cosh" = Cosh(Id),
        "tanh" = Tanh(Id),
        "exp" = Exp(Id),
        "log" = Log(Id),
        "abs" = Abs(Id),
        "sign" = Sign(Id),
        "dot" = Dot([Id; 2]),
        "cross" = Cross([Id; 2]),
        "norm" = Norm(Id),
        "unit" = Unit(Id),
        "step" = Step(Id),
        "min" = Min([Id; 2]),
        "max" = Max([Id; 2]),
        "if" = If([Id; 3]),
        "<" = Less([Id; 2]),
        "<=" = LessEq([Id; 2]),
        "and" = And([Id; 2]),
        "or" = Or([Id; 2]),
        "pi" = Pi,
        Num(Constant),
        Sym(Sym),
    }
}

impl Math {
    /// The function node for `func` applied to `args` (of the right arity).
    pub fn call(func: Func, args: &[Id]) -> Math {
        let one = || args[0];
        let two = || [args[0], args[1]];
        match func {
            Func::Sin => Math::Sin(one()),
            Func::Cos => Math::Cos(one()),
            Func::Tan => Math::Tan(one()),
            Func::Asin => Math::Asin(one()),
            Func::Acos => Math::Acos(one()),
            Func::Atan => Math::Atan(one()),
            Func::Atan2 => Math::Atan2(two()),
            Func::Sinh => Math::Sinh(one()),
            Func::Cosh => Math::Cosh(one()),
            Func::Tanh => Math::Tanh(one()),
            Func::Exp => Math::Exp(one()),
            Func::Log => Math::Log(one()),
            Func::Abs => Math::Abs(one()),
            Func::Sign => Math::Sign(one()),
            Func::Dot => Math::Dot(two()),
            Func::Cross => Math::Cross(two()),
            Func::Norm => Math::Norm(one()),
            Func::Unit => Math::Unit(one()),
            Func::Step => Math::Step(one()),
            Func::Min => Math::Min(two()),
            Func::Max => Math::Max(two()),
            Func::If => Math::If([args[0], args[1], args[2]]),
            Func::Less => Math::Less(two()),
            Func::LessEq => Math::LessEq(two()),
            Func::And => Math::And(two()),
            Func::Or => Math::Or(two()),
        }
    }

    /// The function of a call node and its arguments.
    pub fn as_call(&self) -> Option<(Func, &[Id])> {
        let func = match self {
            Math::Add(_) | Math::Mul(_) | Math::Pow(_) | Math::Pi | Math::Num(_) | Math::Sym(_) => {
                return None;
            }
            Math::Sin(_) => Func::Sin,
            Math::Cos(_) => Func::Cos,
            Math::Tan(_) => Func::Tan,
            Math::Asin(_) => Func::Asin,
            Math::Acos(_) => Func::Acos,
            Math::Atan(_) => Func::Atan,
            Math::Atan2(_) => Func::Atan2,
            Math::Sinh(_) => Func::Sinh,
            Math::Cosh(_) => Func::Cosh,
            Math::Tanh(_) => Func::Tanh,
            Math::Exp(_) => Func::Exp,
            Math::Log(_) => Func::Log,
            Math::Abs(_) => Func::Abs,
            Math::Sign(_) => Func::Sign,
            Math::Dot(_) => Func::Dot,
            Math::Cross(_) => Func::Cross,
            Math::Norm(_) => Func::Norm,
            Math::Unit(_) => Func::Unit,
            Math::Step(_) => Func::Step,
            Math::Min(_) => Func::Min,
            Math::Max(_) => Func::Max,
            Math::If(_) => Func::If,
            Math::Less(_) => Func::Less,
            Math::LessEq(_) => Func::LessEq,
            Math::And(_) => Func::And,
            Math::Or(_) => Func::Or,
        };
        Some((func, egg::Language::children(self)))
    }
}

/// The e-graph form of `e`. Shared subexpressions are converted once.
pub fn to_rec(e: &Expr) -> RecExpr<Math> {
    let mut rec = RecExpr::default();
    let mut memo = HashMap::new();
    add_expr(&mut rec, &mut memo, e);
    rec
}

fn add_expr(rec: &mut RecExpr<Math>, memo: &mut HashMap<Expr, Id>, e: &Expr) -> Id {
    if let Some(&id) = memo.get(e) {
        return id;
    }
    let id = match e.kind() {
        Kind::Num(n) => rec.add(Math::Num(Constant(n.clone()))),
        Kind::Pi => rec.add(Math::Pi),
        // an opaque symbol of its own: `egraph_simplify` never runs on an undefined value
        // (rules such as `x - x = 0` would make it a number)
        Kind::Undefined => rec.add(Math::Sym(Sym(motus_expr::Symbol::new("undefined")))),
        Kind::Sym(s) => rec.add(Math::Sym(Sym(*s))),
        Kind::Add(terms) => fold_binary(rec, memo, terms, Math::Add),
        Kind::Mul(factors) => fold_binary(rec, memo, factors, Math::Mul),
        Kind::Pow(b, x) => {
            let b = add_expr(rec, memo, b);
            let x = add_expr(rec, memo, x);
            rec.add(Math::Pow([b, x]))
        }
        Kind::Call(func, args) => {
            let ids: Vec<Id> = args.iter().map(|a| add_expr(rec, memo, a)).collect();
            rec.add(Math::call(*func, &ids))
        }
    };
    memo.insert(e.clone(), id);
    id
}

/// `[a, b, c]` as `(op a (op b c))`.
fn fold_binary(
    rec: &mut RecExpr<Math>,
    memo: &mut HashMap<Expr, Id>,
    operands: &[Expr],
    op: fn([Id; 2]) -> Math,
) -> Id {
    let ids: Vec<Id> = operands.iter().map(|x| add_expr(rec, memo, x)).collect();
    let (last, rest) = ids.split_last().expect("sums and products have operands");
    rest.iter().rev().fold(*last, |acc, &id| rec.add(op([id, acc])))
}

/// The motus expression of an e-graph term, rebuilt through the canonicalising constructors;
/// `None` when a constructor would change the term's domain of definition.
///
/// The constructors fold `0*x` to `0`, `x^0` and `1^x` to `1`, and `(x^a)^n` to `x^(a*n)`,
/// which are identities only where the left side is defined: `0/y` is undefined at `y = 0`,
/// `(y^-1)^-1` too, `sqrt(x)^2` for `x < 0`. The e-graph keeps such terms when it cannot
/// prove them defined (and extraction avoids them), so when one is all a class has, the
/// term cannot be written as a motus expression with its domain.
pub fn from_rec(rec: &RecExpr<Math>) -> Option<Expr> {
    let mut built: Vec<Expr> = Vec::with_capacity(rec.len());
    for node in rec.iter() {
        let arg = |id: &Id| built[usize::from(*id)].clone();
        let e = match node {
            Math::Num(c) => Expr::num(c.0.clone()),
            Math::Pi => Expr::pi(),
            Math::Sym(s) => Expr::sym(s.0),
            Math::Add([a, b]) => Expr::add(vec![arg(a), arg(b)]),
            Math::Mul([a, b]) => {
                let (a, b) = (arg(a), arg(b));
                let absorbs = |z: &Expr, x: &Expr| z.is_zero() && x.as_num().is_none();
                if absorbs(&a, &b) || absorbs(&b, &a) {
                    return None;
                }
                Expr::mul(vec![a, b])
            }
            Math::Pow([a, b]) => {
                let (a, b) = (arg(a), arg(b));
                let folds_to_one =
                    (b.is_zero() && a.as_num().is_none()) || (a.is_one() && b.as_num().is_none());
                let widens = b.as_num().is_some_and(|n| n.is_integer() && power_fold_widens(&a, n));
                if folds_to_one || widens {
                    return None;
                }
                Expr::pow(a, b)
            }
            _ => {
                let (func, ids) = node.as_call().expect("every other node is a call");
                Expr::call(func, ids.iter().map(arg).collect())
            }
        };
        built.push(e);
    }
    built.pop()
}

/// Whether `Expr::pow(base, n)` for an integer `n` is defined somewhere `base^n` is not: it
/// distributes over products and turns `(x^a)^n` into `x^(a*n)`, which is defined at `x = 0`
/// when `a, n < 0`, and below zero when `a` has an even denominator but `a*n` has not.
fn power_fold_widens(base: &Expr, n: &BigRational) -> bool {
    let odd_denominator = |q: &BigRational| !(q.denom() % 2u32).is_zero();
    match base.kind() {
        Kind::Mul(factors) => factors.iter().any(|f| power_fold_widens(f, n)),
        Kind::Pow(_, a) => a.as_num().is_some_and(|a| {
            (a.is_negative() && n.is_negative()) || (!odd_denominator(a) && odd_denominator(&(a * n)))
        }),
        _ => false,
    }
}
