//! A small deterministic generator for tests' random points (Marsaglia's xorshift64: the same
//! sequence on every machine and run, so a failure names a point that comes back).

pub struct XorShift(u64);

impl XorShift {
    /// The generator from `seed` (nonzero).
    pub fn new(seed: u64) -> XorShift {
        assert_ne!(seed, 0, "xorshift needs a nonzero seed");
        XorShift(seed)
    }

    /// The next value in `[0, 1)`, 53 random bits.
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The next value in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}
