//! Lesson 15: following the car ahead (the Intelligent Driver Model).
//!
//! A platoon reaches the light: every car but the first has a leader. The
//! Intelligent Driver Model (Treiber, Hennecke and Helbing 2000) gives one
//! acceleration for all of it: on a free road `a·(1 − (v/v₀)⁴)`, with a
//! leader `a·(1 − (v/v₀)⁴ − (s*/s)²)`, where `s` is the gap (bumper to
//! bumper) and `s*` the gap the driver wants:
//! `s* = s₀ + max(0, v·T + v·Δv / (2·√(a·b)))`, `Δv` this car's speed minus
//! the leader's. Far behind, a car drives as if alone; at the desired gap
//! it holds its leader's speed; closing fast it brakes hard, as it must.
//!
//! Fill in `desired_gap_m` and `accel`, then `station lesson run 15`.

/// One car's IDM parameters (Treiber and Kesting 2013, city traffic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Idm {
    /// Desired speed `v₀`, m/s.
    pub v0_mps: f64,
    /// Maximum acceleration `a`, m/s².
    pub a_mps2: f64,
    /// Comfortable deceleration `b`, m/s².
    pub b_mps2: f64,
    /// Desired time gap `T`, s.
    pub time_gap_s: f64,
    /// Minimum gap at standstill `s₀`, m.
    pub s0_m: f64,
}

impl Default for Idm {
    fn default() -> Self {
        Self { v0_mps: 11.1, a_mps2: 1.0, b_mps2: 1.5, time_gap_s: 1.0, s0_m: 2.0 }
    }
}

/// The car ahead: the gap to its rear, m, and its speed, m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ahead {
    pub gap_m: f64,
    pub v_mps: f64,
}

// ANCHOR: exercise
impl Idm {
    /// The gap the driver wants at speed `v`, closing at `dv` (own speed
    /// minus the leader's), m.
    pub fn desired_gap_m(&self, v: f64, dv: f64) -> f64 {
        let braking = v * dv / (2.0 * (self.a_mps2 * self.b_mps2).sqrt());
        self.s0_m + (v * self.time_gap_s + braking).max(0.0)
    }

    /// The IDM acceleration at speed `v` with `ahead` (none: a free road),
    /// m/s².
    pub fn accel(&self, v: f64, ahead: Option<Ahead>) -> f64 {
        let free = 1.0 - (v / self.v0_mps).powi(4);
        let held = ahead.map_or(0.0, |l| {
            let ratio = self.desired_gap_m(v, v - l.v_mps) / l.gap_m;
            ratio * ratio
        });
        self.a_mps2 * (free - held)
    }
}
// ANCHOR_END: exercise

fn main() {
    // The station's judge calls these; nothing else of the program is read.
    // The model travels as (v0, a, b, time gap, s0), the car ahead as (gap, v).
    type Params = (f64, f64, f64, f64, f64);
    let idm = |(v0_mps, a_mps2, b_mps2, time_gap_s, s0_m): Params| Idm {
        v0_mps,
        a_mps2,
        b_mps2,
        time_gap_s,
        s0_m,
    };
    lessons::subject::serve(|name, call| match name {
        "desired_gap_m" => call.answer(|(m, v, dv): (Params, _, _)| idm(m).desired_gap_m(v, dv)),
        "accel" => call.answer(|(m, v, ahead): (Params, _, Option<(f64, f64)>)| {
            idm(m).accel(v, ahead.map(|(gap_m, v_mps)| Ahead { gap_m, v_mps }))
        }),
        _ => call.unknown(),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn on_a_free_road_it_accelerates_to_its_desired_speed() {
        let idm = Idm::default();
        let a = idm.accel(0.0, None);
        assert!((a - 1.0).abs() < 1e-12, "standing on a free road: expected a = 1 m/s², got {a}");
        let a = idm.accel(11.1, None);
        assert!(a.abs() < 1e-12, "at v₀ on a free road: expected 0, got {a}: the free term is 1 − (v/v₀)⁴");
        let a = idm.accel(5.55, None);
        assert!((a - 0.9375).abs() < 1e-12, "at half of v₀: 1 − 0.5⁴ = 0.9375 m/s², got {a}");
    }

    #[test]
    fn the_desired_gap_grows_with_speed_and_closing() {
        let idm = Idm::default();
        let s = idm.desired_gap_m(0.0, 0.0);
        assert!((s - 2.0).abs() < 1e-12, "standing: the desired gap is s₀ = 2 m, got {s}");
        let s = idm.desired_gap_m(10.0, 0.0);
        assert!((s - 12.0).abs() < 1e-12, "at 10 m/s behind a car as fast: s₀ + v·T = 12 m, got {s}");
        let s = idm.desired_gap_m(10.0, 2.0);
        let want = 12.0 + 20.0 / (2.0 * 1.5_f64.sqrt());
        assert!((s - want).abs() < 1e-9, "closing at 2 m/s: 12 + v·Δv/(2√(ab)) = {want:.3} m, got {s}");
        let cautious = Idm { time_gap_s: 1.5, ..Idm::default() };
        let s = cautious.desired_gap_m(10.0, 0.0);
        assert!((s - 17.0).abs() < 1e-12, "a 1.5 s time gap at 10 m/s: s₀ + v·T = 17 m, got {s}");
        let s = idm.desired_gap_m(2.0, -30.0);
        assert!(
            (s - 2.0).abs() < 1e-12,
            "a leader pulling away fast: the extra gap never goes negative (max(0, …)): expected s₀ = 2 m, got {s}"
        );
    }

    #[test]
    fn it_holds_its_leaders_speed_at_the_desired_gap_and_brakes_when_closer() {
        let idm = Idm::default();
        let v = 5.0;
        // At the gap where (s*/s)² equals the free term, it keeps its speed.
        let free = 1.0 - (v / idm.v0_mps).powi(4);
        let gap = idm.desired_gap_m(v, 0.0) / free.sqrt();
        let a = idm.accel(v, Some(Ahead { gap_m: gap, v_mps: v }));
        assert!(a.abs() < 1e-9, "at its equilibrium gap {gap:.2} m behind a car as fast: expected 0, got {a}");
        let a = idm.accel(v, Some(Ahead { gap_m: 4.0, v_mps: 0.0 }));
        assert!(a < -1.5, "5 m/s, 4 m behind a standing car: it must brake harder than b, got {a} m/s²");
        let a = idm.accel(0.0, Some(Ahead { gap_m: 2.0, v_mps: 0.0 }));
        assert!(a.abs() < 1e-12, "standing s₀ behind a standing car: expected 0 (it neither creeps nor backs), got {a}");
    }

    #[test]
    fn it_is_the_projects_car_following() {
        let lim = vehicle::params::Limits::default();
        let ours = vehicle::following::Idm::automated(&lim);
        let yours = Idm {
            v0_mps: 3.0,
            a_mps2: ours.accel_mps2,
            b_mps2: ours.brake_mps2,
            time_gap_s: ours.time_gap_s,
            s0_m: ours.min_gap_m,
        };
        for (v, gap, vl) in [(0.0, 10.0, 0.0), (2.0, 5.0, 1.0), (3.0, 30.0, 3.0), (1.0, 2.5, 2.0)] {
            let leader = vehicle::following::Leader { gap_m: gap, v_mps: vl, standing: vl == 0.0 };
            let (want, got) = (ours.accel(v, 3.0, Some(&leader)), yours.accel(v, Some(Ahead { gap_m: gap, v_mps: vl })));
            assert!(
                (want - got).abs() < 1e-9,
                "v {v} m/s, {gap} m behind a car at {vl} m/s: the project's IDM says {want:.4} m/s², yours {got:.4}"
            );
        }
    }

    proptest! {
        /// Behind a leader that speeds up and brakes as it likes (up to
        /// 3 m/s² either way, never backwards), a car on the IDM never hits
        /// it: braking is limited to 9 m/s², as a car's tyres are.
        #[test]
        fn it_never_hits_its_leader(
            start_gap in 5.0f64..40.0,
            v in 0.0f64..11.0,
            moves in proptest::collection::vec(-3.0f64..3.0, 40..80),
        ) {
            let idm = Idm::default();
            let dt = 0.1;
            let (mut gap, mut v_me, mut v_lead) = (start_gap, v, v);
            for (k, &a_lead) in moves.iter().enumerate() {
                for _ in 0..10 {
                    let a_me = idm.accel(v_me, Some(Ahead { gap_m: gap, v_mps: v_lead })).clamp(-9.0, idm.a_mps2);
                    let (old_me, old_lead) = (v_me, v_lead);
                    v_lead = (v_lead + a_lead * dt).clamp(0.0, 11.1);
                    v_me = (v_me + a_me * dt).max(0.0);
                    gap += (old_lead + v_lead) / 2.0 * dt - (old_me + v_me) / 2.0 * dt;
                    prop_assert!(gap > 0.0, "the follower hit its leader {} s in (gap {:.2} m, {:.2} vs {:.2} m/s)", k, gap, v_me, v_lead);
                }
            }
        }
    }
}
