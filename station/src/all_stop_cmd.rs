//! `station all-stop set|release`: the operator's all-stop from any
//! terminal on the lot's network (a second laptop, a phone over ssh), the
//! same order the console's `space` sends ([`rsu::all_stop`]). The cars
//! hold to the last order they accepted, so sending for a moment is
//! enough; the command says which cars acknowledged it.

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};
use ros_glue::msg::intersection_msgs::VehicleStatus;

use crate::console::link::AllStopSender;

/// Send the order (`set`: hold; else release) for `for_s` seconds, signed
/// with the lot's secret key `key` if given, and report each car of
/// `cars` that acknowledged it. Passes when every named car did.
///
/// # Errors
/// The key cannot be read, or ROS cannot be joined.
pub fn run(set: bool, key: Option<&Path>, for_s: f64, cars: &[String]) -> Result<bool> {
    if !(for_s.is_finite() && (0.2..=600.0).contains(&for_s)) {
        return Err(anyhow!("--for-s {for_s}: expected 0.2 to 600 seconds"));
    }
    let signer = key
        .map(|k| {
            rsu::auth::keyfile::load_secret(k)
                .map(|s| rsu::auth::Signer::new(s, 0).for_domain(rsu::all_stop::DOMAIN))
                .map_err(|e| anyhow!("--key: {e}"))
        })
        .transpose()?;
    ros_glue::master::default_to_loopback();
    ros_glue::node::init(&format!("all_stop_{}", std::process::id()), false)?;
    let operator = std::env::var("USER").unwrap_or_else(|_| "operator".to_owned());
    let acked = std::sync::Arc::new(std::sync::Mutex::new(std::collections::BTreeMap::new()));
    let subs = cars
        .iter()
        .map(|car| {
            let (a, name) = (std::sync::Arc::clone(&acked), car.clone());
            ros_glue::node::subscribe(&format!("/{car}/status"), 2, move |s: VehicleStatus| {
                if let Ok(mut a) = a.lock() {
                    a.insert(name.clone(), s.all_stop);
                }
            })
        })
        .collect::<Result<Vec<_>>>()
        .context("listening to the cars' status")?;
    let sender = AllStopSender::start(signer, &operator, None)?;
    sender.order(set);
    let start = Instant::now();
    let everyone =
        |a: &std::collections::BTreeMap<String, bool>| cars.iter().all(|c| a.get(c) == Some(&set));
    while start.elapsed() < Duration::from_secs_f64(for_s) {
        std::thread::sleep(Duration::from_millis(100));
    }
    // The cars named: wait a little longer for the last word of each.
    while !cars.is_empty()
        && start.elapsed() < Duration::from_secs_f64(for_s + 5.0)
        && !acked.lock().is_ok_and(|a| everyone(&a))
    {
        std::thread::sleep(Duration::from_millis(100));
    }
    drop(subs);
    let a = acked.lock().map_err(|_| anyhow!("a lock was poisoned"))?;
    let word = if set { "holds" } else { "released" };
    for car in cars {
        match a.get(car) {
            Some(h) if *h == set => println!("{car}: {word}"),
            Some(_) => println!("{car}: NOT {word} (it refused the order, or has not heard it)"),
            None => println!("{car}: no status heard"),
        }
    }
    Ok(everyone(&a))
}
