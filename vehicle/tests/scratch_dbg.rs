use vehicle::experiment::{platoons, LightConfig};
use vehicle::sim::{SimConfig, World};
use vehicle::DriverKind;
#[test]
fn dbg() {
    let course = waypoints::builtin::campus_lot();
    let route = waypoints::Route::new(&course).unwrap();
    let config = LightConfig { green_s: 10.0, red_s: 40.0 };
    let plan = config.plan(&course).unwrap();
    let cfg = SimConfig { record: true, t_max_s: 400.0, max_speed_mps: Some(2.64), ..SimConfig::default() };
    let specs = platoons(&route, DriverKind::Glide, 4, cfg.limits.length_m);
    let mut w = World::new(&course, plan, &specs, cfg).unwrap();
    let mut slots: Vec<Vec<(f64,Option<f64>, Option<f64>)>> = vec![vec![]; 8];
    while !w.done() && w.t_s() < 400.0 { w.step(); for i in 0..8 { let l = w.leader_of(i).map(|l| l.gap_m); slots[i].push((w.t_s(), w.vehicles[i].last.map(|c| c.target_mps), l)); } }
    for i in 0..4usize {
        let v = &w.vehicles[i];
        let tr = &v.trajectory;
        let mut moving = false;
        for (k, s) in tr.iter().enumerate() {
            if s.v_mps > 0.3 { moving = true; }
            if moving && s.v_mps < 0.01 {
                moving = false;
                eprintln!("{} STOP at t={:.1} to_stop={:.1}", v.spec.name, s.t_s, s.to_stop_m);
                for j in (k.saturating_sub(700)..k.saturating_sub(150)).step_by(20) {
                    let s = &tr[j];
                    eprintln!("   t={:.1} v={:.2} to_stop={:.1} lamp={:?} target={:.2} gap={:?}", s.t_s, s.v_mps, s.to_stop_m, s.lamp, s.target_mps, slots[i][j].2);
                }
            }
        }
    }
}
