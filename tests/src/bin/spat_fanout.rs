//! `spat_fanout`: a bench command. One `rsu` node (release build) on
//! loopback with N subscriber connections to `/spat` (real TCPROS
//! connections, opened the way any ROS subscriber opens them: master
//! lookup, `requestTopic`, connection header, framed messages), the
//! shortest light the safety floors allow (4 s green, 1 s red) so phases
//! change as often as they can. It measures, per connection, the
//! latency from each phase change (the new phase's SPaT stamp, which the
//! RSU sends at the boundary) to its receipt, and the RSU's CPU from
//! `/proc`. With `--rospy` a rospy subscriber measures beside ours.
//!
//! `cargo build --release --workspace && target/release/spat_fanout --connections 1000 --seconds 20`
//! (`--receiver-threads N` spreads the subscriptions over N receiving
//! threads, each with its own event loop).
//!
//! `--transport tcpros|v2x` measures one transport; without it, both, a
//! row each. `v2x` is the rsu's standard broadcast (`--v2x`, secured):
//! N sockets joined to its multicast group on loopback, each phase
//! change timed from the envelope's stamp (ns) to each socket's kernel
//! arrival stamp, and to this thread reading it.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use ros_glue::msg::intersection_msgs::Spat;
use rosrust::Message;

fn xmlrpc(uri: &str, method: &str, params: &str) -> std::io::Result<String> {
    let url = uri.trim_start_matches("http://");
    let (hostport, path) = url
        .split_once('/')
        .map_or((url, "/".to_owned()), |(h, p)| (h, format!("/{p}")));
    let body = format!("<?xml version=\"1.0\"?><methodCall><methodName>{method}</methodName><params>{params}</params></methodCall>");
    let mut s = TcpStream::connect(hostport)?;
    write!(
        s,
        "POST {path} HTTP/1.0\r\nHost: {hostport}\r\nContent-Type: text/xml\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    )?;
    let mut out = String::new();
    s.read_to_string(&mut out)?;
    Ok(out)
}

fn string_param(s: &str) -> String {
    format!("<param><value><string>{s}</string></value></param>")
}

/// Strings and ints of an XML-RPC answer, in order.
fn values(xml: &str) -> Vec<String> {
    let mut v = Vec::new();
    let mut rest = xml;
    while let Some((p, tag)) = ["<string>", "<i4>", "<int>"]
        .iter()
        .filter_map(|t| rest.find(t).map(|p| (p, *t)))
        .min()
    {
        let close = tag.replace('<', "</");
        let after = &rest[p + tag.len()..];
        let j = after.find(&close).unwrap_or(0);
        v.push(after[..j].to_owned());
        rest = &after[j..];
    }
    v
}

fn header(fields: &[(&str, &str)]) -> Vec<u8> {
    let mut body = Vec::new();
    for (k, v) in fields {
        let f = format!("{k}={v}");
        body.extend_from_slice(&u32::try_from(f.len()).unwrap_or(0).to_le_bytes());
        body.extend_from_slice(f.as_bytes());
    }
    let mut out = u32::try_from(body.len())
        .unwrap_or(0)
        .to_le_bytes()
        .to_vec();
    out.extend(body);
    out
}

fn now_s() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

fn percentile(v: &mut [f64], p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

fn cpu_ticks(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    let after = stat.rsplit_once(')').map_or("", |x| x.1);
    let f: Vec<&str> = after.split_whitespace().collect();
    // utime and stime are fields 14 and 15 (1-based), 12 and 13 after ')'.
    f.get(11).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0)
        + f.get(12).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0)
}

/// The RSU's `/spat` TCPROS endpoint (host, port), from the master at
/// `master_uri` and the RSU's `requestTopic`.
fn rsu_topic(master_uri: &str) -> (String, String) {
    // Find the RSU's API and its TCPROS port.
    let mut node_uri = None;
    for _ in 0..100 {
        if let Ok(ans) = xmlrpc(
            master_uri,
            "lookupNode",
            &(string_param("/fanout") + &string_param("/rsu")),
        ) {
            if let Some(u) = values(&ans).into_iter().find(|v| v.starts_with("http://")) {
                node_uri = Some(u);
                break;
            }
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let node_uri = node_uri.expect("the rsu registers with the master");
    let proto = "<param><value><array><data><value><array><data><value><string>TCPROS</string></value></data></array></value></data></array></value></param>";
    let ans = xmlrpc(
        &node_uri,
        "requestTopic",
        &(string_param("/fanout") + &string_param("/spat") + proto),
    )
    .expect("requestTopic");
    let vals = values(&ans);
    let i = vals
        .iter()
        .position(|v| v == "TCPROS")
        .expect("a TCPROS answer");
    let (host, tport) = (vals[i + 1].clone(), vals[i + 2].clone());
    (host, tport)
}

/// `n` subscriptions to the RSU's `/spat` at `host`:`tport`, shared out
/// over `threads` receiver threads, each listening until `stop_at`.
fn spawn_receivers(
    n: usize,
    threads: usize,
    (host, tport, md5): (&str, &str, &str),
    stop_at: Instant,
) -> Vec<std::thread::JoinHandle<Latencies>> {
    // All connections on one thread (an async runtime): the receivers do
    // not compete with the RSU for the two cores thread by thread, so the
    // figure is the RSU's fan-out and the kernel's, not our scheduler's.
    // Each receiver thread its own event loop (and epoll), a share of the
    // connections: one thread by default, `--receiver-threads` more.
    (0..threads)
        .map(|r| {
            let (host, tport, md5) = (host.to_owned(), tport.to_owned(), md5.to_owned());
            std::thread::spawn(move || -> Latencies {
                let Ok(rt) = tokio::runtime::Builder::new_current_thread()
                    .enable_all()
                    .build()
                else {
                    return Vec::new();
                };
                rt.block_on(async move {
                    let mut tasks: Vec<tokio::task::JoinHandle<Latencies>> = Vec::new();
                    for k in (r..n).step_by(threads) {
                        let (host, tport, md5) = (host.clone(), tport.clone(), md5.clone());
                        tasks.push(tokio::spawn(async move {
                            receive(k, &host, &tport, &md5, stop_at).await
                        }));
                    }
                    let mut all = Vec::new();
                    for t in tasks {
                        if let Ok(v) = t.await {
                            all.extend(v);
                        }
                    }
                    all
                })
            })
        })
        .collect()
}

/// The table: per transport, each way of timing the arrivals; rospy's
/// beside; the RSU's CPU.
fn print_table(rows: &[Row], rospy_out: Option<std::io::Result<std::process::Output>>) {
    println!("transport  timed by                receivers  phase changes received  p50 ms  p99 ms  max ms  RSU CPU");
    for row in rows {
        let count = row.latencies.len();
        for (name, mut l) in [
            (
                "arrival (kernel stamp)",
                row.latencies.iter().map(|x| x.0).collect::<Vec<f64>>(),
            ),
            (
                "read by this thread",
                row.latencies.iter().map(|x| x.1).collect(),
            ),
        ] {
            let (p50, p99, max) = (
                percentile(&mut l, 0.5),
                percentile(&mut l, 0.99),
                percentile(&mut l, 1.0),
            );
            println!(
                "{:<9}  {name:<22}  {:>9}  {count:>22}  {:>6.2}  {:>6.2}  {:>6.2}  {:>5.1} % over {:.0} s",
                row.transport,
                row.receivers,
                p50 * 1e3,
                p99 * 1e3,
                max * 1e3,
                row.cpu_pct,
                row.seconds
            );
        }
    }
    if let Some(Ok(out)) = rospy_out {
        let mut v: Vec<f64> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|x| x.parse().ok())
            .collect();
        let c = v.len();
        let (a, b, m) = (
            percentile(&mut v, 0.5),
            percentile(&mut v, 0.99),
            percentile(&mut v, 1.0),
        );
        println!(
            "tcpros     rospy (beside, read)    {:>9}  {c:>22}  {:>6.2}  {:>6.2}  {:>6.2}",
            1,
            a * 1e3,
            b * 1e3,
            m * 1e3
        );
    }
}

/// One transport's figures.
struct Row {
    transport: &'static str,
    receivers: usize,
    latencies: Latencies,
    cpu_pct: f64,
    seconds: f64,
}

fn rsu_command(master_uri: &str) -> Command {
    let dir = std::env::current_exe()
        .expect("exe")
        .parent()
        .expect("dir")
        .to_path_buf();
    let mut c = Command::new(dir.join("rsu"));
    c.args(["--green-s", "4", "--red-s", "1"])
        .env("ROS_MASTER_URI", master_uri)
        .env("ROS_IP", "127.0.0.1")
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    c
}

fn embedded_master() -> (String, impl Sized) {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map_or(11999, |a| a.port());
    let master = ros_glue::master::spawn(format!("127.0.0.1:{port}").parse().expect("address"))
        .expect("embedded master");
    (format!("http://127.0.0.1:{port}/"), master)
}

/// The RSU's CPU over `seconds` from now, % of a core.
fn cpu_over(pid: u32, seconds: f64) -> (f64, f64) {
    let (c0, t0) = (cpu_ticks(pid), Instant::now());
    std::thread::sleep(Duration::from_secs_f64(seconds));
    let (c1, t1) = (cpu_ticks(pid), t0.elapsed().as_secs_f64());
    let clk = 100.0; // USER_HZ on Linux
    (100.0 * (c1 - c0) / clk / t1, t1)
}

fn run_tcpros(
    n: usize,
    threads: usize,
    seconds: f64,
    rospy: bool,
) -> (Row, Option<std::io::Result<std::process::Output>>) {
    let (master_uri, _master) = embedded_master();
    let mut rsu = rsu_command(&master_uri)
        .spawn()
        .expect("rsu starts (build it: cargo build --release --workspace)");
    let (host, tport) = rsu_topic(&master_uri);
    let md5 = Spat::md5sum();
    let stop_at = Instant::now() + Duration::from_secs_f64(seconds + 2.0);
    let receivers = spawn_receivers(n, threads, (&host, &tport, &md5), stop_at);
    std::thread::sleep(Duration::from_secs(2));
    // rospy listens beside ours while the RSU's CPU is measured.
    let uri = master_uri.clone();
    let rospy_run = rospy.then(|| {
        std::thread::spawn(move || {
            Command::new("timeout")
                .arg(format!("{}", seconds as u64))
                .args(["/usr/bin/python3", "-c", ROSPY])
                .env("ROS_MASTER_URI", &uri)
                .env("ROS_IP", "127.0.0.1")
                .output()
        })
    });
    let (cpu_pct, t1) = cpu_over(rsu.id(), seconds);
    let rospy_out = rospy_run.map(|t| {
        t.join()
            .unwrap_or_else(|_| Err(std::io::Error::other("rospy")))
    });
    let latencies: Latencies = receivers
        .into_iter()
        .flat_map(|r| r.join().unwrap_or_default())
        .collect();
    let _ = rsu.kill();
    let _ = rsu.wait();
    let row = Row {
        transport: "tcpros",
        receivers: n,
        latencies,
        cpu_pct,
        seconds: t1,
    };
    (row, rospy_out)
}

/// What one broadcast receiver heard: (generation time, as Time64 and
/// as Unix seconds, kernel
/// arrival, read), and the datagram of each seq it saw first.
type Heard = (
    Vec<(u64, f64, f64, f64)>,
    std::collections::HashMap<u64, Vec<u8>>,
);

/// `n` members of `group`, on one thread, each noting every datagram's
/// generation time until `stop_at` (the cheap part: the message is decoded once
/// per seq afterwards).
fn broadcast_receivers(
    n: usize,
    group: std::net::SocketAddrV4,
    stop_at: Instant,
) -> std::thread::JoinHandle<Heard> {
    let sockets: Vec<std::net::UdpSocket> = (0..n)
        .map(|_| {
            let r = v2x::net::Receiver::join(group, std::net::Ipv4Addr::LOCALHOST)
                .expect("join the group");
            let s = r.socket().try_clone().expect("socket");
            s.set_nonblocking(true).expect("non-blocking");
            s
        })
        .collect();
    std::thread::spawn(move || -> Heard {
        let Ok(rt) = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
        else {
            return Heard::default();
        };
        rt.block_on(async move {
            let mut tasks = Vec::new();
            for (k, s) in sockets.into_iter().enumerate() {
                tasks.push(tokio::spawn(async move { hear(k == 0, s, stop_at).await }));
            }
            let mut all = Heard::default();
            for t in tasks {
                if let Ok((v, m)) = t.await {
                    all.0.extend(v);
                    all.1.extend(m);
                }
            }
            all
        })
    })
}

async fn hear(keep: bool, s: std::net::UdpSocket, stop_at: Instant) -> Heard {
    use std::os::fd::AsRawFd;
    let stamps = stamp_arrivals(&s);
    let Ok(s) = tokio::net::UdpSocket::from_std(s) else {
        return Heard::default();
    };
    let fd = s.as_raw_fd();
    let mut out = Heard::default();
    let mut buf = vec![0u8; 2048];
    while Instant::now() < stop_at {
        let Ok(Ok(())) = tokio::time::timeout(Duration::from_millis(500), s.readable()).await
        else {
            continue;
        };
        let Ok((n, arrived)) =
            s.try_io(tokio::io::Interest::READABLE, || recv_stamped(fd, &mut buf))
        else {
            continue;
        };
        let read_at = now_s();
        let Ok((_, Some(sec))) = v2x::wire::split(&buf[..n]) else {
            continue;
        };
        let (Some(seq), Some(stamp)) = (sec.generation_us, sec.generation_s()) else {
            continue;
        };
        out.0.push((
            seq,
            stamp,
            if stamps {
                arrived.unwrap_or(read_at)
            } else {
                read_at
            },
            read_at,
        ));
        if keep {
            out.1.insert(seq, buf[..n].to_vec());
        }
    }
    out
}

fn run_v2x(n: usize, seconds: f64) -> Row {
    let (master_uri, _master) = embedded_master();
    let keys = std::env::temp_dir().join(format!("spat-fanout-keys-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&keys);
    let lot = waypoints::builtin::campus_lot();
    let subject = v2x::security::Subject {
        station_id: 1,
        intersections: (1..=lot.intersections.len() as u16).collect(),
        psids: vec![v2x::security::PSID_SPATEM, v2x::security::PSID_MAPEM],
    };
    let now = now_s();
    rsu::auth::pki::make_root(&keys, "lot-root.fanout", now - 60.0, 24).expect("the lot's root");
    rsu::auth::pki::issue_ticket(&keys, &subject, now - 60.0, 2).expect("the RSU's ticket");
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .map_or(47_999, |a| a.port());
    let group = std::net::SocketAddrV4::new(std::net::Ipv4Addr::new(239, 23, 9, 9), port);
    let stop_at = Instant::now() + Duration::from_secs_f64(seconds + 2.0);
    let receivers = broadcast_receivers(n, group, stop_at);
    let mut rsu = rsu_command(&master_uri)
        .args([
            "--embedded-master",
            "--v2x",
            &group.to_string(),
            "--v2x-ticket",
        ])
        .arg(keys.join(rsu::auth::pki::TICKET_CERT))
        .spawn()
        .expect("rsu starts (build it: cargo build --release --workspace)");
    std::thread::sleep(Duration::from_secs(2));
    let (cpu_pct, t1) = cpu_over(rsu.id(), seconds);
    let (heard, first) = receivers.join().unwrap_or_default();
    let _ = rsu.kill();
    let _ = rsu.wait();
    let _ = std::fs::remove_dir_all(&keys);
    // The seqs whose SPATEM begins a phase: its revision differs from the
    // SPATEM before it.
    let mut seqs: Vec<&u64> = first.keys().collect();
    seqs.sort();
    let mut changes = std::collections::HashSet::new();
    let mut last = None;
    for seq in seqs {
        let Ok(r) = v2x::wire::open(&first[seq]) else {
            continue;
        };
        let v2x::Message::Spatem(m) = r.message else {
            continue;
        };
        let rev = m.spat.intersections.0.first().map(|i| i.revision.0);
        if last.is_some() && rev != last {
            changes.insert(*seq);
        }
        last = rev;
    }
    let latencies = heard
        .into_iter()
        .filter(|h| changes.contains(&h.0))
        .map(|(_, stamp, arrived, read)| (arrived - stamp, read - stamp))
        .collect();
    Row {
        transport: "v2x",
        receivers: n,
        latencies,
        cpu_pct,
        seconds: t1,
    }
}

fn main() {
    let n = system_tests::bench_arg("--connections", 1000.0) as usize;
    let seconds = system_tests::bench_arg("--seconds", 20.0);
    let rospy = std::env::args().any(|a| a == "--rospy");
    let threads = (system_tests::bench_arg("--receiver-threads", 1.0) as usize).clamp(1, 64);
    let args: Vec<String> = std::env::args().collect();
    let transport = args
        .iter()
        .position(|a| a == "--transport")
        .and_then(|i| args.get(i + 1))
        .map_or("both", String::as_str);
    let mut rows = Vec::new();
    let mut rospy_out = None;
    if matches!(transport, "tcpros" | "both") {
        let (row, py) = run_tcpros(n, threads, seconds, rospy);
        rows.push(row);
        rospy_out = py;
    }
    if matches!(transport, "v2x" | "both") {
        rows.push(run_v2x(n, seconds));
    }
    if rows.is_empty() {
        eprintln!("--transport {transport}: expected tcpros or v2x");
        std::process::exit(2);
    }
    print_table(&rows, rospy_out);
}

/// Latencies of one subscription: (kernel receipt, this thread's read), s.
type Latencies = Vec<(f64, f64)>;

/// Ask the kernel to stamp each arrival on `s` (`SO_TIMESTAMPNS`).
fn stamp_arrivals(s: &impl std::os::fd::AsFd) -> bool {
    nix::sys::socket::setsockopt(s, nix::sys::socket::sockopt::ReceiveTimestampns, &true).is_ok()
}

/// One `recvmsg` on `fd` into `buf`: the bytes read and the kernel's
/// arrival stamp of the data (s since the epoch), if it gave one.
fn recv_stamped(fd: std::os::fd::RawFd, buf: &mut [u8]) -> std::io::Result<(usize, Option<f64>)> {
    use nix::sys::socket::{recvmsg, ControlMessageOwned, MsgFlags, SockaddrStorage};
    let mut iov = [std::io::IoSliceMut::new(buf)];
    let mut space = nix::cmsg_space!(nix::sys::time::TimeSpec);
    let msg = recvmsg::<SockaddrStorage>(fd, &mut iov, Some(&mut space), MsgFlags::MSG_DONTWAIT)
        .map_err(std::io::Error::from)?;
    let stamp = msg.cmsgs().ok().and_then(|mut c| {
        c.find_map(|m| match m {
            ControlMessageOwned::ScmTimestampns(ts) => {
                Some(ts.tv_sec() as f64 + ts.tv_nsec() as f64 * 1e-9)
            }
            _ => None,
        })
    });
    Ok((msg.bytes, stamp))
}

/// One TCPROS subscription: handshake, then the latency of every phase
/// change it sees until `stop_at`: from the message's stamp to its arrival
/// in this socket (the kernel's stamp), and to this thread reading it.
async fn receive(k: usize, host: &str, port: &str, md5: &str, stop_at: Instant) -> Latencies {
    use std::os::fd::AsRawFd;
    use tokio::io::{AsyncWriteExt, Interest};
    let Ok(mut s) = tokio::net::TcpStream::connect(format!("{host}:{port}")).await else {
        return Vec::new();
    };
    let _ = s.set_nodelay(true);
    let fd = s.as_raw_fd();
    let kernel_stamps = stamp_arrivals(&s);
    let id = format!("/fanout_{k}");
    let h = header(&[
        ("callerid", &id),
        ("topic", "/spat"),
        ("md5sum", md5),
        ("type", "intersection_msgs/Spat"),
        ("tcp_nodelay", "1"),
    ]);
    if s.write_all(&h).await.is_err() {
        return Vec::new();
    }
    let mut first = true;
    let mut last_phase = None;
    let mut out = Vec::new();
    let mut pending: Vec<u8> = Vec::new();
    let mut chunk = vec![0u8; 64 * 1024];
    while Instant::now() < stop_at {
        let ready = tokio::time::timeout(Duration::from_millis(500), s.readable()).await;
        let Ok(Ok(())) = ready else { continue };
        let got = s.try_io(Interest::READABLE, || recv_stamped(fd, &mut chunk));
        let (n, arrived) = match got {
            Ok((0, _)) => break,
            Ok(x) => x,
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => continue,
            Err(_) => break,
        };
        let read_at = now_s();
        let arrived = if kernel_stamps {
            arrived.unwrap_or(read_at)
        } else {
            read_at
        };
        pending.extend_from_slice(&chunk[..n]);
        // Every whole frame now in hand.
        while pending.len() >= 4 {
            let len = u32::from_le_bytes([pending[0], pending[1], pending[2], pending[3]]) as usize;
            if pending.len() < 4 + len {
                break;
            }
            let frame: Vec<u8> = pending.drain(..4 + len).skip(4).collect();
            if first {
                first = false; // the connection header
                continue;
            }
            if let Some((stamp, phase)) = stamp_and_phase(&frame) {
                if last_phase.is_some_and(|l| l != phase) {
                    out.push((arrived - stamp, read_at - stamp));
                }
                last_phase = Some(phase);
            }
        }
    }
    out
}

/// A serialized Spat's header stamp (s) and `phase_count`.
fn stamp_and_phase(buf: &[u8]) -> Option<(f64, u64)> {
    let u32_at = |i: usize| {
        buf.get(i..i + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let (sec, nsec, flen) = (u32_at(4)?, u32_at(8)?, u32_at(12)? as usize);
    let p = 16 + flen;
    let q = p + 4 + u32_at(p)? as usize;
    let phase = u64::from_le_bytes(buf.get(q..q + 8)?.try_into().ok()?);
    Some((f64::from(sec) + f64::from(nsec) * 1e-9, phase))
}

/// A rospy subscriber on /spat printing each phase change's latency (s).
const ROSPY: &str = r#"
import sys, time, struct, rospy
from rospy.msg import AnyMsg
rospy.init_node("rospy_spat_latency", anonymous=True)
last = [None]
def cb(m):
    t = time.time()
    b = m._buff
    sec, nsec, flen = struct.unpack_from("<III", b, 4)
    p = 16 + flen
    (ilen,) = struct.unpack_from("<I", b, p)
    (phase,) = struct.unpack_from("<Q", b, p + 4 + ilen)
    if last[0] is not None and phase != last[0]:
        print(t - (sec + nsec * 1e-9), flush=True)
    last[0] = phase
rospy.Subscriber("/spat", AnyMsg, cb, tcp_nodelay=True)
rospy.spin()
"#;
