//! The four problems of the peers bench (issue 16, "the solver's fixed costs"), hand-written as
//! one would write `motus derive`'s equations in Rust, shared by benches/peers.rs,
//! tests/peer_benchmark_rows.rs, tests/fixed_costs.rs (the row fingerprint) and the workspace's
//! benches/simulate.rs (the chain): one definition, so that the bench, its recorded rows and the
//! hand-written baseline cannot drift apart. Included with `#[path]`.

#![allow(dead_code)] // each includer uses some of the problems

/// `y'' = -4 y` from `(1, 0)`: `y = cos 2t`.
pub fn oscillator() -> impl Fn(f64, &[f64], &mut [f64]) + Copy {
    |_t: f64, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -4.0 * y[0];
    }
}

pub const OSCILLATOR_Y0: [f64; 2] = [1.0, 0.0];

/// g/l of the spherical pendulum: 9.81 / 2.
pub const SPHERICAL_G_L: f64 = 9.81 / 2.0;

/// examples/spherical-pendulum.toml, g/l = 9.81 / 2: `theta'' = (phi'^2 cos(theta) - g/l)
/// sin(theta)`, `phi'' = -2 phi' theta' cos(theta) / sin(theta)`; state `[theta, theta', phi,
/// phi']`.
pub fn spherical() -> impl Fn(f64, &[f64], &mut [f64]) + Copy {
    let g_l = SPHERICAL_G_L;
    move |_t: f64, y: &[f64], dy: &mut [f64]| {
        let (th, thd, phd) = (y[0], y[1], y[3]);
        let (s, c) = th.sin_cos();
        dy[0] = thd;
        dy[1] = (phd * phd * c - g_l) * s;
        dy[2] = phd;
        dy[3] = -2.0 * phd * thd * c / s;
    }
}

pub const SPHERICAL_Y0: [f64; 4] = [0.5, 0.0, 0.0, 1.0];

/// The spherical pendulum's energy per unit `m l^2`, doubled: `theta'^2 + sin^2(theta) phi'^2 -
/// 2 (g/l) cos(theta)` (the Lagrangian `(theta'^2 + sin^2(theta) phi'^2) / 2 + (g/l) cos(theta)`
/// gives `spherical`'s equations).
pub fn spherical_energy(y: &[f64]) -> f64 {
    y[1] * y[1] + y[0].sin().powi(2) * y[3] * y[3] - 2.0 * SPHERICAL_G_L * y[0].cos()
}

/// examples/foucault.toml (Omega = 7.292e-5, lambda = 0.8527, g/l = 9.81 / 67):
/// `theta'' = (phi' (phi' + 2 Omega sin(lambda)) cos(theta) - 2 Omega phi' sin(theta) cos(lambda)
/// cos(phi) + g/l) sin(theta)`, `phi'' = 2 theta' (Omega cos(lambda) cos(phi) - (phi' + Omega
/// sin(lambda)) cos(theta) / sin(theta))`; the parameter-only terms computed once, outside.
pub fn foucault() -> impl Fn(f64, &[f64], &mut [f64]) + Copy {
    let (om, g_l) = (7.292e-5, 9.81 / 67.0);
    let (sl, cl) = f64::sin_cos(0.8527);
    let (osl, ocl) = (om * sl, om * cl);
    move |_t: f64, y: &[f64], dy: &mut [f64]| {
        let (th, thd, ph, phd) = (y[0], y[1], y[2], y[3]);
        let (s, c) = th.sin_cos();
        let cp = ph.cos();
        dy[0] = thd;
        dy[1] = (phd * (phd + 2.0 * osl) * c - 2.0 * ocl * phd * s * cp + g_l) * s;
        dy[2] = phd;
        dy[3] = 2.0 * thd * (ocl * cp - (phd + osl) * c / s);
    }
}

pub const FOUCAULT_Y0: [f64; 4] = [3.1266, 0.0, 0.0, 0.0];

/// The particles of the bench's chain.
pub const CHAIN_PARTICLES: usize = 16;
/// The bench's chain (tests/common/chain.rs of the workspace): springs k_s = 50 N/m, L = 0.1 m
/// from the origin to P1 and between neighbours, m = 0.1 kg, g = 9.81; `(k_s / m, L, g)`.
pub const CHAIN_PARAMETERS: (f64, f64, f64) = (50.0 / 0.1, 0.1, 9.81);

/// The bench's chain of `PARTICLES` particles (`chain_rhs`) with `CHAIN_PARAMETERS`: the count
/// a constant, so that the loops over the particles unroll as in a hand-written closure.
pub fn chain<const PARTICLES: usize>() -> impl Fn(f64, &[f64], &mut [f64]) + Copy {
    |_t: f64, y: &[f64], dy: &mut [f64]| chain_rhs(PARTICLES, CHAIN_PARAMETERS, y, dy)
}

/// The derivative `dy` of a chain of `particles` particles hung from the origin at state `y`:
/// each spring's force `-k_s (|d| - L) d / |d|` on one end and its opposite on the other,
/// gravity `-g` along z; `k_m = k_s / m`; state `[x1, x1', y1, y1', z1, z1', x2, …]` (coordinate
/// `c` of particle `i` at `6i + 2c`).
#[inline(always)]
pub fn chain_rhs(particles: usize, (k_m, l, g): (f64, f64, f64), y: &[f64], dy: &mut [f64]) {
    for i in 0..particles {
        for c in 0..3 {
            dy[6 * i + 2 * c] = y[6 * i + 2 * c + 1];
        }
        dy[6 * i + 1] = 0.0;
        dy[6 * i + 3] = 0.0;
        dy[6 * i + 5] = -g;
    }
    for i in 0..particles {
        let prev = |c: usize| if i == 0 { 0.0 } else { y[6 * (i - 1) + 2 * c] };
        let d = [y[6 * i] - prev(0), y[6 * i + 2] - prev(1), y[6 * i + 4] - prev(2)];
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let f = -k_m * (r - l) / r;
        for c in 0..3 {
            dy[6 * i + 2 * c + 1] += f * d[c];
            if i > 0 {
                dy[6 * (i - 1) + 2 * c + 1] -= f * d[c];
            }
        }
    }
}

/// The bench's start: particle `i` (from 1) at `(0.12 i, 0.01 i, 0)`, at rest.
pub fn chain_y0<const STATES: usize>() -> [f64; STATES] {
    let mut y0 = [0.0; STATES];
    for i in 0..STATES / 6 {
        y0[6 * i] = 0.12 * (i + 1) as f64;
        y0[6 * i + 2] = 0.01 * (i + 1) as f64;
    }
    y0
}

/// The chain's energy per unit mass: `sum v^2 / 2 + (k/m) (r - L)^2 / 2 + g z` over the particles
/// and springs of `chain`, conserved.
pub fn chain_energy(y: &[f64]) -> f64 {
    let (k_m, l, g) = CHAIN_PARAMETERS;
    let mut energy = 0.0;
    for i in 0..y.len() / 6 {
        let prev = |c: usize| if i == 0 { 0.0 } else { y[6 * (i - 1) + 2 * c] };
        let d = [y[6 * i] - prev(0), y[6 * i + 2] - prev(1), y[6 * i + 4] - prev(2)];
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let v2 = y[6 * i + 1].powi(2) + y[6 * i + 3].powi(2) + y[6 * i + 5].powi(2);
        energy += v2 / 2.0 + k_m * (r - l).powi(2) / 2.0 + g * y[6 * i + 4];
    }
    energy
}

/// A 64-bit FNV-1a hash of the bits of every time and state of `t` and `y` (`dim` components a
/// row), in row order: the recorded fingerprint of a solve's rows.
pub fn fingerprint(t: &[f64], y: &[f64], dim: usize) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for (k, t) in t.iter().enumerate() {
        let row = &y[k * dim..(k + 1) * dim];
        for v in std::iter::once(t).chain(row) {
            for byte in v.to_bits().to_le_bytes() {
                hash ^= u64::from(byte);
                hash = hash.wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    hash
}
