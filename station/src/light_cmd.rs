//! `station light emulate`: a light board in the terminal. It speaks
//! rosserial to the RSU exactly as the paper's Wemos D1 does (the board
//! logic is [`rsu::rosserial::Board`], the firmware's twin): over TCP it
//! connects to the RSU's port 11411 and reconnects when cut; over a serial
//! device or a pty pair of its own it waits for the RSU to open the other
//! end. It draws the heads, or prints each change as a line (`--plain`).

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use rsu::light_link::Got;
use rsu::rosserial::Board;
use rsu::LightState;
use serialport::SerialPort;

/// How the emulator reaches the RSU.
#[derive(Debug, Clone)]
pub enum Via {
    /// Connect to the RSU's rosserial TCP port (`rsu --rosserial-tcp`).
    Tcp(SocketAddr),
    /// A serial device (the RSU opens the other end).
    Serial { path: String, baud: u32 },
    /// A new pty pair: its other end's path is printed for the RSU's
    /// `--rosserial-serial`.
    Pty,
}

#[derive(Debug, Clone)]
pub struct Emulate {
    pub via: Via,
    pub groups: Vec<String>,
    /// One line per change instead of the drawn heads.
    pub plain: bool,
    /// Stop after this long (default: until `q` or Ctrl-C).
    pub for_s: Option<f64>,
}

/// A loop turn: read this long at most, then let the board's time pass.
const TURN: Duration = Duration::from_millis(5);
/// Wait between reconnection attempts.
const RETRY: Duration = Duration::from_millis(300);

/// The emulator's end of the link.
enum Port {
    Tcp {
        addr: SocketAddr,
        stream: Option<TcpStream>,
        next_try: Instant,
    },
    /// A pty master or serial device; kept open across the far end's closes.
    Tty {
        port: Box<dyn SerialPort>,
        reopen: Option<(String, u32)>,
    },
}

impl Port {
    fn open(via: &Via) -> Result<(Self, Option<String>)> {
        Ok(match via {
            Via::Tcp(addr) => (
                Self::Tcp {
                    addr: *addr,
                    stream: None,
                    next_try: Instant::now(),
                },
                None,
            ),
            Via::Serial { path, baud } => {
                let port = serialport::new(path, *baud)
                    .timeout(TURN)
                    .open()
                    .with_context(|| format!("--serial {path}: cannot open it"))?;
                (
                    Self::Tty {
                        port,
                        reopen: Some((path.clone(), *baud)),
                    },
                    None,
                )
            }
            Via::Pty => {
                let (mut master, slave) =
                    serialport::TTYPort::pair().context("making a pty pair")?;
                master.set_timeout(TURN)?;
                let name = slave.name().context("the pty has no name")?;
                // Closed here: the RSU opens it. Until then reads fail, and
                // the board shows no link (flashing), as a cable not plugged.
                drop(slave);
                (
                    Self::Tty {
                        port: Box::new(master),
                        reopen: None,
                    },
                    Some(name),
                )
            }
        })
    }

    /// Read what came; `Closed` when the far end is gone (for now).
    fn read(&mut self, buf: &mut [u8]) -> Got {
        match self {
            Self::Tcp {
                addr,
                stream,
                next_try,
            } => {
                if stream.is_none() {
                    if Instant::now() < *next_try {
                        std::thread::sleep(TURN);
                        return Got::Closed;
                    }
                    *next_try = Instant::now() + RETRY;
                    let s = TcpStream::connect_timeout(addr, RETRY).and_then(|s| {
                        s.set_nodelay(true)?;
                        s.set_read_timeout(Some(TURN))?;
                        Ok(s)
                    });
                    match s {
                        Ok(s) => *stream = Some(s),
                        Err(_) => return Got::Closed,
                    }
                }
                let got = stream
                    .as_mut()
                    .map_or(Got::Closed, |s| Got::of(s.read(buf)));
                if matches!(got, Got::Closed) {
                    *stream = None;
                }
                got
            }
            Self::Tty { port, reopen } => {
                let got = Got::of(port.read(buf));
                if matches!(got, Got::Closed) {
                    // A pty's far end reopens on its own: look again soon.
                    // A device that went away is reopened (a replug).
                    match reopen {
                        None => std::thread::sleep(TURN),
                        Some((path, baud)) => {
                            std::thread::sleep(RETRY);
                            if let Ok(p) =
                                serialport::new(path.as_str(), *baud).timeout(TURN).open()
                            {
                                *port = p;
                            }
                        }
                    }
                }
                got
            }
        }
    }

    fn write(&mut self, bytes: &[u8]) {
        if bytes.is_empty() {
            return;
        }
        // A write to a closed link is lost, as on the board.
        let _ = match self {
            Self::Tcp {
                stream: Some(s), ..
            } => s.write_all(bytes),
            Self::Tcp { stream: None, .. } => Ok(()),
            Self::Tty { port, .. } => port.write_all(bytes),
        };
    }
}

fn lamp_name(s: LightState) -> &'static str {
    match s {
        LightState::Green => "green",
        LightState::Red => "red",
        LightState::Yellow => "yellow",
        LightState::Dark => "dark",
    }
}

/// The line `--plain` prints for the heads at `t`.
#[must_use]
pub fn plain_line(t: Duration, groups: &[String], lamps: &[LightState]) -> String {
    let heads: Vec<String> = groups
        .iter()
        .zip(lamps)
        .map(|(g, l)| format!("{g}={}", lamp_name(*l)))
        .collect();
    format!("{:.3} {}", t.as_secs_f64(), heads.join(" "))
}

/// Run the emulator.
pub fn emulate(e: &Emulate) -> Result<()> {
    let (mut port, pty) = Port::open(&e.via)?;
    let start = Instant::now();
    let mut board = Board::new(&e.groups, Duration::ZERO);
    let mut out = std::io::stdout().lock();
    if let Some(name) = &pty {
        writeln!(out, "pty {name}")?;
        out.flush()?;
    }
    let plain = e.plain || !std::io::IsTerminal::is_terminal(&std::io::stdout());
    if plain && !e.plain {
        eprintln!("stdout is not a terminal: printing one line per change (as --plain)");
    }
    let mut tui = if plain {
        None
    } else {
        Some(ratatui::try_init().context("cannot take over the terminal (try --plain)")?)
    };
    let result = (|| -> Result<()> {
        let mut buf = [0u8; 1024];
        let mut shown: Option<Vec<LightState>> = None;
        let mut linked = false;
        loop {
            let got = port.read(&mut buf);
            let now = start.elapsed();
            match got {
                Got::Bytes(n) => {
                    board.receive(&buf[..n], now);
                    linked = true;
                }
                Got::Closed if linked => {
                    board.disconnected(now);
                    linked = false;
                }
                Got::Idle | Got::Closed => {}
            }
            board.tick(now);
            port.write(&board.take_output());
            let lamps = board.lamps(now);
            if let Some(t) = tui.as_mut() {
                if shown.as_ref() != Some(&lamps) {
                    t.draw(|f| draw(f, &board, &lamps, now, &e.via, pty.as_deref()))?;
                }
                if quit_key()? {
                    return Ok(());
                }
            } else if shown.as_ref() != Some(&lamps) {
                writeln!(out, "{}", plain_line(now, &e.groups, &lamps))?;
                out.flush()?;
            }
            shown = Some(lamps);
            if e.for_s.is_some_and(|s| now.as_secs_f64() >= s) {
                return Ok(());
            }
        }
    })();
    if tui.is_some() {
        ratatui::restore();
    }
    result
}

fn quit_key() -> Result<bool> {
    use ratatui::crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
    while event::poll(Duration::ZERO)? {
        if let Event::Key(k) = event::read()? {
            let ctrl_c =
                k.code == KeyCode::Char('c') && k.modifiers.contains(KeyModifiers::CONTROL);
            if k.kind == KeyEventKind::Press
                && (matches!(k.code, KeyCode::Char('q') | KeyCode::Esc) || ctrl_c)
            {
                return Ok(true);
            }
        }
    }
    Ok(false)
}

fn draw(
    f: &mut ratatui::Frame<'_>,
    board: &Board,
    lamps: &[LightState],
    now: Duration,
    via: &Via,
    pty: Option<&str>,
) {
    use ratatui::layout::{Constraint, Layout};
    use ratatui::style::{Color, Style};
    use ratatui::text::{Line, Span};
    use ratatui::widgets::{Block, Paragraph};

    let [heads, footer] =
        Layout::vertical([Constraint::Min(5), Constraint::Length(2)]).areas(f.area());
    let cols = Layout::horizontal(vec![Constraint::Length(16); lamps.len()]).split(heads);
    for ((g, lamp), area) in board.groups().iter().zip(lamps).zip(cols.iter()) {
        let lit = |which: LightState, c: Color| {
            let (dot, style) = if *lamp == which {
                ("●", Style::new().fg(c))
            } else {
                ("○", Style::new().fg(Color::DarkGray))
            };
            Line::from(Span::styled(format!("      {dot}"), style))
        };
        let text = vec![
            lit(LightState::Red, Color::Red),
            lit(LightState::Yellow, Color::Yellow),
            lit(LightState::Green, Color::Green),
        ];
        f.render_widget(
            Paragraph::new(text).block(Block::bordered().title(g.as_str())),
            *area,
        );
    }
    let link = match via {
        Via::Tcp(a) => format!("tcp {a}"),
        Via::Serial { path, baud } => format!("serial {path}:{baud}"),
        Via::Pty => format!("pty {}", pty.unwrap_or("?")),
    };
    let state = if board.fallback(now) {
        "no link: flashing yellow"
    } else {
        "linked"
    };
    let text = vec![
        Line::from(format!(
            "{link}  {state}  rejected frames {}",
            board.rejected()
        )),
        Line::from("q quit"),
    ];
    f.render_widget(Paragraph::new(text), footer);
}

/// `station light emulate`: the command line's options.
///
/// # Errors
/// A missing way to reach the RSU, the course's, or the emulator's.
pub fn emulate_from_cli(
    tcp: Option<std::net::SocketAddr>,
    serial: Option<&str>,
    pty: bool,
    groups: Vec<String>,
    course: &str,
    plain: bool,
    for_s: Option<f64>,
) -> anyhow::Result<bool> {
    let via = match (tcp, serial, pty) {
        (Some(a), _, _) => Via::Tcp(a),
        (None, Some(spec), _) => {
            let (path, baud) =
                rsu::light_link::serial_spec(spec, rsu::rosserial::DEFAULT_BAUD, "--serial")?;
            Via::Serial { path, baud }
        }
        (None, None, true) => Via::Pty,
        (None, None, false) => {
            anyhow::bail!("say how to reach the RSU: --tcp ADDR:PORT, --serial DEV[:BAUD] or --pty")
        }
    };
    let groups = if groups.is_empty() {
        waypoints::load_course_or_builtin(course)?.1.signal_groups()
    } else {
        groups
    };
    emulate(&Emulate {
        via,
        groups,
        plain,
        for_s,
    })?;
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::backend::TestBackend;
    use ratatui::style::Color;
    use ratatui::Terminal;
    use rsu::rosserial::Host;

    /// The heads' lamps as drawn: each head's lit lamp colour, per column.
    fn drawn(board: &Board, now: Duration) -> (String, Vec<Color>) {
        let mut t = Terminal::new(TestBackend::new(40, 8)).expect("test terminal");
        let lamps = board.lamps(now);
        t.draw(|f| draw(f, board, &lamps, now, &Via::Pty, Some("/dev/pts/7")))
            .expect("draws");
        let buf = t.backend().buffer().clone();
        let text: String = (0..8)
            .map(|y| {
                (0..40)
                    .map(|x| buf[(x, y)].symbol().to_owned())
                    .collect::<String>()
                    + "\n"
            })
            .collect();
        let lit = (0..8)
            .flat_map(|y| (0..40).map(move |x| (x, y)))
            .filter(|&(x, y)| buf[(x, y)].symbol() == "●")
            .map(|(x, y)| buf[(x, y)].fg)
            .collect();
        (text, lit)
    }

    #[test]
    fn the_heads_are_drawn_in_their_colours_and_flash_without_a_link() {
        let groups = vec!["northbound".to_owned(), "eastbound".to_owned()];
        let mut board = Board::new(&groups, Duration::ZERO);
        let (text, lit) = drawn(&board, Duration::ZERO);
        assert_eq!(lit, [Color::Yellow, Color::Yellow], "{text}");
        assert!(
            text.contains("no link: flashing yellow") && text.contains("pty /dev/pts/7"),
            "{text}"
        );
        let (_, lit) = drawn(&board, Duration::from_millis(700));
        assert!(lit.is_empty(), "the flash is off half the time");
        let mut host = Host::new(&groups);
        host.set_lights([("northbound", true), ("eastbound", false)]);
        host.connected(Duration::ZERO);
        let now = Duration::from_millis(800);
        board.receive(&host.take_output(), now);
        let reply = board.take_output();
        let _ = host.receive(&reply, now, now);
        board.receive(&host.take_output(), now);
        let (text, lit) = drawn(&board, now);
        assert!(text.contains("linked"), "{text}");
        // Red is drawn above green: eastbound's red comes first row-wise.
        assert_eq!(lit.len(), 2, "{text}");
        assert!(
            lit.contains(&Color::Green) && lit.contains(&Color::Red),
            "{text}"
        );
    }
}
