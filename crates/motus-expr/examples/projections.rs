//! Prints the projections of the Cartesian acceleration onto the cylindrical and spherical
//! bases, unsimplified: the inputs of `examples/chapter6-identities.txt`.
use motus_expr::{Expr, Symbol, TimeDerivative};

fn main() {
    let t = Symbol::new("t");
    let cyl = [Symbol::new("r"), Symbol::new("phi"), Symbol::new("z")];
    let (r, phi, z) = (Expr::var("r"), Expr::var("phi"), Expr::var("z"));
    let td = TimeDerivative { time: t, coordinates: &cyl };
    let acc = |p: Expr, td: &TimeDerivative| p.time_derivative(td).unwrap().time_derivative(td).unwrap();
    let a =
        [acc(&r * Expr::cos(phi.clone()), &td), acc(&r * Expr::sin(phi.clone()), &td), acc(z.clone(), &td)];
    let dot = |a: &[Expr; 3], b: [Expr; 3]| Expr::add(a.iter().zip(b).map(|(x, y)| x * y).collect());
    let (c, s) = (Expr::cos(phi.clone()), Expr::sin(phi.clone()));
    println!("{}", dot(&a, [c.clone(), s.clone(), Expr::zero()]));
    println!("{}", dot(&a, [-s.clone(), c.clone(), Expr::zero()]));
    let sph = [Symbol::new("r"), Symbol::new("theta"), Symbol::new("phi")];
    let td = TimeDerivative { time: t, coordinates: &sph };
    let th = Expr::var("theta");
    let (st, ct) = (Expr::sin(th.clone()), Expr::cos(th.clone()));
    let a = [acc(&r * &st * &c, &td), acc(&r * &st * &s, &td), acc(&r * &ct, &td)];
    println!("{}", dot(&a, [&st * &c, &st * &s, ct.clone()]));
    println!("{}", dot(&a, [&ct * &c, &ct * &s, -st.clone()]));
    println!("{}", dot(&a, [-s.clone(), c.clone(), Expr::zero()]));
}
