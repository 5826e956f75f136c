//! The operator's all-stop as the rsu node takes it: heard, checked, and
//! applied to the light it sends and shows.

/// The snapshot as the operator's all-stop leaves it: all-red on the air
/// and on the lamps while it holds (the plan runs on underneath); the
/// lamps set and the change logged when it starts or ends.
pub(super) fn all_stop_applied(
    spat: crate::Spat,
    hold: &std::sync::Mutex<crate::all_stop::Hold>,
    held: &mut bool,
    boards: &mut super::Boards,
) -> crate::Spat {
    let holds = hold.lock().is_ok_and(|h| h.holding());
    let spat = if holds { spat.all_red() } else { spat };
    if holds != *held {
        *held = holds;
        boards.set_lights(&spat);
        if holds {
            tracing::warn!("ALL-STOP: every approach red until the operator releases it");
        } else {
            tracing::info!("all-stop released: the plan's lights again");
        }
    }
    spat
}

/// The operator's all-stop ([`crate::all_stop::TOPIC`]) into `hold`,
/// checked with the RSU's own key when it signs (the lot key signs both),
/// its stamp against this machine's wall clock.
pub(super) fn listen_to_all_stop(
    hold: &std::sync::Arc<std::sync::Mutex<crate::all_stop::Hold>>,
) -> anyhow::Result<rosrust::Subscriber> {
    let h = std::sync::Arc::clone(hold);
    ros_glue::node::subscribe(
        crate::all_stop::TOPIC,
        4,
        move |m: ros_glue::msg::intersection_msgs::AllStop| {
            let order = crate::all_stop::Order {
                set: m.set,
                seq: m.auth_seq,
                stamp_ns: m.header.stamp.nanos(),
                operator: m.operator.clone(),
            };
            let now_s = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0.0, |d| d.as_secs_f64());
            if let Ok(mut h) = h.lock() {
                if let Err(why) = h.hear(&order, &m.key_id, &m.signature, now_s) {
                    let n = h.counts().refused_total();
                    if n == 1 || n % 50 == 0 {
                        tracing::warn!(%why, refused = n, "all-stop order refused");
                    }
                }
            }
        },
    )
}
