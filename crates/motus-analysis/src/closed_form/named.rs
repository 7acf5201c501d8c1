//! The closed form written as the chapter writes it: the solution in named quantities, and a
//! `where:` list that defines them.
//!
//! - one damped oscillator `x'' + α x' + β x = h(t)`, `β > 0`, with `p = sqrt(β)` (6.84),
//!   `ζ = α/(2p)` (6.85) and, by the sign of `ζ² - 1` (the discriminant of (6.86c)):
//!   `x = exp(-ζ p t) (A cos(p_d t) + B sin(p_d t))`, `p_d = p sqrt(1 - ζ²)` ((6.86e), (6.86f));
//!   `x = (A + B t) exp(-p t)` (6.86n); `x = exp(-ζ p t) (A exp(q t) + B exp(-q t))`,
//!   `q = p sqrt(ζ² - 1)` ((6.86k), (6.86l)); undamped (`α = 0`): `A cos(p t) + B sin(p t)`
//!   (6.92a). A sinusoidal forcing `Q sin(Ω t)` adds the steady state `H sin(Ω t - λ)` (6.95a)
//!   (`H cos(Ω t - λ)` for `Q cos(Ω t)`), `H` of (6.90d), `λ` of (6.95b); undamped,
//!   `H = Q/(p² - Ω²)` (6.92b) and no lag. `A`, `B` follow from the initial values.
//! - Foucault's small oscillations `x'' = 2 ω y' - p² x`, `y'' = -2 ω x' - p² y` (6.113e), with
//!   `ω = Ω sin λ` and `p` (6.113f), `ω* = sqrt(ω² + p²)` (6.113j), printed `omega_s`: in
//!   `ξ = x + i y`, `ξ = e^(-i ω t) (ξ0 cos(ω* t) + (ξ0' + i ω ξ0)/ω* sin(ω* t))`, (6.113i).
//!
//! A name motus introduces that the model already uses (a parameter `p`, `lambda`, …) gets
//! the first free suffix: `p_1`, `p_2`, …. The named form is reported only when, with the
//! definitions substituted, it is the closed form (normal form, or numerically at several
//! times).

use std::collections::BTreeSet;

use motus_expr::{Expr, Func, Kind, Symbol};

use super::vanishes;
use crate::linear::{Linear, linear_part};
use crate::sign::Sign;
use crate::system::Ctx;

/// A quantity of the `where:` list.
#[derive(Clone, Debug)]
pub struct Definition {
    pub name: Symbol,
    /// An expression of the parameters, the initial values and the names defined before it.
    pub value: Expr,
    /// What it is, with the chapter's equation.
    pub about: &'static str,
}

/// A closed form in named quantities.
#[derive(Clone, Debug)]
pub struct Named {
    /// Each coordinate's solution as printed (motus's text syntax, `parse` reads it back).
    pub solutions: Vec<(Symbol, String)>,
    /// The names, in order of definition.
    pub definitions: Vec<Definition>,
}

impl Named {
    /// The solutions with every definition substituted: expressions of `t`, the parameters
    /// and the initial values.
    pub fn expanded(&self) -> Vec<(Symbol, Expr)> {
        self.solutions
            .iter()
            .map(|(q, text)| {
                let mut e = motus_expr::parse(text).unwrap_or_else(|_| Expr::undefined());
                for d in self.definitions.iter().rev() {
                    e = e.subs(d.name, &d.value);
                }
                (*q, e)
            })
            .collect()
    }
}

/// Fresh names, none of which the model uses (nor each other).
pub(crate) struct Names {
    taken: BTreeSet<String>,
    definitions: Vec<Definition>,
}

impl Names {
    pub(crate) fn new(ctx: &Ctx<'_>) -> Names {
        let sys = ctx.sys;
        let mut taken = BTreeSet::new();
        let mut add = |s: Symbol| {
            taken.insert(s.base().name().to_owned());
        };
        add(sys.time);
        sys.coordinates.iter().for_each(|q| add(*q));
        sys.parameters.iter().for_each(|(p, _)| add(*p));
        for e in sys.rhs.iter().chain(sys.initial.iter().map(|(_, e)| e)) {
            e.symbols().into_iter().for_each(&mut add);
        }
        Names { taken, definitions: Vec::new() }
    }

    /// `base`, or `base_1`, `base_2`, … : the first that is free; it is taken then.
    pub(crate) fn fresh(&mut self, base: &str) -> String {
        let mut name = base.to_owned();
        let mut n = 0;
        while self.taken.contains(&name) {
            n += 1;
            name = format!("{base}_{n}");
        }
        self.taken.insert(name.clone());
        name
    }

    /// Define a new name like `base`, with its value.
    fn define(&mut self, base: &str, value: Expr, about: &'static str) -> Symbol {
        let s = Symbol::new(&self.fresh(base));
        self.definitions.push(Definition { name: s, value, about });
        s
    }
}

/// `c*rest` as text: nothing for a zero `c`, `rest` for 1, `-…` for a negative `c`,
/// parentheses round a coefficient other than a name or a number.
fn term(ctx: &mut Ctx<'_>, c: &Expr, rest: &str) -> Option<String> {
    if ctx.is_zero(c) {
        return None;
    }
    let negated = ctx.normal(&-c);
    if c.to_string().starts_with('-') && !negated.to_string().starts_with('-') {
        return positive_term(ctx, &negated, rest).map(|t| format!("-{t}"));
    }
    positive_term(ctx, c, rest)
}

fn positive_term(ctx: &mut Ctx<'_>, c: &Expr, rest: &str) -> Option<String> {
    if ctx.is_zero(&(c - Expr::one())) {
        return Some(rest.to_owned());
    }
    if ctx.is_zero(&(c + Expr::one())) {
        return Some(format!("-{rest}"));
    }
    // a coefficient other than a name or a number in parentheses: `(omega/omega_s)*sin(…)`
    Some(match c.kind() {
        Kind::Sym(_) | Kind::Num(_) => format!("{c}*{rest}"),
        _ => format!("({c})*{rest}"),
    })
}

fn join(terms: Vec<String>) -> String {
    if terms.is_empty() {
        return "0".to_owned();
    }
    terms.join(" + ").replace("+ -", "- ")
}

/// `e` as an operand of a product in text.
fn factor_text(e: &Expr) -> String {
    match e.kind() {
        Kind::Add(_) => format!("({e})"),
        _ => e.to_string(),
    }
}

/// The named form of the closed form `solutions` of `sys`, when it is one of the module's.
pub(super) fn named(ctx: &mut Ctx<'_>, solutions: &[(Symbol, Expr)]) -> Option<Named> {
    let sys = ctx.sys;
    let lin = linear_part(ctx, &sys.rhs, &sys.coordinates).ok()??;
    let named = match sys.coordinates.len() {
        1 => oscillator(ctx, &lin)?,
        2 => foucault(ctx, &lin)?,
        _ => return None,
    };
    // the check: the named form, definitions substituted, is the closed form
    for ((q, e), (q2, want)) in named.expanded().iter().zip(solutions) {
        if q != q2 || e.contains_undefined() {
            return None;
        }
        let scale = Expr::powi(want.clone(), 2) + Expr::one();
        if !vanishes(ctx, &(e - want), &scale) {
            return None;
        }
    }
    Some(named)
}

/// The forcing `Q_s sin(Ω t) + Q_c cos(Ω t) + K`: `(Ω, Q_s, Q_c, K)`, `Ω` `None` without a
/// sinusoid; `None` for any other forcing.
fn sinusoid(ctx: &mut Ctx<'_>, h: &Expr) -> Option<(Option<Expr>, Expr, Expr, Expr)> {
    let t = ctx.sys.time;
    let h = ctx.normal(h);
    if !h.contains(t) {
        return Some((None, Expr::zero(), Expr::zero(), h));
    }
    let clusters = super::forcing_clusters(ctx, &h, t)?;
    let trig: Vec<_> = clusters.iter().filter(|c| c.shape == super::Shape::Trig).collect();
    if trig.len() != 1 || !trig[0].a.is_zero() || trig[0].mult != 1 {
        return None;
    }
    let omega = ctx.simplify(&trig[0].b);
    let at0 = |e: &Expr| e.subs(t, &Expr::zero());
    let h1 = h.diff(t).ok()?;
    let h2 = h1.diff(t).ok()?;
    let qc = ctx.simplify(&(-at0(&h2) / Expr::powi(omega.clone(), 2)));
    let qs = ctx.simplify(&(at0(&h1) / &omega));
    let k0 = ctx.simplify(&(at0(&h) - &qc));
    let wt = Expr::mul(vec![omega.clone(), Expr::sym(t)]);
    let rebuilt = &qs * Expr::sin(wt.clone()) + &qc * Expr::cos(wt) + &k0;
    ctx.equivalent(&rebuilt, &h).then_some((Some(omega), qs, qc, k0))
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Damping {
    None,
    Light,
    Critical,
    Heavy,
}

fn oscillator(ctx: &mut Ctx<'_>, lin: &Linear) -> Option<Named> {
    let sys = ctx.sys;
    let (x, t) = (sys.coordinates[0], sys.time);
    let alpha = ctx.normal(&-&lin.p[0][0]);
    let beta = ctx.normal(&-&lin.k[0][0]);
    if ctx.decide(&beta).sign() != Some(Sign::Positive) {
        return None;
    }
    let damping = if ctx.is_zero(&alpha) {
        Damping::None
    } else {
        match ctx.decide(&(Expr::powi(alpha.clone(), 2) - Expr::int(4) * &beta)).sign()? {
            Sign::Negative => Damping::Light,
            Sign::Zero => Damping::Critical,
            Sign::Positive => Damping::Heavy,
        }
    };
    let (omega, qs, qc, k0) = sinusoid(ctx, &lin.h[0])?;
    let mut names = Names::new(ctx);
    let p_value = ctx.simplify(&Expr::sqrt(beta.clone()));
    let p = Expr::sym(names.define("p", p_value, "natural circular frequency, (6.84)"));
    let zeta = if damping == Damping::None {
        Expr::zero()
    } else {
        let z = ctx.simplify(&(&alpha / (Expr::int(2) * &p)));
        Expr::sym(names.define("zeta", z, "viscous damping ratio, (6.85)"))
    };
    let frequency = match damping {
        Damping::Light => {
            let pd = &p * Expr::sqrt(Expr::one() - Expr::powi(zeta.clone(), 2));
            Some(Expr::sym(names.define("p_d", pd, "damped circular frequency, (6.86e)")))
        }
        Damping::Heavy => {
            let q = &p * Expr::sqrt(Expr::powi(zeta.clone(), 2) - Expr::one());
            Some(Expr::sym(names.define("q", q, "(6.86k)")))
        }
        Damping::None | Damping::Critical => None,
    };
    // the steady state x_p, as text
    let mut steady = Vec::new();
    if let Some(w) = &omega {
        let wt = format!("{}*{t}", factor_text(w));
        let w2 = Expr::powi(w.clone(), 2);
        let p2 = Expr::powi(p.clone(), 2);
        if ctx.is_zero(&(&beta - &w2)) {
            return None; // resonance: the secular terms have no name here
        }
        let (amp, shape, mixed) = if ctx.is_zero(&qc) {
            (qs.clone(), "sin", false)
        } else if ctx.is_zero(&qs) {
            (qc.clone(), "cos", false)
        } else {
            (ctx.simplify(&Expr::sqrt(Expr::powi(qs.clone(), 2) + Expr::powi(qc.clone(), 2))), "cos", true)
        };
        let mut lags = Vec::new();
        let h = if damping == Damping::None {
            names.define("H", &amp / (&p2 - &w2), "steady-state amplitude, (6.92b)")
        } else {
            let two_zpw = Expr::int(2) * &zeta * &p * w;
            let modulus = Expr::sqrt(Expr::powi(&p2 - &w2, 2) + Expr::powi(two_zpw.clone(), 2));
            let h = names.define("H", &amp / modulus, "steady-state amplitude, (6.90d)");
            let lag = Expr::call(Func::Atan2, vec![two_zpw, &p2 - &w2]);
            lags.push(names.define("lambda", lag, "phase lag of the steady state, (6.95b)"));
            h
        };
        if mixed {
            let phase = Expr::call(Func::Atan2, vec![qs.clone(), qc.clone()]);
            lags.push(names.define("phi", phase, "phase of the forcing, Q*cos(Omega*t - phi)"));
        }
        let lags: String = lags.iter().map(|l| format!(" - {l}")).collect();
        steady.push(format!("{h}*{shape}({wt}{lags})"));
    }
    if !ctx.is_zero(&k0) {
        let offset = ctx.simplify(&(&k0 / &beta));
        steady.push(factor_text(&offset));
    }
    // the free motion: its frequency, then A and B from the initial values less x_p's
    let xp = motus_expr::parse(&join(steady.clone())).ok()?;
    let x0 = ctx.simplify(&(sys.initial_value(x) - xp.subs(t, &Expr::zero())));
    let v0 = ctx.simplify(&(sys.initial_value(x.derivative()) - xp.diff(t).ok()?.subs(t, &Expr::zero())));
    let constant = |ctx: &mut Ctx<'_>, names: &mut Names, base: &str, value: Expr| {
        let value = ctx.simplify(&value);
        (!ctx.is_zero(&value))
            .then(|| Expr::sym(names.define(base, value, "integration constant, from the initial values")))
    };
    let zp = &zeta * &p;
    let (a, b) = match (damping, &frequency) {
        (Damping::Heavy, Some(q)) => {
            let d = (&v0 + &zp * &x0) / q;
            let a = constant(ctx, &mut names, "A", (&x0 + &d) / Expr::int(2));
            let b = constant(ctx, &mut names, "B", (&x0 - &d) / Expr::int(2));
            (a, b)
        }
        _ => {
            let a = constant(ctx, &mut names, "A", x0.clone());
            let a_or_0 = a.clone().unwrap_or_else(Expr::zero);
            let b_value = match (damping, &frequency) {
                (Damping::Light, Some(pd)) => (&v0 + &zp * &a_or_0) / pd,
                (Damping::Critical, _) => &v0 + &p * &a_or_0,
                _ => &v0 / &p,
            };
            (a, constant(ctx, &mut names, "B", b_value))
        }
    };
    let with = |c: &Option<Expr>, f: String| c.as_ref().map(|c| format!("{c}*{f}"));
    let decay = format!("exp(-{zeta}*{p}*{t})");
    let free = match (damping, &frequency) {
        (Damping::None, _) => join(
            [with(&a, format!("cos({p}*{t})")), with(&b, format!("sin({p}*{t})"))]
                .into_iter()
                .flatten()
                .collect(),
        ),
        (Damping::Critical, _) => {
            let inner: Vec<String> = [a.as_ref().map(ToString::to_string), with(&b, t.to_string())]
                .into_iter()
                .flatten()
                .collect();
            format!("({})*exp(-{p}*{t})", join(inner))
        }
        (Damping::Light, Some(f)) => format!(
            "{decay}*({})",
            join(
                [with(&a, format!("cos({f}*{t})")), with(&b, format!("sin({f}*{t})"))]
                    .into_iter()
                    .flatten()
                    .collect()
            )
        ),
        (Damping::Heavy, Some(f)) => format!(
            "{decay}*({})",
            join(
                [with(&a, format!("exp({f}*{t})")), with(&b, format!("exp(-{f}*{t})"))]
                    .into_iter()
                    .flatten()
                    .collect()
            )
        ),
        _ => return None,
    };
    let mut all = Vec::new();
    if a.is_some() || b.is_some() {
        all.push(free);
    }
    all.extend(steady);
    if all.is_empty() {
        return None; // at rest for ever: nothing to name
    }
    Some(Named { solutions: vec![(x, join(all))], definitions: names.definitions })
}

/// `x'' = 2 ω y' - p² x`, `y'' = -2 ω x' - p² y` (6.113e).
fn foucault(ctx: &mut Ctx<'_>, lin: &Linear) -> Option<Named> {
    let sys = ctx.sys;
    let (x, y, t) = (sys.coordinates[0], sys.coordinates[1], sys.time);
    let zero = |ctx: &mut Ctx<'_>, e: &Expr| ctx.is_zero(e);
    let shape_ok = zero(ctx, &lin.h[0])
        && zero(ctx, &lin.h[1])
        && zero(ctx, &lin.p[0][0])
        && zero(ctx, &lin.p[1][1])
        && zero(ctx, &(&lin.p[0][1] + &lin.p[1][0]))
        && zero(ctx, &lin.k[0][1])
        && zero(ctx, &lin.k[1][0])
        && zero(ctx, &(&lin.k[0][0] - &lin.k[1][1]))
        && !zero(ctx, &lin.p[0][1]);
    if !shape_ok {
        return None;
    }
    let p2 = ctx.normal(&-&lin.k[0][0]);
    if ctx.decide(&p2).sign() != Some(Sign::Positive) {
        return None;
    }
    let mut names = Names::new(ctx);
    let p_value = ctx.simplify(&Expr::sqrt(p2));
    let p = Expr::sym(names.define("p", p_value, "circular frequency of the pendulum, (6.113f)"));
    let w_value = ctx.simplify(&(&lin.p[0][1] / Expr::int(2)));
    let w = Expr::sym(names.define(
        "omega",
        w_value,
        "rate of the Earth's rotation about the vertical, (6.113f)",
    ));
    let ws = Expr::sym(names.define(
        "omega_s",
        Expr::sqrt(Expr::powi(w.clone(), 2) + Expr::powi(p, 2)),
        "omega*, (6.113j)",
    ));
    let init = |s: Symbol| sys.initial_value(s);
    let (x0, y0) = (init(x), init(y));
    let bx = ctx.simplify(&((init(x.derivative()) - &w * &y0) / &ws));
    let by = ctx.simplify(&((init(y.derivative()) + &w * &x0) / &ws));
    let (cw, sw) = (format!("cos({w}*{t})"), format!("sin({w}*{t})"));
    let (cs, ss) = (format!("cos({ws}*{t})"), format!("sin({ws}*{t})"));
    let pair = |a: &str, b: &str| format!("{a}*{b}");
    let xt = [
        term(ctx, &x0, &pair(&cw, &cs)),
        term(ctx, &bx, &pair(&cw, &ss)),
        term(ctx, &y0, &pair(&sw, &cs)),
        term(ctx, &by, &pair(&sw, &ss)),
    ];
    let yt = [
        term(ctx, &y0, &pair(&cw, &cs)),
        term(ctx, &by, &pair(&cw, &ss)),
        term(ctx, &(-&x0), &pair(&sw, &cs)),
        term(ctx, &(-&bx), &pair(&sw, &ss)),
    ];
    let text = |terms: [Option<String>; 4]| join(terms.into_iter().flatten().collect());
    Some(Named { solutions: vec![(x, text(xt)), (y, text(yt))], definitions: names.definitions })
}
