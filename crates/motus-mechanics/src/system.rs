//! The four coordinate systems of the component forms (6.2)–(6.5): coordinates, unit basis
//! vectors and their relation to the frame's `i, j, k`.

use motus_expr::{Expr, Symbol};

use crate::Vector;

/// Which component form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SystemKind {
    Cartesian,
    Cylindrical,
    Spherical,
    Intrinsic,
}

impl SystemKind {
    /// The name in model files.
    pub fn name(self) -> &'static str {
        match self {
            SystemKind::Cartesian => "cartesian",
            SystemKind::Cylindrical => "cylindrical",
            SystemKind::Spherical => "spherical",
            SystemKind::Intrinsic => "intrinsic",
        }
    }

    pub fn from_name(name: &str) -> Option<SystemKind> {
        [SystemKind::Cartesian, SystemKind::Cylindrical, SystemKind::Spherical, SystemKind::Intrinsic]
            .into_iter()
            .find(|k| k.name() == name)
    }

    /// The coordinates, in the order of the basis.
    pub fn coordinate_names(self) -> &'static [&'static str] {
        match self {
            SystemKind::Cartesian => &["x", "y", "z"],
            SystemKind::Cylindrical => &["r", "phi", "z"],
            SystemKind::Spherical => &["r", "theta", "phi"],
            SystemKind::Intrinsic => &["s"],
        }
    }

    /// The unit basis vectors' names, as written in force expressions.
    pub fn basis_names(self) -> [&'static str; 3] {
        match self {
            SystemKind::Cartesian => ["i", "j", "k"],
            SystemKind::Cylindrical => ["e_r", "e_phi", "e_z"],
            SystemKind::Spherical => ["e_r", "e_theta", "e_phi"],
            SystemKind::Intrinsic => ["e_t", "e_n", "e_b"],
        }
    }
}

/// How the particle's place is described: the position vector and the unit basis on `i, j, k`,
/// as functions of the coordinates (before any coordinate is fixed).
#[derive(Clone, Debug)]
pub enum Geometry {
    /// Position and orthonormal basis on `i, j, k`.
    Frame { position: Vector, basis: [Vector; 3] },
    /// Intrinsic coordinates with only the curvature known: no relation to `i, j, k`.
    Curvature { kappa: Expr },
}

/// The geometry of a system at coordinate values `q` (a symbol or fixed expression for each
/// coordinate, in the order of [`SystemKind::coordinate_names`]). For intrinsic coordinates,
/// `path` is the position `r(s)` on `i, j, k` with `s` the arc length, or else `kappa` the
/// curvature.
pub fn geometry(
    kind: SystemKind,
    q: &[Expr],
    path: Option<&Vector>,
    kappa: Option<&Expr>,
    s: Symbol,
) -> Geometry {
    let c = Expr::cos;
    let sn = Expr::sin;
    match kind {
        SystemKind::Cartesian => Geometry::Frame {
            position: Vector::new(q[0].clone(), q[1].clone(), q[2].clone()),
            basis: [Vector::unit(0), Vector::unit(1), Vector::unit(2)],
        },
        SystemKind::Cylindrical => {
            let (r, phi, z) = (&q[0], &q[1], &q[2]);
            let e_r = Vector::new(c(phi.clone()), sn(phi.clone()), Expr::zero());
            let e_phi = Vector::new(-sn(phi.clone()), c(phi.clone()), Expr::zero());
            Geometry::Frame {
                position: e_r.scale(r).add(&Vector::unit(2).scale(z)),
                basis: [e_r, e_phi, Vector::unit(2)],
            }
        }
        SystemKind::Spherical => {
            let (r, th, ph) = (&q[0], &q[1], &q[2]);
            let (st, ct, sp, cp) = (sn(th.clone()), c(th.clone()), sn(ph.clone()), c(ph.clone()));
            let e_r = Vector::new(&st * &cp, &st * &sp, ct.clone());
            let e_th = Vector::new(&ct * &cp, &ct * &sp, -st.clone());
            let e_ph = Vector::new(-sp, cp, Expr::zero());
            Geometry::Frame { position: e_r.scale(r), basis: [e_r, e_th, e_ph] }
        }
        SystemKind::Intrinsic => match path {
            Some(path) => {
                // e_t = dr/ds, kappa e_n = de_t/ds, e_b = e_t x e_n; then s -> q[0]
                let d = |v: &Vector| v.try_map(|e| e.diff(s)).ok();
                let at_q = |v: Vector| v.map(|e| e.subs(s, &q[0]));
                let (Some(e_t), Some(k_n)) = (d(path), d(path).and_then(|t| d(&t))) else {
                    return Geometry::Curvature { kappa: Expr::zero() };
                };
                let kappa = k_n.norm();
                let e_n = k_n.scale(&Expr::powi(kappa, -1));
                let e_b = e_t.cross(&e_n);
                Geometry::Frame { position: at_q(path.clone()), basis: [at_q(e_t), at_q(e_n), at_q(e_b)] }
            }
            None => Geometry::Curvature { kappa: kappa.cloned().unwrap_or_else(Expr::zero) },
        },
    }
}
