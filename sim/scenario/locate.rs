//! Where a dotted key lives in the source text: spans of keys and values from a parsed
//! `toml_edit::ImDocument`, mapped to 1-based line:column.

use toml_edit::{ImDocument, Item, Value};

/// One key or array element found in the document.
#[derive(Debug, Clone)]
struct Entry {
    path: String,
    key_span: Option<std::ops::Range<usize>>,
    value_span: Option<std::ops::Range<usize>>,
}

/// Index of all dotted paths of one document with their byte spans.
#[derive(Debug, Clone, Default)]
pub struct Locator {
    src: String,
    entries: Vec<Entry>,
}

impl Locator {
    pub fn new(doc: &ImDocument<&str>) -> Self {
        let mut entries = Vec::new();
        walk_table_like(
            doc.as_table().iter().map(|(k, _)| k.to_string()).collect(),
            "",
            &mut |k| doc.as_table().get_key_value(k).map(|(key, item)| (key.span(), item)),
            &mut entries,
        );
        Self { src: doc.raw().to_string(), entries }
    }

    /// 1-based (line, column) of byte offset `pos`.
    pub fn line_col(&self, pos: usize) -> (usize, usize) {
        line_col(&self.src, pos)
    }

    /// Span of the value at `path`, else of its key, else of the nearest ancestor present.
    pub fn span_of(&self, path: &str) -> usize {
        let mut p = path.to_string();
        loop {
            if let Some(e) = self.entries.iter().find(|e| e.path == p) {
                let span = if p == path {
                    e.value_span.clone().or(e.key_span.clone())
                } else {
                    e.key_span.clone().or(e.value_span.clone())
                };
                if let Some(s) = span {
                    return s.start;
                }
            }
            match parent(&p) {
                Some(q) => p = q,
                None => return 0,
            }
        }
    }

    /// (line, col) of `path` (see [`Locator::span_of`]).
    pub fn locate(&self, path: &str) -> (usize, usize) {
        self.line_col(self.span_of(path))
    }

    /// The deepest dotted path whose key or value contains byte `pos`; else the last key that
    /// starts before `pos`.
    pub fn path_at(&self, pos: usize) -> String {
        let contains = |s: &Option<std::ops::Range<usize>>| {
            s.as_ref().is_some_and(|r| r.start <= pos && pos < r.end.max(r.start + 1))
        };
        let best = self
            .entries
            .iter()
            .filter(|e| contains(&e.key_span) || contains(&e.value_span))
            .max_by_key(|e| e.path.len());
        if let Some(e) = best {
            return e.path.clone();
        }
        self.entries
            .iter()
            .filter(|e| e.key_span.as_ref().is_some_and(|r| r.start <= pos))
            .max_by_key(|e| e.key_span.as_ref().map(|r| r.start))
            .map(|e| e.path.clone())
            .unwrap_or_default()
    }
}

/// 1-based (line, column in characters) of byte offset `pos` in `src`.
pub fn line_col(src: &str, pos: usize) -> (usize, usize) {
    let mut pos = pos.min(src.len());
    while !src.is_char_boundary(pos) {
        pos -= 1;
    }
    let before = &src[..pos];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    (line, before[line_start..].chars().count() + 1)
}

fn parent(path: &str) -> Option<String> {
    let cut = path.rfind(['.', '['])?;
    Some(path[..cut].to_string())
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

type KeyLookup<'a, 'd> = dyn FnMut(&str) -> Option<(Option<std::ops::Range<usize>>, &'d Item)> + 'a;

fn walk_table_like<'d>(
    keys: Vec<String>,
    prefix: &str,
    lookup: &mut KeyLookup<'_, 'd>,
    out: &mut Vec<Entry>,
) {
    for k in keys {
        if let Some((key_span, item)) = lookup(&k) {
            let path = join(prefix, &k);
            out.push(Entry { path: path.clone(), key_span, value_span: item.span() });
            walk_item(item, &path, out);
        }
    }
}

fn walk_item(item: &Item, path: &str, out: &mut Vec<Entry>) {
    match item {
        Item::Table(t) => {
            let keys = t.iter().map(|(k, _)| k.to_string()).collect();
            walk_table_like(
                keys,
                path,
                &mut |k| t.get_key_value(k).map(|(a, b)| (a.span(), b)),
                out,
            );
        }
        Item::ArrayOfTables(a) => {
            for (i, t) in a.iter().enumerate() {
                let p = format!("{path}[{i}]");
                out.push(Entry { path: p.clone(), key_span: None, value_span: t.span() });
                let keys = t.iter().map(|(k, _)| k.to_string()).collect();
                walk_table_like(
                    keys,
                    &p,
                    &mut |k| t.get_key_value(k).map(|(a, b)| (a.span(), b)),
                    out,
                );
            }
        }
        Item::Value(v) => walk_value(v, path, out),
        Item::None => {}
    }
}

fn walk_value(v: &Value, path: &str, out: &mut Vec<Entry>) {
    match v {
        Value::InlineTable(t) => {
            let keys = t.iter().map(|(k, _)| k.to_string()).collect();
            walk_table_like(
                keys,
                path,
                &mut |k| t.get_key_value(k).map(|(a, b)| (a.span(), b)),
                out,
            );
        }
        Value::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                let p = format!("{path}[{i}]");
                out.push(Entry { path: p.clone(), key_span: None, value_span: e.span() });
                walk_value(e, &p, out);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_map_to_line_and_column() {
        let src = "[a]\nx = 1\n[[a.v]]\ny = [1, { z = 2 }]\n";
        let doc = ImDocument::parse(src).expect("test document parses");
        let loc = Locator::new(&doc);
        assert_eq!(loc.locate("a.x"), (2, 5));
        assert_eq!(loc.locate("a.v[0].y[1].z"), (4, 15));
        // Absent key: nearest ancestor's key.
        // Absent key: located at its nearest ancestor present in the file.
        assert_eq!(loc.locate("a.v[0].w").0, 3);
        assert_eq!(loc.locate("b.c"), (1, 1));
        let pos = src.find("z =").expect("present");
        assert_eq!(loc.path_at(pos), "a.v[0].y[1].z");
    }
}
