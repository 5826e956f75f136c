//! `--help` describes what exists, with an example for every command.

use crate::station;

#[test]
fn every_command_has_help_with_an_example_and_no_future_features() {
    let commands: [&[&str]; 23] = [
        &[],
        &["console"],
        &["run"],
        &["experiment"],
        &["analyze"],
        &["course", "check"],
        &["course", "import"],
        &["course", "builtin"],
        &["record", "replay"],
        &["record", "resume"],
        &["record", "serial"],
        &["light", "emulate"],
        &["node", "rsu"],
        &["node", "sim"],
        &["node", "vehicle"],
        &["lesson", "list"],
        &["lesson", "run"],
        &["lesson", "watch"],
        &["lesson", "hint"],
        &["lesson", "reset"],
        &["lesson", "solution"],
        &["lesson", "check"],
        &["lesson", "report"],
    ];
    for cmd in commands {
        let mut args = cmd.to_vec();
        args.push("--help");
        let (ok, out, err) = station(&args);
        assert!(ok, "{args:?}: {err}");
        assert!(out.contains("Example"), "{args:?} has no example:\n{out}");
        for word in ["later", "future", "todo", "not yet"] {
            assert!(
                !out.to_lowercase().contains(word),
                "{args:?} speaks of {word:?}:\n{out}"
            );
        }
    }
}

#[test]
fn a_bad_scenario_is_refused_before_anything_starts() {
    let (ok, _, err) = station(&["run", "builtin:nowhere"]);
    assert!(!ok);
    assert!(
        err.contains("builtin:nowhere: no such built-in scenario"),
        "{err}"
    );
    let (ok, _, err) = station(&["console", "/no/such/launch.yaml"]);
    assert!(!ok);
    assert!(err.contains("/no/such/launch.yaml: cannot read"), "{err}");
    // The reason once, not once per link of the error chain.
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
}
