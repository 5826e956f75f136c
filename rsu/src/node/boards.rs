//! The light boards the rsu node serves over rosserial (TCP or serial),
//! each lamp set from the SPaT, and their links' status on `~light_link`.

use std::sync::Arc;
use std::time::Duration;

use anyhow::Result;
use ros_glue::msg::intersection_msgs::LightLink as LightLinkMsg;
use ros_glue::msg::std_msgs;
use ros_glue::node::publish_latched;

use super::Args;
use crate::light_link::{LightLink, RosNow, Transport};
use crate::rosserial::LinkState;

/// The light boards the node serves, and their status topic.
pub(super) struct Boards {
    links: Vec<LightLink>,
    publisher: Option<rosrust::Publisher<LightLinkMsg>>,
    last: Vec<Option<(LinkState, Vec<String>)>>,
    last_sent: Option<Duration>,
}

/// The board links' status goes out this often, and at every change.
const LINK_STATUS_EVERY: Duration = Duration::from_secs(1);

impl Boards {
    /// The links the arguments ask for (checked before any ROS traffic).
    pub(super) fn transports(a: &Args) -> Result<Vec<Transport>> {
        let mut t: Vec<Transport> = a.rosserial_tcp.map(Transport::Tcp).into_iter().collect();
        if let Some(spec) = &a.rosserial_serial {
            t.push(Transport::serial(spec)?);
        }
        Ok(t)
    }

    pub(super) fn start(transports: Vec<Transport>, groups: &[String]) -> Result<Self> {
        let ros_now: RosNow =
            Arc::new(|| Duration::from_nanos(u64::try_from(rosrust::now().nanos()).unwrap_or(0)));
        let links = transports
            .into_iter()
            .map(|t| LightLink::start(&t, groups, Arc::clone(&ros_now)))
            .collect::<Result<Vec<_>>>()?;
        let publisher = if links.is_empty() {
            None
        } else {
            Some(publish_latched::<LightLinkMsg>("~light_link", 10)?)
        };
        Ok(Self {
            last: vec![None; links.len()],
            links,
            publisher,
            last_sent: None,
        })
    }

    pub(super) fn set_lights(&self, spat: &crate::Spat) {
        for l in &self.links {
            l.set_lights(
                spat.groups
                    .iter()
                    .map(|g| (g.name.as_str(), g.state.is_green())),
            );
        }
    }

    pub(super) fn report(&mut self, now: Duration) {
        let Some(publisher) = &self.publisher else {
            return;
        };
        let due = self
            .last_sent
            .is_none_or(|t| now.saturating_sub(t) >= LINK_STATUS_EVERY);
        for (link, last) in self.links.iter().zip(&mut self.last) {
            let st = link.status();
            let key = Some((st.state, st.serving.clone()));
            if !due && *last == key {
                continue;
            }
            if last.as_ref().map(|k| k.0) != Some(st.state) {
                tracing::info!(transport = %link.transport(), state = st.state.name(), "light board link");
            }
            *last = key;
            let msg = LightLinkMsg {
                header: std_msgs::Header {
                    stamp: rosrust::now(),
                    ..Default::default()
                },
                transport: link.transport().to_string(),
                state: st.state.name().to_owned(),
                last_frame_age_s: st.last_frame_age.map_or(-1.0, |d| d.as_secs_f64()),
                fallback: st.fallback(),
                serving: st.serving.join(","),
                rejected: u32::try_from(st.rejected).unwrap_or(u32::MAX),
                last_log: st.last_log.unwrap_or_default(),
            };
            if publisher.send(msg).is_err() {
                tracing::warn!("could not publish ~light_link");
            }
        }
        if due {
            self.last_sent = Some(now);
        }
    }
}
