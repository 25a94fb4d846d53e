//! A description whose TOML is invalid only because a row header is misspelt, read as it was
//! meant.
//!
//! Under `[[joint]]` (for `[[joints]]`), a `[joints.link]` header does not go to the row above it
//! but to a table `joints` of its own; the second such header is a duplicate key, and the parser
//! stops there, far from the mistake:
//!
//! ```toml
//! [[joint]]          # the misspelling
//! type = "revolute"
//! [joints.link]      # creates the table `joints`
//! mass = 1.0
//! [[joint]]
//! type = "revolute"
//! [joints.link]      # "duplicate key `link` in table `joints`"
//! ```
//!
//! [`misspelt_rows`] finds the headers of a top-level array of tables whose name is not a known
//! field but is close to `joints` (`[[joint]]`, `[[jionts]]`), and rewrites each `[joints.…]`
//! header that follows one into a header of that array (`[joint.link]`), as the author meant it to
//! belong. The rewritten text then reads as a file with the misspelt rows and no `[joints.link]`:
//! the misspelt key is reported with its "did you mean `joints`", at its place in the file, and
//! nothing else about the rows. [`Rewritten::source_span`] takes every span found in the rewritten
//! text back to the text as written.
//!
//! The scan reads header lines only (a line whose first non-blank character is `[`), and only
//! bare keys; it is not a TOML parser, and a multi-line string holding such a line is read as a
//! header. That does no harm: the rewritten text is only read when the text as written is
//! invalid TOML.

use std::ops::Range;

use super::format::TOP_FIELDS;
use crate::suggest::closest;

/// The field a misspelt row header was meant to be.
const ROWS: &str = "joints";

/// A text rewritten by [`misspelt_rows`], and how to find its spans in the text as written.
#[derive(Debug)]
pub(super) struct Rewritten {
    /// The rewritten text.
    pub text: String,
    /// The misspelt key, as written (`joint`).
    pub key: String,
    /// Where the first header's misspelt key is, in the text as written.
    pub misspelt: Range<usize>,
    /// Each replaced key, in text order.
    edits: Vec<Edit>,
}

/// One `joints` key replaced by the misspelt one.
#[derive(Debug)]
struct Edit {
    /// Where the key is in the text as written.
    source: Range<usize>,
    /// Where its replacement is in the rewritten text.
    rewritten: Range<usize>,
}

impl Rewritten {
    /// The span of the text as written that `span` of the rewritten text comes from; a span in a
    /// replaced key covers the key as written.
    pub fn source_span(&self, span: Range<usize>) -> Range<usize> {
        let start = self.source_offset(span.start);
        start..self.source_offset(span.end).max(start)
    }

    fn source_offset(&self, offset: usize) -> usize {
        // After the last edit before `offset`, the two texts differ by that edit's shift.
        let mut source = offset;
        for edit in &self.edits {
            if offset < edit.rewritten.start {
                break;
            }
            if offset < edit.rewritten.end {
                return edit.source.start + (offset - edit.rewritten.start).min(edit.source.len());
            }
            source = edit.source.end + (offset - edit.rewritten.end);
        }
        source
    }
}

/// A table header: its first key, bare, and where that key is; whether it is an array's
/// (`[[…]]`), and whether the key is all of its name (no dotted keys after it).
struct Header<'a> {
    key: &'a str,
    span: Range<usize>,
    array: bool,
    alone: bool,
}

/// The header on the line that starts at `offset` of the text, if the line is one whose name
/// starts with a bare key.
fn header(line: &str, offset: usize) -> Option<Header<'_>> {
    let blank = |c: char| c == ' ' || c == '\t';
    let trimmed = line.trim_start_matches(blank);
    let array = trimmed.starts_with("[[");
    let name = trimmed.strip_prefix(if array { "[[" } else { "[" })?;
    let key_text = name.trim_start_matches(blank);
    let length =
        key_text.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-')).unwrap_or(key_text.len());
    if length == 0 {
        return None;
    }
    let start = offset + (line.len() - key_text.len());
    let rest = key_text[length..].trim_start_matches(blank);
    Some(Header { key: &key_text[..length], span: start..start + length, array, alone: !rest.starts_with('.') })
}

/// The text rewritten so that each `[joints.…]` header under a misspelt row header (a top-level
/// `[[key]]` whose key is no known field but closest to `joints`) belongs to that header's
/// array; `None` when no header needed it.
pub(super) fn misspelt_rows(source: &str) -> Option<Rewritten> {
    let mut text = String::with_capacity(source.len() + 16);
    let mut edits = Vec::new();
    // The misspelt key and its first header's span, and whether the rows being read are under it.
    let mut misspelt: Option<(&str, Range<usize>)> = None;
    let mut under_misspelt = false;
    let mut copied = 0;
    let mut offset = 0;
    for line in source.split_inclusive('\n') {
        let line_start = offset;
        offset += line.len();
        let Some(header) = header(line, line_start) else { continue };
        if header.array && header.alone && header.key != ROWS {
            let is_typo = !TOP_FIELDS.contains(&header.key) && closest(header.key, TOP_FIELDS) == Some(ROWS);
            // One misspelling at a time: a second, different one is left as it is.
            under_misspelt = is_typo && misspelt.as_ref().is_none_or(|(key, _)| *key == header.key);
            if under_misspelt && misspelt.is_none() {
                misspelt = Some((header.key, header.span));
            }
        } else if header.key == ROWS && !header.alone {
            if let (true, Some((key, _))) = (under_misspelt, &misspelt) {
                text.push_str(&source[copied..header.span.start]);
                let start = text.len();
                text.push_str(key);
                edits.push(Edit { source: header.span.clone(), rewritten: start..text.len() });
                copied = header.span.end;
            }
        } else if header.key != misspelt.as_ref().map_or("", |(key, _)| *key) {
            under_misspelt = false;
        }
    }
    let (key, span) = misspelt?;
    if edits.is_empty() {
        return None;
    }
    text.push_str(&source[copied..]);
    Some(Rewritten { text, key: key.to_owned(), misspelt: span, edits })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_ROWS: &str = "name = \"arm\"\n[[joint]]\ntype = \"revolute\"\n[joints.link]\nmass = 1.0\n\
                            [[joint]]\n[ joints . link ]\nmass = 2.0\n";

    #[test]
    fn the_links_under_a_misspelt_row_header_join_its_rows() {
        let rewritten = misspelt_rows(TWO_ROWS).unwrap();
        assert_eq!(
            rewritten.text,
            "name = \"arm\"\n[[joint]]\ntype = \"revolute\"\n[joint.link]\nmass = 1.0\n\
             [[joint]]\n[ joint . link ]\nmass = 2.0\n"
        );
        assert_eq!(rewritten.key, "joint");
        assert_eq!(&TWO_ROWS[rewritten.misspelt.clone()], "joint");
        // Before, in, and after the replaced keys.
        let second = TWO_ROWS.rfind("mass").unwrap();
        let shifted = rewritten.text.rfind("mass").unwrap();
        assert_eq!(rewritten.source_span(shifted..shifted + 4), second..second + 4);
        assert_eq!(rewritten.source_span(0..4), 0..4);
        let key = rewritten.text.find("joint.").unwrap();
        let written = TWO_ROWS.find("joints.").unwrap();
        // The replaced key covers the key as written.
        assert_eq!(rewritten.source_span(key..key + 5), written..written + 6);
        // From inside the replaced key to past it: `oint.l` comes from `oints.l`.
        assert_eq!(rewritten.source_span(key + 1..key + 7), written + 1..written + 8);
    }

    #[test]
    fn a_longer_misspelling_shifts_the_text_the_other_way() {
        let source = TWO_ROWS.replace("[[joint]]", "[[jointss]]");
        let rewritten = misspelt_rows(&source).unwrap();
        assert_eq!(rewritten.text.matches("[jointss.link]").count(), 1);
        let (second, shifted) = (source.rfind("mass").unwrap(), rewritten.text.rfind("mass").unwrap());
        // Two keys replaced, each one longer.
        assert_eq!(shifted, second + 2);
        assert_eq!(rewritten.source_span(shifted..shifted + 4), second..second + 4);
    }

    #[test]
    fn only_headers_under_a_misspelt_row_header_are_rewritten() {
        // Right, or too far from `joints` to be taken for it, or after another header.
        for source in [
            "[[joints]]\n[joints.link]\n",
            "[[bones]]\n[joints.link]\n",
            "[[joint]]\n[gravity]\n[joints.link]\n",
            "[joints.link]\n[[joint]]\n",
            "[[joint.link]]\n[joints.link]\n",
            "[[\"joint\"]]\n[joints.link]\n",
        ] {
            assert!(misspelt_rows(source).is_none(), "{source}");
        }
        // The misspelling's own sub-tables keep the rows under it.
        let rewritten = misspelt_rows("[[jionts]]\n[jionts.friction]\n[joints.link]\n").unwrap();
        assert_eq!(rewritten.text, "[[jionts]]\n[jionts.friction]\n[jionts.link]\n");
    }
}
