//! Equilibria of equations with `sign(u)` or `abs(u)` of the coordinates (Coulomb friction, a
//! spring written with `norm`/`unit`): split into the cases `u > 0`, `u < 0` and `u = 0`, where
//! `sign(u)` is `1`, `-1`, `0` and `abs(u)` is `u`, `-u`, `0`; each case's equations are solved
//! as any others, and an equilibrium found is kept where its case holds (the case's sign of `u`
//! at the equilibrium, proved, or else at the parameter values and recorded as a condition).

use super::*;

/// At most this many distinct arguments are split (3^n cases).
const MAX_SIGN_ARGUMENTS: usize = 3;

/// The arguments `u` of `sign(u)` and `abs(u)` in `gs` that contain a coordinate, sorted.
pub(super) fn sign_arguments(gs: &[Expr], coords: &[Symbol]) -> Vec<Expr> {
    fn walk(e: &Expr, coords: &[Symbol], out: &mut Vec<Expr>) {
        if !coords.iter().any(|q| e.contains(*q)) {
            return;
        }
        match e.kind() {
            Kind::Call(Func::Sign | Func::Abs, a) => {
                if !out.contains(&a[0]) {
                    out.push(a[0].clone());
                }
                walk(&a[0], coords, out);
            }
            Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => a.iter().for_each(|x| walk(x, coords, out)),
            Kind::Pow(b, x) => {
                walk(b, coords, out);
                walk(x, coords, out);
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    for g in gs {
        walk(g, coords, &mut out);
    }
    out.sort();
    out
}

/// `e` with `sign(u)` and `abs(u)` replaced for each `(u, s)` of `case`.
fn in_case(e: &Expr, case: &[(Expr, Sign)]) -> Expr {
    let sigma = |s: Sign| match s {
        Sign::Positive => Expr::one(),
        Sign::Negative => Expr::int(-1),
        Sign::Zero => Expr::zero(),
    };
    match e.kind() {
        Kind::Call(f @ (Func::Sign | Func::Abs), a) => match case.iter().find(|(u, _)| *u == a[0]) {
            Some((_, s)) if *f == Func::Sign => sigma(*s),
            Some((u, s)) => sigma(*s) * u.clone(),
            None => Expr::call(*f, vec![in_case(&a[0], case)]),
        },
        Kind::Add(a) => Expr::add(a.iter().map(|x| in_case(x, case)).collect()),
        Kind::Mul(a) => Expr::mul(a.iter().map(|x| in_case(x, case)).collect()),
        Kind::Call(f, a) => Expr::call(*f, a.iter().map(|x| in_case(x, case)).collect()),
        Kind::Pow(b, x) => Expr::pow(in_case(b, case), in_case(x, case)),
        _ => e.clone(),
    }
}

/// The equilibria of `gs` case by case, or `None` when `gs` has no sign or absolute value of
/// the coordinates (or too many to split).
pub(super) fn sign_case_equilibria(
    ctx: &mut Ctx<'_>,
    gs: &[Expr],
    ranges: &Ranges,
    notes: &mut Vec<String>,
) -> Option<Vec<Found>> {
    let coords = ctx.sys.coordinates.clone();
    let args = sign_arguments(gs, &coords);
    if args.is_empty() || args.len() > MAX_SIGN_ARGUMENTS {
        return None;
    }
    let signs = [Sign::Positive, Sign::Negative, Sign::Zero];
    let mut out = Vec::new();
    for index in 0..3usize.pow(args.len() as u32) {
        let case: Vec<(Expr, Sign)> = args
            .iter()
            .enumerate()
            .map(|(i, u)| (u.clone(), signs[index / 3usize.pow(i as u32) % 3]))
            .collect();
        let mut case_gs: Vec<Expr> = gs.iter().map(|g| ctx.normal(&in_case(g, &case))).collect();
        // u = 0 is an equation of its own
        for (u, s) in &case {
            if *s == Sign::Zero {
                case_gs.push(ctx.normal(u));
            }
        }
        let found = match linear_equilibria(ctx, &case_gs, &coords) {
            Some(found) => found,
            None => {
                let mut found = Vec::new();
                search(ctx, Vec::new(), case_gs, Condition::default(), ranges, &mut found, notes);
                found
            }
        };
        'found: for mut f in found {
            let point: Vec<(Symbol, Expr)> =
                f.values.iter().filter_map(|(q, v)| v.representative().map(|r| (*q, r))).collect();
            for (u, s) in &case {
                let mut at = u.clone();
                for (q, r) in &point {
                    at = at.subs(*q, r);
                }
                let at = ctx.normal(&at);
                let d = ctx.decide(&at);
                match d.sign() {
                    Some(got) if got == *s => ctx.record(&mut f.exists_if, &at, d),
                    Some(_) => continue 'found,
                    None => {
                        let c = ctx.constraint(&at, *s);
                        f.exists_if.push(c);
                    }
                }
                if *s == Sign::Zero {
                    let u_text = ctx.simplify(u);
                    let text: Vec<String> =
                        f.values.iter().map(|(q, v)| format!("{q} = {}", v.text())).collect();
                    notes.push(format!(
                        "at {}: {u_text} = 0, where sign({u_text}) jumps: the linearisation there \
                         (sign taken as 0) holds on neither side",
                        text.join(", ")
                    ));
                }
            }
            out.push(f);
        }
    }
    Some(out)
}
