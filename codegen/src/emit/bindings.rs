//! Bindings and blocks: which nodes become named `let`s, in what order, and how a long body is
//! cut into blocks that hand on what later statements read.

use std::collections::{BTreeMap, BTreeSet};

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use super::expression::{Binding, Renderer, joint_trig_name};
use crate::algebra::graph::{Arg, Graph, Id, Node};
use crate::catalogue::Function;

/// Which nodes get a `let`, and their names: the joints' sines and cosines, harmonics, the
/// function's named intermediates, and nodes used more than once (`t1`, `t2`, …). A named `−x`
/// whose `x` has no name binds `x` under the negation's name (`let w3z = -(qd[2] + w2z);`, and
/// `x` is written `-w3z`), so the name survives and nothing extra is computed; and the nodes
/// `also` names: what a loop reads of the values computed before it, and the loops' values
/// whose entries are read after them. An entry of an array (`dtau1_dq[3]`) is never bound.
pub(crate) fn bindings(f: &Function, reachable: &[Id], also: &BTreeSet<Id>) -> BTreeMap<Id, Binding> {
    let graph = &f.graph;
    let own_name = |id: Id| graph.harmonic_name(id).or_else(|| graph.name_of(id).map(str::to_owned));
    let mut uses: BTreeMap<Id, usize> = BTreeMap::new();
    for &id in reachable {
        for operand in graph.operands(id) {
            *uses.entry(operand).or_default() += 1;
        }
    }
    for &id in &f.outputs {
        *uses.entry(id).or_default() += 1;
    }
    let negation_names: BTreeMap<Id, String> = reachable
        .iter()
        .filter_map(|&id| match graph.node(id) {
            Node::Neg(x) if !matches!(graph.node(*x), Node::Input(..) | Node::At(..)) && own_name(*x).is_none() => {
                own_name(id).map(|name| (*x, name))
            }
            _ => None,
        })
        .collect();
    let mut bound = BTreeMap::new();
    let mut temporaries = 0;
    for &id in reachable {
        let binding = match graph.node(id) {
            Node::Cos(_) | Node::Sin(_) => joint_trig_name(graph.node(id)).map(|name| (name, false)),
            Node::Const(_) | Node::Input(..) | Node::At(..) => None,
            _ if negation_names.contains_key(&id) => Some((negation_names[&id].clone(), true)),
            Node::Neg(x) if negation_names.contains_key(x) => None,
            // Negating a name is free inline (`-s12`, `-t1`, `-qd[0]`), and as readable as a new one.
            Node::Neg(a) if bound.contains_key(a) || matches!(graph.node(*a), Node::Input(..) | Node::At(..)) => None,
            _ => own_name(id).map(|name| (name, false)).or_else(|| {
                (uses.get(&id).copied().unwrap_or(0) >= 2 || also.contains(&id)).then(|| {
                    temporaries += 1;
                    (format!("t{temporaries}"), false)
                })
            }),
        };
        if let Some((name, negated)) = binding {
            bound.insert(id, Binding { name, negated });
        }
    }
    bound
}

/// The `let` statements of a function, in evaluation order.
pub(super) fn statements(renderer: &Renderer, reachable: &[Id], outputs: &[Id]) -> Vec<TokenStream> {
    let graph = renderer.graph;
    let mut statements: Vec<TokenStream> = joint_sines_and_cosines(graph, reachable).into_iter().collect();
    let mut lets: Vec<(Id, TokenStream)> = Vec::new();
    for &id in reachable {
        let Some(binding) = renderer.bound.get(&id) else { continue };
        if !matches!(graph.node(id), Node::Cos(_) | Node::Sin(_)) {
            let name = format_ident!("{}", binding.name);
            let definition = Renderer { defining: Some(id), ..*renderer };
            let value = if binding.negated { definition.signed(id).flip().written() } else { definition.value(id) };
            lets.push((id, quote!(let #name = #value;)));
        }
    }
    if lets.len() <= SCOPED_LETS {
        statements.extend(lets.into_iter().map(|(_, statement)| statement));
    } else {
        statements.extend(in_blocks(renderer, lets, outputs));
    }
    statements
}

/// The most `let`s a function body has one after the other; a longer body goes in blocks of
/// [`LETS_PER_BLOCK`] ([`in_blocks`]). Each `let` opens a debug-info scope inside the one
/// before, and LLVM builds them by recursion: a debug build of a function of 14 000 `let`s (the
/// Panda's `forward_dynamics_derivatives`) overflowed rustc's stack.
pub(super) const SCOPED_LETS: usize = 2048;

pub(super) const LETS_PER_BLOCK: usize = 1024;

/// `lets` (each node and its statement, in order) in blocks of [`LETS_PER_BLOCK`]: every block
/// but the last is `let (a, b, …) = { …; (a, b, …) };`, handing on the values that later
/// statements or the `outputs` read, so that scopes nest no deeper than the blocks and one
/// block's `let`s.
pub(super) fn in_blocks(renderer: &Renderer, lets: Vec<(Id, TokenStream)>, outputs: &[Id]) -> Vec<TokenStream> {
    let graph = renderer.graph;
    // The named values an expression reads: the bound nodes it reaches through the inline ones
    // (a joint's sine and cosine are defined before every block).
    let reads = |id: Id| {
        let (mut read, mut stack) = (Vec::new(), graph.operands(id));
        while let Some(operand) = stack.pop() {
            if matches!(graph.node(operand), Node::Cos(_) | Node::Sin(_)) {
                continue;
            }
            if renderer.bound.contains_key(&operand) {
                read.push(operand);
            } else {
                stack.extend(graph.operands(operand));
            }
        }
        read
    };
    // Where each value is read last: a statement's position, or past them all for the outputs.
    let mut last_read: BTreeMap<Id, usize> = BTreeMap::new();
    for (position, &(id, _)) in lets.iter().enumerate() {
        for read in reads(id) {
            last_read.insert(read, position);
        }
    }
    for &output in outputs {
        let read = if renderer.bound.contains_key(&output) { vec![output] } else { reads(output) };
        for id in read {
            last_read.insert(id, usize::MAX);
        }
    }
    let count = lets.len();
    let mut statements = Vec::new();
    for (block, chunk) in lets.chunks(LETS_PER_BLOCK).enumerate() {
        let end = (block + 1) * LETS_PER_BLOCK;
        let body = chunk.iter().map(|(_, statement)| statement);
        if end >= count {
            statements.extend(body.cloned());
            continue;
        }
        let handed: Vec<_> = chunk
            .iter()
            .filter(|(id, _)| last_read.get(id).is_some_and(|&last| last >= end))
            .map(|(id, _)| format_ident!("{}", renderer.bound[id].name))
            .collect();
        statements.push(match handed.as_slice() {
            [one] => quote!(let #one = { #(#body)* #one };),
            _ => quote!(let (#(#handed),*) = { #(#body)* (#(#handed),*) };),
        });
    }
    statements
}

/// The sines and cosines of the joint angles the function needs, first: one `sin_cos` for a
/// single joint, else one `sin_cos_array` for all of them (computed side by side), with `_`
/// where only one of the pair is used.
pub(super) fn joint_sines_and_cosines(graph: &Graph, reachable: &[Id]) -> Option<TokenStream> {
    let has = |want: Node| reachable.iter().any(|&r| *graph.node(r) == want);
    let joints: Vec<usize> = reachable
        .iter()
        .filter_map(|&id| match graph.node(id) {
            Node::Cos(j) | Node::Sin(j) => Some(*j),
            _ => None,
        })
        .collect::<BTreeSet<usize>>()
        .into_iter()
        .collect();
    let name = |node: Node| {
        let used = has(node.clone());
        let name = joint_trig_name(&node).unwrap_or_default();
        if used { format_ident!("{}", name) } else { format_ident!("_") }
    };
    let sines: Vec<_> = joints.iter().map(|&j| name(Node::Sin(j))).collect();
    let cosines: Vec<_> = joints.iter().map(|&j| name(Node::Cos(j))).collect();
    let angles: Vec<_> = joints.iter().map(|&j| Literal::usize_unsuffixed(j)).collect();
    match joints.len() {
        0 => None,
        1 => {
            let (s, c, i) = (&sines[0], &cosines[0], &angles[0]);
            let (has_sin, has_cos) = (has(Node::Sin(joints[0])), has(Node::Cos(joints[0])));
            Some(match (has_sin, has_cos) {
                (true, true) => quote!(let (#s, #c) = Real::sin_cos(q[#i]);),
                (true, false) => quote!(let #s = Real::sin(q[#i]);),
                _ => quote!(let #c = Real::cos(q[#i]);),
            })
        }
        _ => Some(quote!(let ([#(#sines),*], [#(#cosines),*]) = Real::sin_cos_array([#(q[#angles]),*]);)),
    }
}

/// The arguments a function's outputs actually read.
pub(super) fn used_args(graph: &Graph, reachable: &[Id]) -> BTreeSet<Arg> {
    reachable
        .iter()
        .filter_map(|&id| match graph.node(id) {
            Node::Input(arg, _) => Some(*arg),
            Node::Cos(_) | Node::Sin(_) => Some(Arg::Q),
            _ => None,
        })
        .collect()
}
