//! The RSU's view of its approaches in the simulator: each stop line's
//! cars in arrival order, from the world's true motion (the rsu node has
//! them from the cars' odometry), and the slot [`rsu::queue::slots`] gives
//! each, sent with the SPaT.

use rsu::queue::{Green, Held, QueueParams};
use waypoints::Route;

use super::car::Vehicle;
use crate::following::{MIN_GAP_M, TIME_GAP_S};
use crate::glide::GlideParams;
use crate::params::Limits;
use crate::perception::LineSlot;
use crate::signal::{Signal, Window, MAX_WINDOWS};

/// Slack on the following headway between slots, s: a car behind settles
/// on its time gap from above.
const HEADWAY_SLACK_S: f64 = 0.25;

/// The RSU puts a car in a green only if it enters this much before the
/// car itself would still go, s: a car that lags its slot (held back by
/// the car ahead, its launch slower than planned) still makes it, and a
/// car that could not is told early, far from the line, where gliding to
/// the next green costs no stop.
const SCHEDULE_SLACK_S: f64 = 1.5;

/// How the world's RSU spaces the slots: the cars' common top speed
/// `vmax_mps` and their limits, glide's margins.
#[must_use]
pub(super) fn params(vmax_mps: f64, lim: &Limits) -> QueueParams {
    let g = GlideParams::default();
    QueueParams {
        vmax_mps,
        accel_mps2: lim.comfort_accel_mps2,
        headway_s: TIME_GAP_S + HEADWAY_SLACK_S,
        spacing_m: lim.length_m + MIN_GAP_M,
        launch_mps: crate::glide::LAUNCH_SHARE * vmax_mps,
        startup_s: crate::following::AUTOMATED_STARTUP_S,
        open_margin_s: g.open_margin_s,
        close_margin_s: g.close_margin_s + SCHEDULE_SLACK_S,
        hold_margin_s: crate::glide::SLOT_CLOSE_MARGIN_S,
        clear_m: 0.0,
    }
}

/// The RSU's queue state: each car's slot, and when the green it was
/// given closes (absolute s), kept between broadcasts.
#[derive(Debug, Default)]
pub(super) struct Queues {
    slots: Vec<Option<LineSlot>>,
    held: Vec<Held>,
    /// Scratch: (lane, stop, distance, car) of every running car.
    order: Vec<(usize, usize, f64, usize)>,
    cars: Vec<(f64, f64, Held)>,
}

impl Queues {
    /// Every car's slot at its next stop line, s on the clock at `t_s`
    /// (the lamps then; `conflicting`: some approaches' greens exclude
    /// others'); `None`: no stop ahead, its run over, or no green in the
    /// horizon takes it.
    pub(super) fn update(
        &mut self,
        route: &Route,
        vehicles: &[Vehicle],
        lamps: &[Signal],
        (p, length_m, conflicting): (&QueueParams, f64, bool),
        t_s: f64,
    ) -> &[Option<LineSlot>] {
        self.slots.clear();
        self.slots.resize(vehicles.len(), None);
        self.held.resize(vehicles.len(), Held::default());
        self.order.clear();
        self.order
            .extend(vehicles.iter().enumerate().filter_map(|(i, v)| {
                if v.progress.done() {
                    return None;
                }
                let (stop, d) = v.progress.to_stop()?;
                Some((v.lane, stop, d, i))
            }));
        self.order
            .sort_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)).then(a.2.total_cmp(&b.2)));
        let mut start = 0;
        while start < self.order.len() {
            let key = (self.order[start].0, self.order[start].1);
            let end = start
                + self.order[start..]
                    .iter()
                    .take_while(|a| (a.0, a.1) == key)
                    .count();
            self.approach(
                route,
                vehicles,
                lamps,
                (p, length_m, conflicting),
                t_s,
                start..end,
            );
            start = end;
        }
        &self.slots
    }

    /// The slots of one approach: the cars `order[range]`, nearest first.
    fn approach(
        &mut self,
        route: &Route,
        vehicles: &[Vehicle],
        lamps: &[Signal],
        (p, length_m, conflicting): (&QueueParams, f64, bool),
        t_s: f64,
        range: std::ops::Range<usize>,
    ) {
        let (lane, stop, _, first) = self.order[range.start];
        let Some(lamp) = vehicles[first].groups.get(stop).and_then(|&g| lamps.get(g)) else {
            return;
        };
        let mut windows = [Window {
            open_s: 0.0,
            close_s: 0.0,
        }; MAX_WINDOWS];
        let n = lamp.green_windows(&mut windows);
        let greens: Vec<Green> = windows[..n]
            .iter()
            .map(|w| Green {
                open_s: w.open_s,
                close_s: w.close_s,
            })
            .collect();
        let zone = route.lanes()[lane].stops()[stop].zone_m;
        let p = p.at_zone(zone, length_m, conflicting);
        self.cars.clear();
        self.cars.extend(
            self.order[range.clone()]
                .iter()
                .map(|&(_, _, d, i)| (d, vehicles[i].lon.v_mps, self.held[i])),
        );
        let given = rsu::queue::schedule(&self.cars, &greens, &p, t_s);
        let n = range.len();
        for (k, (&(_, _, _, i), (s, held))) in self.order[range].iter().zip(given).enumerate() {
            self.slots[i] = s.map(|s| LineSlot {
                at_s: s.at_s,
                min_speed_mps: if s.at_speed { p.launch_mps } else { 0.0 },
                ahead: u32::try_from(k).unwrap_or(u32::MAX),
                behind: u32::try_from(n - 1 - k).unwrap_or(u32::MAX),
            });
            self.held[i] = held;
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_rsu_node_spaces_slots_as_the_simulated_rsu_does() {
        // The rsu node knows no vehicle crate: its figures are its own,
        // held here to the cars'.
        for vmax in [2.64, 11.1] {
            assert_eq!(
                super::params(vmax, &crate::params::Limits::default()),
                rsu::queue::QueueParams::automated(vmax)
            );
        }
        assert_eq!(
            crate::params::Limits::default().length_m,
            rsu::queue::CAR_LENGTH_M
        );
    }
}
