//! The V2X screen (`v`): the last SPATEM and MAPEM the RSU broadcast
//! (`light: { v2x: GROUP:PORT }`), decoded field by field as `station v2x
//! decode` prints them, with how long ago each came and what was refused.

use std::net::SocketAddrV4;

use ratatui::crossterm::event::KeyCode;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};
use ratatui::Frame;

use super::Keyed;

/// What the V2X screen does and hears.
#[derive(Debug, Clone, PartialEq)]
pub enum V2xAction {
    /// Open or close it.
    Toggle,
    /// A datagram decoded: a SPATEM (`spatem`) or a MAPEM, as text.
    Heard { spatem: bool, text: String },
    /// A datagram that did not read, and why.
    Refused(String),
}

/// The last message of a kind, and when it came (console time, s).
#[derive(Debug, Clone, PartialEq)]
pub struct Last {
    pub at_s: f64,
    pub text: String,
}

/// The V2X screen's state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct V2xView {
    /// The scenario's broadcast group; `None` if it has none.
    pub group: Option<SocketAddrV4>,
    pub open: bool,
    pub spatem: Option<Last>,
    pub mapem: Option<Last>,
    pub heard: u64,
    pub refused: u64,
    pub last_refusal: Option<String>,
}

impl V2xView {
    #[must_use]
    pub fn new(group: Option<SocketAddrV4>) -> Self {
        Self {
            group,
            ..Self::default()
        }
    }

    pub fn update(&mut self, a: V2xAction, now_s: f64) {
        match a {
            V2xAction::Toggle => self.open = !self.open,
            V2xAction::Heard { spatem, text } => {
                self.heard += 1;
                let last = Some(Last { at_s: now_s, text });
                if spatem {
                    self.spatem = last;
                } else {
                    self.mapem = last;
                }
            }
            V2xAction::Refused(why) => {
                self.refused += 1;
                self.last_refusal = Some(why);
            }
        }
    }

    /// Its keys while open: `v` or Esc closes it, `q` quits.
    #[must_use]
    pub fn key(code: KeyCode) -> Keyed<V2xAction> {
        match code {
            KeyCode::Char('v') | KeyCode::Esc => Keyed::Act(V2xAction::Toggle),
            KeyCode::Char('q') => Keyed::Quit,
            _ => Keyed::Done,
        }
    }

    fn column(title: &str, last: Option<&Last>, now_s: f64, empty: &str) -> Paragraph<'static> {
        let (title, lines): (String, Vec<Line<'static>>) = match last {
            Some(l) => (
                format!(" {title}, {:.1} s ago ", (now_s - l.at_s).max(0.0)),
                l.text.lines().map(|s| Line::from(s.to_owned())).collect(),
            ),
            None => (format!(" {title} "), vec![Line::from(empty.to_owned())]),
        };
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(Block::bordered().title(title))
    }

    /// The screen over `area`: the SPATEM beside the MAPEM.
    pub fn draw(&self, frame: &mut Frame<'_>, area: Rect, now_s: f64) {
        if !self.open {
            return;
        }
        frame.render_widget(Clear, area);
        let head = match self.group {
            Some(g) => format!(
                " V2X broadcast on {g}: {} heard, {} refused{} (v closes, space ALL-STOP) ",
                self.heard,
                self.refused,
                self.last_refusal
                    .as_deref()
                    .map_or(String::new(), |w| format!(", last: {w}"))
            ),
            None => " V2X: this scenario has no broadcast (light: { v2x: \"GROUP:PORT\" } in its launch file; v closes, space ALL-STOP) ".to_owned(),
        };
        let outer = Block::bordered()
            .title(head)
            .border_style(Style::new().fg(Color::Cyan));
        let inner = outer.inner(area);
        frame.render_widget(outer, area);
        let [left, right] =
            Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)])
                .areas(inner);
        let waiting = if self.group.is_some() {
            "nothing heard yet"
        } else {
            ""
        };
        frame.render_widget(
            Self::column("last SPATEM", self.spatem.as_ref(), now_s, waiting),
            left,
        );
        frame.render_widget(
            Self::column("last MAPEM", self.mapem.as_ref(), now_s, waiting),
            right,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::backend::TestBackend;
    use ratatui::Terminal;

    #[test]
    fn the_screen_shows_the_last_of_each_kind_decoded() {
        let course = waypoints::builtin::campus_lot();
        let route = waypoints::Route::new(&course).unwrap();
        let layout = v2x::spatem::Layout::of(&course, 1);
        let station = v2x::Station {
            station_id: 1,
            position: course.origin_deg,
        };
        let names: Vec<&str> = layout.groups.iter().map(String::as_str).collect();
        let plan = rsu::SignalPlan::fixed(&names, rsu::Mode::Crosswalk, 25.0, 25.0).unwrap();
        let at = 1_797_604_927.25;
        let spat = rsu::Controller::new(plan, std::time::Duration::ZERO)
            .snapshot(std::time::Duration::from_secs(3));
        let m = v2x::spatem::from_snapshot(&spat.v2x(), at, &layout).unwrap();
        let p = v2x::wire::packet(&v2x::Message::Spatem(Box::new(m)), &station, at).unwrap();
        let text = |p: &[u8]| v2x::describe::describe(&v2x::wire::open(p).unwrap(), at);
        let mut v = V2xView::new(v2x::net::parse_group("239.20.20.20:5004").ok());
        v.update(V2xAction::Toggle, 0.0);
        v.update(
            V2xAction::Heard {
                spatem: true,
                text: text(&p),
            },
            10.0,
        );
        let maps = v2x::mapem::from_course(&course, &route, &layout, 1).unwrap();
        let p = v2x::wire::packet(
            &v2x::Message::Mapem(Box::new(maps[0].clone())),
            &station,
            at,
        )
        .unwrap();
        v.update(
            V2xAction::Heard {
                spatem: false,
                text: text(&p),
            },
            10.5,
        );
        v.update(V2xAction::Refused("truncated: 10 bytes".into()), 10.6);
        let mut t = Terminal::new(TestBackend::new(120, 30)).unwrap();
        t.draw(|f| v.draw(f, f.area(), 11.0)).unwrap();
        insta::assert_snapshot!(t.backend());
        assert_eq!(V2xView::key(KeyCode::Esc), Keyed::Act(V2xAction::Toggle));
    }
}
