//! The subject's side of the judge's protocol: a lesson's program answers
//! calls on stdin/stdout and does nothing else. The station builds the
//! student's exercise region with the lesson's shipped `main`, which hands
//! each call to the student's function or object through [`serve`]; the
//! station's judge (never linked with the student's code) sends the calls
//! and decides, from the answers alone, what they are worth.
//!
//! On the wire, both ways, a frame is a 4-byte little-endian length and
//! that many bytes of CBOR (RFC 8949), which carries every `f64` as it is:
//! NaN, the infinities and -0.0 included. A call is a [`Request`], an
//! answer a [`Reply`]. Arguments and answers are serde values of the
//! lesson's own types.

use std::collections::BTreeMap;
use std::io::{BufReader, Read, Write};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub use ciborium::Value;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// A frame is refused past this many bytes (a call or an answer of any
/// lesson is well under a kilobyte; a SPATEM a few hundred bytes).
pub const MAX_FRAME: usize = 1 << 20;

/// One call of the judge's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Request {
    pub id: u64,
    /// The function or method the lesson asks for (`haversine_m`,
    /// `advise`), or an object's `new` / `clone`.
    pub call: String,
    /// Its arguments as a serde value (a tuple: a CBOR array).
    pub args: Value,
}

/// The subject's answer to one call.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reply {
    pub id: u64,
    pub answer: Answer,
}

/// What a call gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Answer {
    /// The function's return value.
    Value(Value),
    /// The student's code panicked; its message.
    Panicked(String),
    /// The call could not be made: an unknown name, arguments of another
    /// shape, or an object's handle that does not exist.
    Refused(String),
}

/// A call as the lesson's `main` takes it.
#[derive(Debug)]
pub struct Call {
    pub name: String,
    args: Value,
}

impl Call {
    /// Decode the arguments as `A`, call `f`, and encode what it returns;
    /// a panic in `f` is the answer [`Answer::Panicked`].
    pub fn answer<A: DeserializeOwned, R: Serialize>(self, f: impl FnOnce(A) -> R) -> Answer {
        let args: A = match self.args.deserialized() {
            Ok(a) => a,
            Err(e) => return Answer::Refused(format!("{}: arguments: {e}", self.name)),
        };
        match catch_unwind(AssertUnwindSafe(move || f(args))) {
            Ok(r) => match Value::serialized(&r) {
                Ok(v) => Answer::Value(v),
                Err(e) => Answer::Refused(format!("{}: answer: {e}", self.name)),
            },
            Err(p) => Answer::Panicked(panic_text(p.as_ref())),
        }
    }

    /// The answer to a call the lesson does not have.
    #[must_use]
    pub fn unknown(self) -> Answer {
        Answer::Refused(format!("no call named {:?} in this lesson", self.name))
    }
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic with no message".to_owned())
}

/// A lesson's stateful objects (an advisor, a trust), each called by the
/// handle [`Objects::add`] gave.
#[derive(Debug)]
pub struct Objects<T> {
    next: u64,
    live: BTreeMap<u64, T>,
}

impl<T> Default for Objects<T> {
    fn default() -> Self {
        Self {
            next: 1,
            live: BTreeMap::new(),
        }
    }
}

/// Handles live at once, at most (a judge makes a few; more is a bug).
pub const MAX_OBJECTS: usize = 4096;

impl<T> Objects<T> {
    /// Keep `t`; its handle (0: too many live already).
    pub fn add(&mut self, t: T) -> u64 {
        if self.live.len() >= MAX_OBJECTS {
            return 0;
        }
        let h = self.next;
        self.next += 1;
        self.live.insert(h, t);
        h
    }

    /// The object of handle `h`.
    ///
    /// # Panics
    /// If there is none: the judge's call is answered as a panic, which it
    /// reports as its own mistake, not the student's.
    pub fn get(&mut self, h: u64) -> &mut T {
        self.live
            .get_mut(&h)
            .unwrap_or_else(|| panic!("no object of handle {h}"))
    }

    /// A copy of the object of handle `h`, under a handle of its own.
    pub fn clone_of(&mut self, h: u64) -> u64
    where
        T: Clone,
    {
        let t = self.get(h).clone();
        self.add(t)
    }

    /// Forget the object of handle `h`.
    pub fn drop_handle(&mut self, h: u64) -> bool {
        self.live.remove(&h).is_some()
    }
}

/// The length a frame's header `len` gives, or why it is refused (more
/// than [`MAX_FRAME`]).
///
/// # Errors
/// A length over [`MAX_FRAME`], said.
pub fn frame_len(len: [u8; 4]) -> Result<usize, String> {
    let n = u32::from_le_bytes(len) as usize;
    if n > MAX_FRAME {
        return Err(format!("a frame of {n} bytes, more than {MAX_FRAME}"));
    }
    Ok(n)
}

/// Read one frame from `r`: `None` at a clean end of input.
///
/// # Errors
/// A frame cut short or longer than [`MAX_FRAME`].
pub fn read_frame(r: &mut impl Read) -> std::io::Result<Option<Vec<u8>>> {
    let mut len = [0_u8; 4];
    match r.read_exact(&mut len) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return Ok(None),
        Err(e) => return Err(e),
    }
    let n = frame_len(len).map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))?;
    let mut buf = vec![0_u8; n];
    r.read_exact(&mut buf)?;
    Ok(Some(buf))
}

/// Write `t` as one frame to `w`.
///
/// # Errors
/// Encoding or writing.
pub fn write_frame(w: &mut impl Write, t: &impl Serialize) -> std::io::Result<()> {
    let mut buf = Vec::with_capacity(128);
    ciborium::into_writer(t, &mut buf).map_err(|e| std::io::Error::other(e.to_string()))?;
    let n = u32::try_from(buf.len()).map_err(|_| std::io::Error::other("frame too long"))?;
    w.write_all(&n.to_le_bytes())?;
    w.write_all(&buf)
}

/// Decode one frame's bytes as `T`.
///
/// # Errors
/// Bytes that are not a CBOR `T`.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    ciborium::from_reader(bytes).map_err(|e| e.to_string())
}

/// The lesson's `main`: answer every call on stdin with `handle`, on
/// stdout, until stdin ends. A panic's message is kept for the answer,
/// not printed.
pub fn serve(mut handle: impl FnMut(&str, Call) -> Answer) {
    std::panic::set_hook(Box::new(|_| {}));
    let mut input = BufReader::new(std::io::stdin().lock());
    let mut output = std::io::BufWriter::new(std::io::stdout().lock());
    loop {
        // Answers go out before the subject waits for more calls.
        if input.buffer().is_empty() && output.flush().is_err() {
            return;
        }
        let Ok(Some(bytes)) = read_frame(&mut input) else {
            break;
        };
        let Ok(req) = decode::<Request>(&bytes) else {
            break;
        };
        let answer = handle(
            &req.call,
            Call {
                name: req.call.clone(),
                args: req.args,
            },
        );
        if write_frame(&mut output, &Reply { id: req.id, answer }).is_err() {
            return;
        }
    }
    let _ = output.flush();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_call_answers_its_value_a_panic_or_a_refusal() {
        fn call(name: &str, args: &impl Serialize) -> Call {
            Call {
                name: name.to_owned(),
                args: Value::serialized(args).unwrap(),
            }
        }
        let a = call("half", &(3.0_f64,)).answer(|(x,): (f64,)| x / 2.0);
        assert_eq!(a, Answer::Value(Value::Float(1.5)));
        let a = call("nan", &(f64::NAN,)).answer(|(x,): (f64,)| x);
        assert!(matches!(a, Answer::Value(Value::Float(x)) if x.is_nan()));
        std::panic::set_hook(Box::new(|_| {}));
        let a = call("todo", &(1.0_f64,)).answer(|(_,): (f64,)| -> f64 { todo!() });
        let _ = std::panic::take_hook();
        assert_eq!(a, Answer::Panicked("not yet implemented".into()));
        let a = call("half", &("x",)).answer(|(x,): (f64,)| x / 2.0);
        assert!(matches!(a, Answer::Refused(m) if m.starts_with("half: arguments")));
    }

    #[test]
    fn frames_carry_every_float_and_refuse_what_is_too_long() {
        let mut buf = Vec::new();
        let vals = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            1e-310,
            0.1,
        ];
        write_frame(&mut buf, &vals.to_vec()).unwrap();
        let back: Vec<f64> = decode(&read_frame(&mut buf.as_slice()).unwrap().unwrap()).unwrap();
        for (a, b) in vals.iter().zip(&back) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        let long = (u32::try_from(MAX_FRAME).unwrap() + 1).to_le_bytes();
        assert!(read_frame(&mut long.as_slice()).is_err());
        // A frame cut short is an error, not an end.
        assert!(read_frame(&mut [8_u8, 0, 0, 0, 1].as_slice()).is_err());
        assert!(read_frame(&mut [].as_slice()).unwrap().is_none());
    }

    #[test]
    fn objects_are_called_by_handle() {
        let mut o = Objects::default();
        let a = o.add(1);
        let b = o.clone_of(a);
        *o.get(b) += 1;
        assert_eq!((*o.get(a), *o.get(b)), (1, 2));
        assert!(o.drop_handle(a) && !o.drop_handle(a));
    }
}
