//! A compiled switched model compiles once for all its runs (issue 15 item 4; the lead's review
//! of session 10, finding 1): `Compiled::simulate` (what a sweep and Python's
//! `Compiled.simulate` call) rebinds the held system to each run's parameter values instead of
//! compiling it (and its native code) again per run.

use motus::{Model, Settings};

const JET: &str = include_str!("data/switched/jet.toml");

/// The jet of (6.28a)–(6.28d) with plates of length `d`: `x = v0 t`; between the plates
/// (6.28b) `y = (c E - g) t^2/2`; past them (`t > T = d/v0`) from (6.28d)
/// `h = (c E - g) T^2/2`: `y = h + (c E - g) T (t - T) - g (t - T)^2/2` (c = q/m = 2, E = 10,
/// v0 = 2, g = 9.81).
fn jet(t: f64, d: f64) -> (f64, f64) {
    let (a, v0, g) = (2.0 * 10.0 - 9.81, 2.0, 9.81);
    let big_t = d / v0;
    if t <= big_t {
        (a * t * t / 2.0, a * t)
    } else {
        let s = t - big_t;
        (a * big_t * big_t / 2.0 + a * big_t * s - g * s * s / 2.0, a * big_t - g * s)
    }
}

#[test]
fn runs_of_a_compiled_switched_model_compile_once() {
    for native in [true, false] {
        let model = Model::from_toml(JET).unwrap();
        let compiled = model.compile().unwrap();
        let lengths = [1.0, 0.8, 1.3, 1.0];
        for d in lengths {
            let settings =
                Settings::default().t_end(1.5).dt(0.05).rtol(1e-12).atol(1e-12).native(native).set("d", d);
            let run = compiled.simulate(&settings).unwrap();
            let (t, y, v) = (run.t(), run.column("y").unwrap(), run.column("y'").unwrap());
            for i in 0..run.len() {
                let (yc, vc) = jet(t[i], d);
                assert!(
                    (y[i] - yc).abs() < 1e-10,
                    "native {native}, d = {d}: y at t = {}: {} vs {yc}",
                    t[i],
                    y[i]
                );
                assert!(
                    (v[i] - vc).abs() < 1e-10,
                    "native {native}, d = {d}: y' at t = {}: {} vs {vc}",
                    t[i],
                    v[i]
                );
            }
            assert!(run.stats.rejected.unwrap() <= 3, "native {native}, d = {d}: {:?}", run.stats);
            // the same bits as a run of the model compiled afresh at that length
            let fresh = model.simulate(&settings).unwrap();
            assert_eq!(run.t(), fresh.t(), "native {native}, d = {d}");
            for name in ["x", "y", "x'", "y'"] {
                let (a, b) = (run.column(name).unwrap(), fresh.column(name).unwrap());
                assert!(
                    a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits()),
                    "native {native}, d = {d}: {name}"
                );
            }
        }
        assert_eq!(compiled.compilations(), 1, "native {native}: {} runs", lengths.len());
    }
}
