//! `sin(x - y)` and `cos(x - y)` of many pairs of angles from the `sin` and `cos` of each
//! angle (issue 13, issue 16 item 2): the n-link pendulum's mass matrix and forces take both
//! of `phi_j - phi_k` for every pair `j < k`, `n(n-1)/2` `sincos` calls, where the angle-
//! difference identities need the `n` of the single angles (gravity's `sin(phi_j)` on the
//! tape already).
//!
//! # Accuracy
//!
//! The rewrite changes bits; it bounds the *absolute* error. Let `u = 2^-53`. The platform's
//! `sin` and `cos` are within an ulp, so `sx, cx, sy, cy` (in `[-1, 1]`) are each within `u`
//! of `sin x, cos x, sin y, cos y`. In `sx*cy - cx*sy` the factors' errors add up to at most
//! `u (|cy| + |sx| + |sy| + |cx|) <= 2√2 u`, the two products round by at most
//! `u (|sx cy| + |cx sy|) <= u` (Cauchy–Schwarz: the sum is at most 1) and the subtraction by
//! `u`: within `(2√2 + 2) u < 5u` of the exact `sin(x - y)` for any finite `x`, `y` (the same
//! for `cos`). Today's `sin(x - y)` rounds `x - y` first, by up to `u |x - y|`, then calls:
//! within `u + u (|x| + |y|)` of it, the same order for angles of order 1, and worse for large
//! ones. What is lost is the *relative* accuracy of `sin(x - y)` for tiny differences (`x - y`
//! is exact for `x` near `y`): `sin(x - x)` is `+0` either way, but `cos(x - x)` is `1` within
//! `2u` instead of exactly 1. Hence only where `x` and `y` are inputs (no rounding before the
//! angles, no cancellation the identity could hide) and both terms enter sums of order-1
//! terms (the n-link's entries; tests/angle_differences.rs compares the two tapes).
//!
//! Non-finite values: a NaN or infinite `x` or `y` makes `sx`, … NaN, and the result NaN, as
//! today's `sin(NaN)`, `sin(±inf)`. Finite `x` and `y` whose difference overflows would give a
//! finite result where today's is `sin(±inf) = NaN`: so each angle's `sin` and `cos` enter the
//! products as `sx + (4x)*0` (`4x` is exact below `2^1022` in magnitude and infinite from there,
//! and adding `±0` changes no value: `-0 + -0` is `-0`), NaN for `|x| >= 2^1022`. Below that
//! for both angles, `|x - y| < 2^1023` does not overflow. So the result is NaN wherever today's
//! is, never infinite, and also NaN where an angle is beyond `2^1022 ≈ 4.5e307` rad but the
//! difference fits (a finite but meaningless value today: the spacing of such angles is
//! `2^970` rad); a guard per angle, not per pair (`(x - y)*0`: 3 operations more per pair).
//!
//! # When
//!
//! By counting calls on the tape, never more than today: a pair costs its live `sin`/`cos`
//! nodes (one `sincos` call in either engine when both are there), an angle the ones of its
//! `sin` and `cos` not yet live (gravity's `sin(phi_j)` is free). From all the angles of such
//! differences, the ones that save least are dropped one by one (each dropped angle's pairs keep
//! their calls), and the rest is rewritten only if it needs fewer `sin`/`cos` nodes and no more
//! `sincos` arguments than today.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use super::reciprocals::Graph;
use super::{Node, Value};
use crate::CompileError;
use crate::tape::Op;

/// The calls of a set of `sin`/`cos` nodes: the nodes (each a call of the plain tape) and
/// their distinct arguments (each one `sincos` call in the interpreter and in native code).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Calls {
    nodes: usize,
    arguments: usize,
}

impl Calls {
    fn weight(self) -> usize {
        self.nodes + self.arguments
    }

    fn add(self, other: Calls) -> Calls {
        Calls { nodes: self.nodes + other.nodes, arguments: self.arguments + other.arguments }
    }
}

/// An unordered pair of angles (input nodes), the lower value first.
type Pair = (Value, Value);

/// The difference `x - y` of two distinct inputs that `node` takes the `sin` or `cos` of, and
/// whether it is a `sin`.
fn trig_of_difference(nodes: &[Node], varying: &[bool], node: Node) -> Option<(bool, Value, Value, Value)> {
    let Node::Op(op @ (Op::Sin | Op::Cos), d, _) = node else { return None };
    let Node::Op(Op::Sub, x, y) = nodes[d.0 as usize] else { return None };
    let input = |v: Value| matches!(nodes[v.0 as usize], Node::Input(_));
    (x != y && input(x) && input(y) && varying[d.0 as usize]).then_some((op == Op::Sin, d, x, y))
}

/// The angles whose pairs are rewritten (empty: none), chosen as the module's doc says.
fn chosen_angles(pairs: &BTreeMap<Pair, Calls>, single: &HashMap<(bool, Value), bool>) -> BTreeSet<Value> {
    // the calls an angle adds: its `sin` and `cos` not live yet, and one argument if neither is
    let added = |a: Value| {
        let (sin, cos) = (single.get(&(true, a)) == Some(&true), single.get(&(false, a)) == Some(&true));
        Calls { nodes: usize::from(!sin) + usize::from(!cos), arguments: usize::from(!sin && !cos) }
    };
    let mut angles: BTreeSet<Value> = pairs.keys().flat_map(|&(x, y)| [x, y]).collect();
    loop {
        // the angle whose pairs among the chosen save least against its own calls
        let saving = |a: Value| {
            let kept: usize = pairs
                .iter()
                .filter(|((x, y), _)| (*x == a && angles.contains(y)) || (*y == a && angles.contains(x)))
                .map(|(_, c)| c.weight())
                .sum();
            kept as isize - added(a).weight() as isize
        };
        let Some((worst, s)) = angles.iter().map(|&a| (a, saving(a))).min_by_key(|&(a, s)| (s, a)) else {
            break;
        };
        if s > 0 {
            break;
        }
        angles.remove(&worst);
    }
    let before = pairs.values().fold(Calls::default(), |acc, c| acc.add(*c));
    let after = pairs
        .iter()
        .filter(|((x, y), _)| !(angles.contains(x) && angles.contains(y)))
        .map(|(_, c)| *c)
        .chain(angles.iter().map(|&a| added(a)))
        .fold(Calls::default(), |acc, c| acc.add(c));
    // fewer calls of the plain tape, and no more `sincos` calls: at n = 2 links (4 nodes either
    // way, 3 arguments against 2) the guards and products cost the interpreter more than the
    // `sin` call they save (1,253 against 1,375 instructions per call, callgrind)
    let fewer = after.nodes < before.nodes && after.arguments <= before.arguments;
    if fewer { angles } else { BTreeSet::new() }
}

/// The node graph with `sin(x - y)` as `sx cy - cx sy`, `cos(x - y)` as `cx cy + sx sy` and
/// odd_even_trig's `sin(y - x)` as `-(sx cy - cx sy)`, where `sx`, `cx` are `sin x`, `cos x`
/// guarded (see the module's doc), for the inputs `x`, `y` of the chosen angles; or the graph
/// unchanged. For a builder that shares: each new node is made once.
pub(super) fn angle_differences(
    nodes: &[Node],
    varying: &[bool],
    outputs: &[Value],
) -> Result<Graph, CompileError> {
    let live = super::live_nodes(nodes, outputs);
    // the live sin/cos nodes of each pair and their arguments; the sin/cos of single inputs
    let mut pairs: BTreeMap<Pair, (usize, BTreeSet<Value>)> = BTreeMap::new();
    let mut single: HashMap<(bool, Value), bool> = HashMap::new();
    for (i, node) in nodes.iter().enumerate() {
        if let Some((_, d, x, y)) = trig_of_difference(nodes, varying, *node).filter(|_| live[i]) {
            let entry = pairs.entry((x.min(y), x.max(y))).or_default();
            entry.0 += 1;
            entry.1.insert(d);
        }
        if let Node::Op(op @ (Op::Sin | Op::Cos), a, _) = *node
            && matches!(nodes[a.0 as usize], Node::Input(_))
        {
            *single.entry((op == Op::Sin, a)).or_default() |= live[i];
        }
    }
    let pairs: BTreeMap<Pair, Calls> =
        pairs.into_iter().map(|(p, (n, args))| (p, Calls { nodes: n, arguments: args.len() })).collect();
    let angles = chosen_angles(&pairs, &single);
    if angles.is_empty() {
        return Ok((nodes.to_vec(), varying.to_vec(), outputs.to_vec()));
    }
    let mut rewrite = Rewrite {
        nodes: Vec::with_capacity(nodes.len() + 8 * angles.len() * angles.len()),
        varying: Vec::with_capacity(nodes.len() + 8 * angles.len() * angles.len()),
        made: HashMap::new(),
        constants: HashMap::new(),
    };
    let mut map: Vec<Value> = Vec::with_capacity(nodes.len());
    for (i, node) in nodes.iter().enumerate() {
        let chosen = |x: &Value, y: &Value| angles.contains(x) && angles.contains(y);
        let value = match (trig_of_difference(nodes, varying, *node), negated_sin(nodes, varying, *node)) {
            (Some((sin, _, x, y)), _) if live[i] && chosen(&x, &y) => rewrite.difference(
                if sin { Trig::Sin } else { Trig::Cos },
                map[x.0 as usize],
                map[y.0 as usize],
            )?,
            (_, Some((x, y))) if live[i] && chosen(&x, &y) => {
                rewrite.difference(Trig::NegatedSin, map[x.0 as usize], map[y.0 as usize])?
            }
            // a chosen angle's sin and cos are made together, adjacent: one `sincos` call
            _ if matches!(*node, Node::Op(Op::Sin | Op::Cos, a, _) if angles.contains(&a)) => {
                let Node::Op(op, a, _) = *node else { unreachable!() };
                let (sin, cos) = rewrite.angle(map[a.0 as usize])?;
                if op == Op::Sin { sin } else { cos }
            }
            _ => {
                let node = match *node {
                    Node::Op(op, a, b) => Node::Op(op, map[a.0 as usize], map[b.0 as usize]),
                    other => other,
                };
                rewrite.made_or_push(node, varying[i])?
            }
        };
        map.push(value);
    }
    Ok((rewrite.nodes, rewrite.varying, outputs.iter().map(|o| map[o.0 as usize]).collect()))
}

/// The rewritten graph being built.
struct Rewrite {
    nodes: Vec<Node>,
    varying: Vec<bool>,
    /// The operations this pass made, by operation and operands (commutative ones sorted).
    made: HashMap<(Op, Value, Value), Value>,
    /// The constants by their bits (NaNs apart: each pushed as it comes).
    constants: HashMap<u64, Value>,
}

impl Rewrite {
    fn push(&mut self, node: Node, varying: bool) -> Result<Value, CompileError> {
        let v = Value(u32::try_from(self.nodes.len()).map_err(|_| CompileError::TooLarge)?);
        self.nodes.push(node);
        self.varying.push(varying);
        Ok(v)
    }

    fn is_varying(&self, v: Value) -> bool {
        self.varying[v.0 as usize]
    }

    /// The node, or the equal operation this pass made already (an operation varies where an
    /// operand does, as the builder's own: `varying` is for inputs and constants).
    fn made_or_push(&mut self, node: Node, varying: bool) -> Result<Value, CompileError> {
        match node {
            Node::Op(op, a, b) => self.op(op, a, b),
            Node::Const(c) if !c.is_nan() => self.constant(c),
            other => self.push(other, varying),
        }
    }

    /// The operand of a negation.
    fn negated(&self, v: Value) -> Option<Value> {
        match self.nodes[v.0 as usize] {
            Node::Op(Op::Neg, u, _) => Some(u),
            _ => None,
        }
    }

    /// `op(a, b)`, made once, with a negated operand's sign moved out of products and into
    /// sums by exact identities (the sign of a product is the product of the signs, `a + (-v)`
    /// is `a - v` by definition, as is `a - (-v) = a + v`): `c (w (-s))` added to a sum is
    /// one subtraction, where `-s` (`sin(y - x)` from `sin(x - y)`) was an operation of its
    /// own (the n-link's forces: one per pair).
    fn op(&mut self, op: Op, a: Value, b: Value) -> Result<Value, CompileError> {
        match (op, self.negated(a), self.negated(b)) {
            (Op::Neg, Some(u), _) => return Ok(u),
            (Op::Mul, Some(u), Some(v)) => return self.op(Op::Mul, u, v),
            (Op::Mul, Some(u), None) => {
                let product = self.op(Op::Mul, u, b)?;
                return self.op(Op::Neg, product, product);
            }
            (Op::Mul, None, Some(v)) => {
                let product = self.op(Op::Mul, a, v)?;
                return self.op(Op::Neg, product, product);
            }
            (Op::Add, _, Some(v)) => return self.op(Op::Sub, a, v),
            (Op::Add, Some(u), None) => return self.op(Op::Sub, b, u),
            (Op::Sub, _, Some(v)) => return self.op(Op::Add, a, v),
            // (not `-u - b = -(u + b)`, nor `-u + -v = -(u + v)`: they differ in the sign
            // of a zero, `-0 + 0` against `-(0 + -0)`; `-u + -v` is `-u - v`)
            _ => {}
        }
        let (a, b) = if op.is_commutative() && b < a { (b, a) } else { (a, b) };
        if let Some(v) = self.made.get(&(op, a, b)) {
            return Ok(*v);
        }
        let varying = self.is_varying(a) || self.is_varying(b);
        let v = self.push(Node::Op(op, a, b), varying)?;
        self.made.insert((op, a, b), v);
        Ok(v)
    }

    /// The constant `c`, made once.
    fn constant(&mut self, c: f64) -> Result<Value, CompileError> {
        if let Some(v) = self.constants.get(&c.to_bits()) {
            return Ok(*v);
        }
        let v = self.push(Node::Const(c), false)?;
        self.constants.insert(c.to_bits(), v);
        Ok(v)
    }

    /// `sin x` and `cos x`, made once.
    fn angle(&mut self, x: Value) -> Result<(Value, Value), CompileError> {
        Ok((self.op(Op::Sin, x, x)?, self.op(Op::Cos, x, x)?))
    }

    /// `sin x` and `cos x` for the products: `+ (4x)*0`, NaN for `|x| >= 2^1022` (see the
    /// module's doc), `±0` else, which changes no value.
    fn guarded(&mut self, x: Value) -> Result<(Value, Value), CompileError> {
        let (sin, cos) = self.angle(x)?;
        let (four, zero) = (self.constant(4.0)?, self.constant(0.0)?);
        let scaled = self.op(Op::Mul, x, four)?;
        let guard = self.op(Op::Mul, scaled, zero)?;
        Ok((self.op(Op::Add, sin, guard)?, self.op(Op::Add, cos, guard)?))
    }

    /// `trig` of `x - y` for the inputs `x`, `y`.
    fn difference(&mut self, trig: Trig, x: Value, y: Value) -> Result<Value, CompileError> {
        let ((sx, cx), (sy, cy)) = (self.guarded(x)?, self.guarded(y)?);
        let (p, q) = match trig {
            Trig::Sin | Trig::NegatedSin => (self.op(Op::Mul, sx, cy)?, self.op(Op::Mul, cx, sy)?),
            Trig::Cos => (self.op(Op::Mul, cx, cy)?, self.op(Op::Mul, sx, sy)?),
        };
        match trig {
            Trig::Sin => self.op(Op::Sub, p, q),
            Trig::Cos => self.op(Op::Add, p, q),
            Trig::NegatedSin => {
                let sin = self.op(Op::Sub, p, q)?;
                self.op(Op::Neg, sin, sin)
            }
        }
    }
}

/// What [`Rewrite::difference`] computes: `sin(x - y)`, `cos(x - y)`, or `sin(y - x)` (as
/// `-(sin x cos y - cos x sin y)`, the negation of `sin(x - y)`'s difference, which products and
/// sums absorb; `-0` where that is `+0`, at `x == y`, where odd_even_trig's `(y - x)*0 -
/// sin(x - y)` is `+0`: a zero's sign, the one change of bits beyond the module's bound).
#[derive(Clone, Copy)]
enum Trig {
    Sin,
    Cos,
    NegatedSin,
}

/// `x`, `y` of odd_even_trig's `sin(y - x)`, `(y - x)*0 - sin(x - y)`, of the inputs `x`, `y`.
fn negated_sin(nodes: &[Node], varying: &[bool], node: Node) -> Option<(Value, Value)> {
    let Node::Op(Op::Sub, z, s) = node else { return None };
    let Node::Op(Op::Mul, a, b) = nodes[z.0 as usize] else { return None };
    let is_zero = |v: Value| matches!(nodes[v.0 as usize], Node::Const(c) if c.to_bits() == 0);
    let r = if is_zero(b) {
        a
    } else if is_zero(a) {
        b
    } else {
        return None;
    };
    let (true, _, x, y) = trig_of_difference(nodes, varying, nodes[s.0 as usize])? else { return None };
    matches!(nodes[r.0 as usize], Node::Op(Op::Sub, u, v) if u == y && v == x).then_some((x, y))
}

impl super::TapeBuilder {
    /// A builder as [`TapeBuilder::new`]'s without this pass: its tapes give the bits of
    /// [`TapeBuilder::unoptimised`]'s, the optimised tape the bit-identity tests compare (the
    /// rewrite changes bits within the bound of the module's doc).
    ///
    /// [`TapeBuilder::new`]: super::TapeBuilder::new
    /// [`TapeBuilder::unoptimised`]: super::TapeBuilder::unoptimised
    pub fn without_angle_differences(inputs: crate::Inputs) -> Result<super::TapeBuilder, CompileError> {
        let mut b = super::TapeBuilder::new(inputs)?;
        b.angle_differences = false;
        Ok(b)
    }
}
