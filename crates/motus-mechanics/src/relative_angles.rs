//! A linked particle's results written with the angle between two links.
//!
//! The normal form expands `cos(phi1 - phi2)` into `cos(phi1)*cos(phi2) + sin(phi1)*sin(phi2)`
//! and reduces `sin^2 + cos^2 = 1` per angle, which leaves a double pendulum's accelerations
//! three times as long as the textbook's (whose denominator is `m1 + m2*sin(phi1 - phi2)^2`).
//! Written in the angles `phi2` and `D = phi1 - phi2` instead (`phi1 = phi2 + D` substituted,
//! normalised and simplified as usual, then `D` written back as `phi1 - phi2`), the same
//! function comes out in the textbook's terms. Every step is an identity, so the result is
//! the same function; the caller keeps it only when it reads shorter.

use motus_expr::{Expr, Func, Kind, Normalizer, Symbol};
use motus_simplify::{Config, simplify};

use crate::dynamics::Problem;

/// The pairs `(a, b)` of free coordinates of two particles, one measured from the other
/// (`origin`): the candidates for `a = b + D`, `a` the one measured from `b`'s particle (the
/// angle of a link from the one before it, as a chain is drawn). In the order of the
/// particles. (The other direction gives the same form with `sin(b - a)`: not tried.)
pub(crate) fn linked_pairs(problem: &Problem) -> Vec<(Symbol, Symbol)> {
    let mut pairs = Vec::new();
    for p in &problem.particles {
        let Some(origin) = &p.placement.origin else { continue };
        let Some(q) = problem.particles.iter().find(|q| &q.name == origin) else { continue };
        for a in p.placement.free_coordinates() {
            for b in q.placement.free_coordinates() {
                pairs.push((a, b));
            }
        }
    }
    pairs
}

/// The symbol that stands for `a - b` while the result is simplified: a name no model can
/// declare (model names are identifiers without a leading underscore).
fn difference_symbol() -> Symbol {
    Symbol::new("__angle_difference")
}

/// Whether `a` occurs in `e` only as the whole argument of a sine or cosine (and at least
/// once): then `a = b + D` touches only trigonometric kernels, and writing `D` back as
/// `a - b` leaves no `b + (a - b)` behind.
fn only_as_an_angle(e: &Expr, a: Symbol) -> bool {
    let (mut all, mut in_trig) = (0usize, 0usize);
    e.visit(&mut |x| match x.kind() {
        Kind::Sym(s) if *s == a => all += 1,
        Kind::Call(Func::Sin | Func::Cos, args) if args.len() == 1 && args[0].as_sym() == Some(a) => {
            in_trig += 1
        }
        _ => {}
    });
    all > 0 && all == in_trig
}

/// `e` (a solution) written with `D = a - b` for `a`, simplified with `cfg`; `None` when `a`
/// or `b` is not only an angle of `e`.
pub(crate) fn with_difference(
    e: &Expr,
    a: Symbol,
    b: Symbol,
    cfg: &Config,
    nz: &mut Normalizer<'_>,
) -> Option<Expr> {
    if !only_as_an_angle(e, a) || !only_as_an_angle(e, b) {
        return None;
    }
    let d = difference_symbol();
    let shifted = e.subs(a, &(Expr::sym(b) + Expr::sym(d)));
    let simplified = simplify(&nz.normal_expr(&shifted), cfg);
    Some(simplified.subs(d, &(Expr::sym(a) - Expr::sym(b))))
}
