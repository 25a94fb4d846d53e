//! The one renderer of diagnostics: `error:`, `warning:` and `note:` the way rustc shows them
//! (message, file, line, caret, help), for every problem and every [`Error`](super::Error).

use std::fmt;
use std::io;
use std::path::Path;

use super::mjcf::mjcf_parts;
use super::toml::{Row, chain_parts, field_parts, subject, value_help};
use super::urdf::urdf_parts;
use super::values::{Parts, value_label, value_message};
use super::{Error, FileProblem, Location, MjcfProblem, Problem, ProblemKind, UrdfProblem, Warning};

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let level = if self.accepted { Level::Note } else { Level::Warning };
        self.problem.render(f, level, &self.file)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Description { file, problems, more } => {
                for (index, problem) in problems.iter().enumerate() {
                    if index > 0 {
                        f.write_str("\n\n")?;
                    }
                    problem.render(f, Level::Error, file)?;
                }
                if *more > 0 {
                    let plural = if *more == 1 { "problem is" } else { "problems are" };
                    let message =
                        format!("{more} more {plural} not shown ({} in `{}`)", more + problems.len(), file.display());
                    f.write_str("\n\n")?;
                    write_plain(f, &message, Some("fix the ones above and check again"))?;
                }
                Ok(())
            }
            Error::Io { file, source } => {
                let message = format!("cannot read `{}`: {}", file.display(), io_reason(source));
                render(f, Level::Error, &message, None, None, Some((file, None)))
            }
            Error::Write { file, source } => {
                let message = format!("cannot write `{}`: {}", file.display(), io_reason(source));
                render(f, Level::Error, &message, None, None, Some((file, None)))
            }
            Error::WrittenTwice { file } => write_plain(
                f,
                &format!(
                    "`{}` is written twice in this build, with different contents: two `Config`s generate a robot \
                     of this name into one folder (its f64 and its f32 module, say)",
                    file.display()
                ),
                Some(
                    "give one of them its own file name with `.file_suffix(\"_f32\")` (and include it as \
                     `include_robot!(\"<name>_f32\")`), or its own `.out_dir(…)`",
                ),
            ),
            Error::UnknownFunction { name, suggestion } => {
                let known = "`eomgen generate --help` lists the functions and their groups";
                let help = match suggestion {
                    Some(suggestion) => format!("did you mean `{suggestion}`? {known}"),
                    None => known.to_owned(),
                };
                write_plain(f, &format!("no function or group named `{name}` to generate"), Some(&help))
            }
            Error::NoFunctions => write_plain(
                f,
                "no function to generate: the list of functions is empty",
                Some(
                    "name functions or groups (`eomgen generate --help` lists them), or leave the list out for every function",
                ),
            ),
            Error::NoOutDir => write_plain(
                f,
                "OUT_DIR is not set",
                Some("call this from a build script, or give the output directory explicitly"),
            ),
            Error::DuplicateName { name, first, second } => render(
                f,
                Level::Error,
                &format!("`{}` and `{}` are both named `{name}`", first.display(), second.display()),
                None,
                Some(&format!(
                    "each robot becomes the module and the file `{name}.rs`; give one of them another `name`"
                )),
                Some((second, None)),
            ),
            Error::Several(errors) => {
                for (index, error) in errors.iter().enumerate() {
                    if index > 0 {
                        f.write_str("\n\n")?;
                    }
                    error.fmt(f)?;
                }
                Ok(())
            }
        }
    }
}

/// Writes a diagnostic that points at no file: `error: {message}`, then `  = help: {help}`.
/// Every eomgen error that is about no text is shown this way (the command line's usage errors
/// too).
pub fn write_plain(f: &mut fmt::Formatter<'_>, message: &str, help: Option<&str>) -> fmt::Result {
    render(f, Level::Error, message, None, help, None)
}

/// Writes a diagnostic the way rustc does: the message, then, when `at` names a file, ` --> ` and
/// the file (with the line and a caret under the span when the location is known), then the help
/// and, for a [`Level::Note`], the line that says why it is only a note.
pub(super) fn render(
    f: &mut fmt::Formatter<'_>,
    level: Level,
    message: &str,
    label: Option<&str>,
    help: Option<&str>,
    at: Option<(&Path, Option<&Location>)>,
) -> fmt::Result {
    let note = match level {
        Level::Note => Some(ACCEPTED_NOTE),
        Level::Error | Level::Warning => None,
    };
    let level = match level {
        Level::Error => "error",
        Level::Warning => "warning",
        Level::Note => "note",
    };
    write!(f, "{level}: {message}")?;
    let location = match at {
        None => None,
        Some((file, None)) => {
            write!(f, "\n --> {}", file.display())?;
            None
        }
        Some((file, Some(location))) => Some((file, location)),
    };
    let Some((file, location)) = location else {
        if let Some(help) = help {
            write!(f, "\n  = help: {help}")?;
        }
        if let Some(note) = note {
            write!(f, "\n  = note: {note}")?;
        }
        return Ok(());
    };
    let number = location.line.to_string();
    let pad = " ".repeat(number.len());
    writeln!(f, "\n{pad}--> {}:{}:{}", file.display(), location.line, location.column)?;
    writeln!(f, "{pad} |")?;
    // Tabs are shown as four spaces, so the carets stay under the span.
    let shown = location.line_text.replace('\t', "    ");
    let before: usize =
        location.line_text.chars().take(location.column - 1).map(|c| if c == '\t' { 4 } else { 1 }).sum();
    writeln!(f, "{number} |{}{shown}", if shown.is_empty() { "" } else { " " })?;
    write!(f, "{pad} | {}{}", " ".repeat(before), "^".repeat(location.width))?;
    if let Some(label) = label {
        write!(f, " {label}")?;
    }
    if help.is_some() || note.is_some() {
        write!(f, "\n{pad} |")?;
    }
    if let Some(help) = help {
        write!(f, "\n{pad} = help: {help}")?;
    }
    if let Some(note) = note {
        write!(f, "\n{pad} = note: {note}")?;
    }
    Ok(())
}

/// Why a [`Level::Note`] is not a warning.
pub(super) const ACCEPTED_NOTE: &str =
    "accepted as published: this `link` has `inertia_check = \"accept\"`, so builds do not warn of it";

/// What a rendered diagnostic is: `error:`, `warning:`, or `note:` for a warning that the
/// description accepts knowingly ([`Warning::accepted`]).
#[derive(Clone, Copy)]
pub(super) enum Level {
    Error,
    Warning,
    Note,
}

impl Problem {
    /// Renders this problem of `file` as a diagnostic of `level`.
    fn render(&self, f: &mut fmt::Formatter<'_>, level: Level, file: &Path) -> fmt::Result {
        let Parts { message, label, mut help } = self.parts(file);
        if let (Level::Error, Some(accept)) = (level, self.how_to_accept()) {
            help = Some(help.map_or(accept.to_owned(), |help| format!("{help}; {accept}")));
        }
        render(f, level, &message, label.as_deref(), help.as_deref(), Some((file, self.location.as_ref())))
    }

    /// How to take this problem's body as published, when it is one that a warning may accept
    /// ([`ValueProblem::is_accepted_by_warn`]): in a TOML link or for a URDF.
    fn how_to_accept(&self) -> Option<&'static str> {
        match &self.kind {
            ProblemKind::Value(problem) if problem.is_accepted_by_warn() => Some(
                "to use a published model as printed, set `inertia_check = \"accept\"` in this `link`, or `\"warn\"` \
                 to accept it with a warning on every build",
            ),
            ProblemKind::Urdf(UrdfProblem::Value { problem, .. })
            | ProblemKind::Mjcf(MjcfProblem::Value { problem, .. })
                if problem.is_accepted_by_warn() =>
            {
                Some(
                    "to use a vendor's model as published, `--inertia-warn` (`.inertia_warn()` in a build script) \
                     accepts it with a warning",
                )
            }
            _ => None,
        }
    }

    /// The message, the caret label and the help line of this problem of `file`.
    fn parts(&self, file: &Path) -> Parts {
        let Problem { row, field, .. } = self;
        let row = row.map(|index| Row { index, name: self.joint.as_deref() });
        match &self.kind {
            ProblemKind::File(problem) => file_parts(file, problem),
            ProblemKind::Syntax(message) => Parts::new("the file is not valid TOML".to_owned()).label(message.clone()),
            ProblemKind::Field(problem) => field_parts(row, field, problem),
            ProblemKind::Value(problem) => {
                let parts = Parts::new(value_message(&subject(row, field), problem)).label(value_label(problem));
                match value_help(field, problem) {
                    Some(help) => parts.help(help),
                    None => parts,
                }
            }
            ProblemKind::Chain(problem) => chain_parts(row, problem),
            ProblemKind::Urdf(problem) => urdf_parts(file, problem),
            ProblemKind::Mjcf(problem) => mjcf_parts(problem),
        }
    }
}

/// The OS error without Rust's "(os error N)" suffix.
pub(crate) fn io_reason(error: &io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(i) => text[..i].to_owned(),
        None => text,
    }
}

pub(super) fn file_parts(file: &Path, problem: &FileProblem) -> Parts {
    let urdf = file.extension().is_some_and(|extension| extension.eq_ignore_ascii_case("urdf"));
    let format = if urdf { "URDF" } else { "TOML" };
    let file = file.display();
    match problem {
        FileProblem::Directory => Parts::new(format!("`{file}` is a directory"))
            .help("give the path of a robot description file, e.g. robots/arm.toml".to_owned()),
        FileProblem::Empty if urdf => Parts::new(format!("`{file}` is empty")).help(
            "a URDF needs a `<robot name=\"…\">` element holding the robot's `<link>`s and `<joint>`s".to_owned(),
        ),
        FileProblem::Empty => Parts::new(format!("`{file}` is empty"))
            .help("a description needs at least `name`, `convention` and one [[joints]] row".to_owned()),
        FileProblem::Binary { offset, byte: 0, line, column } => {
            Parts::new(format!("`{file}` contains a NUL byte at line {line}, column {column} (byte offset {offset})"))
                .help(format!("a robot description is a {format} text file; is this a binary file?"))
        }
        FileProblem::Binary { offset, byte, line, column } => Parts::new(format!(
            "`{file}` is not UTF-8: byte 0x{byte:02x} at line {line}, column {column} (byte offset {offset})"
        ))
        .help(format!("a robot description is a {format} text file in UTF-8; save it as UTF-8 (or remove the byte)")),
        FileProblem::TreeOptions { given } => {
            let spelt: Vec<String> = given.iter().map(|&option| tree_option(option)).collect();
            let (options, are) = match spelt.as_slice() {
                [one] => (one.clone(), "is an option"),
                [init @ .., last] => (format!("{} and {last}", init.join(", ")), "are options"),
                [] => (String::new(), "are options"),
            };
            Parts::new(format!(
                "`{file}` is a TOML description, and {options} {are} of the reading of a URDF or an MJCF model"
            ))
            .help(
                "a TOML description gives its own `name` and `gravity`, and its rows are the chain; on the command \
                 line, give these flags with URDF and MJCF files only, and in a build script write them after that \
                 file's `.robot(…)`, where they apply to it alone"
                    .to_owned(),
            )
        }
    }
}

/// An option of a tree's reading as the command line and a build script spell it: "`--tip`
/// (`.tip(…)`)".
fn tree_option(field: &str) -> String {
    match field {
        "name" => "`--name` (`.module_name(…)`)".to_owned(),
        "inertia_warn" => "`--inertia-warn` (`.inertia_warn()`)".to_owned(),
        other => format!("`--{other}` (`.{other}(…)`)"),
    }
}
