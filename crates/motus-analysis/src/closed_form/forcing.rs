//! The forcing of linear equations as a sum of `t^j e^(a t) cos/sin(b t)`, and the merge of
//! its clusters with the roots' (see the parent module).

use super::*;

/// The clusters a forcing term needs: `t^deg e^(a t)` times a power of `cos/sin(b t)`.
pub(crate) fn forcing_clusters(ctx: &mut Ctx<'_>, h: &Expr, t: Symbol) -> Option<Vec<Cluster>> {
    let h = ctx.normal(h);
    if h.is_zero() {
        return Some(Vec::new());
    }
    let terms = match h.kind() {
        Kind::Add(ts) => ts.to_vec(),
        _ => vec![h.clone()],
    };
    let mut out: Vec<Cluster> = Vec::new();
    for term in terms {
        let factors = match term.kind() {
            Kind::Mul(fs) => fs.to_vec(),
            _ => vec![term.clone()],
        };
        let mut a = Expr::zero();
        let mut b: Option<Expr> = None;
        let mut trig_power = 0i64;
        let mut degree = 0usize;
        for f in factors {
            if !f.contains(t) {
                continue;
            }
            let (base, power) = match f.kind() {
                Kind::Pow(base, e) => {
                    (base.clone(), e.as_num().filter(|n| n.is_integer())?.to_integer().try_into().ok()?)
                }
                _ => (f.clone(), 1i64),
            };
            match base.kind() {
                Kind::Sym(s) if *s == t && power > 0 => degree += usize::try_from(power).ok()?,
                Kind::Call(func @ (Func::Exp | Func::Sin | Func::Cos), args) => {
                    let rate = ctx.normal(&args[0].diff(t).ok()?);
                    if rate.contains(t) {
                        return None;
                    }
                    if *func == Func::Exp {
                        a = ctx.normal(&(&a + Expr::int(power) * rate));
                    } else {
                        if !(0..=4).contains(&power) {
                            return None;
                        }
                        if let Some(w) = &b {
                            let same =
                                ctx.equivalent(&Expr::powi(w.clone(), 2), &Expr::powi(rate.clone(), 2));
                            if !same {
                                return None;
                            }
                        } else {
                            b = Some(rate);
                        }
                        trig_power += power;
                    }
                }
                _ => return None,
            }
        }
        let mult = degree + 1;
        let mut add = |c: Cluster, ctx: &mut Ctx<'_>| {
            for o in out.iter_mut() {
                if o.shape == c.shape
                    && ctx.equivalent(&o.a, &c.a)
                    && ctx.equivalent(&Expr::powi(o.b.clone(), 2), &Expr::powi(c.b.clone(), 2))
                {
                    o.mult = o.mult.max(c.mult);
                    return;
                }
            }
            out.push(c);
        };
        match b {
            None => add(Cluster::exp(a, mult), ctx),
            Some(w) => {
                // a power of cos/sin(w t) holds the frequencies k w, k = p, p-2, …
                let mut kk = trig_power;
                while kk >= 0 {
                    if kk == 0 {
                        add(Cluster::exp(a.clone(), mult), ctx);
                    } else {
                        let freq = ctx.normal(&(Expr::int(kk) * &w));
                        add(Cluster { a: a.clone(), b: freq, shape: Shape::Trig, mult }, ctx);
                    }
                    kk -= 2;
                }
            }
        }
    }
    Some(out)
}

/// The coefficients of `h` on the basis of `clusters`, from the derivatives at `t = 0`
/// (the basis is a fundamental system, so its Wronskian at 0 is invertible), checked.
pub(super) fn decompose(
    ctx: &mut Ctx<'_>,
    h: &Expr,
    clusters: &[Cluster],
    t: Symbol,
) -> Option<Vec<NormalForm>> {
    let basis = basis(clusters);
    let n = basis.len();
    if n == 0 {
        return if ctx.is_zero(h) { Some(Vec::new()) } else { None };
    }
    let d = derivative_matrix(ctx, clusters, &basis);
    // rows: (D^k φ_b)(0) = e0^T D^k
    let mut row: Vec<NormalForm> = basis.iter().map(at_zero).collect();
    let mut w = Vec::new();
    let mut rhs = Vec::new();
    let mut hk = h.clone();
    for _ in 0..n {
        w.push(row.clone());
        rhs.push(ctx.nf(&hk.subs(t, &Expr::zero())));
        hk = hk.diff(t).ok()?;
        // next row: row * D
        row = (0..n)
            .map(|col| {
                let mut acc = q_int(0);
                for (r, x) in row.iter().enumerate() {
                    if !x.is_zero() && !d[r][col].is_zero() {
                        let p = ctx.norm.mul(x, &d[r][col]);
                        acc = ctx.norm.add(&acc, &p);
                    }
                }
                acc
            })
            .collect();
    }
    let c = solve_unique(&mut ctx.norm, &ctx.sys.assumptions, w, rhs, n)?;
    let te = Expr::sym(t);
    let sum = Expr::add(
        basis.iter().zip(&c).map(|(f, ci)| ci.to_expr() * basis_expr(&clusters[f.cluster], f, &te)).collect(),
    );
    if ctx.equivalent(&sum, h) { Some(c) } else { None }
}

/// Merge the forcing's clusters into the roots': a forcing cluster on a root adds its
/// multiplicity (resonance); one on a root only at the values is a boundary case.
pub(super) fn merge(
    ctx: &mut Ctx<'_>,
    roots: &mut Vec<Cluster>,
    forcing: &[Cluster],
    cond: &mut Condition,
) -> Result<(), Failure> {
    'next: for f in forcing {
        // a forcing e^(a t) on one side of a cosh/sinh pair splits the pair
        if f.shape == Shape::Exp
            && let Some(i) = roots.iter().position(|r| {
                r.shape == Shape::Hyper
                    && ctx.equivalent(&Expr::powi(r.b.clone(), 2), &Expr::powi(f.a.clone(), 2))
            })
        {
            let r = roots.remove(i);
            roots.push(Cluster::exp(r.b.clone(), r.mult));
            roots.push(Cluster::exp(ctx.normal(&-&r.b), r.mult));
        }
        for r in roots.iter_mut() {
            let comparable =
                matches!((r.shape, f.shape), (Shape::Exp, Shape::Exp) | (Shape::Trig, Shape::Trig));
            if !comparable {
                continue;
            }
            let da = ctx.normal(&(&r.a - &f.a));
            let db = ctx.normal(&(Expr::powi(r.b.clone(), 2) - Expr::powi(f.b.clone(), 2)));
            match (ctx.decide(&da), ctx.decide(&db)) {
                (Decided::Proved(Sign::Zero), Decided::Proved(Sign::Zero)) => {
                    r.mult += f.mult;
                    continue 'next;
                }
                (
                    Decided::ByValue(Sign::Zero),
                    Decided::Proved(Sign::Zero) | Decided::ByValue(Sign::Zero),
                ) => {
                    return Err(Failure::Degenerate(da));
                }
                (Decided::Proved(Sign::Zero), Decided::ByValue(Sign::Zero)) => {
                    return Err(Failure::Degenerate(db));
                }
                (Decided::Proved(Sign::Zero), d)
                    if r.shape == Shape::Trig && !matches!(d, Decided::Proved(_)) =>
                {
                    // (6.92b): the forced frequency is not a natural one
                    let c = Constraint { expr: ctx.simplify(&db), relation: Relation::NotEqual };
                    cond.push(c);
                }
                (d, _) if r.shape == Shape::Exp && !matches!(d, Decided::Proved(_)) => {
                    let c = Constraint { expr: ctx.simplify(&da), relation: Relation::NotEqual };
                    cond.push(c);
                }
                _ => {}
            }
        }
        roots.push(f.clone());
    }
    Ok(())
}
