//! A message's bytes checked against its type before they are decoded.
//! rosrust's decoder reserves room for an array or a string from the
//! length on the wire before reading it, so four bytes of a crafted bag or
//! of a rogue publisher (`0xffffffff` elements: 4 GB for a `uint8[]` such
//! as a SPaT's signature, 32 GB for a `float64[]`) abort a process whose
//! machine cannot reserve that much (a car's small computer, an RSU on a
//! Raspberry Pi). Every length
//! here is walked against the bytes that are really there, using the
//! type's own definition (ours, never the file's or the sender's).
//!
//! [`Checked`] puts the check in front of rosrust's own decoding: every
//! subscription and service of the nodes goes through it
//! ([`crate::node::subscribe`], [`crate::node::service`]); the station's
//! console link and its bag reader use [`decode`].

use std::marker::PhantomData;

use anyhow::{anyhow, Result};

/// A field's type.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Ty {
    /// A primitive of this many bytes.
    Fixed(usize),
    Str,
    /// A message: an index into [`Schema::msgs`].
    Msg(usize),
}

/// How many of a field there are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Count {
    One,
    /// `T[]`: a count on the wire.
    Var,
    /// `T[n]`.
    Fixed(usize),
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct Field {
    ty: Ty,
    count: Count,
}

/// A message type's layout, from its full definition (`gendeps --cat`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Schema {
    /// The main message first, then each `MSG:` section's.
    msgs: Vec<Vec<Field>>,
}

fn fixed(ty: &str) -> Option<usize> {
    Some(match ty {
        "bool" | "int8" | "uint8" | "byte" | "char" => 1,
        "int16" | "uint16" => 2,
        "int32" | "uint32" | "float32" => 4,
        "int64" | "uint64" | "float64" | "time" | "duration" => 8,
        _ => return None,
    })
}

/// Nesting deeper than this is a definition gone wrong.
const MAX_DEPTH: usize = 32;

impl Schema {
    /// Parse a full definition (short names of nested types resolve to the
    /// `MSG:` section of that name).
    pub fn parse(definition: &str) -> Result<Self> {
        // Sections: the main message, then "MSG: pkg/Type" ones.
        let mut sections: Vec<(String, Vec<&str>)> = vec![(String::new(), Vec::new())];
        for line in definition.lines() {
            let line = line.trim();
            if line.starts_with("====") {
                continue;
            }
            if let Some(name) = line.strip_prefix("MSG:") {
                sections.push((name.trim().to_owned(), Vec::new()));
                continue;
            }
            let line = line.split('#').next().unwrap_or("").trim();
            if !line.is_empty() {
                if let Some(s) = sections.last_mut() {
                    s.1.push(line);
                }
            }
        }
        let names: Vec<String> = sections.iter().map(|(n, _)| n.clone()).collect();
        let resolve = |ty: &str| -> Result<usize> {
            let ty = if ty == "Header" {
                "std_msgs/Header"
            } else {
                ty
            };
            names
                .iter()
                .position(|n| {
                    !n.is_empty()
                        && (n == ty || (!ty.contains('/') && n.rsplit('/').next() == Some(ty)))
                })
                .ok_or_else(|| anyhow!("type {ty} is not defined"))
        };
        let mut msgs = Vec::with_capacity(sections.len());
        for (_, lines) in &sections {
            let mut fields = Vec::new();
            for line in lines {
                let mut words = line.split_whitespace();
                let (Some(ty), Some(name)) = (words.next(), words.next()) else {
                    return Err(anyhow!("field line {line:?}"));
                };
                // A constant (`uint8 RED=0`) is not on the wire.
                if name.contains('=') || words.next().is_some_and(|w| w.starts_with('=')) {
                    continue;
                }
                let (base, count) = match ty.split_once('[') {
                    None => (ty, Count::One),
                    Some((b, rest)) => {
                        let n = rest.trim_end_matches(']');
                        let count = if n.is_empty() {
                            Count::Var
                        } else {
                            Count::Fixed(n.parse::<usize>().map_err(|_| anyhow!("array {ty}"))?)
                        };
                        (b, count)
                    }
                };
                let ty = match (fixed(base), base) {
                    (Some(n), _) => Ty::Fixed(n),
                    (None, "string") => Ty::Str,
                    (None, other) => Ty::Msg(resolve(other)?),
                };
                fields.push(Field { ty, count });
            }
            msgs.push(fields);
        }
        Ok(Self { msgs })
    }

    /// Whether `data` is exactly one message of this type.
    pub fn check(&self, data: &[u8]) -> Result<()> {
        let mut r = std::io::Cursor::new(data);
        self.read(&mut r)?;
        let end = r.position() as usize;
        if end == data.len() {
            Ok(())
        } else {
            Err(anyhow!("{} bytes left after the message", data.len() - end))
        }
    }

    /// One message of this type read from `r`: exactly its bytes, with
    /// room taken only for bytes that have arrived (a length on the wire
    /// reserves nothing). A stream that ends first is an error.
    pub fn read(&self, r: &mut impl std::io::Read) -> std::io::Result<Vec<u8>> {
        let mut out = Vec::new();
        self.read_msg(0, r, &mut out, 0)?;
        Ok(out)
    }

    fn read_msg(
        &self,
        msg: usize,
        r: &mut impl std::io::Read,
        out: &mut Vec<u8>,
        depth: usize,
    ) -> std::io::Result<()> {
        use std::io::Read as _;
        let bad = |what: String| std::io::Error::new(std::io::ErrorKind::InvalidData, what);
        if depth > MAX_DEPTH {
            return Err(bad(format!("nested deeper than {MAX_DEPTH}")));
        }
        let u32_of = |r: &mut dyn std::io::Read, out: &mut Vec<u8>| -> std::io::Result<usize> {
            let mut b = [0; 4];
            r.read_exact(&mut b)?;
            out.extend_from_slice(&b);
            Ok(u32::from_le_bytes(b) as usize)
        };
        let copy = |r: &mut dyn std::io::Read, n: usize, out: &mut Vec<u8>| {
            let got = r.take(n as u64).read_to_end(out)?;
            if got == n {
                Ok(())
            } else {
                Err(std::io::Error::new(
                    std::io::ErrorKind::UnexpectedEof,
                    format!("said {n} bytes, {got} came"),
                ))
            }
        };
        for f in &self.msgs[msg] {
            let count = match f.count {
                Count::One => 1,
                Count::Fixed(n) => n,
                Count::Var => u32_of(r, out)?,
            };
            match f.ty {
                Ty::Fixed(size) => {
                    let n = count
                        .checked_mul(size)
                        .ok_or_else(|| bad(format!("an array of {count}")))?;
                    copy(r, n, out)?;
                }
                Ty::Str => {
                    for _ in 0..count {
                        let len = u32_of(r, out)?;
                        copy(r, len, out)?;
                    }
                }
                // An element of a type with no fields takes no bytes: a
                // count of them costs nothing to read (and no loop of 4e9).
                Ty::Msg(m) if self.msgs[m].is_empty() => {}
                Ty::Msg(m) => {
                    for _ in 0..count {
                        self.read_msg(m, r, out, depth + 1)?;
                    }
                }
            }
        }
        Ok(())
    }
}

/// `T`'s layout, parsed once per type and thread.
fn schema_of<T: rosrust::Message>() -> Result<std::rc::Rc<Schema>> {
    thread_local! {
        static SCHEMAS: std::cell::RefCell<std::collections::HashMap<String, std::rc::Rc<Schema>>> =
            std::cell::RefCell::default();
    }
    SCHEMAS.with(|d| {
        let mut d = d.borrow_mut();
        Ok(match d.entry(T::msg_type()) {
            std::collections::hash_map::Entry::Occupied(e) => std::rc::Rc::clone(e.get()),
            std::collections::hash_map::Entry::Vacant(e) => {
                std::rc::Rc::clone(e.insert(std::rc::Rc::new(Schema::parse(&T::msg_definition())?)))
            }
        })
    })
}

/// `bytes` (one message as it travels, no length prefix) as a `T`, checked
/// first against `T`'s definition.
pub fn decode<T: rosrust::Message>(bytes: &[u8]) -> Result<T> {
    schema_of::<T>()?
        .check(bytes)
        .map_err(|e| anyhow!("not a {}: {e}", T::msg_type()))?;
    T::decode(bytes).map_err(|e| anyhow!("not a {}: {e}", T::msg_type()))
}

/// A `T` that rosrust hands over only once its bytes passed [`decode`]'s
/// check: the same type, md5sum and definition on the wire (publishers,
/// `rostopic info` and rospy see a `T`), and a message that fails the check
/// is dropped by rosrust as any undecodable one is.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Checked<T>(pub T);

impl<T: rosrust::Message> rosrust::Message for Checked<T> {
    fn msg_definition() -> String {
        T::msg_definition()
    }

    fn md5sum() -> String {
        T::md5sum()
    }

    fn msg_type() -> String {
        T::msg_type()
    }
}

impl<T: rosrust::Message> rosrust::RosMsg for Checked<T> {
    fn encode<W: std::io::Write>(&self, w: W) -> std::io::Result<()> {
        self.0.encode(w)
    }

    /// rosrust hands a subscription the message's bytes, but a service
    /// its connection's stream (the length already read and ignored): the
    /// message is read field by field as its type says, exactly its bytes,
    /// each length taken only as far as bytes arrive.
    fn decode<R: std::io::Read>(mut r: R) -> std::io::Result<Self> {
        let invalid = |e: anyhow::Error| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("not a {}: {e}", T::msg_type()),
            )
        };
        let bytes = schema_of::<T>().map_err(invalid)?.read(&mut r)?;
        T::decode(&bytes[..]).map(Checked)
    }
}

/// A service whose requests (for its server) and responses (for its
/// clients) arrive [`Checked`]: the same name, type and md5sum as `S` on
/// the wire.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CheckedService<S>(PhantomData<S>);

impl<S: rosrust::ServicePair> rosrust::Message for CheckedService<S> {
    fn msg_definition() -> String {
        S::msg_definition()
    }

    fn md5sum() -> String {
        S::md5sum()
    }

    fn msg_type() -> String {
        S::msg_type()
    }
}

impl<S: rosrust::ServicePair> rosrust::RosMsg for CheckedService<S> {
    fn encode<W: std::io::Write>(&self, _w: W) -> std::io::Result<()> {
        Ok(())
    }

    fn decode<R: std::io::Read>(_r: R) -> std::io::Result<Self> {
        Ok(Self(PhantomData))
    }
}

impl<S> rosrust::ServicePair for CheckedService<S>
where
    S: rosrust::ServicePair,
    S::Request: rosrust::Message,
    S::Response: rosrust::Message,
{
    type Request = Checked<S::Request>;
    type Response = Checked<S::Response>;
}

#[cfg(test)]
mod tests {
    use crate::msg::intersection_msgs::{
        AllStop, LightLink, SetPlan, SetPlanReq, SetPlanRes, SignalGroup, Spat, VehicleStatus,
    };
    use crate::msg::nav_msgs::Odometry;
    use crate::msg::sensor_msgs::NavSatFix;
    use crate::msg::std_msgs;

    use super::*;

    fn bytes(m: &impl rosrust::RosMsg) -> Vec<u8> {
        let mut b = Vec::new();
        m.encode(&mut b).unwrap();
        b
    }

    fn spat() -> Spat {
        Spat {
            intersection: "i".into(),
            groups: vec![
                SignalGroup {
                    name: "northbound".into(),
                    ..SignalGroup::default()
                };
                2
            ],
            signature: vec![7; 64],
            ..Spat::default()
        }
    }

    #[test]
    fn every_type_the_station_reads_checks_its_own_messages() {
        fn round<T: rosrust::Message + PartialEq + std::fmt::Debug>(m: &T) {
            assert_eq!(&decode::<T>(&bytes(m)).unwrap(), m);
        }
        round(&spat());
        round(&VehicleStatus {
            vehicle: "car1".into(),
            ..VehicleStatus::default()
        });
        round(&AllStop {
            set: true,
            operator: "instructor".into(),
            key_id: "0011223344556677".into(),
            auth_seq: 9,
            signature: vec![1; 64],
            ..AllStop::default()
        });
        round(&Odometry::default());
        round(&NavSatFix::default());
        round(&LightLink::default());
        round(&std_msgs::String { data: "x".into() });
        round(&std_msgs::Bool { data: true });
        round(&std_msgs::Time::default());
        round(&std_msgs::Int32 { data: 3 });
        round(&SetPlanReq {
            mode: "four-way".into(),
            green_s: 25.0,
            red_s: 5.0,
        });
        round(&SetPlanRes {
            ok: true,
            message: "at 12.5 s".into(),
            takes_effect_in_s: 12.5,
        });
    }

    #[test]
    fn checked_is_its_type_on_the_wire_and_refuses_a_crafted_length() {
        use rosrust::{Message as _, RosMsg as _};
        assert_eq!(Checked::<Spat>::md5sum(), Spat::md5sum());
        assert_eq!(Checked::<Spat>::msg_type(), Spat::msg_type());
        assert_eq!(Checked::<Spat>::msg_definition(), Spat::msg_definition());
        assert_eq!(CheckedService::<SetPlan>::md5sum(), SetPlan::md5sum());
        assert_eq!(CheckedService::<SetPlan>::msg_type(), SetPlan::msg_type());
        // As rosrust hands it over: the length prefix, then the fields.
        let framed = |b: &[u8]| {
            let mut f = (b.len() as u32).to_le_bytes().to_vec();
            f.extend_from_slice(b);
            f
        };
        let good = bytes(&spat());
        assert_eq!(
            Checked::<Spat>::decode_slice(&framed(&good)).unwrap().0,
            spat()
        );
        // The signature is the last field: say 4 GB of it (rosrust would
        // reserve them before reading).
        let mut evil = good[..good.len() - 64 - 4].to_vec();
        evil.extend_from_slice(&u32::MAX.to_le_bytes());
        evil.extend_from_slice(&[7; 64]);
        let e = Checked::<Spat>::decode_slice(&framed(&evil)).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::UnexpectedEof);
        assert!(
            e.to_string().contains("said 4294967295 bytes, 64 came"),
            "{e}"
        );
        // A service's request comes on its connection's stream: exactly
        // the request is read, not what follows it (nor to its end).
        let req = SetPlanReq {
            mode: "crosswalk".into(),
            green_s: 25.0,
            red_s: 25.0,
        };
        let mut stream = bytes(&req);
        let len = stream.len();
        stream.extend_from_slice(b"the next request");
        let mut r = std::io::Cursor::new(&stream);
        assert_eq!(Checked::<SetPlanReq>::decode(&mut r).unwrap().0, req);
        assert_eq!(r.position() as usize, len);
        let mut evil = bytes(&req);
        evil[..4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(Checked::<SetPlanReq>::decode(&evil[..]).is_err());
    }

    #[test]
    fn a_crafted_length_is_an_error_not_an_abort() {
        let good = bytes(&spat());
        // The groups' count sits after the header, the strings, the
        // phase count and the cycle: find it by its value (2).
        let at = good
            .windows(4)
            .position(|w| w == 2u32.to_le_bytes())
            .unwrap();
        for evil in [u32::MAX, 1 << 28, 3] {
            let mut b = good.clone();
            b[at..at + 4].copy_from_slice(&evil.to_le_bytes());
            assert!(decode::<Spat>(&b).is_err(), "{evil}");
        }
        let s = decode::<std_msgs::String>;
        assert!(s(&u32::MAX.to_le_bytes()).is_err());
        assert!(s(&[1, 0, 0]).is_err());
        // Trailing bytes are not a message either.
        let mut long = bytes(&std_msgs::String { data: "x".into() });
        long.push(0);
        assert!(s(&long).is_err());
        for cut in 0..good.len() {
            assert!(decode::<Spat>(&good[..cut]).is_err(), "cut at {cut}");
        }
    }
}
