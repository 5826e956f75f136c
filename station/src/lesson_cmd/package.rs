//! Writing the work folder's cargo package and building it, in the
//! checkout's target folder with the station's profile and features, with
//! a progress line while cargo works.

use super::exec::strip_ansi;
use super::jail::Jail;
use anyhow::{bail, Context, Result};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// The target folder the lesson builds share: the checkout's own, so a
/// lesson build reuses every dependency the station's build compiled (the
/// work package's features and profiles are the station's: see
/// [`write_package`]).
pub(super) fn target_dir() -> PathBuf {
    std::env::var_os("STATION_LESSONS_TARGET")
        .map_or_else(|| lessons::checkout().join("target"), PathBuf::from)
}

/// The lessons build with the station's own profile (`cargo run --release`
/// built the dependencies in release: a lesson reuses them), the student's
/// code itself unoptimised with debug assertions and overflow checks.
pub(super) const RELEASE: bool = !cfg!(debug_assertions);
pub(super) const PROFILE_DIR: &str = if RELEASE { "release" } else { "debug" };

/// The tables of the checkout's `Cargo.toml` a lesson's package takes as
/// they are: its profiles (less those of [`REBUILT`]), so that a registry
/// crate built with the same profile, features and lock has the same hash
/// and the lesson build finds it built; and its `[patch]`es (the vendored
/// crates: their PATCHED.md), their paths made the checkout's, so that the
/// lesson builds what the project builds, never the registry's.
pub(super) fn workspace_tables(manifest: &str, root: &Path) -> Result<toml::Table> {
    let workspace: toml::Table =
        toml::from_str(manifest).context("reading the checkout's Cargo.toml")?;
    let mut kept = toml::Table::new();
    if let Some(toml::Value::Table(mut profile)) = workspace.get("profile").cloned() {
        if let Some(packages) = profile
            .get_mut("release")
            .and_then(|r| r.get_mut("package"))
            .and_then(toml::Value::as_table_mut)
        {
            packages.retain(|name, _| !REBUILT.iter().any(|(rebuilt, _)| *rebuilt == name));
        }
        kept.insert("profile".into(), profile.into());
    }
    if let Some(toml::Value::Table(mut patch)) = workspace.get("patch").cloned() {
        for (_, source) in &mut patch {
            let Some(source) = source.as_table_mut() else {
                continue;
            };
            for (_, spec) in source {
                let Some(spec) = spec.as_table_mut() else {
                    continue;
                };
                if let Some(relative) = spec.get("path").and_then(toml::Value::as_str) {
                    let absolute = root.join(relative).display().to_string().replace('\\', "/");
                    spec.insert("path".into(), absolute.into());
                }
            }
        }
        kept.insert("patch".into(), patch.into());
    }
    Ok(kept)
}

/// The crates a lesson's release build compiles again whatever the
/// station built: the project's own (cargo hashes a path crate by its
/// path from the workspace's root, and the work folder is a workspace of
/// its own) and those built on the patched XML-RPC crate. Each at the
/// lowest optimisation that keeps the lessons quick: the simulator's
/// crates run the scenarios, the others are only linked or send a few
/// messages.
pub(super) const REBUILT: [(&str, u8); 9] = [
    ("xml-rpc", 0),
    ("rosrust", 0),
    ("ros-core-rs", 0),
    ("ros-glue", 0),
    ("station", 0),
    ("lessons", 2),
    ("waypoints", 3),
    ("rsu", 3),
    ("vehicle", 3),
];

/// Write `dir/Cargo.toml`: a package of `bins` against the checkout.
pub(super) fn write_package(dir: &Path, name: &str, bins: &[(String, PathBuf)]) -> Result<()> {
    let root = lessons::checkout();
    let path = |p: &str| root.join(p).display().to_string().replace('\\', "/");
    let workspace = root.join("Cargo.toml");
    let mut tables = workspace_tables(
        &std::fs::read_to_string(&workspace)
            .with_context(|| format!("reading {}", workspace.display()))?,
        &root,
    )
    .with_context(|| format!("reading {}", workspace.display()))?;
    add_package_profiles(&mut tables, name);
    let tables = toml::to_string(&tables).context("writing the lesson package's profiles")?;
    // `station` is a dependency only so that cargo resolves every shared
    // crate with the station's features (and so finds them built); an
    // exercise may not name it (`lessons::verdict`).
    let mut toml = format!(
        "# Written by `station lesson`: the exercises, built against the project.\n\
         [package]\nname = \"{name}\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
         [workspace]\n\n[dependencies]\n\
         waypoints = {{ path = \"{}\" }}\nrsu = {{ path = \"{}\" }}\nvehicle = {{ path = \"{}\" }}\n\
         lessons = {{ path = \"{}\" }}\nros-glue = {{ path = \"{}\" }}\nrosrust = \"0.9.12\"\n\
         station = {{ path = \"{}\" }}\n\n\
         [dev-dependencies]\nproptest = {{ version = \"1.6\", default-features = false, features = [\"std\"] }}\n\n\
         # The project's profiles and patches (its Cargo.toml), the student's\n\
         # code unoptimised and checked, and the project's crates rebuilt.\n\
         {tables}",
        path("waypoints"),
        path("rsu"),
        path("vehicle"),
        path("lessons"),
        path("rsu/ros-glue"),
        path("station"),
    );
    for (bin, file) in bins {
        let _ = write!(
            toml,
            "\n[[bin]]\nname = \"{bin}\"\npath = \"{}\"\n",
            file.display().to_string().replace('\\', "/")
        );
    }
    let manifest = dir.join("Cargo.toml");
    if std::fs::read_to_string(&manifest).ok().as_deref() != Some(toml.as_str()) {
        write_whole(&manifest, &toml)?;
    }
    // The project's own lock (cargo trims it to what the package uses):
    // the same versions as the project, nothing to fetch. Copied again
    // only when the package's is not the project's trimmed (copying every
    // time made cargo resolve and trim it again at every build: 4-5 s of
    // a one-line edit).
    let lock = dir.join("Cargo.lock");
    let project = std::fs::read_to_string(root.join("Cargo.lock"))
        .with_context(|| format!("reading {}", root.join("Cargo.lock").display()))?;
    let ours = std::fs::read_to_string(&lock).unwrap_or_default();
    if !lock_is_projects(&ours, &project) {
        write_whole(&lock, &project)
            .with_context(|| format!("copying the project's Cargo.lock to {}", lock.display()))?;
    }
    Ok(())
}

/// Write `text` to `path` whole or not at all: a cargo of another station
/// building from the same folder (a student's run beside the console's
/// lesson car, two gradings) reads the old file or the new, never half.
pub(super) fn write_whole(path: &Path, text: &str) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let part = path.with_file_name(format!(".{name}.{}.part", std::process::id()));
    let written = std::fs::write(&part, text).and_then(|()| std::fs::rename(&part, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&part);
    }
    written.with_context(|| format!("writing {}", path.display()))
}

/// The lesson package's own release profiles: the student's code
/// unoptimised with debug assertions and overflow checks, and each of
/// [`REBUILT`] at its level.
fn add_package_profiles(tables: &mut toml::Table, name: &str) {
    let table = |entries: &[(&str, toml::Value)]| {
        entries
            .iter()
            .map(|(k, v)| ((*k).to_owned(), v.clone()))
            .collect::<toml::Table>()
    };
    let packages = ["profile", "release", "package"]
        .iter()
        .fold(tables, |t, key| {
            let entry = t
                .entry((*key).to_owned())
                .or_insert_with(|| toml::Table::new().into());
            if !entry.is_table() {
                *entry = toml::Table::new().into();
            }
            entry.as_table_mut().expect("made a table above")
        });
    packages.insert(
        name.to_owned(),
        table(&[
            ("opt-level", 0.into()),
            ("debug", "line-tables-only".into()),
            ("debug-assertions", true.into()),
            ("overflow-checks", true.into()),
        ])
        .into(),
    );
    for (crate_name, opt) in REBUILT {
        packages.insert(
            crate_name.to_owned(),
            table(&[
                ("opt-level", i64::from(opt).into()),
                ("debug", false.into()),
            ])
            .into(),
        );
    }
}

/// Whether lock file `ours` is `project`'s, trimmed: the same header,
/// and every registry package in it pinned as the project pins it (name,
/// version, source and checksum; its list of dependencies may be
/// trimmed). An entry changed by hand (another version, another source, no
/// checksum) is not.
#[must_use]
pub fn lock_is_projects(ours: &str, project: &str) -> bool {
    /// A lock's header and its registry packages' pins.
    fn pins(lock: &str) -> (String, Vec<String>) {
        let mut blocks = lock.split("\n[[package]]\n");
        let head = blocks.next().unwrap_or("").trim_end().to_owned();
        let pins = blocks
            .filter(|b| b.lines().any(|l| l.starts_with("source = ")))
            .map(|b| {
                b.lines()
                    .filter(|l| {
                        ["name = ", "version = ", "source = ", "checksum = "]
                            .iter()
                            .any(|k| l.starts_with(k))
                    })
                    .collect::<Vec<_>>()
                    .join("\n")
            })
            .collect();
        (head, pins)
    }
    let ((our_head, ours), (head, project)) = (pins(ours), pins(project));
    let known: std::collections::BTreeSet<&String> = project.iter().collect();
    our_head == head
        && !ours.is_empty()
        && ours
            .iter()
            .all(|p| p.contains("checksum = ") && known.contains(p))
}

pub(super) fn cargo(jail: &Jail, dir: &Path) -> Command {
    let mut c = jail.build_command(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    c.current_dir(dir)
        .env(
            "CARGO_TARGET_DIR",
            jail.target.clone().unwrap_or_else(target_dir),
        )
        .stdin(Stdio::null());
    // The same build whoever calls: cargo fingerprints both, and a build
    // under another value rebuilds the project's crates in place (a
    // caller's `CARGO_INCREMENTAL=0` cost a lesson build 80 s, and as
    // much again on switching back). No incremental state, since the
    // project's crates do not change between a student's builds; and no
    // unstable switch of the stable compiler for a student's code.
    c.env("CARGO_INCREMENTAL", "0")
        .env_remove("RUSTC_BOOTSTRAP");
    if jail.is_sandbox() {
        // Nothing to fetch: the project's lock, the registry as it is.
        c.arg("--offline");
    }
    c
}

/// `cargo SUB` in `dir`, with the station's own profile.
pub(super) fn cargo_sub(jail: &Jail, dir: &Path, sub: &str) -> Command {
    let mut c = cargo(jail, dir);
    c.arg(sub);
    if RELEASE {
        c.arg("--release");
    }
    c
}

/// What one cargo build of some binaries gave: each binary's executable,
/// or the compiler's errors about it.
#[derive(Debug, Default)]
pub(super) struct Built {
    pub(super) exes: BTreeMap<String, PathBuf>,
    pub(super) errors: BTreeMap<String, String>,
    /// Errors in a crate the package depends on (the project's own, say,
    /// mid-edit): every binary's, since none of them can build.
    pub(super) dependency_errors: String,
}

impl Built {
    /// `bin`'s executable, or what stopped it.
    pub(super) fn take(&mut self, bin: &str) -> std::result::Result<PathBuf, String> {
        match (self.exes.remove(bin), self.errors.remove(bin)) {
            (Some(exe), None) => Ok(exe),
            (_, Some(errors)) => Err(errors),
            (None, None) if !self.dependency_errors.is_empty() => Err(format!(
                "a crate it depends on does not build:\n{}",
                self.dependency_errors
            )),
            (None, None) => Err(format!("cargo did not build {bin}")),
        }
    }
}

/// Build the test harnesses (or the binaries) of `bins`, every binary of
/// the package if none is named, in one cargo run that goes on past a
/// binary that does not compile.
pub(super) fn build_bins(jail: &Jail, dir: &Path, bins: &[&str], tests: bool) -> Result<Built> {
    // Past a binary that does not compile: `test` says it its own way.
    let mut c = if tests {
        let mut c = cargo_sub(jail, dir, "test");
        c.args(["--no-run", "--no-fail-fast"]);
        c
    } else {
        let mut c = cargo_sub(jail, dir, "build");
        c.arg("--keep-going");
        c
    };
    if bins.is_empty() {
        c.arg("--bins");
    }
    for bin in bins {
        c.args(["--bin", bin]);
    }
    let out = with_progress(
        c.arg("--message-format=json-diagnostic-rendered-ansi")
            .env("CARGO_TERM_COLOR", "never"),
    )
    .context("running cargo (is the Rust toolchain installed?)")?;
    let mut built = Built::default();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Ok(msg) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        let Some(target) = msg["target"]["name"].as_str() else {
            continue;
        };
        match msg["reason"].as_str() {
            Some("compiler-artifact") => {
                if let Some(e) = msg["executable"].as_str() {
                    built.exes.insert(target.to_owned(), PathBuf::from(e));
                }
            }
            Some("compiler-message") if msg["message"]["level"] == "error" => {
                let Some(r) = msg["message"]["rendered"].as_str() else {
                    continue;
                };
                if is_ours(&msg, dir) {
                    built
                        .errors
                        .entry(target.to_owned())
                        .or_default()
                        .push_str(&strip_ansi(r));
                } else {
                    built.dependency_errors.push_str(&strip_ansi(r));
                }
            }
            _ => {}
        }
    }
    // A failure no compiler message explains (a bad manifest, a missing
    // crate) is every binary's.
    if !out.status.success() && built.errors.is_empty() {
        let why = String::from_utf8_lossy(&out.stderr).into_owned();
        for bin in bins {
            built.errors.insert((*bin).to_owned(), why.clone());
        }
        if bins.is_empty() {
            bail!("cargo failed: {why}");
        }
    }
    Ok(built)
}

/// Whether cargo's message `msg` is about the package in `dir` (not one
/// of its dependencies). Its id is `path+file:///DIR#...` (or, from older
/// cargo, `NAME VERSION (path+file:///DIR)`).
fn is_ours(msg: &serde_json::Value, dir: &Path) -> bool {
    let id = msg["package_id"].as_str().unwrap_or("");
    let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    let url = format!("file://{}", dir.display());
    id.find(&url)
        .is_some_and(|at| matches!(id[at + url.len()..].chars().next(), None | Some('#' | ')')))
}

/// How many crates a build compiles before it says how far it is (a
/// one-line edit compiles one; a fresh checkout's first build ~200).
pub(super) const PROGRESS_AFTER: usize = 8;

/// Run cargo `c` (JSON messages on stdout) to its end, saying on stderr how
/// far a long build is: the first build of a fresh checkout compiles every
/// dependency once, a few minutes of silence otherwise.
pub(super) fn with_progress(c: &mut Command) -> std::io::Result<std::process::Output> {
    let mut child = c.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn()?;
    let err = child.stderr.take().map(|e| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            let _ = std::io::Read::read_to_end(&mut BufReader::new(e), &mut buf);
            buf
        })
    });
    let mut stdout = Vec::new();
    let (mut crates, start) = (0_usize, Instant::now());
    if let Some(out) = child.stdout.take() {
        for line in BufReader::new(out)
            .split(b'\n')
            .map_while(std::result::Result::ok)
        {
            // A crate compiled now (cargo also reports the fresh ones).
            let has = |needle: &[u8]| line.windows(needle.len()).any(|w| w == needle);
            if has(b"\"reason\":\"compiler-artifact\"") && has(b"\"fresh\":false") {
                crates += 1;
                if crates == PROGRESS_AFTER {
                    eprintln!("building the lessons' dependencies (once: about two minutes on a fresh checkout)...");
                } else if crates > PROGRESS_AFTER && crates % 25 == 0 {
                    eprintln!(
                        "  {crates} crates built, {:.0} s",
                        start.elapsed().as_secs_f64()
                    );
                }
            }
            stdout.extend_from_slice(&line);
            stdout.push(b'\n');
        }
    }
    let status = child.wait()?;
    if crates >= PROGRESS_AFTER {
        eprintln!(
            "  built {crates} crates in {:.0} s",
            start.elapsed().as_secs_f64()
        );
    }
    let stderr = err.and_then(|h| h.join().ok()).unwrap_or_default();
    Ok(std::process::Output {
        status,
        stdout,
        stderr,
    })
}

/// Build `bin`'s test harness (or the binary itself); the executable, or
/// the compiler's errors.
pub(super) fn build(
    jail: &Jail,
    dir: &Path,
    bin: &str,
    tests: bool,
) -> Result<std::result::Result<PathBuf, String>> {
    Ok(build_bins(jail, dir, &[bin], tests)?.take(bin))
}

#[cfg(test)]
mod tests {
    use super::{add_package_profiles, is_ours, lock_is_projects, workspace_tables, Built};
    use std::path::Path;

    /// The lesson package builds what the project builds: every vendored
    /// crate the checkout patches in, by a path that exists from anywhere,
    /// and the checkout's profiles but its own for the crates it rebuilds.
    #[test]
    fn a_lesson_package_takes_the_checkouts_patches_and_profiles() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
        let mut tables = workspace_tables(&manifest, root).unwrap();
        let patches = tables["patch"]["crates-io"].as_table().unwrap();
        for name in ["xml-rpc", "rosrust", "rasn"] {
            let path = Path::new(patches[name]["path"].as_str().unwrap());
            assert!(
                path.is_absolute() && path.join("Cargo.toml").is_file(),
                "{name}: {path:?}"
            );
        }
        let release = &tables["profile"]["release"];
        assert!(release["package"].get("ros-glue").is_none(), "{release:?}");
        assert_eq!(
            tables["profile"]["dev"]["package"]["p256"]["opt-level"].as_integer(),
            Some(2)
        );
        add_package_profiles(&mut tables, "r01");
        let written = toml::to_string(&tables).unwrap();
        let back: toml::Table = toml::from_str(&written).unwrap();
        let packages = &back["profile"]["release"]["package"];
        assert_eq!(packages["r01"]["overflow-checks"].as_bool(), Some(true));
        assert_eq!(packages["ros-glue"]["opt-level"].as_integer(), Some(0));
        assert_eq!(packages["vehicle"]["opt-level"].as_integer(), Some(3));
        assert!(workspace_tables("[profile", root).is_err());
    }

    #[test]
    fn an_error_in_a_dependency_is_told_apart_from_the_packages_own() {
        let dir = Path::new("/nowhere/lesson-reference");
        let msg = |id: &str| serde_json::json!({ "package_id": id });
        assert!(is_ours(
            &msg("path+file:///nowhere/lesson-reference#0.0.0"),
            dir
        ));
        assert!(is_ours(
            &msg("lesson-reference 0.0.0 (path+file:///nowhere/lesson-reference)"),
            dir
        ));
        assert!(!is_ours(&msg("path+file:///work/main/vehicle#0.1.0"), dir));
        assert!(!is_ours(
            &msg("path+file:///nowhere/lesson-reference-2#0.0.0"),
            dir
        ));
        let mut b = Built {
            dependency_errors: "error[E0433]: cannot find macro `anyhow`".into(),
            ..Built::default()
        };
        assert!(b
            .take("r01")
            .unwrap_err()
            .contains("a crate it depends on does not build:\nerror[E0433]"));
    }

    const PROJECT: &str = "# generated\nversion = 4\n\n[[package]]\nname = \"a\"\nversion = \"1.0.0\"\nsource = \"registry+x\"\nchecksum = \"aa\"\n\n[[package]]\nname = \"b\"\nversion = \"2.0.0\"\nsource = \"registry+x\"\nchecksum = \"bb\"\ndependencies = [\n \"a\",\n \"c\",\n]\n";

    #[test]
    fn a_trimmed_lock_is_kept_and_a_changed_one_is_not() {
        assert!(lock_is_projects(PROJECT, PROJECT));
        // b's dependencies trimmed, and the package itself (a path).
        let trimmed = "# generated\nversion = 4\n\n[[package]]\nname = \"b\"\nversion = \"2.0.0\"\nsource = \"registry+x\"\nchecksum = \"bb\"\ndependencies = [\n \"a\",\n]\n\n[[package]]\nname = \"lesson-work\"\nversion = \"0.0.0\"\n";
        assert!(lock_is_projects(trimmed, PROJECT));
        let unchecked = trimmed.replace("checksum = \"bb\"\n", "");
        assert!(!lock_is_projects(&unchecked, PROJECT));
        let bumped = trimmed.replace("2.0.0", "2.0.1");
        assert!(!lock_is_projects(&bumped, PROJECT));
        let other_head = trimmed.replace("version = 4", "version = 3");
        assert!(!lock_is_projects(&other_head, PROJECT));
        assert!(!lock_is_projects("", PROJECT));
        assert!(!lock_is_projects("# generated\nversion = 4\n", PROJECT));
    }
}
