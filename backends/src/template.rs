//! Templates: text with `${name}` placeholders (`$$` is a literal `$`).
//!
//! A template is checked once, when its table is loaded, against the placeholders its
//! entry provides; expansion afterwards cannot fail (an unknown name expands to nothing,
//! which the load-time check has ruled out).

use std::ops::Range;

/// One piece of a parsed template.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Piece {
    Text(String),
    /// A placeholder with its byte range inside the template text (for diagnostics).
    Hole(String, Range<usize>),
}

/// A parsed template.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Template {
    pieces: Vec<Piece>,
}

/// A malformed template: an unterminated `${`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TemplateError {
    pub range: Range<usize>,
}

impl Template {
    pub fn parse(text: &str) -> Result<Template, TemplateError> {
        let mut pieces = Vec::new();
        let mut lit = String::new();
        let mut rest = text.char_indices().peekable();
        while let Some((i, c)) = rest.next() {
            if c != '$' {
                lit.push(c);
                continue;
            }
            match rest.peek() {
                Some((_, '$')) => {
                    rest.next();
                    lit.push('$');
                }
                Some((_, '{')) => {
                    rest.next();
                    let mut name = String::new();
                    let mut end = None;
                    for (j, d) in rest.by_ref() {
                        if d == '}' {
                            end = Some(j + 1);
                            break;
                        }
                        name.push(d);
                    }
                    let Some(end) = end else {
                        return Err(TemplateError {
                            range: i..text.len(),
                        });
                    };
                    if !lit.is_empty() {
                        pieces.push(Piece::Text(std::mem::take(&mut lit)));
                    }
                    pieces.push(Piece::Hole(name, i..end));
                }
                _ => lit.push('$'),
            }
        }
        if !lit.is_empty() {
            pieces.push(Piece::Text(lit));
        }
        Ok(Template { pieces })
    }

    /// The placeholders, in order, with their ranges.
    pub fn holes(&self) -> impl Iterator<Item = (&str, Range<usize>)> {
        self.pieces.iter().filter_map(|p| match p {
            Piece::Hole(n, r) => Some((n.as_str(), r.clone())),
            Piece::Text(_) => None,
        })
    }

    /// Expand with `lookup` giving each placeholder's text.
    pub fn expand<'a>(&self, lookup: impl Fn(&str) -> Option<&'a str>) -> String {
        let mut out = String::new();
        for p in &self.pieces {
            match p {
                Piece::Text(t) => out.push_str(t),
                Piece::Hole(n, _) => out.push_str(lookup(n).unwrap_or("")),
            }
        }
        out
    }

    /// Expand with named values.
    pub fn fill(&self, values: &[(&str, &str)]) -> String {
        self.expand(|n| values.iter().find(|(k, _)| *k == n).map(|(_, v)| *v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_expands_placeholders() {
        let t = Template::parse("if (${cond}) { $$x }").unwrap();
        let holes: Vec<_> = t.holes().collect();
        assert_eq!(holes, vec![("cond", 4..11)]);
        assert_eq!(t.fill(&[("cond", "a < b")]), "if (a < b) { $x }");
    }

    #[test]
    fn unterminated_placeholder_is_an_error() {
        assert_eq!(
            Template::parse("ab ${x").unwrap_err(),
            TemplateError { range: 3..6 }
        );
    }

    #[test]
    fn lone_dollar_is_text() {
        let t = Template::parse("$IN[${port}]").unwrap();
        assert_eq!(t.fill(&[("port", "3")]), "$IN[3]");
    }
}
