//! Finding where a key path stands in the TOML source, and which key a byte offset belongs to.

use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// One step of a key path.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Seg {
    /// A table key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// Formats a key path as `robots[1].radius_m`.
pub(crate) fn path_string(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// 1-based line and column of a byte offset.
pub(crate) fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let before = &source[..source.floor_char_boundary(offset)];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The source index of a parsed document, for locating keys.
pub(crate) struct SourceIndex<'a> {
    source: &'a str,
    root: Option<Spanned<DeTable<'a>>>,
}

impl<'a> SourceIndex<'a> {
    /// Parses `source` for spans (a document that does not parse gives no locations).
    pub(crate) fn new(source: &'a str) -> Self {
        Self { source, root: DeTable::parse(source).ok() }
    }

    /// The line and column of the deepest part of `path` present in the file.
    pub(crate) fn locate(&self, path: &[Seg]) -> (usize, usize) {
        let Some(root) = &self.root else { return (0, 0) };
        let mut span = 0..0;
        let mut table: Option<&DeTable<'_>> = Some(root.get_ref());
        let mut value: Option<&DeValue<'_>> = None;
        for seg in path {
            let next = match (seg, table, value) {
                (Seg::Key(k), Some(t), _) => t.iter().find(|(key, _)| key.get_ref() == k).map(|(_, v)| v),
                (Seg::Index(i), _, Some(DeValue::Array(a))) => a.get(*i),
                _ => None,
            };
            let Some(next) = next else { break };
            span = next.span();
            value = Some(next.get_ref());
            table = next.get_ref().as_table();
        }
        line_column(self.source, span.start)
    }

    /// The key path of the deepest key or value whose text contains byte `offset`.
    pub(crate) fn path_at(&self, offset: usize) -> Vec<Seg> {
        let mut path = Vec::new();
        if let Some(root) = &self.root {
            walk_table(root.get_ref(), offset, &mut path);
        }
        path
    }
}

fn walk_table(table: &DeTable<'_>, offset: usize, path: &mut Vec<Seg>) {
    for (key, value) in table.iter() {
        let in_key = key.span().contains(&offset);
        let in_value = value.span().contains(&offset) || value.span().start == offset;
        if in_key || in_value {
            path.push(Seg::Key(key.get_ref().to_string()));
            if in_value {
                walk_value(value.get_ref(), offset, path);
            }
            return;
        }
    }
    // Tables of an array of tables can have spans that cover only their header; fall back to
    // the nearest entry that starts before the offset.
    let mut best: Option<(&Spanned<toml::de::DeString<'_>>, &Spanned<DeValue<'_>>)> = None;
    for (key, value) in table.iter() {
        if key.span().start <= offset && best.is_none_or(|(bk, _)| bk.span().start < key.span().start) {
            best = Some((key, value));
        }
    }
    if let Some((key, value)) = best {
        let descend = match value.get_ref() {
            DeValue::Array(a) => a.iter().any(|v| v.get_ref().is_table()),
            DeValue::Table(_) => true,
            _ => false,
        };
        if descend {
            path.push(Seg::Key(key.get_ref().to_string()));
            walk_value(value.get_ref(), offset, path);
        }
    }
}

fn walk_value(value: &DeValue<'_>, offset: usize, path: &mut Vec<Seg>) {
    match value {
        DeValue::Table(t) => walk_table(t, offset, path),
        DeValue::Array(a) => {
            let mut chosen = None;
            for (i, item) in a.iter().enumerate() {
                if item.span().contains(&offset) {
                    chosen = Some(i);
                    break;
                }
                if item.span().start <= offset {
                    chosen = Some(i);
                }
            }
            if let Some(i) = chosen {
                path.push(Seg::Index(i));
                walk_value(a[i].get_ref(), offset, path);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_counts_from_one() {
        assert_eq!(line_column("ab\ncd", 4), (2, 2), "d is line 2 column 2");
        assert_eq!(line_column("ab", 0), (1, 1), "start of file");
    }

    #[test]
    fn locate_finds_array_of_tables_entries() {
        let src = "name = \"x\"\n[[robots]]\nname = \"a\"\n[[robots]]\nname = \"b\"\nradius_m = -1.0\n";
        let index = SourceIndex::new(src);
        let path = [Seg::Key("robots".into()), Seg::Index(1), Seg::Key("radius_m".into())];
        assert_eq!(index.locate(&path), (6, 12), "the value -1.0");
        assert_eq!(path_string(&path), "robots[1].radius_m", "path formatting");
    }
}
