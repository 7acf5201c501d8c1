//! Expressions lowered into the value graph: sums, products, powers and calls as
//! operations on earlier values (signs absorbed where exact, `sin`/`cos` of a negated angle
//! read off the angle's own), each `Expr` node memoised.

use motus_expr::{BigRational, Expr, Func, Kind, Symbol};
use num_traits::{Signed, ToPrimitive, Zero};

use super::{Key, MAX_INLINE_POWER, Node, TapeBuilder, Value};
use crate::CompileError;
use crate::tape::Op;

impl TapeBuilder {
    pub(super) fn lower(&mut self, e: &Expr) -> Result<Value, CompileError> {
        if let Some(v) = self.memo.get(e) {
            return Ok(*v);
        }
        let v = match e.kind() {
            Kind::Num(n) => self.rational(n)?,
            Kind::Pi => self.constant(std::f64::consts::PI),
            // the undefined value is NaN, what f64 arithmetic gives for `0/0`: it propagates to
            // every output that depends on it (a solver stops on it). Derivations and
            // `motus codegen` refuse undefined expressions before they get here.
            Kind::Undefined => self.constant(f64::NAN),
            Kind::Sym(s) => self.lookup(*s)?,
            Kind::Add(_) => {
                let (negative, v) = self.signed(e)?;
                if negative { self.op1(Op::Neg, v)? } else { v }
            }
            Kind::Mul(factors) => self.product(factors, true)?.1,
            Kind::Pow(b, x) => match x.as_num() {
                Some(n) => {
                    let b = self.power_base(b, n)?;
                    self.power(b, n)?
                }
                None => {
                    let (b, x) = (self.lower(b)?, self.lower(x)?);
                    self.op(Op::Powf, b, x)?
                }
            },
            Kind::Call(func, args) => self.call(*func, args, e)?,
        };
        if self.share {
            self.memo.insert(e.clone(), v);
        }
        Ok(v)
    }

    fn lookup(&self, s: Symbol) -> Result<Value, CompileError> {
        if let Some(v) = self.symbols.get(&s) {
            return Ok(*v);
        }
        let known: Vec<Symbol> = self.inputs.symbols().collect();
        let names: Vec<String> = known.iter().map(Symbol::to_string).collect();
        let suggestion = motus_expr::suggest::nearest(&s.to_string(), names.iter())
            .and_then(|n| known.iter().copied().find(|k| k.to_string() == *n));
        let higher_derivative =
            s.order() > 0 && self.inputs.states.iter().any(|q| q.name() == s.name() && q.order() < s.order());
        Err(CompileError::UnknownSymbol {
            symbol: s,
            output: self.context.clone(),
            suggestion,
            higher_derivative,
        })
    }

    fn rational(&mut self, n: &BigRational) -> Result<Value, CompileError> {
        match n.to_f64() {
            Some(f) if f.is_finite() => Ok(self.constant(f)),
            _ => Err(CompileError::OutOfRange(n.clone())),
        }
    }

    /// A sum or product as a sign and a magnitude (`-2*x` is `(true, 2*x)`), so that sums
    /// subtract instead of adding negations; any other expression is positive.
    fn signed(&mut self, e: &Expr) -> Result<(bool, Value), CompileError> {
        if let Some(v) = self.signed_memo.get(e) {
            return Ok(*v);
        }
        let v = match e.kind() {
            Kind::Add(terms) => self.sum(terms)?,
            Kind::Mul(factors) => self.product(factors, false)?,
            Kind::Num(n) if n.is_negative() => (true, self.rational(&-n)?),
            _ => (false, self.lower(e)?),
        };
        if self.share {
            self.signed_memo.insert(e.clone(), v);
        }
        Ok(v)
    }

    /// Terms folded left to right in the expression's order (as `motus_expr` evaluates them),
    /// those that depend on the time or the state first and the sum of the others (computed
    /// once per parameter values) last; the sign of a negative running sum is kept aside:
    /// `-a - b` is `-(a + b)`.
    fn sum(&mut self, terms: &[Expr]) -> Result<(bool, Value), CompileError> {
        let (mut varying, mut invariant) = (None, None);
        for t in terms {
            let term = self.signed(t)?;
            if self.is_varying(term.1) {
                varying = Some(self.accumulate(varying, term)?);
            } else {
                invariant = Some(self.accumulate(invariant, term)?);
            }
        }
        let total = match (varying, invariant) {
            (Some(v), Some(i)) => Some(self.accumulate(Some(v), i)?),
            (v, i) => v.or(i),
        };
        Ok(total.unwrap_or((false, self.constant(0.0))))
    }

    /// `acc ± term`, signs kept aside.
    fn accumulate(
        &mut self,
        acc: Option<(bool, Value)>,
        term: (bool, Value),
    ) -> Result<(bool, Value), CompileError> {
        let (neg, v) = term;
        Ok(match acc {
            None => (neg, v),
            Some((false, a)) => (false, self.op(if neg { Op::Sub } else { Op::Add }, a, v)?),
            Some((true, a)) if neg => (true, self.op(Op::Add, a, v)?),
            Some((true, a)) => (false, self.op(Op::Sub, v, a)?),
        })
    }

    /// A product as a quotient, `n * c / d`: `n` the factors with positive exponents that
    /// depend on the time or the state, `d` those with negative exponents, and `c` the quotient
    /// of all other factors, constants and parameters (`g*sin(x)/l` is `sin(x) * (g/l)`, with
    /// `g/l` computed once per parameter values). Factors multiply in the expression's order,
    /// and `c` comes last, so that `x*y` is shared by `x*y` and `2*x*y`. With `absorb_sign`,
    /// a negative sign goes into `c` (`-g/l*sin(x)` is `sin(x) * -(g/l)`: exact, and one
    /// instruction less per call); else it is returned, for a sum to subtract.
    fn product(&mut self, factors: &[Expr], absorb_sign: bool) -> Result<(bool, Value), CompileError> {
        let (mut numer, mut denom) = (Vec::with_capacity(factors.len()), Vec::new());
        let (mut inv_numer, mut inv_denom) = (Vec::new(), Vec::new());
        let mut negative = false;
        for f in factors {
            let (v, divides) = match f.kind() {
                Kind::Num(c) => {
                    negative ^= c.is_negative();
                    (self.rational(&c.abs())?, false)
                }
                // a negative sum's sign joins the product's (exact: `(-s)*c` is `s*(-c)`), so
                // that `(-a - b)/m` is `(a + b) * -(1/m)`, the negation computed once
                Kind::Add(_) => {
                    let (neg, v) = self.signed(f)?;
                    negative ^= neg;
                    (v, false)
                }
                Kind::Pow(b, x) if x.as_num().is_some_and(Signed::is_negative) => {
                    let n = -x.as_num().expect("numeric exponent");
                    let b = self.power_base(b, &n)?;
                    (self.power(b, &n)?, true)
                }
                _ => (self.lower(f)?, false),
            };
            match (self.is_varying(v), divides) {
                (true, false) => numer.push(v),
                (true, true) => denom.push(v),
                (false, false) => inv_numer.push(v),
                (false, true) => inv_denom.push(v),
            }
        }
        let inv_numer = self.fold(Op::Mul, &inv_numer)?;
        let inv_denom = self.fold(Op::Mul, &inv_denom)?;
        let mut invariant = self.quotient(inv_numer, inv_denom)?;
        if negative && absorb_sign {
            invariant = self.op1(Op::Neg, invariant)?;
            negative = false;
        }
        numer.push(invariant);
        let numer = self.fold(Op::Mul, &numer)?;
        let denom = self.fold(Op::Mul, &denom)?;
        Ok((negative, self.quotient(numer, denom)?))
    }

    /// `n / d`, either missing standing for 1.
    fn quotient(&mut self, n: Option<Value>, d: Option<Value>) -> Result<Value, CompileError> {
        Ok(match (n, d) {
            (Some(n), None) => n,
            (Some(n), Some(d)) => self.op(Op::Div, n, d)?,
            (None, Some(d)) => {
                let one = self.constant(1.0);
                self.op(Op::Div, one, d)?
            }
            (None, None) => self.constant(1.0),
        })
    }

    fn fold(&mut self, op: Op, values: &[Value]) -> Result<Option<Value>, CompileError> {
        let mut acc: Option<Value> = None;
        for v in values {
            acc = Some(match acc {
                None => *v,
                Some(a) => self.op(op, a, *v)?,
            });
        }
        Ok(acc)
    }

    /// The base of `b^n` lowered. For an even integer `n` the sign of the base does not matter,
    /// and it is taken in one orientation: `(x2 - x1)^2` is computed as `(x1 - x2)^2` (the
    /// operand of the lower value number first: the same in a builder that does not share) and `(-u)^2` as `u^2`, so that the length of a spring between two
    /// particles, `sqrt((x1 - x2)^2 + ...)` in one equation and `sqrt((x2 - x1)^2 + ...)` in the
    /// other, is one value. Exact: `a - b` rounds to exactly `-(b - a)` (round to nearest is
    /// symmetric), and a square loses the sign, so no bit of any result changes.
    fn power_base(&mut self, b: &Expr, n: &BigRational) -> Result<Value, CompileError> {
        let even = n.is_integer() && n.numer().to_i32().is_some_and(|p| p != 0 && p % 2 == 0);
        if !even {
            return self.lower(b);
        }
        let (_, v) = self.signed(b)?;
        Ok(match self.node(v) {
            Node::Op(Op::Sub, x, y) if self.number[y.0 as usize] < self.number[x.0 as usize] => {
                self.op(Op::Sub, y, x)?
            }
            Node::Op(Op::Neg, u, _) => u,
            _ => v,
        })
    }

    /// `b^n` for a constant exponent: integer powers by repeated multiplication (a negative one
    /// as a reciprocal), `p/2` by a square root, `1/3` and `2/3` by a cube root, other odd roots
    /// real for negative `b` (as `motus_expr` evaluates them), the rest by `powf`.
    fn power(&mut self, b: Value, n: &BigRational) -> Result<Value, CompileError> {
        if n.is_negative() {
            let d = self.power(b, &-n)?;
            let one = self.constant(1.0);
            return self.op(Op::Div, one, d);
        }
        if n.is_zero() {
            return Ok(self.constant(1.0)); // as `powi(0)`: 1 even for 0 and NaN
        }
        let (p, q) = (n.numer().to_u32(), n.denom().to_u32());
        let powf = |this: &mut TapeBuilder| {
            let e = this.rational(n)?;
            this.op(Op::Powf, b, e)
        };
        let (Some(p), Some(q)) = (p, q) else { return powf(self) };
        if q == 1 {
            return match i32::try_from(p) {
                Ok(_) => self.powi(b, p),
                Err(_) => powf(self),
            };
        }
        if q == 2 {
            let root = self.op1(Op::Sqrt, b)?;
            let rest = self.powi(b, p / 2)?;
            return self.op(Op::Mul, rest, root);
        }
        if q == 3 && p <= 2 {
            let root = self.op1(Op::Cbrt, b)?;
            return self.powi(root, p);
        }
        if q % 2 == 1 {
            let e = self.rational(n)?;
            return self.op(if p % 2 == 1 { Op::PowOdd } else { Op::PowEven }, b, e);
        }
        powf(self)
    }

    /// `b^k`, `0 <= k <= i32::MAX`: square-and-multiply (the scheme of `f64::powi`) up to
    /// [`MAX_INLINE_POWER`], else `powi`.
    fn powi(&mut self, b: Value, k: u32) -> Result<Value, CompileError> {
        if k == 0 {
            return Ok(self.constant(1.0));
        }
        if k > MAX_INLINE_POWER {
            let k = i32::try_from(k).map_err(|_| CompileError::TooLarge)?;
            return self.op1(Op::Powi(k), b);
        }
        let (mut base, mut k, mut acc) = (b, k, None);
        loop {
            if k & 1 == 1 {
                acc = Some(match acc {
                    None => base,
                    Some(r) => self.op(Op::Mul, r, base)?,
                });
            }
            k >>= 1;
            if k == 0 {
                break;
            }
            base = self.op(Op::Mul, base, base)?;
        }
        Ok(acc.expect("k > 0"))
    }

    fn call(&mut self, func: Func, args: &[Expr], e: &Expr) -> Result<Value, CompileError> {
        if let Some(v) = self.held_call(func, args, e)? {
            return Ok(v);
        }
        let op = match func {
            Func::Atan2 => {
                let (y, x) = (self.lower(&args[0])?, self.lower(&args[1])?);
                return self.op(Op::Atan2, y, x);
            }
            Func::Dot | Func::Cross | Func::Norm | Func::Unit => {
                return Err(CompileError::VectorFunction(func));
            }
            Func::Min | Func::Max | Func::Less | Func::LessEq | Func::And | Func::Or => {
                let (a, b) = (self.lower(&args[0])?, self.lower(&args[1])?);
                // conditions are 1 or 0: `and` is their product, `or` their max
                let op = match func {
                    Func::Min => Op::Min,
                    Func::Max | Func::Or => Op::Max,
                    Func::Less => Op::Less,
                    Func::LessEq => Op::LessEq,
                    _ => Op::Mul,
                };
                return self.op(op, a, b);
            }
            Func::If => {
                // both branches on the straight-line tape; the value is the chosen one only
                let c = self.lower(&args[0])?;
                let (a, b) = (self.lower(&args[1])?, self.lower(&args[2])?);
                let (a, b) = (self.op(Op::Pick, c, a)?, self.op(Op::PickElse, c, b)?);
                return self.op(Op::Add, a, b);
            }
            Func::Step => Op::Step,
            Func::Sin => Op::Sin,
            Func::Cos => Op::Cos,
            Func::Tan => Op::Tan,
            Func::Asin => Op::Asin,
            Func::Acos => Op::Acos,
            Func::Atan => Op::Atan,
            Func::Sinh => Op::Sinh,
            Func::Cosh => Op::Cosh,
            Func::Tanh => Op::Tanh,
            Func::Exp => Op::Exp,
            Func::Log => Op::Ln,
            Func::Abs => Op::Abs,
            Func::Sign => Op::Sign,
        };
        let a = self.lower(&args[0])?;
        if let Some(v) = self.odd_even_trig(op, a)? {
            return Ok(v);
        }
        self.op1(op, a)
    }

    /// `sin` and `cos` of a negated value as the ones of the value already computed:
    /// `cos(y - x)` is `cos(x - y)` and `sin(y - x)` is `(y - x)*0 - sin(x - y)` where a `sin`
    /// or `cos` of `x - y` is already on the tape (the n-link pendulum's `sin(phi_j - phi_k)`
    /// beside `sin(phi_k - phi_j)`: two cheap operations where there was a call), and `sin(-u)`
    /// is `-sin(u)`, `cos(-u)` is `cos(u)`. Exact: `f64::sin` is odd and `f64::cos` even to the
    /// bit (glibc computes both on `|x|`; tests/trig_symmetry.rs checks it), and `y - x` rounds
    /// to exactly `-(x - y)` (round to nearest is symmetric) except for `x == y`, where both are
    /// `+0`: the signed zero `(y - x)*0` then gives `sin(+0) = +0` (`+0 - +0`), where `-sin(+0)`
    /// would be `-0`, and it changes no other result (`±0 - s` is `-s` for `s != 0`). Only
    /// where values are shared: the unoptimised reference computes every call as written.
    fn odd_even_trig(&mut self, op: Op, a: Value) -> Result<Option<Value>, CompileError> {
        if !self.share || !matches!(op, Op::Sin | Op::Cos) {
            return Ok(None);
        }
        let has_trig = |this: &TapeBuilder, u: Value| {
            this.keys.contains_key(&Key::Op(Op::Sin, u, u)) || this.keys.contains_key(&Key::Op(Op::Cos, u, u))
        };
        match self.node(a) {
            Node::Op(Op::Neg, u, _) => {
                let v = self.op1(op, u)?;
                Ok(Some(if op == Op::Sin { self.op1(Op::Neg, v)? } else { v }))
            }
            Node::Op(Op::Sub, x, y) => {
                let Some(r) = self.keys.get(&Key::Op(Op::Sub, y, x)).copied().filter(|r| has_trig(self, *r))
                else {
                    return Ok(None);
                };
                let v = self.op1(op, r)?;
                if op == Op::Cos {
                    return Ok(Some(v));
                }
                let zero = self.constant(0.0);
                let signed_zero = self.op(Op::Mul, a, zero)?;
                Ok(Some(self.op(Op::Sub, signed_zero, v)?))
            }
            _ => Ok(None),
        }
    }
}
