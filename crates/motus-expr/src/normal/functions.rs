//! Functions of normal forms: addition theorems, `exp`, `log`, `abs`, `sign`.

use super::*;

impl<'a> Normalizer<'a> {
    // ----- functions -------------------------------------------------------------------

    pub(super) fn kernel_call(&mut self, func: Func, args: &[NormalForm]) -> NormalForm {
        if let [arg] = args
            && let Some(n) = self.inverse_composition(func, arg)
        {
            return n;
        }
        let args: Vec<Expr> = args.iter().map(NormalForm::to_expr).collect();
        let e = Expr::call(func, args);
        // a call may fold to a constant (sin(0))
        if matches!(e.kind(), Kind::Call(..)) {
            NormalForm::from_poly(Poly::kernel(e))
        } else {
            self.normalize(&e)
        }
    }

    pub(super) fn call(&mut self, func: Func, args: &[NormalForm]) -> NormalForm {
        match func {
            Func::Sin => self.trig(&args[0], false, false),
            Func::Cos => self.trig(&args[0], true, false),
            Func::Sinh => self.trig(&args[0], false, true),
            Func::Cosh => self.trig(&args[0], true, true),
            Func::Tan | Func::Tanh => {
                let hyper = func == Func::Tanh;
                let s = self.trig(&args[0], false, hyper);
                let c = self.trig(&args[0], true, hyper);
                // `tan(pi/2)`: a division by `cos(pi/2) = 0`, undefined
                let ic = self.recip(&c);
                self.mul(&s, &ic)
            }
            Func::Exp => self.exp(&args[0]),
            Func::Log => self.log(&args[0]),
            Func::Abs => self.abs(&args[0]),
            Func::Sign => self.sign(&args[0]),
            Func::Asin | Func::Atan => {
                // odd functions: pull out the sign
                if leading_negative(&args[0]) {
                    let n = self.neg(&args[0]);
                    let k = self.kernel_call(func, &[n]);
                    self.neg(&k)
                } else {
                    self.kernel_call(func, args)
                }
            }
            // step(-u) = 1 - step(u) at every point (step(0) = 1/2): one kernel per |u|
            Func::Step if leading_negative(&args[0]) => {
                let n = self.neg(&args[0]);
                let k = self.kernel_call(func, &[n]);
                let one = NormalForm::q(Q::one());
                self.sub(&one, &k)
            }
            // symmetric: the arguments in one order (the other functions of two or three
            // arguments, conditions included, are opaque kernels of normalised arguments)
            Func::Dot | Func::Min | Func::Max => {
                let mut sorted = args.to_vec();
                sorted.sort_by_key(|a| a.to_expr());
                self.kernel_call(func, &sorted)
            }
            _ => self.kernel_call(func, args),
        }
    }

    /// `sin`, `cos` (or `sinh`, `cosh`) of `u`, expanded over the terms of `u`.
    pub(super) fn trig(&mut self, u: &NormalForm, cosine: bool, hyper: bool) -> NormalForm {
        let whole = |s: &mut Self| {
            let f = match (cosine, hyper) {
                (false, false) => Func::Sin,
                (true, false) => Func::Cos,
                (false, true) => Func::Sinh,
                (true, true) => Func::Cosh,
            };
            s.kernel_call(f, std::slice::from_ref(u))
        };
        if u.den.as_constant().is_none() || u.num.len() > 8 {
            return whole(self);
        }
        // sin(a + b) = sin a cos b + cos a sin b, cos(a + b) = cos a cos b - sin a sin b
        // (sinh, cosh: the same with + in the cosine)
        let mut sin_acc = NormalForm::q(Q::zero());
        let mut cos_acc = NormalForm::q(Q::one());
        for (m, c) in &u.num.terms {
            let (s, co) = self.trig_term(m, &c.to_big(), hyper);
            let s_new_a = self.mul(&sin_acc, &co);
            let s_new_b = self.mul(&cos_acc, &s);
            let c_new_a = self.mul(&cos_acc, &co);
            let c_new_b = self.mul(&sin_acc, &s);
            sin_acc = self.add(&s_new_a, &s_new_b);
            cos_acc = if hyper { self.add(&c_new_a, &c_new_b) } else { self.sub(&c_new_a, &c_new_b) };
        }
        if cosine { cos_acc } else { sin_acc }
    }

    /// `(sin(c*m), cos(c*m))` (or hyperbolic) of one term.
    pub(super) fn trig_term(&mut self, m: &Mono, c: &BigRational, hyper: bool) -> (NormalForm, NormalForm) {
        let zero = NormalForm::q(Q::zero());
        let one = NormalForm::q(Q::one());
        // multiples of pi/2 are exact
        if !hyper && m.len() == 1 && m[0].1 == 1 && matches!(m[0].0.kind(), Kind::Pi) {
            let twice = c * BigRational::from_integer(2.into());
            if twice.is_integer() {
                let k = (twice.numer() % 4u32 + 4u32) % 4u32;
                let k = k.to_u32().unwrap_or(0);
                let neg_one = NormalForm::q(Q::int(-1));
                return match k {
                    0 => (zero, one),
                    1 => (one, zero),
                    2 => (zero, neg_one),
                    _ => (neg_one, zero),
                };
            }
        }
        let negative = c.is_negative();
        let a = c.abs();
        // a constant angle is a kernel of its own (`sin(5)`): as the multiple 5 of the angle 1 it
        // would be a polynomial of degree 5 in sin(1), cos(1), and a function of it (`tanh(sinh(pi
        // - 5))`) multiplies that out, for seconds, to prove only identities between constants
        let (n, unit) =
            if !m.is_empty() && a.is_integer() && a.numer().to_u32().is_some_and(|n| n <= MAX_MULTIPLE_ANGLE)
            {
                (a.numer().to_u32().unwrap_or(1), BigRational::one())
            } else {
                (1, a)
            };
        let arg = NormalForm::from_poly(Poly::monomial(m.clone(), Q::from_big(unit)));
        let (sf, cf) = if hyper { (Func::Sinh, Func::Cosh) } else { (Func::Sin, Func::Cos) };
        let s1 = self.kernel_call(sf, std::slice::from_ref(&arg));
        let c1 = self.kernel_call(cf, std::slice::from_ref(&arg));
        // multiple angles by repeated addition
        let (mut s, mut co) = (s1.clone(), c1.clone());
        for _ in 1..n {
            let sa = self.mul(&s, &c1);
            let sb = self.mul(&co, &s1);
            let ca = self.mul(&co, &c1);
            let cb = self.mul(&s, &s1);
            s = self.add(&sa, &sb);
            co = if hyper { self.add(&ca, &cb) } else { self.sub(&ca, &cb) };
        }
        if negative {
            s = self.neg(&s);
        }
        (s, co)
    }

    pub(super) fn exp(&mut self, u: &NormalForm) -> NormalForm {
        if u.den.as_constant().is_none() {
            return self.kernel_call(Func::Exp, std::slice::from_ref(u));
        }
        let mut acc = NormalForm::q(Q::one());
        for (m, c) in &u.num.terms {
            let c = &c.to_big();
            // exp(c*log(x)) = x^c
            if m.len() == 1
                && m[0].1 == 1
                && let Kind::Call(Func::Log, a) = m[0].0.kind()
            {
                let x = Expr::pow(a[0].clone(), Expr::num(c.clone()));
                let part = self.normalize(&x);
                acc = self.mul(&acc, &part);
                continue;
            }
            let part = if c.is_integer()
                && c.numer().to_i32().is_some_and(|n| n.unsigned_abs() <= MAX_EXPAND_POWER)
            {
                let arg = NormalForm::from_poly(Poly::monomial(m.clone(), Q::one()));
                let k = self.kernel_call(Func::Exp, &[arg]);
                self.powi(&k, c.numer().to_i32().unwrap_or(1))
            } else {
                let arg = NormalForm::from_poly(Poly::monomial(m.clone(), Q::from_big(c.abs())));
                let k = self.kernel_call(Func::Exp, &[arg]);
                if c.is_negative() { self.powi(&k, -1) } else { k }
            };
            acc = self.mul(&acc, &part);
        }
        acc
    }

    pub(super) fn log(&mut self, u: &NormalForm) -> NormalForm {
        if let Some((k, c)) = single_kernel(u) {
            // log(exp(v)^c) = c*v
            if let Kind::Call(Func::Exp, a) = k.kind()
                && c.is_one()
            {
                let v = self.normalize(&a[0]);
                return v;
            }
        }
        if u.den.as_constant().is_some() && u.num.len() == 1 {
            let (m, c) = u.num.terms.iter().next().expect("one term");
            let all_positive = !c.is_negative()
                && !c.is_zero()
                && m.iter().all(|(k, _)| self.assumptions.proves_positive(k));
            if all_positive && !m.is_empty() {
                // log of a product of positive factors is the sum of the logs
                let mut acc = if c.is_one() {
                    NormalForm::q(Q::zero())
                } else {
                    self.kernel_call(Func::Log, &[NormalForm::q(c.clone())])
                };
                for (k, e) in m {
                    let kn = NormalForm::from_poly(Poly::kernel(k.clone()));
                    let lk = self.log_kernel(&kn);
                    let term = self.mul(&lk, &NormalForm::constant(BigRational::from_integer((*e).into())));
                    acc = self.add(&acc, &term);
                }
                return acc;
            }
        }
        self.kernel_call(Func::Log, std::slice::from_ref(u))
    }

    pub(super) fn log_kernel(&mut self, k: &NormalForm) -> NormalForm {
        if let Some((ke, _)) = single_kernel(k)
            && let Kind::Call(Func::Exp, a) = ke.kind()
        {
            return self.normalize(&a[0]);
        }
        self.kernel_call(Func::Log, std::slice::from_ref(k))
    }

    pub(super) fn abs(&mut self, u: &NormalForm) -> NormalForm {
        let e = u.to_expr();
        if self.assumptions.proves_nonnegative(&e) {
            return u.clone();
        }
        if self.assumptions.proves_negative(&e) {
            return self.neg(u);
        }
        if u.den.as_constant().is_some() && u.num.len() == 1 {
            // abs is multiplicative: |c * k1^e1 * …| = |c| * |k1|^e1 * …
            let (m, c) = u.num.terms.iter().next().expect("one term");
            let mut acc = NormalForm::q(c.abs());
            for (k, ex) in m {
                let kn = NormalForm::from_poly(Poly::kernel(k.clone()));
                let part = if ex % 2 == 0 || self.assumptions.proves_positive(k) {
                    self.powi(&kn, *ex)
                } else {
                    let ak = self.kernel_call(Func::Abs, &[kn]);
                    self.powi(&ak, *ex)
                };
                acc = self.mul(&acc, &part);
            }
            return acc;
        }
        let u = if leading_negative(u) { self.neg(u) } else { u.clone() };
        // the square of a polynomial is its own absolute value (`abs(x^2 - 2*x*y + y^2)`)
        if u.den.is_one() && perfect_square_root(&u.num).is_some() {
            return u;
        }
        // abs(c*u) = c*abs(u) for the positive rational content c (`abs(x/2 + y)` is
        // `abs(x + 2*y)/2`: one kernel for one value up to a factor)
        if let Some((c, primitive)) = without_rational_content(&u) {
            let k = self.kernel_call(Func::Abs, &[primitive]);
            return self.mul(&NormalForm::constant(c), &k);
        }
        self.kernel_call(Func::Abs, &[u])
    }

    pub(super) fn sign(&mut self, u: &NormalForm) -> NormalForm {
        let e = u.to_expr();
        if self.assumptions.proves_positive(&e) {
            return NormalForm::q(Q::one());
        }
        if self.assumptions.proves_negative(&e) {
            return NormalForm::q(Q::int(-1));
        }
        if leading_negative(u) {
            let n = self.neg(u);
            let k = self.sign(&n);
            return self.neg(&k);
        }
        // sign(c*u) = sign(u) for a positive rational c (as for `abs`)
        if let Some((_, primitive)) = without_rational_content(u) {
            return self.kernel_call(Func::Sign, &[primitive]);
        }
        self.kernel_call(Func::Sign, std::slice::from_ref(u))
    }
}

/// `(c, u/c)` for the positive rational content `c != 1` of a polynomial `u` of several terms.
fn without_rational_content(u: &NormalForm) -> Option<(BigRational, NormalForm)> {
    if !u.den.is_one() || u.num.len() < 2 {
        return None;
    }
    let c = u.num.rational_content();
    if c.is_one() {
        return None;
    }
    Some((c.clone(), NormalForm::from_poly(u.num.scale(&Q::from_big(c.recip())))))
}
