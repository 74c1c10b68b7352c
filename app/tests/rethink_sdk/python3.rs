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
            std::fs::write(&target, python3_syntax(&text)).unwrap();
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
fn python2_syntax_is_all_that_changes() {
    let source = "try:\n    x\nexcept (OSError, IOError), e:\n    print e.strerror\n\
                  for a, b in d.viewitems():\n    print('kept')\n  \tkeep\tthis\nfor i in xrange(3):\n";
    assert_eq!(
        python3_syntax(source),
        "try:\n    x\nexcept (OSError, IOError) as e:\n    print(e.strerror)\n\
         for a, b in d.items():\n    print('kept')\n        keep\tthis\nfor i in range(3):\n"
    );
}
