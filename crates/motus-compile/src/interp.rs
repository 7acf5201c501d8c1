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

use std::cell::RefCell;
use std::sync::Arc;

use crate::CompileError;
use crate::tape::{Instr, Op, Tape};

/// An instruction of the interpreter: the tape's operations by kind, with the functions the
/// interpreter calls most as their own arms.
///
/// Every instruction stores its result in its slot `d` and keeps it in an *accumulator*, a
/// local of the loop that stays in a register; an operand that is the previous instruction's
/// result is read from there (`A` in a name: `MulAS` is `acc * s[b]`, `SubSA` is
/// `s[a] - acc`). A chain of operations, each on the last one's result, then runs through a
/// register, as compiled code does, instead of storing and loading every link. The operands
/// are the same values either way (the slot holds what the accumulator holds), so this changes
/// no result.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Ins {
    /// The result's slot.
    d: u32,
    k: K,
}

/// The value of a binary operation `op` in a form: `SS` is `x op y`, `SA` is `x op acc`, `AS`
/// is `acc op y`, `AA` is `acc op acc`; and of the unary `NEG` (`-acc`) and `SQRT`
/// (`acc.sqrt()`), whose `op` is `_`.
macro_rules! form {
    (SS, $op:tt, $x:expr, $y:expr, $acc:expr) => {
        $x $op $y
    };
    (SA, $op:tt, $x:expr, $y:expr, $acc:expr) => {
        $x $op $acc
    };
    (AS, $op:tt, $x:expr, $y:expr, $acc:expr) => {
        $acc $op $y
    };
    (AA, $op:tt, $x:expr, $y:expr, $acc:expr) => {
        $acc $op $acc
    };
    (NEG, $op:tt, $x:expr, $y:expr, $acc:expr) => {
        -$acc
    };
    (SQRT, $op:tt, $x:expr, $y:expr, $acc:expr) => {
        $acc.sqrt()
    };
}

/// The slot operand of a tail in a form (`SA`: `a`, `AS`: `b`; none for the others).
macro_rules! tail_slot {
    (SA, $a:expr, $b:expr) => {
        $a
    };
    (AS, $a:expr, $b:expr) => {
        $b
    };
    (AA, $a:expr, $b:expr) => {
        0
    };
    (NEG, $a:expr, $b:expr) => {
        0
    };
    (SQRT, $a:expr, $b:expr) => {
        0
    };
}

/// The instruction kinds [`K`], and the loop [`exec`] over them, with the *pairs*: a binary
/// operation (the head, in `SS`, `SA` or `AS` form) or a negation or square root of the
/// accumulator, followed by an operation on its result (the tail: binary in `SA` or `AS`
/// form, `MulAA`, a square, or `NegA`, `SqrtA`), fused into one instruction. A pair
/// computes the head into the accumulator and its slot `h`, then the tail on it, with the
/// same `f64` operations in the same order as the two apart: one dispatch instead of two.
macro_rules! define_code {
    (
        singles { $($single:tt)* }
        arms |$s:ident, $acc:ident| { $($arm:tt)* }
        pairs { $($pair:ident = $head:ident $hop:tt $hform:ident, $tail:ident $top:tt $tform:ident;)* }
    ) => {
        /// An instruction's operation and operands (`S`: a slot, `A`: the accumulator).
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[repr(u8)]
        enum K {
            $($single)*
            $(
                $pair { a: u32, b: u32, h: u32, c: u32 },
            )*
        }

        impl K {
            /// This head and `tail` as one pair, `h` the head's slot.
            fn fuse(self, h: u32, tail: K) -> Option<K> {
                let (a, b) = self.operands();
                let (ta, tb) = tail.operands();
                match (self, tail) {
                    $(
                        (K::$head { .. }, K::$tail { .. }) => {
                            let c = tail_slot!($tform, ta, tb);
                            Some(K::$pair { a, b, h, c })
                        }
                    )*
                    _ => None,
                }
            }
        }

        /// The loop over the slots `s`.
        #[inline(always)]
        fn exec<S: Slots + ?Sized>(code: &[Ins], $s: &mut S) {
            let mut $acc = 0.0f64;
            for i in code {
                $acc = match i.k {
                    $($arm)*
                    $(
                        // (a form reads only some of the operands)
                        #[allow(unused_variables)]
                        K::$pair { a, b, h, c } => {
                            let v = form!($hform, $hop, $s.get(a), $s.get(b), $acc);
                            $s.set(h, v);
                            form!($tform, $top, $s.get(c), $s.get(c), v)
                        }
                    )*
                };
                $s.set(i.d, $acc);
            }
        }
    };
}

define_code! {
    singles {
        Add { a: u32, b: u32 },
        AddAS { b: u32 },
        AddSA { a: u32 },
        AddAA,
        Sub { a: u32, b: u32 },
        SubAS { b: u32 },
        SubSA { a: u32 },
        SubAA,
        Mul { a: u32, b: u32 },
        MulAS { b: u32 },
        MulSA { a: u32 },
        MulAA,
        Div { a: u32, b: u32 },
        DivAS { b: u32 },
        DivSA { a: u32 },
        DivAA,
        Neg { a: u32 },
        NegA,
        Sqrt { a: u32 },
        SqrtA,
        Sin { a: u32 },
        SinA,
        Cos { a: u32 },
        CosA,
        /// `sin(s[a])` into `d` (and the accumulator), `cos(s[a])` into `o`: a `sin` and a
        /// `cos` of the same value, the later one moved up to the earlier (see [`partner`]).
        SinCos { a: u32, o: u32 },
        /// `cos(s[a])` into `d` (and the accumulator), `sin(s[a])` into `o`.
        CosSin { a: u32, o: u32 },
        /// Every other operation, by [`Op::apply`], its operands from their slots.
        Apply { op: Op, a: u32, b: u32 },
    }
    arms |s, acc| {
        K::Add { a, b } => s.get(a) + s.get(b),
        K::AddAS { b } => acc + s.get(b),
        K::AddSA { a } => s.get(a) + acc,
        K::AddAA => acc + acc,
        K::Sub { a, b } => s.get(a) - s.get(b),
        K::SubAS { b } => acc - s.get(b),
        K::SubSA { a } => s.get(a) - acc,
        // not 0 (nor 1) for infinities and NaN: the tape's own operation
        #[allow(clippy::eq_op)]
        K::SubAA => acc - acc,
        K::Mul { a, b } => s.get(a) * s.get(b),
        K::MulAS { b } => acc * s.get(b),
        K::MulSA { a } => s.get(a) * acc,
        K::MulAA => acc * acc,
        K::Div { a, b } => s.get(a) / s.get(b),
        K::DivAS { b } => acc / s.get(b),
        K::DivSA { a } => s.get(a) / acc,
        #[allow(clippy::eq_op)]
        K::DivAA => acc / acc,
        K::Neg { a } => -s.get(a),
        K::NegA => -acc,
        K::Sqrt { a } => s.get(a).sqrt(),
        K::SqrtA => acc.sqrt(),
        K::Sin { a } => s.get(a).sin(),
        K::SinA => acc.sin(),
        K::Cos { a } => s.get(a).cos(),
        K::CosA => acc.cos(),
        K::SinCos { a, o } => {
            let x = s.get(a);
            let (sin, cos) = (x.sin(), x.cos());
            s.set(o, cos);
            sin
        }
        K::CosSin { a, o } => {
            let x = s.get(a);
            let (sin, cos) = (x.sin(), x.cos());
            s.set(o, sin);
            cos
        }
        K::Apply { op, a, b } => op.apply(s.get(a), s.get(b)),
    }
    pairs {
        AddSSAddSA = Add + SS, AddSA + SA;
        AddSSAddAS = Add + SS, AddAS + AS;
        AddSSSubSA = Add + SS, SubSA - SA;
        AddSSSubAS = Add + SS, SubAS - AS;
        AddSSMulSA = Add + SS, MulSA * SA;
        AddSSMulAS = Add + SS, MulAS * AS;
        AddSSDivSA = Add + SS, DivSA / SA;
        AddSSDivAS = Add + SS, DivAS / AS;
        AddSSMulAA = Add + SS, MulAA * AA;
        AddSSNeg = Add + SS, NegA _ NEG;
        AddSSSqrt = Add + SS, SqrtA _ SQRT;
        AddSAAddSA = AddSA + SA, AddSA + SA;
        AddSAAddAS = AddSA + SA, AddAS + AS;
        AddSASubSA = AddSA + SA, SubSA - SA;
        AddSASubAS = AddSA + SA, SubAS - AS;
        AddSAMulSA = AddSA + SA, MulSA * SA;
        AddSAMulAS = AddSA + SA, MulAS * AS;
        AddSADivSA = AddSA + SA, DivSA / SA;
        AddSADivAS = AddSA + SA, DivAS / AS;
        AddSAMulAA = AddSA + SA, MulAA * AA;
        AddSANeg = AddSA + SA, NegA _ NEG;
        AddSASqrt = AddSA + SA, SqrtA _ SQRT;
        AddASAddSA = AddAS + AS, AddSA + SA;
        AddASAddAS = AddAS + AS, AddAS + AS;
        AddASSubSA = AddAS + AS, SubSA - SA;
        AddASSubAS = AddAS + AS, SubAS - AS;
        AddASMulSA = AddAS + AS, MulSA * SA;
        AddASMulAS = AddAS + AS, MulAS * AS;
        AddASDivSA = AddAS + AS, DivSA / SA;
        AddASDivAS = AddAS + AS, DivAS / AS;
        AddASMulAA = AddAS + AS, MulAA * AA;
        AddASNeg = AddAS + AS, NegA _ NEG;
        AddASSqrt = AddAS + AS, SqrtA _ SQRT;
        SubSSAddSA = Sub - SS, AddSA + SA;
        SubSSAddAS = Sub - SS, AddAS + AS;
        SubSSSubSA = Sub - SS, SubSA - SA;
        SubSSSubAS = Sub - SS, SubAS - AS;
        SubSSMulSA = Sub - SS, MulSA * SA;
        SubSSMulAS = Sub - SS, MulAS * AS;
        SubSSDivSA = Sub - SS, DivSA / SA;
        SubSSDivAS = Sub - SS, DivAS / AS;
        SubSSMulAA = Sub - SS, MulAA * AA;
        SubSSNeg = Sub - SS, NegA _ NEG;
        SubSSSqrt = Sub - SS, SqrtA _ SQRT;
        SubSAAddSA = SubSA - SA, AddSA + SA;
        SubSAAddAS = SubSA - SA, AddAS + AS;
        SubSASubSA = SubSA - SA, SubSA - SA;
        SubSASubAS = SubSA - SA, SubAS - AS;
        SubSAMulSA = SubSA - SA, MulSA * SA;
        SubSAMulAS = SubSA - SA, MulAS * AS;
        SubSADivSA = SubSA - SA, DivSA / SA;
        SubSADivAS = SubSA - SA, DivAS / AS;
        SubSAMulAA = SubSA - SA, MulAA * AA;
        SubSANeg = SubSA - SA, NegA _ NEG;
        SubSASqrt = SubSA - SA, SqrtA _ SQRT;
        SubASAddSA = SubAS - AS, AddSA + SA;
        SubASAddAS = SubAS - AS, AddAS + AS;
        SubASSubSA = SubAS - AS, SubSA - SA;
        SubASSubAS = SubAS - AS, SubAS - AS;
        SubASMulSA = SubAS - AS, MulSA * SA;
        SubASMulAS = SubAS - AS, MulAS * AS;
        SubASDivSA = SubAS - AS, DivSA / SA;
        SubASDivAS = SubAS - AS, DivAS / AS;
        SubASMulAA = SubAS - AS, MulAA * AA;
        SubASNeg = SubAS - AS, NegA _ NEG;
        SubASSqrt = SubAS - AS, SqrtA _ SQRT;
        MulSSAddSA = Mul * SS, AddSA + SA;
        MulSSAddAS = Mul * SS, AddAS + AS;
        MulSSSubSA = Mul * SS, SubSA - SA;
        MulSSSubAS = Mul * SS, SubAS - AS;
        MulSSMulSA = Mul * SS, MulSA * SA;
        MulSSMulAS = Mul * SS, MulAS * AS;
        MulSSDivSA = Mul * SS, DivSA / SA;
        MulSSDivAS = Mul * SS, DivAS / AS;
        MulSSMulAA = Mul * SS, MulAA * AA;
        MulSSNeg = Mul * SS, NegA _ NEG;
        MulSSSqrt = Mul * SS, SqrtA _ SQRT;
        MulSAAddSA = MulSA * SA, AddSA + SA;
        MulSAAddAS = MulSA * SA, AddAS + AS;
        MulSASubSA = MulSA * SA, SubSA - SA;
        MulSASubAS = MulSA * SA, SubAS - AS;
        MulSAMulSA = MulSA * SA, MulSA * SA;
        MulSAMulAS = MulSA * SA, MulAS * AS;
        MulSADivSA = MulSA * SA, DivSA / SA;
        MulSADivAS = MulSA * SA, DivAS / AS;
        MulSAMulAA = MulSA * SA, MulAA * AA;
        MulSANeg = MulSA * SA, NegA _ NEG;
        MulSASqrt = MulSA * SA, SqrtA _ SQRT;
        MulASAddSA = MulAS * AS, AddSA + SA;
        MulASAddAS = MulAS * AS, AddAS + AS;
        MulASSubSA = MulAS * AS, SubSA - SA;
        MulASSubAS = MulAS * AS, SubAS - AS;
        MulASMulSA = MulAS * AS, MulSA * SA;
        MulASMulAS = MulAS * AS, MulAS * AS;
        MulASDivSA = MulAS * AS, DivSA / SA;
        MulASDivAS = MulAS * AS, DivAS / AS;
        MulASMulAA = MulAS * AS, MulAA * AA;
        MulASNeg = MulAS * AS, NegA _ NEG;
        MulASSqrt = MulAS * AS, SqrtA _ SQRT;
        DivSSAddSA = Div / SS, AddSA + SA;
        DivSSAddAS = Div / SS, AddAS + AS;
        DivSSSubSA = Div / SS, SubSA - SA;
        DivSSSubAS = Div / SS, SubAS - AS;
        DivSSMulSA = Div / SS, MulSA * SA;
        DivSSMulAS = Div / SS, MulAS * AS;
        DivSSDivSA = Div / SS, DivSA / SA;
        DivSSDivAS = Div / SS, DivAS / AS;
        DivSSMulAA = Div / SS, MulAA * AA;
        DivSSNeg = Div / SS, NegA _ NEG;
        DivSSSqrt = Div / SS, SqrtA _ SQRT;
        DivSAAddSA = DivSA / SA, AddSA + SA;
        DivSAAddAS = DivSA / SA, AddAS + AS;
        DivSASubSA = DivSA / SA, SubSA - SA;
        DivSASubAS = DivSA / SA, SubAS - AS;
        DivSAMulSA = DivSA / SA, MulSA * SA;
        DivSAMulAS = DivSA / SA, MulAS * AS;
        DivSADivSA = DivSA / SA, DivSA / SA;
        DivSADivAS = DivSA / SA, DivAS / AS;
        DivSAMulAA = DivSA / SA, MulAA * AA;
        DivSANeg = DivSA / SA, NegA _ NEG;
        DivSASqrt = DivSA / SA, SqrtA _ SQRT;
        DivASAddSA = DivAS / AS, AddSA + SA;
        DivASAddAS = DivAS / AS, AddAS + AS;
        DivASSubSA = DivAS / AS, SubSA - SA;
        DivASSubAS = DivAS / AS, SubAS - AS;
        DivASMulSA = DivAS / AS, MulSA * SA;
        DivASMulAS = DivAS / AS, MulAS * AS;
        DivASDivSA = DivAS / AS, DivSA / SA;
        DivASDivAS = DivAS / AS, DivAS / AS;
        DivASMulAA = DivAS / AS, MulAA * AA;
        DivASNeg = DivAS / AS, NegA _ NEG;
        DivASSqrt = DivAS / AS, SqrtA _ SQRT;
        NegAddSA = NegA _ NEG, AddSA + SA;
        NegAddAS = NegA _ NEG, AddAS + AS;
        NegSubSA = NegA _ NEG, SubSA - SA;
        NegSubAS = NegA _ NEG, SubAS - AS;
        NegMulSA = NegA _ NEG, MulSA * SA;
        NegMulAS = NegA _ NEG, MulAS * AS;
        NegDivSA = NegA _ NEG, DivSA / SA;
        NegDivAS = NegA _ NEG, DivAS / AS;
        NegMulAA = NegA _ NEG, MulAA * AA;
        SqrtAddSA = SqrtA _ SQRT, AddSA + SA;
        SqrtAddAS = SqrtA _ SQRT, AddAS + AS;
        SqrtSubSA = SqrtA _ SQRT, SubSA - SA;
        SqrtSubAS = SqrtA _ SQRT, SubAS - AS;
        SqrtMulSA = SqrtA _ SQRT, MulSA * SA;
        SqrtMulAS = SqrtA _ SQRT, MulAS * AS;
        SqrtDivSA = SqrtA _ SQRT, DivSA / SA;
        SqrtDivAS = SqrtA _ SQRT, DivAS / AS;
        SqrtMulAA = SqrtA _ SQRT, MulAA * AA;
    }
}

impl K {
    /// The slot operands `(a, b)` of a single operation, `0` where it has none (pairs are
    /// never fused again).
    fn operands(self) -> (u32, u32) {
        match self {
            K::Add { a, b } | K::Sub { a, b } | K::Mul { a, b } | K::Div { a, b } => (a, b),
            K::AddAS { b } | K::SubAS { b } | K::MulAS { b } | K::DivAS { b } => (0, b),
            K::AddSA { a } | K::SubSA { a } | K::MulSA { a } | K::DivSA { a } => (a, 0),
            _ => (0, 0),
        }
    }
}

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
    prelude: Vec<Ins>,
    body: Vec<Ins>,
    /// The slot buffer's length: the tape's slot count rounded up to its size class.
    len: usize,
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

/// Run `code` over `s`, a buffer of [`Code::len`] slots.
#[inline]
fn run(code: &[Ins], s: &mut [f64]) {
    macro_rules! classes {
        ($($n:literal)*) => {
            $(if let Ok(s) = <&mut [f64; $n]>::try_from(&mut *s) {
                return run_class(code, s);
            })*
        };
    }
    // the size classes: MIN_CLASS times powers of 8 up to MAX_CLASS
    classes!(64 512 4096 32768 262144);
    run_checked(code, s)
}

/// The loop over `s`, with the slot `x` read as `s[at(x)]`.
/// Slots the loop reads and writes by index.
trait Slots {
    fn get(&self, i: u32) -> f64;
    fn set(&mut self, i: u32, v: f64);
}

/// A buffer of a size class: indices masked by `N - 1` (a no-op for the code's slots, which
/// are below `N`), so that the compiler needs no bounds check.
impl<const N: usize> Slots for [f64; N] {
    #[inline(always)]
    fn get(&self, i: u32) -> f64 {
        self[i as usize & (N - 1)]
    }

    #[inline(always)]
    fn set(&mut self, i: u32, v: f64) {
        self[i as usize & (N - 1)] = v;
    }
}

/// A buffer of any length: indices checked.
impl Slots for [f64] {
    #[inline(always)]
    fn get(&self, i: u32) -> f64 {
        self[i as usize]
    }

    #[inline(always)]
    fn set(&mut self, i: u32, v: f64) {
        self[i as usize] = v;
    }
}

/// The loop over a buffer of a size class: masked indices, no bounds checks.
#[inline(never)]
fn run_class<const N: usize>(code: &[Ins], s: &mut [f64; N]) {
    const { assert!(N.is_power_of_two()) };
    exec(code, s)
}

/// The loop over a buffer of any length, indices checked.
#[inline(never)]
fn run_checked(code: &[Ins], s: &mut [f64]) {
    exec(code, s)
}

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

#[cfg(test)]
mod tests {
    use motus_expr::strategy::arb_expr;
    use motus_expr::{Expr, Symbol, parse};
    use proptest::prelude::*;

    use super::*;
    use crate::Inputs;

    fn inputs() -> Inputs {
        let s = Symbol::new;
        Inputs::new(s("t"), vec![s("x"), Symbol::with_order("x", 1), s("y"), s("z")], vec![s("a")])
    }

    fn tape(srcs: &[&str]) -> Tape {
        let exprs: Vec<Expr> = srcs.iter().map(|e| parse(e).expect("parses")).collect();
        Tape::compile(&exprs, &inputs()).expect("compiles")
    }

    /// The tape run the plain way: every instruction of the tape, in order, by `Op::apply`
    /// over a buffer of its exact size, no accumulator, no pairs.
    fn reference(tape: &Tape, t: f64, y: &[f64], p: &[f64]) -> Vec<f64> {
        let mut s = vec![0.0; tape.slot_count()];
        s[0] = t;
        s[1..1 + y.len()].copy_from_slice(y);
        s[1 + y.len()..1 + y.len() + p.len()].copy_from_slice(p);
        let first = tape.first_const();
        s[first..first + tape.consts.len()].copy_from_slice(&tape.consts);
        for i in tape.all_instructions() {
            s[i.dst as usize] = i.op.apply(s[i.a as usize], s[i.b as usize]);
        }
        tape.outputs.iter().map(|o| s[*o as usize]).collect()
    }

    fn same(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len()
            && a.iter().zip(b).all(|(u, v)| u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan()))
    }

    fn kinds(tape: &Tape) -> Vec<K> {
        tape.code.prelude.iter().chain(&tape.code.body).map(|i| i.k).collect()
    }

    #[test]
    fn chains_run_through_the_accumulator_and_pairs() {
        // x*y, then z*(x*y), its sine, its square, minus x/(x*y*z); x'*y - z, over x
        let t = tape(&["sin(x*y*z)^2 - x/(x*y*z)", "(x'*y - z)/x"]);
        let k = kinds(&t);
        let expected = [
            K::MulSSMulSA { a: 1, b: 3, h: 6, c: 4 },
            K::SinA,
            K::MulAA,
            K::DivSSSubSA { a: 1, b: 6, h: 6, c: 7 },
            K::MulSSSubAS { a: 2, b: 3, h: 7, c: 4 },
            K::DivAS { b: 1 },
        ];
        assert_eq!(k, expected, "{t}");
        let (y, p) = ([0.3, -1.2, 0.7, 2.5], [0.9]);
        let mut out = [0.0; 2];
        t.eval(0.5, &y, &p, &mut out);
        assert!(same(&out, &reference(&t, 0.5, &y, &p)));
    }

    #[test]
    fn unary_heads_and_tails_are_paired() {
        let t = tape(&["sqrt(x - y)", "sqrt(x'*z + y)*x"]);
        let k = kinds(&t);
        assert!(k.contains(&K::SubSSSqrt { a: 1, b: 3, h: 6, c: 0 }), "{k:?}\n{t}");
        assert!(k.iter().any(|k| matches!(k, K::SqrtMulSA { .. } | K::SqrtMulAS { .. })), "{k:?}\n{t}");
        let (y, p) = ([2.3, -1.2, 0.7, 2.5], [0.9]);
        let mut out = [0.0; 2];
        t.eval(0.5, &y, &p, &mut out);
        assert!(same(&out, &reference(&t, 0.5, &y, &p)));
    }

    #[test]
    fn sin_and_cos_of_one_value_are_paired() {
        let t = tape(&["cos(x)*y + sin(x)", "sin(y)", "z*cos(y)", "sin(a)*cos(a)", "sin(x')"]);
        let k = kinds(&t);
        let pairs = k.iter().filter(|k| matches!(k, K::SinCos { .. } | K::CosSin { .. })).count();
        assert_eq!(pairs, 3, "{k:?}\n{t}");
        assert_eq!(t.count(Op::Sin) + t.count(Op::Cos), 7);
        let (y, p) = ([0.3, -1.2, 0.7, 2.5], [0.9]);
        let mut out = [0.0; 5];
        t.eval(0.5, &y, &p, &mut out);
        assert!(same(&out, &reference(&t, 0.5, &y, &p)));
    }

    /// Pairs respect the slots: no pair when the value is overwritten in between, nor when the
    /// later result's slot is read in between (it holds a live value until then).
    #[test]
    fn pairs_respect_slot_reuse() {
        let i = |op, dst, a, b| Instr { op, dst, a, b };
        let prog = [
            i(Op::Mul, 6, 1, 2),
            i(Op::Sin, 7, 6, 0),
            i(Op::Add, 6, 7, 1), // s6 is another value: cos(s6) below is not sin(s6)'s partner
            i(Op::Cos, 8, 6, 0),
            i(Op::Cos, 9, 7, 0),
            i(Op::Mul, 5, 10, 9), // reads s10 before sin(s7) writes it: no pair for s7
            i(Op::Sin, 10, 7, 0),
            i(Op::Cos, 4, 1, 0),
            i(Op::Mul, 3, 4, 4),
            i(Op::Sin, 0, 1, 0), // pairs with cos(s1)
        ];
        let code = Code::new(&[], &prog, 11);
        let k: Vec<K> = code.body.iter().map(|i| i.k).collect();
        let paired =
            |x: u32| k.iter().any(|k| matches!(k, K::SinCos { a, .. } | K::CosSin { a, .. } if *a == x));
        assert!(!paired(6) && !paired(7), "{k:?}");
        assert!(k.contains(&K::CosSin { a: 1, o: 0 }), "{k:?}");
        let mut s = vec![0.0; code.len];
        let mut r = vec![0.0; 11];
        for (k, v) in [0.3, 0.4, -1.3, 2.2, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.7].iter().enumerate() {
            s[k] = *v;
            r[k] = *v;
        }
        run(&code.body, &mut s);
        for i in &prog {
            r[i.dst as usize] = i.op.apply(r[i.a as usize], r[i.b as usize]);
        }
        assert!(same(&s[..11], &r), "{s:?} vs {r:?}");
    }

    /// `sin` and `cos` computed together (one `sincos` call where the compiler makes one) give
    /// the bits of `f64::sin` and `f64::cos` apart, on small, large, huge and special values.
    #[test]
    fn sin_cos_pairs_are_bit_identical() {
        let t = tape(&["sin(x)", "cos(x)"]);
        assert!(kinds(&t).iter().any(|k| matches!(k, K::SinCos { .. })));
        let mut xs =
            vec![0.0, -0.0, 1e-300, 1e-10, 0.5, 0.85, 2.4, std::f64::consts::PI, 1e5, 1e8, 1e22, 1e300];
        xs.extend([f64::INFINITY, f64::NEG_INFINITY, f64::NAN, f64::MIN_POSITIVE, f64::MAX]);
        // a deterministic spread over many magnitudes
        let mut u = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..20000 {
            u ^= u << 13;
            u ^= u >> 7;
            u ^= u << 17;
            let m = (u >> 11) as f64 / (1u64 << 53) as f64;
            let e = ((u & 0x3f) as i32) - 20;
            xs.push((m - 0.5) * 2f64.powi(e));
        }
        let mut out = [0.0; 2];
        for x in xs.iter().flat_map(|x| [*x, -*x]) {
            t.eval(0.0, &[x, 0.0, 0.0, 0.0], &[0.0], &mut out);
            assert!(same(&out, &[x.sin(), x.cos()]), "{x:e}: {out:?} vs {:?}", [x.sin(), x.cos()]);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

        /// Random tapes: the interpreter (accumulator forms, sin-cos pairs, size classes), bound
        /// or not, gives the bits of the plain run of the tape's instructions.
        #[test]
        fn code_agrees_with_the_plain_run(
            exprs in prop::collection::vec(arb_expr(), 1..8),
            points in prop::collection::vec((prop::array::uniform4(-3.0f64..3.0), -3.0f64..3.0), 4),
        ) {
            let tape = Tape::compile(&exprs, &inputs()).expect("compiles");
            let n = exprs.len();
            let mut bound = tape.bind(&[0.0]).expect("one parameter");
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            for (y, p) in points {
                let r = reference(&tape, 0.25, &y, &[p]);
                tape.eval(0.25, &y, &[p], &mut a);
                bound.set_parameters(&[p]).expect("one parameter");
                bound.call(0.25, &y, &mut b);
                prop_assert!(same(&a, &r), "eval {a:?} vs {r:?}\n{tape}");
                prop_assert!(same(&b, &r), "bound {b:?} vs {r:?}\n{tape}");
            }
        }
    }
}
