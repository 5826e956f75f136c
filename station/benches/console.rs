//! The console with 100 simulated cars updating at 20 Hz: the cost of one
//! frame (80×24 and 120×40) and of one status update, from which the
//! console's share of a core follows (10 frames/s + 2,000 updates/s).
//!
//! `cargo bench -p station --bench console`

use divan::{black_box, Bencher};
use ratatui::backend::TestBackend;
use ratatui::Terminal;
use station::console::fixtures::{busy_app, status};

fn main() {
    divan::main();
}

#[divan::bench(args = [(80, 24), (120, 40)], sample_count = 200)]
fn frame(bencher: Bencher, (w, h): (u16, u16)) {
    let app = busy_app();
    let mut terminal = Terminal::new(TestBackend::new(w, h)).expect("terminal");
    bencher.bench_local(|| {
        terminal.draw(|f| app.draw(f)).expect("draw");
    });
}

#[divan::bench(sample_count = 200)]
fn status_update(bencher: Bencher) {
    let mut app = busy_app();
    let route = app.lot.0.clone();
    let mut k = 0u32;
    bencher.bench_local(|| {
        k += 1;
        black_box(app.update(status(&route, k % 100, 60.0 + f64::from(k) * 0.0005)));
    });
}
