//! The expression graph generated code is written from: hash-consed nodes over the inputs q,
//! q̇, q̈ and sin q_j, cos q_j, with constants folded and the operations with 0 and ±1 simplified
//! as they are built. Both forms build into it — the closed form's Horner schemes
//! ([`super::codegen`]) and the unrolled Newton–Euler recursion ([`super::newton_euler`]) — and
//! [`super::codegen`] writes it out as Rust or C.

use std::collections::HashMap;

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(super) enum Node {
    Const(u64),
    /// An input array element: 0 q, 1 qd, 2 qdd; index.
    Input(u8, usize),
    Sin(usize),
    Cos(usize),
    Add(usize, usize),
    Sub(usize, usize),
    Mul(usize, usize),
    Neg(usize),
}

/// The expression graph of one generated function: hash-consed nodes (a repeated subexpression
/// is one node: common-subexpression elimination), with constants folded and the operations
/// with 0 and ±1 simplified as they are built (x·0 = 0, x·1 = x, x·(−1) = −x, x + 0 = x,
/// −(a − b) = b − a, a + (−b) = a − b, ...), so code written for the general case costs only
/// what the model's numbers need.
#[derive(Default)]
pub(super) struct Dag {
    /// The nodes, each after the nodes it reads.
    pub(super) nodes: Vec<Node>,
    index: HashMap<Node, usize>,
}

impl Dag {
    fn intern(&mut self, n: Node) -> usize {
        // Commutative operations are stored in one order, so a·b and b·a are one node.
        let n = match n {
            Node::Add(a, b) if a > b => Node::Add(b, a),
            Node::Mul(a, b) if a > b => Node::Mul(b, a),
            n => n,
        };
        if let Some(&k) = self.index.get(&n) {
            return k;
        }
        self.nodes.push(n.clone());
        self.index.insert(n, self.nodes.len() - 1);
        self.nodes.len() - 1
    }
    /// The constant `x` (−0 is 0).
    pub(super) fn constant(&mut self, x: f64) -> usize {
        let x = if x == 0.0 { 0.0 } else { x };
        self.intern(Node::Const(x.to_bits()))
    }
    /// An input: `array` 0 q, 1 q̇, 2 q̈; element `j`.
    pub(super) fn input(&mut self, array: u8, j: usize) -> usize {
        self.intern(Node::Input(array, j))
    }
    /// sin q_j.
    pub(super) fn sin(&mut self, j: usize) -> usize {
        self.intern(Node::Sin(j))
    }
    /// cos q_j.
    pub(super) fn cos(&mut self, j: usize) -> usize {
        self.intern(Node::Cos(j))
    }
    fn value(&self, k: usize) -> Option<f64> {
        match self.nodes[k] {
            Node::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }
    fn negated(&self, k: usize) -> Option<usize> {
        match self.nodes[k] {
            Node::Neg(x) => Some(x),
            _ => None,
        }
    }
    /// The value of every node at (q, q̇, q̈), in node order (each node after those it reads):
    /// a check of the graph itself, an interpreter of what the generated code computes.
    #[cfg(test)]
    pub(super) fn eval_all(&self, x: [&[f64]; 3]) -> Vec<f64> {
        let mut v: Vec<f64> = Vec::with_capacity(self.nodes.len());
        for node in &self.nodes {
            let y = match *node {
                Node::Const(b) => f64::from_bits(b),
                Node::Input(a, j) => x[a as usize][j],
                Node::Sin(j) => x[0][j].sin(),
                Node::Cos(j) => x[0][j].cos(),
                Node::Add(a, b) => v[a] + v[b],
                Node::Sub(a, b) => v[a] - v[b],
                Node::Mul(a, b) => v[a] * v[b],
                Node::Neg(a) => -v[a],
            };
            v.push(y);
        }
        v
    }
    /// −a.
    pub(super) fn neg(&mut self, a: usize) -> usize {
        if let Some(x) = self.value(a) {
            return self.constant(-x);
        }
        match self.nodes[a] {
            Node::Neg(x) => x,
            Node::Sub(x, y) => self.intern(Node::Sub(y, x)),
            _ => self.intern(Node::Neg(a)),
        }
    }
    /// a·b.
    pub(super) fn mul(&mut self, a: usize, b: usize) -> usize {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(0.0), _) | (_, Some(0.0)) => return self.constant(0.0),
            (Some(1.0), _) => return b,
            (_, Some(1.0)) => return a,
            (Some(x), _) if x < 0.0 => {
                let k = self.constant(-x);
                let p = self.mul(k, b);
                return self.neg(p);
            }
            (_, Some(y)) if y < 0.0 => {
                let k = self.constant(-y);
                let p = self.mul(a, k);
                return self.neg(p);
            }
            _ => {}
        }
        match (self.negated(a), self.negated(b)) {
            (Some(x), Some(y)) => self.mul(x, y),
            (Some(x), None) => {
                let p = self.mul(x, b);
                self.neg(p)
            }
            (None, Some(y)) => {
                let p = self.mul(a, y);
                self.neg(p)
            }
            (None, None) => self.intern(Node::Mul(a, b)),
        }
    }
    /// a + b.
    pub(super) fn add(&mut self, a: usize, b: usize) -> usize {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), _) => return b,
            (_, Some(0.0)) => return a,
            _ => {}
        }
        match (self.negated(a), self.negated(b)) {
            (Some(x), Some(y)) => {
                let s = self.add(x, y);
                self.neg(s)
            }
            (None, Some(y)) => self.sub(a, y),
            (Some(x), None) => self.sub(b, x),
            (None, None) => self.intern(Node::Add(a, b)),
        }
    }
    /// a − b.
    pub(super) fn sub(&mut self, a: usize, b: usize) -> usize {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (Some(0.0), _) => return self.neg(b),
            (_, Some(0.0)) => return a,
            _ => {}
        }
        if a == b {
            return self.constant(0.0);
        }
        match (self.negated(a), self.negated(b)) {
            (_, Some(y)) => self.add(a, y),
            (Some(x), None) => {
                let s = self.add(x, b);
                self.neg(s)
            }
            (None, None) => self.intern(Node::Sub(a, b)),
        }
    }
}
