//! The queue at an approach, as the RSU sees it from the cars' odometry:
//! the cars heading for one stop line in arrival order, and the time each
//! is expected at the line. The RSU gives each a slot: the earliest time it
//! can reach the line (accelerating to the approach's speed and holding
//! it), no sooner than a following headway after the car ahead's slot, and
//! inside a green it can clear before the green ends; a car that cannot
//! clear this green gets a slot in the next. A car that knows its slot can
//! wait or creep and reach the line at speed just then: the platoon
//! crosses on green with no stop. Pure: positions and windows in, slots out.

/// A car heading for the stop line: how far it has to go and how fast it
/// goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approaching {
    /// Along its lane to the stop line, m (0 at the line).
    pub distance_m: f64,
    pub v_mps: f64,
    /// When the green it was given before closes, s from now: the RSU
    /// keeps a car in its green while it can still make it by the car's own
    /// margin ([`QueueParams::hold_margin_s`]), so a car that lags a little
    /// is not sent to the next green when it is already near the line.
    pub held_close_s: Option<f64>,
    /// The slot it was given before, s from now: kept while it still works
    /// (a reservation, as at an autonomous intersection), so that what a
    /// car plans on does not move under it.
    pub held_at_s: Option<f64>,
}

/// A car's slot: when it is expected at the line, and when that green
/// closes, s from now; and whether it must cross at speed
/// ([`QueueParams::launch_mps`]): the car behind it (or this one behind the
/// car ahead) makes the same green only packed that tight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slot {
    pub at_s: f64,
    pub green_close_s: f64,
    pub at_speed: bool,
}

/// How the slots are spaced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QueueParams {
    /// The approach's speed: the most a car drives, m/s.
    pub vmax_mps: f64,
    /// A car's comfortable acceleration, m/s².
    pub accel_mps2: f64,
    /// From one car's slot to the next one's: the car-following time gap,
    /// s, plus the time a car length and the standstill gap (`spacing_m`)
    /// take at the speed the car will cross at (as it goes now, but no
    /// slower than [`QueueParams::launch_mps`]: a car gliding to its slot
    /// speeds up to cross).
    pub headway_s: f64,
    pub spacing_m: f64,
    /// The speed a standing car launches to, m/s.
    pub launch_mps: f64,
    /// A standing car pulls away this long after the car ahead of it has:
    /// its slot is that much later again, s.
    pub startup_s: f64,
    /// A slot is at least this long after its green opens, s.
    pub open_margin_s: f64,
    /// A car newly given a green enters it (or is out of the crossing
    /// zone, see `clear_m`) at least this long before it ends, s.
    pub close_margin_s: f64,
    /// ... and a car kept in the green it was given, this long, s.
    pub hold_margin_s: f64,
    /// What a car must cover past the line before its green ends, m: the
    /// zone and its length where a conflicting approach turns green next
    /// (four-way); 0 where none does (crosswalk: entering on green is
    /// enough).
    pub clear_m: f64,
}

/// A green window, s from now: it opens at `open_s` (≤ 0: open now) and
/// closes at `close_s` (may be infinite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Green {
    pub open_s: f64,
    pub close_s: f64,
}

/// At most this many greens are looked at (a planner's horizon).
pub const MAX_GREENS: usize = 8;

// ANCHOR: greens
/// The green windows of a light from now on, earliest first, into `out`;
/// how many. The light is `state` for `time_left_s` more, then the other
/// state for `next_s`, and the two alternate with period `cycle_s`. A held
/// green (no time left) is one endless window, a held red none; without a
/// cycle only what was announced is known.
pub fn greens(
    state: crate::LightState,
    time_left_s: Option<f64>,
    next_s: Option<f64>,
    cycle_s: Option<f64>,
    out: &mut [Green; MAX_GREENS],
) -> usize {
    use crate::LightState::{Green as G, Red as R};
    match (state, time_left_s, next_s, cycle_s) {
        (G, None, _, _) => {
            out[0] = Green {
                open_s: 0.0,
                close_s: f64::INFINITY,
            };
            1
        }
        (G, Some(left), Some(red), Some(cycle)) => {
            out[0] = Green {
                open_s: 0.0,
                close_s: left,
            };
            for (k, w) in out.iter_mut().enumerate().skip(1) {
                let open = left + red + (k - 1) as f64 * cycle;
                *w = Green {
                    open_s: open,
                    close_s: open + (cycle - red),
                };
            }
            MAX_GREENS
        }
        (R, Some(left), Some(green), Some(cycle)) => {
            for (k, w) in out.iter_mut().enumerate() {
                let open = left + k as f64 * cycle;
                *w = Green {
                    open_s: open,
                    close_s: open + green,
                };
            }
            MAX_GREENS
        }
        (G, Some(left), _, _) => {
            out[0] = Green {
                open_s: 0.0,
                close_s: left,
            };
            1
        }
        // The one green announced, with nothing known after it (a
        // prediction kept within what the last message said).
        (R, Some(left), Some(green), None) => {
            out[0] = Green {
                open_s: left,
                close_s: left + green,
            };
            1
        }
        _ => 0,
    }
}
// ANCHOR_END: greens

/// Slower than this a car stands, m/s.
const STANDING_MPS: f64 = 0.1;

impl QueueParams {
    /// How an RSU spaces automated cars whose top speed is `vmax_mps`:
    /// the cars' following gap (1 s and 2 m at a standstill, plus 0.25 s
    /// of slack: a car behind settles on its gap from above), their 2.63 m
    /// and 0.8 m/s², a launch to 80 % of the top speed 0.3 s after the car
    /// ahead; a slot 1 s into its green, and 2 s before its end (glide's
    /// 0.5 s and 1.5 s of schedule slack: a car that lags its slot still
    /// makes it), 1 s for a car kept in its green. The simulator's RSU and
    /// the rsu node both use it (the vehicle crate checks that these are
    /// its cars' figures).
    #[must_use]
    pub fn automated(vmax_mps: f64) -> Self {
        Self {
            vmax_mps,
            accel_mps2: 0.8,
            headway_s: 1.0 + 0.25,
            spacing_m: CAR_LENGTH_M + 2.0,
            launch_mps: 0.8 * vmax_mps,
            startup_s: 0.3,
            open_margin_s: 1.0,
            close_margin_s: 0.5 + 1.5,
            hold_margin_s: 1.0,
            clear_m: 0.0,
        }
    }

    /// The same for an approach of an intersection whose zone is
    /// `zone_m` long: where a conflicting approach's green follows
    /// (`conflicting`), a car must be out of the zone before its green
    /// ends, and one kept in its green keeps the full margin too; else
    /// entering on green is enough.
    #[must_use]
    pub fn at_zone(&self, zone_m: f64, car_length_m: f64, conflicting: bool) -> Self {
        Self {
            clear_m: if conflicting {
                zone_m + car_length_m
            } else {
                0.0
            },
            hold_margin_s: if conflicting {
                self.close_margin_s
            } else {
                self.hold_margin_s
            },
            ..*self
        }
    }
}

/// The lot's cars' length, m.
pub const CAR_LENGTH_M: f64 = 2.63;

/// How long a car `d` metres from a point, at `v0`, takes to get there
/// accelerating at `a` to `vmax` and holding it, s.
#[must_use]
pub fn earliest_s(d: f64, v0: f64, vmax: f64, a: f64) -> f64 {
    if d <= 0.0 {
        return 0.0;
    }
    let v0 = v0.clamp(0.0, vmax);
    let d_up = (vmax * vmax - v0 * v0) / (2.0 * a);
    if d_up >= d {
        return (-v0 + (v0 * v0 + 2.0 * a * d).sqrt()) / a;
    }
    (vmax - v0) / a + (d - d_up) / vmax
}

// ANCHOR: slots
/// The slot of each car of `cars` (nearest the line first) in the first
/// of `greens` it can make; `None` for a car no green of them takes (and
/// every car behind it). A car goes a following headway at its own speed
/// behind the one ahead; where that misses the green but a headway at
/// [`QueueParams::launch_mps`] makes it, both cross at that speed
/// ([`Slot::at_speed`]).
#[must_use]
pub fn slots(cars: &[Approaching], greens: &[Green], p: &QueueParams) -> Vec<Option<Slot>> {
    let mut out: Vec<Option<Slot>> = Vec::with_capacity(cars.len());
    let mut first_green = 0;
    for car in cars {
        let ahead = match out.last() {
            Some(None) => {
                out.push(None);
                continue;
            }
            Some(Some(s)) => Some(s.at_s),
            None => None,
        };
        let Some((k, slot)) = slot_of(car, ahead, &greens[first_green.min(greens.len())..], p)
        else {
            out.push(None);
            continue;
        };
        let k = first_green + k;
        if slot.at_speed {
            if let Some(Some(a)) = out.last_mut() {
                a.at_speed = true;
            }
        }
        first_green = k;
        out.push(Some(slot));
    }
    out
}
// ANCHOR_END: slots

/// A car's reservation between broadcasts: its slot and when that green
/// closes, s on the RSU's clock (`None`: none given).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Held {
    pub at_s: Option<f64>,
    pub close_s: Option<f64>,
}

/// One approach's cars at `t_s`, nearest the line first (each: distance
/// to the line, speed, the reservation it holds): their slots and their
/// reservations from now on, times on the RSU's clock. [`slots`] at `t_s`.
#[must_use]
pub fn schedule(
    cars: &[(f64, f64, Held)],
    greens: &[Green],
    p: &QueueParams,
    t_s: f64,
) -> Vec<(Option<Slot>, Held)> {
    let now: Vec<Approaching> = cars
        .iter()
        .map(|&(distance_m, v_mps, h)| Approaching {
            distance_m,
            v_mps,
            held_close_s: h.close_s.map(|c| c - t_s),
            held_at_s: h.at_s.map(|a| a - t_s),
        })
        .collect();
    slots(&now, greens, p)
        .into_iter()
        .map(|s| {
            let s = s.map(|s| Slot {
                at_s: t_s + s.at_s,
                green_close_s: t_s + s.green_close_s,
                ..s
            });
            let held = Held {
                at_s: s.map(|s| s.at_s),
                close_s: s.map(|s| s.green_close_s),
            };
            (s, held)
        })
        .collect()
}

/// A car before a stop line, as an RSU knows it: its approach (the lane
/// and which of its stop lines), how far it has to go and how fast it
/// goes, the reservation it holds, and `car`, the caller's index for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waiting {
    pub lane: usize,
    pub stop: usize,
    pub distance_m: f64,
    pub v_mps: f64,
    pub held: Held,
    pub car: usize,
}

/// One car as its approach's queue placed it: the car as it was given,
/// its slot (times on the RSU's clock) and reservation from now on, the
/// speed it crosses at if the slot says at speed, and how many cars of its
/// queue are ahead of it and behind it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    pub car: Waiting,
    pub slot: Option<Slot>,
    pub held: Held,
    pub launch_mps: f64,
    pub ahead: usize,
    pub behind: usize,
}

/// What every approach of an intersection is scheduled with: the slots'
/// spacing, the cars' length (a car clears the zone bumper to bumper),
/// whether some approaches' greens exclude others' (then a car must clear
/// the zone before its green ends), and the RSU's clock, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scheduling<'a> {
    pub params: &'a QueueParams,
    pub car_length_m: f64,
    pub conflicting: bool,
    pub t_s: f64,
}

/// Every approach's queue at once, the one rule the rsu node and the
/// simulator's RSU both follow: `cars` sorted into approaches (lane, then
/// stop line), each nearest its line first, and each approach's cars given
/// their slots by [`schedule`]. `approach` tells an approach (by its
/// first car) its crossing zone's length, m, and fills its greens; `None`:
/// no light is known for it, and its cars are placed nowhere. The result
/// is approach by approach, each nearest the line first.
pub fn schedule_approaches(
    cars: &mut [Waiting],
    s: &Scheduling<'_>,
    mut approach: impl FnMut(&Waiting, &mut Vec<Green>) -> Option<f64>,
) -> Vec<Placed> {
    cars.sort_by(|a, b| {
        (a.lane, a.stop)
            .cmp(&(b.lane, b.stop))
            .then(a.distance_m.total_cmp(&b.distance_m))
    });
    let mut placed = Vec::with_capacity(cars.len());
    let mut greens = Vec::with_capacity(MAX_GREENS);
    for run in cars.chunk_by(|a, b| (a.lane, a.stop) == (b.lane, b.stop)) {
        greens.clear();
        let Some(zone_m) = approach(&run[0], &mut greens) else {
            continue;
        };
        let p = s.params.at_zone(zone_m, s.car_length_m, s.conflicting);
        let queue: Vec<(f64, f64, Held)> = run
            .iter()
            .map(|w| (w.distance_m, w.v_mps, w.held))
            .collect();
        let given = schedule(&queue, &greens, &p, s.t_s);
        let n = run.len();
        placed.extend(
            run.iter()
                .zip(given)
                .enumerate()
                .map(|(k, (w, (slot, held)))| Placed {
                    car: *w,
                    slot,
                    held,
                    launch_mps: p.launch_mps,
                    ahead: k,
                    behind: n - 1 - k,
                }),
        );
    }
    placed
}

/// One car's slot in the first of `greens` it can make behind a car
/// whose slot is `ahead` (s from now), and that green's index.
fn slot_of(
    car: &Approaching,
    ahead: Option<f64>,
    greens: &[Green],
    p: &QueueParams,
) -> Option<(usize, Slot)> {
    let (d, v) = (car.distance_m.max(0.0), car.v_mps);
    let free = earliest_s(d, v, p.vmax_mps, p.accel_mps2);
    // Time from the line to out of the zone, going from here now.
    let clear = earliest_s(d + p.clear_m, v, p.vmax_mps, p.accel_mps2) - free;
    let launch = p.launch_mps.max(0.1);
    let (own, fast) = if v < STANDING_MPS {
        // A standing car launches to speed in any case.
        let g = p.headway_s + p.spacing_m / launch + p.startup_s;
        (g, g)
    } else {
        (
            p.headway_s + p.spacing_m / v.clamp(MIN_CROSSING_MPS, p.vmax_mps.max(MIN_CROSSING_MPS)),
            p.headway_s + p.spacing_m / v.clamp(launch, p.vmax_mps.max(launch)),
        )
    };
    let held = |g: &Green| {
        car.held_close_s.is_some_and(|c| {
            (c - g.close_s).abs() < HELD_MATCH_S || (c.is_infinite() && g.close_s.is_infinite())
        })
    };
    greens.iter().enumerate().find_map(|(k, g)| {
        let opens = if g.open_s <= 0.0 {
            0.0
        } else {
            g.open_s + p.open_margin_s
        };
        let margin = if held(g) {
            p.hold_margin_s
        } else {
            p.close_margin_s
        };
        let fits = |t: f64| t + clear <= g.close_s - margin;
        let at = |gap: f64| ahead.map_or(free, |a| free.max(a + gap)).max(opens);
        let slot = |at_s: f64, at_speed: bool| Slot {
            at_s,
            green_close_s: g.close_s,
            at_speed,
        };
        let (slow, quick) = (at(own), at(fast));
        // Its reservation, if it still works in this green.
        if let Some(h) = car.held_at_s.filter(|_| held(g)) {
            if h >= free - 1e-9 && h >= quick - 1e-9 && h >= opens - 1e-9 && fits(h) {
                return Some((k, slot(h, h < slow - 1e-9)));
            }
        }
        if fits(slow) {
            Some((k, slot(slow, false)))
        } else if fits(quick) {
            Some((k, slot(quick, quick < slow)))
        } else {
            None
        }
    })
}

/// A moving car's headway is reckoned at no less than this speed, m/s (a
/// crawl speeds up before its line).
const MIN_CROSSING_MPS: f64 = 0.5;

/// A green whose end is within this of a car's held one is that green, s.
const HELD_MATCH_S: f64 = 0.5;

#[cfg(test)]
mod tests {
    use super::*;

    /// The lot's approach: 2.64 m/s, 0.8 m/s², a 3 s headway, an 8.4 m
    /// zone and a 2.63 m car.
    fn lot() -> QueueParams {
        QueueParams {
            vmax_mps: 2.64,
            accel_mps2: 0.8,
            headway_s: 1.25,
            spacing_m: 2.63 + 2.0,
            launch_mps: 2.64,
            startup_s: 0.0,
            open_margin_s: 1.0,
            close_margin_s: 0.5,
            hold_margin_s: 0.5,
            clear_m: 8.4 + 2.63,
        }
    }

    fn queue(n: usize) -> Vec<Approaching> {
        (0..n)
            .map(|k| Approaching {
                distance_m: 1.0 + 6.6 * k as f64,
                v_mps: 0.0,
                held_close_s: None,
                held_at_s: None,
            })
            .collect()
    }

    /// Cars given in any order are queued by approach, nearest first, each
    /// approach scheduled as [`schedule`] schedules it alone; an approach
    /// with no light known places no car.
    #[test]
    fn every_approach_is_scheduled_alone_nearest_first() {
        let green = [Green {
            open_s: 5.0,
            close_s: 15.0,
        }];
        let car = |car: usize, lane: usize, distance_m: f64| Waiting {
            lane,
            stop: 0,
            distance_m,
            v_mps: 0.0,
            held: Held::default(),
            car,
        };
        let mut cars = [
            car(0, 0, 13.0),
            car(1, 1, 1.0),
            car(2, 0, 1.0),
            car(3, 2, 2.0),
            car(4, 0, 7.0),
        ];
        let p = lot();
        let s = Scheduling {
            params: &p,
            car_length_m: CAR_LENGTH_M,
            conflicting: true,
            t_s: 100.0,
        };
        let placed = schedule_approaches(&mut cars, &s, |first, greens| {
            greens.extend_from_slice(&green);
            (first.lane != 1).then_some(8.3 + f64::from(u8::try_from(first.lane).unwrap()))
        });
        let order: Vec<(usize, usize, usize)> = placed
            .iter()
            .map(|q| (q.car.car, q.ahead, q.behind))
            .collect();
        assert_eq!(order, [(2, 0, 2), (4, 1, 1), (0, 2, 0), (3, 0, 0)]);
        let alone = schedule(
            &[
                (1.0, 0.0, Held::default()),
                (7.0, 0.0, Held::default()),
                (13.0, 0.0, Held::default()),
            ],
            &green,
            &p.at_zone(8.3, CAR_LENGTH_M, true),
            100.0,
        );
        for (q, (slot, held)) in placed.iter().zip(&alone) {
            assert_eq!((q.slot, q.held), (*slot, *held));
        }
        assert!(
            placed[0].slot.is_some_and(|x| x.at_s >= 105.0),
            "{placed:?}"
        );
        assert_eq!(
            placed[3].launch_mps,
            p.at_zone(10.3, CAR_LENGTH_M, true).launch_mps
        );
    }

    #[test]
    fn a_standing_queue_fills_a_short_green_then_the_next() {
        // Red for 30 s more, then 10 s green every 50 s.
        let greens = [
            Green {
                open_s: 30.0,
                close_s: 40.0,
            },
            Green {
                open_s: 80.0,
                close_s: 90.0,
            },
        ];
        let s = slots(&queue(4), &greens, &lot());
        // Standing cars launch to speed: each is at speed.
        let fast: Vec<bool> = s.iter().map(|x| x.is_some_and(|x| !x.at_speed)).collect();
        assert_eq!(fast, [true; 4], "standing: no packing needed");
        let s: Vec<f64> = s.into_iter().map(|x| x.expect("a slot").at_s).collect();
        assert!((s[0] - 31.0).abs() < 1e-9, "{s:?}");
        assert!((s[1] - 34.0).abs() < 0.01, "a headway behind: {s:?}");
        // The third cannot clear the zone by 39.5 s: the next green.
        assert!((s[2] - 81.0).abs() < 1e-9, "{s:?}");
        assert!((s[3] - 84.0).abs() < 0.01, "{s:?}");
    }

    #[test]
    fn slots_keep_arrival_order_and_a_headway_and_never_precede_a_free_arrival() {
        let greens = [Green {
            open_s: -5.0,
            close_s: f64::INFINITY,
        }];
        let cars = [
            Approaching {
                distance_m: 30.0,
                v_mps: 2.6,
                held_close_s: None,
                held_at_s: None,
            },
            Approaching {
                distance_m: 32.0,
                v_mps: 2.6,
                held_close_s: None,
                held_at_s: None,
            },
            Approaching {
                distance_m: 90.0,
                v_mps: 2.0,
                held_close_s: None,
                held_at_s: None,
            },
        ];
        let p = lot();
        let s: Vec<f64> = slots(&cars, &greens, &p)
            .into_iter()
            .map(|x| x.expect("a slot").at_s)
            .collect();
        for (k, c) in cars.iter().enumerate() {
            assert!(s[k] >= earliest_s(c.distance_m, c.v_mps, p.vmax_mps, p.accel_mps2) - 1e-9);
        }
        assert!(s[1] - s[0] >= p.headway_s - 1e-9, "{s:?}");
        assert!(s[2] > s[1], "{s:?}");
    }

    #[test]
    fn a_schedule_keeps_each_reservation_on_the_rsus_clock() {
        let cars: Vec<(f64, f64, Held)> = queue(2)
            .iter()
            .map(|c| (c.distance_m, c.v_mps, Held::default()))
            .collect();
        let green = |open_s: f64| Green {
            open_s,
            close_s: open_s + 10.0,
        };
        let first = schedule(&cars, &[green(30.0)], &lot(), 100.0);
        let at = first[0].0.expect("a slot").at_s;
        assert!((at - 131.0).abs() < 1e-9, "{first:?}");
        assert_eq!(
            first[0].1,
            Held {
                at_s: Some(at),
                close_s: Some(140.0)
            }
        );
        // A second on, with what they hold: the same slots.
        let held: Vec<_> = cars
            .iter()
            .zip(&first)
            .map(|(c, (_, h))| (c.0, c.1, *h))
            .collect();
        let second = schedule(&held, &[green(29.0)], &lot(), 101.0);
        for (a, b) in first.iter().zip(&second) {
            let (a, b) = (a.0.expect("a slot").at_s, b.0.expect("a slot").at_s);
            assert!((a - b).abs() < 1e-9, "{a} then {b}");
        }
    }

    #[test]
    fn a_car_no_green_takes_has_no_slot_nor_does_any_behind_it() {
        let greens = [Green {
            open_s: 10.0,
            close_s: 17.0,
        }];
        let s = slots(&queue(3), &greens, &lot());
        assert!(s[0].is_some());
        assert_eq!(&s[1..], &[None, None], "{s:?}");
    }

    #[test]
    fn a_car_kept_in_its_green_keeps_it_by_the_lax_margin() {
        let greens = [
            Green {
                open_s: -5.0,
                close_s: 5.0,
            },
            Green {
                open_s: 45.0,
                close_s: 55.0,
            },
        ];
        // Crosswalk: entering on green is enough.
        let p = QueueParams {
            close_margin_s: 2.0,
            clear_m: 0.0,
            ..lot()
        };
        // 8 m out at 2.3 m/s: at the line in 3.5 s, 1.5 s before the end.
        let mut car = Approaching {
            distance_m: 8.0,
            v_mps: 2.3,
            held_close_s: None,
            held_at_s: None,
        };
        let new = slots(&[car], &greens, &p)[0].expect("a slot");
        assert!(new.at_s > 45.0, "new: the next green ({new:?})");
        car.held_close_s = Some(5.0);
        let held = slots(&[car], &greens, &p)[0].expect("a slot");
        assert!(held.at_s < 5.0, "held: this one ({held:?})");
    }
}
