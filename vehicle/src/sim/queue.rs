//! The RSU's view of its approaches in the simulator: each stop line's
//! cars in arrival order, from the world's true motion (the rsu node has
//! them from the cars' odometry), and the slot the RSU's rule
//! ([`rsu::queue::schedule_approaches`]) gives each, sent with the SPaT.

use rsu::queue::{schedule_approaches, Green, Held, QueueParams, Scheduling, Waiting};
use waypoints::Route;

use super::car::Vehicle;
use crate::following::{MIN_GAP_M, TIME_GAP_S};
use crate::glide::GlideParams;
use crate::params::Limits;
use crate::perception::LineSlot;
use crate::signal::{Signal, MAX_GREENS};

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
    /// Scratch: every running car before a stop line.
    waiting: Vec<Waiting>,
}

impl Queues {
    /// Every car's slot at its next stop line, s on the clock at `t_s`
    /// (the lamps then; `conflicting`: some approaches' greens exclude
    /// others'); `None`: no stop ahead, its run over, or no green in the
    /// horizon takes it. The rsu node's rule: [`rsu::queue::schedule_approaches`].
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
        self.waiting.clear();
        let held = &self.held;
        self.waiting
            .extend(vehicles.iter().enumerate().filter_map(|(i, v)| {
                if v.progress.done() {
                    return None;
                }
                let (stop, d) = v.progress.to_stop()?;
                Some(Waiting {
                    lane: v.lane,
                    stop,
                    distance_m: d,
                    v_mps: v.lon.v_mps,
                    held: held[i],
                    car: i,
                })
            }));
        let scheduling = Scheduling {
            params: p,
            car_length_m: length_m,
            conflicting,
            t_s,
        };
        let placed = schedule_approaches(&mut self.waiting, &scheduling, |first, greens| {
            let lamp = vehicles[first.car]
                .groups
                .get(first.stop)
                .and_then(|&g| lamps.get(g))?;
            let mut found = [Green {
                open_s: 0.0,
                close_s: 0.0,
            }; MAX_GREENS];
            let n = lamp.greens_ahead(&mut found);
            greens.extend_from_slice(&found[..n]);
            Some(route.lanes()[first.lane].stops()[first.stop].zone_m)
        });
        for q in placed {
            self.slots[q.car.car] = q.slot.map(|s| LineSlot {
                at_s: s.at_s,
                min_speed_mps: if s.at_speed { q.launch_mps } else { 0.0 },
                ahead: u32::try_from(q.ahead).unwrap_or(u32::MAX),
                behind: u32::try_from(q.behind).unwrap_or(u32::MAX),
            });
            self.held[q.car.car] = q.held;
        }
        &self.slots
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
