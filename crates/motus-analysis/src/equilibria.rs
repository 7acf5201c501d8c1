//! Relative equilibria (6.100): the time-independent solutions of `f(q_E, 0) = 0`.
//!
//! Symbolically where a formula applies — the at-rest equations linear in the coordinates,
//! or, one coordinate at a time, polynomial (up to a biquadratic after factors of the
//! coordinate), or trigonometric in `sin q`, `cos q`: a factor `sin q` gives the family
//! `q = n π` ((6.106b)), `cos q = r` the families `±acos(r) + 2 n π` with the existence
//! condition `1 - r^2 >= 0`. Otherwise numerically at the parameter values: every root in a
//! range, from sign changes and near-touches on a grid, refined and deduplicated.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use motus_expr::{Expr, Func, Kind, Symbol};

use crate::linalg::echelon;
use crate::poly::{coefficients, real_roots};
use crate::sign::{Condition, Constraint, Relation, Sign};
use crate::system::Ctx;

mod sign_cases;

/// The value of a coordinate at an equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// One value.
    Exact(Expr),
    /// `at + n*period` for every integer `n`.
    Family { at: Expr, period: Expr },
    /// A root found numerically at the parameter values.
    Number(f64),
    /// Any value: the coordinate does not enter the at-rest equations.
    Any,
}

impl Value {
    /// The representative (`n = 0`) as an expression, `None` for [`Value::Any`].
    pub fn representative(&self) -> Option<Expr> {
        match self {
            Value::Exact(e) | Value::Family { at: e, .. } => Some(e.clone()),
            Value::Number(v) => Some(crate::system::number(*v)),
            Value::Any => None,
        }
    }

    /// The text: an expression (`2*n*pi`), a number, or `any`.
    pub fn text(&self) -> String {
        match self {
            Value::Exact(e) => e.to_string(),
            Value::Family { at, period } => {
                let n = Expr::var("n");
                if at.is_zero() { (n * period).to_string() } else { format!("{at} + {}", n * period) }
            }
            Value::Number(v) => format_number(*v),
            Value::Any => "any".to_owned(),
        }
    }
}

/// A number with 10 significant digits, deterministic.
pub fn format_number(v: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    let digits = (9 - v.abs().log10().floor() as i32).clamp(0, 300) as usize;
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_owned() } else { s };
    if s == "-0" { "0".to_owned() } else { s }
}

/// An equilibrium before its linearisation: values and the condition of its existence.
#[derive(Clone, Debug)]
pub(crate) struct Found {
    pub values: Vec<(Symbol, Value)>,
    pub exists_if: Condition,
}

/// Search ranges for the numeric fallback, and the most candidates the search keeps.
pub(crate) struct Ranges {
    pub ranges: BTreeMap<Symbol, (f64, f64)>,
    pub samples: usize,
    /// The search stops when it holds this many candidates ([`MAX_EQUILIBRIUM_CANDIDATES`]
    /// + 1: one more than an analysis takes, to tell whether there are more).
    pub max_candidates: usize,
}

/// Whether `q` enters `e` only through `sin(q)` and `cos(q)` (so `e` is 2π-periodic in `q`).
pub(crate) fn periodic_in(e: &Expr, q: Symbol) -> bool {
    match e.kind() {
        Kind::Sym(s) => *s != q,
        Kind::Num(_) | Kind::Pi | Kind::Undefined => true,
        Kind::Call(Func::Sin | Func::Cos, args) if integer_multiple_plus_rest(&args[0], q) => true,
        Kind::Pow(b, x) => periodic_in(b, q) && !x.contains(q),
        Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => a.iter().all(|x| periodic_in(x, q)),
    }
}

/// Whether `u` is `c*q + r` with `c` a nonzero integer and `r` free of `q` (`phi1 - phi2` in
/// `phi1`): `sin(u)`, `cos(u)` then have the period `2*pi` in `q`, as `sin(q)` has.
fn integer_multiple_plus_rest(u: &Expr, q: Symbol) -> bool {
    if u.as_sym() == Some(q) {
        return true;
    }
    let Ok(d) = u.diff(q) else { return false };
    let Some(c) = d.as_num() else { return false };
    if !c.is_integer() || d.is_zero() {
        return false;
    }
    !(u - Expr::num(c.clone()) * Expr::sym(q)).normal(&motus_expr::Assumptions::real()).contains(q)
}

/// How `q` enters a polynomial of kernels.
#[derive(Default)]
struct Entry {
    polynomial: bool,
    trig: bool,
    other: bool,
}

fn entry(e: &Expr, q: Symbol, out: &mut Entry) {
    if !e.contains(q) {
        return;
    }
    match e.kind() {
        Kind::Sym(_) => out.polynomial = true,
        Kind::Call(Func::Sin | Func::Cos, args) if args[0].as_sym() == Some(q) => out.trig = true,
        Kind::Pow(b, x) if x.as_num().is_some_and(|n| n.is_integer()) => entry(b, q, out),
        Kind::Add(a) | Kind::Mul(a) => a.iter().for_each(|x| entry(x, q, out)),
        _ => out.other = true,
    }
}

impl Ctx<'_> {
    /// The at-rest right-hand sides `f(q, 0)`, in normal form.
    pub(crate) fn at_rest(&mut self) -> Vec<Expr> {
        let coords = self.sys.coordinates.clone();
        let rhs = self.sys.rhs.clone();
        rhs.iter()
            .map(|f| {
                let mut g = f.clone();
                for q in &coords {
                    g = g.subs(q.derivative(), &Expr::zero());
                }
                self.normal(&g)
            })
            .collect()
    }
}

/// The relative equilibria of the system (its right-hand sides independent of `t`).
pub(crate) fn equilibria(ctx: &mut Ctx<'_>, ranges: &Ranges, notes: &mut Vec<String>) -> Vec<Found> {
    let coords = ctx.sys.coordinates.clone();
    let gs = ctx.at_rest();
    if let Some(found) = sign_cases::sign_case_equilibria(ctx, &gs, ranges, notes) {
        return found;
    }
    if let Some(found) = linear_equilibria(ctx, &gs, &coords) {
        return found;
    }
    let mut out = Vec::new();
    search(ctx, Vec::new(), gs, Condition::default(), ranges, &mut out, notes);
    // (a search that stopped at `max_candidates` is refused by the caller: no note here)
    out
}

/// At-rest equations linear in the coordinates: one exact solve (free coordinates stay any).
fn linear_equilibria(ctx: &mut Ctx<'_>, gs: &[Expr], coords: &[Symbol]) -> Option<Vec<Found>> {
    let n = coords.len();
    let mut a = Vec::new();
    let mut b = Vec::new();
    for g in gs {
        let mut row = Vec::new();
        for q in coords {
            let d = ctx.normal(&g.diff(*q).ok()?);
            if coords.iter().any(|c| d.contains(*c)) {
                return None;
            }
            row.push(ctx.nf(&d));
        }
        let mut c = g.clone();
        for q in coords {
            c = c.subs(*q, &Expr::zero());
        }
        a.push(row);
        b.push(ctx.nf(&-c));
    }
    // coefficients that vanish only at the parameter values make the solve degenerate there
    let mut exists_if = Condition::default();
    let e = echelon(&mut ctx.norm, &ctx.sys.assumptions, a, b, n);
    if e.inconsistent().is_some() {
        return Some(Vec::new());
    }
    let mut values = Vec::new();
    for (j, q) in coords.iter().enumerate() {
        match e.pivot_row[j] {
            None => values.push((*q, Value::Any)),
            Some(r) => {
                let mut terms = vec![e.rows[r].rhs.to_expr()];
                for (f, col) in e.rows[r].coeffs.iter().enumerate() {
                    if let Some(col) =
                        col.as_ref().filter(|c| f != j && e.pivot_row[f].is_none() && !c.is_zero())
                    {
                        terms.push(-(col.to_expr() * Expr::sym(coords[f])));
                    }
                }
                let v = ctx.simplify(&Expr::add(terms));
                values.push((*q, Value::Exact(v)));
            }
        }
    }
    // a value with a denominator that the values make zero does not exist there
    for (_, v) in &values {
        if let Value::Exact(x) = v {
            let nf = ctx.nf(x);
            let den = nf.denominator().to_expr();
            if den.as_num().is_none() {
                let d = ctx.decide(&den);
                match d.sign() {
                    Some(Sign::Zero) => return Some(Vec::new()),
                    None => {
                        exists_if.push(Constraint { expr: ctx.simplify(&den), relation: Relation::NotEqual })
                    }
                    _ => {}
                }
            }
        }
    }
    Some(vec![Found { values, exists_if }])
}

/// The most equilibrium candidates (rest points, each linearised and classified) an analysis
/// takes: the search splits each equation `sin(q) = 0` into two families, so an n-link
/// pendulum has 2^n, and each costs a linearisation (a 6-link's 64 take about 5 s in a debug
/// build, a 10-link's 1024 would take minutes). `motus analyze` refuses a model whose search
/// finds more ([`AnalysisError::TooManyEquilibria`](crate::AnalysisError::TooManyEquilibria)).
pub const MAX_EQUILIBRIUM_CANDIDATES: usize = 64;

/// Solve the at-rest equations one coordinate at a time, branching on the roots.
fn search(
    ctx: &mut Ctx<'_>,
    assigned: Vec<(Symbol, Value)>,
    gs: Vec<Expr>,
    cond: Condition,
    ranges: &Ranges,
    out: &mut Vec<Found>,
    notes: &mut Vec<String>,
) {
    if out.len() >= ranges.max_candidates {
        return;
    }
    let coords = ctx.sys.coordinates.clone();
    let open: Vec<Symbol> =
        coords.iter().copied().filter(|q| !assigned.iter().any(|(s, _)| s == q)).collect();
    let gs: Vec<Expr> = gs.into_iter().filter(|g| !g.is_zero()).collect();
    // an equation without coordinates left: satisfied exactly, at the values, or never
    let mut cond = cond;
    let mut rest = Vec::new();
    for g in gs {
        if open.iter().any(|q| g.contains(*q)) {
            rest.push(g);
            continue;
        }
        let d = ctx.decide(&g);
        match d.sign() {
            Some(Sign::Zero) => ctx.record(&mut cond, &g, d),
            Some(_) => return,
            None => cond.push(ctx.constraint(&g, Sign::Zero)),
        }
    }
    if rest.is_empty() {
        let mut values = Vec::new();
        for q in &coords {
            let v = assigned.iter().find(|(s, _)| s == q).map(|(_, v)| v.clone()).unwrap_or(Value::Any);
            values.push((*q, v));
        }
        out.push(Found { values, exists_if: cond });
        return;
    }
    // an equation in one coordinate only
    let single = rest.iter().enumerate().find_map(|(i, g)| {
        let inside: Vec<Symbol> = open.iter().copied().filter(|q| g.contains(*q)).collect();
        (inside.len() == 1).then(|| (i, inside[0]))
    });
    let Some((i, q)) = single else {
        numeric_several(ctx, &assigned, &rest, &open, ranges, out, &cond);
        return;
    };
    let g = rest.remove(i);
    let periodic =
        ctx.sys.rhs.iter().chain(ctx.sys.mass_matrix.iter().flatten().flatten()).all(|f| periodic_in(f, q));
    for (value, c) in solve_one(ctx, &g, q, periodic, ranges, notes) {
        let mut cond2 = cond.clone();
        cond2.extend(&c);
        let mut assigned2 = assigned.clone();
        let next: Vec<Expr> = match value.representative() {
            Some(r) => rest.iter().map(|e| ctx.normal(&e.subs(q, &r))).collect(),
            None => rest.clone(),
        };
        assigned2.push((q, value));
        search(ctx, assigned2, next, cond2, ranges, out, notes);
    }
}

/// The roots in `q` of the at-rest equation `g = 0` (`g` depends on `q` only among the
/// coordinates), each with its existence condition.
fn solve_one(
    ctx: &mut Ctx<'_>,
    g: &Expr,
    q: Symbol,
    periodic: bool,
    ranges: &Ranges,
    notes: &mut Vec<String>,
) -> Vec<(Value, Condition)> {
    let g = ctx.normal(g);
    if g.is_zero() {
        return vec![(Value::Any, Condition::default())];
    }
    let nf = ctx.nf(&g);
    let num = nf.numerator().to_expr();
    let mut how = Entry::default();
    entry(&num, q, &mut how);
    if !how.other && !how.trig {
        // polynomial, perhaps with negative powers of q (a Laurent numerator)
        for shift in 0..4 {
            let p = ctx.normal(&(&num * Expr::powi(Expr::sym(q), shift)));
            if let Some(c) = coefficients(ctx, &p, q, 8) {
                if let Some(roots) = real_roots(ctx, &c) {
                    return roots
                        .into_iter()
                        .filter(|r| shift == 0 || !r.value.is_zero())
                        .map(|r| (Value::Exact(ctx.simplify(&r.value)), r.condition))
                        .collect();
                }
                break;
            }
        }
    } else if how.trig
        && !how.other
        && !how.polynomial
        && let Some(found) = trig_roots(ctx, &num, q, periodic)
    {
        return found;
    } else if let Some(found) = scaled_angle_roots(ctx, &num, q) {
        return found;
    }
    numeric_one(ctx, &g, q, periodic, ranges, notes)
        .into_iter()
        .map(|v| (Value::Number(v), Condition::default()))
        .collect()
}

/// The one argument `u` through which `q` enters `e` as `sin(u)`, `cos(u)` when `u` is not `q`
/// itself (the arc length `s` of a pendulum enters as `sin(s/l)`); `None` when `q` also enters
/// otherwise or through several arguments.
fn trig_argument(e: &Expr, q: Symbol, found: &mut Option<Expr>) -> bool {
    if !e.contains(q) {
        return true;
    }
    match e.kind() {
        Kind::Call(Func::Sin | Func::Cos, args) if args[0].as_sym() != Some(q) => match found {
            Some(u) => *u == args[0],
            None => {
                *found = Some(args[0].clone());
                true
            }
        },
        Kind::Pow(b, x) if x.as_num().is_some_and(|n| n.is_integer()) => trig_argument(b, q, found),
        Kind::Add(a) | Kind::Mul(a) => a.iter().all(|x| trig_argument(x, q, found)),
        _ => false,
    }
}

/// Roots of an at-rest equation in which `q` enters only through `sin(u)`, `cos(u)` with
/// `u = a*q + b` (`a`, `b` free of `q`): the roots in `u`, each family `u = u0 + n*P` mapped
/// back to `q = (u0 - b)/a + n*P/a`. The split by parity uses whether every equation is
/// periodic in `u` (enters `q` only through the same `sin(u)`, `cos(u)`).
fn scaled_angle_roots(ctx: &mut Ctx<'_>, num: &Expr, q: Symbol) -> Option<Vec<(Value, Condition)>> {
    let mut u = None;
    if !trig_argument(num, q, &mut u) {
        return None;
    }

    let u = u?;
    let ab = coefficients(ctx, &u, q, 1)?;
    let (b, a) = (ab.first().cloned().unwrap_or_else(Expr::zero), ab.get(1).cloned()?);
    if a.is_zero() || ctx.depends_on_state(&a) {
        return None;
    }
    let theta = Symbol::new("angle·");
    let (sin_u, cos_u) = (Expr::sin(u.clone()), Expr::cos(u.clone()));
    let (sin_t, cos_t) = (Expr::sin(Expr::sym(theta)), Expr::cos(Expr::sym(theta)));
    let replace = |e: &Expr| {
        e.map_bottom_up(&mut |x| {
            if x == sin_u {
                sin_t.clone()
            } else if x == cos_u {
                cos_t.clone()
            } else {
                x
            }
        })
    };
    let rhs = ctx.sys.rhs.clone();
    let periodic = rhs.iter().all(|f| {
        let mut v = None;
        trig_argument(f, q, &mut v) && v.is_none_or(|v| v == u) && !replace(f).contains(q)
    });
    let found = trig_roots(ctx, &replace(num), theta, periodic)?;
    let back = |ctx: &mut Ctx<'_>, v: Value| match v {
        Value::Family { at, period } => {
            Value::Family { at: ctx.simplify(&((at - &b) / &a)), period: ctx.simplify(&(period / &a)) }
        }
        Value::Exact(at) => Value::Exact(ctx.simplify(&((at - &b) / &a))),
        other => other,
    };
    Some(found.into_iter().map(|(v, c)| (back(ctx, v), c)).collect())
}

/// `at + n*period`, split by parity into `at + 2 n period'` when the equations are
/// 2π-periodic in the coordinate and the period is π (so that each family has one class).
fn family(ctx: &mut Ctx<'_>, at: Expr, period: Expr, periodic: bool) -> Vec<Value> {
    let two_pi = Expr::int(2) * Expr::pi();
    if periodic && ctx.equivalent(&period, &Expr::pi()) {
        let second = ctx.simplify(&(&at + Expr::pi()));
        return vec![
            Value::Family { at, period: two_pi.clone() },
            Value::Family { at: second, period: two_pi },
        ];
    }
    vec![Value::Family { at, period }]
}

/// Roots of a polynomial in `sin q`, `cos q` (reduced by `cos^2 = 1 - sin^2`, so of the
/// form `A(sin q) + cos q * B(sin q)`), when they have formulas.
fn trig_roots(ctx: &mut Ctx<'_>, num: &Expr, q: Symbol, periodic: bool) -> Option<Vec<(Value, Condition)>> {
    let s_sym = Symbol::new("sin·");
    let c_sym = Symbol::new("cos·");
    let sin_q = Expr::sin(Expr::sym(q));
    let cos_q = Expr::cos(Expr::sym(q));
    let replaced = num.map_bottom_up(&mut |e| {
        if e == sin_q {
            Expr::sym(s_sym)
        } else if e == cos_q {
            Expr::sym(c_sym)
        } else {
            e
        }
    });
    if replaced.contains(q) {
        return None;
    }
    let ab = coefficients(ctx, &replaced, c_sym, 1)?;
    let a = ab.first().cloned().unwrap_or_else(Expr::zero);
    let b = ab.get(1).cloned().unwrap_or_else(Expr::zero);
    let ca = coefficients(ctx, &a, s_sym, 4)?;
    let cb = coefficients(ctx, &b, s_sym, 4)?;
    let low =
        |c: &[Expr]| if c.is_empty() { usize::MAX } else { c.iter().take_while(|x| x.is_zero()).count() };
    let k = low(&ca).min(low(&cb));
    let mut out: Vec<(Value, Condition)> = Vec::new();
    let none = Condition::default();
    let strip = |c: &[Expr]| if c.len() > k { c[k..].to_vec() } else { Vec::new() };
    let (ra, rb) = if k > 0 && k != usize::MAX { (strip(&ca), strip(&cb)) } else { (ca.clone(), cb.clone()) };
    let mut sin_zero = k > 0 && k != usize::MAX;
    let sin_is = |ctx: &mut Ctx<'_>, r: &Expr, cond: Condition, out: &mut Vec<(Value, Condition)>| -> bool {
        let r = ctx.simplify(r);
        if r.is_zero() {
            return true;
        }
        let half_pi = Expr::rational(1, 2) * Expr::pi();
        let two_pi = Expr::int(2) * Expr::pi();
        if r.is_one() || ctx.equivalent(&r, &Expr::int(-1)) {
            let at = if r.is_one() { half_pi } else { -half_pi };
            out.push((Value::Family { at: ctx.simplify(&at), period: two_pi }, cond));
            return false;
        }
        if let Some(c) = existence(ctx, &r, cond) {
            let asin = Expr::call1(Func::Asin, r.clone());
            out.push((Value::Family { at: asin.clone(), period: two_pi.clone() }, c.clone()));
            out.push((Value::Family { at: ctx.simplify(&(Expr::pi() - asin)), period: two_pi }, c));
        }
        false
    };
    let mut families: Vec<(Value, Condition)> = Vec::new();
    if rb.is_empty() {
        if ra.len() > 1 {
            for r in real_roots(ctx, &ra)? {
                sin_zero |= sin_is(ctx, &r.value, r.condition, &mut out);
            }
        }
    } else if ra.is_empty() {
        for v in family(ctx, ctx_half_pi(), Expr::pi(), periodic) {
            families.push((v, none.clone()));
        }
        if rb.len() > 1 {
            for r in real_roots(ctx, &rb)? {
                sin_zero |= sin_is(ctx, &r.value, r.condition, &mut out);
            }
        }
    } else if ra.len() == 1 && rb.len() == 1 {
        let r = ctx.simplify(&-(&ra[0] / &rb[0]));
        let two_pi = Expr::int(2) * Expr::pi();
        if r.is_one() {
            out.push((Value::Family { at: Expr::zero(), period: two_pi }, none.clone()));
        } else if ctx.equivalent(&r, &Expr::int(-1)) {
            out.push((Value::Family { at: Expr::pi(), period: two_pi }, none.clone()));
        } else if let Some(c) = existence(ctx, &r, none.clone()) {
            let acos = Expr::call1(Func::Acos, r.clone());
            out.push((Value::Family { at: acos.clone(), period: two_pi.clone() }, c.clone()));
            out.push((Value::Family { at: ctx.simplify(&-acos), period: two_pi }, c));
        }
    } else {
        return None;
    }
    let mut all = Vec::new();
    if sin_zero {
        for v in family(ctx, Expr::zero(), Expr::pi(), periodic) {
            all.push((v, none.clone()));
        }
    }
    all.extend(families);
    all.extend(out);
    Some(all)
}

fn ctx_half_pi() -> Expr {
    Expr::rational(1, 2) * Expr::pi()
}

/// The condition `1 - r^2 >= 0` for `sin q = r` or `cos q = r` to have roots; `None` when it
/// fails at the values.
fn existence(ctx: &mut Ctx<'_>, r: &Expr, cond: Condition) -> Option<Condition> {
    let e = ctx.normal(&(Expr::one() - Expr::powi(r.clone(), 2)));
    let d = ctx.decide(&e);
    let mut cond = cond;
    match d.sign() {
        Some(Sign::Negative) => return None,
        None => cond.push(Constraint { expr: ctx.simplify(&e), relation: Relation::GreaterOrEqual }),
        Some(_) => ctx.record(&mut cond, &e, d),
    }
    Some(cond)
}

/// The default search range of a coordinate: `[-π, π]` for an angle (a coordinate the
/// equations hold only in `sin`, `cos`), else `[-R, R]` with `R` ten times the largest
/// parameter or initial value (at least 10).
pub(crate) fn default_range(ctx: &Ctx<'_>, q: Symbol) -> (f64, f64) {
    if ctx.sys.rhs.iter().chain(ctx.sys.mass_matrix.iter().flatten().flatten()).all(|f| periodic_in(f, q)) {
        return (-PI, PI);
    }
    let mut r = 1.0f64;
    for v in ctx.values.values() {
        r = r.max(v.abs());
    }
    for (_, e) in &ctx.sys.initial {
        if let Some(v) = ctx.value(e) {
            r = r.max(v.abs());
        }
    }
    (-10.0 * r, 10.0 * r)
}

fn range_of(ctx: &Ctx<'_>, ranges: &Ranges, q: Symbol) -> (f64, f64) {
    ranges.ranges.get(&q).copied().unwrap_or_else(|| default_range(ctx, q))
}

fn dedupe(mut roots: Vec<f64>, angle: bool) -> Vec<f64> {
    if angle {
        // one representative per class modulo 2π, in (-π, π]
        for r in roots.iter_mut() {
            let mut x = *r;
            while x <= -PI + 1e-9 {
                x += 2.0 * PI;
            }
            while x > PI + 1e-9 {
                x -= 2.0 * PI;
            }
            *r = x;
        }
    }
    roots.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::new();
    for r in roots {
        if out.last().is_none_or(|l| (r - l).abs() > 1e-7 * (1.0 + r.abs())) {
            out.push(r);
        }
    }
    out
}

/// Numeric roots of `g(q) = 0` in the range, at the parameter values.
fn numeric_one(
    ctx: &mut Ctx<'_>,
    g: &Expr,
    q: Symbol,
    periodic: bool,
    ranges: &Ranges,
    notes: &mut Vec<String>,
) -> Vec<f64> {
    let (lo, hi) = range_of(ctx, ranges, q);
    let angle = periodic && !ranges.ranges.contains_key(&q);
    notes.push(format!(
        "equilibria in `{q}` found numerically at the parameter values, in [{}, {}]",
        format_number(lo),
        format_number(hi)
    ));
    let f = |x: f64| {
        let mut env = BTreeMap::new();
        env.insert(q, x);
        ctx.value_with(g, &env)
    };
    let n = ranges.samples.max(16);
    let xs: Vec<f64> = (0..=n).map(|i| lo + (hi - lo) * i as f64 / n as f64).collect();
    let ys: Vec<Option<f64>> = xs.iter().map(|x| f(*x)).collect();
    let scale = ys.iter().flatten().fold(0.0f64, |m, y| m.max(y.abs())).max(1e-300);
    let mut roots = Vec::new();
    for i in 0..n {
        let (Some(ya), Some(yb)) = (ys[i], ys[i + 1]) else { continue };
        if ya == 0.0 {
            roots.push(xs[i]);
            continue;
        }
        if ya.signum() != yb.signum() && yb != 0.0 {
            let (mut a, mut b, mut fa) = (xs[i], xs[i + 1], ya);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                let Some(fm) = f(m) else { break };
                if fm == 0.0 || (b - a).abs() < 1e-15 * (1.0 + m.abs()) {
                    a = m;
                    b = m;
                    break;
                }
                if fm.signum() == fa.signum() {
                    a = m;
                    fa = fm;
                } else {
                    b = m;
                }
            }
            let m = 0.5 * (a + b);
            // a sign change across a pole is no root
            if f(m).is_some_and(|v| v.abs() <= 1e-6 * ya.abs().max(yb.abs())) {
                roots.push(m);
            }
        }
        // a touching root: a local minimum of |g| near zero
        if i > 0
            && let Some(y0) = ys[i - 1]
            && ya.abs() < y0.abs()
            && ya.abs() < yb.abs()
            && ya.signum() == yb.signum()
            && ya.signum() == y0.signum()
            && ya.abs() < 1e-3 * scale
        {
            let (mut a, mut b) = (xs[i - 1], xs[i + 1]);
            let phi = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..200 {
                let c = b - phi * (b - a);
                let d = a + phi * (b - a);
                let (Some(fc), Some(fd)) = (f(c), f(d)) else { break };
                if fc.abs() < fd.abs() {
                    b = d;
                } else {
                    a = c;
                }
            }
            let m = 0.5 * (a + b);
            if f(m).is_some_and(|v| v.abs() <= 1e-9 * scale) {
                roots.push(m);
            }
        }
    }
    if let Some(y) = ys[n]
        && y == 0.0
    {
        roots.push(xs[n]);
    }
    dedupe(roots, angle)
}

/// The most coordinates in which equilibria are searched for numerically (Newton from a grid).
pub(crate) const MAX_NUMERIC_COORDINATES: usize = 3;

/// Newton's method from a grid of starts, for at-rest equations in several coordinates.
fn numeric_several(
    ctx: &mut Ctx<'_>,
    assigned: &[(Symbol, Value)],
    gs: &[Expr],
    open: &[Symbol],
    ranges: &Ranges,
    out: &mut Vec<Found>,
    cond: &Condition,
) {
    let m = open.len();
    // a grid of Newton starts in more than three coordinates is too much work for too little
    // (the caller notes that the search was not made)
    if m > MAX_NUMERIC_COORDINATES {
        return;
    }
    let per = match m {
        0 | 1 => 41usize,
        2 => 15,
        3 => 7,
        _ => 4,
    };
    let bounds: Vec<(f64, f64)> = open.iter().map(|q| range_of(ctx, ranges, *q)).collect();
    let jac: Vec<Vec<Expr>> = gs
        .iter()
        .map(|g| open.iter().map(|q| g.diff(*q).unwrap_or_else(|_| Expr::zero())).collect())
        .collect();
    let eval = |x: &[f64], e: &Expr| {
        let env: BTreeMap<Symbol, f64> = open.iter().copied().zip(x.iter().copied()).collect();
        ctx.value_with(e, &env)
    };
    let mut found: Vec<Vec<f64>> = Vec::new();
    // (m <= MAX_NUMERIC_COORDINATES: at most 7^3 starts; checked all the same, never wrapped)
    let power = |d: usize| u32::try_from(d).ok().and_then(|d| per.checked_pow(d)).unwrap_or(usize::MAX);
    let total = power(m);
    for idx in 0..total {
        let mut x: Vec<f64> = (0..m)
            .map(|d| {
                let k = (idx / power(d)) % per;
                let (lo, hi) = bounds[d];
                lo + (hi - lo) * (k as f64 + 0.5) / per as f64
            })
            .collect();
        let mut ok = false;
        for _ in 0..60 {
            let Some(r) = gs.iter().map(|g| eval(&x, g)).collect::<Option<Vec<f64>>>() else { break };
            let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm < 1e-12 {
                ok = true;
                break;
            }
            let Some(j) = jac
                .iter()
                .map(|row| row.iter().map(|e| eval(&x, e)).collect::<Option<Vec<f64>>>())
                .collect::<Option<Vec<_>>>()
            else {
                break;
            };
            let jm = nalgebra::DMatrix::from_fn(gs.len(), m, |a, b| j[a][b]);
            let rv = nalgebra::DVector::from_vec(r);
            let Ok(step) = jm.svd(true, true).solve(&rv, 1e-14) else { break };
            for d in 0..m {
                x[d] -= step[d];
            }
            if step.norm() < 1e-14 * (1.0 + x.iter().map(|v| v.abs()).fold(0.0, f64::max)) {
                ok = gs.iter().all(|g| eval(&x, g).is_some_and(|v| v.abs() < 1e-9));
                break;
            }
        }
        let inside = x.iter().zip(&bounds).all(|(v, (lo, hi))| *v >= *lo - 1e-9 && *v <= *hi + 1e-9);
        if ok
            && inside
            && !found.iter().any(|f| f.iter().zip(&x).all(|(a, b)| (a - b).abs() <= 1e-7 * (1.0 + a.abs())))
        {
            found.push(x);
        }
    }
    found.sort_by(|a, b| {
        a.iter().zip(b).map(|(x, y)| x.total_cmp(y)).find(|o| o.is_ne()).unwrap_or(std::cmp::Ordering::Equal)
    });
    let coords = ctx.sys.coordinates.clone();
    for x in found {
        let mut values = Vec::new();
        for q in &coords {
            let v = if let Some(i) = open.iter().position(|o| o == q) {
                Value::Number(x[i])
            } else {
                assigned.iter().find(|(s, _)| s == q).map(|(_, v)| v.clone()).unwrap_or(Value::Any)
            };
            values.push((*q, v));
        }
        out.push(Found { values, exists_if: cond.clone() });
    }
}
