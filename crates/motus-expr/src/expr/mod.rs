//! The expression tree. `Expr` is a cheap handle (`Arc`) on an immutable, hash-consed node:
//! structurally equal expressions built on one thread share one node, so a derivation that
//! repeats a subexpression stores it once and compares it in O(1).
//!
//! Constructors apply only *light* canonicalisation, the kind every reader expects and that
//! is always sound: nested sums and products are flattened, numeric constants are folded
//! exactly, `0` and `1` identities are dropped, and the operands of `+` and `*` are sorted in
//! a fixed order. Everything else (expansion, collection, identities) is the job of
//! [`crate::normal`] and of the simplifier.
//!
//! [`Kind::Undefined`] is the value of an expression that has none: `0^(-1)` (so `1/0` and
//! `0/0`), `log(0)`, `acos(2)`, `tan(pi/2)`, `atan2(0, 0)`. It absorbs: every sum, product,
//! power and call with an undefined operand is undefined (`0*(1/0)` is undefined, not 0), so
//! an undefined value never disappears into a number. `0^0` is 1, as `x^0` is 1 for every `x`
//! (the convention of polynomials, applied before the base is looked at).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cell::RefCell;
use std::cmp::Ordering;
use std::fmt;
use std::hash::{BuildHasher, Hash, Hasher};
use std::sync::{Arc, Weak};

use crate::Symbol;

mod count;
mod fold;
mod func;
mod order;

use fold::*;
pub use func::Func;
use order::*;

/// The shape of an expression node.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// An exact rational constant.
    Num(BigRational),
    /// The constant π.
    Pi,
    /// A symbol: parameter, coordinate, coordinate rate, `t`, or a vector name.
    Sym(Symbol),
    /// A sum of two or more terms, sorted.
    Add(Box<[Expr]>),
    /// A product of two or more factors, sorted; a quotient is a product with a negative power.
    Mul(Box<[Expr]>),
    /// `base ^ exponent`.
    Pow(Expr, Expr),
    /// A function applied to its arguments.
    Call(Func, Box<[Expr]>),
    /// The undefined value (printed `undefined`): what `0/0`, `1/0`, `log(0)` are. The
    /// constructors never build a node with an undefined operand: they return this instead.
    Undefined,
}

struct Node {
    kind: Kind,
    hash: u64,
    /// A superset of the symbols of the expression: bit `id % 128` of each symbol (see
    /// [`symbol_bit`]). A clear bit proves a symbol absent, so [`Expr::contains`] and
    /// [`Expr::subs`] skip whole subtrees without walking them.
    symbols: u128,
    /// Occurrences of symbols and `pi` in the tree (each occurrence counted, saturating).
    atoms: u32,
    /// Whether an undefined value is in the tree (the constructors absorb one, so this is
    /// the node itself being undefined unless a node was made without them).
    undefined: bool,
}

/// The bit of a symbol in a node's symbol mask. Symbol ids are consecutive, so the symbols of
/// a model with fewer than 128 of them have distinct bits.
fn symbol_bit(s: Symbol) -> u128 {
    1u128 << (s.id() % 128)
}

/// The occurrences of symbols and `pi` of a node from its shape.
fn atom_count(kind: &Kind) -> u32 {
    match kind {
        Kind::Num(_) | Kind::Undefined => 0,
        Kind::Pi | Kind::Sym(_) => 1,
        Kind::Pow(b, e) => b.0.atoms.saturating_add(e.0.atoms),
        Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => {
            a.iter().fold(0, |n, x| n.saturating_add(x.0.atoms))
        }
    }
}

/// The symbol mask of a node from its shape (the union of its operands' masks).
fn symbol_mask(kind: &Kind) -> u128 {
    match kind {
        Kind::Num(_) | Kind::Pi | Kind::Undefined => 0,
        Kind::Sym(s) => symbol_bit(*s),
        Kind::Pow(b, e) => b.0.symbols | e.0.symbols,
        Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => a.iter().fold(0, |m, x| m | x.0.symbols),
    }
}

/// Whether an undefined value is in a node from its shape.
fn undefined_below(kind: &Kind) -> bool {
    match kind {
        Kind::Undefined => true,
        Kind::Num(_) | Kind::Pi | Kind::Sym(_) => false,
        Kind::Pow(b, e) => b.0.undefined || e.0.undefined,
        Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => a.iter().any(|x| x.0.undefined),
    }
}

/// An expression: an immutable shared node. Cloning is a reference-count increment.
#[derive(Clone)]
pub struct Expr(Arc<Node>);

fn hash_kind(kind: &Kind) -> u64 {
    // A fixed hasher, so that hashes (and anything that might iterate by them) are the same in
    // every run.
    crate::hash::FxBuild::default().hash_one(kind)
}

thread_local! {
    static CONSES: RefCell<ConsTable> = RefCell::new(ConsTable::default());
    /// `Expr::int(n)` for `|n| <= SMALL_INTS`.
    static SMALL: Vec<Expr> =
        (-SMALL_INTS..=SMALL_INTS).map(|n| Expr::num(BigRational::from_integer(BigInt::from(n)))).collect();
}

const SMALL_INTS: i64 = 16;

#[derive(Default)]
struct ConsTable {
    map: crate::hash::FxHashMap<u64, Vec<Weak<Node>>>,
    entries: usize,
    sweep_at: usize,
}

impl ConsTable {
    fn intern(&mut self, kind: Kind, hash: u64) -> Expr {
        let bucket = self.map.entry(hash).or_default();
        for weak in bucket.iter() {
            if let Some(node) = weak.upgrade()
                && node.kind == kind
            {
                return Expr(node);
            }
        }
        let symbols = symbol_mask(&kind);
        let atoms = atom_count(&kind);
        let undefined = undefined_below(&kind);
        let node = Arc::new(Node { kind, hash, symbols, atoms, undefined });
        bucket.push(Arc::downgrade(&node));
        self.entries += 1;
        if self.entries > self.sweep_at.max(4096) {
            self.sweep();
        }
        Expr(node)
    }

    /// Drop entries whose expressions are gone; amortised over the growth of the table.
    fn sweep(&mut self) {
        self.map.retain(|_, bucket| {
            bucket.retain(|w| w.strong_count() > 0);
            !bucket.is_empty()
        });
        self.entries = self.map.values().map(Vec::len).sum();
        self.sweep_at = self.entries * 2;
    }
}

impl Expr {
    fn make(kind: Kind) -> Expr {
        let hash = hash_kind(&kind);
        CONSES.with(|t| t.borrow_mut().intern(kind, hash))
    }

    /// The node's shape.
    pub fn kind(&self) -> &Kind {
        &self.0.kind
    }

    /// Whether two handles point at the same node (a fast, sufficient test of equality).
    pub fn ptr_eq(&self, other: &Expr) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }

    // ----- atoms -------------------------------------------------------------------------

    /// An exact rational constant.
    pub fn num(value: BigRational) -> Expr {
        Expr::make(Kind::Num(value))
    }

    /// An integer constant.
    pub fn int(value: i64) -> Expr {
        // the small integers are made once per thread (the same interned nodes)
        if (-SMALL_INTS..=SMALL_INTS).contains(&value) {
            return SMALL.with(|small| small[(value + SMALL_INTS) as usize].clone());
        }
        Expr::num(BigRational::from_integer(BigInt::from(value)))
    }

    /// The rational `n/d`. Panics if `d == 0` (a programming error, not input).
    pub fn rational(n: i64, d: i64) -> Expr {
        assert!(d != 0, "rational with zero denominator");
        Expr::num(BigRational::new(BigInt::from(n), BigInt::from(d)))
    }

    pub fn zero() -> Expr {
        Expr::int(0)
    }

    pub fn one() -> Expr {
        Expr::int(1)
    }

    pub fn pi() -> Expr {
        Expr::make(Kind::Pi)
    }

    /// The undefined value ([`Kind::Undefined`]).
    pub fn undefined() -> Expr {
        Expr::make(Kind::Undefined)
    }

    /// Whether this is the undefined value.
    pub fn is_undefined(&self) -> bool {
        matches!(self.kind(), Kind::Undefined)
    }

    /// Whether an undefined value occurs anywhere in the tree. O(1): kept in every node.
    /// (Expressions built by the constructors are undefined as a whole when they contain one.)
    pub fn contains_undefined(&self) -> bool {
        self.0.undefined
    }

    /// A symbol.
    pub fn sym(s: Symbol) -> Expr {
        Expr::make(Kind::Sym(s))
    }

    /// The symbol named `name` (shorthand for `Expr::sym(Symbol::new(name))`).
    pub fn var(name: &str) -> Expr {
        Expr::sym(Symbol::new(name))
    }

    // ----- queries -----------------------------------------------------------------------

    /// The constant, if this is one.
    pub fn as_num(&self) -> Option<&BigRational> {
        match self.kind() {
            Kind::Num(n) => Some(n),
            _ => None,
        }
    }

    /// The symbol, if this is one.
    pub fn as_sym(&self) -> Option<Symbol> {
        match self.kind() {
            Kind::Sym(s) => Some(*s),
            _ => None,
        }
    }

    pub fn is_zero(&self) -> bool {
        self.as_num().is_some_and(Zero::is_zero)
    }

    pub fn is_one(&self) -> bool {
        self.as_num().is_some_and(One::is_one)
    }

    /// The operands of a sum, product or call; empty for atoms; `[base, exponent]` for powers.
    pub fn args(&self) -> Vec<Expr> {
        match self.kind() {
            Kind::Num(_) | Kind::Pi | Kind::Sym(_) | Kind::Undefined => Vec::new(),
            Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => a.to_vec(),
            Kind::Pow(b, e) => vec![b.clone(), e.clone()],
        }
    }

    /// Split a term into its numeric coefficient and the rest: `3*x*y -> (3, x*y)`.
    pub fn split_coefficient(&self) -> (BigRational, Expr) {
        match self.kind() {
            Kind::Num(n) => (n.clone(), Expr::one()),
            Kind::Mul(fs) => match fs[0].as_num() {
                Some(c) => (c.clone(), Expr::mul_sorted(fs[1..].to_vec())),
                None => (BigRational::one(), self.clone()),
            },
            _ => (BigRational::one(), self.clone()),
        }
    }

    /// Every symbol in the expression, sorted and deduplicated.
    pub fn symbols(&self) -> Vec<Symbol> {
        // shared subtrees are walked once (a normal form repeats its kernels in many terms)
        fn walk(e: &Expr, out: &mut Vec<Symbol>, seen: &mut crate::hash::FxHashSet<*const Node>) {
            match e.kind() {
                Kind::Sym(s) => out.push(*s),
                Kind::Num(_) | Kind::Pi | Kind::Undefined => {}
                _ if e.0.symbols == 0 || !seen.insert(Arc::as_ptr(&e.0)) => {}
                Kind::Pow(b, x) => {
                    walk(b, out, seen);
                    walk(x, out, seen);
                }
                Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => a.iter().for_each(|x| walk(x, out, seen)),
            }
        }
        let mut out = Vec::new();
        walk(self, &mut out, &mut Default::default());
        out.sort();
        out.dedup();
        out
    }

    /// Whether some symbol of the expression satisfies `pred`.
    pub fn any_symbol(&self, pred: &dyn Fn(Symbol) -> bool) -> bool {
        match self.kind() {
            Kind::Sym(x) => pred(*x),
            Kind::Num(_) | Kind::Pi | Kind::Undefined => false,
            Kind::Pow(b, e) => b.any_symbol(pred) || e.any_symbol(pred),
            Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => a.iter().any(|x| x.any_symbol(pred)),
        }
    }

    /// Whether `s` occurs in the expression.
    pub fn contains(&self, s: Symbol) -> bool {
        self.contains_bit(s, symbol_bit(s))
    }

    /// Whether `s` may occur in the expression: `false` proves it absent (an O(1) test on a
    /// superset of the symbols kept in every node).
    pub fn may_contain(&self, s: Symbol) -> bool {
        self.0.symbols & symbol_bit(s) != 0
    }

    fn contains_bit(&self, s: Symbol, bit: u128) -> bool {
        if self.0.symbols & bit == 0 {
            return false;
        }
        match self.kind() {
            Kind::Sym(x) => *x == s,
            Kind::Num(_) | Kind::Pi | Kind::Undefined => false,
            Kind::Pow(b, e) => b.contains_bit(s, bit) || e.contains_bit(s, bit),
            Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => a.iter().any(|x| x.contains_bit(s, bit)),
        }
    }

    /// Pre-order visit of every node (shared nodes are visited once per occurrence).
    pub fn visit(&self, f: &mut dyn FnMut(&Expr)) {
        f(self);
        match self.kind() {
            Kind::Num(_) | Kind::Pi | Kind::Sym(_) | Kind::Undefined => {}
            Kind::Pow(b, e) => {
                b.visit(f);
                e.visit(f);
            }
            Kind::Add(a) | Kind::Mul(a) | Kind::Call(_, a) => a.iter().for_each(|x| x.visit(f)),
        }
    }

    /// How many times symbols and `pi` occur in the tree (each occurrence counted, as in the
    /// printed text; saturating at `u32::MAX`). O(1): kept in every node.
    pub fn atom_occurrences(&self) -> usize {
        self.0.atoms as usize
    }

    /// Number of nodes of the tree (each occurrence counted).
    pub fn size(&self) -> usize {
        let mut n = 0;
        self.visit(&mut |_| n += 1);
        n
    }

    /// Rebuild the expression with `f` applied bottom-up to every node (through the light
    /// canonicalising constructors).
    pub fn map_bottom_up(&self, f: &mut dyn FnMut(Expr) -> Expr) -> Expr {
        let rebuilt = match self.kind() {
            Kind::Num(_) | Kind::Pi | Kind::Sym(_) | Kind::Undefined => self.clone(),
            Kind::Add(a) => Expr::add(a.iter().map(|x| x.map_bottom_up(f)).collect()),
            Kind::Mul(a) => Expr::mul(a.iter().map(|x| x.map_bottom_up(f)).collect()),
            Kind::Pow(b, e) => Expr::pow(b.map_bottom_up(f), e.map_bottom_up(f)),
            Kind::Call(func, a) => Expr::call(*func, a.iter().map(|x| x.map_bottom_up(f)).collect()),
        };
        f(rebuilt)
    }

    /// [`Expr::map_bottom_up`] for a pure `f`, remembering the result of each node in
    /// `cache` (shared subtrees, within and across calls with the same `f`, are mapped once).
    pub fn map_bottom_up_cached(&self, f: &mut dyn FnMut(Expr) -> Expr, cache: &mut MapCache) -> Expr {
        if let Some(done) = cache.0.get(self) {
            return done.clone();
        }
        let rebuilt = match self.kind() {
            Kind::Num(_) | Kind::Pi | Kind::Sym(_) | Kind::Undefined => self.clone(),
            Kind::Add(a) => Expr::add(a.iter().map(|x| x.map_bottom_up_cached(f, cache)).collect()),
            Kind::Mul(a) => Expr::mul(a.iter().map(|x| x.map_bottom_up_cached(f, cache)).collect()),
            Kind::Pow(b, e) => Expr::pow(b.map_bottom_up_cached(f, cache), e.map_bottom_up_cached(f, cache)),
            Kind::Call(func, a) => {
                Expr::call(*func, a.iter().map(|x| x.map_bottom_up_cached(f, cache)).collect())
            }
        };
        let done = f(rebuilt);
        cache.0.insert(self.clone(), done.clone());
        done
    }

    /// Replace every occurrence of the symbol `s` by `by`.
    ///
    /// The expression is rebuilt bottom-up through the constructors, and a rebuilt node that
    /// is `s` is replaced too (as [`Expr::map_bottom_up`] would). Subtrees without `s` are
    /// kept as they are: rebuilding a node from its own operands gives the node back (the
    /// constructors' light canonicalisation is idempotent), so skipping them changes nothing.
    pub fn subs(&self, s: Symbol, by: &Expr) -> Expr {
        if !self.contains(s) {
            return self.clone();
        }
        self.subs_rec(s, symbol_bit(s), by)
    }

    fn subs_rec(&self, s: Symbol, bit: u128, by: &Expr) -> Expr {
        if self.0.symbols & bit == 0 {
            return self.clone();
        }
        let rebuilt = match self.kind() {
            Kind::Num(_) | Kind::Pi | Kind::Sym(_) | Kind::Undefined => self.clone(),
            Kind::Add(a) => Expr::add(a.iter().map(|x| x.subs_rec(s, bit, by)).collect()),
            Kind::Mul(a) => Expr::mul(a.iter().map(|x| x.subs_rec(s, bit, by)).collect()),
            Kind::Pow(b, e) => Expr::pow(b.subs_rec(s, bit, by), e.subs_rec(s, bit, by)),
            Kind::Call(func, a) => Expr::call(*func, a.iter().map(|x| x.subs_rec(s, bit, by)).collect()),
        };
        if rebuilt.as_sym() == Some(s) { by.clone() } else { rebuilt }
    }

    // ----- constructors ------------------------------------------------------------------

    /// A sum: flattened, constants folded, zero dropped, terms sorted.
    pub fn add(terms: Vec<Expr>) -> Expr {
        let mut flat = Vec::with_capacity(terms.len());
        let mut constant = Constant::default();
        for t in terms {
            match t.kind() {
                Kind::Undefined => return t,
                Kind::Num(_) => constant.fold(&t, |a, b| a + b),
                Kind::Add(inner) => {
                    for u in inner.iter() {
                        match u.as_num() {
                            Some(_) => constant.fold(u, |a, b| a + b),
                            None => flat.push(u.clone()),
                        }
                    }
                }
                _ => flat.push(t),
            }
        }
        if let Some(c) = constant.into_expr()
            && !c.is_zero()
        {
            flat.push(c);
        }
        match flat.len() {
            0 => Expr::zero(),
            1 => flat.pop().expect("one term"),
            _ => {
                flat.sort_by(term_order);
                Expr::make(Kind::Add(flat.into_boxed_slice()))
            }
        }
    }

    /// A product: flattened, constants folded, one dropped, zero absorbs, factors sorted.
    pub fn mul(factors: Vec<Expr>) -> Expr {
        let mut flat = Vec::with_capacity(factors.len());
        let mut constant = Constant::default();
        for f in factors {
            match f.kind() {
                // before zero absorbs: `0*(1/0)` is undefined
                Kind::Undefined => return f,
                Kind::Num(_) => constant.fold(&f, |a, b| a * b),
                Kind::Mul(inner) => {
                    for u in inner.iter() {
                        match u.as_num() {
                            Some(_) => constant.fold(u, |a, b| a * b),
                            None => flat.push(u.clone()),
                        }
                    }
                }
                _ => flat.push(f),
            }
        }
        match constant.into_expr() {
            Some(c) if c.is_zero() => Expr::zero(),
            Some(c) if !c.is_one() => {
                flat.push(c);
                Expr::sorted_product(flat)
            }
            _ => Expr::sorted_product(flat),
        }
    }

    fn mul_with_coefficient(constant: BigRational, mut flat: Vec<Expr>) -> Expr {
        if !constant.is_one() {
            flat.push(Expr::num(constant));
        }
        Expr::sorted_product(flat)
    }

    /// The product of `flat`: factors free of nested products, at most one constant.
    fn sorted_product(mut flat: Vec<Expr>) -> Expr {
        match flat.len() {
            0 => Expr::one(),
            1 => flat.pop().expect("one factor"),
            _ => {
                flat.sort_by(factor_order);
                Expr::make(Kind::Mul(flat.into_boxed_slice()))
            }
        }
    }

    /// A product of factors already free of constants and nested products.
    fn mul_sorted(factors: Vec<Expr>) -> Expr {
        Expr::mul_with_coefficient(BigRational::one(), factors)
    }

    /// `base ^ exponent`, with `x^1 = x`, `x^0 = 1`, `1^y = 1` and exact folding of a rational
    /// raised to an integer (or to a rational, when the root is exact).
    pub fn pow(base: Expr, exponent: Expr) -> Expr {
        if base.is_undefined() || exponent.is_undefined() {
            return Expr::undefined();
        }
        // `0^e` for a negative constant `e` is a division by zero
        if base.is_zero() && exponent.as_num().is_some_and(Signed::is_negative) {
            return Expr::undefined();
        }
        if exponent.is_one() {
            return base;
        }
        if exponent.is_zero() || base.is_one() {
            return Expr::one();
        }
        if let (Some(b), Some(e)) = (base.as_num(), exponent.as_num())
            && let Some(v) = fold_rational_power(b, e)
        {
            return Expr::num(v);
        }
        // An integer power distributes over a product and multiplies a numeric exponent:
        // `(2*x)^-1 = x^-1/2`, `(x^2)^-1 = x^-2`. Both are identities wherever the left side is
        // defined, and they make `1/(2*x)` read back as the product it was printed from.
        if let Some(n) = exponent.as_num().filter(|n| n.is_integer()) {
            match base.kind() {
                Kind::Mul(fs) => {
                    return Expr::mul(fs.iter().map(|f| Expr::pow(f.clone(), exponent.clone())).collect());
                }
                Kind::Pow(b, a) if a.as_num().is_some() => {
                    let a = a.as_num().expect("numeric exponent");
                    return Expr::pow(b.clone(), Expr::num(a * n));
                }
                _ => {}
            }
        }
        Expr::make(Kind::Pow(base, exponent))
    }

    /// `base ^ n` for an integer `n`.
    pub fn powi(base: Expr, n: i64) -> Expr {
        Expr::pow(base, Expr::int(n))
    }

    /// `sqrt(x)`, represented as `x^(1/2)`.
    pub fn sqrt(x: Expr) -> Expr {
        Expr::pow(x, Expr::rational(1, 2))
    }

    /// `-x`.
    #[allow(clippy::should_implement_trait)] // the operators are implemented too, below
    pub fn neg(x: Expr) -> Expr {
        // `Expr::mul(vec![Expr::int(-1), x])`, built directly where the order is plain: the
        // constant leads a product unless a power of a constant (also ordered among the
        // constants) is there; then through `Expr::mul`
        let constant_like = |f: &Expr| factor_class(base_exp(f).0) == 0;
        match x.kind() {
            Kind::Num(n) => Expr::num(-n),
            Kind::Undefined => x,
            Kind::Mul(fs) => match fs[0].as_num() {
                Some(c) if !fs[1..].iter().any(constant_like) => {
                    let c = -c;
                    if c.is_one() {
                        match fs.len() {
                            2 => fs[1].clone(),
                            _ => Expr::make(Kind::Mul(fs[1..].into())),
                        }
                    } else {
                        let mut factors = Vec::with_capacity(fs.len());
                        factors.push(Expr::num(c));
                        factors.extend(fs[1..].iter().cloned());
                        Expr::make(Kind::Mul(factors.into_boxed_slice()))
                    }
                }
                None if !fs.iter().any(constant_like) => {
                    let mut factors = Vec::with_capacity(fs.len() + 1);
                    factors.push(Expr::int(-1));
                    factors.extend(fs.iter().cloned());
                    Expr::make(Kind::Mul(factors.into_boxed_slice()))
                }
                _ => Expr::mul(vec![Expr::int(-1), x]),
            },
            _ if !constant_like(&x) => Expr::make(Kind::Mul(vec![Expr::int(-1), x].into_boxed_slice())),
            _ => Expr::mul(vec![Expr::int(-1), x]),
        }
    }

    /// `a - b`.
    #[allow(clippy::should_implement_trait)] // the operators are implemented too, below
    pub fn sub(a: Expr, b: Expr) -> Expr {
        Expr::add(vec![a, Expr::neg(b)])
    }

    /// `a / b`, as `a * b^-1`.
    #[allow(clippy::should_implement_trait)] // the operators are implemented too, below
    pub fn div(a: Expr, b: Expr) -> Expr {
        Expr::mul(vec![a, Expr::powi(b, -1)])
    }

    /// A function call, with exact values at the points where they are rational or rational
    /// multiples of `pi` (`sin(0) = 0`, `cos(pi) = -1`, `acos(1) = 0`, `log(1) = 0`, `abs` and
    /// `sign` of a constant; see `fold_call`), and undefined at constants outside the domain
    /// (`log(0)`, `asin(2)`, `tan(pi/2)`, `atan2(0, 0)`) or with an undefined argument.
    /// Panics on a wrong number of arguments: the parser reports that to users.
    pub fn call(func: Func, args: Vec<Expr>) -> Expr {
        assert_eq!(args.len(), func.arity(), "{func} takes {} argument(s)", func.arity());
        if args.iter().any(Expr::is_undefined) {
            return Expr::undefined();
        }
        if let Some(v) = fold_call(func, &args) {
            return v;
        }
        Expr::make(Kind::Call(func, args.into_boxed_slice()))
    }

    /// A call of a one-argument function.
    pub fn call1(func: Func, arg: Expr) -> Expr {
        Expr::call(func, vec![arg])
    }

    pub fn sin(x: Expr) -> Expr {
        Expr::call1(Func::Sin, x)
    }
    pub fn cos(x: Expr) -> Expr {
        Expr::call1(Func::Cos, x)
    }
}

/// The results of [`Expr::map_bottom_up_cached`] for one mapping.
#[derive(Default)]
pub struct MapCache(crate::hash::FxHashMap<Expr, Expr>);

/// The constants of a sum or product folded: the first one kept as it is (its node reused),
/// later ones combined with `op`.
#[derive(Default)]
enum Constant {
    #[default]
    None,
    One(Expr),
    Folded(BigRational),
}

impl Constant {
    fn fold(&mut self, e: &Expr, op: fn(&BigRational, &BigRational) -> BigRational) {
        let n = e.as_num().expect("a constant");
        *self = match std::mem::take(self) {
            Constant::None => Constant::One(e.clone()),
            Constant::One(a) => Constant::Folded(op(a.as_num().expect("a constant"), n)),
            Constant::Folded(a) => Constant::Folded(op(&a, n)),
        };
    }

    /// The folded constant, `None` when there was none.
    fn into_expr(self) -> Option<Expr> {
        match self {
            Constant::None => None,
            Constant::One(e) => Some(e),
            Constant::Folded(n) => Some(Expr::num(n)),
        }
    }
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        self.ptr_eq(other) || (self.0.hash == other.0.hash && self.0.kind == other.0.kind)
    }
}
impl Eq for Expr {}

impl Hash for Expr {
    fn hash<H: Hasher>(&self, state: &mut H) {
        state.write_u64(self.0.hash);
    }
}

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl From<Symbol> for Expr {
    fn from(s: Symbol) -> Expr {
        Expr::sym(s)
    }
}

impl From<i64> for Expr {
    fn from(n: i64) -> Expr {
        Expr::int(n)
    }
}

macro_rules! binop {
    ($tr:ident, $method:ident, $build:expr) => {
        impl std::ops::$tr for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                $build(self, rhs)
            }
        }
        impl std::ops::$tr<&Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                $build(self.clone(), rhs.clone())
            }
        }
        impl std::ops::$tr<&Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                $build(self, rhs.clone())
            }
        }
        impl std::ops::$tr<Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                $build(self.clone(), rhs)
            }
        }
    };
}
binop!(Add, add, |a, b| Expr::add(vec![a, b]));
binop!(Sub, sub, Expr::sub);
binop!(Mul, mul, |a, b| Expr::mul(vec![a, b]));
binop!(Div, div, Expr::div);

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(self)
    }
}
impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_consing_shares_nodes() {
        let a = Expr::var("x") + Expr::var("y");
        let b = Expr::var("y") + Expr::var("x");
        assert!(a.ptr_eq(&b));
    }

    #[test]
    fn light_canonicalisation() {
        let x = Expr::var("x");
        assert_eq!(&x * &Expr::one(), x);
        assert_eq!(&x + &Expr::zero(), x);
        assert!((&x * &Expr::zero()).is_zero());
        assert_eq!(Expr::pow(Expr::int(4), Expr::rational(1, 2)), Expr::int(2));
        assert_eq!(Expr::pow(Expr::int(2), Expr::int(-2)), Expr::rational(1, 4));
        assert_eq!(Expr::pow(Expr::int(0), Expr::int(-1)).as_num(), None);
        assert_eq!(Expr::pow(Expr::int(-8), Expr::rational(1, 3)).as_num(), None);
    }
}
