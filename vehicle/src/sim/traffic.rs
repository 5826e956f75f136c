//! The traffic between cars: each lane's order and each car's leader, car
//! following on top of a driver's command (the IDM, the start-up delay in
//! a queue, a crossing zone kept clear), conflicting approaches, and the
//! collision count.

use rsu::SignalPlan;
use waypoints::Route;

use super::car::{ahead_m, Kin, Vehicle, MOVING_MPS};
use super::config::SimError;
use crate::dynamics::{braking_needed, stopping};
use crate::following::{Leader, QUEUE_GAP_M};
use crate::params::Limits;
use crate::perception::Perception;
use crate::signal::LightView;

/// A car ahead slower than this, too close beyond a stop line, blocks the
/// crossing zone for the car behind, m/s (one pulling away does not).
const BOX_BLOCKED_MPS: f64 = 0.5;

/// Call `f(me, ahead)` for each car of `order` (sorted along a lane) and
/// the car ahead of it; on a loop the last one's is the first.
pub(super) fn for_each_pair(order: &[usize], closed: bool, mut f: impl FnMut(usize, usize)) {
    let n = order.len();
    for k in 0..n {
        if k + 1 < n {
            f(order[k], order[k + 1]);
        } else if closed && n > 1 {
            f(order[k], order[0]);
        }
    }
}

/// Per signal group of `plan`, the other groups whose stops share an
/// intersection with one of its stops on `route`.
pub(super) fn neighbours(route: &Route, plan: &SignalPlan) -> Vec<Vec<usize>> {
    let groups = plan.groups();
    let index = |name: &str| groups.iter().position(|g| g == name);
    let stops: Vec<(usize, usize)> = route
        .lanes()
        .iter()
        .flat_map(|l| l.stops().iter())
        .filter_map(|st| Some((st.intersection, index(&st.signal_group)?)))
        .collect();
    (0..groups.len())
        .map(|g| {
            let mut out: Vec<usize> = stops
                .iter()
                .filter(|&&(x, h)| h != g && stops.iter().any(|&(y, k)| k == g && y == x))
                .map(|&(_, h)| h)
                .collect();
            out.sort_unstable();
            out.dedup();
            out
        })
        .collect()
}

/// Car following on top of the driver's acceleration `a`: the IDM's
/// interaction with the car ahead, the start-up delay in a queue, and no
/// entering a crossing zone that the car ahead leaves no room beyond.
pub(super) fn follow(
    veh: &Vehicle,
    leader: Option<(Leader, Option<f64>)>,
    p: &Perception,
    mut a: f64,
    lim: &Limits,
) -> f64 {
    let Some((l, since)) = leader else {
        return a;
    };
    let v = veh.lon.v_mps;
    a = a.min(veh.idm.following(v, &l, lim.max_brake_mps2));
    // In a queue, it pulls away a start-up delay after the car ahead did.
    let queued = v < MOVING_MPS && l.gap_m < QUEUE_GAP_M + 1.0;
    if queued && since.is_none_or(|t0| p.t_s < t0 + veh.idm.startup_s) {
        a = a.min(0.0);
    }
    // Keep the box clear: no entering a crossing zone while the car ahead
    // stands (or crawls) too close beyond the line to leave room past it.
    if let Some(stop) = p.stop {
        let room = l.gap_m - stop.distance_m;
        // Before a conflicting approach's green, a leader slower than the
        // clearing speed blocks it too: behind it this car could not clear.
        let slow = if p.conflict_green_s.is_some() {
            crate::perception::CLEARING_MPS
        } else {
            BOX_BLOCKED_MPS
        };
        let blocked = room < stop.zone_m + lim.length_m + veh.idm.min_gap_m
            && l.v_mps < slow
            && !p.clearing
            && stop.distance_m > 0.0;
        let can_stop = braking_needed(v, stop.distance_m) <= lim.max_brake_mps2;
        if blocked && can_stop && stop.distance_m < 30.0 {
            a = a.min(stopping(v, stop.distance_m, lim).max(-lim.max_brake_mps2));
        }
    }
    a
}

/// Cars placed on top of one another are refused: car following cannot
/// untangle them (a simulation of ghosts is not one of traffic).
pub(super) fn check_overlaps(
    route: &Route,
    vehicles: &[Vehicle],
    length_m: f64,
) -> Result<(), SimError> {
    for (li, lane) in route.lanes().iter().enumerate() {
        let mut on: Vec<&Vehicle> = vehicles.iter().filter(|v| v.lane == li).collect();
        if on.len() < 2 {
            continue;
        }
        on.sort_by(|a, b| a.tracker.progress_m().total_cmp(&b.tracker.progress_m()));
        let n = on.len();
        let closed = lane.line.closed();
        for k in 0..n {
            let (me, ahead) = match (k + 1 < n, closed) {
                (true, _) => (on[k], on[k + 1]),
                (false, true) => (on[k], on[0]),
                (false, false) => continue,
            };
            let mut d = ahead.tracker.progress_m() - me.tracker.progress_m();
            if closed {
                d = d.rem_euclid(lane.length_m());
            }
            if d < length_m {
                return Err(SimError::Overlap {
                    a: me.spec.name.clone(),
                    b: ahead.spec.name.clone(),
                    lane: lane.name.clone(),
                    gap_m: d - length_m,
                    length_m,
                });
            }
        }
    }
    Ok(())
}

/// Which signal groups of `plan` conflict (row-major, n × n): declared
/// conflicts, and in four-way mode every pair of different groups.
pub(super) fn conflict_table(plan: &SignalPlan) -> Vec<bool> {
    let n = plan.groups().len();
    let four_way = plan.mode() == rsu::Mode::FourWay;
    (0..n * n)
        .map(|k| {
            let (a, b) = (k / n, k % n);
            a != b && (four_way || plan.conflict(a, b))
        })
        .collect()
}

/// What the traffic phase keeps between steps: each lane's order, each
/// car's leader and what it reads of every car, the conflicting groups,
/// and who overlapped whom (scratch space kept for its allocations).
#[derive(Debug)]
pub(super) struct Traffic {
    /// Per lane, its cars still running, in order along it (rebuilt each
    /// step; kept for its allocation).
    order: Vec<Vec<usize>>,
    /// Per car, the car ahead at the step's start, and since when that one
    /// has been moving.
    leaders: Vec<Option<(Leader, Option<f64>)>>,
    /// Per pair of signal groups (row-major), whether they conflict: never
    /// green together, so their cars may never share an intersection.
    conflicts: Vec<bool>,
    /// Cars in a crossing zone (scratch): (intersection, group, car).
    in_zones: Vec<(usize, usize, usize)>,
    /// Per car, what car following and the collision count read.
    kin: Vec<Kin>,
    /// Per car, whether it overlaps another at this step (scratch).
    hit: Vec<bool>,
    /// Per car, whether it overlapped another at the last step.
    colliding: Vec<bool>,
    /// Per signal group, the other groups of its intersections.
    neighbours: Vec<Vec<usize>>,
}

impl Traffic {
    /// The traffic of `vehicles` on `route` under `plan`.
    pub(super) fn new(route: &Route, plan: &SignalPlan, vehicles: &[Vehicle]) -> Self {
        let n = vehicles.len();
        Self {
            order: vec![Vec::new(); route.lanes().len()],
            leaders: vec![None; n],
            conflicts: conflict_table(plan),
            in_zones: Vec::new(),
            kin: vehicles.iter().map(|v| Kin::of(v, route)).collect(),
            hit: Vec::new(),
            colliding: vec![false; n],
            neighbours: neighbours(route, plan),
        }
    }

    /// A new plan's conflicts join the old ones' (both hold until the new
    /// plan takes effect).
    pub(super) fn add_conflicts(&mut self, plan: &SignalPlan) {
        for (c, new) in self.conflicts.iter_mut().zip(conflict_table(plan)) {
            *c |= new;
        }
    }

    /// Some signal groups conflict (never green together).
    pub(super) fn any_conflict(&self) -> bool {
        self.conflicts.iter().any(|&c| c)
    }

    /// Car `i` has moved: what the others read of it now.
    pub(super) fn moved(&mut self, i: usize, v: &Vehicle, route: &Route) {
        self.kin[i] = Kin::of(v, route);
    }

    /// The car ahead of car `i` at the step's start, and since when it has
    /// been moving.
    pub(super) fn leader(&self, i: usize) -> Option<(Leader, Option<f64>)> {
        self.leaders.get(i).copied().flatten()
    }

    /// Per signal group, how long until a crossing approach turns green,
    /// from what the radio says now ([`crate::perception::conflict_green_s`]).
    pub(super) fn conflicts_heard(&self, heard: &[LightView]) -> Vec<Option<f64>> {
        (0..self.neighbours.len())
            .map(|g| {
                let mine = heard.get(g).and_then(|v| v.signal);
                crate::perception::conflict_green_s(
                    mine.as_ref(),
                    self.neighbours[g]
                        .iter()
                        .map(|&h| heard.get(h).and_then(|v| v.signal)),
                )
            })
            .collect()
    }

    /// Each lane's running cars in order along it, and each car's leader
    /// (from the compact [`Kin`] of every car, not the cars themselves).
    pub(super) fn find_leaders(&mut self, route: &Route, length: f64) {
        for o in &mut self.order {
            o.clear();
        }
        for (i, k) in self.kin.iter().enumerate() {
            if !k.done {
                self.order[k.lane].push(i);
            }
        }
        let kin = &self.kin;
        self.leaders.iter_mut().for_each(|l| *l = None);
        for (lane, order) in route.lanes().iter().zip(&mut self.order) {
            // Cars do not overtake: the order only changes when one passes
            // the lap's start (and then it is nearly sorted).
            let by_place =
                |a: &usize, b: &usize| kin[*a].s_m.total_cmp(&kin[*b].s_m).then(a.cmp(b));
            if !order.is_sorted_by(|a, b| by_place(a, b).is_le()) {
                // A car passed the lap's start: the same ring, turned.
                let first = (0..order.len())
                    .min_by(|&x, &y| by_place(&order[x], &order[y]))
                    .unwrap_or(0);
                order.rotate_left(first);
                if !order.is_sorted_by(|a, b| by_place(a, b).is_le()) {
                    order.sort_by(by_place);
                }
            }
            let closed = lane.line.closed();
            let lap = lane.length_m();
            for_each_pair(order, closed, |me, ahead| {
                let l = &kin[ahead];
                self.leaders[me] = Some((
                    Leader {
                        gap_m: ahead_m(kin[me].s_m, l.s_m, closed, lap) - length,
                        v_mps: l.v_mps,
                        standing: l.v_mps < MOVING_MPS,
                    },
                    l.moving_since_s,
                ));
            });
        }
    }

    /// Count the collisions of the step just made: a car overlapping the
    /// one ahead of it, and cars of conflicting approaches in the same
    /// intersection's zone.
    pub(super) fn count_collisions(
        &mut self,
        route: &Route,
        length: f64,
        groups: usize,
        vehicles: &mut [Vehicle],
    ) {
        let kin = &self.kin;
        let hit = &mut self.hit;
        hit.clear();
        hit.resize(kin.len(), false);
        for (lane, order) in route.lanes().iter().zip(&self.order) {
            let closed = lane.line.closed();
            let lap = lane.length_m();
            for_each_pair(order, closed, |me, ahead| {
                let (f, l) = (&kin[me], &kin[ahead]);
                if !(l.done || f.done) && ahead_m(f.s_m, l.s_m, closed, lap) < length {
                    hit[me] = true;
                    hit[ahead] = true;
                }
            });
        }
        self.in_zones.clear();
        // Without conflicting groups (crosswalk mode) no zone is shared
        // wrongly.
        let any_conflict = self.conflicts.iter().any(|&c| c);
        self.in_zones.extend(
            kin.iter()
                .take(if any_conflict { kin.len() } else { 0 })
                .enumerate()
                .filter(|(_, k)| !k.done)
                .filter_map(|(i, k)| k.zone.map(|(x, g)| (x, g, i))),
        );
        for (a, &(xa, ga, ia)) in self.in_zones.iter().enumerate() {
            for &(xb, gb, ib) in &self.in_zones[a + 1..] {
                if xa == xb && self.conflicts.get(ga * groups + gb) == Some(&true) {
                    hit[ia] = true;
                    hit[ib] = true;
                }
            }
        }
        for (i, (&h, was)) in hit.iter().zip(&mut self.colliding).enumerate() {
            if h && !*was {
                vehicles[i].collisions += 1;
            }
            *was = h;
        }
    }
}
