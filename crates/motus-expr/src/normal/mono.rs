//! `Mono`: a monomial, its kernels held inline up to six (no allocation), on the heap beyond.
//!
//! Monomials are made and dropped by the hundred thousand in a derivation (every product of
//! terms makes one), and most name at most six kernels (the chain's have four to six): held
//! in a `Vec`, their malloc and free were a quarter of the chain's derivation. Equality, order
//! and hash are those of the slice, so of the `Vec` this replaces. The only `unsafe` of the
//! crate is here, the initialised prefix of the inline buffer (`len` counts it); the tests
//! below run each operation at every length across the inline/heap boundary (and under
//! valgrind's memcheck without an error, see docs/performance.md).

use std::cmp::Ordering;
use std::hash::{Hash, Hasher};
use std::mem::MaybeUninit;
use std::ops::{Deref, DerefMut};

use crate::Expr;

/// A kernel and its exponent.
type Factor = (Expr, i32);

/// Factors held without allocation.
const INLINE: usize = 6;

/// A monomial: kernels with nonzero exponents, sorted by kernel (the invariant is kept by
/// the code that builds it, as for the `Vec` this replaces).
pub(crate) struct Mono(Repr);

enum Repr {
    /// `buf[..len]` initialised, the rest not.
    Inline {
        len: u8,
        buf: [MaybeUninit<Factor>; INLINE],
    },
    Heap(Vec<Factor>),
}

impl Drop for Repr {
    fn drop(&mut self) {
        if let Repr::Inline { len, buf } = self {
            let n = usize::from(*len);
            *len = 0;
            // SAFETY: the first `n` slots are initialised and, with `len` now 0, dropped once
            unsafe {
                std::ptr::drop_in_place(std::ptr::slice_from_raw_parts_mut(
                    buf.as_mut_ptr().cast::<Factor>(),
                    n,
                ))
            }
        }
    }
}

impl Mono {
    /// The empty monomial (the constant 1).
    pub(crate) const fn new() -> Mono {
        Mono(Repr::Inline { len: 0, buf: [const { MaybeUninit::uninit() }; INLINE] })
    }

    /// The monomial of one factor.
    pub(crate) fn single(f: Factor) -> Mono {
        let mut m = Mono::new();
        m.push(f);
        m
    }

    #[inline]
    pub(crate) fn as_slice(&self) -> &[Factor] {
        match &self.0 {
            // SAFETY: `buf[..len]` is initialised
            Repr::Inline { len, buf } => unsafe {
                std::slice::from_raw_parts(buf.as_ptr().cast::<Factor>(), usize::from(*len))
            },
            Repr::Heap(v) => v,
        }
    }

    #[inline]
    pub(crate) fn as_mut_slice(&mut self) -> &mut [Factor] {
        match &mut self.0 {
            // SAFETY: `buf[..len]` is initialised
            Repr::Inline { len, buf } => unsafe {
                std::slice::from_raw_parts_mut(buf.as_mut_ptr().cast::<Factor>(), usize::from(*len))
            },
            Repr::Heap(v) => v,
        }
    }

    /// Move the inline factors to a vector of capacity `capacity` (at least the length).
    #[cold]
    fn spill(&mut self, capacity: usize) -> &mut Vec<Factor> {
        if let Repr::Inline { len, buf } = &mut self.0 {
            let n = usize::from(*len);
            // (the factors leave the buffer: it must not drop them)
            *len = 0;
            let mut v = Vec::with_capacity(capacity.max(n));
            // SAFETY: the first `n` slots were initialised; each is read once and, with `len`
            // 0, never dropped in place
            v.extend(buf[..n].iter().map(|f| unsafe { f.assume_init_read() }));
            self.0 = Repr::Heap(v);
        }
        match &mut self.0 {
            Repr::Heap(v) => v,
            Repr::Inline { .. } => unreachable!("spilled above"),
        }
    }

    #[inline]
    pub(crate) fn push(&mut self, f: Factor) {
        match &mut self.0 {
            Repr::Inline { len, buf } if usize::from(*len) < INLINE => {
                buf[usize::from(*len)].write(f);
                *len += 1;
            }
            Repr::Inline { .. } => self.spill(2 * INLINE).push(f),
            Repr::Heap(v) => v.push(f),
        }
    }

    pub(crate) fn extend_from_slice(&mut self, fs: &[Factor]) {
        let total = self.len() + fs.len();
        match &mut self.0 {
            Repr::Inline { .. } if total <= INLINE => fs.iter().for_each(|f| self.push(f.clone())),
            Repr::Inline { .. } => self.spill(total).extend_from_slice(fs),
            Repr::Heap(v) => v.extend_from_slice(fs),
        }
    }

    /// Keep the factors for which `keep` holds, in order.
    pub(crate) fn retain(&mut self, mut keep: impl FnMut(&Factor) -> bool) {
        match &mut self.0 {
            Repr::Heap(v) => v.retain(keep),
            // (copies of a few kernels: no allocation)
            Repr::Inline { .. } => *self = self.iter().filter(|f| keep(f)).cloned().collect(),
        }
    }

    /// Remove the factor at `i` (which must exist), keeping the order of the others.
    pub(crate) fn remove(&mut self, i: usize) -> Factor {
        match &mut self.0 {
            Repr::Heap(v) => v.remove(i),
            Repr::Inline { .. } => {
                self.as_mut_slice()[i..].rotate_left(1);
                let Repr::Inline { len, buf } = &mut self.0 else { unreachable!("inline") };
                *len -= 1;
                // SAFETY: the slot was the last initialised one; with `len` lowered it is
                // read once and never dropped in place
                unsafe { buf[usize::from(*len)].assume_init_read() }
            }
        }
    }

    pub(crate) fn into_vec(mut self) -> Vec<Factor> {
        std::mem::take(self.spill(0))
    }
}

impl Default for Mono {
    fn default() -> Mono {
        Mono::new()
    }
}

impl Clone for Mono {
    fn clone(&self) -> Mono {
        match &self.0 {
            Repr::Heap(v) if v.len() > INLINE => Mono(Repr::Heap(v.clone())),
            _ => {
                // (slot by slot into a fresh buffer: no test of the length per factor)
                let mut out = Mono::new();
                let Repr::Inline { len, buf } = &mut out.0 else { unreachable!("a new monomial is inline") };
                for (slot, f) in buf.iter_mut().zip(self.as_slice()) {
                    slot.write(f.clone());
                    *len += 1;
                }
                out
            }
        }
    }
}

impl From<Vec<Factor>> for Mono {
    fn from(v: Vec<Factor>) -> Mono {
        if v.len() > INLINE {
            return Mono(Repr::Heap(v));
        }
        v.into_iter().collect()
    }
}

impl Deref for Mono {
    type Target = [Factor];
    fn deref(&self) -> &[Factor] {
        self.as_slice()
    }
}

impl DerefMut for Mono {
    fn deref_mut(&mut self) -> &mut [Factor] {
        self.as_mut_slice()
    }
}

impl FromIterator<Factor> for Mono {
    fn from_iter<I: IntoIterator<Item = Factor>>(iter: I) -> Mono {
        let mut m = Mono::new();
        for f in iter {
            m.push(f);
        }
        m
    }
}

impl<'a> IntoIterator for &'a Mono {
    type Item = &'a Factor;
    type IntoIter = std::slice::Iter<'a, Factor>;
    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl IntoIterator for Mono {
    type Item = Factor;
    type IntoIter = std::vec::IntoIter<Factor>;
    fn into_iter(self) -> Self::IntoIter {
        self.into_vec().into_iter()
    }
}

impl PartialEq for Mono {
    fn eq(&self, other: &Mono) -> bool {
        self.as_slice() == other.as_slice()
    }
}
impl Eq for Mono {}

impl PartialOrd for Mono {
    fn partial_cmp(&self, other: &Mono) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Mono {
    fn cmp(&self, other: &Mono) -> Ordering {
        self.as_slice().cmp(other.as_slice())
    }
}

impl Hash for Mono {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.as_slice().hash(state);
    }
}

impl std::fmt::Debug for Mono {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.as_slice().fmt(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn factors(n: usize) -> Vec<Factor> {
        (0..n).map(|i| (Expr::var(&format!("k{i}")), i as i32 + 1)).collect()
    }

    #[test]
    fn every_length_holds_its_factors_in_order() {
        for n in 0..16 {
            let v = factors(n);
            let pushed: Mono = v.iter().cloned().collect();
            assert_eq!(pushed.as_slice(), v.as_slice(), "pushed one by one, length {n}");
            assert_eq!(Mono::from(v.clone()).as_slice(), v.as_slice(), "from a vector, length {n}");
            let mut extended = Mono::new();
            extended.extend_from_slice(&v[..n / 2]);
            extended.extend_from_slice(&v[n / 2..]);
            assert_eq!(extended.as_slice(), v.as_slice(), "extended, length {n}");
            assert_eq!(pushed.clone().into_vec(), v, "back to a vector, length {n}");
        }
    }

    #[test]
    fn order_equality_and_retain_are_those_of_the_vector() {
        let all: Vec<Vec<Factor>> = (0..15).map(factors).collect();
        for a in &all {
            for b in &all {
                let (ma, mb) = (Mono::from(a.clone()), Mono::from(b.clone()));
                assert_eq!(ma.cmp(&mb), a.cmp(b));
                assert_eq!(ma == mb, a == b);
            }
            // a heap monomial of a short length compares equal to the inline one
            assert_eq!(Mono(Repr::Heap(a.clone())), Mono::from(a.clone()));
            for mono in [Mono::from(a.clone()), Mono(Repr::Heap(a.clone()))] {
                assert_eq!(mono.clone().as_slice(), a.as_slice(), "a copy");
                assert_eq!(mono.clone().into_vec(), *a, "a copy back to a vector");
                let mut kept = mono.clone();
                kept.retain(|(_, e)| e % 2 == 0);
                let expected: Vec<Factor> = a.iter().filter(|(_, e)| e % 2 == 0).cloned().collect();
                assert_eq!(kept.as_slice(), expected.as_slice());
                for i in 0..a.len() {
                    let (mut removed, mut expected) = (mono.clone(), a.clone());
                    assert_eq!(removed.remove(i), expected.remove(i));
                    assert_eq!(removed.as_slice(), expected.as_slice());
                }
            }
        }
    }
}
