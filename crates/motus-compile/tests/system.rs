//! First-order systems: from equations built by hand and from the bundled models.

use motus_compile::{CompileError, FirstOrderSystem, Op};
use motus_expr::{Expr, Symbol, parse};
use motus_mechanics::{Equation, EquationsOfMotion, Reaction};

fn s(name: &str) -> Symbol {
    Symbol::new(name)
}

/// The simple pendulum (6.67b), (6.67c) by hand, with a reaction that names `theta''`.
fn pendulum(rhs: &str) -> EquationsOfMotion {
    EquationsOfMotion {
        free_coordinates: vec![s("theta")],
        equations: vec![Equation { coordinate: s("theta"), rhs: parse(rhs).unwrap() }],
        reactions: vec![
            Reaction { name: s("T"), expr: parse("m*l*theta'^2 + m*g*cos(theta)").unwrap() },
            // the tangential balance, which is zero along the motion: m*l*theta'' + m*g*sin(theta)
            Reaction { name: s("R"), expr: parse("m*l*theta'' + m*g*sin(theta)").unwrap() },
        ],
        components: vec![],
    }
}

const PARAMETERS: [(&str, f64); 3] = [("m", 1.5), ("g", 9.81), ("l", 2.0)];

fn parameters() -> Vec<(Symbol, f64)> {
    PARAMETERS.iter().map(|(n, v)| (s(n), *v)).collect()
}

#[track_caller]
fn close(got: &[f64], expected: &[f64]) {
    assert_eq!(got.len(), expected.len());
    for (g, e) in got.iter().zip(expected) {
        assert!((g - e).abs() <= 1e-13 * e.abs().max(1.0), "{got:?} vs {expected:?}");
    }
}

#[test]
fn pendulum_by_hand() {
    let extras =
        [("height".to_owned(), parse("-l*cos(theta)").unwrap()), ("tension".to_owned(), parse("T").unwrap())];
    let sys =
        FirstOrderSystem::from_equations_with(&pendulum("-g/l*sin(theta)"), s("t"), &parameters(), &extras)
            .expect("compiles");
    assert_eq!(sys.state_names(), ["theta", "theta'"]);
    assert_eq!(sys.reaction_names(), ["T", "R"]);
    assert_eq!(sys.extra_names(), ["height", "tension"]);
    assert_eq!(sys.dimension(), 2);
    let (m, g, l) = (1.5, 9.81, 2.0);
    let (theta, omega) = (0.4f64, -0.9f64);
    let y = [theta, omega];
    let mut dy = [0.0; 2];
    sys.rhs(0.0, &y, &mut dy);
    close(&dy, &[omega, -g / l * theta.sin()]);
    let mut r = [0.0; 2];
    sys.reactions(0.0, &y, &mut r);
    let tension = m * l * omega * omega + m * g * theta.cos();
    // theta'' stands for its equation, so R vanishes (up to rounding)
    close(&r, &[tension, 0.0]);
    let mut x = [0.0; 2];
    sys.extras(0.0, &y, &mut x);
    close(&x, &[-l * theta.cos(), tension]);
    // everything at once, sharing sin(theta), cos(theta)
    let (mut dy2, mut r2, mut x2) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    sys.eval_all(0.0, &y, &mut dy2, &mut r2, &mut x2);
    assert_eq!((dy2, r2, x2), (dy, r, x));
    let all = sys.full_tape();
    assert_eq!((all.count(Op::Sin), all.count(Op::Cos)), (1, 1), "{all}");
    // the right-hand side's own tape computes nothing of the reactions
    assert_eq!(sys.tape().count(Op::Cos), 0, "{}", sys.tape());
    assert_eq!(sys.tape().n_outputs(), 2);
    // closures, and a changed parameter
    let f = sys.rhs_fn().into_fn();
    let mut dy3 = [0.0; 2];
    f(0.0, &y, &mut dy3);
    assert_eq!(dy3, dy);
    let mut sys = sys;
    sys.set_parameter(s("l"), 1.0).unwrap();
    sys.rhs(0.0, &y, &mut dy);
    close(&dy, &[omega, -g * theta.sin()]);
    assert_eq!(sys.set_parameter(s("k"), 1.0), Err(CompileError::NotAParameter(s("k"))));
}

#[test]
fn errors_name_the_output() {
    let err =
        FirstOrderSystem::from_equations(&pendulum("-gg/l*sin(theta)"), s("t"), &parameters()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "unknown symbol `gg` in the equation of theta'': it is neither the time, a state nor a parameter \
         (did you mean `g`?)"
    );
    let mut eom = pendulum("-g/l*sin(theta)");
    eom.reactions[0].expr = parse("m*l*theta'''").unwrap();
    let err = FirstOrderSystem::from_equations(&eom, s("t"), &parameters()).unwrap_err();
    assert!(
        matches!(&err, CompileError::UnknownSymbol { output, higher_derivative: true, .. } if output == "the reaction T"),
        "{err:?}"
    );
    let bad = [("stop".to_owned(), parse("dot(x, y)").unwrap())];
    let err =
        FirstOrderSystem::from_equations_with(&pendulum("-g/l*sin(theta)"), s("t"), &parameters(), &bad);
    assert!(matches!(err, Err(CompileError::VectorFunction(_))), "{err:?}");
    let mut eom = pendulum("0");
    eom.equations.clear();
    let err = FirstOrderSystem::from_equations(&eom, s("t"), &parameters()).unwrap_err();
    assert_eq!(err, CompileError::MissingEquation(s("theta")));
}

fn example(name: &str) -> (motus_model::Model, EquationsOfMotion) {
    let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let model = motus_model::load(&path).expect("loads");
    let eom = motus_model::derive_model(&model).expect("derives");
    (model, eom)
}

/// (6.67b), (6.67c) from the model file: phi'' = -g/l sin(phi), T = m l (phi'^2 + g/l cos(phi)).
#[test]
fn pendulum_from_the_model_file() {
    let (model, eom) = example("pendulum-cylindrical.toml");
    let sys = FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values())
        .expect("compiles");
    assert_eq!(sys.state_names(), ["phi", "phi'"]);
    assert_eq!(sys.reaction_names(), ["T"]);
    let value = |n: &str| model.parameter_values().iter().find(|(p, _)| p.name() == n).unwrap().1;
    let (m, g, l) = (value("m"), value("g"), value("l"));
    for (phi, omega) in [(0.5f64, 0.0f64), (-1.2, 0.7), (3.0, -2.5)] {
        let mut dy = [0.0; 2];
        sys.rhs(0.0, &[phi, omega], &mut dy);
        close(&dy, &[omega, -g / l * phi.sin()]);
        let mut t = [0.0];
        sys.reactions(0.0, &[phi, omega], &mut t);
        close(&t, &[m * l * (omega * omega + g / l * phi.cos())]);
    }
}

/// The spherical pendulum (two coordinates): the state is [theta, theta', phi, phi'].
#[test]
fn spherical_pendulum_from_the_model_file() {
    let (model, eom) = example("spherical-pendulum.toml");
    let stop = [("below_equator".to_owned(), Expr::cos(Expr::var("theta")))];
    let sys =
        FirstOrderSystem::from_equations_with(&eom, model.problem.time, &model.parameter_values(), &stop)
            .expect("compiles");
    assert_eq!(sys.state_names(), ["theta", "theta'", "phi", "phi'"]);
    let (g, l) = (9.81, 2.0);
    let y = [0.5f64, 0.3, 0.2, 1.1];
    let (th, thd, phd) = (y[0], y[1], y[3]);
    let mut dy = [0.0; 4];
    sys.rhs(0.0, &y, &mut dy);
    let expected = [
        thd,
        phd * phd * th.sin() * th.cos() - g / l * th.sin(),
        phd,
        -2.0 * thd * phd * th.cos() / th.sin(),
    ];
    close(&dy, &expected);
    let mut x = [0.0];
    sys.extras(0.0, &y, &mut x);
    assert_eq!(x, [th.cos()]);
    assert_eq!(sys.tape().count(Op::Sin) + sys.tape().count(Op::Cos), 2, "{}", sys.tape());
    #[cfg(feature = "jit")]
    {
        let f = sys.jit_rhs().expect("native code").into_fn();
        let mut native = [0.0; 4];
        f(0.0, &y, &mut native);
        assert_eq!(native, dy);
    }
}
