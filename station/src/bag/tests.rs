use std::io::Cursor as IoCursor;

use proptest::prelude::*;
use ros_glue::msg::std_msgs;
use rosrust::RosMsg as _;

use super::*;

/// A message as a bag holds it: its fields, no length prefix.
fn bytes(m: &impl rosrust::RosMsg) -> Vec<u8> {
    let mut b = Vec::new();
    m.encode(&mut b).expect("encodes");
    b
}

fn text(s: &str) -> Vec<u8> {
    bytes(&std_msgs::String { data: s.into() })
}

/// A bag of `n` messages alternating between two topics, closed every
/// `chunk` bytes; `finish` or left as a killed writer leaves it.
fn bag(n: u32, chunk: usize, finish: bool) -> Vec<u8> {
    let mut w = Writer::new(IoCursor::new(Vec::new()))
        .expect("starts")
        .with_chunk_bytes(chunk);
    let a = w.connect(Connection::of::<std_msgs::String>("/a", false));
    let b = w.connect(Connection::of::<std_msgs::Bool>("/light/b/state", true));
    for i in 0..n {
        let t = Time::from_secs_f64(100.0 + f64::from(i) * 0.05);
        if i % 2 == 0 {
            w.write(a, t, &text(&format!("message {i}")))
                .expect("writes");
        } else {
            let m = bytes(&std_msgs::Bool { data: i % 4 == 1 });
            w.write(b, t, &m).expect("writes");
        }
    }
    if finish {
        w.finish().expect("finishes").into_inner()
    } else {
        w.get_mut().get_ref().clone()
    }
}

#[test]
fn messages_come_back_in_order_with_their_topics_and_times() {
    let bytes = bag(200, 600, true);
    let b = read(&bytes).expect("reads");
    assert!(!b.cut_short);
    assert!(b.chunks > 5, "{} chunks", b.chunks);
    assert_eq!(b.messages.len(), 200);
    assert_eq!(b.connections.len(), 2);
    let a: Vec<_> = b.on("/a").collect();
    assert_eq!(a.len(), 100);
    let s = std_msgs::String::decode(&a[3].data[..]).expect("decodes");
    assert_eq!(s.data, "message 6");
    assert!((a[3].time.as_secs_f64() - 100.3).abs() < 1e-6);
    let light = b.connection("/light/b/state").expect("recorded");
    assert_eq!(light.msg_type, "std_msgs/Bool");
    assert!(light.latching);
    assert!(b.messages.windows(2).all(|w| w[0].time <= w[1].time));
}

#[test]
fn an_empty_bag_is_a_valid_bag() {
    let bytes = Writer::new(IoCursor::new(Vec::new()))
        .and_then(Writer::finish)
        .expect("writes")
        .into_inner();
    let b = read(&bytes).expect("reads");
    assert_eq!(b.messages.len(), 0);
    let crate_bag = rosbag_of(&bytes);
    assert_eq!(crate_bag.get_chunk_count(), 0);
}

/// The bag through the `rosbag` crate (it reads files, by mmap).
fn rosbag_of(bytes: &[u8]) -> rosbag::RosBag {
    let dir = std::env::temp_dir().join(format!("bag-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(format!("{}.bag", bytes.len()));
    std::fs::write(&path, bytes).expect("writes");
    rosbag::RosBag::new(&path).expect("the rosbag crate opens it")
}

/// Messages per connection id as the `rosbag` crate reads the chunks, and
/// the connections its index lists.
fn through_the_crate(bytes: &[u8]) -> (usize, Vec<String>) {
    use rosbag::{ChunkRecord, IndexRecord, MessageRecord};
    let b = rosbag_of(bytes);
    let mut n = 0;
    for r in b.chunk_records() {
        if let ChunkRecord::Chunk(c) = r.expect("a chunk record") {
            for m in c.messages() {
                if let MessageRecord::MessageData(_) = m.expect("a message record") {
                    n += 1;
                }
            }
        }
    }
    let mut topics = Vec::new();
    for r in b.index_records() {
        if let IndexRecord::Connection(c) = r.expect("an index record") {
            topics.push(c.topic.to_owned());
        }
    }
    (n, topics)
}

#[test]
fn the_rosbag_crate_reads_a_finished_bag() {
    let bytes = bag(120, 500, true);
    let (n, topics) = through_the_crate(&bytes);
    assert_eq!(n, 120);
    assert_eq!(topics, ["/a", "/light/b/state"]);
}

#[test]
fn a_killed_writer_leaves_a_bag_whole_up_to_its_last_chunk() {
    // Never finished: the open chunk is lost, the written ones are indexed.
    let bytes = bag(120, 500, false);
    let ours = read(&bytes).expect("reads");
    assert!(!ours.messages.is_empty() && ours.messages.len() < 120);
    let (n, _) = through_the_crate(&bytes);
    assert_eq!(n, ours.messages.len());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    /// Cut anywhere (a kill inside a chunk's write): every complete chunk
    /// still reads, and nothing panics.
    #[test]
    fn a_bag_cut_anywhere_reads_up_to_its_last_complete_chunk(cut in 0usize..20_000) {
        let whole = bag(160, 700, true);
        let full = read(&whole).expect("reads");
        let cut = cut.min(whole.len());
        match read(&whole[..cut]) {
            Ok(b) => {
                prop_assert!(b.messages.len() <= full.messages.len());
                prop_assert_eq!(&b.messages[..], &full.messages[..b.messages.len()]);
            }
            Err(e) => prop_assert!(cut < VERSION.len() + HEADER_LEN as usize, "{e} at {cut}"),
        }
    }

    /// Bytes that are not a bag give an error, never a panic.
    #[test]
    fn garbage_is_refused_not_a_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let mut b = VERSION.to_vec();
        b.extend_from_slice(&bytes);
        let _ = read(&b);
    }
}

#[test]
fn times_round_trip_and_clamp() {
    let t = Time::from_secs_f64(1_765_000_000.25);
    assert_eq!(t.sec, 1_765_000_000);
    assert_eq!(t.nsec, 250_000_000);
    assert_eq!(Time::from_secs_f64(-3.0), Time::default());
    assert_eq!(Time::from_secs_f64(f64::NAN), Time::default());
    assert_eq!(Time::from_secs_f64(1e30).sec, u32::MAX);
}
