//! The normal form against the chapter: projections of the Cartesian acceleration onto the
//! cylindrical (6.4) and spherical (6.5) bases, and the identities it must decide.

use motus_expr::{Assumptions, Expr, Symbol, TimeDerivative};

fn s(name: &str) -> Expr {
    Expr::var(name)
}

fn d(name: &str, order: u8) -> Expr {
    Expr::sym(Symbol::with_order(name, order))
}

fn accel(pos: [Expr; 3], coords: &[Symbol]) -> [Expr; 3] {
    let td = TimeDerivative { time: Symbol::new("t"), coordinates: coords };
    pos.map(|p| p.time_derivative(&td).unwrap().time_derivative(&td).unwrap())
}

fn dot(a: &[Expr; 3], b: &[Expr; 3]) -> Expr {
    Expr::add(a.iter().zip(b).map(|(x, y)| x * y).collect())
}

fn check_eq(got: &Expr, want: &Expr) {
    let real = Assumptions::real();
    assert!(got.equivalent(want, &real), "\n got  {}\n want {}", got.normal(&real), want.normal(&real));
    assert_eq!(got.normal(&real), want.normal(&real), "normal forms differ");
}

#[test]
fn cylindrical_acceleration_is_6_4() {
    let (r, phi, z) = (s("r"), s("phi"), s("z"));
    let coords = [Symbol::new("r"), Symbol::new("phi"), Symbol::new("z")];
    let a = accel([&r * &Expr::cos(phi.clone()), &r * &Expr::sin(phi.clone()), z.clone()], &coords);
    let e_r = [Expr::cos(phi.clone()), Expr::sin(phi.clone()), Expr::zero()];
    let e_phi = [-Expr::sin(phi.clone()), Expr::cos(phi.clone()), Expr::zero()];
    let e_z = [Expr::zero(), Expr::zero(), Expr::one()];
    // (6.4): a_r = r'' - r phi'^2, a_phi = (1/r) d/dt(r^2 phi') = r phi'' + 2 r' phi', a_z = z''
    check_eq(&dot(&a, &e_r), &(d("r", 2) - &r * &Expr::powi(d("phi", 1), 2)));
    check_eq(&dot(&a, &e_phi), &(&r * &d("phi", 2) + Expr::int(2) * d("r", 1) * d("phi", 1)));
    check_eq(&dot(&a, &e_z), &d("z", 2));
    // the chapter's own form (1/r) d/dt(r^2 phi') normalises to the same
    let td = TimeDerivative { time: Symbol::new("t"), coordinates: &coords };
    let chapter = (Expr::powi(r.clone(), 2) * d("phi", 1)).time_derivative(&td).unwrap() / r.clone();
    check_eq(&dot(&a, &e_phi), &chapter);
}

#[test]
fn spherical_acceleration_is_6_5() {
    let (r, th, ph) = (s("r"), s("theta"), s("phi"));
    let coords = [Symbol::new("r"), Symbol::new("theta"), Symbol::new("phi")];
    let (st, ct, sp, cp) =
        (Expr::sin(th.clone()), Expr::cos(th.clone()), Expr::sin(ph.clone()), Expr::cos(ph.clone()));
    let pos = [&r * &(&st * &cp), &r * &(&st * &sp), &r * &ct];
    let a = accel(pos, &coords);
    let e_r = [&st * &cp, &st * &sp, ct.clone()];
    let e_th = [&ct * &cp, &ct * &sp, -st.clone()];
    let e_ph = [-sp.clone(), cp.clone(), Expr::zero()];
    let (r1, th1, ph1) = (d("r", 1), d("theta", 1), d("phi", 1));
    let sq = |e: &Expr| Expr::powi(e.clone(), 2);
    let two = || Expr::int(2);
    // (6.5)
    let a_r = d("r", 2) - &r * &sq(&th1) - &r * &sq(&ph1) * sq(&st);
    let a_th = &r * &d("theta", 2) + two() * &r1 * &th1 - &r * &sq(&ph1) * &st * &ct;
    let td = TimeDerivative { time: Symbol::new("t"), coordinates: &coords };
    let a_ph = (sq(&r) * &ph1 * &st).time_derivative(&td).unwrap() / r.clone() + &r * &ph1 * &th1 * &ct;
    check_eq(&dot(&a, &e_r), &a_r);
    check_eq(&dot(&a, &e_th), &a_th);
    check_eq(&dot(&a, &e_ph), &a_ph);
}

#[test]
fn decides_identities() {
    let real = Assumptions::real();
    let (x, y) = (s("x"), s("y"));
    let one = Expr::one();
    let sq = |e: Expr| Expr::powi(e, 2);
    let cases: Vec<(Expr, Expr)> = vec![
        (sq(Expr::sin(x.clone())) + sq(Expr::cos(x.clone())), one.clone()),
        (Expr::sin(Expr::int(2) * x.clone()), Expr::int(2) * Expr::sin(x.clone()) * Expr::cos(x.clone())),
        (
            Expr::cos(&x + &y),
            Expr::cos(x.clone()) * Expr::cos(y.clone()) - Expr::sin(x.clone()) * Expr::sin(y.clone()),
        ),
        (
            sq(Expr::call1(motus_expr::Func::Cosh, x.clone()))
                - sq(Expr::call1(motus_expr::Func::Sinh, x.clone())),
            one.clone(),
        ),
        (Expr::sin(&x + &Expr::pi()), -Expr::sin(x.clone())),
        (Expr::cos(Expr::pi() / Expr::int(2) - x.clone()), Expr::sin(x.clone())),
        (sq(&x + &y), sq(x.clone()) + Expr::int(2) * &x * &y + sq(y.clone())),
        ((sq(x.clone()) - one.clone()) / (&x - &one), &x + &one),
        (Expr::sqrt(Expr::int(8)), Expr::int(2) * Expr::sqrt(Expr::int(2))),
        (sq(Expr::sqrt(&x + &y)), &x + &y),
        (
            Expr::pow(sq(x.clone()) + sq(y.clone()), Expr::rational(3, 2)),
            (sq(x.clone()) + sq(y.clone())) * Expr::sqrt(sq(x.clone()) + sq(y.clone())),
        ),
        (Expr::sqrt(sq(x.clone())), Expr::call1(motus_expr::Func::Abs, x.clone())),
        (
            Expr::call1(motus_expr::Func::Exp, &x + &y),
            Expr::call1(motus_expr::Func::Exp, x.clone()) * Expr::call1(motus_expr::Func::Exp, y.clone()),
        ),
        (Expr::call1(motus_expr::Func::Tan, x.clone()) * Expr::cos(x.clone()), Expr::sin(x.clone())),
        (
            one.clone() / Expr::cos(x.clone()) - Expr::cos(x.clone()),
            sq(Expr::sin(x.clone())) / Expr::cos(x.clone()),
        ),
    ];
    for (a, b) in cases {
        assert!(a.equivalent(&b, &real), "{a} = {b}: {} vs {}", a.normal(&real), b.normal(&real));
    }
    // and it does not assert falsehoods
    assert!(!Expr::sqrt(sq(x.clone())).equivalent(&x, &real));
    // a removable singularity is removed: x/x is 1 wherever it is defined
    assert!((&x / &x).normal(&real).is_one());
    let l = Symbol::new("l");
    assert!(Expr::sqrt(sq(Expr::sym(l))).equivalent(&Expr::sym(l), &Assumptions::positive([l])));
    assert!(!Expr::sin(x.clone()).equivalent(&Expr::cos(x.clone()), &real));
}

/// A power whose expansion passes the size limit stays the whole power: `(v0 + … + v199)^k`
/// was kept as the base to the bits of `k` not yet multiplied in (`s^2` became `s`, `s^5`
/// became `s^2`), false wherever `s` is not 0 or 1.
#[test]
fn powers_beyond_the_size_limit_keep_their_exponent() {
    let real = Assumptions::real();
    let s = Expr::add((0..200).map(|i| s(&format!("v{i}"))).collect());
    let env = |x: Symbol| Some(if x == Symbol::new("v0") { 2.0 } else { 0.0 });
    for k in [2i64, 3, 5, 6] {
        let e = Expr::powi(s.clone(), k);
        let n = e.normal(&real);
        assert_eq!(n.eval(&env).unwrap(), 2f64.powi(k as i32), "({s})^{k} normalised to {n}");
    }
}

/// A constant angle is a kernel of its own: `sin(5)` is not expanded as the multiple 5 of the
/// angle 1 (a polynomial of degree 5 in `sin(1)`, `cos(1)`), which a further function multiplied
/// out for seconds (`tanh(sinh(pi - 5))` took 6.6 s). Shifts by `pi` and sums with symbols still
/// expand, and the values are right.
#[test]
fn constant_angles_are_kernels() {
    let real = Assumptions::real();
    let p = |src: &str| motus_expr::parse(src).unwrap();
    check_eq(&p("sin(pi - 5)"), &p("sin(5)"));
    check_eq(&p("cos(-3)"), &p("cos(3)"));
    check_eq(&p("sinh(-2)"), &p("-sinh(2)"));
    check_eq(&p("sin(x + 2)"), &p("sin(x)*cos(2) + cos(x)*sin(2)"));
    assert_eq!(p("sin(5)").normal(&real), p("sin(5)"));
    let mut compared = 0;
    for src in ["tanh(sinh(pi - 5))", "sin(sinh(5 - pi))", "tanh(sin(x - 3))", "cos(x - 3)^2 + sin(3 - x)^2"]
    {
        let n = p(src).normal(&real);
        assert!(n.to_string().len() < 300, "{src} normalised to {n}");
        // (the expanded `tanh(sinh(pi - 5))` overflows in f64: sinh(sinh(pi)*cosh(5)))
        let env = |x: Symbol| Some(if x == Symbol::new("x") { 0.7 } else { 0.0 });
        if let (Ok(got), Ok(want)) = (n.eval(&env), p(src).eval(&env)) {
            assert!((got - want).abs() <= 1e-9 * want.abs().max(1.0), "{src}: {got} vs {want}");
            compared += 1;
        }
    }
    assert_eq!(compared, 3);
}
