//! The projection's values written kernel by kernel, so that the simplifier sees small pieces.
//!
//! An n-link pendulum's `f_j` and `T_j` are sums over the other links `k` of
//! `S_max(j,k) l_j l_k sin(phi_k - phi_j) phi_k'^2` (and `phi_k''` terms), `S_k = m_k + … + m_n`:
//! `O(n^2)` terms once expanded, which the factoring pass took as one polynomial (its cost grows
//! faster than its number of terms: most of a 16-link derivation). Each link's terms are one
//! group here (the terms naming the same set of other links: their angles, rates or
//! accelerations), written against the row's link and simplified alone; the groups' common
//! factors (`l_j`) are then taken out of their sum. Only above [`WHOLE_MAX_TERMS`] terms: a
//! smaller value (the double and triple pendulum's) is simplified whole as before, where the
//! factoring may also join two groups (`(m2 + m3)*(l1*phi1'^2*sin(phi1 - phi2) - g*sin(phi2))`).
//!
//! `M`'s entries are small (`S_max(j,k) l_j l_k cos(phi_j - phi_k)`): written against one of
//! their angles and factored, they are one product, for which the e-graph's presentation has
//! nothing left to do; it runs only when the factored form is still a sum
//! ([`matrix_entry`]). Every step is an identity, so each value is the same function.

use std::collections::HashMap;

use motus_expr::{Expr, Func, Kind, Normalizer, Symbol};

use crate::relative_angles::written_relative_to;

/// Up to this many terms (of the normal form), a value of `f` or a reaction is simplified
/// whole; above, kernel by kernel. The triple pendulum's largest (`T1`) has 18; the 4-link
/// pendulum's `T1` has 32.
pub(super) const WHOLE_MAX_TERMS: usize = 24;

/// The other links a term moves with: the free coordinates (but `reference`) whose value, rate
/// or acceleration it names, sorted.
fn links_of(term: &Expr, free: &[Symbol], reference: Option<Symbol>) -> Vec<Symbol> {
    let mut links: Vec<Symbol> = term
        .symbols()
        .into_iter()
        .map(Symbol::base)
        .filter(|s| free.contains(s) && Some(*s) != reference)
        .collect();
    links.sort_unstable();
    links.dedup();
    links
}

/// `e` (a normal form), each group of its terms naming the same other links written with
/// `write` (see the module's comment), the groups' common factors taken out; `e` written whole
/// when it has at most [`WHOLE_MAX_TERMS`] terms, is not a sum, or is one group.
pub(super) fn written_by_kernel(
    e: &Expr,
    free: &[Symbol],
    reference: Option<Symbol>,
    write: &mut dyn FnMut(&Expr) -> Expr,
) -> Expr {
    let Kind::Add(terms) = e.kind() else { return write(e) };
    if terms.len() <= WHOLE_MAX_TERMS {
        return write(e);
    }
    // groups in the order of their first term (deterministic: the sum's terms are sorted)
    let mut groups: Vec<(Vec<Symbol>, Vec<Expr>)> = Vec::new();
    let mut index: HashMap<Vec<Symbol>, usize> = HashMap::new();
    for t in terms.iter() {
        let key = links_of(t, free, reference);
        match index.get(&key) {
            Some(&i) => groups[i].1.push(t.clone()),
            None => {
                index.insert(key.clone(), groups.len());
                groups.push((key, vec![t.clone()]));
            }
        }
    }
    if groups.len() == 1 {
        return write(e);
    }
    let pieces: Vec<Expr> = groups.into_iter().map(|(_, ts)| write(&Expr::add(ts))).collect();
    common_factors_out(pieces)
}

/// A factor as `(base, exponent)`: `x^3` is `(x, 3)`; any other factor is itself to the 1.
fn as_power(f: &Expr) -> (Expr, i64) {
    if let Kind::Pow(b, e) = f.kind()
        && let Some(n) = e.as_num()
        && n.is_integer()
        && let Ok(k) = i64::try_from(n.to_integer())
        && k > 0
    {
        return (b.clone(), k);
    }
    (f.clone(), 1)
}

/// The factors of `e` but its numeric coefficient, as powers.
fn factors_of(e: &Expr) -> Vec<(Expr, i64)> {
    match e.kind() {
        Kind::Mul(fs) => fs.iter().filter(|f| f.as_num().is_none()).map(as_power).collect(),
        Kind::Num(_) => Vec::new(),
        _ => vec![as_power(e)],
    }
}

/// `sum pieces`, with the factors every piece has taken out (`l1*a + l1*b` is `l1*(a + b)`):
/// only whole factors of each piece's product are taken, so nothing is divided that could
/// vanish, and the result is the same function.
pub(super) fn common_factors_out(pieces: Vec<Expr>) -> Expr {
    let mut common = factors_of(&pieces[0]);
    for p in &pieces[1..] {
        let fs = factors_of(p);
        common = common
            .into_iter()
            .filter_map(|(b, n)| fs.iter().find(|(c, _)| *c == b).map(|(_, m)| (b, n.min(*m))))
            .collect();
        if common.is_empty() {
            return Expr::add(pieces);
        }
    }
    let residual = |p: &Expr| {
        let (coefficient, _) = p.split_coefficient();
        let mut rest = vec![Expr::num(coefficient)];
        for (b, n) in factors_of(p) {
            let taken = common.iter().find(|(c, _)| *c == b).map_or(0, |(_, k)| *k);
            rest.push(Expr::powi(b, n - taken));
        }
        Expr::mul(rest)
    };
    let sum = Expr::add(pieces.iter().map(residual).collect());
    let mut product: Vec<Expr> = common.into_iter().map(|(b, n)| Expr::powi(b, n)).collect();
    product.push(sum);
    Expr::mul(product)
}

/// Whether `e` is a product of a number, symbols, their positive integer powers and the sines
/// and cosines of symbols (`-l1*l2*phi2'^2*sin(phi2 - phi1)` with the difference a symbol):
/// no sum, no quotient, nothing the factoring could take out or join.
fn is_flat_monomial(e: &Expr) -> bool {
    let atom = |f: &Expr| match f.kind() {
        Kind::Num(_) | Kind::Sym(_) => true,
        Kind::Pow(b, k) => {
            matches!(b.kind(), Kind::Sym(_))
                && k.as_num().is_some_and(|k| k.is_integer() && k.numer() > &0.into())
        }
        Kind::Call(Func::Sin | Func::Cos, args) => args.len() == 1 && matches!(args[0].kind(), Kind::Sym(_)),
        _ => false,
    };
    match e.kind() {
        Kind::Mul(fs) => fs.iter().all(atom),
        _ => atom(e),
    }
}

/// `e` (a normal form) factored, or by the whole simplifier when the factored form is still a
/// sum (a small piece of `M` or `f`: most are one or two terms, and the factoring alone writes
/// those). A flat monomial is its own factored form (checked against the factoring in debug
/// builds): most pieces of the n-link pendulum, for which the factoring pass cost as much as
/// the rest of the piece.
pub(super) fn factored_or_simplified(
    nz: &mut Normalizer<'_>,
    e: &Expr,
    factored: &dyn Fn(&mut Normalizer<'_>, &Expr) -> Expr,
    simplified: &dyn Fn(&mut Normalizer<'_>, &Expr) -> Expr,
) -> Expr {
    if is_flat_monomial(e) {
        debug_assert_eq!(factored(nz, e), *e, "a flat monomial is its own factored form");
        return e.clone();
    }
    let f = factored(nz, e);
    if matches!(f.kind(), Kind::Add(_)) { simplified(nz, e) } else { f }
}

/// An entry of `M` (a normal form): written against the angle of `angles` with the last name
/// when it names two or more (`cos(phi1 - phi3)`, `cos(phi10 - phi3)`: the difference that
/// prints first, as the e-graph chose it), then `factored`; the full `simplified` only when
/// the factored form is still a sum.
pub(super) fn matrix_entry(
    nz: &mut Normalizer<'_>,
    e: &Expr,
    angles: &[Symbol],
    factored: &dyn Fn(&mut Normalizer<'_>, &Expr) -> Expr,
    simplified: &dyn Fn(&mut Normalizer<'_>, &Expr) -> Expr,
) -> Expr {
    let write = |nz: &mut Normalizer<'_>, x: &Expr| factored_or_simplified(nz, x, factored, simplified);
    let symbols = e.symbols();
    let named: Vec<Symbol> = angles.iter().copied().filter(|a| symbols.binary_search(a).is_ok()).collect();
    match named.iter().max_by(|a, b| a.name().cmp(b.name())) {
        Some(reference) if named.len() >= 2 => written_relative_to(nz, e, *reference, angles, &write),
        _ => write(nz, e),
    }
}
