//! What the XML readers (URDF, MJCF) share: where an element or an attribute is in the text,
//! an attribute's words, a number's bounds, and why a text is not XML.

use std::ops::Range;

use roxmltree::Node;

use super::validate::{Measure, name_problem, suggest_name};
use crate::error::ValueProblem;

/// Why a text is not XML.
pub(super) enum NotXml {
    /// An element or attribute in the namespace asked about, which the text does not declare.
    Namespace,
    /// The text ends before its top element is closed.
    Truncated,
    /// The parser's message, without its position.
    Message(String),
}

/// Why `source` is not XML, and where: the undeclared namespace `namespace` (its name), a text
/// cut short (its end, though the parser says its start), or the parser's message at its place.
pub(super) fn not_xml(source: &str, error: &roxmltree::Error, namespace: Option<&str>) -> (Range<usize>, NotXml) {
    let position = error.pos();
    let offset = offset_of(source, position.row as usize, position.col as usize);
    match error {
        roxmltree::Error::UnknownNamespace(prefix, _) if Some(prefix.as_str()) == namespace => {
            (offset..name_end(source, offset), NotXml::Namespace)
        }
        roxmltree::Error::UnclosedRootNode | roxmltree::Error::UnexpectedEndOfStream => {
            let end = source.trim_end().len();
            (end..end, NotXml::Truncated)
        }
        _ => {
            // The message without the position, which the rendering shows.
            let message = error.to_string().replacen(&format!(" at {position}"), "", 1);
            (offset..offset + 1, NotXml::Message(message))
        }
    }
}

/// The byte offset of 1-based `row` and `column` (in characters) of `source`.
pub(super) fn offset_of(source: &str, row: usize, column: usize) -> usize {
    let line_start: usize = source.split_inclusive('\n').take(row.saturating_sub(1)).map(str::len).sum();
    let line = &source[line_start.min(source.len())..];
    line_start + line.char_indices().nth(column.saturating_sub(1)).map_or(line.len(), |(i, _)| i)
}

/// The span of an element's start tag's name, with its prefix (`<joint` of `<joint name="…">`,
/// `<xacro:macro`).
pub(super) fn tag_span(node: Node) -> Range<usize> {
    let start = node.range().start;
    start..name_end(node.document().input_text(), start + 1)
}

/// The end of the XML name that starts at `start` of `source`.
pub(super) fn name_end(source: &str, start: usize) -> usize {
    let name = source.get(start..).unwrap_or_default();
    start + name.find(|c: char| c.is_whitespace() || matches!(c, '/' | '>' | '=')).unwrap_or(name.len())
}

/// The span of the value of `node`'s attribute `attribute`, or of its tag when it has none.
pub(super) fn value_span(node: Node, attribute: &str) -> Range<usize> {
    node.attribute_node(attribute).map_or_else(|| tag_span(node), |attribute| attribute.range_value())
}

/// The words of an attribute's value `text`, each with its span in `source`: its own when the
/// value is as written at `span`, the whole value's when it is not (an entity or a line break in
/// it was replaced).
pub(super) fn words<'a>(text: &'a str, source: &str, span: Range<usize>) -> Vec<(Range<usize>, &'a str)> {
    let as_written = source.get(span.clone()) == Some(text);
    let mut offset = span.start;
    let mut words = Vec::new();
    for piece in text.split_inclusive(char::is_whitespace) {
        let word = piece.trim_end();
        if !word.is_empty() {
            words.push((if as_written { offset..offset + word.len() } else { span.clone() }, word));
        }
        offset += piece.len();
    }
    words
}

/// What is wrong with `value` as a `measure`, if anything: it is not finite, or beyond the
/// measure's bound.
pub(super) fn number_problem(value: f64, measure: Measure) -> Option<ValueProblem> {
    let (bound, unit) = measure.bound();
    if !value.is_finite() {
        Some(ValueProblem::NotFinite(value))
    } else if value.abs() > bound {
        Some(ValueProblem::TooLarge { value, bound, unit })
    } else {
        None
    }
}

/// `attribute` of `element` (in words), in words: "`xyz` of joint `elbow`'s `<origin>`".
pub(super) fn attribute_of(attribute: &str, element: &str) -> String {
    format!("`{attribute}` of {element}")
}

/// The module name a tree's options ask for (`--name`), or what is wrong with it: the element in
/// words and the problem, for the reader to record in its terms.
pub(super) fn asked_name(name: &str) -> Result<String, (String, ValueProblem)> {
    let Some(reason) = name_problem(name) else { return Ok(name.to_owned()) };
    let problem = ValueProblem::BadName { reason, suggestion: suggest_name(name) };
    Err(("the module name asked for (`--name`)".to_owned(), problem))
}

/// The gravity a tree's options ask for (`--gravity`), if every component is finite and within
/// the bound of every reader; else the element in words and the problem.
pub(super) fn asked_gravity(gravity: [f64; 3]) -> Result<[f64; 3], (String, ValueProblem)> {
    match gravity.iter().find_map(|&component| number_problem(component, Measure::Acceleration)) {
        None => Ok(gravity),
        Some(problem) => Err(("the gravity asked for (`--gravity`)".to_owned(), problem)),
    }
}
