//! Vectors on bases turned about one common axis, and their dot products written directly
//! against a link's angle (tree.rs's pieces, never expanded).
//!
//! A Cartesian particle's basis is `i, j, k`; a cylindrical particle's with a free `phi` is
//! `i, j, k` turned about `k` by `phi`. With both vectors on their own bases, the dot product
//! of a vector on the basis turned by `alpha` with one on the basis turned by `beta` is
//! `u^T R(beta - alpha) v`, `R(t)` the rotation by `t` about the third axis: it names the two
//! angles only as `cos(beta - alpha)` and `sin(beta - alpha)`. Written with the difference a
//! symbol `D` of its own (relative_angles.rs's), that is already the normal form that
//! `written_relative_to` reaches by substituting `beta = alpha + D` into the expanded product
//! and reducing `cos^2 = 1 - sin^2` back (the normal form is canonical): the same piece,
//! without the expansion (the n-link pendulum's `l_a l_b (phi_b'' cos D - phi_b'^2 sin D)`).

use std::collections::HashMap;

use motus_expr::{BigRational, Expr, NormalForm, Normalizer, Symbol};

use crate::kinematics::{Coordinate, Placement};
use crate::relative_angles::difference_symbol;
use crate::system::SystemKind;
use crate::vector::Vector;

/// A vector by its components (normal forms) on its particle's own basis, that basis `i, j, k`
/// turned about `k` by `angle` (not turned: `None`).
#[derive(Clone, Debug)]
pub(super) struct OnTurnedBasis {
    pub angle: Option<Symbol>,
    pub components: [NormalForm; 3],
}

/// A dot product as a normal form in one angle difference `D` (a symbol), and what `D` stands
/// for (`(D, beta - alpha)`), or in the angles themselves (`None`).
#[derive(Clone, Debug)]
pub(super) struct Turned {
    pub form: Expr,
    pub difference: Option<(Symbol, Expr)>,
}

/// The angle `placement`'s basis is turned by about `k`: `Some(None)` for Cartesian (`i, j, k`),
/// `Some(Some(phi))` for cylindrical with a free `phi`, `None` for any other basis.
pub(super) fn basis_angle(placement: &Placement) -> Option<Option<Symbol>> {
    match (placement.system, placement.coordinates.get(1)) {
        (SystemKind::Cartesian, _) => Some(None),
        (SystemKind::Cylindrical, Some((phi, Coordinate::Free))) => Some(Some(*phi)),
        _ => None,
    }
}

/// `v` (on `i, j, k`) on the basis turned by `angle`, each component a normal form.
pub(super) fn on_turned_basis(nz: &mut Normalizer<'_>, v: &Vector, angle: Option<Symbol>) -> OnTurnedBasis {
    let components = match angle {
        None => v.0.clone().map(|c| nz.normalize(&c)),
        Some(phi) => {
            let (c, s) = (Expr::cos(Expr::sym(phi)), Expr::sin(Expr::sym(phi)));
            let e_r = Vector::new(c.clone(), s.clone(), Expr::zero());
            let e_phi = Vector::new(-s, c, Expr::zero());
            [nz.normalize(&v.dot(&e_r)), nz.normalize(&v.dot(&e_phi)), nz.normalize(&v.0[2])]
        }
    };
    OnTurnedBasis { angle, components }
}

impl OnTurnedBasis {
    /// Whether a component names one of `angles` (then the dot product is not in the angle
    /// difference alone).
    pub fn names_an_angle(&self, angles: &[Symbol]) -> bool {
        self.components.iter().any(|c| {
            let symbols = c.symbols();
            angles.iter().any(|a| symbols.contains(a))
        })
    }
}

/// The angle differences met so far: `(angle, reference)` to `D = angle - reference`, what it
/// stands for, and the normal forms of `cos(D)`, `sin(D)` (each made once).
#[derive(Default)]
pub(super) struct Differences(HashMap<(Symbol, Symbol), (Symbol, Expr, NormalForm, NormalForm)>);

impl Differences {
    fn of(
        &mut self,
        nz: &mut Normalizer<'_>,
        angle: Symbol,
        reference: Symbol,
    ) -> &(Symbol, Expr, NormalForm, NormalForm) {
        self.0.entry((angle, reference)).or_insert_with(|| {
            let d = difference_symbol(angle, reference);
            let back = Expr::sym(angle) - Expr::sym(reference);
            (d, back, nz.normalize(&Expr::cos(Expr::sym(d))), nz.normalize(&Expr::sin(Expr::sym(d))))
        })
    }
}

/// `u . v` as a normal form written against `reference` (see the module's comment): in
/// `D = beta - reference` when `u`'s angle is the reference, in `D = alpha - reference` when
/// `v`'s is; in the angles themselves when only one basis is turned, or neither angle is the
/// reference (then it is the expanded normal form).
pub(super) fn turned_dot(
    nz: &mut Normalizer<'_>,
    differences: &mut Differences,
    u: &OnTurnedBasis,
    v: &OnTurnedBasis,
    reference: Option<Symbol>,
) -> Turned {
    // R(beta - alpha) as (cos, sin) of the angle between the bases
    let one = || NormalForm::constant(BigRational::from_integer(1.into()));
    let zero = || NormalForm::constant(BigRational::from_integer(0.into()));
    let (cos, sin, difference) = match (u.angle, v.angle) {
        (a, b) if a == b => (one(), zero(), None),
        (Some(a), Some(b)) if reference == Some(a) || reference == Some(b) => {
            let (other, r) = if reference == Some(a) { (b, a) } else { (a, b) };
            let (d, back, c, s) = differences.of(nz, other, r).clone();
            // beta - alpha is D when the reference is alpha, -D when it is beta
            (c, if r == a { s } else { nz.neg(&s) }, Some((d, back)))
        }
        (a, b) => {
            let angle = |x: Option<Symbol>| x.map_or_else(Expr::zero, Expr::sym);
            let t = angle(b) - angle(a);
            (nz.normalize(&Expr::cos(t.clone())), nz.normalize(&Expr::sin(t)), None)
        }
    };
    let [u1, u2, u3] = &u.components;
    let [v1, v2, v3] = &v.components;
    // u^T R v, R = [[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]], in normal forms (most
    // components are zero: no expression built for them)
    let times = |nz: &mut Normalizer<'_>, a: &NormalForm, b: &NormalForm| {
        if a.is_zero() || b.is_zero() { None } else { Some(nz.mul(a, b)) }
    };
    let along = [times(nz, u1, v1), times(nz, u2, v2)];
    let across = [times(nz, u2, v1), times(nz, u1, v2).map(|x| nz.neg(&x))];
    let axial = times(nz, u3, v3);
    let mut sum: Option<NormalForm> = None;
    let mut plus = |nz: &mut Normalizer<'_>, x: NormalForm| {
        sum = Some(match sum.take() {
            None => x,
            Some(s) => nz.add(&s, &x),
        })
    };
    for (parts, factor) in [(along, &cos), (across, &sin)] {
        let Some(part) = parts.into_iter().flatten().reduce(|a, b| nz.add(&a, &b)) else { continue };
        if factor.is_zero() || part.is_zero() {
            continue;
        }
        let x = nz.mul(factor, &part);
        plus(nz, x);
    }
    if let Some(x) = axial {
        plus(nz, x);
    }
    let form = match sum {
        None => Expr::zero(),
        Some(n) => {
            let e = n.to_expr();
            nz.adopt(&e, &n);
            e
        }
    };
    Turned { form, difference }
}

impl Turned {
    /// The normal form with `D` written back (the same function as the dot product).
    pub fn in_angles(&self) -> Expr {
        match &self.difference {
            Some((d, back)) => self.form.subs(*d, back),
            None => self.form.clone(),
        }
    }

    /// `f(form)` with `D` written back: `written_relative_to`'s last step.
    pub fn written(
        &self,
        nz: &mut Normalizer<'_>,
        write: &dyn Fn(&mut Normalizer<'_>, &Expr) -> Expr,
    ) -> Expr {
        let x = write(nz, &self.form);
        match &self.difference {
            Some((d, back)) => x.subs(*d, back),
            None => x,
        }
    }

    /// The same difference, another form (`f(form)`, a normal form in the same `D`).
    pub fn with_form(&self, form: Expr) -> Turned {
        Turned { form, difference: self.difference.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use motus_expr::Assumptions;
    use proptest::prelude::*;

    /// A random polynomial in `x`, `y` and `x'` (small integer coefficients): a component.
    fn arb_component() -> impl Strategy<Value = Expr> {
        let x = [Symbol::new("x"), Symbol::new("y"), Symbol::with_order("x", 1)];
        prop::collection::vec((-3i64..=3, 0i64..=2, 0i64..=2, 0i64..=1), 0..=3).prop_map(move |terms| {
            Expr::add(
                terms
                    .into_iter()
                    .map(|(c, i, j, k)| {
                        Expr::mul(vec![
                            Expr::int(c),
                            Expr::powi(Expr::sym(x[0]), i),
                            Expr::powi(Expr::sym(x[1]), j),
                            Expr::powi(Expr::sym(x[2]), k),
                        ])
                    })
                    .collect(),
            )
        })
    }

    /// A basis: not turned, turned by `p`, or by `q`.
    fn angle(k: u8) -> Option<Symbol> {
        match k % 3 {
            0 => None,
            1 => Some(Symbol::new("p")),
            _ => Some(Symbol::new("q")),
        }
    }

    /// `v` (on its turned basis) on `i, j, k`.
    fn on_axes(v: &[Expr; 3], angle: Option<Symbol>) -> Vector {
        match angle {
            None => Vector(v.clone()),
            Some(phi) => {
                let (c, s) = (Expr::cos(Expr::sym(phi)), Expr::sin(Expr::sym(phi)));
                Vector::new(
                    c.clone() * v[0].clone() - s.clone() * v[1].clone(),
                    s * v[0].clone() + c * v[1].clone(),
                    v[2].clone(),
                )
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

        /// The turned dot product, its difference written back, is the dot product on
        /// `i, j, k` (the long way), for every pair of bases and every reference.
        #[test]
        fn turned_dot_is_the_dot_product_on_the_axes(
            u in [arb_component(), arb_component(), arb_component()],
            v in [arb_component(), arb_component(), arb_component()],
            (a, b, r) in (0u8..3, 0u8..3, 0u8..3),
        ) {
            let real = Assumptions::real();
            let mut nz = Normalizer::new(&real);
            let (a, b, reference) = (angle(a), angle(b), angle(r));
            let tu = on_turned_basis(&mut nz, &on_axes(&u, a), a);
            let tv = on_turned_basis(&mut nz, &on_axes(&v, b), b);
            let mut differences = Differences::default();
            let t = turned_dot(&mut nz, &mut differences, &tu, &tv, reference);
            let long = nz.normal_expr(&on_axes(&u, a).dot(&on_axes(&v, b)));
            prop_assert_eq!(nz.normal_expr(&t.in_angles()), long);
            // written against the reference, the form names the other angle only through `D`
            if let (Some(_), Some(r)) = (&t.difference, reference) {
                let other = if a == Some(r) { b } else { a };
                prop_assert!(!t.form.contains(r) && !other.is_some_and(|o| t.form.contains(o)));
            }
        }
    }
}
