//! `eomgen identify --payload`: the inertial parameters of a load fixed to the tool, the arm
//! itself known.
//!
//! The torques the arm's own bodies, armature and friction take (the regressor times its
//! described standard parameters) come off the logged ones; what is left is the load's, linear
//! in its ten parameters about the tool frame's origin and in its axes (`XX XY XZ YY YZ ZZ`,
//! kg·m²; `MX MY MZ`, kg·m; `M`, kg; the order of [`parameters::SYMBOLS`]). Its regressor is
//! that of the body the tool rides on, through the linear map that carries a body's parameters
//! from the tool frame into that body's frame ([`Inertial::carried`]). A chain sees only the
//! combinations of the ten that its joints move (a planar arm: the mass, the first moments in
//! the plane and the inertia about the joints' axis); they are grouped as the arm's base
//! parameters are ([`BaseParameters::group`]), at the same random states, and fitted by the
//! same weighted least squares ([`fit_columns`]).

use std::path::Path;

use eomgen_runtime::geometry::MassProperties;
use nalgebra::{DMatrix, DVector};

use super::consistent::Standard;
use super::{DataError, DataProblem, Fit, Identification, Log, Parameters, fit_columns};
use crate::algebra::graph::{Arg, Graph};
use crate::algebra::vector::Linear;
use crate::algebra::{GraphRing, Ring};
use crate::catalogue::identifiable::{self, BaseParameters};
use crate::catalogue::model::Model;
use crate::catalogue::{Generated, Inputs};
use crate::model::frames::Rigid;
use crate::model::parameters::{self, Inertial, PER_JOINT};

/// A load's parameters: the ten of a body.
pub const LOAD: usize = 10;

/// Where the consistent fit of a load starts when no nominal one is given: a ball of 1 kg and
/// 5 cm radius at the tool frame's origin (`I = 2/5 m r²`).
const START: MassProperties = MassProperties { mass: 1.0, com: [0.0; 3], inertia: [1e-3, 1e-3, 1e-3, 0.0, 0.0, 0.0] };

/// The combinations of a load's ten parameters that `model`'s joints move, fitted to the load's
/// torques at `log`'s samples, each estimate named by the parameter it keeps. `nominal` is the
/// load expected, in the tool frame (a datasheet's or a CAD model's; `MassProperties::default()`
/// for none): its combinations are the estimates' `described` values.
pub fn identify_payload(
    model: &Model,
    log: &Log,
    file: &Path,
    fit: Fit,
    nominal: &MassProperties,
) -> Result<Identification, DataError> {
    let error = |problem| DataError { file: file.to_owned(), problem };
    let tool = model.frames.tool();
    let on = tool.on.ok_or_else(|| error(DataProblem::PayloadOnBase))?;
    // The tool frame in the frame the body's standard parameters are given in.
    let carry = carrying(&model.frames.joints[on].report.inverse().then(&tool.placement));
    let regressor = Generated::Regressor.lower(model);
    let dof = model.dof();
    let body = on * PER_JOINT;
    let load_columns = |columns: &[Vec<f64>]| -> Vec<Vec<f64>> {
        (0..LOAD)
            .map(|c| {
                (0..columns[body].len())
                    .map(|row| (0..LOAD).map(|k| columns[body + k][row] * carry[k][c]).sum())
                    .collect()
            })
            .collect()
    };
    let groups = BaseParameters::group(&load_columns(&identifiable::stacked(model, &regressor)));
    let arm = parameters::standard(&model.frames);
    let (qd, qdd) = (log.qd.as_ref().unwrap_or(&log.q), log.qdd.as_ref().unwrap_or(&log.q));
    let p = arm.len();
    let kept: Vec<usize> = groups.kept().collect();
    let mut rows: Vec<f64> = Vec::with_capacity(log.time.len() * dof * kept.len());
    let mut load = Vec::with_capacity(log.time.len() * dof);
    let mut values = Vec::new();
    for s in 0..log.time.len() {
        let inputs = Inputs(&[(Arg::Q, &log.q[s]), (Arg::Qd, &qd[s]), (Arg::Qdd, &qdd[s])]);
        let y = regressor.eval_in(inputs, &mut values);
        for (i, row) in y.chunks(p).enumerate() {
            let taken: f64 = row.iter().zip(&arm).map(|(y, pi)| y * pi).sum();
            load.push(log.tau[s][i] - taken);
            rows.extend(kept.iter().map(|&c| (0..LOAD).map(|k| row[body + k] * carry[k][c]).sum::<f64>()));
        }
    }
    let stacked = DMatrix::from_row_slice(load.len(), kept.len(), &rows);
    let columns = Parameters {
        names: kept.iter().map(|&c| parameters::SYMBOLS[c].to_owned()).collect(),
        formulas: (0..groups.count()).map(|b| groups.formula_named(b, |c| parameters::SYMBOLS[c].to_owned())).collect(),
        described: groups.values(&parameters::inertial(nominal)),
        standard: fit.consistent.then(|| Standard {
            combination: groups.matrix(LOAD),
            start: parameters::inertial(if nominal.mass > 0.0 { nominal } else { &START }).to_vec(),
            bodies: vec![0],
            joints: Vec::new(),
            names: parameters::SYMBOLS[..LOAD].iter().map(|&name| name.to_owned()).collect(),
        }),
    };
    fit_columns(stacked, DVector::from_vec(load), &log.time, dof, fit, columns, file)
}

/// The matrix that carries a body's ten parameters given in the frame `placement` places into
/// the frame it is placed in: column `c` is the body of unit parameter `c` carried
/// ([`Inertial::carried`], linear in them).
fn carrying(placement: &Rigid) -> [[f64; LOAD]; LOAD] {
    let mut graph = Graph::new();
    let mut r = GraphRing { g: &mut graph, dof: 0 };
    let mut columns = [[0.0; LOAD]; LOAD];
    for (c, column) in columns.iter_mut().enumerate() {
        let unit: [f64; LOAD] = std::array::from_fn(|k| f64::from(u8::from(k == c)));
        let [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = unit;
        let body = Inertial {
            mass: r.constant(m),
            h: r.vector([mx, my, mz]),
            ibar: r.matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]),
        };
        let carried = body.carried(&mut r, placement);
        let i = carried.ibar;
        let numbers = [i[0][0], i[0][1], i[0][2], i[1][1], i[1][2], i[2][2], carried.h[0], carried.h[1], carried.h[2]]
            .into_iter()
            .chain([carried.mass]);
        for (entry, id) in column.iter_mut().zip(numbers) {
            *entry = r.as_constant(id).unwrap_or_else(|| unreachable!("constants fold"));
        }
    }
    // Entry [k][c]: how much of the carried body's parameter k a unit of parameter c gives.
    std::array::from_fn(|k| std::array::from_fn(|c| columns[c][k]))
}
