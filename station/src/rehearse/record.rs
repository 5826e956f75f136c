//! Recording a lane in a console, as the page says: `r` once the GPS car
//! moves, `Enter`, `b` and `e` when the recording's journal shows the car
//! in and past the crossing zone, `s` after a lap.

use std::time::Duration;

use anyhow::{anyhow, bail, Result};

use super::checks::Check;
use super::console::{Purpose, Recorder, Session};
use super::day::Day;
use super::screen;

impl Session {
    fn recording_car(&self) -> Result<String> {
        match &self.purpose {
            Purpose::Record { car } => Ok(car.clone()),
            _ => bail!("a recording key in a console that is not recording"),
        }
    }

    pub(super) fn start_recording(&mut self, day: &mut Day) -> Result<()> {
        let car = self.recording_car()?;
        day.wait(&format!("{car} moving"), Duration::from_secs(90), || {
            screen::number(&self.table(), &car, "m/s").is_some_and(|v| v > 0.3)
        })?;
        self.send("r")?;
        day.wait("the lane name asked", Duration::from_secs(5), || {
            self.screen().contains(&format!("lane name for {car}"))
        })
    }

    pub(super) fn confirm_lane(&mut self, day: &mut Day) -> Result<()> {
        let car = self.recording_car()?;
        let v = self
            .launch
            .file
            .vehicles
            .iter()
            .find(|v| v.name == car)
            .ok_or_else(|| anyhow!("no car {car}"))?;
        let lane = self
            .launch
            .route
            .lane(&v.lane)
            .ok_or_else(|| anyhow!("no lane {}", v.lane))?
            .clone();
        let journal = day.path(format!("{}.journal", v.lane));
        self.send("Enter")?;
        day.wait("the recording's journal", Duration::from_secs(10), || {
            journal.exists()
        })?;
        self.recorder = Some(Recorder {
            lane,
            frame: *self.launch.route.frame(),
            journal,
        });
        Ok(())
    }

    /// The recorded fixes so far, as distances along the built-in lane,
    /// and the path's length.
    fn recorded(&self) -> (Vec<f64>, f64) {
        let Some(r) = &self.recorder else {
            return (Vec::new(), 0.0);
        };
        let text = std::fs::read_to_string(&r.journal).unwrap_or_default();
        let fixes: Vec<waypoints::LatLon> = text
            .lines()
            .filter_map(|l| {
                let mut w = l.strip_prefix("P ")?.split_whitespace();
                Some(waypoints::LatLon::new(
                    w.next()?.parse().ok()?,
                    w.next()?.parse().ok()?,
                ))
            })
            .collect();
        let along = fixes
            .iter()
            .map(|f| r.lane.line.project(r.frame.to_local(*f)).s_m)
            .collect();
        let path = fixes
            .windows(2)
            .map(|w| waypoints::haversine_m(w[0], w[1]))
            .sum();
        (along, path)
    }

    pub(super) fn mark(&mut self, day: &mut Day, key: &str) -> Result<()> {
        let (stop, zone, length) = {
            let r = self
                .recorder
                .as_ref()
                .ok_or_else(|| anyhow!("{key} before a recording started"))?;
            let s = r
                .lane
                .stops()
                .first()
                .ok_or_else(|| anyhow!("the lane has no stop"))?;
            (s.stop_m, s.zone_m, r.lane.length_m())
        };
        let ready = |s: &Self| {
            let (along, path) = s.recorded();
            // Past the stop point, along the loop (a zone may wrap its end).
            let past = along
                .last()
                .map_or(f64::NAN, |s| (s - stop).rem_euclid(length));
            match key {
                "b" => past < zone,
                "e" => (zone..zone + 12.0).contains(&past),
                _ => path >= length - 4.0,
            }
        };
        day.wait(
            &format!("the recording car ready for {key}"),
            Duration::from_secs(120),
            || ready(self),
        )?;
        // What was recorded (the journal goes once the lane is saved).
        let (along, path) = self.recorded();
        self.send(key)?;
        if key == "s" {
            let lane = self
                .recorder
                .as_ref()
                .map(|r| r.lane.name.clone())
                .unwrap_or_default();
            let file = day.path(format!("{lane}.yaml"));
            day.wait(
                &format!("{lane}.yaml saved"),
                Duration::from_secs(10),
                || file.exists(),
            )?;
            day.check(Check::new(
                format!("lane {lane} recorded"),
                true,
                format!(
                    "{} waypoints over {path:.1} m (the lane is {length:.1} m)",
                    along.len()
                ),
            ));
        }
        Ok(())
    }
}
