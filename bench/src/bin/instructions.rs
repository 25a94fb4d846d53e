//! Instructions per call, counted by callgrind: stable on a noisy machine.
//!
//! ```text
//! instructions table [--calls K] [--jobs J] [--only SUBSTRING]   # every cell, one table
//! instructions run FUNCTION CASE IMPLEMENTATION K                # one cell, K calls
//! ```
//!
//! `table` re-runs this binary under `valgrind --tool=callgrind --toggle-collect=*measured_loop*`
//! once per cell, so only the K calls are counted (not start-up, loading the chain, allocating
//! CasADi's work arrays, or a first call through the dynamic linker, which run before). Each count
//! is divided by K, less the instructions of the same loop calling nothing (cycling the inputs,
//! `black_box`), measured the same way. `bash bench/instructions.sh` builds it and prints the table.

use std::hint::black_box;
use std::path::PathBuf;
use std::process::{Command, exit};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use eomgen_bench::{BATCH_LANES, DERIVATIVES, Driver, IMPLEMENTATIONS, State, compared, visit};
use eomgen_codegen::internal::Generated;

/// Runs the one wanted implementation K times.
struct Run {
    implementation: String,
    calls: usize,
    found: bool,
}

impl Driver for Run {
    fn run<const N: usize, R>(
        &mut self,
        implementation: &'static str,
        states: &[State<N>],
        mut f: impl FnMut(&State<N>) -> R,
    ) {
        if implementation != self.implementation {
            return;
        }
        self.found = true;
        // Warm up: resolve lazily bound symbols (libm), touch the inputs and work arrays.
        for state in states {
            black_box(f(black_box(state)));
        }
        measured_loop(states, self.calls, f);
    }
}

/// The counted loop: callgrind collects only inside this function.
#[inline(never)]
fn measured_loop<const N: usize, R>(states: &[State<N>], calls: usize, mut f: impl FnMut(&State<N>) -> R) {
    let mask = states.len() - 1; // a power of two
    for k in 0..calls {
        black_box(f(black_box(&states[k & mask])));
    }
}

/// Lists the implementations of a cell.
struct List(Vec<&'static str>);

impl Driver for List {
    fn run<const N: usize, R>(&mut self, implementation: &'static str, _: &[State<N>], _: impl FnMut(&State<N>) -> R) {
        self.0.push(implementation);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["run", "baseline", case, _, calls] => {
            let states = eomgen_bench::states::<1>();
            let calls = parse(calls);
            let _ = case;
            measured_loop(&states, calls, |s| s.q[0]);
        }
        ["run", function, case, implementation, calls] => {
            let mut run = Run { implementation: implementation.to_owned(), calls: parse(calls), found: false };
            let visited = Generated::from_name(function).is_some_and(|function| visit(case, function, &mut run));
            if !visited || !run.found {
                eprintln!("error: no cell {function} {case} {implementation}");
                exit(2);
            }
        }
        ["table", ref options @ ..] => table(options),
        _ => {
            eprintln!(
                "usage: instructions table [--calls K] [--jobs J] [--only SUBSTRING]\n       instructions run FUNCTION CASE IMPLEMENTATION K"
            );
            exit(2);
        }
    }
}

fn parse(number: &str) -> usize {
    number.parse().unwrap_or_else(|_| {
        eprintln!("error: not a number: {number}");
        exit(2)
    })
}

/// One measurement: (function, case, implementation).
type Cell = (&'static str, &'static str, &'static str);

fn table(options: &[&str]) {
    let (mut calls, mut jobs, mut only) = (1000, 2, String::new());
    let mut options = options.iter();
    while let Some(option) = options.next() {
        let value = options.next().unwrap_or_else(|| {
            eprintln!("error: {option} needs a value");
            exit(2)
        });
        match *option {
            "--calls" => calls = parse(value),
            "--jobs" => jobs = parse(value),
            "--only" => only = (*value).to_owned(),
            _ => {
                eprintln!("error: unknown option {option}");
                exit(2)
            }
        }
    }
    let mut cells: Vec<Cell> = vec![("baseline", "chain_n1", "baseline")];
    for (function, case) in compared() {
        let mut list = List(Vec::new());
        visit(case, function, &mut list);
        let function = function.name();
        if format!("{function}/{case}").contains(&only) {
            cells.extend(list.0.into_iter().map(|implementation| (function, case, implementation)));
        }
    }
    let out_dir = std::env::temp_dir().join(format!("eomgen-instructions-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).unwrap_or_else(|e| fail(&format!("{}: {e}", out_dir.display())));
    let exe = std::env::current_exe().unwrap_or_else(|e| fail(&format!("cannot find this binary: {e}")));
    let counts: Mutex<Vec<Option<f64>>> = Mutex::new(vec![None; cells.len()]);
    let next = AtomicUsize::new(0);
    eprintln!("instructions: {} cells, {calls} calls each, {jobs} jobs", cells.len());
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1) {
            scope.spawn(|| {
                loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&cell) = cells.get(index) else { break };
                    let count = measure(&exe, &out_dir, index, cell, calls);
                    if let Ok(mut counts) = counts.lock() {
                        counts[index] = Some(count);
                    }
                }
            });
        }
    });
    let _ = std::fs::remove_dir_all(&out_dir);
    let counts = counts.into_inner().unwrap_or_else(|e| e.into_inner());
    let baseline = counts[0].unwrap_or(0.0);
    print_table(&cells, &counts, baseline, calls);
}

/// Instructions per call of one cell, loop overhead included.
fn measure(
    exe: &PathBuf,
    out_dir: &std::path::Path,
    index: usize,
    (function, case, implementation): Cell,
    calls: usize,
) -> f64 {
    let out_file = out_dir.join(format!("callgrind.{index}.out"));
    let output = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", out_file.display()))
        .arg("--toggle-collect=*measured_loop*")
        .arg(exe)
        .args(["run", function, case, implementation, &calls.to_string()])
        .output()
        .unwrap_or_else(|e| fail(&format!("cannot run valgrind: {e}")));
    if !output.status.success() {
        fail(&format!("{function} {case} {implementation} failed:\n{}", String::from_utf8_lossy(&output.stderr)));
    }
    let text = std::fs::read_to_string(&out_file).unwrap_or_else(|e| fail(&format!("{}: {e}", out_file.display())));
    let total = text
        .lines()
        .find_map(|line| line.strip_prefix("totals:").or_else(|| line.strip_prefix("summary:")))
        .and_then(|value| value.split_whitespace().next()?.parse::<f64>().ok())
        .unwrap_or_else(|| fail(&format!("no totals in {}", out_file.display())));
    total / calls as f64
}

fn print_table(cells: &[Cell], counts: &[Option<f64>], baseline: f64, calls: usize) {
    println!("Instructions per call (callgrind, {calls} calls per cell, less {baseline:.1} of loop overhead).");
    println!("casadi best = the fewer of casadi_ne and casadi_ad; ✗ marks a miss of the targets");
    println!("(eomgen ≤ 0.5 × casadi best, ≤ 0.15 × pinocchio (0.2 for the derivatives), ≤ 0.1 × reference);");
    println!("eomgen_batch is per state");
    println!("(one call computes {BATCH_LANES}), and batch / eomgen its ratio to the single-state call.\n");
    let mut header = String::from("| function | case |");
    for implementation in IMPLEMENTATIONS {
        header.push_str(&format!(" {implementation} |"));
    }
    header.push_str(" eomgen / casadi best | eomgen / pinocchio | eomgen / reference | batch / eomgen |");
    println!("{header}");
    println!("|{}", "---|".repeat(IMPLEMENTATIONS.len() + 6));
    let mut rows: Vec<(&str, &str)> = Vec::new();
    for &(function, case, _) in &cells[1..] {
        if !rows.contains(&(function, case)) {
            rows.push((function, case));
        }
    }
    for (function, case) in rows {
        // Per state: a batch call computes `BATCH_LANES` of them.
        let value = |implementation: &str| -> Option<f64> {
            let index = cells.iter().position(|&cell| cell == (function, case, implementation))?;
            let states = if implementation == "eomgen_batch" { BATCH_LANES as f64 } else { 1.0 };
            counts[index].map(|count| (count - baseline).max(0.0) / states)
        };
        let mut line = format!("| {function} | {case} |");
        for implementation in IMPLEMENTATIONS {
            match value(implementation) {
                Some(count) => line.push_str(&format!(" {count:.0} |")),
                None => line.push_str(" – |"),
            }
        }
        let eomgen = value("eomgen");
        let casadi = match (value("casadi_ne"), value("casadi_ad")) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        let ratio = |other: Option<f64>, target: f64| match (eomgen, other) {
            (Some(e), Some(o)) if o > 0.0 => {
                let r = e / o;
                format!(" {r:.3}{} |", if r > target { " ✗" } else { "" })
            }
            _ => " – |".to_owned(),
        };
        line.push_str(&ratio(casadi, 0.5));
        let derivative = DERIVATIVES.iter().any(|d| d.name() == function);
        line.push_str(&ratio(value("pinocchio"), if derivative { 0.2 } else { 0.15 }));
        line.push_str(&ratio(value("reference"), 0.1));
        let per_state = match (value("eomgen_batch"), eomgen) {
            (Some(b), Some(e)) if e > 0.0 => format!(" {:.3} |", b / e),
            _ => " – |".to_owned(),
        };
        line.push_str(&per_state);
        println!("{line}");
    }
}

fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    exit(1)
}
