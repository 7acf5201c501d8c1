//! Frames within frames (issue 18): the centrifuge on the turning Earth
//! (examples/centrifuge-on-earth.toml) against a hand derivation, its two limits (`Omega = 0`:
//! the centrifuge alone; `omega = 0`: the Earth equations (6.109)-(6.111)), and the exactness
//! of the composition against a closed form that does not use it: a free particle moving
//! uniformly in the inertial frame, seen from the centrifuge on an Earth that keeps all its
//! terms, must satisfy the derived equations identically.

mod common;
use common::{derive, example, numeric_agreement, p};
use motus::expr::{Assumptions, Expr, Symbol};
use motus_model::{derive_model, parse_model};

/// Every parameter of the example but the latitude is positive.
const POSITIVE: [&str; 6] = ["m", "g", "Omega", "omega", "a", "w0"];

/// The hand derivation of the centrifuge on the Earth. The centrifuge turns at `omega` about
/// the Earth's `k`, so its axes are `i' = cos(omega*t)*I + sin(omega*t)*J`,
/// `j' = -sin(omega*t)*I + cos(omega*t)*J`, `k' = K`, and the Earth's angular velocity (6.107)
/// `Omega*(-cos(lambda)*I + sin(lambda)*K)` is on them `(A, B, C)` =
/// `(-Omega*cos(lambda)*cos(omega*t), Omega*cos(lambda)*sin(omega*t), Omega*sin(lambda))`.
/// The centrifuge keeps all its terms (omega constant: no Euler term), the Earth only its
/// Coriolis term on the velocity relative to the Earth, `u = v + omega*k x x`
/// `= (x' - omega*y, y' + omega*x, z')`:
/// `a_rel + 2*omega*k x v + omega*k x (omega*k x x) + 2*(A, B, C) x u = -g*k`.
fn hand() -> [Expr; 3] {
    let a = "(-Omega*cos(lambda)*cos(omega*t))";
    let b = "(Omega*cos(lambda)*sin(omega*t))";
    let c = "(Omega*sin(lambda))";
    let (ux, uy, uz) = ("(x' - omega*y)", "(y' + omega*x)", "z'");
    [
        p(&format!("2*omega*y' + omega^2*x - 2*({b}*{uz} - {c}*{uy})")),
        p(&format!("-2*omega*x' + omega^2*y - 2*({c}*{ux} - {a}*{uz})")),
        p(&format!("-g - 2*({a}*{uy} - {b}*{ux})")),
    ]
}

#[test]
fn centrifuge_on_the_earth_is_the_hand_derivation() {
    let d = derive("centrifuge-on-earth.toml", &POSITIVE);
    for (q, want) in ["x", "y", "z"].iter().zip(hand()) {
        d.assert_equiv(d.eq(q), &want, &format!("{q}''"));
    }
}

#[test]
fn without_the_earth_it_is_the_centrifuge_alone() {
    let d = derive("centrifuge-on-earth.toml", &POSITIVE);
    let alone = [p("omega^2*x + 2*omega*y'"), p("omega^2*y - 2*omega*x'"), p("-g")];
    for (q, want) in ["x", "y", "z"].iter().zip(alone) {
        let got = d.eq(q).subs(Symbol::new("Omega"), &Expr::zero());
        d.assert_equiv(&got, &want, &format!("{q}'' at Omega = 0"));
    }
}

#[test]
fn without_the_centrifuge_it_is_the_earth_equations_6_109_to_6_111() {
    let d = derive("centrifuge-on-earth.toml", &POSITIVE);
    // (6.109)-(6.111) as the chapter writes them, Q = R = S = 0, divided by m
    let chapter = [
        "(Q + 2*m*Omega*y'*sin(lambda))/m",
        "(R - 2*m*Omega*(x'*sin(lambda) + z'*cos(lambda)))/m",
        "(S - m*g + 2*m*Omega*y'*cos(lambda))/m",
    ];
    for (q, want) in ["x", "y", "z"].iter().zip(chapter) {
        let mut want = p(want);
        for s in ["Q", "R", "S"] {
            want = want.subs(Symbol::new(s), &Expr::zero());
        }
        let got = d.eq(q).subs(Symbol::new("omega"), &Expr::zero());
        d.assert_equiv(&got, &want, &format!("{q}'' at omega = 0"));
    }
}

/// A free particle (no force) seen from frame `inner` within an Earth that keeps all its
/// terms: it moves uniformly in the inertial frame.
fn free_in_both(inner: &str) -> String {
    format!(
        r#"
name = "free particle seen from a frame on the Earth"
[parameters]
m = 1.0
Omega = 0.3
lambda = {{ value = 0.7, positive = false }}
omega = 1.1
beta = 0.4
V_s = 0.8
[coordinates]
system = "cartesian"
frame = "inner"
[frames.earth]
angular_velocity = "Omega*(-cos(lambda)*i + sin(lambda)*k)"
[frames.inner]
parent = "earth"
{inner}
[forces]
none = "0*i"
"#
    )
}

/// A small deterministic generator of numbers in [-1, 1).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The components on turned axes of a vector with components `x`: the axes are turned by
/// `angle` about the unit vector `n`, so the components are `R^T x` =
/// `x*cos - (n x x)*sin + n*(n.x)*(1 - cos)` (Rodrigues, inverted).
fn on_turned_axes(n: &[Expr; 3], angle: &Expr, x: &[Expr; 3]) -> [Expr; 3] {
    let (c, s) = (Expr::cos(angle.clone()), Expr::sin(angle.clone()));
    let dot = Expr::add((0..3).map(|i| &n[i] * &x[i]).collect());
    let cross = [&n[1] * &x[2] - &n[2] * &x[1], &n[2] * &x[0] - &n[0] * &x[2], &n[0] * &x[1] - &n[1] * &x[0]];
    std::array::from_fn(|i| &x[i] * &c - &cross[i] * &s + &n[i] * &(&dot * &(Expr::one() - &c)))
}

/// The derived equations of `free_in_both(inner)` hold identically along the closed form
/// `x(t) = inner(on the Earth's axes (X0 + V0*t))`, at 40 random points (120 comparisons):
/// `x''` from the equations at `(x(t), x'(t))` equals the second derivative of the closed form.
fn exact_against_uniform_motion(inner: &str, to_inner: impl Fn(&[Expr; 3]) -> [Expr; 3]) {
    let model = parse_model("free.toml", &free_in_both(inner)).expect("reads");
    let eom = derive_model(&model).expect("derives");
    let t = Symbol::new("t");
    // the Earth turns by Omega*t about n = (-cos(lambda), 0, sin(lambda))
    let n = [p("-cos(lambda)"), Expr::zero(), p("sin(lambda)")];
    let x_inertial = ["(X1 + V1*t)", "(X2 + V2*t)", "(X3 + V3*t)"].map(p);
    let x = to_inner(&on_turned_axes(&n, &p("Omega*t"), &x_inertial));
    let rate: Vec<Expr> = x.iter().map(|e| e.diff(t).expect("diff")).collect();
    let second: Vec<Expr> = rate.iter().map(|e| e.diff(t).expect("diff")).collect();
    let names = ["x", "y", "z"];
    let mut rng = Random(18);
    let mut compared = 0;
    for _ in 0..40 {
        let point: Vec<(&str, f64)> = ["X1", "X2", "X3", "V1", "V2", "V3", "t"]
            .into_iter()
            .map(|n| (n, 2.0 * rng.next()))
            .chain(model.parameter_values().iter().map(|(s, v)| (s.name(), *v)))
            .collect();
        let at = |e: &Expr| {
            e.eval(&|s: Symbol| point.iter().find(|(n, _)| *n == s.name()).map(|(_, v)| *v)).expect("a value")
        };
        let state: Vec<(Symbol, f64)> = (0..3)
            .flat_map(|i| {
                [(Symbol::new(names[i]), at(&x[i])), (Symbol::with_order(names[i], 1), at(&rate[i]))]
            })
            .collect();
        let env = |s: Symbol| {
            state
                .iter()
                .find(|(q, _)| *q == s)
                .map(|(_, v)| *v)
                .or_else(|| point.iter().find(|(n, _)| *n == s.name() && s.order() == 0).map(|(_, v)| *v))
        };
        for (i, q) in names.iter().enumerate() {
            let rhs = &eom.equations.iter().find(|e| e.coordinate.name() == *q).expect("an equation").rhs;
            let got = rhs.eval(&env).expect("a value");
            let want = at(&second[i]);
            assert!(
                (got - want).abs() < 1e-9 * (1.0 + want.abs()),
                "{inner}: {q}'': derived {got}, closed form {want}"
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 120);
}

#[test]
fn the_composition_is_exact_against_a_uniform_inertial_motion() {
    let k = [Expr::zero(), Expr::zero(), Expr::one()];
    // the centrifuge: turned by omega*t about the Earth's k
    exact_against_uniform_motion("angular_velocity = \"omega*k\"", |x| on_turned_axes(&k, &p("omega*t"), x));
    // tilted by beta about the Earth's i at t = 0, then turning about its own k
    let i = [Expr::one(), Expr::zero(), Expr::zero()];
    exact_against_uniform_motion(
        "angular_velocity = \"omega*k\"\norientation = { axis = \"i\", angle = \"beta\" }",
        |x| on_turned_axes(&k, &p("omega*t"), &on_turned_axes(&i, &p("beta"), x)),
    );
    // turning about a direction off the axes, omega*(j + k): |w| = sqrt(2)*omega
    let n = [Expr::zero(), p("1/sqrt(2)"), p("1/sqrt(2)")];
    exact_against_uniform_motion("angular_velocity = \"omega*(j + k)\"", |x| {
        on_turned_axes(&n, &p("sqrt(2)*omega*t"), x)
    });
    // an origin moving at V_s*j on the Earth's axes, the frame turning about its k
    exact_against_uniform_motion("angular_velocity = \"omega*k\"\norigin_velocity = \"V_s*j\"", |x| {
        let moved = [x[0].clone(), &x[1] - &p("V_s*t"), x[2].clone()];
        on_turned_axes(&k, &p("omega*t"), &moved)
    });
}

#[test]
fn the_gun_on_the_ship_is_the_earth_equations_on_the_velocity_relative_to_the_earth() {
    let d = derive("ship-gun.toml", &["m", "g", "Omega", "V", "alpha"]);
    // (6.109)-(6.111) with Q = R = S = 0 and y' the ship-relative rate: the velocity relative
    // to the Earth is v + V_s*j
    let want = [
        "2*Omega*(y' + V_s)*sin(lambda)",
        "-2*Omega*(x'*sin(lambda) + z'*cos(lambda))",
        "-g + 2*Omega*(y' + V_s)*cos(lambda)",
    ];
    for (q, w) in ["x", "y", "z"].iter().zip(want) {
        d.assert_equiv(d.eq(q), &p(w), &format!("{q}''"));
    }
}

#[test]
fn the_one_frame_models_are_unchanged_by_the_chain_code() {
    // the same Earth as the one `[frame]` (examples/earth-relative.toml) and as a
    // `[frames.earth]` of one frame: the same equations
    let one = derive("earth-relative.toml", &["m", "g", "Omega"]);
    let text = std::fs::read_to_string(example("earth-relative.toml")).expect("reads");
    let named = text
        .replace("[frame]\n", "[frames.earth]\n")
        .replace("system = \"cartesian\"", "system = \"cartesian\"\nframe = \"earth\"");
    let model = parse_model("earth.toml", &named).expect("reads");
    let eom = derive_model(&model).expect("derives");
    let positive = Assumptions::positive(["m", "g", "Omega"].map(Symbol::new));
    for q in ["x", "y", "z"] {
        let got = &eom.equations.iter().find(|e| e.coordinate.name() == q).expect("eq").rhs;
        assert!(got.equivalent(one.eq(q), &positive), "{q}'': {got} vs {}", one.eq(q));
        numeric_agreement(got, one.eq(q), &positive).expect("agree");
    }
}

#[test]
fn the_trace_shows_each_frames_terms_separately() {
    let out = common::text("centrifuge-on-earth.toml", &["--trace"]);
    for line in [
        "frame terms on i, j, k (each frame's own; in a):",
        "  centrifuge coriolis = (-2*omega*y', 2*omega*x', 0)  kept",
        "  centrifuge centripetal = (-omega^2*x, -omega^2*y, 0)  kept",
    ] {
        assert!(out.lines().any(|l| l == line), "no line `{line}` in\n{out}");
    }
    let earth: Vec<&str> = out.lines().filter(|l| l.starts_with("  earth ")).collect();
    assert_eq!(earth.len(), 2, "{out}");
    assert!(earth[0].starts_with("  earth coriolis = (") && earth[0].ends_with("  kept"), "{}", earth[0]);
    assert!(
        earth[1].starts_with("  earth centripetal = (") && earth[1].ends_with("  dropped"),
        "{}",
        earth[1]
    );
    // the one `[frame]` has no such lines: its trace is as before
    let one = common::text("earth-relative.toml", &["--trace"]);
    assert!(!one.contains("frame terms"), "{one}");
    insta::assert_snapshot!("centrifuge_on_earth_trace", out);
    insta::assert_snapshot!("ship_gun_trace", common::text("ship-gun.toml", &["--trace"]));
}
