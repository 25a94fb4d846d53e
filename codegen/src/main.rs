//! `eomgen`, the command line: a thin shell over `eomgen_codegen`, which does all the work.
//!
//! Each subcommand is one variant of [`Command`] and one function; a subcommand prints through
//! [`Stdout`] (a closed pipe ends the process quietly, with status 0) and returns
//! `Result<(), Failure>`, and `main` prints a failure to stderr and exits with status 1.

use std::ffi::OsString;
use std::fmt;
use std::io::{self, BufRead, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{ArgAction, Args, Parser, Subcommand, ValueEnum};
use eomgen_codegen::internal::{
    self, Evaluator, Method, Model, Notation, State, joint_letters, short_number, write_if_changed, write_plain,
};
use eomgen_codegen::{Config, Group, Loaded, ReadOptions, Scalar, Selection, Warning};
use eomgen_runtime::chain::{Api, Chain};
use eomgen_runtime::reference::check_planar;

/// Kinematics and dynamics of serial chains, planar or spatial, described by a TOML file (DH rows
/// in either convention, or rows placed by origin and axis) or read from a URDF or an MJCF model:
/// closed forms and unrolled recursions, generated as Rust.
#[derive(Parser)]
#[command(name = "eomgen", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    tree: TreeArgs,
}

/// How a chain is chosen from a URDF's or an MJCF model's tree: options every subcommand takes,
/// used only for a `.urdf` or `.xml` robot.
#[derive(Args)]
#[command(next_help_heading = "URDF and MJCF")]
struct TreeArgs {
    /// The base link (an MJCF body), the chain's fixed end (default: the URDF's root link, MJCF's
    /// world body).
    #[arg(long, global = true, value_name = "LINK")]
    base: Option<String>,
    /// The tip link (an MJCF body or site), whose frame is the tool frame (default: the one leaf
    /// below the base).
    #[arg(long, global = true, value_name = "LINK")]
    tip: Option<String>,
    /// The module name (default: the URDF's robot name or the MJCF `model`, made a valid module
    /// name).
    #[arg(long, global = true, value_name = "NAME")]
    name: Option<String>,
    /// Gravity in the base link's frame, m/s², comma-separated (default: a URDF's 0,0,-9.81, an
    /// MJCF model's `<option gravity>`).
    #[arg(long, global = true, value_delimiter = ',', value_parser = number, allow_hyphen_values = true, num_args = 1)]
    gravity: Vec<f64>,
    /// Accept a link whose inertia no rigid body can have, with a warning (as
    /// `inertia_check = "warn"` does in a TOML link).
    #[arg(long, global = true)]
    inertia_warn: bool,
}

impl TreeArgs {
    fn options(&self) -> Result<ReadOptions, Failure> {
        let gravity = match self.gravity[..] {
            [] => None,
            [x, y, z] => Some([x, y, z]),
            _ => {
                return Err(Failure::Usage {
                    message: format!("--gravity takes 3 numbers, gx,gy,gz; {} were given", self.gravity.len()),
                    help: Some("e.g. --gravity 0,0,-9.81 (m/s², in the base link's frame)".to_owned()),
                });
            }
        };
        Ok(ReadOptions {
            base: self.base.clone(),
            tip: self.tip.clone(),
            name: self.name.clone(),
            gravity,
            inertia_warn: self.inertia_warn,
        })
    }
}

#[derive(Subcommand)]
enum Command {
    /// Validate a robot description and print a short summary of it.
    Check {
        /// The robot description (TOML, URDF or MJCF), e.g. robots/paper_2dof.toml.
        robot: PathBuf,
    },
    /// Evaluate the kinematics and dynamics at one state, or at many (--states); print one line
    /// of JSON per state.
    #[command(after_help = eval_help())]
    Eval(EvalArgs),
    /// Generate the Rust module of one or more robots: to stdout, to a file, or into a folder.
    #[command(after_help = functions_help())]
    Generate(GenerateArgs),
    /// Print the derived equations in closed form: tool FK, M, C, g, energies.
    Equations {
        /// The robot description (TOML, URDF or MJCF).
        robot: PathBuf,
        /// LaTeX (an align* block) instead of plain text.
        #[arg(long)]
        latex: bool,
        /// With the base parameters as symbols (ZZ1R, MX2, …, each written out): M, C and g of a
        /// planar chain as a textbook writes them.
        #[arg(long)]
        symbolic: bool,
    },
    /// Print the operation count of every generated function.
    Ops {
        /// The robot description (TOML, URDF or MJCF).
        robot: PathBuf,
    },
    /// Identify the base parameters from a log of motion and torques: weighted least squares on
    /// the base regressor; prints each estimate with its standard deviation and the fit.
    #[command(after_help = IDENTIFY_HELP)]
    Identify(IdentifyArgs),
    /// Write a periodic motion (CSV) that excites every base parameter, for `identify`: a Fourier
    /// series per joint chosen for the regressor's condition number, starting and ending at rest,
    /// within each joint's range, speed, acceleration and torque limits.
    Excite(ExciteArgs),
    /// Write a robot (a URDF or an MJCF model, say) as a TOML description that generates the same module, its
    /// rows placed by `origin` and `axis`; or, with --dh, as a modified DH table.
    Import {
        /// The robot (URDF, MJCF or TOML).
        robot: PathBuf,
        /// Write a modified (Craig) DH table, its frames put on the joint axes; the rows that no
        /// DH row can place (often the first and the tool's) are written by `origin` and named.
        #[arg(long)]
        dh: bool,
        /// Write to this file instead of stdout.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

/// What `eomgen identify --help` says about the log.
const IDENTIFY_HELP: &str = "\
The log:
  A CSV file with a header: t (or time, s), q1 … qn, tau1 … taun, and optionally qd1 … qdn and
  qdd1 … qddn (together); other columns are ignored. Without qd and qdd, the positions are filtered
  forwards and backwards by a second-order Butterworth low-pass at --cutoff (zero phase, each end
  extended by its odd reflection) and differentiated by central differences; the samples of the
  first and last eight time constants, 8 / (2π cutoff) s, are left out. That needs a steady
  sampling rate. The torques are used as logged.

With --payload, the arm is taken as described and what its torques leave is a load fixed to the
tool: the combinations of its ten parameters (XX XY XZ YY YZ ZZ about the tool frame's origin, in
its axes, MX MY MZ, M) that the chain's joints move are identified: a planar arm's four (ZZ, MX,
MY, M); all ten for the seed paper's three-joint spatial arm.

Before the fit, on request:
  --period T averages a log of a periodic motion over its whole periods, sample by sample (the
  noise falls as 1/√periods), and estimates velocities round the one mean period, leaving none
  out; T must be a whole number of sample steps. --decimate K keeps one sample in K, after the
  regressor and the torques alike have gone through one zero-phase low-pass at 0.8 of the kept
  rate's Nyquist frequency (parallel filtering), so that what the kept rate cannot carry, a
  drive's ripple or a fast log's noise, is taken out rather than aliased.

What it prints:
  Each base parameter (the standard parameter it keeps, and its combination of standard
  parameters) identified, its standard deviation and the description's value; the condition
  number of the weighted stacked regressor; each joint's residual RMS. --json writes the same
  as JSON, --plot the measured and predicted torques as SVG.";

#[derive(Args)]
struct IdentifyArgs {
    /// The robot description (TOML, URDF or MJCF).
    robot: PathBuf,
    /// The log (CSV).
    data: PathBuf,
    /// The low-pass filter's cut-off, Hz, where velocities are estimated from positions.
    #[arg(long, default_value_t = 20.0, value_parser = number)]
    cutoff: f64,
    /// The period of the logged motion, s: average the log over its whole periods first.
    #[arg(long, value_name = "SECONDS", value_parser = number)]
    period: Option<f64>,
    /// Identify a payload fixed to the tool, the arm as described: the combinations of its ten
    /// parameters (about the tool frame's origin, in its axes) that the chain's joints move.
    #[arg(long)]
    payload: bool,
    /// Also find standard parameters every body of which can exist (its pseudo-inertia positive
    /// definite) that reproduce the fit.
    #[arg(long)]
    consistent: bool,
    /// Keep one sample in this many, the regressor and the torques filtered alike first.
    #[arg(long, value_name = "K", default_value = "1")]
    decimate: std::num::NonZeroUsize,
    /// Write the result as JSON to this file.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Write measured against predicted torques as SVG to this file.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

#[derive(Args)]
struct ExciteArgs {
    /// The robot description (TOML, URDF or MJCF).
    robot: PathBuf,
    /// The period of the motion, s.
    #[arg(long, default_value_t = 10.0, value_parser = number)]
    period: f64,
    /// Harmonics per joint.
    #[arg(long, default_value_t = 5)]
    harmonics: usize,
    /// Samples per second.
    #[arg(long, default_value_t = 100.0, value_parser = number)]
    rate: f64,
    /// The pose the motion starts and ends at, at rest, comma-separated (rad, m); the middle of
    /// each joint's range by default.
    #[arg(long, value_delimiter = ',', value_parser = number, allow_hyphen_values = true, action = ArgAction::Set)]
    start: Vec<f64>,
    /// Each joint's largest speed, comma-separated (rad/s, m/s); 0 for none. Without it, the
    /// description's (`max_velocity`, a URDF's `<limit velocity>`).
    #[arg(long, value_delimiter = ',', value_parser = number, action = ArgAction::Set)]
    velocity: Vec<f64>,
    /// Each joint's largest acceleration, comma-separated (rad/s², m/s²); 0 for none.
    #[arg(long, value_delimiter = ',', value_parser = number, action = ArgAction::Set)]
    acceleration: Vec<f64>,
    /// Each joint's largest torque (force) by the inverse dynamics, comma-separated (N·m, N); 0
    /// for none. Without it, the description's (`max_effort`, a URDF's `<limit effort>`).
    #[arg(long, value_delimiter = ',', value_parser = number, action = ArgAction::Set)]
    effort: Vec<f64>,
    /// A narrower range for one joint, `J=LOWER:UPPER` (J from 1; rad, m); may be repeated.
    #[arg(long, value_name = "J=LOWER:UPPER")]
    range: Vec<String>,
    /// Use this fraction (0 to 1) of every limit: ranges narrowed about their middles, speeds,
    /// accelerations and torques scaled.
    #[arg(long, default_value_t = 1.0, value_parser = number)]
    fraction: f64,
    /// Write the motion to this file instead of stdout.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

/// What `eomgen eval --help` says about the states and the output: the keys of the catalogue's
/// functions listed from it (docs/cli.md has the same table, checked against this).
fn eval_help() -> String {
    format!("{EVAL_STATES}\n{EVAL_RECORD}{}", internal::eval_keys_help())
}

/// The states `eomgen eval` reads.
const EVAL_STATES: &str = "\
States:
  --q, --qd, --qdd give one state; each is DOF numbers separated by commas (spaces after a comma
  are allowed: --q 0.1,0.2 or --q \"0.1, 0.2\" or --q 0.1, 0.2). Each flag may be given once.
  --tool-wrench fx,fy,fz,mx,my,mz is a load on the robot at its tool (N, N·m; base axes, about the
  tool frame's origin), zero when omitted: the _loaded keys are computed with it.
  --states FILE (- for standard input) gives many: one JSON object per line,
  {\"q\": [..], \"qd\": [..], \"qdd\": [..], \"tool_wrench\": [..]}, all but q optional (zero);
  blank lines are skipped.
  The equations are derived once, and each result is printed as soon as its line is read.
  A position outside its joint's limits is evaluated, with a warning on stderr.
";

/// The keys of `eomgen eval`'s output before the functions' values.
const EVAL_RECORD: &str = "\
Output: one JSON object per state, on one line, with these keys in this order
(n = dof; revolute joints in rad, rad/s, N·m; prismatic ones in m, m/s, N):
  robot           the description's name
  method          \"reference\" or \"symbolic\" (--method)
  planar          true for the planar API (the chain moves in the base x–y plane), false for
                  the spatial API
  dof             n, the number of joint variables
  q, qd, qdd      the state evaluated (n numbers each), zeros filled in
  tool_wrench     the load at the tool (6 numbers), zeros filled in
";

#[derive(Args)]
struct GenerateArgs {
    /// Robot descriptions (TOML, URDF or MJCF).
    #[arg(required = true)]
    robots: Vec<PathBuf>,
    /// Write the one robot's module to this file instead of stdout.
    #[arg(short, long, conflicts_with = "out_dir")]
    output: Option<PathBuf>,
    /// Write each robot's module to DIR/NAME.rs, NAME being its description's name.
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
    /// Emit f32 code instead of f64.
    #[arg(long)]
    f32: bool,
    /// Emit only these functions: names or groups, comma-separated (every function by default;
    /// the groups are listed below).
    #[arg(long, value_delimiter = ',', value_name = "NAMES", num_args = 1)]
    functions: Option<Vec<String>>,
}

/// What `eomgen generate --help` says of `--functions`: each group and its functions, from the
/// catalogue.
fn functions_help() -> String {
    let mut text = String::from("Functions (--functions), by group; a module has every one unless told:\n");
    for group in Group::ALL {
        let names: Vec<&str> = group.selection().entries().map(|entry| entry.name()).collect();
        text += &format!("  {:<15} {}\n", group.name(), names.join(", "));
    }
    text += "  all             every function above\n";
    text
}

#[derive(Args)]
struct EvalArgs {
    /// The robot description (TOML, URDF or MJCF).
    robot: PathBuf,
    /// Joint positions, comma-separated: rad for revolute joints, m for prismatic ones.
    #[arg(long, value_delimiter = ',', value_parser = number, allow_hyphen_values = true, action = ArgAction::Set)]
    #[arg(required_unless_present = "states")]
    q: Vec<f64>,
    /// Joint velocities (rad/s, m/s); zero when omitted.
    #[arg(long, value_delimiter = ',', value_parser = number, allow_hyphen_values = true, action = ArgAction::Set)]
    qd: Vec<f64>,
    /// Joint accelerations (rad/s², m/s²); zero when omitted.
    #[arg(long, value_delimiter = ',', value_parser = number, allow_hyphen_values = true, action = ArgAction::Set)]
    qdd: Vec<f64>,
    /// A wrench on the robot at its tool, `fx,fy,fz,mx,my,mz` (N, N·m; base axes, about the
    /// tool frame's origin), for the `_loaded` keys; zero when omitted.
    #[arg(long, value_delimiter = ',', value_parser = number, allow_hyphen_values = true, action = ArgAction::Set)]
    tool_wrench: Vec<f64>,
    /// Read the states from FILE (- for standard input), one JSON object per line.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["q", "qd", "qdd", "tool_wrench"])]
    states: Option<PathBuf>,
    /// Which engine computes the numbers.
    #[arg(long, value_enum, default_value_t = Engine::Reference)]
    method: Engine,
    /// The interface to evaluate: `spatial` gives any chain the spatial output (no `tool_pose`,
    /// a 6-row `jacobian`), so that a script comparing random chains with another library sees
    /// one shape; `planar` asks for the planar one, an error for a spatial chain. The
    /// description's own by default.
    #[arg(long, value_enum)]
    api: Option<Interface>,
    /// No warnings of positions outside the joints' limits.
    #[arg(long)]
    quiet: bool,
}

/// `--api`: [`Api`] for the command line.
#[derive(Clone, Copy, ValueEnum)]
enum Interface {
    /// `tool_pose` {x, y, phi} and a 3-row `jacobian`; only for a chain that moves in the plane.
    Planar,
    /// The tool frame's pose in `tool_transform` and a 6-row `jacobian`; for every chain.
    Spatial,
}

/// `--method`: [`Method`] for the command line.
#[derive(Clone, Copy, ValueEnum)]
enum Engine {
    /// The runtime's generic algorithms (FK, RNEA, CRBA).
    Reference,
    /// The closed-form equations eomgen derives.
    Symbolic,
}

/// The flags whose value is a list of numbers.
const LIST_FLAGS: [&str; 4] = ["--q", "--qd", "--qdd", "--tool-wrench"];

/// One number of a `--q`/`--qd`/`--qdd`/`--tool-wrench` list; spaces around it are allowed.
fn number(text: &str) -> Result<f64, String> {
    let text = text.trim();
    if text.is_empty() {
        return Err("an empty value: two commas in a row, or a comma at the end".to_owned());
    }
    let value: f64 = text.parse().map_err(|_| format!("`{text}` is not a number"))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("`{text}` is not a finite number, and every value must be one"))
    }
}

/// The arguments, with a list that the shell split after a comma joined back: `--q 0.1, 0.2`
/// (the words `0.1,` and `0.2`) becomes `--q 0.1,0.2`, as does `--q 0.1 ,0.2`.
fn joined_lists(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    let mut joined: Vec<OsString> = Vec::new();
    // Whether the last argument kept is the value of a list flag, and whether it is such a flag.
    let (mut in_list, mut flag_before) = (false, false);
    for arg in args {
        let text = arg.to_string_lossy().into_owned();
        if in_list
            && let Some(last) = joined.last_mut()
            && (last.to_string_lossy().ends_with(',') || text.starts_with(','))
        {
            last.push(&arg);
            continue;
        }
        in_list = flag_before || LIST_FLAGS.iter().any(|flag| text.starts_with(&format!("{flag}=")));
        flag_before = LIST_FLAGS.contains(&text.as_str());
        joined.push(arg);
    }
    joined
}

fn main() -> ExitCode {
    let cli = Cli::parse_from(joined_lists(std::env::args_os()));
    let mut out = Stdout(io::stdout().lock());
    let result = cli.tree.options().and_then(|options| {
        let options = &options;
        match &cli.command {
            Command::Check { robot } => check(robot, options, &mut out),
            Command::Eval(args) => eval(args, options, &mut out),
            Command::Generate(args) => generate(args, options, &mut out),
            Command::Equations { robot, latex, symbolic } => equations(robot, options, *latex, *symbolic, &mut out),
            Command::Ops { robot } => ops(robot, options, &mut out),
            Command::Identify(args) => identify(args, options, &mut out),
            Command::Excite(args) => excite(args, options, &mut out),
            Command::Import { robot, dh, output } => import(robot, options, *dh, output.as_deref(), &mut out),
        }
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("{failure}");
            ExitCode::FAILURE
        }
    }
}

/// Standard output for a reader that may stop early: when it closes the pipe
/// (`eomgen … | head`), the command ends there, quietly and with success.
struct Stdout(io::StdoutLock<'static>);

impl Stdout {
    /// Writes `text` and flushes it, so that a reader sees each line as it is printed.
    fn print(&mut self, text: &str) -> Result<(), Failure> {
        match self.0.write_all(text.as_bytes()).and_then(|()| self.0.flush()) {
            Ok(()) => Ok(()),
            Err(error) if error.kind() == io::ErrorKind::BrokenPipe => std::process::exit(0),
            Err(error) => {
                Err(Failure::Usage { message: format!("cannot write to standard output: {error}"), help: None })
            }
        }
    }
}

/// Why a subcommand failed.
enum Failure {
    /// The robot description is wrong; rendered against its text.
    Description(eomgen_codegen::Error),
    /// The command line is wrong in a way clap cannot see.
    Usage { message: String, help: Option<String> },
    /// A log for `identify` is wrong, or cannot identify the parameters.
    Data(internal::DataError),
}

impl From<eomgen_codegen::Error> for Failure {
    fn from(error: eomgen_codegen::Error) -> Failure {
        Failure::Description(error)
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Description(error) => write!(f, "{error}"),
            Failure::Usage { message, help } => write_plain(f, message, help.as_deref()),
            Failure::Data(error) => write!(f, "{error}"),
        }
    }
}

/// Loads the description `robot`, printing its warnings on standard error: what every
/// subcommand that reads one description does first.
fn load(robot: &Path, options: &ReadOptions) -> Result<Chain, Failure> {
    let Loaded { chain, warnings, .. } = eomgen_codegen::read(robot, options)?.without_accepted();
    print_warnings(&warnings);
    Ok(chain)
}

/// Each warning on standard error, followed by a blank line, as rustc shows them.
fn print_warnings(warnings: &[Warning]) {
    for warning in warnings {
        eprintln!("{warning}\n");
    }
}

/// `eomgen check ROBOT`: validate and summarise; what the description accepts knowingly
/// (`inertia_check = "accept"`) is shown too, as notes among its warnings.
fn check(robot: &Path, options: &ReadOptions, out: &mut Stdout) -> Result<(), Failure> {
    let Loaded { chain, warnings, tree } = eomgen_codegen::read(robot, options)?;
    print_warnings(&warnings);
    let note = tree.as_ref().map_or("", internal::urdf_gravity_note);
    out.print(&internal::summary(&chain, note))?;
    match tree {
        Some(reading) => out.print(&internal::urdf_summary(&reading)),
        None => Ok(()),
    }
}

/// `eomgen import ROBOT [--dh] [-o FILE]`: the robot as a TOML description.
fn import(
    robot: &Path,
    options: &ReadOptions,
    dh: bool,
    output: Option<&Path>,
    out: &mut Stdout,
) -> Result<(), Failure> {
    let mut chain = load(robot, options)?;
    let source = robot.file_name().map(|name| name.to_string_lossy().into_owned()).unwrap_or_default();
    let mut header = format!("# Imported by `eomgen import` from {source}.\n");
    if dh {
        let table = internal::dh_table(&chain);
        header += "# A modified (Craig) DH table, its frames put on the joint axes: each link's body is in\n\
                   # its joint's DH frame, and link_poses gives those frames.\n";
        for &row in &table.not_dh {
            let line = format!("# Row {} is no DH row: it is placed by `origin`.\n", row + 1);
            eprint!("eomgen import: {}", &line[2..]);
            header += &line;
        }
        chain = table.chain;
    }
    let text = format!("{header}{}", eomgen_codegen::to_toml(&chain));
    match output {
        Some(file) => Ok(write_if_changed(file, &text)?),
        None => out.print(&text),
    }
}

/// `eomgen eval ROBOT (--q … [--qd …] [--qdd …] | --states FILE)`: one JSON line per state.
fn eval(args: &EvalArgs, options: &ReadOptions, out: &mut Stdout) -> Result<(), Failure> {
    let mut chain = load(&args.robot, options)?;
    match (args.api, check_planar(&chain)) {
        (None, _) => {}
        (Some(Interface::Spatial), _) => chain.api = Api::Spatial,
        (Some(Interface::Planar), Ok(())) => chain.api = Api::Planar,
        (Some(Interface::Planar), Err(not_planar)) => {
            return Err(Failure::Usage {
                message: format!("`--api planar` on a spatial chain: {not_planar}"),
                help: Some("leave `--api` out, or give `--api spatial`".to_owned()),
            });
        }
    }
    let limits = LimitWarnings::new(&chain, args.quiet);
    let method = match args.method {
        Engine::Reference => Method::Reference,
        Engine::Symbolic => Method::Symbolic,
    };
    let Some(path) = &args.states else {
        let state = State {
            q: args.q.clone(),
            qd: args.qd.clone(),
            qdd: args.qdd.clone(),
            tool_wrench: args.tool_wrench.clone(),
        };
        let state = checked_state(&chain, state, &|field| format!("--{}", field.replace('_', "-")), &limits)?;
        return print_record(&Evaluator::new(&chain, method), state, out);
    };
    let stdin = path.as_os_str() == "-";
    let name = if stdin { "standard input".to_owned() } else { format!("`{}`", path.display()) };
    let cannot_read = |error: io::Error| Failure::Usage { message: format!("cannot read {name}: {error}"), help: None };
    let input: Box<dyn BufRead> = if stdin {
        Box::new(io::stdin().lock())
    } else {
        Box::new(io::BufReader::new(std::fs::File::open(path).map_err(cannot_read)?))
    };
    let evaluator = Evaluator::new(&chain, method);
    for (index, line) in input.lines().enumerate() {
        let line = line.map_err(cannot_read)?;
        if line.trim().is_empty() {
            continue;
        }
        let number = index + 1;
        let state: State = serde_json::from_str(&line).map_err(|error| bad_state_line(&name, number, &error))?;
        let state = checked_state(&chain, state, &|field| format!("`{field}` on line {number} of {name}"), &limits)?;
        print_record(&evaluator, state, out)?;
    }
    limits.finish();
    Ok(())
}

/// The warnings of positions outside the joints' limits: the first for each joint in full, and
/// at the end how many more states had that joint outside, so that a long run says it once per
/// joint; none with `--quiet`.
struct LimitWarnings {
    quiet: bool,
    /// Per joint variable, the states with it outside its limits so far.
    outside: std::cell::RefCell<Vec<usize>>,
}

impl LimitWarnings {
    fn new(chain: &Chain, quiet: bool) -> LimitWarnings {
        LimitWarnings { quiet, outside: std::cell::RefCell::new(vec![0; chain.dof()]) }
    }

    /// Joint `joint` of `chain` is outside its limits in this state: `message` says how.
    fn outside(&self, joint: usize, message: impl FnOnce() -> String) {
        let mut outside = self.outside.borrow_mut();
        outside[joint] += 1;
        if !self.quiet && outside[joint] == 1 {
            eprintln!("warning: {}", message());
        }
    }

    /// Says, for each joint outside its limits in more than one state, in how many.
    fn finish(&self) {
        for (joint, &count) in self.outside.borrow().iter().enumerate() {
            if !self.quiet && count > 1 {
                eprintln!("warning: q{} was outside its limits in {count} states, warned of once above", joint + 1);
            }
        }
    }
}

/// Evaluates `state` and prints it as one line of JSON.
fn print_record(evaluator: &Evaluator, state: State, out: &mut Stdout) -> Result<(), Failure> {
    let json = serde_json::to_string(&evaluator.record(state))
        .map_err(|error| Failure::Usage { message: format!("cannot write JSON: {error}"), help: None })?;
    out.print(&format!("{json}\n"))
}

/// A line of `--states` that is not a state.
fn bad_state_line(name: &str, line: usize, error: &serde_json::Error) -> Failure {
    let text = error.to_string();
    let problem = text.strip_suffix(&format!(" at line {} column {}", error.line(), error.column())).unwrap_or(&text);
    Failure::Usage {
        message: format!("line {line} of {name}, column {}: {problem}", error.column()),
        help: Some(r#"each line is one JSON object, e.g. {"q": [0.1, 0.2], "qd": [0, 0], "qdd": [0, 0]}"#.to_owned()),
    }
}

/// `state` with its lengths checked against the chain and empty velocities, accelerations and
/// tool wrench made zero; a position outside its joint's limits is told to `limits`. `label`
/// names a field (`q`, `qd`, `qdd`, `tool_wrench`) where the state came from.
fn checked_state(
    chain: &Chain,
    state: State,
    label: &dyn Fn(&str) -> String,
    limits: &LimitWarnings,
) -> Result<State, Failure> {
    let state = State {
        q: joint_vector(chain, &label("q"), state.q)?,
        qd: joint_vector(chain, &label("qd"), state.qd)?,
        qdd: joint_vector(chain, &label("qdd"), state.qdd)?,
        tool_wrench: tool_wrench(&label("tool_wrench"), state.tool_wrench)?,
    };
    for joint in chain.joints() {
        let value = state.q[joint.index];
        if let Some([lower, upper]) = joint.row.limits
            && !(lower..=upper).contains(&value)
        {
            let unit = joint.variable.unit();
            limits.outside(joint.index, || {
                format!(
                    "{}: q{} = {value} {unit} is outside the limits of joint {} ({}), [{}, {}] {unit}",
                    label("q"),
                    joint.index + 1,
                    joint.row_index + 1,
                    joint.row.kind.name(),
                    short_number(lower),
                    short_number(upper),
                )
            });
        }
    }
    Ok(state)
}

/// `values` checked against the chain's joint variables; zeros when none were given.
fn joint_vector(chain: &Chain, what: &str, values: Vec<f64>) -> Result<Vec<f64>, Failure> {
    let dof = chain.dof();
    if values.is_empty() {
        return Ok(vec![0.0; dof]);
    }
    if values.len() != dof {
        return Err(Failure::Usage {
            message: format!(
                "{what} has {} value{}, but `{}` has {dof} joint variable{} ({})",
                values.len(),
                if values.len() == 1 { "" } else { "s" },
                chain.name,
                if dof == 1 { "" } else { "s" },
                joint_letters(chain, false)
            ),
            help: Some(format!("give {dof} numbers, one per joint variable")),
        });
    }
    Ok(values)
}

/// A tool wrench of six numbers; zeros when none were given.
fn tool_wrench(what: &str, values: Vec<f64>) -> Result<Vec<f64>, Failure> {
    match values.len() {
        0 => Ok(vec![0.0; 6]),
        6 => Ok(values),
        n => Err(Failure::Usage {
            message: format!("{what} has {n} value{}, but a wrench has 6", if n == 1 { "" } else { "s" }),
            help: Some(
                "give fx,fy,fz,mx,my,mz: the force (N) then the moment (N·m), in the base frame's axes".to_owned(),
            ),
        }),
    }
}

/// `eomgen generate ROBOT… [-o FILE | --out-dir DIR] [--f32]`: to a folder through [`Config`],
/// as a build script does; to a file or stdout through the same `generate_all`.
fn generate(args: &GenerateArgs, options: &ReadOptions, out: &mut Stdout) -> Result<(), Failure> {
    let scalar = if args.f32 { Scalar::F32 } else { Scalar::F64 };
    let selection = match &args.functions {
        Some(names) => eomgen_codegen::selection(names)?,
        None => Selection::ALL,
    };
    match (&args.output, &args.out_dir) {
        (Some(file), _) => {
            let [robot] = args.robots.as_slice() else {
                return Err(Failure::Usage {
                    message: format!("-o names one file, but {} robots were given", args.robots.len()),
                    help: Some("use --out-dir DIR to write one file per robot".to_owned()),
                });
            };
            let chain = load(robot, options)?;
            write_if_changed(file, &eomgen_codegen::generate(&chain, robot, scalar, selection))?;
        }
        (None, Some(dir)) => {
            // The flags apply to every robot: written before the first, they are the defaults.
            let mut config = Config::new();
            config.read_options(options.clone());
            if let Some(names) = &args.functions {
                config.functions(names);
            }
            for robot in &args.robots {
                config.robot(robot);
            }
            let written = config.out_dir(dir).scalar(scalar).rerun_if_changed(false).write()?;
            print_warnings(&written.warnings);
            for file in written.files {
                out.print(&format!("{}\n", file.display()))?;
            }
        }
        (None, None) => {
            let generated = eomgen_codegen::generate_all(&args.robots, scalar, selection, options)?;
            print_warnings(&generated.warnings);
            for module in generated.modules {
                out.print(&module.code)?;
            }
        }
    }
    Ok(())
}

/// `eomgen equations ROBOT [--latex]`.
fn equations(
    robot: &Path,
    options: &ReadOptions,
    latex: bool,
    symbolic: bool,
    out: &mut Stdout,
) -> Result<(), Failure> {
    let chain = load(robot, options)?;
    let notation = if latex { Notation::Latex } else { Notation::Text };
    let model = Model::derive(&chain);
    let text = if symbolic {
        internal::symbolic_equations(&model, notation).ok_or_else(|| Failure::Usage {
            message: format!("`--symbolic` writes closed forms, which eomgen derives for planar chains; `{}` is spatial", robot.display()),
            help: Some("leave `--symbolic` out for the recursion's steps; the base parameters are in the generated `base_parameters`' doc comment".to_owned()),
        })?
    } else {
        internal::equations(&model, notation)
    };
    out.print(&format!("{}\n{text}", internal::table(&chain)))
}

/// `eomgen identify ROBOT DATA`: the base parameters from the log, summarised on stdout.
fn identify(args: &IdentifyArgs, options: &ReadOptions, out: &mut Stdout) -> Result<(), Failure> {
    let chain = load(&args.robot, options)?;
    let text = std::fs::read_to_string(&args.data).map_err(|error| Failure::Usage {
        message: format!("cannot read `{}`: {error}", args.data.display()),
        help: None,
    })?;
    if args.cutoff.is_nan() || args.cutoff <= 0.0 {
        return Err(Failure::Usage {
            message: format!("--cutoff {} is not a positive frequency", args.cutoff),
            help: None,
        });
    }
    if let Some(period) = args.period
        && !(period > 0.0 && period.is_finite())
    {
        return Err(Failure::Usage { message: format!("--period {period} is not a positive time"), help: None });
    }
    let log = internal::Log::parse(&text, &args.data, chain.dof())
        .and_then(|log| match args.period {
            Some(period) => log.period_mean(&args.data, period, args.cutoff),
            None => log.with_motion(&args.data, args.cutoff),
        })
        .map_err(Failure::Data)?;
    let model = Model::derive(&chain);
    let fit = internal::Fit { decimate: args.decimate, consistent: args.consistent };
    let identified = if args.payload {
        let none = eomgen_runtime::geometry::MassProperties::default();
        internal::identify_payload(&model, &log, &args.data, fit, &none)
    } else {
        internal::identify_with(&model, &log, &args.data, fit)
    }
    .map_err(Failure::Data)?;
    if let Some(file) = &args.json {
        let json = serde_json::to_string_pretty(&identified).unwrap_or_default() + "\n";
        write_if_changed(file, &json)?;
    }
    if let Some(file) = &args.plot {
        write_if_changed(file, &identified.plot())?;
    }
    if args.payload {
        out.print(
            "The payload at the tool, the arm as described: its parameters about the tool frame's origin, in its \
             axes (kg·m², kg·m, kg); `described` is no payload.\n",
        )?;
    }
    out.print(&identified.summary())
}

/// `eomgen excite ROBOT`: an exciting motion as CSV.
fn excite(args: &ExciteArgs, options: &ReadOptions, out: &mut Stdout) -> Result<(), Failure> {
    let chain = load(&args.robot, options)?;
    let positive = |value: f64, flag: &str| {
        if value > 0.0 && value.is_finite() {
            Ok(())
        } else {
            Err(Failure::Usage { message: format!("{flag} {value} is not a positive number"), help: None })
        }
    };
    positive(args.period, "--period")?;
    positive(args.rate, "--rate")?;
    if !(args.fraction > 0.0 && args.fraction <= 1.0) {
        return Err(Failure::Usage { message: format!("--fraction {} is not in (0, 1]", args.fraction), help: None });
    }
    let model = Model::derive(&chain);
    let limits = excite_limits(&chain, args)?;
    let start = if args.start.is_empty() { None } else { Some(joint_vector(&chain, "--start", args.start.clone())?) };
    let options = internal::ExciteOptions { period: args.period, harmonics: args.harmonics, rate: args.rate };
    let motion = internal::excite(&model, &limits, start.as_deref(), options)
        .map_err(|error| Failure::Usage { message: error.to_string(), help: None })?;
    eprintln!("{}", excite_peaks(&motion, &limits));
    eprintln!(
        "condition number of the base regressor over the motion (columns scaled): {:.3e}\n\
         (scaled columns measure the motion alone; `identify` reports the weighted regressor's, which \
         also carries the parameters' units and the joints' noise weights, and is larger)",
        motion.condition_number
    );
    match &args.output {
        Some(file) => Ok(write_if_changed(file, &motion.csv())?),
        None => out.print(&motion.csv()),
    }
}

/// Each joint's limits for `excite`: the description's (its range, `max_velocity` and
/// `max_effort`, a URDF's `<limit>`), those the options give in their place (a number per joint;
/// 0 for none), the narrower ranges, and the fraction.
fn excite_limits(chain: &Chain, args: &ExciteArgs) -> Result<Vec<internal::JointLimits>, Failure> {
    let dof = chain.dof();
    let per_joint = |what: &str, values: &[f64]| -> Result<Vec<Option<f64>>, Failure> {
        if values.is_empty() {
            return Ok(vec![None; dof]);
        }
        let values = joint_vector(chain, what, values.to_vec())?;
        if let Some(bad) = values.iter().find(|&&v| v < 0.0) {
            return Err(Failure::Usage {
                message: format!("{what} has {bad}: a limit is positive, or 0 for none"),
                help: None,
            });
        }
        Ok(values.into_iter().map(|v| (v > 0.0).then_some(v)).collect())
    };
    let (velocity, acceleration, effort) = (
        per_joint("--velocity", &args.velocity)?,
        per_joint("--acceleration", &args.acceleration)?,
        per_joint("--effort", &args.effort)?,
    );
    let mut limits: Vec<internal::JointLimits> = chain
        .rows
        .iter()
        .filter(|row| row.kind.variable().is_some())
        .enumerate()
        .map(|(j, row)| internal::JointLimits {
            position: row.limits,
            velocity: if args.velocity.is_empty() { row.max_velocity } else { velocity[j] },
            acceleration: acceleration[j],
            effort: if args.effort.is_empty() { row.max_effort } else { effort[j] },
        })
        .collect();
    for text in &args.range {
        let bad = || Failure::Usage {
            message: format!("--range {text} is not J=LOWER:UPPER"),
            help: Some(format!("J is a joint from 1 to {dof}, and LOWER < UPPER: --range 2=-0.5:1.2")),
        };
        let (joint, bounds) = text.split_once('=').ok_or_else(bad)?;
        let (lower, upper) = bounds.split_once(':').ok_or_else(bad)?;
        let joint: usize = joint.trim().parse().map_err(|_| bad())?;
        let (lower, upper) = (number(lower).map_err(|_| bad())?, number(upper).map_err(|_| bad())?);
        if joint == 0 || joint > dof || lower >= upper {
            return Err(bad());
        }
        let described =
            chain.rows.iter().filter(|row| row.kind.variable().is_some()).nth(joint - 1).and_then(|row| row.limits);
        limits[joint - 1].position = Some(match described {
            Some([low, high]) if lower < low || upper > high => {
                return Err(Failure::Usage {
                    message: format!("--range {text} is wider than joint {joint}'s limits [{low}, {high}]"),
                    help: Some("a range narrows the description's limits; it cannot widen them".into()),
                });
            }
            _ => [lower, upper],
        });
    }
    Ok(limits.into_iter().map(|limit| limit.narrowed(args.fraction)).collect())
}

/// Each joint's peaks along the motion against its limits, for stderr.
fn excite_peaks(motion: &internal::Excitation, limits: &[internal::JointLimits]) -> String {
    let limit = |value: Option<f64>| value.map_or_else(|| "none".to_owned(), |v| format!("{v:.4}"));
    let mut text = format!(
        "the motion starts and ends at rest; each joint's peaks against its limits (rad, m; /s; /s²; N·m, N):\n{:<6} {:>22} {:>22} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}\n",
        "joint", "q from … to", "limits", "|qd|", "limit", "|qdd|", "limit", "|tau|", "limit"
    );
    for (j, (peak, limits)) in motion.peaks.iter().zip(limits).enumerate() {
        let range = format!("{:.4} … {:.4}", peak.position[0], peak.position[1]);
        let allowed = limits.position.map_or_else(|| "none".to_owned(), |[l, h]| format!("{l:.4} … {h:.4}"));
        text += &format!(
            "{:<6} {range:>22} {allowed:>22} {:>10.4} {:>10} {:>10.4} {:>10} {:>10.4} {:>10}\n",
            j + 1,
            peak.velocity,
            limit(limits.velocity),
            peak.acceleration,
            limit(limits.acceleration),
            peak.effort,
            limit(limits.effort)
        );
    }
    text
}

/// `eomgen ops ROBOT`: multiplications, additions, divisions and trig calls per function.
fn ops(robot: &Path, options: &ReadOptions, out: &mut Stdout) -> Result<(), Failure> {
    let chain = load(robot, options)?;
    let model = Model::derive(&chain);
    let functions = internal::functions(&model, Selection::ALL);
    let width = functions.iter().map(|function| function.name().len()).max().unwrap_or(0);
    let mut text = format!("{:<width$} {:>6} {:>6} {:>6} {:>6}  form\n", "function", "mul", "add", "div", "trig");
    for function in functions {
        let count = function.op_count();
        let form = function.form.name();
        text += &format!(
            "{:<width$} {:>6} {:>6} {:>6} {:>6}  {form}\n",
            function.name(),
            count.mul,
            count.add,
            count.div,
            count.trig
        );
    }
    out.print(&text)
}
