//! What is known about each e-class: its exact value when it is a constant, its sign, and
//! whether it is defined everywhere. Rule guards read these facts; they never look at syntax.
//!
//! Every fact holds for every member of the class *wherever that member is defined*, and the
//! rules keep the domain of definition of a class unchanged, so facts can be merged by "or".
//! `total` is the one fact about the domain itself: the class is defined at every point that
//! the assumptions allow (sums, products, integer powers, `sin`, `exp`, … of symbols); a rule
//! that drops a subterm (`sin(x)^2 + cos(x)^2 => 1`) needs the dropped part to be total.

use egg::{Analysis, DidMerge, EGraph, Id, Language};
use motus_expr::{Assumptions, BigInt, BigRational};
use num_traits::{One, Signed, ToPrimitive, Zero};

use super::language::{Constant, Math};

/// The e-graph of the simplifier.
pub type MathGraph = EGraph<Math, Facts>;

/// Facts about one e-class. Each flag is a sound, incomplete proof; `false` means "unknown".
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ClassFacts {
    /// The exact value, when the class is a rational constant.
    pub constant: Option<BigRational>,
    /// `> 0` wherever defined.
    pub positive: bool,
    /// `< 0` wherever defined.
    pub negative: bool,
    /// `>= 0` wherever defined.
    pub nonnegative: bool,
    /// `!= 0` wherever defined.
    pub nonzero: bool,
    /// Defined at every point the assumptions allow.
    pub total: bool,
}

impl ClassFacts {
    pub(crate) fn of_constant(c: BigRational) -> ClassFacts {
        ClassFacts {
            positive: c.is_positive(),
            negative: c.is_negative(),
            nonnegative: !c.is_negative(),
            nonzero: !c.is_zero(),
            total: true,
            constant: Some(c),
        }
    }

    /// Close the flags under their implications.
    fn closed(mut self) -> ClassFacts {
        self.nonnegative |= self.positive;
        self.nonzero |= self.positive || self.negative;
        self
    }

    fn nonpositive(&self) -> bool {
        self.negative || self.constant.as_ref().is_some_and(Zero::is_zero)
    }
}

/// The analysis: the symbols' assumptions, and the facts of each class.
#[derive(Clone, Debug, Default)]
pub struct Facts {
    pub assumptions: Assumptions,
}

impl Facts {
    pub fn new(assumptions: Assumptions) -> Facts {
        Facts { assumptions }
    }
}

impl Analysis<Math> for Facts {
    type Data = ClassFacts;

    fn make(egraph: &mut MathGraph, enode: &Math, _id: Id) -> ClassFacts {
        let f = |id: &Id| &egraph[*id].data;
        let facts = match enode {
            Math::Num(c) => return ClassFacts::of_constant(c.0.clone()),
            Math::Pi => ClassFacts { positive: true, total: true, ..ClassFacts::default() },
            Math::Sym(s) => ClassFacts {
                positive: egraph.analysis.assumptions.is_positive(s.0),
                total: true,
                ..ClassFacts::default()
            },
            Math::Add([a, b]) => add_facts(f(a), f(b)),
            Math::Mul([a, b]) => mul_facts(f(a), f(b)),
            Math::Pow([a, b]) => pow_facts(f(a), f(b)),
            _ => {
                let (func, args) = enode.as_call().expect("every other node is a call");
                call_facts(func, &args.iter().map(f).collect::<Vec<_>>())
            }
        };
        facts.closed()
    }

    fn merge(&mut self, to: &mut ClassFacts, from: ClassFacts) -> DidMerge {
        let before = to.clone();
        debug_assert!(
            to.constant.is_none() || from.constant.is_none() || to.constant == from.constant,
            "merged classes with different constants {:?} and {:?}",
            to.constant,
            from.constant
        );
        if to.constant.is_none() {
            to.constant = from.constant.clone();
        }
        to.positive |= from.positive;
        to.negative |= from.negative;
        to.nonnegative |= from.nonnegative;
        to.nonzero |= from.nonzero;
        to.total |= from.total;
        DidMerge(*to != before, *to != from)
    }

    fn modify(egraph: &mut MathGraph, id: Id) {
        if let Some(c) = egraph[id].data.constant.clone() {
            let leaf = egraph.add(Math::Num(Constant(c)));
            egraph.union(id, leaf);
            // A constant class needs no other representation: pruning keeps the graph small.
            let id = egraph.find(id);
            egraph[id].nodes.retain(|n| n.is_leaf());
        }
    }
}

fn add_facts(a: &ClassFacts, b: &ClassFacts) -> ClassFacts {
    if let (Some(x), Some(y)) = (&a.constant, &b.constant) {
        return ClassFacts::of_constant(x + y);
    }
    ClassFacts {
        constant: None,
        positive: (a.positive && b.nonnegative) || (a.nonnegative && b.positive),
        negative: (a.negative && b.nonpositive()) || (a.nonpositive() && b.negative),
        nonnegative: a.nonnegative && b.nonnegative,
        nonzero: false,
        total: a.total && b.total,
    }
}

fn mul_facts(a: &ClassFacts, b: &ClassFacts) -> ClassFacts {
    match (&a.constant, &b.constant) {
        (Some(x), Some(y)) => return ClassFacts::of_constant(x * y),
        // `0*x = 0` only where `x` is defined: fold only when it is defined everywhere
        (Some(z), _) if z.is_zero() && b.total => return ClassFacts::of_constant(BigRational::zero()),
        (_, Some(z)) if z.is_zero() && a.total => return ClassFacts::of_constant(BigRational::zero()),
        _ => {}
    }
    ClassFacts {
        constant: None,
        positive: (a.positive && b.positive) || (a.negative && b.negative),
        negative: (a.positive && b.negative) || (a.negative && b.positive),
        nonnegative: (a.nonnegative && b.nonnegative) || (a.nonpositive() && b.nonpositive()),
        nonzero: a.nonzero && b.nonzero,
        total: a.total && b.total,
    }
}

fn pow_facts(base: &ClassFacts, exp: &ClassFacts) -> ClassFacts {
    if let (Some(b), Some(e)) = (&base.constant, &exp.constant)
        && let Some(v) = fold_power(b, e)
    {
        return ClassFacts::of_constant(v);
    }
    let Some(e) = &exp.constant else {
        // a real power of something positive; otherwise nothing is known
        return ClassFacts {
            positive: base.positive,
            total: base.positive && base.total && exp.total,
            ..ClassFacts::default()
        };
    };
    let odd_root = odd_denominator(e);
    let even_numer = is_even(e.numer());
    let defined_at_zero = e.is_positive();
    // Odd roots of negative numbers are real in `Expr::eval` but not in every evaluator (the
    // principal branch is complex, `f64::powf` gives NaN): only integer powers count as
    // defined below zero.
    let defined_below_zero = e.is_integer();
    ClassFacts {
        constant: None,
        positive: base.positive || (even_numer && odd_root && base.nonzero),
        negative: base.negative && odd_root && !even_numer,
        // an even-denominator root is never negative, an even power of an odd root neither
        nonnegative: base.nonnegative || !odd_root || even_numer,
        // `b^e` with `e < 0` is never zero
        nonzero: base.nonzero || e.is_negative(),
        total: base.total && (defined_at_zero || base.nonzero) && (defined_below_zero || base.nonnegative),
    }
}

fn call_facts(func: motus_expr::Func, args: &[&ClassFacts]) -> ClassFacts {
    use motus_expr::Func;
    let a = args[0];
    // switching functions and conditions: opaque (only `step` is known nonnegative)
    if func.is_condition() || matches!(func, Func::Min | Func::Max | Func::If) {
        return ClassFacts::default();
    }
    if func == Func::Step {
        return ClassFacts { nonnegative: true, total: a.total, ..ClassFacts::default() };
    }
    if let Some(c) = &a.constant
        && let Some(v) = fold_call(func, c)
    {
        return ClassFacts::of_constant(v);
    }
    let odd = |f: ClassFacts| ClassFacts {
        positive: a.positive,
        negative: a.negative,
        nonnegative: a.nonnegative,
        nonzero: a.nonzero,
        ..f
    };
    let total = a.total;
    match func {
        Func::Sin | Func::Cos => ClassFacts { total, ..ClassFacts::default() },
        Func::Atan | Func::Sinh | Func::Tanh | Func::Sign => {
            odd(ClassFacts { total, ..ClassFacts::default() })
        }
        Func::Asin => odd(ClassFacts::default()),
        Func::Acos => ClassFacts { nonnegative: true, ..ClassFacts::default() },
        Func::Cosh | Func::Exp => ClassFacts { positive: true, total, ..ClassFacts::default() },
        Func::Abs => ClassFacts { positive: a.nonzero, nonnegative: true, total, ..ClassFacts::default() },
        Func::Log => ClassFacts { total: a.total && a.positive, ..ClassFacts::default() },
        // `tan` has poles; `atan2(0, 0)` is undefined; vector functions are opaque
        Func::Tan | Func::Atan2 | Func::Dot | Func::Cross | Func::Norm | Func::Unit => ClassFacts::default(),
        _ => ClassFacts::default(),
    }
}

/// Whether a rational exponent has an odd denominator, so that its power of a negative number
/// is real (motus evaluates `(-8)^(1/3)` as `-2`).
pub fn odd_denominator(e: &BigRational) -> bool {
    !is_even(e.denom())
}

pub fn is_even(n: &BigInt) -> bool {
    (n % 2u32).is_zero()
}

/// Exact powers of rationals, kept small: integer exponents up to 64 (never `0^-n`), and
/// rational exponents of nonnegative numbers whose root is exact.
pub fn fold_power(b: &BigRational, e: &BigRational) -> Option<BigRational> {
    if b.is_zero() {
        return e.is_positive().then(BigRational::zero);
    }
    if b.is_one() {
        return Some(BigRational::one());
    }
    let p = e.numer().to_i32().filter(|p| p.unsigned_abs() <= 64)?;
    let q = e.denom().to_u32().filter(|q| *q <= 64)?;
    let root = |n: &BigInt| -> Option<BigInt> {
        let r = n.nth_root(q);
        (num_traits::pow(r.clone(), q as usize) == *n).then_some(r)
    };
    let base = if q == 1 {
        b.clone()
    } else if b.is_negative() {
        // as the motus constructors: no real roots of negative numbers
        return None;
    } else {
        BigRational::new(root(b.numer())?, root(b.denom())?)
    };
    // keep constants readable: no huge numerators or denominators
    if base.numer().bits() * u64::from(p.unsigned_abs()) > 256
        || base.denom().bits() * u64::from(p.unsigned_abs()) > 256
    {
        return None;
    }
    Some(num_traits::pow::Pow::pow(&base, p))
}

/// The exact values of functions at rational points, as the motus constructors fold them.
fn fold_call(func: motus_expr::Func, c: &BigRational) -> Option<BigRational> {
    use motus_expr::Func;
    let zero = c.is_zero();
    Some(match func {
        Func::Sin | Func::Tan | Func::Asin | Func::Atan | Func::Sinh | Func::Tanh if zero => {
            BigRational::zero()
        }
        Func::Cos | Func::Cosh | Func::Exp if zero => BigRational::one(),
        Func::Log if c.is_one() => BigRational::zero(),
        Func::Abs => c.abs(),
        Func::Sign => c.signum(),
        _ => return None,
    })
}
