//! Trajectories against their boundary conditions, their closed forms and their own derivatives
//! (central differences), and the fixed-period sampler.

use std::f64::consts::FRAC_PI_2;

use eomgen_runtime::trajectory::{Profile, Segment, Setpoint, Trajectory, ViaPath};

/// `(q, qd, qdd)` of `profile` at `t` agree with `expected` to `tolerance`.
fn check_at(what: &str, profile: &Profile, t: f64, expected: (f64, f64, f64), tolerance: f64) {
    let actual = profile.at(t);
    let pairs = [(actual.0, expected.0, "q"), (actual.1, expected.1, "qd"), (actual.2, expected.2, "qdd")];
    for (a, e, name) in pairs {
        assert!((a - e).abs() <= tolerance * e.abs().max(1.0), "{what}: {name}({t}) = {a}, expected {e}");
    }
}

/// The velocity and acceleration of a trajectory are the derivatives of its position (central
/// differences) at `times`; returns the worst disagreement, scaled.
fn derivatives_agree<J: Trajectory<N>, const N: usize>(what: &str, trajectory: &J, times: &[f64]) -> f64 {
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    for &t in times {
        let (before, now, after) = (trajectory.sample(t - h), trajectory.sample(t), trajectory.sample(t + h));
        for j in 0..N {
            let qd = (after.q[j] - before.q[j]) / (2.0 * h);
            let qdd = (after.qd[j] - before.qd[j]) / (2.0 * h);
            let error = ((qd - now.qd[j]).abs() / now.qd[j].abs().max(1.0))
                .max((qdd - now.qdd[j]).abs() / now.qdd[j].abs().max(1.0));
            assert!(
                error < 1e-6,
                "{what}: joint {j} at t = {t}: qd {} vs {qd}, qdd {} vs {qdd}",
                now.qd[j],
                now.qdd[j]
            );
            worst = worst.max(error);
        }
    }
    worst
}

#[test]
fn the_cubic_is_the_textbook_rest_to_rest_polynomial() {
    let (q0, q1, duration) = (0.3, -1.2, 2.5);
    let profile = Profile::cubic(q0, q1, duration);
    for k in 0..=20 {
        let t = duration * k as f64 / 20.0;
        let s = t / duration;
        let dq = q1 - q0;
        let expected = (
            q0 + dq * (3.0 * s * s - 2.0 * s * s * s),
            dq * (6.0 * s - 6.0 * s * s) / duration,
            dq * (6.0 - 12.0 * s) / (duration * duration),
        );
        check_at("cubic", &profile, t, expected, 1e-14);
    }
    assert_eq!(profile.duration(), duration);
}

#[test]
fn the_papers_samples_come_from_its_cubic() {
    // θ1 = 90° (3 (t/5)² − 2 (t/5)³), θ2 = −θ1: the seed paper's table at t = 1, 2, 3, 4 s.
    let motion: Segment<2> = Segment::cubic([0.0, 0.0], [FRAC_PI_2, -FRAC_PI_2], 5.0);
    let theta = [9.36, 31.68, 58.32, 80.64];
    let omega = [17.28, 25.92, 25.92, 17.28];
    let alpha = [12.96, 4.32, -4.32, -12.96];
    for k in 0..4 {
        let setpoint = motion.sample((k + 1) as f64);
        assert!((setpoint.q[0].to_degrees() - theta[k]).abs() < 1e-12, "θ1({}) = {}", k + 1, setpoint.q[0]);
        assert!((setpoint.qd[0].to_degrees() - omega[k]).abs() < 1e-12);
        assert!((setpoint.qdd[0].to_degrees() - alpha[k]).abs() < 1e-12);
        assert_eq!(setpoint.q[1], -setpoint.q[0]);
    }
}

#[test]
fn cubics_and_quintics_meet_their_boundary_conditions() {
    let duration = 1.7;
    let hermite = Profile::cubic_with_velocities(0.4, -0.5, 1.1, 0.8, duration);
    check_at("hermite start", &hermite, 0.0, (0.4, -0.5, hermite.at(0.0).2), 1e-14);
    check_at("hermite end", &hermite, duration, (1.1, 0.8, hermite.at(duration).2), 1e-13);

    let quintic = Profile::quintic_with(0.4, -0.5, 2.0, 1.1, 0.8, -3.0, duration);
    check_at("quintic start", &quintic, 0.0, (0.4, -0.5, 2.0), 1e-14);
    check_at("quintic end", &quintic, duration, (1.1, 0.8, -3.0), 1e-12);

    let rest = Profile::quintic(-0.2, 0.9, duration);
    check_at("rest-to-rest quintic start", &rest, 0.0, (-0.2, 0.0, 0.0), 1e-14);
    check_at("rest-to-rest quintic end", &rest, duration, (0.9, 0.0, 0.0), 1e-13);
    // Halfway: 10/8 − 15/16 + 6/32 = 1/2 of the way, at its fastest, 15/8 Δ/T.
    check_at("rest-to-rest quintic middle", &rest, duration / 2.0, (0.35, 1.875 * 1.1 / duration, 0.0), 1e-13);

    let times: Vec<f64> = (1..40).map(|k| duration * k as f64 / 40.0).collect();
    let segment = Segment::from_profiles([hermite, quintic, rest]);
    let worst = derivatives_agree("profiles", &segment, &times);
    println!("profiles: worst central-difference disagreement {worst:.1e}");
}

#[test]
fn outside_its_time_a_trajectory_holds_its_end_points_at_rest() {
    let motion: Segment<2> = Segment::quintic([0.1, 0.2], [0.5, -0.4], 2.0);
    assert_eq!(motion.sample(-1.0), Setpoint::hold([0.1, 0.2]));
    let after = motion.sample(2.5);
    assert_eq!(after.qd, [0.0, 0.0]);
    assert_eq!(after.qdd, [0.0, 0.0]);
    assert!((after.q[0] - 0.5).abs() < 1e-15 && (after.q[1] + 0.4).abs() < 1e-15);
    // A profile of no duration is already at its end.
    assert_eq!(Profile::cubic(1.0, 2.0, 0.0).at(0.0), (2.0, 0.0, 0.0));
    assert_eq!(Profile::cubic(1.0, 2.0, -1.0).at(3.0), (2.0, 0.0, 0.0));
}

#[test]
fn joints_of_a_segment_with_different_durations_wait_at_their_ends() {
    let segment = Segment::from_profiles([Profile::cubic(0.0, 1.0, 1.0), Profile::cubic(0.0, 2.0, 3.0)]);
    assert_eq!(segment.end(), 3.0);
    let setpoint = segment.sample(2.0);
    assert_eq!((setpoint.q[0], setpoint.qd[0]), (1.0, 0.0));
    assert!(setpoint.qd[1] > 0.0);
}

#[test]
fn a_spline_passes_its_via_points_with_continuous_acceleration() {
    let times: [f64; 5] = [0.0, 0.8, 2.0, 2.5, 4.0];
    let points = [[0.0, 1.0], [0.6, 0.2], [1.4, -0.5], [1.0, 0.3], [0.2, 0.0]];
    let path = ViaPath::spline(times, points).unwrap();
    assert_eq!((path.start(), path.end()), (0.0, 4.0));
    for (t, point) in times.iter().zip(&points) {
        let setpoint = path.sample(*t);
        for (j, (actual, expected)) in setpoint.q.iter().zip(point).enumerate() {
            assert!((actual - expected).abs() < 1e-14, "q{j}({t}) = {actual}, expected {expected}");
        }
    }
    // At rest at both ends (to rounding at the end, where the last cubic is evaluated).
    assert_eq!(path.sample(0.0).qd, [0.0, 0.0]);
    assert!(path.sample(4.0).qd.iter().all(|v| v.abs() < 1e-14), "{:?}", path.sample(4.0).qd);
    let mut worst_jump: f64 = 0.0;
    for &t in &times[1..4] {
        let (left, right) = (path.sample(t - 1e-9), path.sample(t + 1e-9));
        for j in 0..2 {
            let jump = (left.qdd[j] - right.qdd[j]).abs();
            assert!(jump < 1e-6, "q̈{j} jumps by {jump} at t = {t}");
            assert!((left.qd[j] - right.qd[j]).abs() < 1e-6);
            worst_jump = worst_jump.max(jump);
        }
    }
    // Between via points (the jerk jumps at them, which central differences of q̇ would see).
    let samples: Vec<f64> = (0..80).map(|k| 4.0 * (k as f64 + 0.5) / 80.0).collect();
    let worst = derivatives_agree("spline", &path, &samples);
    println!("spline: worst acceleration jump at a via point {worst_jump:.1e} rad/s², derivatives {worst:.1e}");
}

#[test]
fn a_spline_through_points_on_a_cubic_is_that_cubic() {
    // A single rest-to-rest cubic sampled at uneven times: the clamped spline through those
    // samples is the cubic itself (it is C², at rest at both ends).
    let cubic = Profile::cubic(0.2, 1.0, 3.0);
    let times = [0.0, 0.5, 1.7, 2.2, 3.0];
    let points = times.map(|t| [cubic.at(t).0]);
    let path = ViaPath::spline(times, points).unwrap();
    for k in 0..=60 {
        let t = 3.0 * k as f64 / 60.0;
        let (q, qd, qdd) = cubic.at(t);
        let setpoint = path.sample(t);
        assert!((setpoint.q[0] - q).abs() < 1e-13 && (setpoint.qd[0] - qd).abs() < 1e-13, "t = {t}");
        assert!((setpoint.qdd[0] - qdd).abs() < 1e-12, "t = {t}: q̈ {} vs {qdd}", setpoint.qdd[0]);
    }
}

#[test]
fn a_path_with_given_velocities_uses_them() {
    let path = ViaPath::with_velocities([0.0, 1.0, 3.0], [[0.0], [1.0], [0.0]], [[0.0], [0.5], [0.0]]).unwrap();
    assert_eq!(path.sample(1.0).qd, [0.5]);
    assert_eq!(path.velocities()[1], [0.5]);
    assert_eq!(path.times(), &[0.0, 1.0, 3.0]);
    assert_eq!(path.points()[2], [0.0]);
}

#[test]
fn via_points_need_increasing_times() {
    assert!(ViaPath::spline([0.0, 1.0, 1.0], [[0.0], [1.0], [2.0]]).is_none());
    assert!(ViaPath::spline([0.0, 2.0, 1.0], [[0.0], [1.0], [2.0]]).is_none());
    assert!(ViaPath::spline([0.0, f64::NAN], [[0.0], [1.0]]).is_none());
    assert!(ViaPath::spline([0.0], [[0.0]]).is_none());
    assert!(ViaPath::spline([0.0, 1.0], [[0.0], [1.0]]).is_some());
}

#[test]
fn samples_fall_on_the_period_grid_and_include_the_end() {
    let motion = Segment::cubic([0.0], [1.0], 0.5);
    let samples: Vec<(f64, Setpoint<1>)> = motion.samples(1e-3).collect();
    assert_eq!(samples.len(), 501);
    for (k, (t, setpoint)) in samples.iter().enumerate() {
        assert_eq!(*t, k as f64 * 1e-3);
        assert_eq!(*setpoint, motion.sample(*t));
    }
    assert_eq!(samples.last().unwrap().1.q, [1.0]);
    // A period that does not divide the duration stops before the end.
    assert_eq!(motion.samples(0.3).map(|(t, _)| t).collect::<Vec<_>>(), [0.0, 0.3]);
    // A via path starts at its first time.
    let path = ViaPath::spline([1.0, 2.0], [[0.0], [1.0]]).unwrap();
    assert_eq!(path.samples(0.25).map(|(t, _)| t).collect::<Vec<_>>(), [1.0, 1.25, 1.5, 1.75, 2.0]);
    // Degenerate periods end at once.
    assert_eq!(motion.samples(0.0).count(), 1);
    assert_eq!(motion.samples(-1.0).count(), 1);
    assert_eq!(motion.samples(f64::NAN).count(), 0);
}

#[test]
fn trajectories_work_in_f32() {
    let motion: Segment<2, f32> = Segment::cubic([0.0, 0.0], [1.0, -1.0], 2.0);
    let setpoint = motion.sample(1.0);
    assert!((setpoint.q[0] - 0.5).abs() < 1e-6 && (setpoint.qd[0] - 0.75).abs() < 1e-6);
    assert_eq!(motion.samples(0.5f32).count(), 5);
    let path = ViaPath::<1, 3, f32>::spline([0.0, 1.0, 2.0], [[0.0], [1.0], [0.0]]).unwrap();
    assert!((path.sample(1.0).q[0] - 1.0).abs() < 1e-6);
}
