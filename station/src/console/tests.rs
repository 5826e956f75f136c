//! Screens at 80×24 and 120×40, driven by synthetic actions.

use ratatui::backend::TestBackend;
use ratatui::crossterm::event::KeyCode;
use ratatui::Terminal;

use super::fixtures::{app, crosswalk_at, screen, with_telemetry};
use super::*;
use rsu::{LightState, Mode};
use waypoints::record::{Mark, Recorder};

/// A car's status at `s_m` along its lane.
fn status_on(
    a: &App,
    name: &str,
    lane: &str,
    s_m: f64,
    v: f64,
    target: f64,
    advisory: &str,
) -> Action {
    super::fixtures::status_on(&a.lot.0, (name, lane), s_m, (v, target), advisory)
}

#[test]
fn screens_at_80x24_and_120x40() {
    for (w, h) in [(80, 24), (120, 40)] {
        insta::assert_snapshot!(format!("empty_{w}x{h}"), screen(&app(), w, h));
        insta::assert_snapshot!(format!("live_{w}x{h}"), screen(&with_telemetry(), w, h));
        let mut a = with_telemetry();
        a.update(Action::ToggleHelp);
        insta::assert_snapshot!(format!("help_{w}x{h}"), screen(&a, w, h));
    }
}

#[test]
fn typing_a_duration_and_sending_it() {
    let mut a = app();
    assert_eq!(a.light.edit.field, Field::Green);
    a.update(Action::Light(LightAction::Digit('3')));
    a.update(Action::Light(LightAction::Digit('0')));
    let req = a.update(Action::Light(LightAction::Submit));
    assert_eq!(
        req,
        Some(Request::SetPlan {
            mode: Mode::Crosswalk,
            green_s: 30.0,
            red_s: 25.0
        })
    );
    assert!(a
        .message
        .as_deref()
        .unwrap()
        .contains("next phase boundary"));
    insta::assert_snapshot!("sent_80x24", screen(&a, 80, 24));
}

#[test]
fn an_invalid_duration_is_refused_on_screen_and_nothing_is_sent() {
    let mut a = app();
    a.update(Action::Light(LightAction::NextField)); // red
    a.update(Action::Light(LightAction::Digit('0')));
    assert_eq!(a.update(Action::Light(LightAction::Submit)), None);
    let m = a.message.clone().unwrap();
    assert!(
        m.starts_with("refused: red_s: 0 s is not a duration"),
        "{m}"
    );
    assert!(screen(&a, 80, 24).contains("refused: red_s: 0 s"));
    // The RSU's own refusal is shown as such.
    a.update(Action::Light(LightAction::PlanAnswer {
        ok: false,
        message: "busy".into(),
    }));
    assert_eq!(a.message.as_deref(), Some("refused by the RSU: busy"));
}

#[test]
fn keys_map_to_actions_and_mode_cycles() {
    assert_eq!(key_action(KeyCode::Char('q')), Some(Action::AskQuit));
    assert_eq!(key_action(KeyCode::Esc), Some(Action::Dismiss));
    assert_eq!(key_action(KeyCode::Char('?')), Some(Action::ToggleHelp));
    assert_eq!(key_action(KeyCode::Char('x')), None);
    let mut a = app();
    a.update(Action::Light(LightAction::NextField));
    a.update(Action::Light(LightAction::NextField)); // mode
    a.update(Action::Light(LightAction::Increase));
    assert_eq!(a.light.edit.mode, Mode::FourWay);
    a.update(Action::Light(LightAction::Decrease));
    a.update(Action::Light(LightAction::Decrease));
    assert_eq!(a.light.edit.mode, Mode::Manual);
}

#[test]
fn escape_never_ends_the_console_on_any_screen() {
    let mut a = with_telemetry();
    let key = |a: &mut App, c: KeyCode| a.update(Action::Key(c));
    key(&mut a, KeyCode::Esc);
    assert!(!a.quit);
    // With the help open, Esc closes it.
    key(&mut a, KeyCode::Char('?'));
    assert!(a.show_help);
    key(&mut a, KeyCode::Esc);
    assert!(!a.show_help && !a.quit);
    // Each screen: Esc closes it, a second Esc does nothing more.
    for open in ['L', 'v', 'p'] {
        key(&mut a, KeyCode::Char(open));
        key(&mut a, KeyCode::Esc);
        key(&mut a, KeyCode::Esc);
        assert!(!a.quit, "after {open}");
    }
    assert!(a.lessons.is_none() && !a.v2x.open && !a.processes.has_keys());
}

#[test]
fn q_with_real_cars_asks_and_says_what_stops() {
    let mut a = with_telemetry();
    a.update(Action::Key(KeyCode::Char('q')));
    assert!(!a.quit);
    let asked = a.confirm_quit.clone().expect("asked");
    assert!(asked.contains("car1, car2"), "{asked}");
    assert!(asked.contains("stops sim, rsu"), "{asked}");
    let shown = screen(&a, 80, 24);
    assert!(shown.contains("quit the console?"), "{shown}");
    // Any other key keeps the console (and is not taken as a command).
    a.update(Action::Key(KeyCode::Char('t')));
    assert!(!a.quit && a.confirm_quit.is_none());
    assert_eq!(a.map.view, crate::console::MainView::Map);
    // From the lessons screen too; `y` confirms.
    a.update(Action::Key(KeyCode::Char('L')));
    a.update(Action::Key(KeyCode::Char('q')));
    assert!(a.confirm_quit.is_some() && !a.quit);
    a.update(Action::Key(KeyCode::Char('y')));
    assert!(a.quit);
    // A simulated lot simply quits.
    let mut sim = with_telemetry();
    sim.speed_factor = Some(1.0);
    sim.update(Action::Key(KeyCode::Char('q')));
    assert!(sim.quit);
}

#[test]
fn space_orders_the_all_stop_from_every_screen_and_g_releases_it() {
    let mut a = with_telemetry();
    let key = |a: &mut App, c: KeyCode| a.update(Action::Key(c));
    assert_eq!(
        key(&mut a, KeyCode::Char(' ')),
        Some(Request::AllStop(true))
    );
    assert!(a.all_stop);
    // Said on the key line, and the table asks each car for its word.
    let shown = screen(&a, 120, 40);
    assert!(shown.contains("ALL-STOP: every car holds"), "{shown}");
    assert!(shown.contains("NO ACK"), "{shown}");
    // Again: nothing new to send.
    assert_eq!(key(&mut a, KeyCode::Char(' ')), None);
    assert_eq!(
        key(&mut a, KeyCode::Char('G')),
        Some(Request::AllStop(false))
    );
    // From each screen, and while a lane name is typed (space is never
    // a lane name's letter), and over the quit question.
    for open in [
        vec![KeyCode::Char('L')],
        vec![KeyCode::Char('v')],
        vec![KeyCode::Char('p'), KeyCode::Enter],
        vec![KeyCode::Char('r')],
        vec![KeyCode::Char('q')],
    ] {
        let mut b = with_telemetry();
        for k in &open {
            key(&mut b, *k);
        }
        assert_eq!(
            key(&mut b, KeyCode::Char(' ')),
            Some(Request::AllStop(true)),
            "after {open:?}"
        );
        assert!(!b.quit && b.all_stop);
    }
    // A car that says it holds is acknowledged.
    let route = a.lot.0.clone();
    key(&mut a, KeyCode::Char(' '));
    if let Action::Status { car, mut car_state } =
        super::fixtures::status_on(&route, ("car1", "northbound"), 30.0, (0.0, 0.0), "stop")
    {
        car_state.all_stop = Some(true);
        a.update(Action::Status { car, car_state });
    }
    let shown = screen(&a, 120, 40);
    assert!(shown.contains("held"), "{shown}");
}

#[test]
fn speed_history_keeps_the_last_minute() {
    let mut a = app();
    for k in 0..200 {
        a.update(Action::Tick(f64::from(k)));
        a.update(Action::Status {
            car: "c".into(),
            car_state: Box::new(Car {
                speed_mps: 1.0,
                ..Car::default()
            }),
        });
    }
    let h = &a.cars["c"].history;
    assert!(h.front().unwrap().t_s >= 199.0 - HISTORY_S);
    assert_eq!(h.len(), 61);
}

#[test]
fn light_states_are_coloured() {
    let a = with_telemetry();
    let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
    t.draw(|f| a.draw(f)).unwrap();
    let buf = t.backend().buffer();
    // "green" of northbound, in the light panel's first line.
    let row: String = (0..80).map(|x| buf[(x, 2)].symbol().to_owned()).collect();
    let x = u16::try_from(row.find("green").unwrap()).unwrap();
    let x = u16::try_from(row[..usize::from(x)].chars().count()).unwrap();
    assert_eq!(buf[(x, 2)].fg, ratatui::style::Color::Green);
}

#[test]
fn the_event_loop_draws_the_latest_state_and_sends_requests() {
    let (tx, rx) = std::sync::mpsc::channel();
    let mut a = app();
    tx.send(Action::Status {
        car: "car1".into(),
        car_state: Box::new(Car {
            speed_mps: 1.25,
            driver: "glide".into(),
            ..Car::default()
        }),
    })
    .unwrap();
    tx.send(Action::Light(LightAction::Digit('3'))).unwrap();
    tx.send(Action::Light(LightAction::Digit('5'))).unwrap();
    tx.send(Action::Light(LightAction::Submit)).unwrap();
    tx.send(Action::Tick(1.0)).unwrap();
    let mut terminal = Terminal::new(TestBackend::new(80, 24)).unwrap();
    let mut sent = Vec::new();
    // The loop draws once per frame; let it draw, then quit.
    let quitter = tx.clone();
    std::thread::spawn(move || {
        std::thread::sleep(run::FRAME * 3);
        let _ = quitter.send(Action::Quit);
    });
    run::run_loop(&mut terminal, &mut a, &rx, |r| sent.push(r)).unwrap();
    assert_eq!(
        sent,
        [Request::SetPlan {
            mode: Mode::Crosswalk,
            green_s: 35.0,
            red_s: 25.0
        }]
    );
    let buf = terminal.backend().buffer();
    let text: String = (0..24)
        .flat_map(|y| (0..80).map(move |x| (x, y)))
        .map(|p| buf[p].symbol().to_owned())
        .collect();
    assert!(text.contains("car1") && text.contains("1.25"), "drawn");
}

/// Drive car1 up the inner lane's west side as GPS fixes, recording it.
#[test]
fn recording_a_car_journals_each_waypoint_and_saves_a_course() {
    let mut a = with_telemetry();
    assert_eq!(a.selected_car().map(String::as_str), Some("car1"));
    // `r` asks for the lane's name, the car's lane to start with.
    assert_eq!(a.update(Action::Key(KeyCode::Char('r'))), None);
    assert_eq!(
        a.record.prompt.as_ref().map(|p| p.lane.as_str()),
        Some("northbound")
    );
    let req = a.update(Action::Key(KeyCode::Enter));
    assert_eq!(
        req,
        Some(Request::StartJournal {
            lane: "northbound".into()
        })
    );
    let frame = a.map.frame;
    let route = waypoints::Route::new(&waypoints::builtin::campus_lot()).unwrap();
    let lane = route.lane("northbound").unwrap();
    let mut journaled = 0;
    for k in 0..=380 {
        let s = f64::from(k) * 0.2; // 2 m/s at 10 Hz, one lap
        let (p, _) = lane.line.pose_at(s);
        if let Some(Request::JournalPoint(_)) = a.update(Action::Record(RecordAction::Gps {
            car: "car1".into(),
            t_s: f64::from(k) * 0.1,
            fix: frame.to_geo(p),
        })) {
            journaled += 1;
        }
        if k == 300 {
            assert!(matches!(
                a.update(Action::Record(RecordAction::Mark(Mark::Begin))),
                Some(Request::JournalMark(Mark::Begin, _))
            ));
        }
        if k == 340 {
            assert!(matches!(
                a.update(Action::Record(RecordAction::Mark(Mark::End))),
                Some(Request::JournalMark(Mark::End, _))
            ));
        }
    }
    // Fixes of another car are not recorded.
    assert_eq!(
        a.update(Action::Record(RecordAction::Gps {
            car: "car2".into(),
            t_s: 99.0,
            fix: frame.to_geo(waypoints::Enu::new(50.0, 50.0))
        })),
        None
    );
    let points = a.record.recording.as_ref().unwrap().recorder.points().len();
    assert_eq!(journaled, points, "every waypoint goes to the journal");
    assert!((22..=27).contains(&points), "{points}");
    insta::assert_snapshot!("recording_80x24", screen(&a, 80, 24));
    let Some(Request::Save(course)) = a.update(Action::Record(RecordAction::Save)) else {
        panic!("saved")
    };
    assert_eq!(course.lanes[0].name, "northbound");
    assert_eq!(course.intersections.len(), 1);
    assert!(a.record.recording.is_none());
}

#[test]
fn a_found_journal_is_offered_and_resumed_on_the_cars_lane() {
    let mut a = with_telemetry();
    a.update(Action::Record(RecordAction::JournalFound(
        "northbound.journal".into(),
    )));
    assert!(a.message.as_deref().unwrap().contains("press R to resume"));
    a.record.config.spacing_m = 5.0;
    assert_eq!(
        a.update(Action::Key(KeyCode::Char('R'))),
        Some(Request::Resume {
            path: "northbound.journal".into(),
            config: RecorderConfig {
                spacing_m: 5.0,
                ..RecorderConfig::default()
            }
        }),
        "the journal is resumed with the operator's spacing"
    );
    let mut r = Recorder::new("southbound", RecorderConfig::default());
    r.restore_point(LatLon::new(42.472, -83.25));
    a.update(Action::Record(RecordAction::Resumed {
        car: String::new(),
        recorder: Box::new(r),
    }));
    assert_eq!(
        a.record.recording.as_ref().unwrap().car,
        "car2",
        "the car on the journal's lane"
    );
}

/// Fixes along the northbound lane from `from_m`, 2 m/s at 10 Hz.
fn drive(a: &mut App, from_m: f64, steps: u32, t0: f64) -> usize {
    let route = waypoints::Route::new(&waypoints::builtin::campus_lot()).unwrap();
    let lane = route.lane("northbound").unwrap();
    let frame = a.map.frame;
    (0..steps)
        .filter(|k| {
            let (p, _) = lane.line.pose_at(from_m + f64::from(*k) * 0.2);
            matches!(
                a.update(Action::Record(RecordAction::Gps {
                    car: "car1".into(),
                    t_s: t0 + f64::from(*k) * 0.1,
                    fix: frame.to_geo(p),
                })),
                Some(Request::JournalPoint(_))
            )
        })
        .count()
}

#[test]
fn pause_takes_no_points_and_resume_goes_on() {
    let mut a = with_telemetry();
    a.update(Action::Record(RecordAction::Toggle));
    a.update(Action::Record(RecordAction::PromptConfirm));
    let first = drive(&mut a, 0.0, 100, 0.0);
    assert!(first >= 5, "{first}");
    a.update(Action::Key(KeyCode::Char('r')));
    assert!(a.record.recording.as_ref().unwrap().paused);
    assert!(a.message.as_deref().unwrap().contains("paused"));
    // Paused: nothing journaled, nothing taken, while the car drives on.
    assert_eq!(drive(&mut a, 20.0, 100, 10.0), 0);
    assert_eq!(
        a.record.recording.as_ref().unwrap().recorder.points().len(),
        first
    );
    assert!(screen(&a, 80, 24).contains("PAUSED car1"));
    insta::assert_snapshot!("paused_80x24", screen(&a, 80, 24));
    a.update(Action::Key(KeyCode::Char('r')));
    assert!(!a.record.recording.as_ref().unwrap().paused);
    let more = drive(&mut a, 40.0, 100, 20.0);
    assert!(more >= 5, "{more}");
    assert_eq!(
        a.record.recording.as_ref().unwrap().recorder.points().len(),
        first + more
    );
}

#[test]
fn the_lane_name_can_be_typed_and_escape_cancels() {
    let mut a = with_telemetry();
    a.update(Action::Key(KeyCode::Char('r')));
    for _ in 0.."northbound".len() {
        a.update(Action::Key(KeyCode::Backspace));
    }
    // While typing, q and digits are letters of the name, not commands.
    for c in "lot-q2/".chars() {
        a.update(Action::Key(KeyCode::Char(c)));
    }
    assert!(!a.quit);
    assert_eq!(a.light.edit.typing, None);
    assert!(screen(&a, 120, 40).contains("lane name for car1: lot-q2_"));
    insta::assert_snapshot!("prompt_80x24", screen(&a, 80, 24));
    assert_eq!(
        a.update(Action::Key(KeyCode::Enter)),
        Some(Request::StartJournal {
            lane: "lot-q2".into()
        }),
        "a path separator is not taken"
    );
    assert_eq!(a.record.recording.as_ref().unwrap().recorder.lane, "lot-q2");
    let mut b = with_telemetry();
    b.update(Action::Key(KeyCode::Char('r')));
    assert_eq!(b.update(Action::Key(KeyCode::Esc)), None);
    assert!(b.record.prompt.is_none() && b.record.recording.is_none() && !b.quit);
}

#[test]
fn the_lessons_screen_lists_progress_and_runs_the_selected_lesson() {
    let mut a = with_telemetry();
    assert_eq!(
        a.update(Action::Key(KeyCode::Char('L'))),
        Some(Request::LoadLessons)
    );
    let rows = ::lessons::LESSONS
        .iter()
        .map(|l| LessonRow {
            number: l.number,
            title: l.title.to_owned(),
            minutes: l.minutes,
            state: if l.number < 3 { "passed" } else { "new" }.to_owned(),
            driving: l.kind == ::lessons::Kind::Driving,
        })
        .collect();
    a.update(Action::Lessons(LessonAction::Loaded(rows)));
    // While it is open, keys move and run; recording keys do nothing.
    assert_eq!(a.update(Action::Key(KeyCode::Char('r'))), None);
    assert!(a.record.prompt.is_none());
    for _ in 0..7 {
        a.update(Action::Key(KeyCode::Down));
    }
    assert_eq!(
        a.update(Action::Key(KeyCode::Enter)),
        Some(Request::RunLesson(8))
    );
    // One run at a time.
    assert_eq!(a.update(Action::Key(KeyCode::Enter)), None);
    insta::assert_snapshot!("lessons_80x24", screen(&a, 80, 24));
    assert_eq!(
        a.update(Action::Lessons(LessonAction::Done {
            number: 8,
            passed: true,
            summary: "tests: 4 of 4 pass".into()
        })),
        Some(Request::LoadLessons)
    );
    assert!(screen(&a, 80, 24).contains("lesson 8 passed: tests: 4 of 4 pass"));
    a.update(Action::Key(KeyCode::Esc));
    assert!(a.lessons.is_none());
}

#[test]
fn the_light_panel_shows_the_boards_link_and_its_fallback() {
    let mut a = with_telemetry();
    a.update(Action::Light(LightAction::Board(Board {
        transport: "tcp 0.0.0.0:11411".into(),
        state: "connected".into(),
        last_frame_age_s: Some(0.2),
        fallback: false,
        last_log: String::new(),
    })));
    let s = screen(&a, 120, 40);
    assert!(s.contains("board connected, frame 0.2 s ago"), "{s}");
    assert!(screen(&a, 80, 24).contains("board connected, frame 0.2 s"));
    a.update(Action::Light(LightAction::Board(Board {
        transport: "tcp 0.0.0.0:11411".into(),
        state: "waiting".into(),
        last_frame_age_s: None,
        fallback: true,
        last_log: String::new(),
    })));
    let s = screen(&a, 120, 40);
    assert!(s.contains("board waiting: flashing yellow"), "{s}");
}

#[test]
fn a_usb_gps_is_a_car_to_record_from() {
    let mut a = app();
    let fix = waypoints::builtin::campus_lot().lanes[0].points_deg[0];
    a.update(Action::Status {
        car: USB_GPS.into(),
        car_state: Box::new(Car {
            lane: String::new(),
            driver: "usb gps".into(),
            speed_mps: 1.2,
            target_mps: 0.0,
            to_stop_m: None,
            advisory: "fix (9 satellites, HDOP 0.9): recording".into(),
            spat_age_s: None,
            position: Some((0.0, 0.0)),
            ..Car::default()
        }),
    });
    a.update(Action::Record(RecordAction::Toggle));
    a.update(Action::Record(RecordAction::PromptConfirm));
    let r = a.record.recording.as_ref().expect("recording");
    assert_eq!(
        (r.car.as_str(), r.recorder.lane.as_str()),
        (USB_GPS, USB_GPS)
    );
    let req = a.update(Action::Record(RecordAction::Gps {
        car: USB_GPS.into(),
        t_s: 0.0,
        fix,
    }));
    assert!(matches!(req, Some(Request::JournalPoint(_))));
}

#[test]
fn the_time_space_diagram_and_a_process_log_at_80x24_and_120x40() {
    let mut a = with_telemetry();
    for k in 0..300 {
        a.update(Action::Process(ProcessAction::Line {
            name: "rsu".into(),
            line: format!("rsu line {k}"),
        }));
    }
    a.update(Action::ToggleView);
    insta::assert_snapshot!("time_space_80x24", screen(&a, 80, 24));
    a.update(Action::Process(ProcessAction::Focus));
    a.update(Action::Key(KeyCode::Down));
    a.update(Action::Key(KeyCode::Enter));
    assert_eq!(
        a.processes.log.as_ref().map(|l| l.process.as_str()),
        Some("rsu")
    );
    insta::assert_snapshot!("log_80x24", screen(&a, 80, 24));
    let s = screen(&a, 120, 40);
    assert!(
        s.contains("rsu line 299") && !s.contains("rsu line 200"),
        "{s}"
    );
    a.update(Action::Key(KeyCode::PageUp));
    let s = screen(&a, 120, 40);
    assert!(
        s.contains("rsu line 289") && !s.contains("rsu line 299"),
        "{s}"
    );
    insta::assert_snapshot!("log_120x40", s);
    a.update(Action::Key(KeyCode::Esc));
    assert!(a.processes.log.is_none());
    // Only 500 lines are kept.
    for k in 0..600 {
        a.update(Action::Process(ProcessAction::Line {
            name: "sim".into(),
            line: format!("{k}"),
        }));
    }
    assert_eq!(a.processes.logs["sim"].len(), LOG_LINES);
    assert_eq!(
        a.processes.logs["sim"].front().map(String::as_str),
        Some("100")
    );
}

/// The cells of `screen` whose symbol is drawn in `colour` inside `area`.
fn cells_in(
    app: &App,
    w: u16,
    h: u16,
    area: (u16, u16, u16, u16),
    colour: ratatui::style::Color,
) -> usize {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| app.draw(f)).unwrap();
    let buf = t.backend().buffer().clone();
    let (x0, y0, x1, y1) = area;
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .filter(|&(x, y)| buf[(x, y)].fg == colour && buf[(x, y)].symbol().trim() != "")
        .count()
}

#[test]
fn the_stop_lines_are_drawn_in_their_groups_colour() {
    use ratatui::style::Color;
    let mut a = with_telemetry();
    // The map is the top-left panel at 80×24: rows 1-10, columns 0-43.
    let map = (1, 2, 43, 10);
    a.update(Action::Light(LightAction::Lights(crosswalk_at(10.0))));
    let (green, red) = (
        cells_in(&a, 80, 24, map, Color::Green),
        cells_in(&a, 80, 24, map, Color::Red),
    );
    assert!(green >= 4 && red == 0, "green {green}, red {red}");
    a.update(Action::Light(LightAction::Lights(crosswalk_at(30.0))));
    let (green, red) = (
        cells_in(&a, 80, 24, map, Color::Green),
        cells_in(&a, 80, 24, map, Color::Red),
    );
    assert!(red >= 4 && green == 0, "green {green}, red {red}");
}

#[test]
fn the_light_panel_predicts_the_cycle_and_shows_a_pending_edit() {
    let mut a = with_telemetry();
    // At t = 39.5 (red, 10.5 s left, then 25 s green): told by the SPaT.
    assert_eq!(a.state_at(0, 45.0), Some(LightState::Red));
    assert_eq!(a.state_at(0, 55.0), Some(LightState::Green));
    // Beyond the SPaT: a cycle earlier (heard at 25-40 s: red).
    assert_eq!(a.state_at(0, 79.0), Some(LightState::Red));
    // Heard: green until 25 s.
    assert_eq!(a.state_at(0, 20.0), Some(LightState::Green));
    assert_eq!(a.state_at(0, 30.0), Some(LightState::Red));
    a.update(Action::Light(LightAction::Digit('3')));
    a.update(Action::Light(LightAction::Digit('0')));
    a.update(Action::Light(LightAction::Submit));
    a.update(Action::Light(LightAction::PlanAnswer {
        ok: true,
        message: "accepted".into(),
    }));
    a.update(Action::Light(LightAction::Plan {
        cycle_s: Some(50.0),
        pending: true,
    }));
    let s = screen(&a, 120, 40);
    assert!(s.contains("pending crosswalk 30/25s in 10.5s"), "{s}");
    a.update(Action::Light(LightAction::Plan {
        cycle_s: Some(55.0),
        pending: false,
    }));
    assert!(!screen(&a, 120, 40).contains("pending"));
}

#[test]
fn every_child_of_the_four_way_lot_shows_at_80x24_and_trouble_is_marked() {
    let mut a = with_telemetry();
    let names = ["sim", "rsu", "car1", "car2", "car3", "car4", "light"];
    a.update(Action::Process(ProcessAction::Table(
        names
            .iter()
            .enumerate()
            .map(|(i, n)| Process {
                name: (*n).into(),
                state: if i == 2 {
                    "restarting (#1)".into()
                } else {
                    "running (pid 7)".into()
                },
                restarts: u32::from(i == 2),
                ..Process::default()
            })
            .collect(),
    )));
    let s = screen(&a, 80, 24);
    for n in names {
        assert!(s.contains(&format!("{n} ")), "{n} missing:\n{s}");
    }
    assert!(s.contains("car1 restarting (#1) ↻1"), "{s}");
    insta::assert_snapshot!("processes_80x24", s);
}

#[test]
fn the_cars_table_gives_each_advisory_in_words_and_counts_a_red_crossing() {
    let mut a = app();
    let route = a.lot.0.clone();
    let stop = route.lane("northbound").unwrap().stops()[0].stop_m;
    // A car that drives through its red stop line.
    for k in 0..40 {
        let t = f64::from(k) * 0.5;
        a.update(Action::Tick(t));
        a.update(Action::Light(LightAction::Lights(crosswalk_at(30.0))));
        let st = status_on(
            &a,
            "car1",
            "northbound",
            stop - 5.0 + f64::from(k) * 0.5,
            1.0,
            1.0,
            "stop",
        );
        a.update(st);
    }
    let c = &a.cars["car1"];
    assert_eq!(
        c.red_crossings,
        1,
        "{:?}",
        c.history
            .iter()
            .map(|p| (p.t_s, p.to_stop_m))
            .collect::<Vec<_>>()
    );
    assert_eq!(c.advice(), "stop at red");
    for (token, words) in [
        ("cruise", "cruise"),
        ("glide", "slow to arrive on green"),
        ("lost", "no light"),
    ] {
        let car = Car {
            advisory: token.into(),
            ..Car::default()
        };
        assert_eq!(car.advice(), words);
    }
}

#[test]
fn a_long_process_list_scrolls_with_the_picked_one() {
    let mut a = with_telemetry();
    a.update(Action::Process(ProcessAction::Table(
        (0..40)
            .map(|i| Process {
                name: format!("c{i:02}"),
                state: "running (pid 7)".into(),
                ..Process::default()
            })
            .collect(),
    )));
    let s = screen(&a, 80, 24);
    assert!(s.contains("c00 ") && !s.contains("c39 "), "{s}");
    assert!(s.contains(" rows 1-") && s.contains(" of 14 "), "{s}");
    a.update(Action::Process(ProcessAction::Focus));
    for _ in 0..39 {
        a.update(Action::Key(KeyCode::Down));
    }
    let s = screen(&a, 80, 24);
    assert!(s.contains("c39 ") && !s.contains("c00 "), "{s}");
    assert!(s.contains("-14 of 14 "), "{s}");
}

#[test]
fn the_header_shows_the_simulated_clock_and_says_when_a_process_ends() {
    let mut a = app();
    a.speed_factor = Some(10.0);
    assert!(screen(&a, 120, 40)
        .lines()
        .next()
        .unwrap()
        .contains("sim at 10×"));
    a.update(Action::SimClock(84.04));
    let proc = |name: &str, state: &str, last: &str| Process {
        name: name.into(),
        state: state.into(),
        last_line: last.into(),
        ..Process::default()
    };
    a.update(Action::Process(ProcessAction::Table(vec![
        proc("sim", "running", ""),
        proc("rsu", "running", ""),
    ])));
    let head = screen(&a, 120, 40).lines().next().unwrap().to_owned();
    assert!(head.contains("sim 84.0 s at 10×"), "{head}");
    assert!(a.processes.ended.is_none(), "nothing ended yet");
    let summary = r#"{"cars":[{"name":"car1","lane":"northbound","finished":true,"finished_s":120.0,"end_fair_s":125.0,"red_light_violations":0,"stops":1,"distance_m":300.0,"speed_mps":2.0,"avg_velocity_mps":2.4,"abs_accel_run":3.21,"abs_accel_window":1.0}]}"#;
    a.update(Action::Process(ProcessAction::Table(vec![
        proc("sim", "exited 0", summary),
        proc("rsu", "running", ""),
    ])));
    let head = screen(&a, 160, 40).lines().next().unwrap().to_owned();
    assert!(
        head.contains("sim exited 0: the run is over: car1 1 stops, 0 red, ∫|a|dt 3.21"),
        "{head}"
    );
    // Another node ending says its own last words; staying ended says
    // nothing new.
    a.update(Action::Process(ProcessAction::Table(vec![
        proc("sim", "exited 0", summary),
        proc("rsu", "killed", "lost the master"),
    ])));
    assert_eq!(
        a.processes.ended.as_deref(),
        Some("rsu killed: lost the master")
    );
    a.processes.ended = None;
    a.update(Action::Process(ProcessAction::Table(vec![
        proc("sim", "exited 0", summary),
        proc("rsu", "killed", "lost the master"),
    ])));
    assert_eq!(a.processes.ended, None);
}

#[test]
fn on_the_real_lot_a_car_whose_clock_drifts_is_named_with_the_cause() {
    let mut a = app();
    let status = |offset: f64, refused: u64| Action::Status {
        car: "car1".into(),
        car_state: Box::new(Car {
            lane: "northbound".into(),
            clock_offset_s: Some(offset),
            spat_refused: refused,
            ..Car::default()
        }),
    };
    a.update(status(0.02, 0));
    assert_eq!(a.clock_warning(), None, "in step");
    assert!(
        screen(&a, 120, 40).contains("clock"),
        "the clock column on the lot"
    );
    a.update(status(1.8, 0));
    assert_eq!(
        a.clock_warning().as_deref(),
        Some("car1's clock is 1.8 s ahead of this laptop's; the lot's clocks must agree (chrony: the lot chapter)"),
        "warned before the 2 s window"
    );
    a.update(status(2.6, 7));
    assert!(a
        .clock_warning()
        .unwrap()
        .contains("it refused 7 SPaT as too old"));
    // A simulated lot's stamps are the simulator's clock: nothing to say.
    a.speed_factor = Some(10.0);
    assert_eq!(a.clock_warning(), None);
}

#[test]
fn a_remote_cars_clock_told_at_its_start_is_warned_of_until_its_status_says() {
    let mut a = app();
    let proc = |offset: f64| Process {
        name: "car1".into(),
        state: "running (pid 9)".into(),
        clock_offset_s: Some(offset),
        ..Process::default()
    };
    a.update(Action::Process(ProcessAction::Table(vec![proc(0.01)])));
    assert_eq!(a.clock_warning(), None, "in step at its start");
    a.update(Action::Process(ProcessAction::Table(vec![proc(-3.02)])));
    assert_eq!(
        a.clock_warning().as_deref(),
        Some("car1's clock is 3.0 s behind this laptop's (told at its start); the lot's clocks must agree (chrony: the lot chapter)")
    );
    // Its status's own stamp is the newer word.
    a.update(Action::Status {
        car: "car1".into(),
        car_state: Box::new(Car {
            lane: "northbound".into(),
            clock_offset_s: Some(0.03),
            ..Car::default()
        }),
    });
    assert_eq!(a.clock_warning(), None, "fixed since (chrony caught up)");
}

#[test]
fn quitting_on_the_real_lot_names_the_rsu_it_started() {
    let mut a = with_telemetry();
    a.update(
        ProcessAction::Table(vec![Process {
            name: "rsu".into(),
            state: "running (pid 27383)".into(),
            ..Process::default()
        }])
        .into(),
    );
    let said = a.what_quitting_stops().expect("real cars");
    assert!(said.contains("quitting stops rsu"), "{said}");
}
