use super::*;

/// Every `station ...` command the README and the book show, as a
/// console line (`$ station ...`) or in code (`` `station ...` ``).
fn documented_commands() -> Vec<(String, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = vec![root.join("README.md"), root.join("ARCHITECTURE.md")];
    let mut dirs = vec![root.join("book/src")];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap().filter_map(Result::ok) {
            let p = e.path();
            if p.is_dir() && !p.ends_with("generated") {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "md") {
                files.push(p);
            }
        }
    }
    let mut out = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let name = f.display().to_string();
        for line in text.lines() {
            if let Some(cmd) = line.trim_start().strip_prefix("$ station") {
                let cmd = cmd.split(" #").next().unwrap_or_default();
                let cmd = cmd.split(['>', '|']).next().unwrap_or_default();
                out.push((name.clone(), format!("station{cmd}")));
            }
        }
        // Code spans, joined across a line break.
        let flat = text.replace('\n', " ");
        for (i, span) in flat.split('`').enumerate() {
            if i % 2 == 1 && span.starts_with("station ") {
                out.push((name.clone(), span.to_owned()));
            }
        }
    }
    out
}

/// Every command's `--help`, depth first, each under its path.
fn all_help() -> String {
    fn walk(cmd: &mut clap::Command, path: &str, out: &mut String) {
        let help = cmd.render_long_help().to_string();
        let _ = writeln!(out, "==== {path} --help\n{}", help.trim_end());
        let subs: Vec<String> = cmd
            .get_subcommands()
            .filter(|s| s.get_name() != "help")
            .map(|s| s.get_name().to_owned())
            .collect();
        for name in subs {
            if let Some(sub) = cmd.find_subcommand_mut(&name) {
                walk(sub, &format!("{path} {name}"), out);
            }
        }
    }
    use clap::CommandFactory as _;
    use std::fmt::Write as _;
    let mut cmd = Cli::command().term_width(100);
    cmd.build();
    let mut out = String::new();
    walk(&mut cmd, "station", &mut out);
    out
}

/// A change to any option, default or example shows here: review it,
/// and the book's pages that name it (`cargo insta review`).
#[test]
fn the_help_of_every_command_is_as_reviewed() {
    insta::assert_snapshot!("help", all_help());
}

#[test]
fn every_documented_command_is_one_the_station_takes() {
    use clap::error::ErrorKind;
    let mut wrong = Vec::new();
    let mut checked = 0;
    for (file, cmd) in documented_commands() {
        // A list of choices or an elided part is prose, not a command.
        if cmd.contains("...") || cmd.contains('|') {
            continue;
        }
        let mut placeholder = false;
        let words: Vec<String> = cmd
            .split_whitespace()
            .map(|w| w.trim_matches(|c| matches!(c, '"' | '\'' | '[' | ']')))
            .map(|w| {
                let upper = !w.is_empty()
                    && w.chars().any(|c| c.is_ascii_uppercase())
                    && w.chars()
                        .all(|c| c.is_ascii_uppercase() || "._:-[]".contains(c));
                if upper || w.starts_with('<') {
                    placeholder = true;
                    if w == "N" || w == "K" {
                        "1".to_owned()
                    } else {
                        "x".to_owned()
                    }
                } else {
                    w.to_owned()
                }
            })
            .collect();
        checked += 1;
        let Err(e) = Cli::try_parse_from(&words) else {
            continue;
        };
        // Naming a command without its arguments is prose too.
        let fine = match e.kind() {
            ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::MissingRequiredArgument
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => true,
            ErrorKind::InvalidValue | ErrorKind::ValueValidation => placeholder,
            _ => false,
        };
        if !fine {
            let first = e.to_string().lines().next().unwrap_or_default().to_owned();
            wrong.push(format!("{file}: `{cmd}`: {first}"));
        }
    }
    assert!(checked > 60, "{checked} commands found");
    assert!(
        wrong.is_empty(),
        "{} documented commands the station refuses:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}
