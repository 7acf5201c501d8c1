//! `motus analyze` of the undamped N-particle spring chain (issue 11): the stress run saw
//! "unstable" for N = 12–22, "asymptotically stable" for N = 64 and 128, "infinitesimally
//! stable" for 65 and 66 (`1 << n` wrapped), an abort allocating 240 GB for N = 32–62 (a 2^n
//! table in the determinant) and a panic ("capacity overflow") for N = 63.
//!
//! The chain here is a line of N equal masses `m` on `x` (each particle's `y`, `z` fixed to 0)
//! joined by linear springs `k_s` (the model the stress run's class and sizes fit: one
//! coordinate per particle, all coupled). Oracle, the closed-form modes: with both ends free,
//! `ω_j = 2 sqrt(k_s/m) sin(j π/(2N))`, `j = 0 … N-1`, and `ω_0 = 0` is the free translation
//! `x = a + b t` (a double root λ = 0 with one eigenvector): unstable. With both ends held by
//! springs to walls, `ω_j = 2 sqrt(k_s/m) sin(j π/(2(N+1)))`, `j = 1 … N`, distinct and
//! positive: infinitesimally stable. The listed eigenvalues are compared with `±i ω_j`.

mod common;
use common::motus;

const SIZES: [usize; 9] = [4, 12, 22, 32, 63, 64, 65, 66, 128];
const M: f64 = 0.1;
const K_S: f64 = 50.0;

/// The model file of the line of `n` particles, ends free or held by springs to walls.
fn line_model(n: usize, walls: bool) -> String {
    let mut s = format!(
        "name = \"line of {n} particles joined by springs\"\n\n[parameters]\nm = {M}\nk_s = {K_S}\n\n"
    );
    for i in 1..=n {
        let mut forces = Vec::new();
        if i > 1 {
            forces.push(format!("left = \"-k_s*(x{i} - x{})*i\"", i - 1));
        } else if walls {
            forces.push(format!("left = \"-k_s*x{i}*i\""));
        }
        if i < n {
            forces.push(format!("right = \"-k_s*(x{i} - x{})*i\"", i + 1));
        } else if walls {
            forces.push(format!("right = \"-k_s*x{i}*i\""));
        }
        s += &format!(
            "[particles.P{i}]\ncoordinates = {{ system = \"cartesian\", names = [\"x{i}\", \"y{i}\", \"z{i}\"], fixed = {{ y{i} = \"0\", z{i} = \"0\" }} }}\nforces = {{ {} }}\n\n",
            forces.join(", ")
        );
    }
    s
}

/// The closed-form circular frequencies, ascending.
fn frequencies(n: usize, walls: bool) -> Vec<f64> {
    let w = (K_S / M).sqrt();
    let pi = std::f64::consts::PI;
    if walls {
        (1..=n).map(|j| 2.0 * w * (j as f64 * pi / (2.0 * (n as f64 + 1.0))).sin()).collect()
    } else {
        (0..n).map(|j| 2.0 * w * (j as f64 * pi / (2.0 * n as f64)).sin()).collect()
    }
}

fn analyze(n: usize, walls: bool) -> serde_json::Value {
    let path =
        std::env::temp_dir().join(format!("motus-hardening-line{n}-{walls}-{}.toml", std::process::id()));
    std::fs::write(&path, line_model(n, walls)).expect("the model is written");
    let (code, out, err) = motus(&["analyze", path.to_str().unwrap(), "--format", "json"]);
    std::fs::remove_file(&path).expect("the model is removed");
    assert_eq!((code, err.as_str()), (0, ""), "N = {n}");
    serde_json::from_str(&out).expect("json")
}

#[test]
fn spring_chains_get_the_class_of_their_modes() {
    let mut compared = 0;
    for n in SIZES {
        for walls in [false, true] {
            // the larger sizes once each (debug builds): free ends for all, walls for some
            if walls && ![4, 22, 64, 128].contains(&n) {
                continue;
            }
            let v = analyze(n, walls);
            let eq = v["equilibria"].as_array().expect("equilibria");
            assert_eq!(eq.len(), 1, "N = {n}: one equilibrium (a family when the ends are free)");
            let want = frequencies(n, walls);
            let class = if want.contains(&0.0) { "unstable" } else { "infinitesimally stable" };
            assert_eq!(eq[0]["class"].as_str(), Some(class), "N = {n}, walls {walls}");
            // the eigenvalues: ±i ω_j (the double zero of the free chain within the floating error)
            let mut im: Vec<f64> = eq[0]["eigenvalues"]
                .as_array()
                .expect("eigenvalues")
                .iter()
                .map(|z| z[1].as_f64().unwrap())
                .filter(|x| *x >= 0.0)
                .collect();
            im.sort_by(f64::total_cmp);
            assert!(im.len() >= n, "N = {n}: {} nonnegative imaginary parts", im.len());
            let im = &im[im.len() - n..];
            for (got, w) in im.iter().zip(&want) {
                assert!((got - w).abs() <= 1e-6 * (1.0 + w), "N = {n}: {got} against {w}");
            }
            compared += 1;
        }
    }
    assert_eq!(compared, SIZES.len() + 4);
}
