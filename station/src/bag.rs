//! ROS bag files, format 2.0 (<http://wiki.ros.org/Bags/Format/2.0>):
//! a writer and a reader, over `std::io` and bytes, no ROS needed.
//!
//! A bag is a version line, a header record padded to 4096 bytes, chunks
//! (each a record holding connection and message records, followed by one
//! index-data record per connection in it) and, at the end, the index: a
//! connection record per connection and a chunk-info record per chunk. The
//! header points at the index.
//!
//! [`Writer`] keeps the file whole at every chunk boundary: each chunk is
//! written with a fresh index after it and the header then points at that
//! index, so a bag whose writer was killed is readable by any reader
//! (`rosbag info`, the `rosbag` crate) up to its last complete chunk,
//! unless the kill fell inside the millisecond a chunk takes to write. For
//! that case [`read`] does not trust the header: it scans the chunks from
//! the start and stops at the first incomplete one.

use std::collections::BTreeMap;
use std::io::{self, Seek, SeekFrom, Write};

const VERSION: &[u8] = b"#ROSBAG V2.0\n";
/// The header record's size on disk, padding included (as `rosbag` writes it).
const HEADER_LEN: u64 = 4096;

const OP_MSG_DATA: u8 = 0x02;
const OP_BAG_HEADER: u8 = 0x03;
const OP_INDEX_DATA: u8 = 0x04;
const OP_CHUNK: u8 = 0x05;
const OP_CHUNK_INFO: u8 = 0x06;
const OP_CONNECTION: u8 = 0x07;

/// A chunk is written out when its messages reach this size (`rosbag
/// record`'s default is 768 KiB; smaller keeps what a kill loses small).
pub const CHUNK_BYTES: usize = 256 * 1024;

/// A ROS time: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
pub struct Time {
    pub sec: u32,
    pub nsec: u32,
}

impl Time {
    /// From seconds (negative or non-finite: zero; past 2106: the last second).
    #[must_use]
    pub fn from_secs_f64(s: f64) -> Self {
        if !(s.is_finite() && s > 0.0) {
            return Self::default();
        }
        let sec = s.floor().min(f64::from(u32::MAX));
        let nsec = ((s - sec) * 1e9).round().min(999_999_999.0);
        Self {
            sec: sec as u32,
            nsec: nsec as u32,
        }
    }

    #[must_use]
    pub fn as_secs_f64(self) -> f64 {
        f64::from(self.sec) + f64::from(self.nsec) * 1e-9
    }

    fn bytes(self) -> [u8; 8] {
        let mut b = [0; 8];
        b[..4].copy_from_slice(&self.sec.to_le_bytes());
        b[4..].copy_from_slice(&self.nsec.to_le_bytes());
        b
    }

    fn parse(b: &[u8]) -> Option<Self> {
        Some(Self {
            sec: u32::from_le_bytes(b.get(..4)?.try_into().ok()?),
            nsec: u32::from_le_bytes(b.get(4..8)?.try_into().ok()?),
        })
    }
}

/// A topic as it is recorded: its name and its message type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    pub topic: String,
    /// `package/Type`.
    pub msg_type: String,
    pub md5sum: String,
    /// The full definition, dependencies included (as `gendeps --cat`).
    pub definition: String,
    pub latching: bool,
}

impl Connection {
    /// The connection of a rosrust message type on `topic`.
    #[must_use]
    pub fn of<T: rosrust::Message>(topic: &str, latching: bool) -> Self {
        Self {
            topic: topic.to_owned(),
            msg_type: T::msg_type(),
            md5sum: T::md5sum(),
            definition: T::msg_definition(),
            latching,
        }
    }
}

/// A header's or a connection header's fields, as bytes.
fn fields(out: &mut Vec<u8>, fields: &[(&str, &[u8])]) {
    for (name, value) in fields {
        let len = (name.len() + 1 + value.len()) as u32;
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(name.as_bytes());
        out.push(b'=');
        out.extend_from_slice(value);
    }
}

/// A record: header fields, then data.
fn record(out: &mut Vec<u8>, header: &[(&str, &[u8])], data: &[u8]) {
    let mut h = Vec::new();
    fields(&mut h, header);
    out.extend_from_slice(&(h.len() as u32).to_le_bytes());
    out.extend_from_slice(&h);
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(data);
}

fn connection_record(out: &mut Vec<u8>, id: u32, c: &Connection) {
    let mut data = Vec::new();
    let mut f: Vec<(&str, &[u8])> = vec![
        ("topic", c.topic.as_bytes()),
        ("type", c.msg_type.as_bytes()),
        ("md5sum", c.md5sum.as_bytes()),
        ("message_definition", c.definition.as_bytes()),
        ("callerid", b"/station"),
    ];
    if c.latching {
        f.push(("latching", b"1"));
    }
    fields(&mut data, &f);
    record(
        out,
        &[
            ("op", &[OP_CONNECTION]),
            ("conn", &id.to_le_bytes()),
            ("topic", c.topic.as_bytes()),
        ],
        &data,
    );
}

#[derive(Debug, Clone)]
struct ChunkInfo {
    pos: u64,
    start: Time,
    end: Time,
    /// (connection, messages) in the chunk.
    counts: Vec<(u32, u32)>,
}

/// Writes a bag, keeping it readable at every chunk boundary.
#[derive(Debug)]
pub struct Writer<W: Write + Seek> {
    out: W,
    connections: Vec<Connection>,
    /// Connections whose record is already in a chunk.
    introduced: Vec<bool>,
    /// The chunk being filled: its records, and per connection the
    /// (time, offset) of each message.
    chunk: Vec<u8>,
    chunk_index: BTreeMap<u32, Vec<(Time, u32)>>,
    chunk_times: Option<(Time, Time)>,
    chunks: Vec<ChunkInfo>,
    /// Where the next chunk goes: the end of the chunk section.
    end_of_chunks: u64,
    messages: u64,
    chunk_bytes: usize,
}

impl<W: Write + Seek> Writer<W> {
    /// Start a bag in `out` (at its start): an empty bag, already valid.
    pub fn new(mut out: W) -> io::Result<Self> {
        out.seek(SeekFrom::Start(0))?;
        out.write_all(VERSION)?;
        let end_of_chunks = VERSION.len() as u64 + HEADER_LEN;
        let mut w = Self {
            out,
            connections: Vec::new(),
            introduced: Vec::new(),
            chunk: Vec::new(),
            chunk_index: BTreeMap::new(),
            chunk_times: None,
            chunks: Vec::new(),
            end_of_chunks,
            messages: 0,
            chunk_bytes: CHUNK_BYTES,
        };
        w.write_index()?;
        Ok(w)
    }

    /// Close chunks at `bytes` instead of [`CHUNK_BYTES`].
    #[must_use]
    pub fn with_chunk_bytes(mut self, bytes: usize) -> Self {
        self.chunk_bytes = bytes.max(1);
        self
    }

    /// Add a topic; returns its id for [`Writer::write`].
    pub fn connect(&mut self, c: Connection) -> u32 {
        self.connections.push(c);
        self.introduced.push(false);
        (self.connections.len() - 1) as u32
    }

    /// The connections so far.
    #[must_use]
    pub fn connections(&self) -> &[Connection] {
        &self.connections
    }

    /// Messages written so far (in complete chunks or the open one).
    #[must_use]
    pub fn messages(&self) -> u64 {
        self.messages
    }

    /// Record one message (its ROS serialisation) on connection `conn`.
    pub fn write(&mut self, conn: u32, time: Time, data: &[u8]) -> io::Result<()> {
        let i = conn as usize;
        if i >= self.connections.len() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("bag: no connection {conn}"),
            ));
        }
        if !self.introduced[i] {
            self.introduced[i] = true;
            let c = self.connections[i].clone();
            connection_record(&mut self.chunk, conn, &c);
        }
        let offset = self.chunk.len() as u32;
        record(
            &mut self.chunk,
            &[
                ("op", &[OP_MSG_DATA]),
                ("conn", &conn.to_le_bytes()),
                ("time", &time.bytes()),
            ],
            data,
        );
        self.chunk_index
            .entry(conn)
            .or_default()
            .push((time, offset));
        self.chunk_times = Some(match self.chunk_times {
            None => (time, time),
            Some((a, b)) => (a.min(time), b.max(time)),
        });
        self.messages += 1;
        if self.chunk.len() >= self.chunk_bytes {
            self.flush_chunk()?;
        }
        Ok(())
    }

    /// Write the open chunk (if it holds anything), the index after it,
    /// and the header that points there.
    pub fn flush_chunk(&mut self) -> io::Result<()> {
        let Some((start, end)) = self.chunk_times.take() else {
            return Ok(());
        };
        // The chunk record's header; its data (the chunk) is written as it
        // is, not copied.
        let mut head = Vec::with_capacity(128);
        record(
            &mut head,
            &[
                ("op", &[OP_CHUNK]),
                ("compression", b"none"),
                ("size", &(self.chunk.len() as u32).to_le_bytes()),
            ],
            &[],
        );
        head.truncate(head.len() - 4);
        head.extend_from_slice(&(self.chunk.len() as u32).to_le_bytes());
        let mut bytes = Vec::new();
        let mut counts = Vec::new();
        for (conn, entries) in &self.chunk_index {
            let mut data = Vec::with_capacity(entries.len() * 12);
            for (t, off) in entries {
                data.extend_from_slice(&t.bytes());
                data.extend_from_slice(&off.to_le_bytes());
            }
            record(
                &mut bytes,
                &[
                    ("op", &[OP_INDEX_DATA]),
                    ("ver", &1u32.to_le_bytes()),
                    ("conn", &conn.to_le_bytes()),
                    ("count", &(entries.len() as u32).to_le_bytes()),
                ],
                &data,
            );
            counts.push((*conn, entries.len() as u32));
        }
        self.out.seek(SeekFrom::Start(self.end_of_chunks))?;
        self.out.write_all(&head)?;
        self.out.write_all(&self.chunk)?;
        self.out.write_all(&bytes)?;
        self.chunks.push(ChunkInfo {
            pos: self.end_of_chunks,
            start,
            end,
            counts,
        });
        self.end_of_chunks += (head.len() + self.chunk.len() + bytes.len()) as u64;
        self.chunk.clear();
        self.chunk_index.clear();
        self.write_index()
    }

    /// The index at the end of the chunks, then the header pointing at it.
    fn write_index(&mut self) -> io::Result<()> {
        let mut bytes = Vec::new();
        // The connections with a message in a written chunk (a reader
        // looks each listed one up in the chunks).
        let mut written = vec![false; self.connections.len()];
        for (k, _) in self.chunks.iter().flat_map(|ch| &ch.counts) {
            written[*k as usize] = true;
        }
        let mut conn_count = 0u32;
        for (i, c) in self.connections.iter().enumerate() {
            if written[i] {
                connection_record(&mut bytes, i as u32, c);
                conn_count += 1;
            }
        }
        for ch in &self.chunks {
            let mut data = Vec::new();
            for (conn, n) in &ch.counts {
                data.extend_from_slice(&conn.to_le_bytes());
                data.extend_from_slice(&n.to_le_bytes());
            }
            record(
                &mut bytes,
                &[
                    ("op", &[OP_CHUNK_INFO]),
                    ("ver", &1u32.to_le_bytes()),
                    ("chunk_pos", &ch.pos.to_le_bytes()),
                    ("start_time", &ch.start.bytes()),
                    ("end_time", &ch.end.bytes()),
                    ("count", &(ch.counts.len() as u32).to_le_bytes()),
                ],
                &data,
            );
        }
        self.out.seek(SeekFrom::Start(self.end_of_chunks))?;
        self.out.write_all(&bytes)?;
        self.out.flush()?;
        let mut header = Vec::new();
        fields(
            &mut header,
            &[
                ("op", &[OP_BAG_HEADER]),
                ("index_pos", &self.end_of_chunks.to_le_bytes()),
                ("conn_count", &conn_count.to_le_bytes()),
                ("chunk_count", &(self.chunks.len() as u32).to_le_bytes()),
            ],
        );
        let pad = HEADER_LEN as usize - 8 - header.len();
        let mut rec = Vec::with_capacity(HEADER_LEN as usize);
        rec.extend_from_slice(&(header.len() as u32).to_le_bytes());
        rec.extend_from_slice(&header);
        rec.extend_from_slice(&(pad as u32).to_le_bytes());
        rec.resize(HEADER_LEN as usize, b' ');
        self.out.seek(SeekFrom::Start(VERSION.len() as u64))?;
        self.out.write_all(&rec)?;
        self.out.flush()
    }

    /// Write what is left and hand back the output.
    pub fn finish(mut self) -> io::Result<W> {
        self.flush_chunk()?;
        Ok(self.out)
    }

    /// The output, e.g. to sync a file to disk.
    pub fn get_mut(&mut self) -> &mut W {
        &mut self.out
    }
}

/// A message read from a bag.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Message {
    /// Index into [`Bag::connections`].
    pub connection: usize,
    pub time: Time,
    pub data: Vec<u8>,
}

/// What [`read`] found.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Bag {
    pub connections: Vec<Connection>,
    /// In file order.
    pub messages: Vec<Message>,
    pub chunks: usize,
    /// Set when the file ends inside a chunk (a writer killed mid-write):
    /// what follows the last complete chunk is not read.
    pub cut_short: bool,
}

impl Bag {
    /// The messages of one topic.
    pub fn on<'a>(&'a self, topic: &'a str) -> impl Iterator<Item = &'a Message> + 'a {
        self.messages
            .iter()
            .filter(move |m| self.connections[m.connection].topic == topic)
    }

    /// The connection of `topic`, if recorded.
    #[must_use]
    pub fn connection(&self, topic: &str) -> Option<&Connection> {
        self.connections.iter().find(|c| c.topic == topic)
    }
}

/// Why a bag could not be read.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum ReadError {
    #[error("not a ROS bag of format 2.0 (the file does not start with \"#ROSBAG V2.0\")")]
    NotABag,
    #[error("at byte {at}: {what}")]
    Malformed { at: usize, what: String },
    #[error("chunk at byte {at} is compressed with {0:?}; this reader takes uncompressed bags only (`rosbag decompress` makes one)", .compression)]
    Compressed { at: usize, compression: String },
}

struct Cursor<'a> {
    b: &'a [u8],
    pos: usize,
}

/// One record's header fields and its data.
struct Record<'a> {
    at: usize,
    fields: Vec<(&'a str, &'a [u8])>,
    data: &'a [u8],
}

impl<'a> Record<'a> {
    fn field(&self, name: &str) -> Option<&'a [u8]> {
        self.fields
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }

    fn op(&self) -> Option<u8> {
        self.field("op").and_then(|v| v.first().copied())
    }

    fn u32(&self, name: &str) -> Result<u32, ReadError> {
        self.field(name)
            .and_then(|v| v.try_into().ok())
            .map(u32::from_le_bytes)
            .ok_or_else(|| self.bad(format!("field {name} missing or not 4 bytes")))
    }

    fn bad(&self, what: String) -> ReadError {
        ReadError::Malformed { at: self.at, what }
    }
}

fn parse_fields(b: &[u8]) -> Option<Vec<(&str, &[u8])>> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let len = u32::from_le_bytes(b.get(i..i + 4)?.try_into().ok()?) as usize;
        let f = b.get(i + 4..(i + 4).checked_add(len)?)?;
        let eq = f.iter().position(|&c| c == b'=')?;
        out.push((std::str::from_utf8(&f[..eq]).ok()?, &f[eq + 1..]));
        i += 4 + len;
    }
    Some(out)
}

impl<'a> Cursor<'a> {
    fn at_end(&self) -> bool {
        self.pos >= self.b.len()
    }

    fn take_len(&mut self) -> Option<&'a [u8]> {
        let len = u32::from_le_bytes(self.b.get(self.pos..self.pos + 4)?.try_into().ok()?);
        let start = self.pos + 4;
        let end = start.checked_add(len as usize)?;
        let s = self.b.get(start..end)?;
        self.pos = end;
        Some(s)
    }

    /// The next record; `None` when the bytes end inside it.
    fn next(&mut self) -> Option<Result<Record<'a>, ReadError>> {
        let at = self.pos;
        let header = self.take_len()?;
        let data = self.take_len()?;
        Some(
            parse_fields(header)
                .map(|fields| Record { at, fields, data })
                .ok_or(ReadError::Malformed {
                    at,
                    what: "a record header's fields do not parse".into(),
                }),
        )
    }
}

fn parse_connection(r: &Record<'_>) -> Result<(u32, Connection), ReadError> {
    let id = r.u32("conn")?;
    let f = parse_fields(r.data).ok_or_else(|| r.bad("connection header does not parse".into()))?;
    let get = |n: &str| {
        f.iter()
            .find(|(k, _)| *k == n)
            .map(|(_, v)| String::from_utf8_lossy(v).into_owned())
    };
    let topic = get("topic")
        .or_else(|| {
            r.field("topic")
                .map(|v| String::from_utf8_lossy(v).into_owned())
        })
        .ok_or_else(|| r.bad("connection without a topic".into()))?;
    Ok((
        id,
        Connection {
            topic,
            msg_type: get("type").ok_or_else(|| r.bad("connection without a type".into()))?,
            md5sum: get("md5sum").unwrap_or_default(),
            definition: get("message_definition").unwrap_or_default(),
            latching: get("latching").is_some_and(|l| l == "1"),
        },
    ))
}

/// The bag header record, first after the version line.
fn bag_header(c: &mut Cursor<'_>) -> Result<(), ReadError> {
    match c.next() {
        Some(Ok(r)) if r.op() == Some(OP_BAG_HEADER) => Ok(()),
        Some(Err(e)) => Err(e),
        _ => Err(ReadError::Malformed {
            at: VERSION.len(),
            what: "no bag header record".into(),
        }),
    }
}

/// Read a bag from its bytes, scanning its chunks in order (the index is
/// not needed, so a bag cut short reads up to its last complete chunk).
pub fn read(bytes: &[u8]) -> Result<Bag, ReadError> {
    if !bytes.starts_with(VERSION) {
        return Err(ReadError::NotABag);
    }
    let mut c = Cursor {
        b: bytes,
        pos: VERSION.len(),
    };
    let mut bag = Bag::default();
    let mut ids: BTreeMap<u32, usize> = BTreeMap::new();
    bag_header(&mut c)?;
    while !c.at_end() {
        let Some(r) = c.next() else {
            bag.cut_short = true;
            break;
        };
        let r = r?;
        match r.op() {
            Some(OP_CHUNK) => {
                let compression = r.field("compression").unwrap_or(b"none");
                if compression != b"none" {
                    return Err(ReadError::Compressed {
                        at: r.at,
                        compression: String::from_utf8_lossy(compression).into_owned(),
                    });
                }
                let mut inner = Cursor { b: r.data, pos: 0 };
                let mut pending = Vec::new();
                while !inner.at_end() {
                    let Some(m) = inner.next() else {
                        return Err(r.bad("a chunk's records overrun it".into()));
                    };
                    let m = m?;
                    match m.op() {
                        Some(OP_CONNECTION) => {
                            let (id, conn) = parse_connection(&m)?;
                            if let std::collections::btree_map::Entry::Vacant(e) = ids.entry(id) {
                                e.insert(bag.connections.len());
                                bag.connections.push(conn);
                            }
                        }
                        Some(OP_MSG_DATA) => {
                            let id = m.u32("conn")?;
                            let Some(&connection) = ids.get(&id) else {
                                return Err(r.bad(format!(
                                    "a message on connection {id}, which no record introduces"
                                )));
                            };
                            let time = m
                                .field("time")
                                .and_then(Time::parse)
                                .ok_or_else(|| m.bad("message without a time".into()))?;
                            pending.push(Message {
                                connection,
                                time,
                                data: m.data.to_vec(),
                            });
                        }
                        _ => {}
                    }
                }
                bag.messages.append(&mut pending);
                bag.chunks += 1;
            }
            Some(OP_INDEX_DATA) => {}
            // The index: the chunks are all read.
            Some(OP_CONNECTION | OP_CHUNK_INFO) => break,
            other => return Err(r.bad(format!("unexpected record op {other:?}"))),
        }
    }
    Ok(bag)
}

#[cfg(test)]
mod tests;
