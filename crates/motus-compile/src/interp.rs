//! The interpreter: one pass over the instructions, a `match` on each, over a scratch buffer.

use std::cell::RefCell;

use crate::CompileError;
use crate::tape::{Op, Tape};

/// The slots of a tape between calls: inputs, constants, the prelude's values and
/// temporaries. Reusing one saves the allocation, the constants' copy and, while the
/// parameters stay the same (bit for bit), the prelude; a scratch last used by another tape is
/// re-initialised on the next call, so any scratch works with any tape.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    slots: Vec<f64>,
    /// The id of the tape whose constants the slots hold (0: none).
    tape: u64,
    /// Whether the slots hold the prelude's values for the parameters in their slots.
    prelude_done: bool,
}

impl Scratch {
    pub fn new() -> Scratch {
        Scratch::default()
    }

    /// The slots, sized and with the constants of `tape`.
    #[inline]
    fn prepare(&mut self, tape: &Tape) {
        if self.tape != tape.id || self.slots.len() != tape.slot_count() {
            self.slots.clear();
            self.slots.resize(tape.slot_count(), 0.0);
            let first = tape.first_const();
            self.slots[first..first + tape.consts.len()].copy_from_slice(&tape.consts);
            self.tape = tape.id;
            self.prelude_done = false;
        }
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::new());
}

impl Tape {
    /// Evaluate the outputs at time `t`, state `y` and parameters `p` into `out`, with a
    /// scratch buffer of this thread (see [`Tape::eval_with`] to pass one).
    ///
    /// # Panics
    /// If `y`, `p` or `out` has not the tape's length ([`Tape::try_eval`] returns an error
    /// instead).
    pub fn eval(&self, t: f64, y: &[f64], p: &[f64], out: &mut [f64]) {
        SCRATCH.with(|s| match s.try_borrow_mut() {
            Ok(mut s) => self.eval_with(&mut s, t, y, p, out),
            // only reachable by re-entering from inside an evaluation: a fresh buffer
            Err(_) => self.eval_with(&mut Scratch::new(), t, y, p, out),
        })
    }

    /// [`Tape::eval`], with an error instead of a panic on slices of the wrong length.
    pub fn try_eval(&self, t: f64, y: &[f64], p: &[f64], out: &mut [f64]) -> Result<(), CompileError> {
        self.check_shape(y.len(), p.len(), out.len())?;
        self.eval(t, y, p, out);
        Ok(())
    }

    /// [`Tape::eval`] with the caller's scratch buffer.
    ///
    /// # Panics
    /// If `y`, `p` or `out` has not the tape's length.
    #[inline]
    pub fn eval_with(&self, scratch: &mut Scratch, t: f64, y: &[f64], p: &[f64], out: &mut [f64]) {
        self.assert_shape(y.len(), p.len(), out.len());
        scratch.prepare(self);
        let Scratch { slots: s, prelude_done, .. } = scratch;
        let ny = y.len();
        let params = &mut s[1 + ny..1 + ny + p.len()];
        let same = params.iter().zip(p).all(|(a, b)| a.to_bits() == b.to_bits());
        if !same || !*prelude_done {
            params.copy_from_slice(p);
            run(&self.prelude, s);
            *prelude_done = true;
        }
        s[0] = t;
        s[1..1 + ny].copy_from_slice(y);
        run(&self.instrs, s);
        for (o, &slot) in out.iter_mut().zip(&self.outputs) {
            *o = s[slot as usize];
        }
    }

    /// The tape as a closure `Fn(t, y, out)` with the parameters `p` captured (see
    /// [`Compiled`]). An error if `p` has not the tape's number of parameters.
    pub fn bind(&self, p: &[f64]) -> Result<Compiled, CompileError> {
        if p.len() != self.n_parameters() {
            return Err(CompileError::Shape {
                what: "parameters",
                expected: self.n_parameters(),
                got: p.len(),
            });
        }
        Ok(Compiled { tape: self.clone(), params: p.to_vec(), scratch: RefCell::new(Scratch::new()) })
    }
}

/// The loop. Both operands are read before the match (a unary operation's `b` is slot 0, always
/// there), so that each arm is one arithmetic operation and one store. The slices are checked
/// by index: the tape's slots are all below `slot_count`, which `Scratch::prepare` sized.
#[inline]
fn run(instrs: &[crate::tape::Instr], s: &mut [f64]) {
    for i in instrs {
        let (x, y) = (s[i.a as usize], s[i.b as usize]);
        s[i.dst as usize] = match i.op {
            Op::Add => x + y,
            Op::Sub => x - y,
            Op::Mul => x * y,
            Op::Div => x / y,
            Op::Neg => -x,
            Op::Sqrt => x.sqrt(),
            Op::Abs => x.abs(),
            op => op.apply(x, y),
        };
    }
}

/// A tape with its parameters and its own scratch buffer: the right-hand side as a value that
/// can be called like a closure (`Compiled::call`, or [`Compiled::into_fn`] for a real one).
///
/// The scratch is a `RefCell`: one flag check per call, no allocation, no atomic. It makes
/// `Compiled` `Send` but not `Sync`; clone it for each thread (clones are independent). A
/// re-entrant call (which no solver makes) falls back to the thread's buffer.
#[derive(Clone, Debug)]
pub struct Compiled {
    tape: Tape,
    params: Vec<f64>,
    scratch: RefCell<Scratch>,
}

impl Compiled {
    /// `out = outputs(t, y)` with the bound parameters.
    ///
    /// # Panics
    /// If `y` or `out` has not the tape's length.
    #[inline]
    pub fn call(&self, t: f64, y: &[f64], out: &mut [f64]) {
        match self.scratch.try_borrow_mut() {
            Ok(mut s) => self.tape.eval_with(&mut s, t, y, &self.params, out),
            Err(_) => self.tape.eval(t, y, &self.params, out),
        }
    }

    /// The tape.
    pub fn tape(&self) -> &Tape {
        &self.tape
    }

    /// The bound parameter values.
    pub fn parameters(&self) -> &[f64] {
        &self.params
    }

    /// Change the bound parameter values. An error if the length is wrong.
    pub fn set_parameters(&mut self, p: &[f64]) -> Result<(), CompileError> {
        if p.len() != self.params.len() {
            return Err(CompileError::Shape {
                what: "parameters",
                expected: self.params.len(),
                got: p.len(),
            });
        }
        self.params.copy_from_slice(p);
        Ok(())
    }

    /// As a closure of the shape the ODE layer takes.
    pub fn into_fn(self) -> impl Fn(f64, &[f64], &mut [f64]) + Clone + Send {
        move |t, y, out| self.call(t, y, out)
    }
}
