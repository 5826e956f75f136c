//! The page's steps in order: a console opened in tmux and left open for
//! the keys that follow, the all-stop from a second terminal while it is
//! open, every other command run to its end by the day.

use anyhow::{bail, Context, Result};

use super::console::Session;
use super::day::{kind, Day, Kind};
use super::page::Step;

/// The day, and the console open now.
#[derive(Debug)]
pub struct Script {
    pub day: Day,
    pub session: Option<Session>,
}

impl Script {
    /// Do one step of the page.
    ///
    /// # Errors
    /// A step that could not be done (a check that fails is recorded, not
    /// an error, unless what follows cannot go on).
    pub fn step(&mut self, step: &Step) -> Result<()> {
        match step {
            Step::Command(cmd) => {
                self.day.n += 1;
                self.day.say(&format!("$ {cmd}"));
                self.command(cmd)
                    .with_context(|| format!("the page's command {cmd:?}"))?;
                self.day.ran.push(cmd.clone());
                Ok(())
            }
            Step::Keys(keys) => {
                let Some(mut s) = self.session.take() else {
                    bail!("keys {keys:?}, but no console is open");
                };
                let r = keys.iter().try_for_each(|k| s.press(&mut self.day, k));
                if s.is_open() {
                    self.session = Some(s);
                } else {
                    s.close(&mut self.day);
                }
                r
            }
        }
    }

    fn command(&mut self, cmd: &str) -> Result<()> {
        let k = kind(cmd)?;
        match k {
            Kind::Console => {
                if self.session.is_some() {
                    bail!("a console is open already: the page must quit it first (q, y)");
                }
                self.session = Some(Session::open(&mut self.day, cmd)?);
                Ok(())
            }
            Kind::AllStop { set } => {
                let Some(s) = self.session.as_ref() else {
                    bail!("the all-stop from a second terminal needs a console running the day");
                };
                self.day.command(cmd, &k)?;
                // Ordered from outside the console: it shows the cars
                // holding an order it did not give.
                s.wait_hold(&mut self.day, if set { "HOLDS" } else { "free" });
                Ok(())
            }
            _ => self.day.command(cmd, &k),
        }
    }

    /// The console left open, closed and judged.
    pub fn finish(&mut self) {
        if let Some(s) = self.session.take() {
            s.close(&mut self.day);
        }
    }
}
