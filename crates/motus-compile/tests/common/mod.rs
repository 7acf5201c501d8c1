//! What the random-tape bit-identity tests share (jit_sin_cos.rs, jit_spills.rs,
//! trig_symmetry.rs): the inputs of `arb_expr`'s symbols, a plain run of a tape as the
//! unoptimised reference, and bit equality.

use motus_compile::{CompileError, Inputs, Tape, TapeBuilder};
use motus_expr::{Expr, Symbol};

/// `x, x', y` states, `z` and `a` parameters (the symbols of `arb_expr`).
pub fn inputs() -> Inputs {
    let s = Symbol::new;
    Inputs::new(s("t"), vec![s("x"), Symbol::with_order("x", 1), s("y")], vec![s("z"), s("a")])
}

/// The tape run the plain way: every instruction by `Op::apply` over a buffer of its exact
/// size (time, states, parameters, constants, temporaries), in order.
pub fn plain(tape: &Tape, t: f64, y: &[f64], p: &[f64]) -> Vec<f64> {
    let mut s = vec![0.0; tape.slot_count()];
    s[0] = t;
    s[1..1 + y.len()].copy_from_slice(y);
    s[1 + y.len()..1 + y.len() + p.len()].copy_from_slice(p);
    let first = 1 + y.len() + p.len();
    s[first..first + tape.constants().len()].copy_from_slice(tape.constants());
    for i in tape.all_instructions() {
        s[i.dst as usize] = i.op.apply(s[i.a as usize], s[i.b as usize]);
    }
    tape.output_slots().iter().map(|o| s[*o as usize]).collect()
}

/// The same bits, or both NaN (a NaN's payload is not part of the result).
pub fn same(u: f64, v: f64) -> bool {
    u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan())
}

/// The tape of `exprs`, each an output, from builder `b`.
pub fn build(exprs: &[Expr], mut b: TapeBuilder) -> Result<Tape, CompileError> {
    let values = exprs.iter().map(|e| b.expr(e, "output")).collect::<Result<Vec<_>, CompileError>>()?;
    b.tape(&values)
}
