//! `light_latency`: a bench command. The RSU's rosserial host
//! (`rsu::rosserial::Host`, as the rsu node runs it) on one end of a pty
//! pair, `station light emulate --plain` on the other, as a class without
//! hardware runs them. It changes the light every 100–200 ms and measures
//! each change from the host's write to the emulator's printed heads
//! (target: p99 under 20 ms).
//!
//! `cargo build --release -p station -p system-tests && target/release/light_latency --changes 300`

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

use rsu::rosserial::Host;
use serialport::SerialPort;

/// The heads' line the emulator printed, and when it was read.
fn lines(out: impl Read + Send + 'static) -> Receiver<(Instant, String)> {
    let (tx, rx) = channel();
    std::thread::spawn(move || {
        for l in BufReader::new(out).lines().map_while(Result::ok) {
            if tx.send((Instant::now(), l)).is_err() {
                return;
            }
        }
    });
    rx
}

fn pump(host: &mut Host, port: &mut dyn SerialPort, start: Instant) {
    let mut buf = [0u8; 512];
    if let Ok(n) = port.read(&mut buf) {
        let now = start.elapsed();
        host.receive(&buf[..n], now, now);
    }
    host.tick(start.elapsed());
    let out = host.take_output();
    if !out.is_empty() {
        let _ = port.write_all(&out);
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() as f64 - 1.0) * p).round() as usize]
}

/// The table of the changes' latencies, ms.
fn report(ms: &mut [f64]) {
    ms.sort_by(f64::total_cmp);
    println!(
        "light state change → emulator heads over a pty, {} changes",
        ms.len()
    );
    println!(
        "{:>8} {:>8} {:>8} {:>8} {:>8}",
        "p50 ms", "p90 ms", "p99 ms", "max ms", "target"
    );
    println!(
        "{:>8.2} {:>8.2} {:>8.2} {:>8.2} {:>8}",
        percentile(ms, 0.5),
        percentile(ms, 0.9),
        percentile(ms, 0.99),
        ms[ms.len() - 1],
        "p99<20"
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let changes = system_tests::bench_arg("--changes", 300.0) as usize;
    let station = std::env::current_exe()?.with_file_name("station");
    let (opened, slave) = serialport::TTYPort::pair()?;
    let path = slave.name().ok_or("the pty has no name")?;
    // A close-on-exec descriptor: the emulator must not hold our end.
    let mut port = opened.try_clone_native()?;
    drop((opened, slave));
    port.set_timeout(Duration::from_millis(2))?;
    let mut child = Command::new(&station)
        .args([
            "light",
            "emulate",
            "--plain",
            "--groups",
            "northbound,eastbound",
        ])
        .args(["--serial", &path, "--for-s", "600"])
        .stdout(Stdio::piped())
        .spawn()
        .map_err(|e| {
            format!(
                "{}: {e} (build it: cargo build --release -p station)",
                station.display()
            )
        })?;
    let seen = lines(child.stdout.take().ok_or("no stdout")?);
    let groups = ["northbound".to_owned(), "eastbound".to_owned()];
    let mut host = Host::new(&groups);
    let start = Instant::now();
    host.connected(start.elapsed());
    let mut green = true;
    host.set_lights([("northbound", green), ("eastbound", !green)]);
    let want = |g: bool| {
        if g {
            "northbound=green eastbound=red"
        } else {
            "northbound=red eastbound=green"
        }
    };
    // Linked: the first state shown.
    while !seen.try_iter().any(|(_, l)| l.ends_with(want(green))) {
        pump(&mut host, &mut port, start);
        if start.elapsed() > Duration::from_secs(10) {
            return Err("the emulator never showed the light".into());
        }
    }
    let mut ms = Vec::with_capacity(changes);
    let mut x = 0x2545_f491_u64;
    for _ in 0..changes {
        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let pause = Instant::now() + Duration::from_millis(100 + (x >> 33) % 100);
        while Instant::now() < pause {
            pump(&mut host, &mut port, start);
        }
        green = !green;
        let sent = Instant::now();
        host.set_lights([("northbound", green), ("eastbound", !green)]);
        port.write_all(&host.take_output())?;
        loop {
            pump(&mut host, &mut port, start);
            if let Some((at, _)) = seen.try_iter().find(|(_, l)| l.ends_with(want(green))) {
                ms.push((at - sent).as_secs_f64() * 1e3);
                break;
            }
            if sent.elapsed() > Duration::from_secs(2) {
                return Err("a change never reached the heads".into());
            }
        }
    }
    let _ = child.kill();
    report(&mut ms);
    Ok(())
}
