//! The lot-day page as the rehearsal reads it: every command of its
//! `console` blocks (`$ station ...`) and every `Keys:` paragraph, in the
//! page's order. Pure: the page's text in, the steps out.
//!
//! A `Keys:` paragraph names keys as `<kbd>KEY</kbd>` and text to type as
//! `` `text` ``; the words between say when, for the reader (the
//! rehearsal knows when from the lot itself).

/// One step of the page.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Step {
    /// A command line, as typed after `$ `.
    Command(String),
    /// Keys pressed in the console that is open.
    Keys(Vec<Key>),
}

/// One thing typed in the console.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Key {
    /// A key by its name on the page: `space`, `Enter`, `q`, `G`, ...
    Press(String),
    /// Characters typed as they are.
    Type(String),
}

/// The page's steps, in order.
///
/// # Errors
/// A `Keys:` paragraph with nothing to press, or a `<kbd>` left open: the
/// page says something the rehearsal cannot do.
pub fn steps(page: &str) -> Result<Vec<Step>, String> {
    let mut out = Vec::new();
    let mut in_console = false;
    let mut keys: Option<String> = None;
    for (i, line) in page.lines().enumerate() {
        let t = line.trim();
        if let Some(para) = keys.as_mut() {
            if t.is_empty() {
                out.push(Step::Keys(parse_keys(para, i)?));
                keys = None;
            } else {
                para.push(' ');
                para.push_str(t);
            }
            continue;
        }
        if t.starts_with("```") {
            in_console = !in_console && t.trim_start_matches('`').trim() == "console";
            continue;
        }
        if in_console {
            if let Some(cmd) = t.strip_prefix("$ ") {
                out.push(Step::Command(cmd.trim().to_owned()));
            }
        } else if let Some(rest) = t.strip_prefix("Keys:") {
            keys = Some(rest.to_owned());
        }
    }
    if let Some(para) = keys {
        out.push(Step::Keys(parse_keys(&para, page.lines().count())?));
    }
    Ok(out)
}

/// The keys of one paragraph (ending at line `end`, for errors).
fn parse_keys(para: &str, end: usize) -> Result<Vec<Key>, String> {
    let mut out = Vec::new();
    let mut rest = para;
    loop {
        let kbd = rest.find("<kbd>");
        let code = rest.find('`');
        match (kbd, code) {
            (Some(k), c) if c.is_none_or(|c| k < c) => {
                let after = &rest[k + 5..];
                let close = after.find("</kbd>").ok_or_else(|| {
                    format!("line {end}: a <kbd> with no </kbd> in the Keys paragraph")
                })?;
                out.push(Key::Press(after[..close].trim().to_owned()));
                rest = &after[close + 6..];
            }
            (_, Some(c)) => {
                let after = &rest[c + 1..];
                let close = after
                    .find('`')
                    .ok_or_else(|| format!("line {end}: a ` left open in the Keys paragraph"))?;
                out.push(Key::Type(after[..close].to_owned()));
                rest = &after[close + 1..];
            }
            _ => break,
        }
    }
    if out.is_empty() {
        return Err(format!("line {end}: a Keys paragraph names no key"));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_and_keys_come_in_the_pages_order() {
        let page = "# Day\n\nSome `code` in prose.\n\n```console\n$ station console lot-day.yaml\n```\n\n\
                    Keys: <kbd>r</kbd>, then `northbound`\nand <kbd>Enter</kbd>.\n\n\
                    ```yaml\n$ not a command\n```\n\n```console\n$ station course check lot.yaml\nok\n```\n";
        assert_eq!(
            steps(page).unwrap(),
            [
                Step::Command("station console lot-day.yaml".into()),
                Step::Keys(vec![
                    Key::Press("r".into()),
                    Key::Type("northbound".into()),
                    Key::Press("Enter".into())
                ]),
                Step::Command("station course check lot.yaml".into()),
            ]
        );
    }

    #[test]
    fn a_keys_paragraph_that_cannot_be_typed_is_an_error() {
        assert!(steps("Keys: press the red button\n")
            .unwrap_err()
            .contains("names no key"));
        assert!(steps("Keys: <kbd>q\n").unwrap_err().contains("no </kbd>"));
    }

    #[test]
    fn the_shipped_page_has_the_whole_day() {
        let page = include_str!("../../../book/src/lot-day.md");
        let steps = steps(page).unwrap();
        let commands: Vec<&str> = steps
            .iter()
            .filter_map(|s| match s {
                Step::Command(c) => Some(c.as_str()),
                Step::Keys(_) => None,
            })
            .collect();
        for want in [
            "station console lot-day.yaml",
            "station course merge",
            "station lesson grade",
        ] {
            assert!(
                commands.iter().any(|c| c.starts_with(want)),
                "{want}: {commands:?}"
            );
        }
        assert!(steps
            .iter()
            .any(|s| matches!(s, Step::Keys(k) if k.contains(&Key::Press("space".into())))));
    }
}
