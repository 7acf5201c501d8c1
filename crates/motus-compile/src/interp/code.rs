//! The interpreter's instructions: the kinds [`K`] (single operations with operands in slots
//! or the accumulator, and fused pairs) and the loop [`exec`] over them.

use super::run::Slots;
use crate::tape::Op;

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
pub(super) struct Ins {
    /// The result's slot.
    pub(super) d: u32,
    pub(super) k: K,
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
        pub(super) enum K {
            $($single)*
            $(
                $pair { a: u32, b: u32, h: u32, c: u32 },
            )*
        }

        impl K {
            /// This head and `tail` as one pair, `h` the head's slot.
            pub(super) fn fuse(self, h: u32, tail: K) -> Option<K> {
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
        pub(super) fn exec<S: Slots + ?Sized>(code: &[Ins], $s: &mut S) {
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
