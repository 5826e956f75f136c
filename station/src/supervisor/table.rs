//! The supervisor's events folded into a table of its children, one row
//! each in the order they were started: what the console's process pane
//! and `station run`'s summary both show.

use super::{Event, EventKind, State};

/// One child as the table keeps it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Row {
    pub name: String,
    /// None until its first state arrives (it is starting).
    pub state: Option<State>,
    pub restarts: u32,
    pub last_line: String,
    /// Its machine's clock less this station's, told as it started (a
    /// remote child only), s.
    pub clock_offset_s: Option<f64>,
}

impl Row {
    /// Its state in words (`starting` before the first).
    #[must_use]
    pub fn state_name(&self) -> String {
        self.state
            .as_ref()
            .map_or_else(|| "starting".to_owned(), ToString::to_string)
    }
}

/// The children of one session, folded from their events.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    rows: Vec<Row>,
}

impl Table {
    /// A table of the children `names`, in that order, all starting.
    #[must_use]
    pub fn new(names: impl IntoIterator<Item = String>) -> Self {
        Self {
            rows: names
                .into_iter()
                .map(|name| Row {
                    name,
                    ..Row::default()
                })
                .collect(),
        }
    }

    /// Fold `ev` in; its child's row as it is now (a child not named at
    /// the start gets a row at the end).
    pub fn fold(&mut self, ev: &Event) -> &Row {
        let i = if let Some(i) = self.rows.iter().position(|r| r.name == ev.name) {
            i
        } else {
            self.rows.push(Row {
                name: ev.name.clone(),
                ..Row::default()
            });
            self.rows.len() - 1
        };
        let row = &mut self.rows[i];
        match &ev.kind {
            EventKind::State(s) => {
                if matches!(s, State::Restarting { .. }) {
                    row.restarts += 1;
                }
                row.state = Some(s.clone());
            }
            EventKind::Line(l) => row.last_line.clone_from(l),
            EventKind::Clock { offset_s } => row.clock_offset_s = Some(*offset_s),
        }
        row
    }

    /// The rows, in start order.
    #[must_use]
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// The row of the child `name`.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&Row> {
        self.rows.iter().find(|r| r.name == name)
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    fn ev(name: &str, kind: EventKind) -> Event {
        Event {
            name: name.into(),
            kind,
        }
    }

    #[test]
    fn events_fold_into_rows_in_start_order() {
        let mut t = Table::new(["rsu".to_owned(), "car1".to_owned()]);
        assert_eq!(
            t.get("car1").map(Row::state_name).as_deref(),
            Some("starting")
        );
        t.fold(&ev("car1", EventKind::State(State::Running { pid: 7 })));
        t.fold(&ev("car1", EventKind::Clock { offset_s: -3.0 }));
        t.fold(&ev("car1", EventKind::Line("hello".into())));
        t.fold(&ev(
            "car1",
            EventKind::State(State::Exited {
                code: Some(1),
                signal: None,
            }),
        ));
        let row = t.fold(&ev(
            "car1",
            EventKind::State(State::Restarting {
                attempt: 1,
                after: Duration::from_millis(200),
            }),
        ));
        assert_eq!(row.restarts, 1);
        assert_eq!(row.last_line, "hello");
        assert_eq!(row.clock_offset_s, Some(-3.0));
        assert_eq!(row.state_name(), "restarting (#1)");
        t.fold(&ev("late", EventKind::Line("x".into())));
        let names: Vec<&str> = t.rows().iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names, ["rsu", "car1", "late"]);
        assert_eq!(t.get("rsu").map(|r| r.state.clone()), Some(None));
    }
}
