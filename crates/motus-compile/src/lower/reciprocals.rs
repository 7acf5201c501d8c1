//! Value numbers of the builder's nodes, and the rewrite of quotients by a shared varying
//! divisor into products by one reciprocal (split from lower.rs).

use std::collections::{HashMap, HashSet};

use super::{Node, Value};
use crate::CompileError;
use crate::tape::Op;

/// What decides a value number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum NumberKey {
    Input(u32),
    Const(u64),
    Op(Op, u32, u32),
}

/// The key of `node`, whose operands have the numbers `number`.
pub(super) fn number_key(node: Node, number: &[u32]) -> NumberKey {
    match node {
        Node::Input(k) => NumberKey::Input(k),
        Node::Const(c) => NumberKey::Const(if c.is_nan() { f64::NAN.to_bits() } else { c.to_bits() }),
        Node::Op(op, a, b) => {
            let (x, y) = (number[a.0 as usize], number[b.0 as usize]);
            let (x, y) = if op.is_commutative() && y < x { (y, x) } else { (x, y) };
            NumberKey::Op(op, x, y)
        }
    }
}

/// Nodes, whether each varies, and the outputs.
pub(super) type Graph = (Vec<Node>, Vec<bool>, Vec<Value>);

/// The node graph with `n / d` as `n * (1/d)` wherever the same varying divisor `d` divides
/// two or more values: the spring chain's `k_s*(x1 - x2)*(r - L)/r` and its five siblings
/// share one division by `r` (divisions are the slowest arithmetic, 4–5 times a
/// multiplication's throughput). The divisors are told apart by value numbering (the same
/// operation of the same operands), not by node, so that a builder that does not share
/// (`TapeBuilder::unoptimised`) rewrites the same quotients and computes the same bits, its
/// reciprocal once per use. `n * (1/d)` rounds twice where `n / d` rounds once (within an
/// ulp of each other); both are infinite or NaN at `d = 0`.
pub(super) fn shared_reciprocals(
    nodes: &[Node],
    varying: &[bool],
    outputs: &[Value],
    share: bool,
) -> Result<Graph, CompileError> {
    // value numbers, as the builder's own (recomputed: the graph may come from elsewhere)
    let mut numbers: HashMap<NumberKey, u32> = HashMap::new();
    let mut number = Vec::with_capacity(nodes.len());
    for node in nodes {
        let key = number_key(*node, &number);
        let next = u32::try_from(numbers.len()).map_err(|_| CompileError::TooLarge)?;
        number.push(*numbers.entry(key).or_insert(next));
    }
    let is_one = |v: Value| matches!(nodes[v.0 as usize], Node::Const(c) if c.to_bits() == 1f64.to_bits());
    // live quotients by their divisor's number
    let mut live = vec![false; nodes.len()];
    for o in outputs {
        live[o.0 as usize] = true;
    }
    // the distinct quotients (by number, so that unshared copies count once) of each divisor
    let mut quotients: HashSet<(u32, u32)> = HashSet::new();
    for i in (0..nodes.len()).rev() {
        if let (true, Node::Op(op, a, b)) = (live[i], nodes[i]) {
            live[a.0 as usize] = true;
            live[b.0 as usize] = true;
            if op == Op::Div && varying[b.0 as usize] && !is_one(a) {
                quotients.insert((number[b.0 as usize], number[i]));
            }
        }
    }
    let mut uses: HashMap<u32, usize> = HashMap::new();
    for (divisor, _) in &quotients {
        *uses.entry(*divisor).or_default() += 1;
    }
    if uses.values().all(|&n| n < 2) {
        return Ok((nodes.to_vec(), varying.to_vec(), outputs.to_vec()));
    }
    let mut new_nodes: Vec<Node> = Vec::with_capacity(nodes.len() + 8);
    let mut new_varying: Vec<bool> = Vec::with_capacity(nodes.len() + 8);
    let mut map: Vec<Value> = Vec::with_capacity(nodes.len());
    let mut one: Option<Value> = None;
    let mut reciprocals: HashMap<u32, Value> = HashMap::new();
    let push = |nodes: &mut Vec<Node>, varying: &mut Vec<bool>, node: Node, v: bool| {
        let value = Value(u32::try_from(nodes.len()).map_err(|_| CompileError::TooLarge)?);
        nodes.push(node);
        varying.push(v);
        Ok::<Value, CompileError>(value)
    };
    for (i, node) in nodes.iter().enumerate() {
        let rewritten = match *node {
            Node::Op(Op::Div, a, b)
                if live[i] && varying[b.0 as usize] && !is_one(a) && uses[&number[b.0 as usize]] >= 2 =>
            {
                let one = match one {
                    Some(v) => v,
                    None => *one.insert(push(&mut new_nodes, &mut new_varying, Node::Const(1.0), false)?),
                };
                let d = map[b.0 as usize];
                let r = match reciprocals.get(&number[b.0 as usize]) {
                    Some(r) if share => *r,
                    _ => {
                        let r = push(&mut new_nodes, &mut new_varying, Node::Op(Op::Div, one, d), true)?;
                        reciprocals.insert(number[b.0 as usize], r);
                        r
                    }
                };
                Some(Node::Op(Op::Mul, map[a.0 as usize], r))
            }
            _ => None,
        };
        let node = rewritten.unwrap_or(match *node {
            Node::Op(op, a, b) => Node::Op(op, map[a.0 as usize], map[b.0 as usize]),
            other => other,
        });
        map.push(push(&mut new_nodes, &mut new_varying, node, varying[i])?);
    }
    Ok((new_nodes, new_varying, outputs.iter().map(|o| map[o.0 as usize]).collect()))
}
