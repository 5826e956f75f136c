//! A recorded session read back from its bag: per car the speed trace
//! (odometry), its distance to the next stop along its lane and the
//! light's state there, all in the messages' own stamps; then the same
//! figures as the simulator's summary. Red-light crossings are judged from
//! the light's own topic (`/spat`) by the simulator's rule
//! ([`vehicle::sim::Progress::judge`]), on the positions the car reported.

use anyhow::{anyhow, Context, Result};
use ros_glue::msg::intersection_msgs::{Spat, VehicleStatus};
use ros_glue::msg::nav_msgs::Odometry;
use ros_glue::msg::std_msgs;
use rsu::LightState;
use vehicle::metrics::{figures, Figures};
use vehicle::sim::Progress;
use waypoints::{Enu, Route, Tracker};

use crate::bag::{Bag, Message};
use crate::session_bag::COURSE_TOPIC;

/// One sample of a car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t_s: f64,
    pub v_mps: f64,
    /// To the next stop point along the lane, m.
    pub to_stop_m: Option<f64>,
    /// That stop's signal group index (into [`Session::groups`]).
    pub group: Option<usize>,
}

/// A car of the session.
#[derive(Debug, Clone, PartialEq)]
pub struct CarTrack {
    pub name: String,
    pub lane: String,
    pub samples: Vec<Sample>,
    /// Entries into a crossing zone while its group was not green (by
    /// `/spat`; an entry before the first SPaT is not judged).
    pub red_crossings: u32,
    /// Each of them: when (as the samples' times), and at what speed.
    pub red_entries: Vec<(f64, f64)>,
    /// Odometry messages whose stamp did not move forward (dropped).
    pub dropped: usize,
}

impl CarTrack {
    /// The run's figures (as the simulator's summary computes them).
    #[must_use]
    pub fn figures(&self) -> Option<Figures> {
        let t: Vec<f64> = self.samples.iter().map(|s| s.t_s).collect();
        let v: Vec<f64> = self.samples.iter().map(|s| s.v_mps).collect();
        figures(&t, &v)
    }
}

/// The light as `/spat` told it: (stamp, state per group).
#[derive(Debug, Clone, PartialEq)]
pub struct LightTrace {
    pub at: Vec<(f64, Vec<LightState>)>,
}

impl LightTrace {
    /// Group `g`'s state at `t_s` (the last SPaT at or before it).
    #[must_use]
    pub fn state(&self, g: usize, t_s: f64) -> Option<LightState> {
        let i = self.at.partition_point(|(t, _)| *t <= t_s);
        self.at
            .get(i.checked_sub(1)?)
            .and_then(|(_, s)| s.get(g).copied())
    }
}

/// A car followed along its lane from its reported positions: the next
/// stop, its signal group, and entries into a crossing zone judged by the
/// simulator's rule. The console and a bag's analysis follow cars alike.
#[derive(Debug, Clone, PartialEq)]
pub struct Follower {
    lane: usize,
    tracker: Tracker,
    progress: Progress,
    /// Group index (into the plan's groups) of each of the lane's stops.
    group_of: Vec<Option<usize>>,
}

/// What one position told.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub to_stop_m: Option<f64>,
    pub group: Option<usize>,
    pub entered_on_red: bool,
}

impl Follower {
    /// A car first seen at `p` on lane `lane` (an index into the route's).
    #[must_use]
    pub fn new(route: &Route, lane: usize, groups: &[String], p: Enu) -> Self {
        let l = &route.lanes()[lane.min(route.lanes().len().saturating_sub(1))];
        let tracker = Tracker::acquire(l, p);
        Self {
            lane,
            tracker,
            progress: Progress::new(l, &tracker, 0.0),
            group_of: l
                .stops()
                .iter()
                .map(|s| groups.iter().position(|g| *g == s.signal_group))
                .collect(),
        }
    }

    /// The car is at `p` at `t_s`; `green(group)` tells whether that group
    /// was green then.
    pub fn step(&mut self, route: &Route, p: Enu, t_s: f64, green: impl Fn(usize) -> bool) -> Step {
        let Some(lane) = route.lanes().get(self.lane) else {
            return Step {
                to_stop_m: None,
                group: None,
                entered_on_red: false,
            };
        };
        let before = self.tracker.odometer_m(lane);
        self.tracker.update(lane, p);
        let group_of = &self.group_of;
        let entry = self
            .progress
            .advance(lane, &self.tracker, before, t_s, 0.0, |stop| {
                group_of.get(stop).copied().flatten().is_some_and(&green)
            });
        let next = self.progress.to_stop();
        Step {
            to_stop_m: next.map(|(_, d)| d),
            group: next.and_then(|(i, _)| self.group_of.get(i).copied().flatten()),
            entered_on_red: entry.entered_on_red,
        }
    }
}

/// A session: its course, its light and its cars.
#[derive(Debug, Clone)]
pub struct Session {
    pub course: waypoints::Course,
    pub groups: Vec<String>,
    pub light: LightTrace,
    pub cars: Vec<CarTrack>,
    /// The bag ended inside a chunk (its writer was killed).
    pub cut_short: bool,
    /// The first stamp (odometry or SPaT), from which times are counted.
    pub t0_s: f64,
}

/// A message's bytes as a bag holds them (no length prefix), checked
/// against the type's own definition before rosrust decodes them (a
/// crafted length would make it reserve gigabytes).
fn decode<T: rosrust::Message>(m: &Message, topic: &str) -> Result<T> {
    ros_glue::msg_check::decode::<T>(&m.data)
        .map_err(|e| anyhow!("a message on {topic} does not decode: {e}"))
}

/// A message's stamp, in seconds.
pub(crate) fn stamp(t: &ros_glue::msg::std_msgs::Header) -> f64 {
    f64::from(t.stamp.sec) + f64::from(t.stamp.nsec) * 1e-9
}

/// Check that `topic` was recorded with type `T` (its md5), so the bytes
/// are read as what they are.
fn check_type<T: rosrust::Message>(bag: &Bag, topic: &str) -> Result<bool> {
    match bag.connection(topic) {
        None => Ok(false),
        Some(c) if c.md5sum == T::md5sum() || c.md5sum == "*" => Ok(true),
        Some(c) => Err(anyhow!(
            "{topic} is {} [{}] in the bag; this station reads {} [{}]",
            c.msg_type,
            c.md5sum,
            T::msg_type(),
            T::md5sum()
        )),
    }
}

impl Session {
    /// Read a session's bag (`source` names it in errors).
    pub fn from_bag(bag: &Bag, source: &str) -> Result<Self> {
        check_type::<std_msgs::String>(bag, COURSE_TOPIC)?;
        let course_msg = bag
            .on(COURSE_TOPIC)
            .next()
            .ok_or_else(|| anyhow!("{source}: no {COURSE_TOPIC} (not a station session's bag)"))?;
        let yaml: std_msgs::String = decode(course_msg, COURSE_TOPIC)?;
        let (_, course) = waypoints::yaml::course_from_str(&yaml.data, source)
            .with_context(|| format!("{source}: the course it carries"))?;
        let route = Route::new(&course).map_err(|p| {
            anyhow!(
                "{source}: the course it carries: {}",
                waypoints::validate::describe(&p)
            )
        })?;
        let groups = course.signal_groups();
        let light = Self::light(bag, &groups)?;
        let mut cars = Vec::new();
        let mut names: Vec<String> = bag
            .connections
            .iter()
            .filter_map(|c| {
                c.topic
                    .strip_suffix("/odom")
                    .map(|n| n.trim_start_matches('/').to_owned())
            })
            .collect();
        names.sort();
        for name in names {
            if let Some(car) = Self::car(bag, &name, &route, &groups, &light)? {
                cars.push(car);
            }
        }
        // Times from the session's first stamp (a real lot's are Unix time).
        let t0_s = cars
            .iter()
            .filter_map(|c| c.samples.first().map(|s| s.t_s))
            .chain(light.at.first().map(|(t, _)| *t))
            .fold(f64::INFINITY, f64::min);
        let t0_s = if t0_s.is_finite() { t0_s } else { 0.0 };
        let mut light = light;
        for (t, _) in &mut light.at {
            *t -= t0_s;
        }
        for c in &mut cars {
            for s in &mut c.samples {
                s.t_s -= t0_s;
            }
            for e in &mut c.red_entries {
                e.0 -= t0_s;
            }
        }
        Ok(Self {
            course,
            groups,
            light,
            cars,
            cut_short: bag.cut_short,
            t0_s,
        })
    }

    fn light(bag: &Bag, groups: &[String]) -> Result<LightTrace> {
        check_type::<Spat>(bag, "/spat")?;
        let mut at = Vec::new();
        for m in bag.on("/spat") {
            let s: Spat = decode(m, "/spat")?;
            let states = groups
                .iter()
                .map(|g| {
                    s.groups
                        .iter()
                        .find(|x| &x.name == g)
                        .map_or(LightState::Dark, |x| vehicle::ros::state_of(x.state))
                })
                .collect();
            at.push((stamp(&s.header), states));
        }
        // By stamp (latched copies and re-subscriptions repeat some).
        at.sort_by(|a, b| a.0.total_cmp(&b.0));
        at.dedup_by(|a, b| a.0 == b.0);
        Ok(LightTrace { at })
    }

    fn car(
        bag: &Bag,
        name: &str,
        route: &Route,
        groups: &[String],
        light: &LightTrace,
    ) -> Result<Option<CarTrack>> {
        let odom = Self::odometry(bag, &format!("/{name}/odom"))?;
        let reported = Self::reported_lane(bag, name)?;
        let Some(&(_, first, _)) = odom.first() else {
            return Ok(None);
        };
        let lane_index = lane_of(route, reported.as_deref(), first)
            .ok_or_else(|| anyhow!("{name}: the course has no lane"))?;
        let mut follow = Follower::new(route, lane_index, groups, first);
        let mut track = CarTrack {
            name: name.to_owned(),
            lane: route.lanes()[lane_index].name.clone(),
            samples: Vec::with_capacity(odom.len()),
            red_crossings: 0,
            red_entries: Vec::new(),
            dropped: 0,
        };
        for (t, p, v) in odom {
            if track.samples.last().is_some_and(|s| t <= s.t_s) {
                track.dropped += 1;
                continue;
            }
            // Before the bag's first SPaT the light is unknown: not judged.
            let step = follow.step(route, p, t, |g| {
                light.state(g, t).is_none_or(|s| s == LightState::Green)
            });
            if step.entered_on_red {
                track.red_crossings += 1;
                track.red_entries.push((t, v));
            }
            track.samples.push(Sample {
                t_s: t,
                v_mps: v,
                to_stop_m: step.to_stop_m,
                group: step.group,
            });
        }
        Ok(Some(track))
    }

    /// The lane car `name` said it drives, in its first status (if the
    /// bag has its status topic).
    fn reported_lane(bag: &Bag, name: &str) -> Result<Option<String>> {
        let topic = format!("/{name}/status");
        if !check_type::<VehicleStatus>(bag, &topic)? {
            return Ok(None);
        }
        let first = bag.on(&topic).next();
        first
            .map(|m| decode::<VehicleStatus>(m, &topic).map(|s| s.lane))
            .transpose()
    }

    /// Every odometry message on `topic`: stamp, position, speed.
    fn odometry(bag: &Bag, topic: &str) -> Result<Vec<(f64, Enu, f64)>> {
        check_type::<Odometry>(bag, topic)?;
        bag.on(topic)
            .map(|m| {
                let o: Odometry = decode(m, topic)?;
                let p = &o.pose.pose.position;
                Ok((stamp(&o.header), Enu::new(p.x, p.y), o.twist.twist.linear.x))
            })
            .collect()
    }
}

/// The index of the lane a car reported, or else of the one nearest where
/// it starts; `None` only for a course with no lane.
fn lane_of(route: &Route, reported: Option<&str>, first: Enu) -> Option<usize> {
    let lanes = route.lanes();
    reported
        .and_then(|n| lanes.iter().position(|l| l.name == n))
        .or_else(|| {
            (0..lanes.len()).min_by(|&a, &b| {
                let offset = |i: usize| lanes[i].line.project(first).offset_m;
                offset(a).total_cmp(&offset(b))
            })
        })
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use crate::bag::{read, Connection, Time, Writer};
    use ros_glue::msg::intersection_msgs::{SignalGroup, Spat};
    use ros_glue::msg::std_msgs;
    use rosrust::RosMsg as _;

    use super::*;

    /// A bag with the lot's course and one `/spat` message's bytes.
    fn bag_with_spat(spat: &[u8]) -> Bag {
        let mut w = Writer::new(Cursor::new(Vec::new())).unwrap();
        let course = w.connect(Connection::of::<std_msgs::String>(COURSE_TOPIC, true));
        let s = w.connect(Connection::of::<Spat>("/spat", true));
        let yaml = waypoints::yaml::course_to_string(&waypoints::builtin::campus_lot()).unwrap();
        let mut b = Vec::new();
        std_msgs::String { data: yaml }.encode(&mut b).unwrap();
        w.write(course, Time::from_secs_f64(1.0), &b).unwrap();
        w.write(s, Time::from_secs_f64(1.1), spat).unwrap();
        read(&w.finish().unwrap().into_inner()).unwrap()
    }

    #[test]
    fn a_crafted_message_in_a_bag_is_an_error_naming_its_topic() {
        let mut good = Vec::new();
        Spat {
            groups: vec![SignalGroup::default()],
            ..Spat::default()
        }
        .encode(&mut good)
        .unwrap();
        let ok = Session::from_bag(&bag_with_spat(&good), "good.bag").unwrap();
        assert_eq!(ok.light.at.len(), 1);
        // The groups' count (1) made 4 billion.
        let at = good
            .windows(4)
            .position(|w| w == 1u32.to_le_bytes())
            .unwrap();
        let mut evil = good.clone();
        evil[at..at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        let err = Session::from_bag(&bag_with_spat(&evil), "evil.bag").unwrap_err();
        assert!(
            format!("{err:#}").contains("a message on /spat does not decode"),
            "{err:#}"
        );
    }
}
