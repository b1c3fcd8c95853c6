//! A small GLSL preprocessor for the subset the shader sets use: `#if` / `#elif` with
//! `defined(NAME)`, `!`, `&&`, `||` and parentheses, `#ifdef`, `#ifndef`, `#else`,
//! `#endif`, and `#define NAME [value]` (recorded as defined, and kept: macros such as
//! `LIGHT_COUNT` are left for the driver to substitute). `#line` lines are dropped. What
//! it writes is one variant's source with every conditional resolved
//! (`blinn-phong shaders --dump DIR --preprocessed`).

use std::collections::HashSet;

/// `source` with its conditionals resolved: the lines of the taken branches, the
/// directives gone (except `#version`, `#extension` and `#define`). Fails, naming the
/// line, on an unbalanced conditional or an expression outside the subset.
pub(crate) fn preprocess(source: &str) -> Result<String, String> {
    let mut defined: HashSet<String> = HashSet::new();
    // Per open conditional: (this branch is taken, a branch was taken, the outside is live).
    let mut stack: Vec<(bool, bool, bool)> = Vec::new();
    let mut out = String::new();
    for (n, line) in source.lines().enumerate() {
        let at = |e: String| format!("line {}: {e}", n + 1);
        let live = stack.last().is_none_or(|&(taken, _, outer)| taken && outer);
        let trimmed = line.trim_start();
        let Some(directive) = trimmed.strip_prefix('#') else {
            if live {
                out += line;
                out.push('\n');
            }
            continue;
        };
        let directive = directive.trim_start();
        let (word, rest) = directive
            .split_once(char::is_whitespace)
            .unwrap_or((directive, ""));
        let rest = rest.split("//").next().unwrap_or("").trim();
        match word {
            "if" | "ifdef" | "ifndef" => {
                let value = match word {
                    "if" => eval(rest, &defined).map_err(at)?,
                    "ifdef" => defined.contains(rest),
                    _ => !defined.contains(rest),
                };
                stack.push((value, value, live));
            }
            "elif" => {
                let top = stack
                    .last_mut()
                    .ok_or_else(|| at("#elif without #if".into()))?;
                let value = !top.1 && eval(rest, &defined).map_err(at)?;
                top.0 = value;
                top.1 |= value;
            }
            "else" => {
                let top = stack
                    .last_mut()
                    .ok_or_else(|| at("#else without #if".into()))?;
                top.0 = !top.1;
                top.1 = true;
            }
            "endif" => {
                stack.pop().ok_or_else(|| at("#endif without #if".into()))?;
            }
            "line" => {}
            "define" if live => {
                let name = rest.split(char::is_whitespace).next().unwrap_or("");
                defined.insert(name.to_owned());
                out += line;
                out.push('\n');
            }
            "version" | "extension" if live => {
                out += line;
                out.push('\n');
            }
            "define" | "version" | "extension" => {}
            other => return Err(at(format!("#{other} is outside the subset"))),
        }
    }
    if stack.is_empty() {
        Ok(out)
    } else {
        Err(format!("{} #if without #endif", stack.len()))
    }
}

/// The value of an `#if` expression: `defined(NAME)` / `defined NAME`, `!`, `&&`, `||`,
/// parentheses.
fn eval(expr: &str, defined: &HashSet<String>) -> Result<bool, String> {
    let tokens = tokens(expr)?;
    let mut p = Parser {
        tokens: &tokens,
        at: 0,
        defined,
    };
    let v = p.or()?;
    if p.at == tokens.len() {
        Ok(v)
    } else {
        Err(format!("unexpected `{}` in `{expr}`", tokens[p.at]))
    }
}

fn tokens(expr: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let mut chars = expr.chars().peekable();
    while let Some(&c) = chars.peek() {
        if c.is_whitespace() {
            chars.next();
        } else if c.is_ascii_alphanumeric() || c == '_' {
            let mut word = String::new();
            while let Some(&c) = chars
                .peek()
                .filter(|c| c.is_ascii_alphanumeric() || **c == '_')
            {
                word.push(c);
                chars.next();
            }
            out.push(word);
        } else if c == '&' || c == '|' {
            chars.next();
            if chars.next() != Some(c) {
                return Err(format!("`{c}` alone in `{expr}`"));
            }
            out.push(format!("{c}{c}"));
        } else if "!()".contains(c) {
            chars.next();
            out.push(c.to_string());
        } else {
            return Err(format!("`{c}` is outside the subset in `{expr}`"));
        }
    }
    Ok(out)
}

struct Parser<'a> {
    tokens: &'a [String],
    at: usize,
    defined: &'a HashSet<String>,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&str> {
        self.tokens.get(self.at).map(String::as_str)
    }

    fn next(&mut self) -> Result<&str, String> {
        let t = self
            .tokens
            .get(self.at)
            .ok_or("the expression ends early")?;
        self.at += 1;
        Ok(t)
    }

    fn or(&mut self) -> Result<bool, String> {
        let mut v = self.and()?;
        while self.peek() == Some("||") {
            self.at += 1;
            v |= self.and()?;
        }
        Ok(v)
    }

    fn and(&mut self) -> Result<bool, String> {
        let mut v = self.unary()?;
        while self.peek() == Some("&&") {
            self.at += 1;
            v &= self.unary()?;
        }
        Ok(v)
    }

    fn unary(&mut self) -> Result<bool, String> {
        match self.next()? {
            "!" => Ok(!self.unary()?),
            "(" => {
                let v = self.or()?;
                match self.next()? {
                    ")" => Ok(v),
                    t => Err(format!("`{t}` where `)` was expected")),
                }
            }
            "defined" => {
                let paren = self.peek() == Some("(");
                if paren {
                    self.at += 1;
                }
                let name = self.next()?.to_owned();
                if paren && self.next()? != ")" {
                    return Err(format!("defined({name} is not closed"));
                }
                Ok(self.defined.contains(&name))
            }
            t => Err(format!("`{t}` is outside the subset")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branches_nest_and_defines_count() {
        let src = "#version 330 core\n#define A\n#line 1 1\n\
                   #if defined(A) && !defined(B)\na\n#if defined B\nx\n#else\nnot b\n#endif\n\
                   #elif defined(C)\nc\n#else\nelse\n#endif\n#ifndef A\ny\n#endif\nend\n";
        assert_eq!(
            preprocess(src).unwrap(),
            "#version 330 core\n#define A\na\nnot b\nend\n"
        );
    }

    #[test]
    fn elif_after_a_taken_branch_is_not_taken() {
        let src = "#define A\n#define C\n#if defined(A)\na\n#elif defined(C)\nc\n#endif\n\
                   #if (defined(X) || defined(C))\nxc\n#endif\n";
        assert_eq!(preprocess(src).unwrap(), "#define A\n#define C\na\nxc\n");
    }

    #[test]
    fn outside_the_subset_is_an_error() {
        assert!(
            preprocess("#if A > 1\n#endif\n")
                .unwrap_err()
                .contains("line 1")
        );
        assert!(preprocess("#if defined(A)\n").is_err());
        assert!(preprocess("#endif\n").is_err());
        assert!(preprocess("#pragma x\n").is_err());
    }
}
