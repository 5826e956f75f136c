use super::*;
use rsu::Mode;

fn builtin(name: &str) -> Launch {
    Launch::load(&format!("builtin:{name}")).unwrap()
}

#[test]
fn an_endless_lot_drives_laps_without_end_or_time_limit() {
    let programs = Programs::BinDir("/bin".into());
    let sim_args = |l: &Launch| {
        l.processes(&programs, &SessionFiles::default())
            .into_iter()
            .find(|p| p.name == "sim")
            .expect("a simulator")
            .args
    };
    let mut l = builtin("sim-crosswalk");
    let two = sim_args(&l);
    assert!(two.windows(2).any(|w| w == ["--laps", "2"]), "{two:?}");
    assert!(!two.iter().any(|a| a.starts_with("--max-s")), "{two:?}");
    l.endless();
    let endless = sim_args(&l);
    assert!(
        endless.windows(2).any(|w| w == ["--laps", "0"]),
        "{endless:?}"
    );
    assert!(endless.contains(&"--max-s=inf".to_owned()), "{endless:?}");
    // The simulator takes them.
    let mut argv = vec!["sim".to_owned()];
    argv.extend(endless);
    let parsed = <vehicle::node::sim::Args as clap::Parser>::try_parse_from(argv).expect("parses");
    assert!(parsed.max_s.is_infinite() && parsed.laps == 0.0);
}

#[test]
fn shipped_scenarios_load_from_the_binary_and_from_their_files() {
    let l = builtin("sim-crosswalk");
    let programs = Programs::BinDir("/bin".into());
    let names: Vec<String> = l
        .processes(&programs, &SessionFiles::default())
        .into_iter()
        .map(|p| p.name)
        .collect();
    assert_eq!(names, ["sim", "rsu", "car1", "car2"]);
    assert_eq!(builtin("sim-four-way").file.light.mode, Mode::FourWay);
    let real = builtin("real-lot").processes(&programs, &SessionFiles::default());
    assert_eq!(real.len(), 1);
    // The real lot's master is the station's own, not the RSU's.
    assert!(!real[0].args.contains(&"--embedded-master".to_owned()));
    assert!(builtin("real-lot").station_hosts_master());
    assert!(!builtin("sim-crosswalk").station_hosts_master());
    for (name, _) in BUILTIN {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(format!("{name}.yaml"));
        let from_file = Launch::load(&path.display().to_string()).unwrap();
        assert_eq!(from_file.file, builtin(name).file);
    }
    let err = Launch::load("builtin:nowhere").unwrap_err().to_string();
    assert!(
        err.contains("builtin:sim-crosswalk, builtin:sim-four-way"),
        "{err}"
    );
}

#[test]
fn a_light_board_in_the_launch_file_reaches_the_rsu() {
    let mut l = builtin("real-lot");
    l.file.light.board = Some(BoardLink {
        tcp: Some("127.0.0.1:11411".into()),
        serial: None,
    });
    let rsu = &l.processes(&Programs::BinDir("/bin".into()), &SessionFiles::default())[0];
    assert!(rsu
        .args
        .windows(2)
        .any(|w| w == ["--rosserial-tcp", "127.0.0.1:11411"]));
    l.file.light.board = Some(BoardLink {
        tcp: None,
        serial: Some("/dev/ttyUSB0".into()),
    });
    let rsu = &l.processes(&Programs::BinDir("/bin".into()), &SessionFiles::default())[0];
    assert!(rsu
        .args
        .windows(2)
        .any(|w| w == ["--rosserial-serial", "/dev/ttyUSB0"]));
}

#[test]
fn nodes_run_as_station_subcommands_unless_a_bin_dir_is_given() {
    let l = builtin("sim-crosswalk");
    let own = l.processes(
        &Programs::Station("/opt/station".into()),
        &SessionFiles {
            summary: Some("/tmp/s.json".into()),
            rsu_state: Some("/tmp/rsu.yaml".into()),
        },
    );
    let rsu = own.iter().find(|s| s.name == "rsu").unwrap();
    assert!(rsu
        .args
        .windows(2)
        .any(|w| w == ["--state", "/tmp/rsu.yaml"]));
    assert!(
        !rsu.args.iter().any(|a| a == "--params-show-only"),
        "a simulated lot's parameters may edit its light"
    );
    let followed: Vec<&str> = rsu
        .args
        .iter()
        .filter_map(|a| a.strip_prefix("--car="))
        .collect();
    let cars: Vec<&str> = l.file.vehicles.iter().map(|v| v.name.as_str()).collect();
    assert!(!cars.is_empty());
    assert_eq!(followed, cars, "the RSU queues the session's cars only");
    assert_eq!(own[0].program, Path::new("/opt/station"));
    assert_eq!(own[0].args[..2], ["node", "sim"]);
    assert!(own[0]
        .args
        .windows(2)
        .any(|w| w == ["--summary", "/tmp/s.json"]));
    assert_eq!(own[1].args[..2], ["node", "rsu"]);
    // ×10: every node follows /clock whichever starts first.
    assert!(own[1].args.contains(&"--sim-time".to_owned()));
    assert!(own[2].args.contains(&"--sim-time".to_owned()));
    assert!(own[2].args.windows(2).any(|w| w == ["--driver", "glide"]));
    let bins = l.processes(
        &Programs::BinDir("/usr/lib/st".into()),
        &SessionFiles::default(),
    );
    assert_eq!(bins[1].program, Path::new("/usr/lib/st/rsu"));
    assert_eq!(bins[1].args[0], "--course");
}

/// A launch file that is sim-crosswalk with `from` replaced by `to`.
fn broken(from: &str, to: &str) -> String {
    let base = BUILTIN[0].1;
    assert!(base.contains(from), "{from:?} is not in the base file");
    let dir = std::env::temp_dir().join(format!("launch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("bad-{:x}.yaml", fxhash(from, to)));
    std::fs::write(&path, base.replace(from, to)).unwrap();
    let err = format!(
        "{:#}",
        Launch::load(&path.display().to_string()).unwrap_err()
    );
    std::fs::remove_file(&path).unwrap();
    // Every error starts with the file it is about.
    assert!(err.starts_with(&path.display().to_string()), "{err}");
    err
}

fn fxhash(a: &str, b: &str) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (a, b).hash(&mut h);
    h.finish()
}

/// Broken launch files: the line replaced, its replacement, and what
/// the error must say.
const BROKEN: [(&str, &str, &str); 19] = [
    // Wrong types and unknown names: serde, with line and column.
    (
        "green_s: 25,",
        "green_s: abc,",
        "light.green_s: invalid type: string \"abc\"",
    ),
    (
        "mode: crosswalk",
        "mode: flying",
        "unknown mode \"flying\": expected crosswalk",
    ),
    (
        "lane: southbound, driver: glide",
        "lane: southbound, driver: robot",
        "unknown driver \"robot\": expected one of human",
    ),
    (
        "laps: 2",
        "laps: two",
        "sim.laps: invalid type: string \"two\"",
    ),
    (
        "name: sim-crosswalk",
        "name: x\ncolour: red",
        "unknown field `colour`",
    ),
    // Values: the field's path and the value.
    (
        "green_s: 25,",
        "green_s: -5,",
        "light.green_s: -5 s is not a duration in (0, 3600] s",
    ),
    (
        "red_s: 25 }",
        "red_s: 1e9 }",
        "light.red_s: 1000000000 s is not a duration",
    ),
    (
        "{ name: car2,",
        "{ name: car1,",
        "vehicles[1].name: \"car1\" is used twice",
    ),
    (
        "red_s: 25 }",
        "red_s: 25, board: { tcp: \"localhost\" } }",
        "light.board.tcp: \"localhost\" is not ADDR:PORT",
    ),
    (
        "red_s: 25 }",
        "red_s: 25, board: { serial: \"/dev/ttyUSB0:fast\" } }",
        "light.board.serial: --rosserial-serial \"/dev/ttyUSB0:fast\": the baud rate \"fast\"",
    ),
    (
        "red_s: 25 }",
        "red_s: 25, board: { radio: x } }",
        "unknown field `radio`",
    ),
    (
        "{ name: car2,",
        "{ name: 2car,",
        "vehicles[1].name: \"2car\" is not a ROS name",
    ),
    (
        "lane: southbound",
        "lane: westbound",
        "vehicles[1].lane: \"westbound\" is not a lane of course \"campus-lot\"",
    ),
    (
        "course: builtin:campus-lot",
        "course: no-such-course.yaml",
        "course: \"no-such-course.yaml\": ",
    ),
    (
        "speed_factor: 10",
        "speed_factor: 0",
        "sim.speed_factor: 0 is not in (0, 1000]",
    ),
    ("laps: 2", "laps: -1", "sim.laps: -1 is not in [0, 2000]"),
    (
        "driver: glide }\nrestart",
        "driver: glide, host: \"-oProxyCommand=x\" }\nrestart",
        "vehicles[1].host: \"-oProxyCommand=x\" is not an ssh destination",
    ),
    (
        "restart: { on_failure: true, max_restarts: 3 }",
        "restart: { on_failure: true, max_restarts: 3 }\nremote_bin_dir: bin",
        "remote_bin_dir: \"bin\" must be an absolute path",
    ),
    (
        "max_restarts: 3",
        "max_restarts: 99999",
        "restart.max_restarts: 99999 is more than 1000",
    ),
];

#[test]
fn broken_launch_files_fail_at_load_with_file_field_and_value() {
    for (from, to, want) in BROKEN {
        let err = broken(from, to);
        assert!(err.contains(want), "{to:?}: want {want:?} in\n{err}");
    }
}

/// The light's safety floors and the session's node names, at load.
#[test]
fn floors_and_node_names_are_checked_at_load() {
    let cases = [
        (
            "green_s: 25,",
            "green_s: 1e-9,",
            "light.green_s: 0.000000001 s is under the minimum green of 4 s",
        ),
        (
            "{ name: car2,",
            "{ name: rsu,",
            "vehicles[1].name: \"rsu\" is the name of the session's rsu node",
        ),
    ];
    for (from, to, want) in cases {
        let err = broken(from, to);
        assert!(err.contains(want), "{to:?}: want {want:?} in\n{err}");
    }
}

#[test]
fn a_relative_course_is_read_beside_the_launch_file() {
    let dir = std::env::temp_dir().join(format!("launch-rel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("lot.yaml"), waypoints::builtin::CAMPUS_LOT_YAML).unwrap();
    let path = dir.join("s.yaml");
    std::fs::write(
        &path,
        BUILTIN[0]
            .1
            .replace("course: builtin:campus-lot", "course: lot.yaml"),
    )
    .unwrap();
    let l = Launch::load(&path.display().to_string()).unwrap();
    assert_eq!(l.course_arg, dir.join("lot.yaml").display().to_string());
    assert_eq!(l.course.name, "campus-lot");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_launch_file_signs_the_spat_with_a_checked_key_pair() {
    let dir = std::env::temp_dir().join(format!("launch-keys-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let keys = rsu::auth::keyfile::generate_into(&dir.join("keys")).unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sim-crosswalk.yaml");
    let text = std::fs::read_to_string(scenario).unwrap()
        + "security: { spat_key: keys/spat.key, spat_pubkey: keys/spat.pub }\n";
    let file = dir.join("signed.yaml");
    std::fs::write(&file, &text).unwrap();
    let l = Launch::load(&file.display().to_string()).unwrap();
    let specs = l.processes(&Programs::BinDir("/bin".into()), &SessionFiles::default());
    let has = |i: usize, flag: &str, path: &Path| {
        specs[i]
            .args
            .windows(2)
            .any(|w| w[0] == flag && Path::new(&w[1]) == path)
    };
    assert!(has(1, "--spat-key", &keys.secret), "{:?}", specs[1].args);
    assert!(has(2, "--spat-pubkey", &keys.public), "{:?}", specs[2].args);
    // Another pair's public key is refused, naming both files.
    let other = rsu::auth::keyfile::generate_into(&dir.join("other")).unwrap();
    std::fs::write(&file, text.replace("keys/spat.pub", "other/spat.pub")).unwrap();
    let err = Launch::load(&file.display().to_string())
        .unwrap_err()
        .to_string();
    assert!(err.contains("security.spat_pubkey"), "{err}");
    assert!(err.contains("is not the public key of"), "{err}");
    assert!(err.contains(&other.key_id), "{err}");
    // A secret others may read is refused.
    std::fs::set_permissions(
        &keys.secret,
        std::os::unix::fs::PermissionsExt::from_mode(0o640),
    )
    .unwrap();
    std::fs::write(&file, &text).unwrap();
    let err = Launch::load(&file.display().to_string())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("security.spat_key") && err.contains("chmod 600"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A launch file mangled at random, from the shipped scenarios: cut short,
/// bytes dropped, junk put in, a value swapped for another kind. The
/// loader answers each with a launch or an error that names the file;
/// never a panic. (The launch loader lives in this binary crate, whose
/// dependencies are too heavy to build under cargo-fuzz's sanitizers in
/// CI's time; this is its stable-toolchain fuzzer.)
mod mangled {
    use super::*;
    use proptest::prelude::*;

    const JUNK: [&str; 12] = [
        "", "-1", "1e999", "NaN", "~", "[]", "{}", "\"\"", "\u{0}", "builtin:", "- x", ": :",
    ];

    fn mangle(text: &str, cut: usize, drop: (usize, usize), junk: (usize, usize)) -> String {
        let mut b: Vec<char> = text.chars().collect();
        let n = b.len().max(1);
        let (at, len) = (drop.0 % n, drop.1 % 8);
        b.drain(at.min(b.len())..(at + len).min(b.len()));
        let at = junk.0 % b.len().max(1);
        let mut s: String = b.iter().collect();
        if s.is_char_boundary(at) {
            s.insert_str(at, JUNK[junk.1 % JUNK.len()]);
        }
        let cut = cut % (s.len() + 1);
        s.chars().take(cut.max(s.len() / 2)).collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]
        #[test]
        fn a_mangled_launch_file_is_an_error_or_a_launch_never_a_panic(
            which in 0usize..BUILTIN.len(),
            cut in any::<usize>(),
            drop in (any::<usize>(), any::<usize>()),
            junk in (any::<usize>(), any::<usize>()),
        ) {
            let text = mangle(BUILTIN[which].1, cut, drop, junk);
            if let Err(e) = Launch::parse(&text, "mangled.yaml", None) {
                let msg = format!("{e:#}");
                prop_assert!(msg.contains("mangled.yaml"), "{msg}");
            }
        }
    }
}

#[test]
fn a_car_that_starts_its_own_node_is_shown_but_not_started() {
    let text = BUILTIN
        .iter()
        .find(|(n, _)| *n == "real-lot")
        .map(|(_, t)| *t)
        .unwrap()
        .replace(
            "vehicles: []",
            "vehicles:\n  - { name: car1, lane: northbound, driver: glide, start: false }",
        );
    let l = Launch::parse(&text, "lot.yaml", None).unwrap();
    assert_eq!(l.file.vehicles.len(), 1);
    let names: Vec<String> = l
        .processes(&Programs::BinDir("/bin".into()), &SessionFiles::default())
        .into_iter()
        .map(|p| p.name)
        .collect();
    assert_eq!(names, ["rsu"]);
    let both = text.replace("start: false", "start: false, host: student@car1");
    let err = Launch::parse(&both, "lot.yaml", None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("lot.yaml: vehicles[0]: host: and start: false disagree"),
        "{err}"
    );
}

#[test]
fn a_short_launch_file_takes_the_embedded_master_and_the_default_restarts() {
    let text = "name: mine\ncourse: builtin:campus-lot\n\
                light: { mode: crosswalk, green_s: 25, red_s: 25 }\n\
                sim: { speed_factor: 10, laps: 2 }\n\
                vehicles:\n  - { name: car1, lane: northbound, driver: glide }\n";
    let l = Launch::parse(text, "mine.yaml", None).unwrap();
    assert_eq!(l.file.master, MasterMode::Embedded);
    assert_eq!(l.file.restart, RestartEntry::default());
    assert_eq!(
        l.file.restart,
        builtin("sim-crosswalk").file.restart,
        "the shipped scenarios' restarts"
    );
}

#[test]
fn on_the_lot_the_rsu_takes_orders_from_the_named_operators_only() {
    let l = Launch::parse(
        "name: lot\ncourse: builtin:campus-lot\nlight: { mode: crosswalk, green_s: 25, red_s: 25 }\nvehicles: []\noperators: [\"192.0.2.10\"]\n",
        "lot.yaml",
        None,
    )
    .unwrap();
    let rsu = &l.processes(&Programs::BinDir("/bin".into()), &SessionFiles::default())[0];
    assert!(rsu.args.iter().any(|a| a == "--operator=192.0.2.10"));
    assert!(rsu.args.iter().any(|a| a == "--params-show-only"));
    let e = Launch::parse(
        "name: lot\ncourse: builtin:campus-lot\nlight: { mode: crosswalk, green_s: 25, red_s: 25 }\nvehicles: []\noperators: [\"-oProxy\"]\n",
        "lot.yaml",
        None,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "lot.yaml: operators[0]: \"-oProxy\" is not a host name or address"
    );
}

#[test]
fn a_lot_launch_signs_by_default_with_a_pair_made_on_first_start() {
    let dir = std::env::temp_dir().join(format!("launch-lot-keys-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // The real lot (no `sim:`), with a car whose node the station starts.
    let lot = "name: lot-day\ncourse: builtin:campus-lot\nlight: { mode: crosswalk, green_s: 25, red_s: 25 }\nvehicles:\n  - { name: car1, lane: northbound, driver: glide }\n";
    let file = dir.join("lot-day.yaml");
    std::fs::write(&file, lot).unwrap();
    let programs = Programs::BinDir("/bin".into());
    let arg = |specs: &[crate::supervisor::Spec], name: &str, flag: &str| {
        specs.iter().find(|s| s.name == name).and_then(|s| {
            s.args
                .windows(2)
                .find(|w| w[0] == flag)
                .map(|w| w[1].clone())
        })
    };
    let mut l = Launch::load(&file.display().to_string()).unwrap();
    let folder = dir.join("lot-day-keys");
    assert_eq!(l.keys_to_make.as_deref(), Some(folder.as_path()));
    // Before the pair exists, the nodes are still told where it will be:
    // they fail to start rather than run unsigned.
    let before = l.processes(&programs, &SessionFiles::default());
    assert_eq!(
        arg(&before, "rsu", "--spat-key"),
        Some(folder.join("spat.key").display().to_string())
    );
    let said = l.ensure_keys().unwrap().expect("a new pair is said");
    assert!(
        said.contains("made the lot's SPaT key pair in") && said.contains("spat.pub"),
        "{said}"
    );
    let mode = std::os::unix::fs::PermissionsExt::mode(
        &std::fs::metadata(folder.join("spat.key"))
            .unwrap()
            .permissions(),
    );
    assert_eq!(mode & 0o777, 0o600, "the secret is its owner's only");
    let specs = l.processes(&programs, &SessionFiles::default());
    assert_eq!(
        arg(&specs, "rsu", "--spat-key"),
        Some(folder.join("spat.key").display().to_string())
    );
    assert_eq!(
        arg(&specs, "car1", "--spat-pubkey"),
        Some(folder.join("spat.pub").display().to_string()),
        "the lot's cars refuse unsigned SPaT"
    );
    // The next start takes the same pair, and says nothing.
    let mut again = Launch::load(&file.display().to_string()).unwrap();
    assert_eq!(again.ensure_keys().unwrap(), None);
    assert_eq!(again.keys, l.keys);
    // Unsigned only where the file says so.
    std::fs::write(
        &file,
        format!("{lot}security: {{ allow_unsigned: true }}\n"),
    )
    .unwrap();
    let mut open = Launch::load(&file.display().to_string()).unwrap();
    assert_eq!(open.ensure_keys().unwrap(), None);
    let specs = open.processes(&programs, &SessionFiles::default());
    assert_eq!(arg(&specs, "rsu", "--spat-key"), None);
    assert_eq!(arg(&specs, "car1", "--spat-pubkey"), None);
    // A folder of its own; half a pair, or a pair with allow_unsigned, is an error.
    std::fs::write(&file, format!("{lot}security: {{ keys_dir: k }}\n")).unwrap();
    let named = Launch::load(&file.display().to_string()).unwrap();
    assert_eq!(named.keys_to_make.as_deref(), Some(dir.join("k").as_path()));
    for (sec, says) in [
        ("{ spat_key: lot-day-keys/spat.key }", "security.spat_pubkey: missing"),
        (
            "{ spat_key: lot-day-keys/spat.key, spat_pubkey: lot-day-keys/spat.pub, allow_unsigned: true }",
            "security.allow_unsigned",
        ),
    ] {
        std::fs::write(&file, format!("{lot}security: {sec}\n")).unwrap();
        let err = Launch::load(&file.display().to_string()).unwrap_err().to_string();
        assert!(err.contains(says), "{err}");
    }
    // A simulated lot is not signed unless it names a pair.
    assert_eq!(builtin("sim-crosswalk").keys_to_make, None);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A lot launch with a broadcast makes the lot's PKI beside its SPaT
/// pair on its first start, takes it from there after, and renews a
/// ticket that is about to run out; the root is never replaced.
#[test]
fn a_lot_launch_makes_its_pki_and_renews_the_ticket() {
    use rsu::auth::pki;
    let dir = std::env::temp_dir().join(format!("launch-pki-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("lot.yaml");
    let text = crate::launch::BUILTIN
        .iter()
        .find(|(n, _)| *n == "real-lot")
        .map(|(_, t)| *t)
        .unwrap()
        .replace(
            "green_s: 25, red_s: 25",
            "green_s: 25, red_s: 25, v2x: \"239.20.20.20:5004\"",
        );
    assert!(
        text.contains("v2x:"),
        "the real lot's light line changed:\n{text}"
    );
    std::fs::write(&file, text).unwrap();
    let mut l = Launch::load(&file.display().to_string()).unwrap();
    let said = l.ensure_keys().unwrap().expect("said");
    assert!(
        said.contains("made the lot's root certificate")
            && said.contains("issued the RSU's ticket"),
        "{said}"
    );
    let keys = dir.join("real-lot-keys");
    assert_eq!(l.pki.as_deref(), Some(keys.as_path()));
    let root = pki::load_certificate(&keys.join(pki::ROOT_CERT)).unwrap();
    // The next start says nothing; a ticket about to run out is renewed.
    let mut again = Launch::load(&file.display().to_string()).unwrap();
    assert_eq!(again.ensure_keys().unwrap(), None);
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_secs_f64();
    pki::issue_ticket(&keys, &again.ticket_subject(), now - 30.0, 2).unwrap();
    let said = again.ensure_keys().unwrap().expect("renewed");
    assert!(
        said.contains("issued the RSU's ticket") && !said.contains("root"),
        "{said}"
    );
    assert_eq!(
        pki::load_certificate(&keys.join(pki::ROOT_CERT)).unwrap(),
        root
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_broadcast_and_the_cars_that_take_it_reach_their_nodes() {
    let l = builtin("sim-v2x");
    let procs = l.processes(&Programs::BinDir("/bin".into()), &SessionFiles::default());
    let rsu = procs.iter().find(|p| p.name == "rsu").expect("an rsu");
    assert!(
        rsu.args
            .windows(2)
            .any(|w| w == ["--v2x", "239.20.20.20:5004"]),
        "{:?}",
        rsu.args
    );
    for car in procs.iter().filter(|p| p.name.starts_with("car")) {
        assert!(
            car.args
                .windows(2)
                .any(|w| w == ["--spat-source", "v2x:239.20.20.20:5004"]),
            "{:?}",
            car.args
        );
    }
    // Secured: the RSU signs with the ticket, each car checks against the
    // root, both in the sim's own PKI folder.
    let pki = l.pki.clone().expect("the sim's PKI");
    let has = |args: &[String], flag: &str, file: &str| {
        args.windows(2)
            .any(|w| w[0] == flag && w[1] == pki.join(file).display().to_string())
    };
    assert!(
        has(&rsu.args, "--v2x-ticket", "rsu-ticket.cert"),
        "{:?}",
        rsu.args
    );
    for car in procs.iter().filter(|p| p.name.starts_with("car")) {
        assert!(
            has(&car.args, "--v2x-root", "lot-root.cert"),
            "{:?}",
            car.args
        );
    }
    // A car of the default scenario hears /spat.
    let plain = builtin("sim-crosswalk")
        .processes(&Programs::BinDir("/bin".into()), &SessionFiles::default());
    assert!(plain
        .iter()
        .all(|p| !p.args.iter().any(|a| a == "--spat-source" || a == "--v2x")));
}

#[test]
fn a_broadcast_field_that_is_wrong_is_named_at_load() {
    let err = broken(
        "light: { mode: crosswalk, green_s: 25, red_s: 25 }",
        "light: { mode: crosswalk, green_s: 25, red_s: 25, v2x: \"10.0.0.1:5004\" }",
    );
    assert!(
        err.contains("light.v2x") && err.contains("not a multicast group"),
        "{err}"
    );
    let err = broken(
        "driver: glide }\n  - { name: car2",
        "driver: glide, spat_source: v2x }\n  - { name: car2",
    );
    assert!(
        err.contains("car1: spat_source v2x, but light.v2x names no group"),
        "{err}"
    );
    let err = broken(
        "driver: glide }\n  - { name: car2",
        "driver: glide, spat_source: radio }\n  - { name: car2",
    );
    assert!(
        err.contains("car1: spat_source: \"radio\": expected ros or v2x:GROUP:PORT"),
        "{err}"
    );
}

#[test]
fn the_books_lot_day_starts_the_rsu_on_the_pi_and_three_cars_over_ssh() {
    let dir = std::env::temp_dir().join(format!("launch-lot-day-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // The page's file, beside the merged course it names.
    let book = Path::new(env!("CARGO_MANIFEST_DIR")).join("../book/src/lot-day.yaml");
    std::fs::copy(&book, dir.join("lot-day.yaml")).unwrap();
    waypoints::yaml::save_course(&waypoints::builtin::campus_lot(), &dir.join("lot.yaml")).unwrap();
    let l = Launch::load(&dir.join("lot-day.yaml").display().to_string()).unwrap();
    assert!(l.file.sim.is_none(), "the real lot");
    let specs = l.processes(
        &Programs::Station("/opt/station".into()),
        &SessionFiles {
            summary: None,
            rsu_state: Some(dir.join("state.yaml")),
        },
    );
    let names: Vec<&str> = specs.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["rsu", "car1", "car2", "car3"]);
    let rsu = &specs[0];
    let remote = rsu.remote.as_ref().expect("the rsu runs on the Pi");
    assert_eq!(remote.destination, "pi@rsu.local");
    assert_eq!(rsu.program, Path::new("/opt/intersection-station/bin/rsu"));
    let has = |s: &crate::supervisor::Spec, pair: [&str; 2]| s.args.windows(2).any(|w| w == pair);
    // Its state on the Pi, not in the laptop's session folder.
    assert!(
        has(rsu, ["--state", "/tmp/lot-day-rsu-state.yaml"]),
        "{:?}",
        rsu.args
    );
    // A restarted RSU keeps the graph: the laptop's station hosts it.
    assert!(!rsu.args.contains(&"--embedded-master".to_owned()));
    assert!(rsu.args.contains(&"--operator=192.168.1.20".to_owned()));
    for car in &specs[1..] {
        assert!(car.remote.is_some(), "{} over ssh", car.name);
        assert!(
            car.args.iter().any(|a| a == "--spat-pubkey"),
            "{:?}",
            car.args
        );
    }
    assert!(has(&specs[1], ["--gps-serial", "/dev/ttyACM0"]));
    assert!(!specs[2].args.contains(&"--gps-serial".to_owned()));
    // The page's yaml is the one the book shows.
    let page = std::fs::read_to_string(book.with_file_name("lot-day.md")).unwrap();
    assert!(page.contains("{{#include lot-day.yaml}}"));
}

#[test]
fn a_bad_rsu_host_or_gps_port_is_refused_with_its_field() {
    let dir = std::env::temp_dir().join(format!("launch-bad-host-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (extra, car, want) in [
        (
            ", host: \"-oProxyCommand=x\"",
            "",
            "light.host: \"-oProxyCommand=x\" is not an ssh destination",
        ),
        ("", ", gps: \"/dev/ttyACM0:fast\"", "vehicles[0].gps"),
    ] {
        let text = format!("name: bad\ncourse: builtin:campus-lot\nlight: {{ mode: crosswalk, green_s: 25, red_s: 25{extra} }}\nvehicles:\n  - {{ name: car1, lane: northbound, driver: glide{car} }}\nsecurity: {{ allow_unsigned: true }}\n");
        let file = dir.join("bad.yaml");
        std::fs::write(&file, text).unwrap();
        let err = format!(
            "{:#}",
            Launch::load(&file.display().to_string()).unwrap_err()
        );
        assert!(err.contains(want), "{err}");
    }
}
