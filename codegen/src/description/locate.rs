//! Which key or value of a TOML document a byte offset falls in.
//!
//! The TOML deserializer reports an error with a byte span but not with the path of keys that
//! leads there; this walks the parsed document (which keeps every key's and value's span) to
//! recover that path, e.g. `joints[2].link.mass`.

use std::ops::Range;

use toml_edit::{Item, Table, Value};

/// One step of a path into a TOML document.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Segment {
    Key(String),
    Index(usize),
}

/// The innermost key, value or table whose span holds an offset.
#[derive(Debug, Default)]
pub(super) struct Hit {
    pub path: Vec<Segment>,
    /// The TOML type of the value there ("string", "integer", "inline table", …).
    pub found: Option<&'static str>,
}

/// The path to the innermost key, value or table of `root` whose span holds `offset`; the
/// empty path when none does.
pub(super) fn path_at(root: &Table, offset: usize) -> Hit {
    let mut hit = Hit::default();
    if !in_table(root, offset, &mut hit) {
        hit.path.clear();
    }
    hit
}

/// The paths of the tables (standard or inline) whose spans hold `offset`, innermost first,
/// ending with the root (the empty path).
pub(super) fn tables_at(root: &Table, offset: usize) -> Vec<Vec<Segment>> {
    let hit = path_at(root, offset);
    let mut tables: Vec<Vec<Segment>> = (0..=hit.path.len())
        .rev()
        .map(|len| hit.path[..len].to_vec())
        .filter(|path| path.is_empty() || is_table(root, path))
        .collect();
    tables.dedup();
    tables
}

/// The TOML type of what `path` leads to ("table", "integer", …).
pub(super) fn type_at(root: &Table, path: &[Segment]) -> Option<&'static str> {
    Some(match node_at(root, path)? {
        Node::Table(_) => "table",
        Node::Item(item) => item.type_name(),
        Node::Value(value) => value.type_name(),
    })
}

/// Whether `path` leads to a table or an inline table.
fn is_table(root: &Table, path: &[Segment]) -> bool {
    matches!(
        node_at(root, path),
        Some(
            Node::Table(_)
                | Node::Item(Item::Table(_) | Item::Value(Value::InlineTable(_)))
                | Node::Value(Value::InlineTable(_))
        )
    )
}

/// What a path leads to: a table of an array of tables, an entry of a table, or a value inside
/// an inline table or array.
#[derive(Clone, Copy)]
enum Node<'a> {
    Table(&'a Table),
    Item(&'a Item),
    Value(&'a Value),
}

fn node_at<'a>(root: &'a Table, path: &[Segment]) -> Option<Node<'a>> {
    let mut node = Node::Table(root);
    for segment in path {
        node = match (node, segment) {
            (Node::Table(table) | Node::Item(Item::Table(table)), Segment::Key(key)) => Node::Item(table.get(key)?),
            (Node::Item(Item::ArrayOfTables(tables)), Segment::Index(index)) => Node::Table(tables.get(*index)?),
            (Node::Item(Item::Value(value)) | Node::Value(value), segment) => match (value, segment) {
                (Value::InlineTable(table), Segment::Key(key)) => Node::Value(table.get(key)?),
                (Value::Array(array), Segment::Index(index)) => Node::Value(array.get(*index)?),
                _ => return None,
            },
            _ => return None,
        };
    }
    Some(node)
}

fn holds(span: Option<Range<usize>>, offset: usize) -> bool {
    span.is_some_and(|span| span.start <= offset && offset < span.end.max(span.start + 1))
}

fn in_table(table: &Table, offset: usize, hit: &mut Hit) -> bool {
    for (name, item) in table.iter() {
        hit.path.push(Segment::Key(name.to_owned()));
        if holds(table.key(name).and_then(|key| key.span()), offset) {
            hit.found = Some(item.type_name());
            return true;
        }
        if in_item(item, offset, hit) {
            return true;
        }
        hit.path.pop();
    }
    if holds(table.span(), offset) {
        hit.found = Some("table");
        return true;
    }
    false
}

fn in_item(item: &Item, offset: usize, hit: &mut Hit) -> bool {
    match item {
        Item::None => false,
        Item::Value(value) => in_value(value, offset, hit),
        Item::Table(table) => in_table(table, offset, hit),
        Item::ArrayOfTables(tables) => {
            for (index, table) in tables.iter().enumerate() {
                hit.path.push(Segment::Index(index));
                if in_table(table, offset, hit) {
                    return true;
                }
                hit.path.pop();
            }
            false
        }
    }
}

fn in_value(value: &Value, offset: usize, hit: &mut Hit) -> bool {
    match value {
        Value::Array(array) => {
            for (index, element) in array.iter().enumerate() {
                hit.path.push(Segment::Index(index));
                if in_value(element, offset, hit) {
                    return true;
                }
                hit.path.pop();
            }
        }
        Value::InlineTable(table) => {
            for (name, element) in table.iter() {
                hit.path.push(Segment::Key(name.to_owned()));
                if holds(table.key(name).and_then(|key| key.span()), offset) {
                    hit.found = Some(element.type_name());
                    return true;
                }
                if in_value(element, offset, hit) {
                    return true;
                }
                hit.path.pop();
            }
        }
        _ => {}
    }
    if holds(value.span(), offset) {
        hit.found = Some(value.type_name());
        return true;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(source: &str, needle: &str, expected: &str) {
        let document = toml_edit::ImDocument::parse(source).unwrap();
        let offset = source.find(needle).unwrap();
        let hit = path_at(document.as_table(), offset);
        let path: Vec<String> = hit
            .path
            .iter()
            .map(|segment| match segment {
                Segment::Key(key) => key.clone(),
                Segment::Index(index) => index.to_string(),
            })
            .collect();
        assert_eq!(path.join("/"), expected, "path of {needle:?} in\n{source}");
    }

    const TWO_ROWS: &str = "name = \"x\"\n[[joints]]\ntype = \"revolute\"\n\
                            [joints.link]\nmass = 1\n[[joints]]\nlimits = [0, \"b\"]\n\
                            friction.viscous = 2\nlink = { mass = 3, com = [1, 2, 3] }\n";

    #[test]
    fn finds_keys_values_and_tables() {
        check(TWO_ROWS, "name", "name");
        check(TWO_ROWS, "\"x\"", "name");
        check(TWO_ROWS, "\"revolute\"", "joints/0/type");
        check(TWO_ROWS, "mass = 1", "joints/0/link/mass");
        check(TWO_ROWS, "\"b\"", "joints/1/limits/1");
        check(TWO_ROWS, "viscous", "joints/1/friction/viscous");
        check(TWO_ROWS, "3, com", "joints/1/link/mass");
        check(TWO_ROWS, "3]", "joints/1/link/com/2");
    }

    fn tables(source: &str, needle: &str) -> Vec<String> {
        let document = toml_edit::ImDocument::parse(source).unwrap();
        let offset = source.find(needle).unwrap();
        tables_at(document.as_table(), offset)
            .iter()
            .map(|path| {
                let keys: Vec<String> = path
                    .iter()
                    .map(|segment| match segment {
                        Segment::Key(key) => key.clone(),
                        Segment::Index(index) => index.to_string(),
                    })
                    .collect();
                keys.join("/")
            })
            .collect()
    }

    #[test]
    fn finds_enclosing_tables() {
        assert_eq!(tables(TWO_ROWS, "name"), [""]);
        assert_eq!(tables(TWO_ROWS, "[joints.link]"), ["joints/0/link", "joints/0", ""]);
        assert_eq!(tables(TWO_ROWS, "{ mass"), ["joints/1/link", "joints/1", ""]);
        assert_eq!(tables(TWO_ROWS, "3]"), ["joints/1/link", "joints/1", ""]);
    }
}
