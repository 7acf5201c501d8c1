//! A trigonometric function of an inverse one: `cos(acos(u)) = u`, `sin(acos(u)) =
//! sqrt(1 - u^2)`, `sin(atan(u)) = u/sqrt(1 + u^2)`, …, each an identity wherever the inverse
//! function is defined (`|u| <= 1` for `asin`, `acos`), with a right side defined there too
//! (and maybe beyond: `u` for `cos(acos(u))`, never at fewer points).

use super::*;

impl<'a> Normalizer<'a> {
    /// `func(g(u))` for `g` the kernel `asin`, `acos` or `atan` of `u`, without the kernel
    /// `func(g(u))`; `None` for any other call. (`exp(log(u)) = u` is [`Self::exp`]'s, and
    /// `tan` is `sin/cos` of these.)
    pub(super) fn inverse_composition(&mut self, func: Func, arg: &NormalForm) -> Option<NormalForm> {
        if !matches!(func, Func::Sin | Func::Cos) {
            return None;
        }
        let (k, power) = single_kernel(arg)?;
        if !power.is_one() {
            return None;
        }
        let Kind::Call(inner, a) = k.kind() else { return None };
        let u = a[0].clone();
        let one_minus_u2 = || Expr::sub(Expr::one(), Expr::powi(u.clone(), 2));
        let one_plus_u2 = || Expr::add(vec![Expr::one(), Expr::powi(u.clone(), 2)]);
        let e = match (func, inner) {
            (Func::Sin, Func::Asin) | (Func::Cos, Func::Acos) => u.clone(),
            (Func::Sin, Func::Acos) | (Func::Cos, Func::Asin) => Expr::sqrt(one_minus_u2()),
            (Func::Sin, Func::Atan) => Expr::div(u.clone(), Expr::sqrt(one_plus_u2())),
            (Func::Cos, Func::Atan) => Expr::div(Expr::one(), Expr::sqrt(one_plus_u2())),
            _ => return None,
        };
        Some(self.normalize(&e))
    }
}
