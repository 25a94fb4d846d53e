//! Functions: one catalogue entry as a Rust function (its doc, signature, body and lints), its
//! batch form over slices, and the types of what it returns.

use std::collections::{BTreeMap, BTreeSet};

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use super::bindings::LETS_PER_BLOCK;
use super::bindings::{bindings, statements, used_args};
use super::expression::{Binding, Renderer, parameter_local};
use super::literal::Scalar;
use super::{format, parse, unparse};
use crate::algebra::graph::{Arg, Graph, Id, Node};
use crate::catalogue::{Dim, Function, Output};

/// The doc line on a function's arguments: which are per joint (`None` without arguments).
pub(super) fn arguments_doc(args: &[Arg]) -> Option<String> {
    let others: Vec<String> =
        args.iter().filter(|arg| !arg.per_joint()).map(|arg| format!("`{}`", arg.name())).collect();
    let but = if others.is_empty() { String::new() } else { format!(" but {}", others.join(" and ")) };
    (!args.is_empty()).then(|| format!(" Arguments{but} are per joint, in the units given at [`DOF`]."))
}

/// The loops of a function that computes derivatives along the directions (the unit vectors
/// of the joints' space, `DIRECTIONS`): the nodes that read a direction, ordered by the range
/// of directions they can depend on (still an evaluation order), one loop over each range. A
/// value read by a later loop, or after the loops (by an entry, [`Node::At`]), is an array over
/// the directions (`dw3x_dq[k]`), zero where it cannot depend on them; the others are the
/// loop's own `let`s.
/// Each loop runs only over the directions its values depend on, so it computes what the
/// derivatives by each direction apart would (a joint moves the links after it, not those
/// before), in one body for all of them.
struct DirectionLoops {
    /// Each loop: its first and last direction and its `let`s.
    loops: Vec<(usize, usize, Vec<Id>)>,
    /// The values kept in arrays over the directions.
    arrays: BTreeSet<Id>,
}

impl DirectionLoops {
    /// `range`: each node that reads a direction, with the directions it can depend on
    /// (`Graph::direction_ranges`).
    fn of(
        f: &Function,
        reachable: &[Id],
        range: &BTreeMap<Id, (usize, usize)>,
        bound: &BTreeMap<Id, Binding>,
        after: &BTreeSet<Id>,
    ) -> DirectionLoops {
        let graph = &f.graph;
        // An operand depends on no direction its user does not (a range is its operands'
        // union), so ordered by range, last direction first then first direction from the
        // back, the lets are still in an evaluation order: one loop for each range.
        let mut lets: Vec<Id> =
            reachable.iter().copied().filter(|id| range.contains_key(id) && bound.contains_key(id)).collect();
        lets.sort_by_key(|id| {
            let (lo, hi) = range[id];
            (hi, std::cmp::Reverse(lo))
        });
        let mut loops: Vec<(usize, usize, Vec<Id>)> = Vec::new();
        let mut loop_of: BTreeMap<Id, usize> = BTreeMap::new();
        for id in lets {
            let (lo, hi) = range[&id];
            match loops.last_mut() {
                Some((l, h, body)) if (*l, *h) == (lo, hi) && body.len() < LETS_PER_BLOCK => body.push(id),
                _ => loops.push((lo, hi, vec![id])),
            }
            loop_of.insert(id, loops.len() - 1);
        }
        // A value read in another loop than its own, or after the loops, through the nodes
        // written inline.
        let mut arrays: BTreeSet<Id> = BTreeSet::new();
        let readers = loops
            .iter()
            .enumerate()
            .flat_map(|(index, (_, _, body))| body.iter().map(move |&id| (Some(index), graph.operands(id))));
        let read_after = after.iter().map(|&id| (None, graph.operands(id)));
        for (reader, read) in readers.chain(read_after) {
            let mut stack = read;
            while let Some(operand) = stack.pop() {
                match loop_of.get(&operand) {
                    Some(&own) if Some(own) == reader => {}
                    Some(_) => {
                        arrays.insert(operand);
                    }
                    None if range.contains_key(&operand) && !bound.contains_key(&operand) => {
                        stack.extend(graph.operands(operand));
                    }
                    None => {}
                }
            }
        }
        DirectionLoops { loops, arrays }
    }

    /// The array a row of a matrix `ids` is, whole: the one holding `x` where entry `j` is
    /// `x`'s `j`th ([`Node::At`]), or zero where `x` depends on no direction `j` (`range`). A
    /// named `−y` is held by `y`'s array, bound to its name ([`bindings`]).
    fn read_whole(
        &self,
        graph: &Graph,
        ids: &[Id],
        range: &BTreeMap<Id, (usize, usize)>,
        bound: &BTreeMap<Id, Binding>,
    ) -> Option<Id> {
        let x = ids.iter().find_map(|&id| match graph.node(id) {
            Node::At(x, _) => Some(*x),
            _ => None,
        })?;
        let (lo, hi) = range[&x];
        let whole = ids.iter().enumerate().all(|(j, &id)| match graph.node(id) {
            Node::At(of, k) => *of == x && *k == j,
            _ => graph.as_constant(id) == Some(0.0) && !(lo..=hi).contains(&j),
        });
        // The name holding `x`: its own, or for a named `−y`, `y`'s, which holds `−y`.
        let holder = match graph.node(x) {
            Node::Neg(y) if bound.get(y).is_some_and(|binding| binding.negated) => *y,
            _ if bound.get(&x).is_some_and(|binding| !binding.negated) => x,
            _ => return None,
        };
        (whole && self.arrays.contains(&holder)).then_some(holder)
    }

    /// The arrays' declarations and the loops.
    fn statements(&self, renderer: &Renderer) -> Vec<TokenStream> {
        let graph = renderer.graph;
        let zero = renderer.scalar.literal(0.0);
        let mut statements = Vec::new();
        for (lo, hi, body) in &self.loops {
            let mut lets = Vec::new();
            for &id in body {
                let binding = &renderer.bound[&id];
                let name = format_ident!("{}", binding.name);
                let definition = Renderer { defining: Some(id), ..*renderer };
                let value = if binding.negated { definition.signed(id).flip().written() } else { definition.value(id) };
                if self.arrays.contains(&id) {
                    statements.push(quote!(let mut #name = [#zero; DOF];));
                    lets.push(quote!(#name[k] = #value;));
                } else {
                    lets.push(quote!(let #name = #value;));
                }
            }
            let reads_direction = body.iter().any(|&id| {
                let mut stack = graph.operands(id);
                while let Some(operand) = stack.pop() {
                    if matches!(graph.node(operand), Node::Input(Arg::Direction, _)) {
                        return true;
                    }
                    if !renderer.bound.contains_key(&operand) {
                        stack.extend(graph.operands(operand));
                    }
                }
                false
            });
            let direction = reads_direction.then(|| quote!(let direction = &DIRECTIONS[k];));
            // Half-open, `lo..hi + 1`: an inclusive range's iterator carries a flag of its own
            // that hides the trip count from LLVM, which then keeps every loop, scalar; with the
            // count in sight it unrolls the loops of two directions and runs those of an even
            // count two directions at a time in SSE2's lanes (BENCHMARKS §17).
            let (lo, end) = (Literal::usize_unsuffixed(*lo), Literal::usize_unsuffixed(hi + 1));
            statements.push(quote! {
                for k in #lo..#end {
                    #direction
                    #(#lets)*
                }
            });
        }
        statements
    }
}

/// The longest function clippy's `too_many_lines` lets by, in lines.
pub(super) const CLIPPY_MAX_LINES: usize = 100;

/// The function's item, formatted; `true` when it uses [`Real`](eomgen_runtime::Real). With
/// `lanes`, the same formula on [`Lanes`](eomgen_runtime::lanes::Lanes) of states, private,
/// named `<name>_lanes`, for the batch form ([`batch`]).
pub(super) fn function(f: &Function, scalar: Scalar, dof: usize, rows: usize, lanes: bool) -> (String, bool) {
    let reachable = f.graph.reachable(&f.outputs);
    let ranges = f.graph.direction_ranges(&reachable);
    let along: BTreeSet<Id> = ranges.keys().copied().collect();
    // After the loops: the entries of their arrays (`dtau1_dq[3]`), and what reads those,
    // none of it along a direction (`Graph::directional` takes no graph with entries).
    let mut reads_entries: BTreeSet<Id> = BTreeSet::new();
    for &id in &reachable {
        if matches!(f.graph.node(id), Node::At(..)) || f.graph.operands(id).iter().any(|op| reads_entries.contains(op))
        {
            reads_entries.insert(id);
        }
    }
    assert!(reads_entries.is_disjoint(&along), "{}: a value along the directions reads an entry", f.name());
    // What a loop reads of the values before it is bound before it, not written in the loop;
    // what the entries read is bound in a loop, an array.
    let read_in_loops: BTreeSet<Id> = reachable
        .iter()
        .filter(|&&id| along.contains(&id))
        .flat_map(|&id| f.graph.operands(id))
        .filter(|op| !along.contains(op))
        .collect();
    let entries_of: BTreeSet<Id> = reads_entries
        .iter()
        .filter_map(|&id| match f.graph.node(id) {
            Node::At(x, _) => Some(*x),
            _ => None,
        })
        .collect();
    let bound = bindings(f, &reachable, &read_in_loops.union(&entries_of).copied().collect());
    // The parameters a function reads are named locals (`mx2`), unless a name is taken.
    let read: BTreeSet<usize> = reachable
        .iter()
        .filter_map(|&id| match f.graph.node(id) {
            Node::Input(Arg::Parameters, i) => Some(*i),
            _ => None,
        })
        .collect();
    let named_parameters =
        !read.is_empty() && read.iter().all(|&i| bound.values().all(|b| b.name != parameter_local(i)));
    let loops = DirectionLoops::of(f, &reachable, &ranges, &bound, &reads_entries);
    let renderer = Renderer {
        graph: &f.graph,
        scalar,
        lanes,
        bound: &bound,
        defining: None,
        named_parameters,
        by_direction: &loops.arrays,
        entry: None,
    };
    let (before, after): (Vec<Id>, Vec<Id>) =
        reachable.iter().copied().filter(|id| !along.contains(id)).partition(|id| !reads_entries.contains(id));
    // What the statements before the loops hand on (`in_blocks`): to the return, the loops,
    // and the statements after them.
    let mut handed: Vec<Id> = f.outputs.iter().copied().filter(|id| !reads_entries.contains(id)).collect();
    handed.extend(&read_in_loops);
    handed.extend(after.iter().flat_map(|&id| f.graph.operands(id)));
    let mut body = statements(&renderer, &before, &handed);
    body.extend(loops.statements(&renderer));
    body.extend(statements(&renderer, &after, &f.outputs));
    if named_parameters {
        let count = Arg::Parameters.len(dof);
        let pattern = (0..count).map(|i| {
            if read.contains(&i) {
                let name = format_ident!("{}", parameter_local(i));
                quote!(#name)
            } else {
                quote!(_)
            }
        });
        body.insert(0, quote!(let [#(#pattern),*] = *parameters;));
    }
    let ty = if lanes { quote!(Lanes) } else { scalar.ty() };
    let used = used_args(&f.graph, &reachable);
    let params = f.args().iter().map(|&arg| {
        let name = if used.contains(&arg) { format_ident!("{}", arg.name()) } else { format_ident!("_{}", arg.name()) };
        match arg {
            Arg::ToolWrench => quote!(#name: &[#ty; 6]),
            Arg::Parameters => quote!(#name: &[#ty; PARAMETERS]),
            Arg::Q | Arg::Qd | Arg::Qdd | Arg::Tau | Arg::Direction => quote!(#name: &[#ty; DOF]),
        }
    });
    let outputs: Vec<TokenStream> = f.outputs.iter().map(|&id| renderer.value(id)).collect();
    let pose = |xs: &[TokenStream]| {
        let (x, y, phi) = (&xs[0], &xs[1], &xs[2]);
        quote!(Pose2 { x: #x, y: #y, phi: #phi })
    };
    let ret = return_type(f.output(), &ty);
    let value = match f.output() {
        Output::Scalar => outputs[0].clone(),
        Output::Vector(_) => quote!([#(#outputs),*]),
        Output::Matrix(r, _) => matrix(&outputs, r.rows(dof, rows)),
        Output::Matrices(count, r, _) => {
            let per_matrix = f.outputs.len() / count;
            let matrices = outputs.chunks(per_matrix).zip(f.outputs.chunks(per_matrix)).map(|(entries, ids)| {
                let per_row = per_matrix / r.rows(dof, rows).max(1);
                let rows = entries.chunks(per_row).zip(ids.chunks(per_row)).map(|(entries, ids)| {
                    match loops.read_whole(&f.graph, ids, &ranges, &bound) {
                        Some(array) => {
                            let name = format_ident!("{}", bound[&array].name);
                            quote!(#name)
                        }
                        None => quote!([#(#entries),*]),
                    }
                });
                quote!([#(#rows),*])
            });
            quote!((#(#matrices),*))
        }
        Output::Pose2 => pose(&outputs),
        Output::Poses2(_) => {
            let poses = outputs.chunks(3).map(pose);
            quote!([#(#poses),*])
        }
        Output::Pose3 => pose_3(&outputs),
        Output::Poses3(_) => {
            let poses = outputs.chunks(12).map(pose_3);
            quote!([#(#poses),*])
        }
    };
    let name = if lanes { format_ident!("{}_lanes", f.name()) } else { format_ident!("{}", f.name()) };
    let lanes_doc = [format!("[`{}`] on [`LANES`] states at once, lane by lane.", f.name())];
    let docs = if lanes { &lanes_doc[..] } else { &f.doc[..] }.iter().map(|line| {
        let line = format!(" {line}");
        quote!(#[doc = #line])
    });
    let uses_trig = reachable
        .iter()
        .any(|&id| matches!(f.graph.node(id), Node::Cos(_) | Node::Sin(_) | Node::Sign(_) | Node::Atan2(..)));
    let locals: Vec<String> =
        if named_parameters { read.iter().map(|&i| parameter_local(i)).collect() } else { Vec::new() };
    let mut names: Vec<&str> = bound.values().map(|b| b.name.as_str()).collect();
    names.extend(locals.iter().map(String::as_str));
    names.extend(f.args().iter().map(|arg| arg.name()));
    let similar = has_similar_names(&names).then(|| {
        quote!(#[allow(clippy::similar_names, reason = "names index joints and entries: `c3m4` and `c23m4`, `t11` and `t101`")])
    });
    // Clippy would pass an array of at most 8 bytes by value; robots keep one signature for all.
    let by_value = (dof * scalar.bytes() <= 8 && !lanes).then(|| {
        quote!(#[allow(clippy::trivially_copy_pass_by_ref, reason = "every robot takes `&[T; DOF]`, as `Dynamics` does")])
    });
    let ranged = (!loops.loops.is_empty()).then(|| {
        quote!(#[allow(clippy::needless_range_loop, reason = "each loop runs over the directions its values depend on, the arrays indexed by direction")])
    });
    let visibility = if lanes { quote!() } else { quote!(pub) };
    let arguments_doc = arguments_doc(f.args()).map(|line| quote!(#[doc = ""] #[doc = #line]));
    let tokens = quote! {
        #(#docs)*
        #arguments_doc
        #[must_use]
        #similar
        #by_value
        #ranged
        #visibility fn #name(#(#params),*) -> #ret {
            #(#body)*
            #value
        }
    };
    let mut item: syn::ItemFn = parse(tokens);
    let mut text = unparse(item.clone());
    let lines = text.lines().filter(|line| !line.starts_with("///") && !line.starts_with("#[")).count();
    if lines > CLIPPY_MAX_LINES {
        item.attrs.push(syn::parse_quote!(#[allow(clippy::too_many_lines, reason = "the formula, unrolled")]));
        text = unparse(item);
    }
    (text, uses_trig)
}

/// The batch form of `f`, `<name>_batch`: slices of states in, the lengths checked, `f`'s lanes
/// form ([`function`] with `lanes`) on [`LANES`] states at a time, the results written into the
/// slice `output`.
pub(super) fn batch(f: &Function, scalar: Scalar, output: &str) -> String {
    let ty = scalar.ty();
    let name = f.name();
    let (batch_name, lanes_name) = (format_ident!("{name}_batch"), format_ident!("{name}_lanes"));
    let args: Vec<_> = f.args().iter().map(|arg| format_ident!("{}", arg.name())).collect();
    let first = &args[0];
    let out = format_ident!("{output}");
    let out_ty = return_type(f.output(), &ty);
    let checks = args[1..].iter().chain([&out]).map(|arg| {
        let label = arg.to_string();
        quote!((#label, #arg.len()))
    });
    let gathered = args.iter().map(|arg| quote!(&lanes::gather(#arg, start)));
    let call = args.iter().map(|arg| format!("&{arg}[k]")).collect::<Vec<_>>().join(", ");
    let summary = format!(
        " [`{name}`] at many states: `{output}[k] = {name}({call})` for every `k`, the same to the last bit, \
         [`LANES`] states at a time."
    );
    let first_label = first.to_string();
    let errors =
        format!(" [`LengthMismatch`] if a slice has not as many states as `{first_label}`; nothing is written then.");
    format(quote! {
        #[doc = #summary]
        #[doc = ""]
        #[doc = " # Errors"]
        #[doc = #errors]
        pub fn #batch_name(#(#args: &[[#ty; DOF]],)* #out: &mut [#out_ty]) -> Result<(), LengthMismatch> {
            LengthMismatch::check(#first.len(), &[#(#checks),*])?;
            for start in (0..#first.len()).step_by(LANES) {
                let values = #lanes_name(#(#gathered),*);
                lanes::scatter(&values, #out, start);
            }
            Ok(())
        }
    })
}

/// Whether clippy's `similar_names` could fire on these names: two of three characters or more
/// where one is the other with a character inserted inside it (`c23`, `cm23`; `t11`, `t101`), or,
/// from four characters, that differ in one place after the first, digits counting as alike
/// (`c3m4`, `c3n4`; `dw2z`, `dw6y`).
pub(super) fn has_similar_names(names: &[&str]) -> bool {
    let names: BTreeSet<&str> = names.iter().copied().filter(|name| name.len() >= 3).collect();
    let digits_alike = |text: &str| text.replace(|c: char| c.is_ascii_digit(), "#");
    let mut masked: BTreeMap<String, char> = BTreeMap::new();
    for name in &names {
        for (at, c) in name.char_indices().skip(1) {
            let (before, after) = (&name[..at], &name[at + c.len_utf8()..]);
            if !after.is_empty() && names.contains(format!("{before}{after}").as_str()) {
                return true;
            }
            let key = format!("{}*{}", digits_alike(before), digits_alike(after));
            if name.len() >= 4
                && let Some(other) = masked.insert(key, c)
                && other != c
                && !(other.is_ascii_digit() && c.is_ascii_digit())
            {
                return true;
            }
        }
    }
    false
}

/// `Pose3 { position: [x, y, z], rotation: [[…]; 3] }` from its 12 flattened outputs.
pub(super) fn pose_3(xs: &[TokenStream]) -> TokenStream {
    let position = &xs[..3];
    let rows = xs[3..12].chunks(3).map(|row| quote!([#(#row),*]));
    quote!(Pose3 { position: [#(#position),*], rotation: [#(#rows),*] })
}

/// A matrix's entries, row-major, as a nested array of `rows` rows.
pub(super) fn matrix(entries: &[TokenStream], rows: usize) -> TokenStream {
    let rows = entries.chunks((entries.len() / rows.max(1)).max(1)).map(|row| quote!([#(#row),*]));
    quote!([#(#rows),*])
}

pub(super) fn return_type(output: Output, ty: &TokenStream) -> TokenStream {
    let dim = |d: Dim| match d {
        Dim::Dof => quote!(DOF),
        Dim::Rows => quote!(ROWS),
        Dim::Parameters => quote!(PARAMETERS),
        Dim::BaseParameters => quote!(BASE_PARAMETERS),
        Dim::Fixed(n) => {
            let n = Literal::usize_unsuffixed(n);
            quote!(#n)
        }
    };
    match output {
        Output::Scalar => quote!(#ty),
        Output::Vector(n) => {
            let n = dim(n);
            quote!([#ty; #n])
        }
        Output::Matrix(rows, cols) => {
            let (rows, cols) = (dim(rows), dim(cols));
            quote!([[#ty; #cols]; #rows])
        }
        // The module's `JointMatrix<T>` where it fits (clippy's `type_complexity` counts a tuple
        // of three nested arrays as too complex).
        Output::Matrices(count, Dim::Dof, Dim::Dof) => {
            let matrices = (0..count).map(|_| quote!(JointMatrix<#ty>));
            quote!((#(#matrices),*))
        }
        Output::Matrices(count, rows, cols) => {
            let (rows, cols) = (dim(rows), dim(cols));
            let matrices = (0..count).map(|_| quote!([[#ty; #cols]; #rows]));
            quote!((#(#matrices),*))
        }
        Output::Pose2 => quote!(Pose2<#ty>),
        Output::Poses2(n) => {
            let n = dim(n);
            quote!([Pose2<#ty>; #n])
        }
        Output::Pose3 => quote!(Pose3<#ty>),
        Output::Poses3(n) => {
            let n = dim(n);
            quote!([Pose3<#ty>; #n])
        }
    }
}
