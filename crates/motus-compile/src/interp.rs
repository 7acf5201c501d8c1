//! The interpreter: the tape translated once into [`Code`] (typed instructions, with an
//! accumulator, pairs fused, `sin` and `cos` of one value together), run by one `match` per
//! instruction over a slot buffer.
//!
//! The buffer's length is a power of two `N` (a *size class*: 64, 512, 4096, …) and the loop
//! is monomorphised on it: a slot index is masked by `N - 1`, which the compiler knows to be
//! in bounds, so the loop has no bounds check and no `unsafe`. The mask changes nothing: every
//! slot of the code is checked below the tape's slot count, hence below `N`, when the code is
//! built. Tapes of more than 2^18 slots run a checked loop over a buffer of their exact size.
//!
//! Every transformation keeps the tape's `f64` operations and their order, so the interpreter
//! gives the bits of a plain run of the tape (`Op::apply` per instruction), hence of the JIT:
//! the property test `code_agrees_with_the_plain_run` checks it on random tapes.

mod build;
mod code;
mod run;
#[cfg(test)]
mod tests;

use std::cell::RefCell;
use std::sync::Arc;

pub(crate) use build::Code;
use run::run;

use crate::CompileError;
use crate::tape::Tape;

/// The slot buffer of one tape for fixed parameters: inputs, constants, and the prelude's
/// values for the parameters in their slots, ready for [`Frame::call`].
#[derive(Clone, Debug)]
pub(crate) struct Frame {
    slots: Vec<f64>,
}

impl Frame {
    /// A frame of `tape` with the parameters `p` (of the tape's number).
    pub(crate) fn new(tape: &Tape, p: &[f64]) -> Frame {
        let mut slots = vec![0.0; tape.code.len];
        let first = tape.first_const();
        slots[first..first + tape.consts.len()].copy_from_slice(&tape.consts);
        let mut f = Frame { slots };
        f.set_parameters(tape, p);
        f
    }

    /// New parameters: the prelude runs again.
    pub(crate) fn set_parameters(&mut self, tape: &Tape, p: &[f64]) {
        let ny = tape.n_states();
        self.slots[1 + ny..1 + ny + p.len()].copy_from_slice(p);
        run(&tape.code.prelude, &mut self.slots);
    }

    /// `out = outputs(t, y)`.
    ///
    /// # Panics
    /// If `y` or `out` has not the tape's length.
    #[inline]
    pub(crate) fn call(&mut self, tape: &Tape, t: f64, y: &[f64], out: &mut [f64]) {
        let s = &mut self.slots;
        if y.len() != tape.n_states() || out.len() != tape.outputs.len() {
            tape.assert_shape(y.len(), tape.n_parameters(), out.len());
        }
        s[0] = t;
        s[1..1 + y.len()].copy_from_slice(y);
        run(&tape.code.body, s);
        for (o, &slot) in out.iter_mut().zip(&tape.outputs) {
            *o = s[slot as usize];
        }
    }
}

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
        if self.tape != tape.id || self.slots.len() != tape.code.len {
            self.slots.clear();
            self.slots.resize(tape.code.len, 0.0);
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
            run(&self.code.prelude, s);
            *prelude_done = true;
        }
        s[0] = t;
        s[1..1 + ny].copy_from_slice(y);
        run(&self.code.body, s);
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
        Ok(Compiled::from_parts(Arc::new(self.clone()), p.to_vec(), Frame::new(self, p)))
    }
}

/// A tape with its parameters and its own slot buffer, which holds the constants and the
/// prelude's values for those parameters (computed by [`Tape::bind`] and
/// [`Compiled::set_parameters`]): the right-hand side as a value that can be called like a
/// closure (`Compiled::call`, or [`Compiled::into_fn`] for a real one). A call copies `t` and
/// `y` in, runs the body and copies the outputs out; it checks the two lengths and nothing
/// else.
///
/// The buffer is in a `RefCell`: one flag check per call, no allocation, no atomic. It makes
/// `Compiled` `Send` but not `Sync`; clone it for each thread (clones are independent). A
/// re-entrant call (which no solver makes) falls back to the thread's buffer.
#[derive(Clone, Debug)]
pub struct Compiled {
    tape: Arc<Tape>,
    params: Vec<f64>,
    frame: RefCell<Frame>,
}

impl Compiled {
    /// A tape, its parameters and a frame of them.
    pub(crate) fn from_parts(tape: Arc<Tape>, params: Vec<f64>, frame: Frame) -> Compiled {
        Compiled { tape, params, frame: RefCell::new(frame) }
    }

    /// `out = outputs(t, y)` with the bound parameters.
    ///
    /// # Panics
    /// If `y` or `out` has not the tape's length.
    #[inline]
    pub fn call(&self, t: f64, y: &[f64], out: &mut [f64]) {
        match self.frame.try_borrow_mut() {
            Ok(mut f) => f.call(&self.tape, t, y, out),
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

    /// Change the bound parameter values (the prelude runs again). An error if the length is
    /// wrong.
    pub fn set_parameters(&mut self, p: &[f64]) -> Result<(), CompileError> {
        if p.len() != self.params.len() {
            return Err(CompileError::Shape {
                what: "parameters",
                expected: self.params.len(),
                got: p.len(),
            });
        }
        self.params.copy_from_slice(p);
        self.frame.get_mut().set_parameters(&self.tape, p);
        Ok(())
    }

    /// As a closure of the shape the ODE layer takes.
    pub fn into_fn(self) -> impl Fn(f64, &[f64], &mut [f64]) + Clone + Send {
        move |t, y, out| self.call(t, y, out)
    }
}
