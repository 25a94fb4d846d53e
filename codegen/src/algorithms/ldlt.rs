//! `M x = b` by `M = L D Lᵀ`, unrolled into the graph: no loops, no allocation, one division
//! per joint. Division needs the graph (the canonical form has none), so this one algorithm
//! is written over [`Graph`] alone.

use crate::algebra::graph::{Graph, Id, indexed};

/// `x` with `M x = b` for a symmetric positive definite `m`, each `bᵢ` given as the terms of its
/// sum (so the solve's first sum adds them all at once); the steps are named `d1` (pivots),
/// `inv_d1`, `l21`, `z1` (`L z = b`) and `qdd1` (the solution).
pub fn solve(g: &mut Graph, m: &[Vec<Id>], b: &[Vec<Id>]) -> Vec<Id> {
    let n = m.len();
    let mut l = vec![vec![None::<Id>; n]; n];
    let mut d = Vec::with_capacity(n);
    let mut inv_d = Vec::with_capacity(n);
    for j in 0..n {
        // d_j = M_jj − Σ_k L_jk² d_k
        let mut terms = vec![m[j][j]];
        for k in 0..j {
            let ljk = l[j][k].expect("filled in an earlier column");
            let product = g.mul(&[ljk, ljk, d[k]]);
            terms.push(g.neg(product));
        }
        let dj = g.add(&terms);
        let dj = g.name(dj, || indexed("d", &[j]));
        let one = g.constant(1.0);
        let inv = g.div(one, dj);
        let inv = g.name(inv, || indexed("inv_d", &[j]));
        d.push(dj);
        inv_d.push(inv);
        for i in j + 1..n {
            // L_ij = (M_ij − Σ_k L_ik L_jk d_k) / d_j
            let mut terms = vec![m[i][j]];
            for k in 0..j {
                let (lik, ljk) = (l[i][k].expect("earlier column"), l[j][k].expect("earlier column"));
                let product = g.mul(&[lik, ljk, d[k]]);
                terms.push(g.neg(product));
            }
            let numerator = g.add(&terms);
            let lij = g.mul(&[numerator, inv]);
            l[i][j] = Some(g.name(lij, || indexed("l", &[i, j])));
        }
    }
    // L z = b, then x = L⁻ᵀ D⁻¹ z.
    let mut z: Vec<Id> = Vec::with_capacity(n);
    for i in 0..n {
        let mut terms = b[i].clone();
        for (k, &zk) in z.iter().enumerate().take(i) {
            let product = g.mul(&[l[i][k].expect("below the diagonal"), zk]);
            terms.push(g.neg(product));
        }
        let zi = g.add(&terms);
        z.push(g.name(zi, || indexed("z", &[i])));
    }
    let mut x = vec![None::<Id>; n];
    for i in (0..n).rev() {
        let scaled = g.mul(&[z[i], inv_d[i]]);
        let mut terms = vec![scaled];
        for k in i + 1..n {
            let product = g.mul(&[l[k][i].expect("below the diagonal"), x[k].expect("solved already")]);
            terms.push(g.neg(product));
        }
        let xi = g.add(&terms);
        x[i] = Some(g.name(xi, || indexed("qdd", &[i])));
    }
    x.into_iter().map(|xi| xi.expect("every row solved")).collect()
}
