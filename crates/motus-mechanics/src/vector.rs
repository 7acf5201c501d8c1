//! Vectors of expressions: components on the frame's `i, j, k`.

use motus_expr::Expr;
use std::fmt;

/// A vector given by its components on `i, j, k`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Vector(pub [Expr; 3]);

impl Vector {
    pub fn new(x: Expr, y: Expr, z: Expr) -> Vector {
        Vector([x, y, z])
    }

    pub fn zero() -> Vector {
        Vector([Expr::zero(), Expr::zero(), Expr::zero()])
    }

    /// `i`, `j` or `k` for 0, 1, 2.
    pub fn unit(axis: usize) -> Vector {
        let mut v = Vector::zero();
        v.0[axis] = Expr::one();
        v
    }

    pub fn components(&self) -> &[Expr; 3] {
        &self.0
    }

    pub fn add(&self, o: &Vector) -> Vector {
        Vector([&self.0[0] + &o.0[0], &self.0[1] + &o.0[1], &self.0[2] + &o.0[2]])
    }

    pub fn sub(&self, o: &Vector) -> Vector {
        Vector([&self.0[0] - &o.0[0], &self.0[1] - &o.0[1], &self.0[2] - &o.0[2]])
    }

    pub fn scale(&self, c: &Expr) -> Vector {
        Vector([c * &self.0[0], c * &self.0[1], c * &self.0[2]])
    }

    pub fn neg(&self) -> Vector {
        self.scale(&Expr::int(-1))
    }

    pub fn dot(&self, o: &Vector) -> Expr {
        Expr::add(vec![&self.0[0] * &o.0[0], &self.0[1] * &o.0[1], &self.0[2] * &o.0[2]])
    }

    pub fn cross(&self, o: &Vector) -> Vector {
        let [a1, a2, a3] = &self.0;
        let [b1, b2, b3] = &o.0;
        Vector([a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1])
    }

    /// `sqrt(v · v)`.
    pub fn norm(&self) -> Expr {
        Expr::sqrt(self.dot(self))
    }

    /// Apply `f` to each component.
    pub fn map(&self, mut f: impl FnMut(&Expr) -> Expr) -> Vector {
        Vector([f(&self.0[0]), f(&self.0[1]), f(&self.0[2])])
    }

    /// Apply a fallible `f` to each component.
    pub fn try_map<E>(&self, mut f: impl FnMut(&Expr) -> Result<Expr, E>) -> Result<Vector, E> {
        Ok(Vector([f(&self.0[0])?, f(&self.0[1])?, f(&self.0[2])?]))
    }

    pub fn is_zero(&self) -> bool {
        self.0.iter().all(Expr::is_zero)
    }
}

impl fmt::Display for Vector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {}, {})", self.0[0], self.0[1], self.0[2])
    }
}
