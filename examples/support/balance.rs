//! The `balance` experiment (see `examples/balance.rs`): `run` writes its files and returns what
//! it found, for the example's `main` and for `tests/experiments.rs`.

use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, SMatrix};

use crate::figures::{BLUE, Chart, GREEN, Legend, ORANGE, PURPLE, RED, Result, SKY, Series};
use eomgen::robots::{cart_pole, puma560};
use eomgen_runtime::Dynamics;
use eomgen_runtime::integrate::{self, State};
use eomgen_runtime::linearise::linearise;
use eomgen_runtime::lqr;

/// The control period, s: a 1 kHz loop, the torque sampled and held between samples.
pub const PERIOD: f64 = 1e-3;
/// The cart-pole's start: the pole 0.25 rad (14°) from upright, everything at rest.
pub const CART_POLE_START: [f64; 2] = [0.0, 0.25];
/// The cart-pole's run, s.
const CART_POLE_DURATION: f64 = 6.0;
/// The PUMA 560's held pose, rad: shoulder and elbow bent, wrist turned, so that gravity loads
/// joints 2, 3 and 5.
pub const PUMA_POSE: [f64; 6] = [0.3, -0.6, 0.9, 0.2, 0.7, -0.4];
/// The PUMA's start: 0.05 rad off the pose at every joint, at rest.
const PUMA_OFFSET: f64 = 0.05;
/// The PUMA's run, s.
const PUMA_DURATION: f64 = 2.0;

/// A state-feedback gain for `u = −K x` on `x[k+1] = A x[k] + B u[k]` minimising
/// `Σ xᵀ Q x + uᵀ R u`, from the runtime's `eomgen_runtime::lqr`, and how well it does.
pub struct Lqr {
    pub gain: DMatrix<f64>,
    /// `‖P − (Q + Aᵀ P A − Aᵀ P B (R + Bᵀ P B)⁻¹ Bᵀ P A)‖max / ‖P‖max`, as the runtime reports it.
    pub residual: f64,
    /// The largest modulus of the closed loop `A − B K`'s eigenvalues (below 1: stable).
    pub spectral_radius: f64,
}

impl Lqr {
    /// The runtime's regulator of `(a, b)`, its closed loop's eigenvalues found by nalgebra.
    fn of<const S: usize, const M: usize>(lqr: &lqr::Lqr<S, M>, a: &[[f64; S]; S], b: &[[f64; M]; S]) -> Lqr {
        let gain = DMatrix::from_fn(M, S, |i, j| lqr.gain[i][j]);
        let closed = DMatrix::from_fn(S, S, |i, j| a[i][j]) - DMatrix::from_fn(S, M, |i, j| b[i][j]) * &gain;
        let spectral_radius = closed.complex_eigenvalues().iter().map(|e| e.norm()).fold(0.0, f64::max);
        Lqr { gain, residual: lqr.residual, spectral_radius }
    }
}

/// One sample of a closed-loop run: time (s), state and the torques applied until the next one.
#[derive(Clone, Copy, Debug)]
pub struct Sample<const N: usize> {
    pub t: f64,
    pub state: State<N>,
    pub tau: [f64; N],
}

/// Simulates `robot` from `start` for `duration` s by RK4 at [`PERIOD`], the torques from
/// `control` at each sample and held until the next, plus `continuous(x)` at every stage of the
/// integration (a compensation acting as fast as the physics).
fn closed_loop<R: Dynamics<N> + Copy, const N: usize>(
    robot: R,
    start: State<N>,
    duration: f64,
    control: impl Fn(&State<N>) -> [f64; N],
    continuous: impl Fn(&State<N>) -> [f64; N],
) -> Vec<Sample<N>> {
    let steps = (duration / PERIOD).round() as usize;
    let mut state = start;
    let mut samples = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        let tau = control(&state);
        samples.push(Sample { t: k as f64 * PERIOD, state, tau });
        state = integrate::rk4_with(robot, &state, PERIOD, |_, stage| {
            let extra = continuous(stage);
            std::array::from_fn(|j| tau[j] + extra[j])
        });
    }
    samples
}

/// The state `x − x₀` as a vector.
fn deviation<const N: usize>(state: &State<N>, pose: &[f64; N]) -> DMatrix<f64> {
    DMatrix::from_fn(2 * N, 1, |i, _| if i < N { state.q[i] - pose[i] } else { state.qd[i - N] })
}

/// What the experiment found; `Display` reports it.
pub struct Summary {
    /// The cart-pole's continuous-time `A` (4 × 4) and `B` (4 × 2) at the upright, from the
    /// generated `forward_dynamics_derivatives`.
    pub cart_pole_linear: cart_pole::Linear,
    /// The largest difference of its `A` and its force column of `B` from the textbook's
    /// ([`textbook_cart_pole`] with the description's masses, length and gravity).
    pub textbook_difference: f64,
    pub cart_pole_lqr: Lqr,
    pub cart_pole: Vec<Sample<2>>,
    pub puma_lqr: Lqr,
    /// The PUMA's run with its Coulomb friction compensated (as if it had none).
    pub puma: Vec<Sample<6>>,
    /// The same run with the Coulomb friction left in: it stalls where `|K e|` no longer
    /// overcomes it.
    pub puma_with_coulomb: Vec<Sample<6>>,
    /// The PUMA's torques that hold [`PUMA_POSE`]: `g(q)`.
    pub puma_hold: [f64; 6],
    pub files: Vec<PathBuf>,
}

impl Summary {
    /// The largest `|x|` of the samples at or after `from` s: the cart-pole's `(|q1|, |q2|)`.
    pub fn cart_pole_after(&self, from: f64) -> (f64, f64) {
        let late = self.cart_pole.iter().filter(|s| s.t >= from);
        late.fold((0.0, 0.0), |(x, angle), s| (x.max(s.state.q[0].abs()), angle.max(s.state.q[1].abs())))
    }

    /// The largest joint error `|q − q₀|` of a PUMA run's samples at or after `from` s, rad.
    pub fn puma_after(run: &[Sample<6>], from: f64) -> f64 {
        let late = run.iter().filter(|s| s.t >= from);
        late.flat_map(|s| (0..6).map(move |j| (s.state.q[j] - PUMA_POSE[j]).abs())).fold(0.0, f64::max)
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let peak_force = self.cart_pole.iter().map(|s| s.tau[0].abs()).fold(0.0, f64::max);
        let (x, angle) = self.cart_pole_after(4.0);
        writeln!(f, "Cart-pole (robots/cart_pole.toml), upright, LQR at 1 kHz from the pole 0.25 rad off:")?;
        writeln!(f, "  linearised A (from forward_dynamics_derivatives), rows q1 q2 q̇1 q̇2:")?;
        for row in &self.cart_pole_linear.a {
            // `+ 0.0` prints −0 (∂q̈/∂q̇ at rest, no friction) as 0.
            writeln!(f, "    [{:9.5} {:9.5} {:9.5} {:9.5}]", row[0] + 0.0, row[1] + 0.0, row[2] + 0.0, row[3] + 0.0)?;
        }
        let b = &self.cart_pole_linear.b;
        writeln!(f, "  B (cart force column): [{:.5}, {:.5}, {:.5}, {:.5}]", b[0][0], b[1][0], b[2][0], b[3][0])?;
        writeln!(
            f,
            "  the textbook cart-pole's A and B (Åström and Murray) differ by {:.1e} at most",
            self.textbook_difference
        )?;
        let gain = &self.cart_pole_lqr.gain;
        writeln!(
            f,
            "  K = [{:.4}, {:.4}, {:.4}, {:.4}]; closed-loop spectral radius {:.6}; Riccati residual {:.1e}",
            gain[(0, 0)],
            gain[(0, 1)],
            gain[(0, 2)],
            gain[(0, 3)],
            self.cart_pole_lqr.spectral_radius,
            self.cart_pole_lqr.residual
        )?;
        writeln!(f, "  peak cart force {peak_force:.2} N; after 4 s: |x| ≤ {x:.2e} m, |pole angle| ≤ {angle:.2e} rad")?;
        let hold = self.puma_hold;
        writeln!(f, "PUMA 560, LQR about a held pose (gravity compensated), 1 kHz, from 0.05 rad off at every joint:")?;
        writeln!(
            f,
            "  holding torques g(q0) = [{:.3}, {:.3}, {:.3}, {:.3}, {:.3}, {:.3}] N·m",
            hold[0], hold[1], hold[2], hold[3], hold[4], hold[5]
        )?;
        writeln!(
            f,
            "  closed-loop spectral radius {:.6}; Riccati residual {:.1e}",
            self.puma_lqr.spectral_radius, self.puma_lqr.residual
        )?;
        writeln!(
            f,
            "  largest joint error, Coulomb friction compensated: {:.2e} rad after 1 s, {:.2e} rad after 1.5 s",
            Summary::puma_after(&self.puma, 1.0),
            Summary::puma_after(&self.puma, 1.5)
        )?;
        writeln!(
            f,
            "  with it left in (up to 26 N·m, which the linear law does not see): {:.2e} rad after 1.5 s",
            Summary::puma_after(&self.puma_with_coulomb, 1.5)
        )?;
        crate::figures::list_files(f, &self.files)
    }
}

/// Runs both studies; writes `balance.svg`, `balance_cart_pole.csv` and `balance_puma.csv` into
/// `out_dir`, samples every 10 ms (50 ms with `short`).
pub fn run(out_dir: &Path, short: bool) -> Result<Summary> {
    std::fs::create_dir_all(out_dir)?;

    // The cart-pole: upright at rest needs no force; only the cart is driven.
    let upright = State::at_rest([0.0; 2]);
    let cart_pole_linear: cart_pole::Linear = linearise(cart_pole::CartPole, &upright, &[0.0; 2]);
    // The description's cart 1 kg, pole 0.1 kg at 0.5 m, gravity 9.81 m/s².
    let (textbook_a, textbook_b) = textbook_cart_pole(1.0, 0.1, 0.5, 9.81);
    let textbook_difference = (0..4)
        .flat_map(|i| (0..4).map(move |j| (i, j)))
        .map(|(i, j)| (cart_pole_linear.a[i][j] - textbook_a[(i, j)]).abs())
        .chain((0..4).map(|i| (cart_pole_linear.b[i][0] - textbook_b[i]).abs()))
        .fold(0.0, f64::max);
    let sampled = cart_pole_linear.discretise(PERIOD);
    let cart_only: [[f64; 1]; 4] = sampled.b.map(|row| [row[0]]);
    // Weights: 10 per m² of cart travel and per rad² of lean, 1 on the rates, 0.01 per N².
    let weights = [[10.0, 0.0, 0.0, 0.0], [0.0, 10.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    let regulator = lqr::dare(&sampled.a, &cart_only, &weights, &[[0.01]])?;
    let cart_pole_lqr = Lqr::of(&regulator, &sampled.a, &cart_only);
    let gain = cart_pole_lqr.gain.clone();
    let cart_pole = closed_loop(
        cart_pole::CartPole,
        State::at_rest(CART_POLE_START),
        CART_POLE_DURATION,
        |state| [-(&gain * deviation(state, &[0.0; 2]))[(0, 0)], 0.0],
        |_| [0.0; 2],
    );

    // The PUMA: held at its pose by g(q0); LQR on the deviation, every joint driven.
    let puma_hold = puma560::gravity(&PUMA_POSE);
    let positions_then_rates: [f64; 12] = std::array::from_fn(|i| if i < 6 { 1e4 } else { 10.0 });
    let regulator = lqr::hold(puma560::Puma560, &PUMA_POSE, &positions_then_rates, &[1.0; 6], PERIOD)?;
    let held = State::at_rest(PUMA_POSE);
    let puma_linear: puma560::Linear = linearise(puma560::Puma560, &held, &puma_hold);
    let sampled = puma_linear.discretise(PERIOD);
    let puma_lqr = Lqr::of(&regulator, &sampled.a, &sampled.b);
    let gain = puma_lqr.gain.clone();
    let start = State::at_rest(PUMA_POSE.map(|q| q + PUMA_OFFSET));
    let control = |state: &State<6>| {
        let correction = -(&gain * deviation(state, &PUMA_POSE));
        std::array::from_fn(|j| puma_hold[j] + correction[j])
    };
    // The description's Coulomb friction, `coulomb · sign(q̇)`, which the linearisation cannot
    // hold (its derivative is zero): an ideal compensator adds it back at every instant.
    let chain = eomgen_codegen::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/puma560.toml")))?;
    let coulomb: Vec<f64> =
        chain.rows_with_joints().filter(|(_, joint)| joint.is_some()).map(|(row, _)| row.friction.coulomb).collect();
    let compensation =
        |state: &State<6>| std::array::from_fn(|j| coulomb[j] * state.qd[j].signum() * f64::from(state.qd[j] != 0.0));
    let puma = closed_loop(puma560::Puma560, start, PUMA_DURATION, control, compensation);
    let puma_with_coulomb = closed_loop(puma560::Puma560, start, PUMA_DURATION, control, |_| [0.0; 6]);

    let every = if short { 50 } else { 10 };
    let svg = out_dir.join("balance.svg");
    crate::figures::save_svg(&svg, &charts(&cart_pole, &puma, &puma_hold, every), 2)?;
    let cart_pole_csv = out_dir.join("balance_cart_pole.csv");
    let rows: Vec<Vec<f64>> = cart_pole
        .iter()
        .step_by(every)
        .map(|s| vec![s.t, s.state.q[0], s.state.q[1], s.state.qd[0], s.state.qd[1], s.tau[0]])
        .collect();
    crate::figures::save_csv(
        &cart_pole_csv,
        &["t_s", "x_m", "angle_rad", "xd_m_s", "angle_rate_rad_s", "force_n"],
        &rows,
    )?;
    let puma_csv = out_dir.join("balance_puma.csv");
    let rows: Vec<Vec<f64>> = puma
        .iter()
        .step_by(every)
        .map(|s| {
            let mut row = vec![s.t];
            row.extend((0..6).map(|j| s.state.q[j] - PUMA_POSE[j]));
            row.extend((0..6).map(|j| s.tau[j] - puma_hold[j]));
            row
        })
        .collect();
    let header = ["t_s", "e1", "e2", "e3", "e4", "e5", "e6", "u1", "u2", "u3", "u4", "u5", "u6"];
    crate::figures::save_csv(&puma_csv, &header, &rows)?;

    Ok(Summary {
        cart_pole_linear,
        textbook_difference,
        cart_pole_lqr,
        cart_pole,
        puma_lqr,
        puma,
        puma_with_coulomb,
        puma_hold,
        files: vec![svg, cart_pole_csv, puma_csv],
    })
}

/// The four panels: the cart-pole's state and force, the PUMA's joint errors and its torques
/// beyond the holding ones.
fn charts(cart_pole: &[Sample<2>], puma: &[Sample<6>], hold: &[f64; 6], every: usize) -> Vec<Chart> {
    let series = |samples: &[Sample<2>], value: fn(&Sample<2>) -> f64| -> Vec<(f64, f64)> {
        samples.iter().step_by(every).map(|s| (s.t, value(s))).collect()
    };
    let state = Chart::new("Cart-pole: upright from 0.25 rad", "t (s)", "m, rad")
        .with(Series::line("cart x (m)", series(cart_pole, |s| s.state.q[0]), BLUE))
        .with(Series::line("pole angle q2 (rad)", series(cart_pole, |s| s.state.q[1]), ORANGE))
        .legend(Legend::UpperRight);
    let force = Chart::new("Cart-pole: the force on the cart (LQR, held 1 ms)", "t (s)", "F (N)")
        .with(Series::line("F", series(cart_pole, |s| s.tau[0]), GREEN))
        .without_legend();
    let colors = [BLUE, ORANGE, GREEN, RED, PURPLE, SKY];
    let mut errors = Chart::new("PUMA 560 (Coulomb friction compensated): joint errors q − q0", "t (s)", "rad")
        .legend(Legend::UpperRight);
    let mut torques =
        Chart::new("PUMA 560: torques beyond gravity's, τ − g(q0)", "t (s)", "N·m").legend(Legend::UpperRight);
    for (j, &color) in colors.iter().enumerate() {
        let error: Vec<(f64, f64)> = puma.iter().step_by(every).map(|s| (s.t, s.state.q[j] - PUMA_POSE[j])).collect();
        let torque: Vec<(f64, f64)> = puma.iter().step_by(every).map(|s| (s.t, s.tau[j] - hold[j])).collect();
        errors = errors.with(Series::line(&format!("joint {}", j + 1), error, color));
        torques = torques.with(Series::line(&format!("joint {}", j + 1), torque, color));
    }
    vec![state, force, errors, torques]
}

/// The textbook cart-pole's linearisation at the upright: a point mass `m` on a massless pole of
/// length `l`, on a cart of mass `M` driven by a force `F`, no friction. With `θ` the pole's
/// angle from upright leaning towards +x, textbooks (Åström and Murray, *Feedback Systems*, 2008,
/// for one) write `ẍ = (F − m g θ) / M` and `θ̈ = ((M + m) g θ − F) / (M l)`. This robot's `q2`
/// leans towards −x, `θ = −q2`, so that `q̈1 = (m g q2 + F) / M`, `q̈2 = ((M + m) g q2 + F) / (M l)`.
/// Returns `(A, B)` for `x = [q1, q2, q̇1, q̇2]`, `B` the force's column.
pub fn textbook_cart_pole(cart: f64, pole: f64, length: f64, g: f64) -> (SMatrix<f64, 4, 4>, [f64; 4]) {
    let mut a = SMatrix::<f64, 4, 4>::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    a[(2, 1)] = pole * g / cart;
    a[(3, 1)] = (cart + pole) * g / (cart * length);
    (a, [0.0, 0.0, 1.0 / cart, 1.0 / (cart * length)])
}
