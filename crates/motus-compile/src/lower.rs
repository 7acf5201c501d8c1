//! From expressions to a value graph, and from the graph to a tape.
//!
//! The graph is built by value numbering: every node (input, constant, operation on earlier
//! nodes) is hash-consed on its key, so the same `Expr` node or the same `(op, operands)` is one
//! value, and an operation on constants is folded on the spot. [`TapeBuilder::tape`] then keeps
//! what the requested outputs need (dead code elimination), lays out the slots and reuses the
//! slot of every temporary after its last use.

use std::collections::HashMap;

use motus_expr::{BigRational, Expr, Func, Kind, Symbol};
use num_traits::{Signed, ToPrimitive, Zero};

mod angle_differences;
mod held;
mod reciprocals;

use angle_differences::angle_differences;
use held::Held;
pub use held::Switch;
use reciprocals::{NumberKey, number_key, shared_reciprocals};

use crate::CompileError;
use crate::interp::Code;
use crate::tape::{Inputs, Instr, Op, Tape, next_tape_id};

/// Powers up to this integer exponent are repeated multiplications on the tape (at most
/// 2·log2 of it); larger ones call `f64::powi`.
const MAX_INLINE_POWER: u32 = 64;

/// A value of a [`TapeBuilder`]'s graph: an input, a constant or a computed value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Value(u32);

#[derive(Clone, Copy, Debug)]
enum Node {
    /// The input in slot `k`.
    Input(u32),
    Const(f64),
    /// An operation; `b == a` for unary operations.
    Op(Op, Value, Value),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Key {
    /// A constant by its bits (NaNs share one key).
    Const(u64),
    Op(Op, Value, Value),
}

/// Builds the value graph of several outputs over one set of [`Inputs`], sharing every common
/// subexpression, and cuts tapes of any subset of them.
///
/// ```
/// use motus_compile::{Inputs, TapeBuilder};
/// use motus_expr::{Expr, Symbol};
///
/// let (t, x) = (Symbol::new("t"), Symbol::new("x"));
/// let mut b = TapeBuilder::new(Inputs::new(t, vec![x], vec![])).unwrap();
/// let s = b.expr(&Expr::sin(Expr::sym(x)), "s").unwrap();
/// let s2 = b.expr(&Expr::powi(Expr::sin(Expr::sym(x)), 2), "s2").unwrap();
/// let tape = b.tape(&[s, s2]).unwrap();
/// assert_eq!(tape.count(motus_compile::Op::Sin), 1);
/// let mut out = [0.0; 2];
/// tape.eval(0.0, &[0.5], &[], &mut out);
/// assert_eq!(out, [0.5f64.sin(), 0.5f64.sin() * 0.5f64.sin()]);
/// ```
#[derive(Clone, Debug)]
pub struct TapeBuilder {
    inputs: Inputs,
    nodes: Vec<Node>,
    /// Whether each node depends on the time or the state (else only on parameters and
    /// constants: computed once per parameter values, in the tape's prelude).
    varying: Vec<bool>,
    keys: HashMap<Key, Value>,
    /// Each lowered expression node, and each term lowered with its sign split off.
    memo: HashMap<Expr, Value>,
    signed_memo: HashMap<Expr, (bool, Value)>,
    /// Each node's value number (equal for the same input, constant, or operation of equal
    /// numbers), in order of first appearance: the same for a builder that shares and one that
    /// does not, so that choices made by it ([`TapeBuilder::power_base`]) are the same in both.
    number: Vec<u32>,
    numbers: HashMap<NumberKey, u32>,
    /// Inputs and bound symbols.
    symbols: HashMap<Symbol, Value>,
    /// What is being lowered, for errors.
    context: String,
    /// Whether equal operations and equal expressions are one value (common subexpressions
    /// computed once), and whether the parameters' values go to the prelude: both `false` only
    /// in [`TapeBuilder::unoptimised`], the reference the optimised tapes are tested against.
    share: bool,
    hoist: bool,
    /// Whether `sin`/`cos` of differences of angles come from those of the angles (false in
    /// [`TapeBuilder::unoptimised`] and [`TapeBuilder::without_angle_differences`]).
    angle_differences: bool,
    /// With [`TapeBuilder::hold_switches`]: the switching sites held so far.
    held: Option<Held>,
}

/// The nodes `outputs` depend on: operands precede their users, so one backward sweep.
fn live_nodes(nodes: &[Node], outputs: &[Value]) -> Vec<bool> {
    let mut live = vec![false; nodes.len()];
    for o in outputs {
        live[o.0 as usize] = true;
    }
    for i in (0..nodes.len()).rev() {
        if let (true, Node::Op(_, a, b)) = (live[i], nodes[i]) {
            live[a.0 as usize] = true;
            live[b.0 as usize] = true;
        }
    }
    live
}

impl TapeBuilder {
    /// A builder over `inputs`; an error if a symbol is declared twice.
    pub fn new(inputs: Inputs) -> Result<TapeBuilder, CompileError> {
        Self::with_options(inputs, true)
    }

    /// A builder that shares nothing and hoists nothing: every occurrence of a subexpression
    /// is computed again, and every instruction runs at every call (an empty prelude). The
    /// same operations in the same order as [`TapeBuilder::new`]'s otherwise, so its tapes
    /// give the same bits: the reference for tests and comparisons, never faster.
    pub fn unoptimised(inputs: Inputs) -> Result<TapeBuilder, CompileError> {
        Self::with_options(inputs, false)
    }

    fn with_options(inputs: Inputs, optimise: bool) -> Result<TapeBuilder, CompileError> {
        inputs.check()?;
        let mut b = TapeBuilder {
            inputs: inputs.clone(),
            nodes: Vec::new(),
            varying: Vec::new(),
            keys: HashMap::new(),
            memo: HashMap::new(),
            signed_memo: HashMap::new(),
            number: Vec::new(),
            numbers: HashMap::new(),
            symbols: HashMap::new(),
            context: String::new(),
            share: optimise,
            hoist: optimise,
            angle_differences: optimise,
            held: None,
        };
        for (k, s) in inputs.symbols().enumerate() {
            let k = u32::try_from(k).map_err(|_| CompileError::TooLarge)?;
            let v = b.push(Node::Input(k))?;
            b.symbols.insert(s, v);
        }
        Ok(b)
    }

    /// The inputs.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// The value of an input symbol (or of a bound one).
    pub fn symbol(&self, s: Symbol) -> Option<Value> {
        self.symbols.get(&s).copied()
    }

    /// Let `s` stand for `value` in the expressions lowered from now on (e.g. `phi''` for the
    /// value of its equation's right-hand side). An error if `s` is an input or bound already.
    pub fn bind(&mut self, s: Symbol, value: Value) -> Result<(), CompileError> {
        if self.symbols.contains_key(&s) {
            return Err(CompileError::DuplicateInput(s));
        }
        self.symbols.insert(s, value);
        Ok(())
    }

    /// The constant `c`.
    pub fn constant(&mut self, c: f64) -> Value {
        let bits = if c.is_nan() { f64::NAN.to_bits() } else { c.to_bits() };
        if let Some(v) = self.keys.get(&Key::Const(bits)) {
            return *v;
        }
        // a constant is never the 2^32-th node in practice; the error surfaces in `tape`
        let v = Value(u32::try_from(self.nodes.len()).unwrap_or(u32::MAX));
        self.number_node(Node::Const(c));
        self.nodes.push(Node::Const(c));
        self.varying.push(false);
        self.keys.insert(Key::Const(bits), v);
        v
    }

    /// The constant value of `v`, if it is one.
    pub fn as_constant(&self, v: Value) -> Option<f64> {
        match self.nodes.get(v.0 as usize) {
            Some(Node::Const(c)) => Some(*c),
            _ => None,
        }
    }

    /// The value of `e`; `what` names it in errors (`the equation of phi''`).
    pub fn expr(&mut self, e: &Expr, what: &str) -> Result<Value, CompileError> {
        what.clone_into(&mut self.context);
        self.lower(e)
    }

    /// A tape computing `outputs`, in order: only what they need, slots reused, a reciprocal
    /// computed once for a divisor that varies and divides several values
    /// ([`shared_reciprocals`]), and `sin`/`cos` of many differences of angles from those of
    /// the angles (lower/angle_differences.rs).
    pub fn tape(&self, outputs: &[Value]) -> Result<Tape, CompileError> {
        // held switches: the rewrites below are decided over every value the builder holds, so
        // that every tape of it (the equations, the switching arguments, the reactions) computes
        // a value it shares with the others to the same bits, as the free tape of the same
        // expressions does (its switching functions use the arguments): a mode read from an
        // argument's sign is then the branch the free tape takes, also where the argument is
        // zero (`y/y - 1` is `y*(1/y) - 1` in both, or in neither)
        let mut roots = outputs.to_vec();
        if self.held.is_some() {
            roots.extend((0..self.nodes.len()).map(|i| Value(i as u32)));
        }
        let (nodes, varying, roots) = match self.angle_differences {
            true => angle_differences(&self.nodes, &self.varying, &roots)?,
            false => (self.nodes.clone(), self.varying.clone(), roots),
        };
        let (nodes, varying, mut roots) = shared_reciprocals(&nodes, &varying, &roots, self.share)?;
        roots.truncate(outputs.len());
        self.layout(&nodes, &varying, &roots)
    }

    /// The tape of `nodes` (this builder's, or rewritten from them) for `outputs`.
    fn layout(&self, nodes: &[Node], varying: &[bool], outputs: &[Value]) -> Result<Tape, CompileError> {
        let n = nodes.len();
        if n >= u32::MAX as usize {
            return Err(CompileError::TooLarge);
        }
        let live = live_nodes(nodes, outputs);
        // the instruction index of each value's last use; outputs live to the end
        const FOREVER: usize = usize::MAX;
        let mut last_use = vec![0usize; n];
        for (i, node) in nodes.iter().enumerate() {
            if let (true, Node::Op(_, a, b)) = (live[i], node) {
                last_use[a.0 as usize] = i;
                last_use[b.0 as usize] = i;
            }
        }
        for o in outputs {
            last_use[o.0 as usize] = FOREVER;
        }
        let n_inputs = self.inputs.len();
        let mut slot = vec![u32::MAX; n];
        let mut consts = Vec::new();
        for (i, node) in nodes.iter().enumerate() {
            match node {
                Node::Input(k) => slot[i] = *k,
                Node::Const(c) if live[i] => {
                    slot[i] = slot_index(n_inputs + consts.len())?;
                    consts.push(*c);
                }
                _ => {}
            }
        }
        let mut next = n_inputs + consts.len();
        let instr = |op: Op, dst: u32, slot: &[u32], a: Value, b: Value| Instr {
            op,
            dst,
            a: slot[a.0 as usize],
            b: if op.arity() == 2 { slot[b.0 as usize] } else { 0 },
        };
        // the prelude: values of parameters only, each in a slot of its own, kept between calls
        let mut prelude = Vec::new();
        for (i, node) in nodes.iter().enumerate() {
            if let (Node::Op(op, a, b), true, false, true) = (*node, live[i], varying[i], self.hoist) {
                slot[i] = slot_index(next)?;
                next += 1;
                prelude.push(instr(op, slot[i], &slot, a, b));
            }
        }
        // the body: temporaries reuse the slots of dead ones
        let mut free: Vec<u32> = Vec::new();
        let mut instrs = Vec::new();
        for (i, node) in nodes.iter().enumerate() {
            let Node::Op(op, a, b) = *node else { continue };
            let per_call = |v: usize| varying[v] || !self.hoist;
            if !live[i] || !per_call(i) {
                continue;
            }
            // free the operands that die here, so that the result may take one's slot
            for v in if a == b { vec![a] } else { vec![a, b] } {
                let v = v.0 as usize;
                if matches!(nodes[v], Node::Op(..)) && per_call(v) && last_use[v] == i {
                    free.push(slot[v]);
                }
            }
            let dst = match free.pop() {
                Some(s) => s,
                None => {
                    next += 1;
                    slot_index(next - 1)?
                }
            };
            let ins = instr(op, dst, &slot, a, b);
            slot[i] = dst;
            instrs.push(ins);
        }
        let code = Code::new(&prelude, &instrs, next);
        Ok(Tape {
            inputs: self.inputs.clone(),
            consts,
            prelude,
            instrs,
            outputs: outputs.iter().map(|o| slot[o.0 as usize]).collect(),
            n_slots: slot_index(next)?,
            id: next_tape_id(),
            code,
        })
    }

    // ----- the graph ---------------------------------------------------------------------

    fn push(&mut self, node: Node) -> Result<Value, CompileError> {
        let v = Value(u32::try_from(self.nodes.len()).map_err(|_| CompileError::TooLarge)?);
        let varying = match node {
            Node::Input(k) => {
                k as usize <= self.inputs.states.len()
                    || self.held.as_ref().is_some_and(|h| k >= h.first_mode)
            }
            Node::Const(_) => false,
            Node::Op(_, a, b) => self.is_varying(a) || self.is_varying(b),
        };
        self.number_node(node);
        self.nodes.push(node);
        self.varying.push(varying);
        Ok(v)
    }

    /// Whether `v` depends on the time or the state.
    /// Give the node about to be pushed its value number.
    fn number_node(&mut self, node: Node) {
        let key = number_key(node, &self.number);
        let next = u32::try_from(self.numbers.len()).unwrap_or(u32::MAX);
        let n = *self.numbers.entry(key).or_insert(next);
        self.number.push(n);
    }

    fn is_varying(&self, v: Value) -> bool {
        self.varying[v.0 as usize]
    }

    fn node(&self, v: Value) -> Node {
        self.nodes[v.0 as usize]
    }

    /// The operand of a negation.
    fn negated(&self, v: Value) -> Option<Value> {
        match self.node(v) {
            Node::Op(Op::Neg, u, _) => Some(u),
            _ => None,
        }
    }

    fn op1(&mut self, op: Op, a: Value) -> Result<Value, CompileError> {
        self.op(op, a, a)
    }

    /// `op(a, b)`, folded when both are constants, with the exact identities `x*1 = x`,
    /// `x*(-1) = -x`, `x/1 = x`, `a + (-u) = a - u`, `a - (-u) = a + u`, `-(-u) = u`, and
    /// shared with an equal earlier operation.
    fn op(&mut self, op: Op, a: Value, b: Value) -> Result<Value, CompileError> {
        let b = if op.arity() == 1 { a } else { b };
        let (ca, cb) = (self.as_constant(a), self.as_constant(b));
        if let (Some(x), Some(y)) = (ca, cb) {
            return Ok(self.constant(op.apply(x, y)));
        }
        match op {
            Op::Mul if cb == Some(1.0) => return Ok(a),
            Op::Mul if ca == Some(1.0) => return Ok(b),
            Op::Mul if cb == Some(-1.0) => return self.op1(Op::Neg, a),
            Op::Mul if ca == Some(-1.0) => return self.op1(Op::Neg, b),
            Op::Div if cb == Some(1.0) => return Ok(a),
            Op::Add => {
                if let Some(u) = self.negated(b) {
                    return self.op(Op::Sub, a, u);
                }
                if let Some(u) = self.negated(a) {
                    return self.op(Op::Sub, b, u);
                }
            }
            Op::Sub => {
                if let Some(u) = self.negated(b) {
                    return self.op(Op::Add, a, u);
                }
            }
            Op::Neg => {
                if let Some(u) = self.negated(a) {
                    return Ok(u);
                }
            }
            _ => {}
        }
        let (a, b) = if op.is_commutative() && b < a { (b, a) } else { (a, b) };
        let key = Key::Op(op, a, b);
        if !self.share {
            return self.push(Node::Op(op, a, b));
        }
        if let Some(v) = self.keys.get(&key) {
            return Ok(*v);
        }
        let v = self.push(Node::Op(op, a, b))?;
        self.keys.insert(key, v);
        Ok(v)
    }

    // ----- lowering ----------------------------------------------------------------------

    fn lower(&mut self, e: &Expr) -> Result<Value, CompileError> {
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

fn slot_index(i: usize) -> Result<u32, CompileError> {
    u32::try_from(i).map_err(|_| CompileError::TooLarge)
}

impl Tape {
    /// Compile `outputs` over `inputs` into a tape.
    ///
    /// ```
    /// use motus_compile::{Inputs, Tape};
    /// use motus_expr::{Expr, Symbol, parse};
    ///
    /// let inputs = Inputs::new(Symbol::new("t"), vec![Symbol::new("x")], vec![Symbol::new("k")]);
    /// let tape = Tape::compile(&[parse("-k*x").unwrap()], &inputs).unwrap();
    /// let mut out = [0.0];
    /// tape.eval(0.0, &[2.0], &[3.0], &mut out);
    /// assert_eq!(out, [-6.0]);
    /// ```
    pub fn compile(outputs: &[Expr], inputs: &Inputs) -> Result<Tape, CompileError> {
        let mut b = TapeBuilder::new(inputs.clone())?;
        let values = outputs
            .iter()
            .enumerate()
            .map(|(k, e)| b.expr(e, &format!("output {k}")))
            .collect::<Result<Vec<_>, _>>()?;
        b.tape(&values)
    }
}
