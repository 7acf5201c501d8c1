//! The uniform draws of `--random`: SplitMix64 (Steele, Lea and Flood 2014; the generator of
//! Java's `SplittableRandom`), counter-based so that any draw is computed alone, from the seed,
//! the variable's position among the `--random` axes and the draw's number — the same on every
//! platform (integer arithmetic, then one IEEE multiplication and addition) and whatever the
//! order the runs are computed in.

/// The golden-ratio increment of SplitMix64.
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function (Stafford's variant 13).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Draw `draw` of variable `variable` under `seed`: the `draw`-th output of a SplitMix64
/// stream whose seed is `mix(seed ^ mix((variable + 1) * GAMMA))`, as a double in `[0, 1)`
/// (its top 53 bits over 2^53).
pub fn unit(seed: u64, variable: usize, draw: usize) -> f64 {
    let stream = mix(seed ^ mix((variable as u64).wrapping_add(1).wrapping_mul(GAMMA)));
    let bits = mix(stream.wrapping_add((draw as u64).wrapping_add(1).wrapping_mul(GAMMA)));
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// `low + (high - low) * u` for the draw's `u` in `[0, 1)`.
pub fn uniform(seed: u64, variable: usize, draw: usize, low: f64, high: f64) -> f64 {
    low + (high - low) * unit(seed, variable, draw)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_reference_values() {
        // SplitMix64 seeded with 0 gives 0xE220A8397B1DCDAF first (the reference sequence)
        assert_eq!(mix(GAMMA), 0xE220_A839_7B1D_CDAF);
        let u: Vec<f64> = (0..1000).map(|d| unit(7, 0, d)).collect();
        assert!(u.iter().all(|u| (0.0..1.0).contains(u)));
        let mean = u.iter().sum::<f64>() / 1000.0;
        assert!((mean - 0.5).abs() < 0.05, "mean {mean}");
        assert_ne!(unit(7, 0, 0), unit(7, 1, 0));
        assert_ne!(unit(7, 0, 0), unit(8, 0, 0));
    }
}
