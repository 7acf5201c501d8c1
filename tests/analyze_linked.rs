//! `motus analyze` of linked and constrained systems (issue 13 item 4): the double and triple
//! pendulum and the pendulum on a cart in the mass-matrix form `M q'' = f`, whose
//! equilibria solve `f(q, 0) = 0` and whose linearisation there is `M(q_E)^-1` times `f`'s
//! derivatives; the n-link pendulum's 2^n equilibria; models with implicit constraints
//! refused with the reason; the bounds on the work (candidates, size).
//!
//! Oracles: the linearised textbook equations, written by hand below, evaluated at the
//! parameter values (and at other values through `--set`), against the matrices and
//! eigenvalues of the JSON report.

mod common;
#[path = "common/n_link.rs"]
mod n_link;

use common::{example, motus};
use motus::expr::{Symbol, parse};
use serde_json::Value;

fn analysis(args: &[&str]) -> Value {
    let mut all = vec!["analyze"];
    all.extend(args);
    all.extend(["--format", "json"]);
    let (code, out, err) = motus(&all);
    assert_eq!((code, err.as_str()), (0, ""), "{args:?}");
    serde_json::from_str(&out).expect("json")
}

/// The value of an expression of the report at the given parameter values.
fn value(text: &str, params: &[(&str, f64)]) -> f64 {
    let e = parse(text).unwrap_or_else(|e| panic!("{text}: {e:?}"));
    e.eval(&|s: Symbol| params.iter().find(|(n, _)| Symbol::new(n) == s).map(|(_, v)| *v))
        .unwrap_or_else(|e| panic!("{text}: {e:?}"))
}

fn matrix(v: &Value, params: &[(&str, f64)]) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("rows")
        .iter()
        .map(|r| {
            r.as_array().expect("row").iter().map(|x| value(x.as_str().expect("expr"), params)).collect()
        })
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

/// `+1` for an angle `2*pi*n`, `-1` for `pi + 2*pi*n` (its cosine).
fn cosine_of(v: &Value) -> f64 {
    match v.as_str().expect("value") {
        "2*pi*n" => 1.0,
        "pi + 2*pi*n" => -1.0,
        other => panic!("an angle 2*pi*n or pi + 2*pi*n, not {other}"),
    }
}

/// The double pendulum's textbook equations (examples/double-pendulum.toml's header),
/// linearised about phi1 = a1, phi2 = a2 at rest (c1 = cos(a1), c2 = cos(a2), c12 = c1*c2):
///   (m1 + m2)*l1*x1'' + m2*l2*c12*x2'' + (m1 + m2)*g*c1*x1 = 0
///   l1*c12*x1'' + l2*x2'' + g*c2*x2 = 0
/// so x'' = K x with K = -M^-1 diag((m1 + m2)*g*c1, g*c2), M = [[(m1+m2)*l1, m2*l2*c12],
/// [l1*c12, l2]] (inverted by hand).
fn double_pendulum_stiffness(p: &[(&str, f64)], c1: f64, c2: f64) -> [[f64; 2]; 2] {
    let get = |n: &str| p.iter().find(|(k, _)| *k == n).expect("parameter").1;
    let (m1, m2, l1, l2, g) = (get("m1"), get("m2"), get("l1"), get("l2"), get("g"));
    let c12 = c1 * c2;
    let (a, b, c, d) = ((m1 + m2) * l1, m2 * l2 * c12, l1 * c12, l2);
    let det = a * d - b * c;
    let inv = [[d / det, -b / det], [-c / det, a / det]];
    let kf = [-(m1 + m2) * g * c1, -g * c2];
    [[inv[0][0] * kf[0], inv[0][1] * kf[1]], [inv[1][0] * kf[0], inv[1][1] * kf[1]]]
}

fn check_double_pendulum(sets: &[(&str, f64)]) {
    let mut params = vec![("m1", 1.0), ("m2", 0.5), ("l1", 1.0), ("l2", 0.7), ("g", 9.81)];
    let mut args = vec![example("double-pendulum.toml")];
    for (name, v) in sets {
        params.iter_mut().find(|(k, _)| k == name).expect("parameter").1 = *v;
        args.push("--set".to_owned());
        args.push(format!("{name}={v}"));
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let a = analysis(&args);
    let eqs = a["equilibria"].as_array().expect("equilibria");
    assert_eq!(eqs.len(), 4, "{a:#}");
    let mut seen = Vec::new();
    for e in eqs {
        let (c1, c2) = (cosine_of(&e["values"]["phi1"]), cosine_of(&e["values"]["phi2"]));
        seen.push((c1 as i32, c2 as i32));
        let k = matrix(&e["stiffness"], &params);
        let want = double_pendulum_stiffness(&params, c1, c2);
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    close(k[i][j], want[i][j]),
                    "K[{i}][{j}] at ({c1}, {c2}): {} vs {}",
                    k[i][j],
                    want[i][j]
                );
            }
        }
        assert!(matrix(&e["damping"], &params).iter().flatten().all(|x| *x == 0.0));
        // the roots lambda = ±sqrt(mu), mu the eigenvalues of the hand K (tr/2 ± sqrt(...))
        let (tr, det) = (want[0][0] + want[1][1], want[0][0] * want[1][1] - want[0][1] * want[1][0]);
        let disc = tr * tr / 4.0 - det;
        assert!(disc > 0.0);
        let mus = [tr / 2.0 - disc.sqrt(), tr / 2.0 + disc.sqrt()];
        let roots = e["eigenvalues"].as_array().expect("eigenvalues");
        assert_eq!(roots.len(), 4);
        for mu in mus {
            let (re, im) = if mu < 0.0 { (0.0, (-mu).sqrt()) } else { (mu.sqrt(), 0.0) };
            for sign in [-1.0, 1.0] {
                assert!(
                    roots.iter().any(|z| {
                        (z[0].as_f64().unwrap() - sign * re).abs() <= 1e-8 * (1.0 + re)
                            && (z[1].as_f64().unwrap() - sign * im).abs() <= 1e-8 * (1.0 + im)
                    }),
                    "root {} + {} i missing at ({c1}, {c2}): {roots:?}",
                    sign * re,
                    sign * im
                );
            }
        }
        // only the hanging equilibrium has no root with a positive real part
        let stable = c1 > 0.0 && c2 > 0.0;
        assert_eq!(mus.iter().all(|m| *m < 0.0), stable, "the oracle's own class at ({c1}, {c2})");
        let want_class = if stable { "infinitesimally stable" } else { "unstable" };
        assert_eq!(e["class"], want_class, "({c1}, {c2}): {e:#}");
    }
    seen.sort();
    assert_eq!(seen, [(-1, -1), (-1, 1), (1, -1), (1, 1)]);
}

/// The same, symbolic: the classes of the double pendulum hold for every positive mass,
/// length and `g`, and are printed with no condition (session 12 printed three always-true
/// conditions, `g^2*((1/l1 - 1/l2)^2 + …)/4 > 0` among them, at the hanging equilibrium).
/// With `--set m2=3 --set l2=1.6` too (session 13 still printed the discriminant
/// `tr(K)^2/4 - det(K) > 0` of two of them, true since `det(K) < 0` or since it is a square
/// plus a positive coupling, not proved then).
#[test]
fn double_pendulum_classes_hold_unconditionally() {
    let path = example("double-pendulum.toml");
    for extra in [&[][..], &["--set", "m2=3", "--set", "l2=1.6"][..]] {
        let mut args = vec![path.as_str()];
        args.extend(extra);
        let a = analysis(&args);
        let eqs = a["equilibria"].as_array().expect("equilibria");
        assert_eq!(eqs.len(), 4, "{a:#}");
        for e in eqs {
            assert!(e["condition"].is_null() && e["frequency_condition"].is_null(), "{extra:?}: {e:#}");
        }
        let classes: Vec<&str> = eqs.iter().map(|e| e["class"].as_str().expect("a class")).collect();
        assert_eq!(classes.iter().filter(|c| **c == "infinitesimally stable").count(), 1, "{classes:?}");
    }
}

/// Four equilibria phi1, phi2 in {0, pi}, only (0, 0) infinitesimally stable; the
/// linearisation and its roots equal the hand linearisation of the textbook equations.
#[test]
fn double_pendulum_has_four_equilibria_one_stable() {
    check_double_pendulum(&[]);
    // and at other values of the parameters (a heavy lower bob, a long lower rod)
    check_double_pendulum(&[("m2", 3.0), ("l2", 1.6)]);
}

/// The triple pendulum: eight equilibria (each angle 0 or pi), only the hanging one stable.
#[test]
fn triple_pendulum_has_eight_equilibria_one_stable() {
    let a = analysis(&[&example("triple-pendulum.toml")]);
    let eqs = a["equilibria"].as_array().expect("equilibria");
    assert_eq!(eqs.len(), 8, "{a:#}");
    let mut stable = 0;
    for e in eqs {
        let hanging = ["phi1", "phi2", "phi3"].iter().all(|q| cosine_of(&e["values"][q]) > 0.0);
        let class = e["class"].as_str().expect("a class");
        assert_eq!(class == "infinitesimally stable", hanging, "{e:#}");
        if !hanging {
            assert_eq!(class, "unstable", "{e:#}");
            // a root with a positive real part is the reason
            assert!(
                e["eigenvalues"].as_array().unwrap().iter().any(|z| z[0].as_f64().unwrap() > 1e-6),
                "{e:#}"
            );
        }
        stable += usize::from(hanging);
    }
    assert_eq!(stable, 1);
}

/// The pendulum on a cart (examples/pendulum-on-cart.toml). Linearised by hand about
/// phi = a at rest (c = cos(a)): (M + m)*y'' + m*l*c*phi'' = 0, l*phi'' + c*y'' + g*c*phi = 0,
/// so phi'' = -g*c*(M + m)/(M*l)*phi and y'' = g*m/M*phi (c^2 = 1). `y` is cyclic: the
/// equilibria are a family along the track, the class that of phi about it (hanging:
/// beta = g*(M + m)/(M*l) > 0, infinitesimally stable; upright: beta < 0, unstable), and the
/// drift of `y` is said in a note.
#[test]
fn pendulum_on_cart_is_unstable_upright_and_stable_hanging() {
    let params = [("M", 2.0), ("m", 0.5), ("l", 0.8), ("g", 9.81)];
    let a = analysis(&[&example("pendulum-on-cart.toml")]);
    let eqs = a["equilibria"].as_array().expect("equilibria");
    assert_eq!(eqs.len(), 2, "{a:#}");
    for e in eqs {
        assert_eq!(e["values"]["y"], "any");
        let c = cosine_of(&e["values"]["phi"]);
        let k = matrix(&e["stiffness"], &params);
        let (big_m, m, l, g) = (2.0, 0.5, 0.8, 9.81);
        let want = [[0.0, g * m / big_m], [0.0, -g * c * (big_m + m) / (big_m * l)]];
        for i in 0..2 {
            for j in 0..2 {
                assert!(close(k[i][j], want[i][j]), "K[{i}][{j}]: {} vs {}", k[i][j], want[i][j]);
            }
        }
        let want_class = if c > 0.0 { "infinitesimally stable" } else { "unstable" };
        assert_eq!(e["class"], want_class, "{e:#}");
        let notes: Vec<&str> =
            e["class_notes"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
        assert!(notes.iter().any(|n| n.starts_with("`y` is cyclic") && n.contains("a + b*t")), "{notes:?}");
    }
}

/// A model with implicit constraints is not analysed, with the reason: never equilibria off
/// the constraint (the Cartesian Foucault pendulum at rest anywhere in space would satisfy
/// its unconstrained f(q, 0) = 0 rows trivially).
#[test]
fn constrained_models_are_refused_with_the_reason() {
    for name in ["foucault-cartesian.toml", "bead-hoop-implicit.toml"] {
        let a = analysis(&[&example(name)]);
        assert_eq!(a["equilibria"].as_array().map(Vec::len), Some(0), "{name}");
        let note = a["notes"][0].as_str().expect("a note");
        assert!(note.starts_with("not analysed: the model has implicit constraints"), "{name}: {note}");
        let (_, text, _) = motus(&["analyze", &example(name)]);
        assert!(text.starts_with("equilibria: not analysed: the model has implicit constraints"), "{text}");
    }
}

/// The n-link pendulum (tests/common/n_link.rs), for every n whose search stays within the
/// limit (2^6 = 64 = MAX_EQUILIBRIUM_CANDIDATES): 2^n equilibria, every angle 0 or pi (at
/// rest `f_j = -S_j g l_j sin(phi_j) = 0`, so phi_i in {0, pi} is the closed form), each sign
/// pattern once, only the hanging one infinitesimally stable; the stiffness `d(q'')/dq` of
/// each equals the central differences of the hand accelerations `M^-1 f` there.
#[test]
fn n_link_pendulums_have_two_to_the_n_equilibria_only_the_hanging_one_stable() {
    let dir = common::temp_dir::TempDir::new("analyze-linked", "n-link");
    for n in 1..=6 {
        let chain = n_link::NLink::new(n);
        let path = dir.write(&format!("{n}-link.toml"), &chain.model());
        let a = analysis(&[&path]);
        let eqs = a["equilibria"].as_array().expect("equilibria");
        assert_eq!(eqs.len(), 1 << n, "{n}-link: {a:#}");
        // all of them, the 6-link's 64 too: no note that the search stopped short
        let notes = a["notes"].as_array().expect("notes");
        assert!(notes.iter().all(|x| !x.as_str().expect("a note").contains("stopped")), "{n}-link: {a:#}");
        let mut params: Vec<(String, f64)> = vec![("g".to_owned(), chain.g)];
        for i in 0..n {
            params.push((format!("m{}", i + 1), chain.masses[i]));
            params.push((format!("l{}", i + 1), chain.lengths[i]));
        }
        let params: Vec<(&str, f64)> = params.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        let mut patterns = Vec::new();
        for e in eqs {
            let cosines: Vec<f64> = (1..=n).map(|i| cosine_of(&e["values"][format!("phi{i}")])).collect();
            let hanging = cosines.iter().all(|c| *c > 0.0);
            let want_class = if hanging { "infinitesimally stable" } else { "unstable" };
            assert_eq!(e["class"], want_class, "{n}-link at {cosines:?}");
            // the oracle: d(phi'')/d(phi_k) by central differences of M^-1 f at rest
            let at: Vec<f64> =
                cosines.iter().map(|c| if *c > 0.0 { 0.0 } else { std::f64::consts::PI }).collect();
            let k = matrix(&e["stiffness"], &params);
            let h = 1e-5;
            for col in 0..n {
                let (mut up, mut down) = (at.clone(), at.clone());
                up[col] += h;
                down[col] -= h;
                let (au, ad) =
                    (chain.accelerations(&up, &vec![0.0; n]), chain.accelerations(&down, &vec![0.0; n]));
                for row in 0..n {
                    let want = (au[row] - ad[row]) / (2.0 * h);
                    assert!(
                        (k[row][col] - want).abs() <= 1e-5 * (1.0 + want.abs()),
                        "{n}-link at {cosines:?}: K[{row}][{col}] = {} vs {want}",
                        k[row][col]
                    );
                }
            }
            patterns.push(cosines.iter().map(|c| *c > 0.0).collect::<Vec<bool>>());
        }
        patterns.sort();
        patterns.dedup();
        assert_eq!(patterns.len(), 1 << n, "{n}-link: every pattern of 0 and pi once");
    }
}

/// The work is bounded where it arises: each equilibrium candidate costs a linearisation, and
/// the search (cheap) stops at MAX_EQUILIBRIUM_CANDIDATES + 1 = 65. A 7-link pendulum (2^7 =
/// 128 candidates) and a 10-link (1024) get "not analysed" with the count and the limit, at
/// once (the 10-link's search never enumerates its 1024).
#[test]
fn a_chain_with_too_many_equilibria_is_refused_with_the_count() {
    assert_eq!(motus::analysis::MAX_EQUILIBRIUM_CANDIDATES, 64);
    let dir = common::temp_dir::TempDir::new("analyze-linked", "large-chain");
    for n in [7, 10] {
        let path = dir.write(&format!("{n}-link.toml"), &n_link::NLink::new(n).model());
        let (code, out, err) = motus(&["analyze", &path]);
        assert_eq!((code, err.as_str()), (0, ""));
        assert_eq!(
            out.trim_end(),
            "equilibria: not analysed: the search for equilibria finds more than 64 candidates (it stopped at 65; each is linearised, and the limit MAX_EQUILIBRIUM_CANDIDATES bounds that work): analyse a smaller model (fewer coupled angles: a chain of n links has 2^n candidates, so at most 6 links)",
            "{n}-link"
        );
    }
}

/// The refusal is the analysis's own, found by its one search before any linearisation: a
/// library caller of `analyze_system` on the 7-link's mass-matrix form gets
/// `TooManyEquilibria` (not 64 of its 128 candidates linearised), and `Model::analyze` the
/// refusal `motus analyze` prints.
#[test]
fn the_analysis_itself_refuses_too_many_equilibria() {
    use motus::analysis::{AnalysisError, Options, analyze_system, system_mass_matrix};
    let dir = common::temp_dir::TempDir::new("analyze-linked", "library-refusal");
    let path = dir.write("7-link.toml", &n_link::NLink::new(7).model());
    let model = motus_model::load(std::path::Path::new(&path)).expect("loads");
    let form = motus_model::derive_model_mass_matrix(&model).expect("derives");
    let system = system_mass_matrix(&model, &form).expect("a system");
    assert_eq!(
        analyze_system(&system, &Options::default()).map(|a| a.equilibria.len()),
        Err(AnalysisError::TooManyEquilibria { limit: 64, stopped_at: 65 })
    );
    let analyzed = motus::Model::load(&path).expect("loads").analyze().expect("a refusal, not an error");
    let why = analyzed.refusal().expect("refused");
    assert!(
        why.starts_with("the search for equilibria finds more than 64 candidates (it stopped at 65;"),
        "{why}"
    );
}

/// A force polynomial in an angle (the double pendulum with a twisting force on B,
/// `-m2*g*(phi2 + phi2^2/2 + phi2^3/3 + phi2^4/4)*e_phi`): the mass-matrix form writes the
/// relative angle `phi2 - phi1` only inside sines and cosines. Session 12 wrote `phi2` as
/// `phi1 + (phi2 - phi1)` in the polynomial too, `3*phi1^4 + … + (phi2 - phi1)*(…)`: the same
/// function, unreadable, and no longer periodic in `phi1`, so the analysis searched `phi1`
/// numerically over [-98, 98] and linearised 64 copies of two equilibria (100 s). The forcing
/// equals the hand one, `f1 = -l1*l2*m2*phi2'^2*sin(phi1 - phi2) - (m1 + m2)*g*l1*sin(phi1) -
/// l1*m2*g*P*cos(phi2 - phi1)`, `f2 = l1*l2*m2*phi1'^2*sin(phi1 - phi2) - m2*g*l2*sin(phi2) -
/// l2*m2*g*P` (`P` the polynomial; the twist projected on each link's direction), at random
/// states; the analysis finds the hanging and inverted families and the two numeric roots
/// of the tilted one, each once.
#[test]
fn a_force_polynomial_in_an_angle_keeps_the_equations_periodic_in_the_others() {
    let dir = common::temp_dir::TempDir::new("analyze-linked", "twist");
    let source = std::fs::read_to_string(example("double-pendulum.toml")).expect("the example");
    let plain = "forces = { weight = \"m2*g*i\", rod2 = \"-T2*e_r\" }";
    assert!(source.contains(plain));
    let twisted = source.replace(
        plain,
        "forces = { weight = \"m2*g*i\", rod2 = \"-T2*e_r\", twist = \"-m2*g*(phi2 + phi2^2/2 + phi2^3/3 + phi2^4/4)*e_phi\" }",
    );
    let path = dir.write("twist.toml", &twisted);
    let (code, out, err) = motus(&["derive", "--form", "mass-matrix", "--format", "json", &path]);
    assert_eq!((code, err.as_str()), (0, ""));
    let derived: Value = serde_json::from_str(&out).expect("json");
    let forcing: Vec<&str> =
        derived["forcing"].as_array().expect("f").iter().map(|f| f.as_str().expect("text")).collect();
    assert!(forcing.iter().all(|f| !f.contains("phi1^")), "{forcing:?}");
    // 20 states spread by the golden ratio's fractional parts (deterministic, no generator)
    let spread = |k: usize, j: usize| ((4 * k + j + 1) as f64 * 0.618_033_988_749_895).fract();
    for k in 0..20 {
        let (p1, p2, w1, w2) = (
            6.0 * spread(k, 0) - 3.0,
            6.0 * spread(k, 1) - 3.0,
            4.0 * spread(k, 2) - 2.0,
            4.0 * spread(k, 3) - 2.0,
        );
        let (m1, m2, l1, l2, g) = (1.0, 0.5, 1.0, 0.7, 9.81);
        let poly = p2 + p2.powi(2) / 2.0 + p2.powi(3) / 3.0 + p2.powi(4) / 4.0;
        let want = [
            -l1 * l2 * m2 * w2 * w2 * (p1 - p2).sin()
                - (m1 + m2) * g * l1 * p1.sin()
                - l1 * m2 * g * poly * (p2 - p1).cos(),
            l1 * l2 * m2 * w1 * w1 * (p1 - p2).sin() - m2 * g * l2 * p2.sin() - l2 * m2 * g * poly,
        ];
        let at = [
            ("m1", m1),
            ("m2", m2),
            ("l1", l1),
            ("l2", l2),
            ("g", g),
            ("phi1", p1),
            ("phi2", p2),
            ("phi1'", w1),
            ("phi2'", w2),
        ];
        // (rates by their printed names: `phi2'` is `phi2` of order 1)
        let at_state = |f: &str| {
            parse(f)
                .expect("parses")
                .eval(&|s: Symbol| at.iter().find(|(n, _)| s.to_string() == *n).map(|(_, v)| *v))
                .expect("a value")
        };
        for (f, w) in forcing.iter().zip(want) {
            assert!(close(at_state(f), w), "{f} = {} at {at:?}, by hand {w}", at_state(f));
        }
    }
    let a = analysis(&[&path]);
    let eqs = a["equilibria"].as_array().expect("equilibria");
    assert_eq!(eqs.len(), 4, "{a:#}");
    let notes = a["notes"].as_array().expect("notes");
    assert!(
        notes.iter().any(|n| n.as_str().is_some_and(
            |n| n.contains("`phi1` found numerically") && n.contains("[-3.141592654, 3.141592654]")
        )),
        "{notes:?}"
    );
}

/// MAX_ANALYSED_OPERATIONS (2000 operations in `M` and `f`) still bounds what one candidate
/// costs: the double pendulum with a twisting force on B of 400 terms,
/// `-m2*g*(phi2 + phi2^2/2 + … + phi2^400/400)*e_phi`, derives at once but is refused with its
/// size (2,444 operations; 150 terms were enough while the polynomial was also written in
/// `phi1 + (phi2 - phi1)`, which made it several times longer); with 3 terms it is analysed.
#[test]
fn a_mass_matrix_form_too_large_is_refused_with_its_size() {
    let dir = common::temp_dir::TempDir::new("analyze-linked", "large-forcing");
    let source = std::fs::read_to_string(example("double-pendulum.toml")).expect("the example");
    let with_terms = |terms: usize| {
        let poly: Vec<String> = (1..=terms).map(|k| format!("phi2^{k}/{k}")).collect();
        let plain = "forces = { weight = \"m2*g*i\", rod2 = \"-T2*e_r\" }";
        assert!(source.contains(plain));
        source.replace(
            plain,
            &format!(
                "forces = {{ weight = \"m2*g*i\", rod2 = \"-T2*e_r\", twist = \"-m2*g*({})*e_phi\" }}",
                poly.join(" + ")
            ),
        )
    };
    let large = dir.write("large.toml", &with_terms(400));
    let (code, out, err) = motus(&["analyze", &large]);
    assert_eq!((code, err.as_str()), (0, ""));
    let size: usize = out
        .strip_prefix("equilibria: not analysed: the equations are too large to analyse (")
        .and_then(|rest| rest.strip_suffix(" operations in M and f, more than 2000)\n"))
        .unwrap_or_else(|| panic!("{out}"))
        .parse()
        .expect("a count");
    assert!(size > motus::analysis::MAX_ANALYSED_OPERATIONS, "{size}");
    let small = analysis(&[&dir.write("small.toml", &with_terms(3))]);
    assert!(!small["equilibria"].as_array().expect("equilibria").is_empty(), "{small:#}");
}

/// What the text shows is in the JSON (issue 15 item 3): for each equilibrium its
/// `d(q'')/dq`, `d(q'')/dq'` rows (alpha, beta for one coordinate), its class, frequency and
/// notes; the report's notes.
#[test]
fn the_json_holds_what_the_text_shows() {
    for name in
        ["pendulum-on-cart.toml", "pendulum-cylindrical.toml", "slider-spring.toml", "foucault-small.toml"]
    {
        let (_, text, _) = motus(&["analyze", &example(name)]);
        let json = analysis(&[&example(name)]);
        let rows = |v: &Value| {
            let rows: Vec<String> = v
                .as_array()
                .unwrap()
                .iter()
                .map(|r| {
                    let entries: Vec<&str> =
                        r.as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect();
                    format!("[{}]", entries.join(", "))
                })
                .collect();
            format!("[{}]", rows.join(", "))
        };
        let eqs = json["equilibria"].as_array().unwrap();
        let mut compared = 0;
        for e in eqs {
            if let (Some(a), Some(b)) = (e["alpha"].as_str(), e["beta"].as_str()) {
                // one coordinate: the text prints the chapter's alpha, beta of (6.102)
                assert!(text.contains(&format!("    alpha = {a}, beta = {b}\n")), "{name}: {e:#}\n{text}");
                compared += 1;
            } else if !e["stiffness"].as_array().unwrap().is_empty() {
                assert!(
                    text.contains(&format!("    d(q'')/dq = {}\n", rows(&e["stiffness"]))),
                    "{name}: {e:#}\n{text}"
                );
                assert!(
                    text.contains(&format!("    d(q'')/dq' = {}\n", rows(&e["damping"]))),
                    "{name}: {e:#}\n{text}"
                );
                compared += 1;
            }
            if let Some(class) = e["class"].as_str() {
                assert!(text.contains(&format!("    class: {class}")), "{name}: {class}\n{text}");
            }
            if let Some(f) = e["frequency"].as_str() {
                assert!(text.contains(&format!("    frequency: {f}")), "{name}: {f}\n{text}");
            }
            for n in e["class_notes"].as_array().unwrap() {
                assert!(
                    text.contains(&format!("    note: {}\n", n.as_str().unwrap())),
                    "{name}: {n}\n{text}"
                );
            }
        }
        assert_eq!(compared, eqs.len(), "{name}: every equilibrium has its matrices");
        // every note line of the text is in the JSON
        let notes: Vec<&str> = eqs
            .iter()
            .flat_map(|e| e["class_notes"].as_array().unwrap().iter())
            .chain(json["notes"].as_array().unwrap())
            .map(|n| n.as_str().unwrap())
            .collect();
        for line in text.lines() {
            if let Some(n) = line.trim_start().strip_prefix("note: ") {
                assert!(notes.contains(&n), "{name}: `{n}` not in the JSON");
            }
        }
        for n in json["notes"].as_array().unwrap() {
            assert!(text.contains(&format!("  {}\n", n.as_str().unwrap())), "{name}: {n}\n{text}");
        }
    }
}
