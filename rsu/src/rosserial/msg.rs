//! The few ROS messages the light board exchanges, in ROS serialisation
//! (little-endian; a string is a `u32` length and its bytes).

/// Reserved topic ids (`rosserial_msgs/TopicInfo`).
pub mod id {
    /// Host → device: the topic request; device → host: a publisher's `TopicInfo`.
    pub const PUBLISHER: u16 = 0;
    /// Device → host: a subscriber's `TopicInfo`.
    pub const SUBSCRIBER: u16 = 1;
    pub const SERVICE_SERVER: u16 = 2;
    pub const SERVICE_CLIENT: u16 = 4;
    pub const PARAMETER_REQUEST: u16 = 6;
    /// Device → host: `rosserial_msgs/Log`.
    pub const LOG: u16 = 7;
    /// Both ways: time synchronisation (`std_msgs/Time`).
    pub const TIME: u16 = 10;
    /// Either side is going away.
    pub const TX_STOP: u16 = 11;
    /// The first id a device may give its own topics.
    pub const FIRST_USER: u16 = 100;
}

/// MD5 sums of the message definitions (as `rosmsg md5` prints them).
pub mod md5 {
    pub const BOOL: &str = "8b94c1b53db61fb6aed406028ad6332a";
    pub const TIME: &str = "cd7166c74c552c311fbcc2fe5a7bc289";
    pub const LOG: &str = "11abd731c25933261cd6183bd12d6295";
    pub const TOPIC_INFO: &str = "0ad51f88fc44892f8c10684077646005";
}

/// A payload that is not the message it should be.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MsgError {
    #[error("{what}: payload ends after {have} bytes, {need} needed")]
    Short {
        what: &'static str,
        have: usize,
        need: usize,
    },
    #[error("{what}: a string is not UTF-8")]
    NotUtf8 { what: &'static str },
}

/// Reads ROS-serialised fields from a payload, failing (never panicking)
/// when it is short.
struct Reader<'a> {
    what: &'static str,
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn new(what: &'static str, bytes: &'a [u8]) -> Self {
        Self { what, bytes, at: 0 }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], MsgError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(MsgError::Short {
                what: self.what,
                have: self.bytes.len(),
                need: self.at.saturating_add(n),
            });
        };
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], MsgError> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    fn u8(&mut self) -> Result<u8, MsgError> {
        Ok(self.array::<1>()?[0])
    }

    fn u16(&mut self) -> Result<u16, MsgError> {
        Ok(u16::from_le_bytes(self.array()?))
    }

    fn u32(&mut self) -> Result<u32, MsgError> {
        Ok(u32::from_le_bytes(self.array()?))
    }

    fn i32(&mut self) -> Result<i32, MsgError> {
        Ok(i32::from_le_bytes(self.array()?))
    }

    fn string(&mut self) -> Result<String, MsgError> {
        let n = self.u32()? as usize;
        let bytes = self.take(n)?;
        String::from_utf8(bytes.to_vec()).map_err(|_| MsgError::NotUtf8 { what: self.what })
    }
}

fn put_string(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(&(s.len() as u32).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

/// `rosserial_msgs/TopicInfo`: what a device publishes or subscribes to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    pub topic_id: u16,
    pub topic_name: String,
    pub message_type: String,
    pub md5sum: String,
    pub buffer_size: i32,
}

impl TopicInfo {
    #[must_use]
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(64);
        out.extend_from_slice(&self.topic_id.to_le_bytes());
        put_string(&mut out, &self.topic_name);
        put_string(&mut out, &self.message_type);
        put_string(&mut out, &self.md5sum);
        out.extend_from_slice(&self.buffer_size.to_le_bytes());
        out
    }

    pub fn decode(bytes: &[u8]) -> Result<Self, MsgError> {
        let mut r = Reader::new("rosserial_msgs/TopicInfo", bytes);
        Ok(Self {
            topic_id: r.u16()?,
            topic_name: r.string()?,
            message_type: r.string()?,
            md5sum: r.string()?,
            buffer_size: r.i32()?,
        })
    }
}

/// `rosserial_msgs/Log`: a line the device logs (`nh.loginfo(...)`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Log {
    /// 0 debug, 1 info, 2 warn, 3 error, 4 fatal.
    pub level: u8,
    pub msg: String,
}

impl Log {
    #[must_use]
    pub fn encode(&self) -> Vec<u8> {
        let mut out = vec![self.level];
        put_string(&mut out, &self.msg);
        out
    }

    pub fn decode(bytes: &[u8]) -> Result<Self, MsgError> {
        let mut r = Reader::new("rosserial_msgs/Log", bytes);
        Ok(Self {
            level: r.u8()?,
            msg: r.string()?,
        })
    }

    /// The level's name, as rosout prints it.
    #[must_use]
    pub fn level_name(&self) -> &'static str {
        match self.level {
            0 => "debug",
            1 => "info",
            2 => "warn",
            3 => "error",
            4 => "fatal",
            _ => "log",
        }
    }
}

/// `std_msgs/Time` (seconds and nanoseconds).
#[must_use]
pub fn encode_time(secs: u32, nsecs: u32) -> Vec<u8> {
    let mut out = secs.to_le_bytes().to_vec();
    out.extend_from_slice(&nsecs.to_le_bytes());
    out
}

pub fn decode_time(bytes: &[u8]) -> Result<(u32, u32), MsgError> {
    let mut r = Reader::new("std_msgs/Time", bytes);
    Ok((r.u32()?, r.u32()?))
}

/// `std_msgs/Bool`.
#[must_use]
pub fn encode_bool(b: bool) -> Vec<u8> {
    vec![u8::from(b)]
}

pub fn decode_bool(bytes: &[u8]) -> Result<bool, MsgError> {
    Ok(Reader::new("std_msgs/Bool", bytes).u8()? != 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn topic_info_round_trips_and_a_short_one_is_an_error() {
        let t = TopicInfo {
            topic_id: 100,
            topic_name: "/light/northbound/state".into(),
            message_type: "std_msgs/Bool".into(),
            md5sum: md5::BOOL.into(),
            buffer_size: 512,
        };
        let bytes = t.encode();
        assert_eq!(TopicInfo::decode(&bytes), Ok(t));
        for cut in 0..bytes.len() {
            assert!(TopicInfo::decode(&bytes[..cut]).is_err(), "cut {cut}");
        }
        // A length field claiming 4 GB is an error, not an allocation.
        assert!(TopicInfo::decode(&[100, 0, 0xff, 0xff, 0xff, 0xff]).is_err());
    }

    #[test]
    fn log_and_time_round_trip() {
        let l = Log {
            level: 2,
            msg: "wifi: reconnecting".into(),
        };
        assert_eq!(Log::decode(&l.encode()), Ok(l));
        assert_eq!(
            decode_time(&encode_time(1_700_000_000, 5)),
            Ok((1_700_000_000, 5))
        );
        assert_eq!(decode_bool(&encode_bool(true)), Ok(true));
        assert!(decode_bool(&[]).is_err());
    }
}
