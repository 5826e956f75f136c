//! The differential verdict: the same calls to the student's subject and
//! to the project's (the lesson's solution, built the same way), answers
//! compared. The cases come from [`super::cases`]: edge classes first,
//! then random ones from a seed drawn for the run. Calls the project's
//! own answer refuses (it panics: outside the lesson's domain) are not
//! decided. A failure shows the smallest failing case, the expected answer
//! and the student's, in the lesson's terms.

use std::fmt::Write as _;
use std::time::Duration;

use lessons::subject::{Answer, Value};

use super::subject::{Fault, Subject};

/// One call of a case, its arguments as the lesson's types serialize.
#[derive(Debug, Clone)]
pub struct Step {
    pub call: &'static str,
    pub args: Vec<Value>,
    /// The call as the lesson writes it (`haversine_m(LatLon { .. }, ..)`).
    pub shown: String,
}

/// A case: one call, or calls on one fresh object (`object`: its handle
/// goes first in every step's arguments).
#[derive(Debug, Clone)]
pub struct Case {
    pub object: bool,
    pub steps: Vec<Step>,
}

impl Case {
    /// A one-call case.
    #[must_use]
    pub fn call(call: &'static str, args: Vec<Value>, shown: String) -> Self {
        Self {
            object: false,
            steps: vec![Step { call, args, shown }],
        }
    }

    /// How big it is (the smallest failing case is the one shown): its
    /// steps, then its numbers' sizes.
    fn size(&self) -> (usize, u64) {
        let mut n = 0.0;
        for s in &self.steps {
            for a in &s.args {
                n += value_size(a);
            }
        }
        (self.steps.len(), (n * 1000.0) as u64)
    }
}

fn value_size(v: &Value) -> f64 {
    match v {
        Value::Float(x) if x.is_finite() => {
            (1.0 + x.abs()).log10() + f64::from(u8::from(*x != 0.0))
        }
        Value::Float(_) => 3.0,
        Value::Integer(i) => (1.0 + i128::from(*i).unsigned_abs() as f64).log10(),
        Value::Array(a) => 1.0 + a.iter().map(value_size).sum::<f64>(),
        Value::Map(m) => {
            1.0 + m
                .iter()
                .map(|(k, v)| value_size(k) + value_size(v))
                .sum::<f64>()
        }
        Value::Bytes(b) => b.len() as f64 / 8.0,
        Value::Text(t) => t.len() as f64 / 8.0,
        Value::Tag(_, v) => value_size(v),
        _ => 0.5,
    }
}

/// How close two numbers must be to be the same answer.
#[derive(Debug, Clone, Copy)]
pub struct Tolerance {
    pub abs: f64,
    pub rel: f64,
}

impl Tolerance {
    pub const TIGHT: Self = Self {
        abs: 1e-9,
        rel: 1e-9,
    };
}

/// Whether `a` and `b` are the same answer: the same shape, the same
/// texts and integers, numbers within `tol` (NaN is NaN, an infinity
/// itself).
#[must_use]
pub fn same(a: &Value, b: &Value, tol: Tolerance) -> bool {
    match (a, b) {
        (Value::Float(x), Value::Float(y)) => close(*x, *y, tol),
        (Value::Float(x), Value::Integer(i)) | (Value::Integer(i), Value::Float(x)) => {
            close(*x, i128::from(*i) as f64, tol)
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same(a, b, tol))
        }
        (Value::Map(x), Value::Map(y)) => {
            x.len() == y.len()
                && x.iter()
                    .zip(y)
                    .all(|((ka, va), (kb, vb))| ka == kb && same(va, vb, tol))
        }
        (Value::Tag(t, x), Value::Tag(u, y)) => t == u && same(x, y, tol),
        _ => a == b,
    }
}

fn close(x: f64, y: f64, tol: Tolerance) -> bool {
    if x.is_nan() || y.is_nan() {
        return x.is_nan() && y.is_nan();
    }
    if x.is_infinite() || y.is_infinite() {
        return x == y;
    }
    (x - y).abs() <= tol.abs + tol.rel * x.abs().max(y.abs())
}

/// An answer as the lesson would print it.
#[must_use]
pub fn shown(a: &Answer) -> String {
    match a {
        Answer::Value(v) => value_text(v),
        Answer::Panicked(m) => format!("a panic: {m:?}"),
        Answer::Refused(m) => format!("no answer ({m})"),
    }
}

/// A value as Rust would write it, near enough: `Some(1.5)`, `(Green, 3.0)`.
#[must_use]
pub fn value_text(v: &Value) -> String {
    match v {
        Value::Float(x) => format!("{x:?}"),
        Value::Integer(i) => i128::from(*i).to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Null => "None".into(),
        Value::Text(t) => t.clone(),
        Value::Bytes(b) => format!("{} bytes", b.len()),
        Value::Array(a) => {
            let inner: Vec<String> = a.iter().map(value_text).collect();
            format!("({})", inner.join(", "))
        }
        Value::Map(m) => {
            // serde's enum (`{"Ok": 1.0}`) and struct forms.
            if let [(Value::Text(k), v)] = &m[..] {
                return format!("{k}({})", value_text(v));
            }
            let inner: Vec<String> = m
                .iter()
                .map(|(k, v)| format!("{}: {}", value_text(k), value_text(v)))
                .collect();
            format!("{{ {} }}", inner.join(", "))
        }
        other => format!("{other:?}"),
    }
}

/// The case that failed and both answers.
#[derive(Debug, Clone)]
pub struct Mismatch {
    /// The calls up to the one that differed, as the lesson writes them.
    pub calls: Vec<String>,
    pub expected: String,
    pub yours: String,
}

/// What the differential run found.
#[derive(Debug, Clone)]
pub struct Differential {
    /// Cases decided (those the project's answer refuses are not).
    pub decided: usize,
    pub failed: usize,
    /// The smallest failing case.
    pub smallest: Option<Mismatch>,
    /// The student's subject could answer no more.
    pub fault: Option<Fault>,
}

impl Differential {
    #[must_use]
    pub fn passed(&self) -> bool {
        self.failed == 0 && self.fault.is_none() && self.decided > 0
    }

    /// The verdict as the report says it.
    #[must_use]
    pub fn report(&self, seed: u64) -> String {
        let mut r = format!(
            "the station's cases (seed {seed}): {} of {} agree with the project's answers\n",
            self.decided - self.failed.min(self.decided),
            self.decided
        );
        if let Some(f) = &self.fault {
            let _ = writeln!(r, "  {f}");
        }
        if let Some(m) = &self.smallest {
            let _ = writeln!(r, "  the smallest case that differs:");
            for c in &m.calls {
                let _ = writeln!(r, "    {c}");
            }
            let _ = writeln!(r, "  expected {}\n  yours    {}", m.expected, m.yours);
        }
        r
    }
}

/// How long all of a lesson's cases may take a subject to answer: the
/// project's answer them in milliseconds, so only a loop meets it.
pub const CASES_DEADLINE: Duration = Duration::from_secs(10);

/// Run `cases` on both subjects and compare, numbers within `tol`.
///
/// # Errors
/// Only if the project's own subject fails (a fault of the station's).
pub fn run(
    student: &mut Subject,
    reference: &mut Subject,
    mut cases: Vec<Case>,
    tol: Tolerance,
) -> anyhow::Result<Differential> {
    cases.sort_by_key(Case::size);
    let theirs = answers(reference, &cases)
        .map_err(|f| anyhow::anyhow!("the project's own answers failed: {f}"))?;
    let (yours, fault) = match answers(student, &cases) {
        Ok(a) => (a, None),
        Err(f) => (Vec::new(), Some(f)),
    };
    let mut out = Differential {
        decided: 0,
        failed: 0,
        smallest: None,
        fault,
    };
    for (k, case) in cases.iter().enumerate() {
        let want = &theirs[k];
        // Outside the lesson's domain where the project's answer panics.
        let Some(cut) = want.iter().position(|a| !matches!(a, Answer::Value(_))) else {
            out.decided += 1;
            if let Some(got) = yours.get(k) {
                verdict_on_case(case, want, got, tol, &mut out);
            }
            continue;
        };
        if cut > 0 {
            out.decided += 1;
            if let Some(got) = yours.get(k) {
                verdict_on_case(
                    case,
                    &want[..cut],
                    &got[..cut.min(got.len())],
                    tol,
                    &mut out,
                );
            }
        }
    }
    if out.fault.is_some() {
        out.failed = out.decided;
    }
    Ok(out)
}

fn verdict_on_case(
    case: &Case,
    want: &[Answer],
    got: &[Answer],
    tol: Tolerance,
    out: &mut Differential,
) {
    for (i, w) in want.iter().enumerate() {
        let g = got.get(i);
        let agree = match (w, g) {
            (Answer::Value(a), Some(Answer::Value(b))) => same(a, b, tol),
            _ => false,
        };
        if !agree {
            out.failed += 1;
            if out.smallest.is_none() {
                out.smallest = Some(Mismatch {
                    calls: case.steps[..=i].iter().map(|s| s.shown.clone()).collect(),
                    expected: shown(w),
                    yours: g.map_or_else(|| "no answer".to_owned(), shown),
                });
            }
            return;
        }
    }
}

/// Every step's answers of every case, from one subject: the objects
/// made first (one per object case), then every step in one batch.
fn answers(s: &mut Subject, cases: &[Case]) -> Result<Vec<Vec<Answer>>, Fault> {
    let news: Vec<(String, Value)> = cases
        .iter()
        .filter(|c| c.object)
        .map(|_| ("new".to_owned(), Value::Null))
        .collect();
    let handles = s.call_many(news, CASES_DEADLINE)?;
    let mut handles = handles.into_iter();
    let mut calls = Vec::new();
    for c in cases {
        let handle = if c.object {
            match handles.next() {
                Some(Answer::Value(h)) => Some(h),
                // A `new` that panicked: every step of the case answers so.
                _ => Some(Value::Integer(0.into())),
            }
        } else {
            None
        };
        for st in &c.steps {
            let mut args = Vec::with_capacity(st.args.len() + 1);
            args.extend(handle.clone());
            args.extend(st.args.iter().cloned());
            calls.push((st.call.to_owned(), Value::Array(args)));
        }
    }
    let flat = s.call_many(calls, CASES_DEADLINE)?;
    let mut flat = flat.into_iter();
    Ok(cases
        .iter()
        .map(|c| flat.by_ref().take(c.steps.len()).collect())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_agree_within_tolerance_and_shape() {
        let f = |x: f64| Value::Float(x);
        let t = Tolerance::TIGHT;
        assert!(same(&f(1.0), &f(1.0 + 1e-12), t));
        assert!(!same(&f(1.0), &f(1.001), t));
        assert!(same(&f(f64::NAN), &f(f64::NAN), t));
        assert!(!same(&f(f64::NAN), &f(0.0), t));
        assert!(!same(&f(f64::INFINITY), &f(1e308), t));
        assert!(same(&f(0.0), &f(-0.0), t));
        let arr = |v: Vec<Value>| Value::Array(v);
        assert!(!same(&arr(vec![f(1.0)]), &arr(vec![f(1.0), f(2.0)]), t));
        assert!(!same(&Value::Null, &f(1.0), t));
        assert_eq!(
            value_text(&arr(vec![Value::Text("Green".into()), f(3.0)])),
            "(Green, 3.0)"
        );
    }
}
