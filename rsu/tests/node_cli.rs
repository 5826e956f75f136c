//! The `rsu` node's command line, before any ROS traffic.

/// Run `rsu` against a master address where nothing listens; returns
/// (exit ok, stderr).
fn rsu(args: &[&str]) -> (bool, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rsu"))
        .args(args)
        .env("ROS_MASTER_URI", "http://127.0.0.1:9/")
        .output()
        .expect("rsu runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_arguments_are_refused_before_touching_ros() {
    let (ok, err) = rsu(&["--mode", "flying"]);
    assert!(!ok);
    assert!(
        err.contains("unknown mode \"flying\": expected crosswalk, four-way or manual"),
        "{err}"
    );
    let (ok, err) = rsu(&["--green-s", "0"]);
    assert!(!ok);
    assert!(err.contains("green_s: 0 s is not a duration"), "{err}");
}

#[test]
fn without_a_master_and_without_embedding_it_says_so() {
    let (ok, err) = rsu(&[]);
    assert!(!ok);
    assert!(
        err.contains("no ROS master answers at http://127.0.0.1:9/"),
        "{err}"
    );
}
