//! Held switches (issue 15 item 4, split from lower.rs): the switching functions lowered to
//! read their branch from a mode input instead of from the sign of their argument.

use std::collections::HashMap;

use motus_expr::{Expr, Func, Symbol};

use super::{Node, TapeBuilder, Value};
use crate::CompileError;
use crate::tape::Op;

/// The held switching sites of a builder (issue 15 item 4): each site's branch is read from
/// a *mode* input (appended to the parameters, but varying: never in the prelude, never
/// grouped with the parameters, so the tape keeps the free tape's operations and order)
/// instead of from the sign of its argument.
#[derive(Clone, Debug, Default)]
pub(super) struct Held {
    /// The index of the first mode input (the parameters before it are the model's).
    pub(super) first_mode: u32,
    pub(super) switches: Vec<Switch>,
    /// The mode input of each argument already held (`step(u)` and `sign(u)` share one).
    by_argument: HashMap<Value, Value>,
    /// The builder's memos of expressions lowered free ([`TapeBuilder::lowering_free`]),
    /// kept apart from those lowered held: `step(x - a)` is the mode's step held and the
    /// argument's step free, so the memo key is the expression *and* held/free. (Equal
    /// operations are still one value across both: the operation keys see the operands.)
    free_memo: HashMap<Expr, Value>,
    free_signed_memo: HashMap<Expr, (bool, Value)>,
}

/// A held switching site: its argument (`u` of `step(u)` and `sign(u)`; `a - b` of
/// `min(a, b)`, `max(a, b)`, `a < b` and `a <= b`, 0 where `a == b`), watched for a change of
/// sign, and the expression written, for messages.
#[derive(Clone, Debug, PartialEq)]
pub struct Switch {
    pub argument: Value,
    pub text: String,
}

impl TapeBuilder {
    /// Hold the switching functions lowered from now on (issue 15 item 4): each `step(u)`,
    /// `sign(u)`, `min(a, b)`, `max(a, b)`, `a < b`, `a <= b` whose argument depends on the
    /// time or the state reads its branch from a mode input, appended to the parameters (one
    /// per distinct argument, in order of appearance, named `mode#k`), instead of from the
    /// sign of its argument; [`TapeBuilder::switches`] lists the arguments, to watch. With
    /// each mode set to the sign of its argument at the point (`1`, `-1`, `0`, NaN for NaN),
    /// the held tape gives the free tape's bits: `step(m)`, `sign(m)`, `m < 0`, `m <= 0`, and
    /// `min(a, b)` as `min(nan_if_above(m, a), nan_if_below(m, b))` (the dropped operand NaN,
    /// which `f64::min` skips; `max` likewise). `and`/`or` of conditions and `abs` are not
    /// sites: they switch only through their comparisons, or not at all. Call before lowering.
    pub fn hold_switches(&mut self) {
        let first_mode = u32::try_from(self.inputs.len()).unwrap_or(u32::MAX);
        self.held.get_or_insert(Held { first_mode, ..Held::default() });
    }

    /// `lower` with the switching functions it meets lowered free: the stop and recorded
    /// conditions, whose becoming true at a switch must be a transition the solver sees within
    /// a step (held, it would already be true when the segment after the switch starts). The
    /// expressions are lowered with the free memos: a switch the equations hold is lowered
    /// again, free, not shared held.
    pub(crate) fn lowering_free<R>(&mut self, lower: impl FnOnce(&mut Self) -> R) -> R {
        let Some(mut held) = self.held.take() else {
            return lower(self);
        };
        std::mem::swap(&mut self.memo, &mut held.free_memo);
        std::mem::swap(&mut self.signed_memo, &mut held.free_signed_memo);
        let lowered = lower(self);
        std::mem::swap(&mut self.memo, &mut held.free_memo);
        std::mem::swap(&mut self.signed_memo, &mut held.free_signed_memo);
        self.held = Some(held);
        lowered
    }

    /// The held sites, in the order of their mode inputs.
    pub fn switches(&self) -> &[Switch] {
        self.held.as_ref().map_or(&[], |h| &h.switches)
    }

    /// The mode input of the site watching `argument` (a new one for a new argument).
    fn mode(&mut self, argument: Value, e: &Expr) -> Result<Value, CompileError> {
        let share = self.share;
        let held = self.held.as_mut().expect("held");
        if let Some(&m) = held.by_argument.get(&argument).filter(|_| share) {
            return Ok(m);
        }
        let k = held.switches.len();
        held.switches.push(Switch { argument, text: e.to_string() });
        self.inputs.parameters.push(Symbol::new(&format!("mode#{k}")));
        let index = u32::try_from(self.inputs.len() - 1).map_err(|_| CompileError::TooLarge)?;
        let m = self.push(Node::Input(index))?;
        self.held.as_mut().expect("held").by_argument.insert(argument, m);
        Ok(m)
    }

    /// The argument of a comparison site: `a - b`, but exactly 0 where `a == b`. They differ only
    /// for equal infinities, where `a - b` is NaN: its mode NaN would hold `a <= b` false where
    /// the free comparison is true (`inf <= inf`). It stays `a - b` elsewhere, continuous for
    /// the root finder, and is computed only in the arguments' tape, never in the held one.
    fn difference(&mut self, a: Value, b: Value) -> Result<Value, CompileError> {
        let w = self.op(Op::Sub, a, b)?;
        let (below, above) = (self.op(Op::LessEq, a, b)?, self.op(Op::LessEq, b, a)?);
        let equal = self.op(Op::Mul, below, above)?;
        self.op(Op::PickElse, equal, w)
    }

    /// A switching function lowered held, or `None` (not held, or not varying).
    pub(super) fn held_call(
        &mut self,
        func: Func,
        args: &[Expr],
        e: &Expr,
    ) -> Result<Option<Value>, CompileError> {
        if self.held.is_none() {
            return Ok(None);
        }
        match func {
            Func::Step | Func::Sign => {
                let u = self.lower(&args[0])?;
                if !self.is_varying(u) {
                    return Ok(None);
                }
                let m = self.mode(u, e)?;
                let op = if func == Func::Step { Op::Step } else { Op::Sign };
                self.op1(op, m).map(Some)
            }
            Func::Min | Func::Max | Func::Less | Func::LessEq => {
                let (a, b) = (self.lower(&args[0])?, self.lower(&args[1])?);
                if !self.is_varying(a) && !self.is_varying(b) {
                    return Ok(None);
                }
                let w = self.difference(a, b)?;
                let m = self.mode(w, e)?;
                let zero = self.constant(0.0);
                let v = match func {
                    Func::Min => {
                        let (a, b) = (self.op(Op::NanIfAbove, m, a)?, self.op(Op::NanIfBelow, m, b)?);
                        self.op(Op::Min, a, b)?
                    }
                    Func::Max => {
                        let (a, b) = (self.op(Op::NanIfBelow, m, a)?, self.op(Op::NanIfAbove, m, b)?);
                        self.op(Op::Max, a, b)?
                    }
                    Func::Less => self.op(Op::Less, m, zero)?,
                    _ => self.op(Op::LessEq, m, zero)?,
                };
                Ok(Some(v))
            }
            _ => Ok(None),
        }
    }
}
