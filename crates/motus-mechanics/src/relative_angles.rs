//! A linked particle's results written with the angle between two links.
//!
//! The normal form expands `cos(phi1 - phi2)` into `cos(phi1)*cos(phi2) + sin(phi1)*sin(phi2)`
//! and reduces `sin^2 + cos^2 = 1` per angle, which leaves a double pendulum's accelerations
//! three times as long as the textbook's (whose denominator is `m1 + m2*sin(phi1 - phi2)^2`).
//! Written in the angles `phi2` and `D = phi1 - phi2` instead (`phi1 = phi2 + D` substituted,
//! normalised and simplified as usual, then `D` written back as `phi1 - phi2`), the same
//! function comes out in the textbook's terms. Every step is an identity, so the result is
//! the same function; the caller keeps it only when it reads shorter. The mass-matrix form's
//! `f` and reactions are written the same way, each against its row's link
//! ([`written_relative_to`], the one function for both).

use motus_expr::{Expr, Func, Kind, Normalizer, Symbol};
use motus_simplify::{Config, simplify_with};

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

/// Whether `e` is linear in `a`: a sum of terms each free of `a` or a product of one factor
/// linear in `a` with factors free of it.
fn linear_in(e: &Expr, a: Symbol) -> bool {
    if !e.contains(a) {
        return true;
    }
    match e.kind() {
        Kind::Sym(_) => true,
        Kind::Add(ts) => ts.iter().all(|t| linear_in(t, a)),
        Kind::Mul(fs) => {
            let with: Vec<&Expr> = fs.iter().filter(|f| f.contains(a)).collect();
            with.len() == 1 && linear_in(with[0], a)
        }
        _ => false,
    }
}

/// The symbol that stands for `angle - reference` while a value is simplified: a name no model
/// can declare (model names are identifiers), printed as the difference it stands for.
pub(crate) fn difference_symbol(angle: Symbol, reference: Symbol) -> Symbol {
    Symbol::new(&format!("({} - {})", angle.name(), reference.name()))
}

/// `e` written with each angle of `angles` that occurs in it (but `reference`) relative to
/// `reference`: `phi_k = D_k + reference` is substituted, the result normalised and simplified
/// (`simplify`, with `nz`: its memo holds the normal form it is given), then `D_k` written back
/// as `phi_k - reference`. A projection on a link's basis
/// depends on the other links through `phi_k - reference` alone (the n-link pendulum's `f_j` and
/// `T_j` are sums of `sin(phi_k - phi_j)`, `cos(phi_k - phi_j)` terms, each two products once
/// expanded), and a double pendulum's explicit solution is the textbook's in `phi1 - phi2`.
/// Every step is an identity, so the result is the same function as `e`. When no such angle
/// occurs, `e` simplified as it is.
pub(crate) fn written_relative_to(
    nz: &mut Normalizer<'_>,
    e: &Expr,
    reference: Symbol,
    angles: &[Symbol],
    simplify: &dyn Fn(&mut Normalizer<'_>, &Expr) -> Expr,
) -> Expr {
    let symbols = e.symbols();
    let relative: Vec<(Symbol, Symbol)> = angles
        .iter()
        .filter(|a| **a != reference && symbols.binary_search(a).is_ok())
        .map(|a| (*a, difference_symbol(*a, reference)))
        .collect();
    if relative.is_empty() {
        return simplify(nz, e);
    }
    let phi = Expr::sym(reference);
    // inside the sines and cosines only (of arguments linear in the angle): elsewhere (a
    // twisting force `phi2 + phi2^2/2`) `D + reference` would be expanded and written back as
    // `reference^2 + 2*reference*(phi2 - reference) + …`, the same function, unreadable, and
    // no longer visibly periodic in `reference`. `D` is a symbol of its own meanwhile: every
    // identity used holds for all `D`, so writing `D = phi - reference` back keeps the function.
    let shifted = e.map_bottom_up(&mut |x| match x.kind() {
        Kind::Call(f @ (Func::Sin | Func::Cos), args) if args.len() == 1 => {
            let arg = relative.iter().fold(args[0].clone(), |arg, (a, d)| {
                if linear_in(&arg, *a) { arg.subs(*a, &(Expr::sym(*d) + phi.clone())) } else { arg }
            });
            Expr::call1(*f, arg)
        }
        _ => x,
    });
    let shifted = nz.normal_expr(&shifted);
    let simplified = simplify(nz, &shifted);
    relative.iter().fold(simplified, |e, (a, d)| e.subs(*d, &(Expr::sym(*a) - phi.clone())))
}

/// `e` (a solution) written with `D = a - b` for `a` ([`written_relative_to`] with reference
/// `b`), simplified with `cfg`; `None` when `a` or `b` is not only an angle of `e`.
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
    Some(written_relative_to(nz, e, b, &[a], &|nz, x| simplify_with(nz, x, cfg)))
}
