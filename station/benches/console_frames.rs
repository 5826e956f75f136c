//! The console's frame time as a distribution (divan gives medians and
//! means; the target is a p99): 2,000 frames at 80×24 and 120×40 and
//! 20,000 status updates with 100 cars at 20 Hz, then the share of a core
//! the console's drawing and state take at 10 frames/s and 2,000 updates/s.
//!
//! `cargo bench -p station --bench console_frames`

use station::console::fixtures as common;
use std::time::Instant;

use ratatui::backend::TestBackend;
use ratatui::Terminal;

fn percentiles(mut us: Vec<f64>) -> (f64, f64, f64, f64, f64) {
    us.sort_by(f64::total_cmp);
    let at = |q: f64| us[((us.len() - 1) as f64 * q).round() as usize];
    let mean = us.iter().sum::<f64>() / us.len() as f64;
    (at(0.5), at(0.9), at(0.99), us[us.len() - 1], mean)
}

fn main() {
    let mut app = common::busy_app();
    println!(
        "{:<16} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "µs", "p50", "p90", "p99", "max", "mean"
    );
    let mut frame_mean = 0.0;
    for (w, h) in [(80u16, 24u16), (120, 40)] {
        let mut terminal = Terminal::new(TestBackend::new(w, h)).expect("terminal");
        // Warm up.
        for _ in 0..50 {
            terminal.draw(|f| app.draw(f)).expect("draw");
        }
        let times: Vec<f64> = (0..2000)
            .map(|_| {
                let t = Instant::now();
                terminal.draw(|f| app.draw(f)).expect("draw");
                t.elapsed().as_secs_f64() * 1e6
            })
            .collect();
        let (p50, p90, p99, max, mean) = percentiles(times);
        frame_mean = f64::max(frame_mean, mean);
        println!("frame {w}x{h:<9} {p50:>9.1} {p90:>9.1} {p99:>9.1} {max:>9.1} {mean:>9.1}");
    }
    let route = app.lot.0.clone();
    let times: Vec<f64> = (0..20_000u32)
        .map(|k| {
            let a = common::status(&route, k % 100, 60.0 + f64::from(k) * 0.0005);
            let t = Instant::now();
            std::hint::black_box(app.update(a));
            t.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    let (p50, p90, p99, max, mean) = percentiles(times);
    println!("status update    {p50:>9.2} {p90:>9.2} {p99:>9.2} {max:>9.1} {mean:>9.2}");
    let share = (10.0 * frame_mean + 2000.0 * mean) / 1e6 * 100.0;
    println!(
        "\nat 10 frames/s (the larger screen) and 100 cars × 20 Hz: {share:.1} % of one core for drawing and state"
    );
}
