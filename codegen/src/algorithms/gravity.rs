//! The gravity torques `g(q)`, two ways: by composite first moments (a recursion), or as
//! `∂V/∂q` of the potential energy (what the Lagrange equations say).

use super::crba::{Composites, composites};
use crate::algebra::Ring;
use crate::algebra::vector::{Linear, transpose};
use crate::model::frames::JointFrames;
use crate::model::parameters::Bodies;

/// By composite first moments (friction and armature do not enter): joint `k` holds the weight
/// of everything beyond it, which acts at that composite body's centre of mass, so
/// `τₖ = s_ω · (gₖ × hₖ) − s_v · Mₖ gₖ` with `Mₖ`, `hₖ` the composite body's mass and first
/// moment about joint frame `k`'s origin and `gₖ` the field in its axes. Only the field goes
/// outwards and only first moments come in, so the last joint's angle drops out where the last
/// body's centre of mass is on its axis.
pub fn by_composites<R: Ring>(r: &mut R, frames: &JointFrames, field: [f64; 3]) -> Vec<R::E> {
    let Composites { relatives, bodies: composite } = composites(r, frames, Bodies::Described);
    let mut g = r.vector(field);
    frames
        .joints
        .iter()
        .zip(relatives.iter().zip(&composite))
        .enumerate()
        .map(|(k, (frame, (relative, body)))| {
            g = r.apply(&transpose(&relative.rotation), g);
            for (&gi, axis) in g.iter().zip(["x", "y", "z"]) {
                r.name(gi, || format!("g{}{axis}", k + 1));
            }
            let subspace = frame.joint.subspace();
            let (angular, linear) = (r.vector(subspace.angular), r.vector(subspace.linear));
            let moment = if subspace.turns() { r.cross(g, body.h) } else { r.zero_vector() };
            let weight = r.scale(body.mass, g);
            let (about, along) = (r.dot(angular, moment), r.dot(linear, weight));
            r.sub(about, along)
        })
        .collect()
}

/// `∂V/∂qⱼ` for every joint.
pub fn from_potential<R: Ring>(r: &mut R, potential: R::E, dof: usize) -> Vec<R::E> {
    (0..dof).map(|j| r.d_position(&[potential], j)[0]).collect()
}

#[cfg(test)]
mod tests {
    use eomgen_runtime::chain::Convention;

    use super::*;
    use crate::algorithms::fixtures::{assert_same, ring, spatial_rpr};
    use crate::algorithms::{energy, kinematics};

    #[test]
    fn composite_moments_give_the_gradient_of_the_potential_energy() {
        for convention in [Convention::Standard, Convention::Modified] {
            let chain = spatial_rpr(convention);
            let frames = JointFrames::from_rows(&chain);
            let mut r = ring(&frames);
            let joints = kinematics::joint_poses(&mut r, &frames);
            let v = energy::potential(&mut r, &frames, &joints, chain.gravity);
            let gradient = from_potential(&mut r, v, frames.dof());
            let composite = by_composites(&mut r, &frames, chain.gravity);
            assert_same(&r, &composite, &gradient, 1e-13, "g by composite moments vs ∂V/∂q");
        }
    }
}
