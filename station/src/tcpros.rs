//! Listening to many topics cheaply: TCPROS subscriptions served by one
//! thread (a tokio event loop) instead of rosrust's threads per
//! connection and per subscriber. The console and its bag take every
//! car's status, odometry and GPS: with 100 cars at 20 Hz that is 6,000
//! messages a second, and rosrust's hand-offs between threads (a futex
//! wake-up at each) cost the console about 40 % of a core on this
//! machine; here a message costs one read from a buffered socket.
//!
//! The node is rosrust's (it has joined ROS): this registers it as a
//! subscriber of each topic with the master (so `rostopic info` lists it),
//! which answers with the topic's publishers; it asks each for a TCPROS
//! connection (`requestTopic`) and connects with the topic's type and
//! md5sum. A topic is looked at again every second while it has no
//! connection (5 times a second in the first 10 s, while a session's
//! nodes come up), every 10 s once it has. A connection that ends, or stays quiet
//! for [`QUIET`] after a first message (a Wi-Fi drop leaves it open and
//! silent), is dropped and made again at the next look.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};
use ros_glue::service::header;
use tokio::io::{AsyncReadExt, AsyncWriteExt, BufReader};

/// How often the publishers are looked up.
pub const LOOK_EVERY: Duration = Duration::from_secs(1);
/// ... and in the first seconds, while a session's nodes come up (a
/// recording that connects late misses its cars' start).
const LOOK_FIRST_EVERY: Duration = Duration::from_millis(200);
const FIRST: Duration = Duration::from_secs(10);
/// A connection quiet this long after a first message is made again.
pub const QUIET: Duration = Duration::from_secs(3);
/// A frame longer than this is a broken stream, not a message.
const MAX_FRAME: u32 = 64 * 1024 * 1024;

/// A topic to listen to, with its type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Topic {
    pub name: String,
    pub msg_type: String,
    pub md5sum: String,
    pub definition: String,
}

impl Topic {
    #[must_use]
    pub fn of<T: rosrust::Message>(name: &str) -> Self {
        Self {
            name: name.to_owned(),
            msg_type: T::msg_type(),
            md5sum: T::md5sum(),
            definition: T::msg_definition(),
        }
    }
}

/// Called with a topic's index and a message's bytes (its fields, no
/// length prefix), on the listener's thread.
pub type Handler = Box<dyn FnMut(usize, &[u8]) + Send>;

/// Listens until dropped.
pub struct Listener {
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl std::fmt::Debug for Listener {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("tcpros::Listener")
    }
}

impl Drop for Listener {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn master() -> Result<ros_glue::xml_rpc::Url> {
    let uri = ros_glue::master::master_uri();
    uri.parse()
        .map_err(|e| anyhow!("ROS_MASTER_URI {uri:?}: {e:?}"))
}

/// `registerSubscriber`: the node is listed as the topic's subscriber, and
/// the master answers with the topic's publishers (their APIs).
fn register(topic: &Topic) -> Result<Vec<String>> {
    let (me, api) = (rosrust::name(), rosrust::uri());
    let answer: Result<std::result::Result<(i32, String, Vec<String>), _>, _> =
        ros_glue::xml_rpc::call(
            &master()?,
            "registerSubscriber",
            (&me, &topic.name, &topic.msg_type, &api),
        );
    let (_, _, publishers) = answer
        .map_err(|e| anyhow!("registering as a subscriber of {}: {e:?}", topic.name))?
        .map_err(|f| anyhow!("registering as a subscriber of {}: {f:?}", topic.name))?;
    Ok(publishers)
}

fn unregister(topics: &[Topic]) {
    let Ok(m) = master() else { return };
    let (me, api) = (rosrust::name(), rosrust::uri());
    for t in topics {
        let _: Result<std::result::Result<(i32, String, i32), _>, _> =
            ros_glue::xml_rpc::call(&m, "unregisterSubscriber", (&me, &t.name, &api));
    }
}

/// A publisher's TCPROS address for `topic` (`requestTopic` to its API).
fn tcpros_address(publisher: &str, topic: &str) -> Result<String> {
    let me = rosrust::name();
    let api: ros_glue::xml_rpc::Url = publisher
        .parse()
        .map_err(|e| anyhow!("publisher API {publisher:?}: {e:?}"))?;
    let (_, _, (_proto, host, port)): (i32, String, (String, String, i32)) =
        ros_glue::xml_rpc::call(&api, "requestTopic", (&me, topic, [["TCPROS"]]))
            .map_err(|e| anyhow!("requestTopic {topic} of {publisher}: {e:?}"))?
            .map_err(|f| anyhow!("requestTopic {topic} of {publisher}: {f:?}"))?;
    Ok(format!("{host}:{port}"))
}

/// The `error=` field of a publisher's answer header, if it sent one (and
/// the header is whole).
fn header_error(h: &[u8]) -> Option<String> {
    ros_glue::service::parse_header(h)
        .ok()
        .and_then(|mut f| f.remove("error"))
}

/// One publisher's connection: frames to `handler` until it ends.
async fn connection(
    addr: String,
    topic: Topic,
    index: usize,
    handler: Arc<Mutex<Handler>>,
    last: Arc<AtomicU64>,
    start: Instant,
) -> Result<()> {
    let stream = tokio::net::TcpStream::connect(&addr)
        .await
        .with_context(|| format!("connecting to {addr} for {}", topic.name))?;
    stream.set_nodelay(true).ok();
    let mut stream = BufReader::with_capacity(64 * 1024, stream);
    let me = rosrust::name();
    let h = header(&[
        ("callerid", &me),
        ("topic", &topic.name),
        ("type", &topic.msg_type),
        ("md5sum", &topic.md5sum),
        ("message_definition", &topic.definition),
        ("tcp_nodelay", "1"),
    ]);
    stream.get_mut().write_all(&h).await?;
    let len = stream.read_u32_le().await?;
    if len > MAX_FRAME {
        return Err(anyhow!("{}: a header of {len} bytes", topic.name));
    }
    let mut buf = vec![0; len as usize];
    stream.read_exact(&mut buf).await?;
    if let Some(e) = header_error(&buf) {
        return Err(anyhow!("{} refused {}: {e}", addr, topic.name));
    }
    loop {
        let len = stream.read_u32_le().await?;
        if len > MAX_FRAME {
            return Err(anyhow!("{}: a frame of {len} bytes", topic.name));
        }
        buf.resize(len as usize, 0);
        stream.read_exact(&mut buf).await?;
        last.store(start.elapsed().as_millis() as u64 + 1, Ordering::Relaxed);
        if let Ok(mut h) = handler.lock() {
            h(index, &buf);
        }
    }
}

struct Live {
    task: tokio::task::JoinHandle<()>,
    /// Milliseconds since the listener's start of the last message, 0 if none.
    last: Arc<AtomicU64>,
}

/// Listen to `topics` (the node has joined ROS); `handler` gets every
/// message.
pub fn listen(topics: Vec<Topic>, handler: Handler) -> Result<Listener> {
    // The first registration now, so that a wrong master is an error here.
    if let Some(t) = topics.first() {
        register(t)?;
    }
    let stop = Arc::new(AtomicBool::new(false));
    let s = Arc::clone(&stop);
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("starting the listener's runtime")?;
    let thread = std::thread::Builder::new()
        .name("tcpros".into())
        .spawn(move || {
            rt.block_on(look_loop(&topics, handler, &s));
            unregister(&topics);
        })
        .context("starting the listener")?;
    Ok(Listener {
        stop,
        thread: Some(thread),
    })
}

/// How often a topic that has its publishers connected is looked at
/// again (for a publisher that joined); one without waits [`LOOK_EVERY`].
const LOOK_CONNECTED_EVERY: Duration = Duration::from_secs(10);

async fn look_loop(topics: &[Topic], handler: Handler, stop: &AtomicBool) {
    let handler = Arc::new(Mutex::new(handler));
    let start = Instant::now();
    // (topic, publisher API) -> its connection.
    let mut live: HashMap<(usize, String), Live> = HashMap::new();
    let mut due = vec![Instant::now(); topics.len()];
    while !stop.load(Ordering::Relaxed) {
        let now_ms = start.elapsed().as_millis() as u64;
        live.retain(|_, l| {
            let seen = l.last.load(Ordering::Relaxed);
            let quiet = seen > 0 && now_ms.saturating_sub(seen) > QUIET.as_millis() as u64;
            if quiet {
                l.task.abort();
            }
            !l.task.is_finished() && !quiet
        });
        let mut connected = vec![false; topics.len()];
        for (t, _) in live.keys() {
            connected[*t] = true;
        }
        let now = Instant::now();
        for (i, topic) in topics.iter().enumerate() {
            if now < due[i] {
                continue;
            }
            let connected = connected[i];
            due[i] = now
                + match (connected, start.elapsed() < FIRST) {
                    (true, _) => LOOK_CONNECTED_EVERY,
                    (false, true) => LOOK_FIRST_EVERY,
                    (false, false) => LOOK_EVERY,
                };
            let t = topic.clone();
            let Ok(Ok(publishers)) = tokio::task::spawn_blocking(move || register(&t)).await else {
                continue;
            };
            for publisher in publishers {
                if live.contains_key(&(i, publisher.clone())) {
                    continue;
                }
                let (p, t) = (publisher.clone(), topic.name.clone());
                let Ok(Ok(addr)) =
                    tokio::task::spawn_blocking(move || tcpros_address(&p, &t)).await
                else {
                    continue;
                };
                let last = Arc::new(AtomicU64::new(0));
                let (h, l, topic) = (Arc::clone(&handler), Arc::clone(&last), topic.clone());
                // Its end (an error, the publisher gone) is seen here, and
                // the topic is looked at again within a second.
                let task = tokio::spawn(async move {
                    let _ = connection(addr, topic, i, h, l, start).await;
                });
                live.insert((i, publisher), Live { task, last });
            }
        }
        // A topic whose connection ended is looked at soon.
        let mut connected = vec![false; topics.len()];
        for (t, _) in live.keys() {
            connected[*t] = true;
        }
        for (d, c) in due.iter_mut().zip(connected) {
            if !c {
                *d = (*d).min(Instant::now() + LOOK_EVERY);
            }
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    for (_, l) in live {
        l.task.abort();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_are_length_prefixed_fields_and_errors_are_found() {
        let h = header(&[("topic", "/a"), ("error", "wrong md5")]);
        assert_eq!(&h[..4], &((h.len() - 4) as u32).to_le_bytes());
        assert_eq!(header_error(&h[4..]).as_deref(), Some("wrong md5"));
        assert_eq!(header_error(&header(&[("topic", "/a")])[4..]), None);
        // Truncated: no panic.
        assert_eq!(header_error(&h[4..9]), None);
    }
}
