//! The console's event loop, generic over the terminal backend, fed by one
//! channel of events (keys, ticks, telemetry, children). It draws the latest
//! state once per frame, however fast telemetry arrives.

use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use ratatui::backend::Backend;
use ratatui::Terminal;

use super::{Action, App, Request};

/// Frames per second at most.
pub const FRAME: Duration = Duration::from_millis(100);
/// After a batch of actions the loop rests this long before taking the
/// next: telemetry at thousands of messages a second is taken in batches
/// (a wake-up per message costs more than the message), and a key waits
/// at most this much more.
pub const BATCH: Duration = Duration::from_millis(20);

/// Run until the operator quits or the channel closes. `send` carries the
/// app's requests out (to the RSU).
pub fn run_loop<B: Backend>(
    terminal: &mut Terminal<B>,
    app: &mut App,
    events: &Receiver<Action>,
    mut send: impl FnMut(Request),
) -> Result<(), B::Error> {
    let mut next_frame = Instant::now();
    loop {
        let timeout = next_frame.saturating_duration_since(Instant::now());
        match events.recv_timeout(timeout) {
            Ok(action) => {
                if let Some(req) = app.update(action) {
                    send(req);
                }
                // Take whatever else is waiting before drawing once.
                while let Ok(action) = events.try_recv() {
                    if let Some(req) = app.update(action) {
                        send(req);
                    }
                }
                if !app.quit {
                    std::thread::sleep(
                        BATCH.min(next_frame.saturating_duration_since(Instant::now())),
                    );
                }
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => return Ok(()),
        }
        if app.quit {
            return Ok(());
        }
        if Instant::now() >= next_frame {
            terminal.draw(|f| app.draw(f))?;
            next_frame = Instant::now() + FRAME;
        }
    }
}
