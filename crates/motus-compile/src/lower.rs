//! From expressions to a value graph, and from the graph to a tape.
//!
//! The graph is built by value numbering: every node (input, constant, operation on earlier
//! nodes) is hash-consed on its key, so the same `Expr` node or the same `(op, operands)` is one
//! value, and an operation on constants is folded on the spot. [`TapeBuilder::tape`] then keeps
//! what the requested outputs need (dead code elimination), lays out the slots and reuses the
//! slot of every temporary after its last use. How each kind of `Expr` becomes nodes is
//! from_expr.rs.

use std::collections::HashMap;

use motus_expr::{Expr, Symbol};

mod angle_differences;
mod from_expr;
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
