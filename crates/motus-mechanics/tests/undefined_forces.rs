//! Issue 11, forces: divisors and `unit` arguments tested with the fixed coordinates in,
//! nested `unit` in time linear in the nesting, and long forces without deep recursion.

use motus_expr::{Assumptions, Expr, Span, Symbol, parse, parse_ast};
use motus_mechanics::{
    DeriveError, Force, ForceErrorKind, Frame, Particle, Placement, Problem, SystemKind, derive,
};

fn problem(placement: Placement, forces: &[&str], unknowns: &[&str]) -> Problem {
    Problem {
        particles: vec![Particle {
            name: "P".into(),
            placement,
            mass: Expr::sym(Symbol::new("m")),
            forces: forces
                .iter()
                .enumerate()
                .map(|(i, e)| Force { name: format!("f{i}"), expr: parse_ast(e).unwrap() })
                .collect(),
        }],
        frame: Frame::default(),
        unknowns: unknowns.iter().map(|u| Symbol::new(u)).collect(),
        time: Symbol::new("t"),
        assumptions: Assumptions::positive(["m", "g", "l"].map(Symbol::new)),
        constraints: Vec::new(),
    }
}

fn pendulum() -> Placement {
    Placement::free(SystemKind::Cylindrical).fix("r", parse("l").unwrap()).fix("z", Expr::zero())
}

/// The error of deriving `force` on the pendulum: its message and the text of its span.
fn undefined(force: &str) -> (String, String) {
    let pr = problem(pendulum(), &[force, "-T*e_r + N*e_z"], &["T", "N"]);
    match derive(&pr) {
        Err(DeriveError::Force { error, .. }) => {
            assert!(matches!(error.kind, ForceErrorKind::Undefined { .. }), "{error:?}");
            assert!(error.hint().is_some());
            (error.to_string(), Span::text(error.span, force).to_owned())
        }
        other => panic!("{force}: {other:?}"),
    }
}

#[test]
fn divisors_with_the_fixed_coordinates_in() {
    let (message, part) = undefined("m*g*i*(r - l)/(r - l)");
    assert_eq!(message, "undefined where r = l: division by `r - l`, which is 0 there");
    assert_eq!(part, "r - l");
    let (message, part) = undefined("m*g*unit(z*k)");
    assert_eq!(message, "undefined where z = 0: `unit` of `k*z`, which is 0 there");
    assert_eq!(part, "z*k");
    let (message, part) = undefined("m*g*i*(r^2 - l^2)^(-2)");
    assert!(message.starts_with("undefined where r = l: division by"), "{message}");
    assert_eq!(part, "r^2 - l^2");
    let (message, part) = undefined("m*g*i/r'");
    assert!(message.starts_with("undefined where r' = 0: "), "{message}");
    assert_eq!(part, "r'");
    let (message, _) = undefined("m*g*i*log(z)");
    assert!(message.starts_with("undefined where z = 0: `log` of `z`"), "{message}");
    // vanishing only somewhere is no error
    let pr = problem(pendulum(), &["m*g*i/(r - 2*l)", "m*g*unit(r*e_r)", "-T*e_r + N*e_z"], &["T", "N"]);
    assert_eq!(derive(&pr).unwrap().equations.len(), 1);
}

/// `unit(unit(v))` is `unit(v)`: ten nested `unit` give the same equations as one (they took
/// over 60 s, 8.5 times longer per level, as the norm of a quotient of norms grew).
#[test]
fn nested_unit_is_linear_in_the_nesting() {
    let v = "x*i + y*j + (z - 1)*k";
    let nested = |depth: usize| format!("-g*m*{}{v}{}", "unit(".repeat(depth), ")".repeat(depth));
    let eom = |depth: usize| {
        derive(&problem(Placement::free(SystemKind::Cartesian), &[&nested(depth)], &[])).unwrap().equations
    };
    let one = eom(1);
    assert_eq!(one.len(), 3);
    assert_eq!(eom(10), one);
    assert_eq!(eom(40), one);
    // a unit vector scaled keeps its known norm: unit(3*unit(v)) is unit(v)
    let scaled = format!("-g*m*unit(3*unit({v}))");
    let pr = problem(Placement::free(SystemKind::Cartesian), &[&scaled], &[]);
    assert_eq!(derive(&pr).unwrap().equations, one);
}

/// A 10^5-term force derives on a 256 KiB stack: nothing recurses along the sum.
#[test]
fn a_long_force_on_a_small_stack() {
    let n = 100_000;
    let rhs = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || {
            let force = vec!["x*i"; n].join(" + ");
            let pr = problem(Placement::free(SystemKind::Cartesian), &[&force], &[]);
            derive(&pr).unwrap().equations[0].rhs.to_string()
        })
        .unwrap()
        .join()
        .expect("no stack overflow");
    assert_eq!(rhs, format!("{n}*x/m"));
}
