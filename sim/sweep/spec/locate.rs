//! Source locations of keys in the scenario text, for error messages and file order.
//!
//! `toml::Table` (without the `preserve_order` feature) forgets both where a key was written and
//! in which order; the engine needs both (errors name `line:col`, grid axes expand in file
//! order). The [`Locator`] re-parses the source text with `toml_edit`, which keeps byte spans,
//! and answers "where is this key path" queries. When the source cannot be parsed or a key is not
//! found (the caller's table was built in code), locations are simply unknown.

use toml_edit::{ImDocument, Item, TableLike, Value};

/// One step of a key path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Seg {
    /// A key of a table or inline table.
    Key(String),
    /// An element of an array or array of tables.
    Index(usize),
}

/// Joins a key path for display: `sweep.series[1].axes.budget_bytes`.
pub(crate) fn display_path(segs: &[Seg]) -> String {
    let mut out = String::new();
    for seg in segs {
        match seg {
            Seg::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Seg::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// Answers span queries on the parsed source text.
pub(crate) struct Locator {
    doc: Option<ImDocument<String>>,
}

enum Node<'a> {
    Item(&'a Item),
    Value(&'a Value),
    Table(&'a toml_edit::Table),
}

impl<'a> Node<'a> {
    fn table_like(&self) -> Option<&'a dyn TableLike> {
        match self {
            Node::Item(item) => item.as_table_like(),
            Node::Value(value) => value.as_inline_table().map(|t| t as &dyn TableLike),
            Node::Table(table) => Some(*table as &dyn TableLike),
        }
    }

    /// Follows one segment; returns the span of the key (or element) and the child node.
    fn step(&self, seg: &Seg) -> Option<(Option<std::ops::Range<usize>>, Node<'a>)> {
        match seg {
            Seg::Key(k) => {
                let (key, item) = self.table_like()?.get_key_value(k)?;
                Some((key.span(), Node::Item(item)))
            }
            Seg::Index(i) => match self {
                Node::Item(Item::ArrayOfTables(aot)) => {
                    let table = aot.get(*i)?;
                    Some((table.span(), Node::Table(table)))
                }
                Node::Item(Item::Value(Value::Array(arr))) | Node::Value(Value::Array(arr)) => {
                    let value = arr.get(*i)?;
                    Some((value.span(), Node::Value(value)))
                }
                _ => None,
            },
        }
    }
}

impl Locator {
    /// Parses `source`; an unparsable source gives a locator that knows no location.
    pub(crate) fn new(source: &str) -> Self {
        Locator { doc: ImDocument::parse(source.to_string()).ok() }
    }

    /// Byte span of the last segment of `segs` (key or element), if found.
    pub(crate) fn span(&self, segs: &[Seg]) -> Option<std::ops::Range<usize>> {
        let doc = self.doc.as_ref()?;
        let mut node = Node::Item(doc.as_item());
        let mut span = None;
        for seg in segs {
            let (s, next) = node.step(seg)?;
            span = s;
            node = next;
        }
        span
    }

    /// Byte offset where the key path starts in the source (used to sort keys in file order).
    pub(crate) fn position(&self, segs: &[Seg]) -> Option<usize> {
        self.span(segs).map(|s| s.start)
    }

    /// 1-based `(line, column)` of the key path, or `(0, 0)` when unknown.
    pub(crate) fn line_col(&self, segs: &[Seg]) -> (usize, usize) {
        let (Some(doc), Some(offset)) = (self.doc.as_ref(), self.position(segs)) else {
            return (0, 0);
        };
        let before = &doc.raw()[..offset.min(doc.raw().len())];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let col = before[line_start..].chars().count() + 1;
        (line, col)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(k: &str) -> Seg {
        Seg::Key(k.to_string())
    }

    #[test]
    fn finds_quoted_dotted_and_array_keys() {
        let src = "[sweep]\nseeds = [1, 2]\n[sweep.grid]\n\"a.b\" = [1]\nc.d = [2]\n\
                   [[sweep.series]]\nname = \"x\"\n";
        let loc = Locator::new(src);
        assert_eq!(loc.line_col(&[key("sweep"), key("seeds")]), (2, 1));
        assert_eq!(loc.line_col(&[key("sweep"), key("seeds"), Seg::Index(1)]), (2, 13));
        assert_eq!(loc.line_col(&[key("sweep"), key("grid"), key("a.b")]), (4, 1));
        assert_eq!(loc.line_col(&[key("sweep"), key("grid"), key("c"), key("d")]), (5, 3));
        let name = [key("sweep"), key("series"), Seg::Index(0), key("name")];
        assert_eq!(loc.line_col(&name), (7, 1));
        assert_eq!(loc.line_col(&[key("sweep"), key("nope")]), (0, 0));
    }

    #[test]
    fn unparsable_source_knows_nothing() {
        let loc = Locator::new("[sweep\n");
        assert_eq!(loc.line_col(&[key("sweep")]), (0, 0));
    }

    #[test]
    fn display_joins_keys_and_indices() {
        let segs = [key("sweep"), key("series"), Seg::Index(1), key("name")];
        assert_eq!(display_path(&segs), "sweep.series[1].name");
    }
}
