//! The instruction tape: operations over numbered `f64` slots, and its layout.
//!
//! Slots are laid out as `[t, y_0 … y_{n-1}, p_0 … p_{m-1}, constants…, prelude…, temporaries…]`.
//! Inputs, constants and the prelude's values (functions of the parameters only) have fixed
//! slots; temporaries are reused once their value is dead. Every
//! instruction reads its operands before it writes `dst`, so `dst` may be an operand's slot.

use std::fmt;
use std::sync::atomic::{AtomicU64, Ordering};

use motus_expr::Symbol;

use crate::CompileError;

/// An operation of the tape. Binary operations read `a` and `b`, unary ones `a` only.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    Add,
    Sub,
    Mul,
    Div,
    /// `a^b` by `f64::powf`.
    Powf,
    /// `atan2(a, b)`: the angle of the point `(b, a)`.
    Atan2,
    /// `a^b` for a constant `b = p/q` with `p` and `q` odd: real for negative `a`, an odd
    /// function of `a` (`(-8)^(1/5)`), as `motus_expr` evaluates it.
    PowOdd,
    /// `a^b` for a constant `b = p/q` with `p` even and `q` odd: an even function of `a`.
    PowEven,
    Neg,
    Sqrt,
    /// The real cube root (`(-8)^(1/3) = -2`).
    Cbrt,
    Abs,
    /// `1`, `-1` or `0` (also for NaN), exact at zero.
    Sign,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    /// The natural logarithm (`log` in expressions).
    Ln,
    /// `a^n` for a constant integer `n` by `f64::powi`, where repeated multiplication would be
    /// long (small powers are multiplications on the tape).
    Powi(i32),
    /// `step(a)`: 0, 1/2 at 0, 1 (NaN stays NaN).
    Step,
    /// `min(a, b)`, `max(a, b)` by `f64::min`, `f64::max`.
    Min,
    Max,
    /// `a < b`, `a <= b`: 1 or 0 (a condition; `and` is a product, `or` a `max`).
    Less,
    LessEq,
    /// `if(c, a, b)` is `pick(c, a) + pick_else(c, b)`: `a` where `c != 0`, else 0 (so an
    /// untaken branch's NaN never reaches the value), and the converse.
    Pick,
    PickElse,
    /// `b`, or NaN where `a > 0`; and `b`, or NaN where `a < 0`: a held `min`/`max`
    /// (`TapeBuilder::hold_switches`) passes its mode `a` (the sign of the held argument) to
    /// the operand the held side drops, which `f64::min`/`max` then skip.
    NanIfAbove,
    NanIfBelow,
}

impl Op {
    /// Number of operands.
    pub fn arity(self) -> usize {
        match self {
            Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Powf | Op::Atan2 | Op::PowOdd | Op::PowEven => 2,
            Op::Min | Op::Max | Op::Less | Op::LessEq | Op::Pick | Op::PickElse => 2,
            Op::NanIfAbove | Op::NanIfBelow => 2,
            _ => 1,
        }
    }

    /// Whether `a op b == b op a` bit for bit.
    pub fn is_commutative(self) -> bool {
        matches!(self, Op::Add | Op::Mul)
    }

    /// A short name, for listings.
    pub fn name(self) -> &'static str {
        match self {
            Op::Add => "add",
            Op::Sub => "sub",
            Op::Mul => "mul",
            Op::Div => "div",
            Op::Powf => "powf",
            Op::Atan2 => "atan2",
            Op::PowOdd => "pow_odd",
            Op::PowEven => "pow_even",
            Op::Neg => "neg",
            Op::Sqrt => "sqrt",
            Op::Cbrt => "cbrt",
            Op::Abs => "abs",
            Op::Sign => "sign",
            Op::Sin => "sin",
            Op::Cos => "cos",
            Op::Tan => "tan",
            Op::Asin => "asin",
            Op::Acos => "acos",
            Op::Atan => "atan",
            Op::Sinh => "sinh",
            Op::Cosh => "cosh",
            Op::Tanh => "tanh",
            Op::Exp => "exp",
            Op::Ln => "ln",
            Op::Powi(_) => "powi",
            Op::Step => "step",
            Op::Min => "min",
            Op::Max => "max",
            Op::Less => "less",
            Op::LessEq => "less_eq",
            Op::Pick => "pick",
            Op::PickElse => "pick_else",
            Op::NanIfAbove => "nan_if_above",
            Op::NanIfBelow => "nan_if_below",
        }
    }

    /// The operation on values: the one definition that the interpreter, constant folding and
    /// the JIT's helper functions share, so that all three agree bit for bit.
    #[inline(always)]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Op::Add => a + b,
            Op::Sub => a - b,
            Op::Mul => a * b,
            Op::Div => a / b,
            Op::Powf => a.powf(b),
            Op::Atan2 => a.atan2(b),
            Op::PowOdd => pow_odd(a, b),
            Op::PowEven => pow_even(a, b),
            Op::Neg => -a,
            Op::Sqrt => a.sqrt(),
            Op::Cbrt => a.cbrt(),
            Op::Abs => a.abs(),
            Op::Sign => sign(a),
            Op::Sin => a.sin(),
            Op::Cos => a.cos(),
            Op::Tan => a.tan(),
            Op::Asin => a.asin(),
            Op::Acos => a.acos(),
            Op::Atan => a.atan(),
            Op::Sinh => a.sinh(),
            Op::Cosh => a.cosh(),
            Op::Tanh => a.tanh(),
            Op::Exp => a.exp(),
            Op::Ln => a.ln(),
            Op::Powi(n) => a.powi(n),
            Op::Step => step(a),
            Op::Min => a.min(b),
            Op::Max => a.max(b),
            Op::Less => truth(a < b),
            Op::LessEq => truth(a <= b),
            Op::Pick => {
                if a != 0.0 {
                    b
                } else {
                    0.0
                }
            }
            Op::PickElse => {
                if a != 0.0 {
                    0.0
                } else {
                    b
                }
            }
            Op::NanIfAbove => {
                if a > 0.0 {
                    f64::NAN
                } else {
                    b
                }
            }
            Op::NanIfBelow => {
                if a < 0.0 {
                    f64::NAN
                } else {
                    b
                }
            }
        }
    }
}

/// `step(a)`, as `motus_expr` evaluates it: 1/2 at 0.
#[inline]
pub(crate) fn step(a: f64) -> f64 {
    if a > 0.0 {
        1.0
    } else if a < 0.0 {
        0.0
    } else if a == 0.0 {
        0.5
    } else {
        f64::NAN
    }
}

/// A condition's value: 1 or 0.
#[inline]
fn truth(holds: bool) -> f64 {
    if holds { 1.0 } else { 0.0 }
}

/// `a^e` for an exponent with odd numerator and odd denominator (as `motus_expr` evaluates it).
#[inline]
pub(crate) fn pow_odd(a: f64, e: f64) -> f64 {
    if a < 0.0 { -(-a).powf(e) } else { a.powf(e) }
}

/// `a^e` for an exponent with even numerator and odd denominator.
#[inline]
pub(crate) fn pow_even(a: f64, e: f64) -> f64 {
    if a < 0.0 { (-a).powf(e) } else { a.powf(e) }
}

/// `sign(a)`, exact at zero and `0` for NaN (`f64::signum` gives `1` at `0`).
#[inline]
pub(crate) fn sign(a: f64) -> f64 {
    if a > 0.0 {
        1.0
    } else if a < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// One instruction: `slot[dst] = op(slot[a], slot[b])` (`b` is `0` and unread for unary
/// operations).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Instr {
    pub op: Op,
    pub dst: u32,
    pub a: u32,
    pub b: u32,
}

/// What a tape reads: the time, the state vector's symbols in order, and the parameters'
/// symbols in order. Every other symbol of an output is an error.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Inputs {
    pub time: Symbol,
    pub states: Vec<Symbol>,
    pub parameters: Vec<Symbol>,
}

impl Inputs {
    pub fn new(time: Symbol, states: Vec<Symbol>, parameters: Vec<Symbol>) -> Inputs {
        Inputs { time, states, parameters }
    }

    /// Every input in slot order: `t`, the states, the parameters.
    pub fn symbols(&self) -> impl Iterator<Item = Symbol> + '_ {
        std::iter::once(self.time).chain(self.states.iter().copied()).chain(self.parameters.iter().copied())
    }

    /// Number of input slots.
    pub(crate) fn len(&self) -> usize {
        1 + self.states.len() + self.parameters.len()
    }

    /// An error if a symbol is declared twice.
    pub(crate) fn check(&self) -> Result<(), CompileError> {
        let mut seen: Vec<Symbol> = self.symbols().collect();
        seen.sort();
        match seen.windows(2).find(|w| w[0] == w[1]) {
            Some(w) => Err(CompileError::DuplicateInput(w[0])),
            None => Ok(()),
        }
    }
}

/// What an input slot holds, for printers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum InputSlot {
    Time,
    State(usize),
    Parameter(usize),
}

/// A compiled list of outputs: straight-line code over `f64` slots. Build one with
/// [`Tape::compile`] or a [`TapeBuilder`](crate::TapeBuilder); run it with [`Tape::eval`].
#[derive(Clone, Debug)]
pub struct Tape {
    pub(crate) inputs: Inputs,
    /// Values of the constant slots, which follow the inputs.
    pub(crate) consts: Vec<f64>,
    /// Values of parameters only, run when the parameters change; their slots follow the
    /// constants and are never reused.
    pub(crate) prelude: Vec<Instr>,
    /// The rest, run on every call.
    pub(crate) instrs: Vec<Instr>,
    /// The slot of each output.
    pub(crate) outputs: Vec<u32>,
    pub(crate) n_slots: u32,
    /// Identifies the tape's constants for a reused [`Scratch`](crate::Scratch): equal ids,
    /// equal constants (clones share the id).
    pub(crate) id: u64,
    /// The instructions as the interpreter runs them.
    pub(crate) code: crate::interp::Code,
}

pub(crate) fn next_tape_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl Tape {
    /// The inputs the tape reads.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Number of states (`y.len()` of [`Tape::eval`]).
    pub fn n_states(&self) -> usize {
        self.inputs.states.len()
    }

    /// Number of parameters (`p.len()`).
    pub fn n_parameters(&self) -> usize {
        self.inputs.parameters.len()
    }

    /// Number of outputs (`out.len()`).
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// The instructions run on every call (those that depend on the time or the state), in
    /// execution order.
    pub fn instructions(&self) -> &[Instr] {
        &self.instrs
    }

    /// The instructions that depend on the parameters only, run before the others and only
    /// when the parameters change.
    pub fn prelude(&self) -> &[Instr] {
        &self.prelude
    }

    /// Every instruction: the prelude, then the others.
    pub fn all_instructions(&self) -> impl Iterator<Item = &Instr> {
        self.prelude.iter().chain(&self.instrs)
    }

    /// How many instructions (of the prelude and the rest) perform `op` (e.g. `Op::Sin`).
    pub fn count(&self, op: Op) -> usize {
        self.all_instructions().filter(|i| i.op == op).count()
    }

    /// The constants, in slot order.
    pub fn constants(&self) -> &[f64] {
        &self.consts
    }

    /// The slot each output is read from.
    pub fn output_slots(&self) -> &[u32] {
        &self.outputs
    }

    /// Total number of slots (inputs, constants and temporaries): the scratch size.
    pub fn slot_count(&self) -> usize {
        self.n_slots as usize
    }

    pub(crate) fn first_const(&self) -> usize {
        self.inputs.len()
    }

    /// What slot `s` holds, if it is an input.
    pub(crate) fn input_slot(&self, s: u32) -> Option<InputSlot> {
        let s = s as usize;
        let (ny, np) = (self.n_states(), self.n_parameters());
        if s == 0 {
            Some(InputSlot::Time)
        } else if s <= ny {
            Some(InputSlot::State(s - 1))
        } else if s <= ny + np {
            Some(InputSlot::Parameter(s - 1 - ny))
        } else {
            None
        }
    }

    /// The constant in slot `s`, if it is a constant slot.
    pub(crate) fn const_slot(&self, s: u32) -> Option<f64> {
        (s as usize).checked_sub(self.first_const()).and_then(|i| self.consts.get(i).copied())
    }

    /// An error unless the slices fit the tape.
    pub(crate) fn check_shape(&self, y: usize, p: usize, out: usize) -> Result<(), CompileError> {
        let check = |what, expected, got| {
            if expected == got { Ok(()) } else { Err(CompileError::Shape { what, expected, got }) }
        };
        check("states", self.n_states(), y)?;
        check("parameters", self.n_parameters(), p)?;
        check("outputs", self.n_outputs(), out)
    }

    #[track_caller]
    pub(crate) fn assert_shape(&self, y: usize, p: usize, out: usize) {
        if let Err(e) = self.check_shape(y, p, out) {
            panic!("tape called with the wrong shape: {e}");
        }
    }
}

/// A listing, one instruction a line: `s9 = mul s3 s8`, inputs by name.
impl fmt::Display for Tape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = |s: u32| -> String {
            match self.input_slot(s) {
                Some(InputSlot::Time) => self.inputs.time.to_string(),
                Some(InputSlot::State(i)) => self.inputs.states[i].to_string(),
                Some(InputSlot::Parameter(i)) => self.inputs.parameters[i].to_string(),
                None => match self.const_slot(s) {
                    Some(c) => format!("{c:?}"),
                    None => format!("s{s}"),
                },
            }
        };
        if !self.prelude.is_empty() {
            writeln!(f, "# once per parameter values")?;
        }
        for (k, i) in self.all_instructions().enumerate() {
            if k == self.prelude.len() && !self.prelude.is_empty() {
                writeln!(f, "# every call")?;
            }
            match i.op {
                Op::Powi(n) => writeln!(f, "s{} = powi {} {n}", i.dst, name(i.a))?,
                op if op.arity() == 2 => {
                    writeln!(f, "s{} = {} {} {}", i.dst, op.name(), name(i.a), name(i.b))?
                }
                op => writeln!(f, "s{} = {} {}", i.dst, op.name(), name(i.a))?,
            }
        }
        for (k, s) in self.outputs.iter().enumerate() {
            writeln!(f, "out[{k}] = {}", name(*s))?;
        }
        Ok(())
    }
}
