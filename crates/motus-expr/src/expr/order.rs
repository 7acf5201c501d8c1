//! The structural total order of expressions and the orders of factors and terms.

use super::*;

/// Rank of a node's shape in the total order.
pub(super) fn rank(e: &Expr) -> u8 {
    match e.kind() {
        Kind::Num(_) => 0,
        Kind::Pi => 1,
        Kind::Sym(_) => 2,
        Kind::Pow(..) => 3,
        Kind::Mul(_) => 4,
        Kind::Add(_) => 5,
        Kind::Call(..) => 6,
        Kind::Undefined => 7,
    }
}

pub(super) fn cmp_slices(a: &[Expr], b: &[Expr]) -> Ordering {
    for (x, y) in a.iter().zip(b) {
        match x.cmp(y) {
            Ordering::Equal => {}
            o => return o,
        }
    }
    a.len().cmp(&b.len())
}

/// The structural total order: deterministic, independent of creation order.
impl Ord for Expr {
    #[inline]
    fn cmp(&self, other: &Expr) -> Ordering {
        // the same node (most comparisons of monomials meet the same kernels): inlined
        if self.ptr_eq(other) { Ordering::Equal } else { structural_cmp(self, other) }
    }
}
/// [`Expr::cmp`] of two different nodes.
pub(super) fn structural_cmp(a: &Expr, b: &Expr) -> Ordering {
    match rank(a).cmp(&rank(b)) {
        Ordering::Equal => {}
        o => return o,
    }
    match (a.kind(), b.kind()) {
        (Kind::Num(a), Kind::Num(b)) => a.cmp(b),
        (Kind::Pi, Kind::Pi) | (Kind::Undefined, Kind::Undefined) => Ordering::Equal,
        (Kind::Sym(a), Kind::Sym(b)) => a.cmp(b),
        (Kind::Pow(b1, e1), Kind::Pow(b2, e2)) => b1.cmp(b2).then_with(|| e1.cmp(e2)),
        (Kind::Add(a), Kind::Add(b)) | (Kind::Mul(a), Kind::Mul(b)) => cmp_slices(a, b),
        (Kind::Call(f, a), Kind::Call(g, b)) => f.cmp(g).then_with(|| cmp_slices(a, b)),
        _ => unreachable!("equal ranks have equal shapes"),
    }
}

impl PartialOrd for Expr {
    fn partial_cmp(&self, other: &Expr) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Base and exponent of a factor, for ordering `x` next to `x^2`.
pub(super) fn base_exp(e: &Expr) -> (&Expr, Option<&Expr>) {
    match e.kind() {
        Kind::Pow(b, x) => (b, Some(x)),
        _ => (e, None),
    }
}

/// Class of a factor in a product, so that products read as engineers write them:
/// the constant, then parameters and coordinates, then rates, then everything else
/// (`2*r*phi'*theta'*cos(theta)`).
pub(super) fn factor_class(base: &Expr) -> u8 {
    match base.kind() {
        Kind::Num(_) => 0,
        Kind::Pi => 1,
        Kind::Sym(s) if s.order() == 0 => 1,
        Kind::Sym(_) => 2,
        _ => 3,
    }
}

/// Order of factors in a product: by class, then by base, then by exponent.
pub(super) fn factor_order(a: &Expr, b: &Expr) -> Ordering {
    let (ba, ea) = base_exp(a);
    let (bb, eb) = base_exp(b);
    factor_class(ba).cmp(&factor_class(bb)).then_with(|| ba.cmp(bb)).then_with(|| ea.cmp(&eb))
}

/// A term without its numeric coefficient, as a slice of factors.
pub(super) fn term_factors(e: &Expr) -> (&[Expr], Option<&BigRational>) {
    match e.kind() {
        Kind::Mul(fs) => match fs[0].as_num() {
            Some(c) => (&fs[1..], Some(c)),
            None => (fs, None),
        },
        _ => (std::slice::from_ref(e), None),
    }
}

/// Order of terms in a sum: by the term without its coefficient, constants last, so
/// `x - 2*y + 3`. Compares without building the coefficient-free terms.
pub(super) fn term_order(a: &Expr, b: &Expr) -> Ordering {
    match (a.as_num().is_some(), b.as_num().is_some()) {
        (true, false) => return Ordering::Greater,
        (false, true) => return Ordering::Less,
        (true, true) => return a.cmp(b),
        _ => {}
    }
    let (fa, ca) = term_factors(a);
    let (fb, cb) = term_factors(b);
    let rest = if fa.len() == 1 && fb.len() == 1 {
        fa[0].cmp(&fb[0])
    } else if fa.len() == 1 {
        // a single factor against a product: compare as the product it would be
        rank(&fa[0]).cmp(&4).then_with(|| cmp_slices(fa, fb))
    } else if fb.len() == 1 {
        4.cmp(&rank(&fb[0])).then_with(|| cmp_slices(fa, fb))
    } else {
        cmp_slices(fa, fb)
    };
    rest.then_with(|| ca.cmp(&cb))
}
