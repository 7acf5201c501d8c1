//! The translation of a tape's blocks into the interpreter's [`Code`]: the accumulator forms,
//! `sin` and `cos` of one value together, and the fused pairs.

use super::code::{Ins, K};
use crate::tape::{Instr, Op};

impl Ins {
    /// The instruction for `i`, where `prev` is the slot of the previous instruction's result
    /// (in the accumulator), if there is one.
    fn new(i: &Instr, prev: Option<u32>) -> Ins {
        let (a, b) = (i.a, i.b);
        let (ia, ib) = (Some(a) == prev, Some(b) == prev);
        macro_rules! binary {
            ($s:ident, $as:ident, $sa:ident, $aa:ident) => {
                match (ia, ib) {
                    (false, false) => K::$s { a, b },
                    (true, false) => K::$as { b },
                    (false, true) => K::$sa { a },
                    (true, true) => K::$aa,
                }
            };
        }
        macro_rules! unary {
            ($s:ident, $a:ident) => {
                if ia { K::$a } else { K::$s { a } }
            };
        }
        let k = match i.op {
            Op::Add => binary!(Add, AddAS, AddSA, AddAA),
            Op::Sub => binary!(Sub, SubAS, SubSA, SubAA),
            Op::Mul => binary!(Mul, MulAS, MulSA, MulAA),
            Op::Div => binary!(Div, DivAS, DivSA, DivAA),
            Op::Neg => unary!(Neg, NegA),
            Op::Sqrt => unary!(Sqrt, SqrtA),
            Op::Sin => unary!(Sin, SinA),
            Op::Cos => unary!(Cos, CosA),
            op => K::Apply { op, a, b },
        };
        Ins { d: i.dst, k }
    }

    /// The code of a block of the tape.
    fn block(instrs: &[Instr]) -> Vec<Ins> {
        // pairs of sin and cos: the later one is computed with the earlier one
        let mut partner_of: Vec<Option<usize>> = vec![None; instrs.len()];
        let mut taken = vec![false; instrs.len()];
        for i in 0..instrs.len() {
            if taken[i] {
                continue;
            }
            if let Some(j) = partner(instrs, i).filter(|j| !taken[*j]) {
                partner_of[i] = Some(j);
                taken[j] = true;
            }
        }
        let mut prev = None;
        let mut code = Vec::with_capacity(instrs.len());
        for (k, i) in instrs.iter().enumerate() {
            if taken[k] {
                continue;
            }
            let ins = match partner_of[k] {
                Some(j) => {
                    let (a, other) = (i.a, instrs[j].dst);
                    let k =
                        if i.op == Op::Sin { K::SinCos { a, o: other } } else { K::CosSin { a, o: other } };
                    Ins { d: i.dst, k }
                }
                None => Ins::new(i, prev),
            };
            prev = Some(i.dst);
            code.push(ins);
        }
        // pairs, left to right: a head and the instruction after it, which reads its result
        // from the accumulator (its `A` form says so)
        let mut fused = Vec::with_capacity(code.len());
        let mut k = 0;
        while k < code.len() {
            match code.get(k + 1).and_then(|t| code[k].k.fuse(code[k].d, t.k).map(|p| (t.d, p))) {
                Some((d, k2)) => {
                    fused.push(Ins { d, k: k2 });
                    k += 2;
                }
                None => {
                    fused.push(code[k]);
                    k += 1;
                }
            }
        }
        fused
    }
}

/// The pairing of `sin(x)` and `cos(x)` in a block: instruction `i`, a `sin` or a `cos`, is
/// paired with the first later instruction `j` that computes the other of `sin` and `cos` of
/// the same slot, if the later result can be computed at `i` instead: `i` does not overwrite
/// `x`, nothing between them writes `x`, and nothing between them reads or writes `j`'s slot
/// (so storing it early changes nothing that is read), which is not `i`'s. The two calls are
/// then adjacent in one arm of the loop, where the compiler makes them one `sincos` call where
/// the platform has one; glibc's `sincos` gives the bits of its `sin` and `cos` (checked by
/// the test `sin_cos_pairs_are_bit_identical`).
fn partner(instrs: &[Instr], i: usize) -> Option<usize> {
    let first = instrs[i];
    let want = match first.op {
        Op::Sin => Op::Cos,
        Op::Cos => Op::Sin,
        _ => return None,
    };
    if first.dst == first.a {
        return None;
    }
    for (j, later) in instrs.iter().enumerate().skip(i + 1) {
        if later.op == want && later.a == first.a {
            let between = &instrs[i + 1..j];
            let reads = |x: &Instr, s: u32| x.a == s || (x.op.arity() == 2 && x.b == s);
            let free = later.dst != first.dst
                && between.iter().all(|x| x.dst != later.dst && !reads(x, later.dst) && x.dst != first.a);
            return free.then_some(j);
        }
        if later.dst == first.a {
            return None;
        }
    }
    None
}

/// The smallest size class.
const MIN_CLASS: usize = 64;
/// The largest size class; larger tapes run the checked loop.
const MAX_CLASS: usize = 1 << 18;

/// A tape's instructions for the interpreter, built with the tape.
#[derive(Clone, Debug)]
pub(crate) struct Code {
    pub(super) prelude: Vec<Ins>,
    pub(super) body: Vec<Ins>,
    /// The slot buffer's length: the tape's slot count rounded up to its size class.
    pub(super) len: usize,
}

impl Code {
    /// The code of a tape of `n_slots` slots.
    ///
    /// # Panics
    /// If an instruction names a slot not below `n_slots` (a bug of the tape's builder): the
    /// loop's masked indices rely on it.
    pub(crate) fn new(prelude: &[Instr], body: &[Instr], n_slots: usize) -> Code {
        for i in prelude.iter().chain(body) {
            // (a pair of sin and cos names only these slots too)
            let used = [i.dst, i.a, i.b];
            assert!(
                used.iter().all(|s| (*s as usize) < n_slots),
                "instruction {i:?} outside {n_slots} slots"
            );
        }
        let mut len = MIN_CLASS;
        while len < n_slots && len < MAX_CLASS {
            len *= 8;
        }
        Code { prelude: Ins::block(prelude), body: Ins::block(body), len: len.max(n_slots) }
    }
}
