//! The paper's three topics per approach (`/light/<approach>/state`,
//! `time_to_next_state`, `duration_of_next_state`), latched.

use anyhow::Result;
use ros_glue::msg::std_msgs;
use ros_glue::node::publish_latched;

use crate::ros::paper_msgs;

/// The paper's three topics per approach, latched.
pub(super) struct PaperTopics(
    Vec<(
        rosrust::Publisher<std_msgs::Bool>,
        rosrust::Publisher<std_msgs::Time>,
        rosrust::Publisher<std_msgs::Int32>,
    )>,
);

impl PaperTopics {
    pub(super) fn advertise(groups: &[String]) -> Result<Self> {
        let mut pubs = Vec::new();
        for g in groups {
            let topic = |leaf: &str| format!("/light/{g}/{leaf}");
            pubs.push((
                publish_latched::<std_msgs::Bool>(&topic("state"), 10)?,
                publish_latched::<std_msgs::Time>(&topic("time_to_next_state"), 10)?,
                publish_latched::<std_msgs::Int32>(&topic("duration_of_next_state"), 10)?,
            ));
        }
        Ok(Self(pubs))
    }

    pub(super) fn send(&self, spat: &crate::Spat) {
        for (g, (st, left, next)) in spat.groups.iter().zip(&self.0) {
            if let Some((state_msg, left_msg, next_msg)) = paper_msgs(g) {
                let sent = [st.send(state_msg), left.send(left_msg), next.send(next_msg)];
                if sent.iter().any(Result::is_err) {
                    tracing::warn!(group = %g.name, "could not publish /light/{}/*", g.name);
                }
            }
        }
    }
}
