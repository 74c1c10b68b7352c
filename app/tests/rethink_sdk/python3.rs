//! The SDK's copy for Python 3: only what Python 3 cannot parse or lacks changes.

use std::path::Path;

/// Copies `from` into `to`, each Python file with its Python 2 syntax made Python 3's.
pub fn copy_as_python3(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_as_python3(&path, &target);
        } else if path.extension().is_some_and(|e| e == "py") {
            let text = std::fs::read_to_string(&path).unwrap();
            std::fs::write(&target, python2_lists(&python3_syntax(&text))).unwrap();
        }
    }
}

/// `except X, e:` → `except X as e:`, `print x` → `print(x)`; Python 2's builtins that Python 3
/// lacks, `.viewitems()` → `.items()` and `xrange(` → `range(`; and tabs in indentation →
/// spaces to the next multiple of 8 (Python 2 read them so; Python 3 refuses them mixed with
/// spaces).
fn python3_syntax(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let body = line.trim_start();
        let indent = python2_indent(&line[..line.len() - body.len()]);
        let line = format!("{indent}{body}");
        let converted = if let Some(rest) = body.strip_prefix("except ")
            && let Some((caught, tail)) = rest.split_once(':')
            && let Some((kinds, name)) = caught.rsplit_once(", ")
            && name.chars().all(|c| c.is_alphanumeric() || c == '_')
        {
            format!("{indent}except {kinds} as {name}:{tail}")
        } else if let Some(rest) = body.strip_prefix("print ")
            && !rest.starts_with('(')
        {
            format!("{indent}print({rest})")
        } else {
            line.replace(".viewitems()", ".items()")
                .replace("xrange(", "range(")
        };
        out.push_str(&converted);
        out.push('\n');
    }
    out
}

/// Python 2's `map(..)`, `zip(..)` and `filter(..)` returned lists, which the SDK takes the
/// length of and indexes: each call is wrapped in `list(..)`, as 2to3 does. The call's end is
/// its matching parenthesis, outside string literals.
fn python2_lists(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut closes: Vec<usize> = Vec::new();
    let mut depth = 0usize;
    let mut quote: Option<char> = None;
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if let Some(q) = quote {
            out.push(c);
            if c == '\\' && i + 1 < chars.len() {
                out.push(chars[i + 1]);
                i += 1;
            } else if c == q {
                quote = None;
            }
        } else if c == '\'' || c == '"' {
            quote = Some(c);
            out.push(c);
        } else if c == '#' {
            while i < chars.len() && chars[i] != '\n' {
                out.push(chars[i]);
                i += 1;
            }
            continue;
        } else if c == '(' {
            depth += 1;
            out.push(c);
        } else if c == ')' {
            out.push(c);
            if closes.last() == Some(&depth) {
                closes.pop();
                out.push(')');
            }
            depth = depth.saturating_sub(1);
        } else {
            let starts_name = i == 0
                || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_' || chars[i - 1] == '.');
            let call = ["map(", "zip(", "filter("]
                .into_iter()
                .find(|f| starts_name && chars[i..].starts_with(&f.chars().collect::<Vec<_>>()));
            if let Some(call) = call {
                out.push_str("list(");
                out.push_str(&call[..call.len() - 1]);
                i += call.len() - 1;
                closes.push(depth + 1);
                continue;
            }
            out.push(c);
        }
        i += 1;
    }
    out
}

/// Leading whitespace as Python 2 measured it: a tab moves to the next multiple of 8.
fn python2_indent(indent: &str) -> String {
    let mut out = String::new();
    for c in indent.chars() {
        match c {
            '\t' => out.push_str(&" ".repeat(8 - out.len() % 8)),
            c => out.push(c),
        }
    }
    out
}

#[test]
fn python2s_lists_stay_lists() {
    assert_eq!(
        python2_lists(
            "e = map(operator.sub,\n        a, f(b))  # map(x)\nd = dict(zip(n, 'a)'))\nm.map(x)\n"
        ),
        "e = list(map(operator.sub,\n        a, f(b)))  # map(x)\nd = dict(list(zip(n, 'a)')))\nm.map(x)\n"
    );
}

#[test]
fn python2_syntax_is_all_that_changes() {
    let source = "try:\n    x\nexcept (OSError, IOError), e:\n    print e.strerror\n\
                  for a, b in d.viewitems():\n    print('kept')\n  \tkeep\tthis\nfor i in xrange(3):\n";
    assert_eq!(
        python3_syntax(source),
        "try:\n    x\nexcept (OSError, IOError) as e:\n    print(e.strerror)\n\
         for a, b in d.items():\n    print('kept')\n        keep\tthis\nfor i in range(3):\n"
    );
}
