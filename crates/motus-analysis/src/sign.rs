//! Signs of expressions, decided symbolically where the normal form and the assumptions
//! prove them and otherwise at the parameter values; and the conditions that record the
//! decisions made at the values, so that a result says under which condition it holds.

use std::fmt;

use motus_expr::{BigInt, BigRational, Expr, Kind};
use num_traits::{One, Signed, Zero};

use crate::positivity::{Bound, proved_bound};
use crate::system::Ctx;

/// The sign of a real quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Sign {
    Negative,
    Zero,
    Positive,
}

/// How a sign is known.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Decided {
    /// For every value of the parameters (allowed by the assumptions).
    Proved(Sign),
    /// At the parameter values only: the result holds under a condition.
    ByValue(Sign),
    /// Neither: no proof and no values.
    Unknown,
}

impl Decided {
    pub fn sign(self) -> Option<Sign> {
        match self {
            Decided::Proved(s) | Decided::ByValue(s) => Some(s),
            Decided::Unknown => None,
        }
    }
}

/// A relation of an expression to zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Relation {
    Greater,
    GreaterOrEqual,
    Less,
    LessOrEqual,
    Equal,
    NotEqual,
}

impl Relation {
    pub fn symbol(self) -> &'static str {
        match self {
            Relation::Greater => ">",
            Relation::GreaterOrEqual => ">=",
            Relation::Less => "<",
            Relation::LessOrEqual => "<=",
            Relation::Equal => "=",
            Relation::NotEqual => "!=",
        }
    }

    /// The relation that says a quantity has this sign.
    pub fn of_sign(s: Sign) -> Relation {
        match s {
            Sign::Negative => Relation::Less,
            Sign::Zero => Relation::Equal,
            Sign::Positive => Relation::Greater,
        }
    }
}

/// `expr <relation> 0`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Constraint {
    pub expr: Expr,
    pub relation: Relation,
}

impl fmt::Display for Constraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {} 0", self.expr, self.relation.symbol())
    }
}

/// A conjunction of constraints on the parameters; empty means "always".
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Condition {
    pub constraints: Vec<Constraint>,
}

impl Condition {
    pub fn is_empty(&self) -> bool {
        self.constraints.is_empty()
    }

    /// Add a constraint unless it is already there.
    pub fn push(&mut self, c: Constraint) {
        if !self.constraints.contains(&c) {
            self.constraints.push(c);
        }
    }

    pub fn extend(&mut self, other: &Condition) {
        for c in &other.constraints {
            self.push(c.clone());
        }
    }

    /// `None` when empty.
    pub fn into_option(self) -> Option<Condition> {
        if self.is_empty() { None } else { Some(self) }
    }
}

impl fmt::Display for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, c) in self.constraints.iter().enumerate() {
            if i > 0 {
                f.write_str(" and ")?;
            }
            write!(f, "{c}")?;
        }
        Ok(())
    }
}

/// Relative size below which a value counts as zero: the expression's terms are evaluated
/// separately, and a sum that cancels to this fraction of their size is taken as exact
/// cancellation (`k_s/m - omega^2` at `omega = sqrt(k_s/m)`).
const ZERO_TOLERANCE: f64 = 1e-9;

impl Ctx<'_> {
    /// The sign of `e`: proved by the normal form and the assumptions, or else at the
    /// parameter values.
    pub fn decide(&mut self, e: &Expr) -> Decided {
        let nf = self.nf(e);
        if nf.is_zero() {
            return Decided::Proved(Sign::Zero);
        }
        if let Some(c) = nf.as_constant() {
            return Decided::Proved(if c.is_positive() { Sign::Positive } else { Sign::Negative });
        }
        let num = nf.numerator().to_expr();
        let den = nf.denominator().to_expr();
        // structure and assumptions (positivity.rs), the normal form as the second try
        let sys = self.sys;
        let proved =
            |x: &Expr, ctx: &mut Ctx<'_>| match proved_bound(&sys.assumptions, x, &mut |y| ctx.normal(y)) {
                Bound::Positive => Some(1),
                Bound::Negative => Some(-1),
                _ => None,
            };
        let by_parts = match (proved(&num, self), proved(&den, self)) {
            (Some(a), Some(b)) => Some(a * b),
            _ => None,
        };
        // the simplified form only when the others prove nothing (the e-graph is the cost)
        let proved_simplified = |ctx: &mut Ctx<'_>| {
            let simplified = ctx.simplify(e);
            proved(&simplified, ctx)
        };
        if let Some(s) = by_parts.or_else(|| proved(e, self)).or_else(|| proved_simplified(self)) {
            return Decided::Proved(if s > 0 { Sign::Positive } else { Sign::Negative });
        }
        match self.sign_at_values(&num, &den) {
            Some(s) => Decided::ByValue(s),
            None => Decided::Unknown,
        }
    }

    /// The sign of `num/den` at the parameter values, with cancellation of the numerator's
    /// terms to rounding taken as zero.
    fn sign_at_values(&self, num: &Expr, den: &Expr) -> Option<Sign> {
        let d = self.value(den)?;
        if d == 0.0 {
            return None;
        }
        let terms = match num.kind() {
            Kind::Add(ts) => ts.to_vec(),
            _ => vec![num.clone()],
        };
        let mut sum = 0.0;
        let mut scale = 0.0;
        for t in &terms {
            let v = self.value(t)?;
            sum += v;
            scale += v.abs();
        }
        let s = if sum.abs() <= ZERO_TOLERANCE * scale {
            Sign::Zero
        } else if (sum > 0.0) == (d > 0.0) {
            Sign::Positive
        } else {
            Sign::Negative
        };
        Some(s)
    }

    /// A constraint that says `e` has the sign `s`, simplified for reading. An equality
    /// `e = 0` is stated by the numerator of `e` when its denominator has a proved sign,
    /// divided by the numerator's numeric content with the first term's sign (`-c/(2*m) = 0`
    /// reads `c = 0`, `k_s/m - 4 = 0` reads `k_s - 4*m = 0`).
    pub fn constraint(&mut self, e: &Expr, s: Sign) -> Constraint {
        let expr = match s {
            Sign::Zero => self.zero_form(e),
            _ => self.simplify(e),
        };
        Constraint { expr, relation: Relation::of_sign(s) }
    }

    fn zero_form(&mut self, e: &Expr) -> Expr {
        let nf = self.nf(e);
        let den = nf.denominator().to_expr();
        let a = &self.sys.assumptions;
        if !(a.proves_positive(&den) || a.proves_negative(&den)) {
            return self.simplify(e);
        }
        let mut num = nf.numerator().to_expr();
        // negative powers of positive symbols (the normal form keeps `c/m` as one monomial)
        let mut inverse: Vec<(Expr, i64)> = Vec::new();
        let terms = match num.kind() {
            Kind::Add(ts) => ts.to_vec(),
            _ => vec![num.clone()],
        };
        for t in &terms {
            let factors = match t.kind() {
                Kind::Mul(fs) => fs.to_vec(),
                _ => vec![t.clone()],
            };
            for f in factors {
                if let Kind::Pow(b, x) = f.kind()
                    && b.as_sym().is_some()
                    && a.proves_positive(b)
                    && let Some(k) = x.as_num().filter(|k| k.is_integer() && k.is_negative())
                {
                    let k = -k.to_integer().to_string().parse::<i64>().unwrap_or(0);
                    match inverse.iter_mut().find(|(s, _)| s == b) {
                        Some(e) => e.1 = e.1.max(k),
                        None => inverse.push((b.clone(), k)),
                    }
                }
            }
        }
        if !inverse.is_empty() {
            let mut scaled = num.clone();
            for (b, k) in inverse {
                scaled = scaled * Expr::powi(b, k);
            }
            num = self.normal(&scaled);
        }
        let terms = match num.kind() {
            Kind::Add(ts) => ts.to_vec(),
            _ => vec![num.clone()],
        };
        let coefficients: Vec<BigRational> = terms.iter().map(|t| t.split_coefficient().0).collect();
        let gcd = |mut a: BigInt, mut b: BigInt| {
            while !b.is_zero() {
                let r = &a % &b;
                a = b;
                b = r;
            }
            a.abs()
        };
        let (mut n, mut d) = (BigInt::zero(), BigInt::one());
        for c in &coefficients {
            n = gcd(n, c.numer().clone());
            d = &d / gcd(d.clone(), c.denom().clone()) * c.denom();
        }
        if n.is_zero() {
            return self.simplify(e);
        }
        let mut content = BigRational::new(n, d);
        if coefficients[0].is_negative() {
            content = -content;
        }
        self.simplify(&(num / Expr::num(content)))
    }

    /// Record in `cond` what a decision at the values assumed.
    pub fn record(&mut self, cond: &mut Condition, e: &Expr, d: Decided) {
        if let Decided::ByValue(s) = d {
            let c = self.constraint(e, s);
            cond.push(c);
        }
    }
}
