//! Running [`Code`](super::Code) over a slot buffer: the size classes, masked or checked
//! indices.

use super::code::{Ins, exec};

/// Run `code` over `s`, a buffer of [`Code::len`] slots.
#[inline]
pub(super) fn run(code: &[Ins], s: &mut [f64]) {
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
pub(super) trait Slots {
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
