//! Whether a ROS master answers, and whether a Baxter (or `embody sim`) is publishing on it: for
//! `embody doctor --ros`.

use std::time::Duration;

use roslibrust::ros1::MasterClient;

use super::names;

/// What a master said.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct MasterProbe {
    /// The master asked.
    pub master_uri: String,
    /// Topics published on it.
    pub topics: usize,
    /// Someone publishes Baxter's joint states there.
    pub robot_publishing: bool,
}

/// Asks the master at `master_uri` for its published topics, waiting up to `timeout`.
pub fn probe_master(master_uri: &str, timeout: Duration) -> Result<MasterProbe, String> {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| format!("starting the probe's runtime: {e}"))?;
    runtime.block_on(async {
        let ask = async {
            // The doctor serves nothing: its own address is never called back.
            let master = MasterClient::new(master_uri, "http://127.0.0.1:0", "/embody_doctor")
                .await
                .map_err(|e| format!("{master_uri} does not answer: {e}"))?;
            let topics = master
                .get_published_topics("")
                .await
                .map_err(|e| format!("{master_uri}: {e}"))?;
            Ok(MasterProbe {
                master_uri: master_uri.to_owned(),
                topics: topics.len(),
                robot_publishing: topics.iter().any(|(name, _)| name == names::JOINT_STATES),
            })
        };
        tokio::time::timeout(timeout, ask)
            .await
            .map_err(|_| format!("{master_uri} did not answer within {timeout:?}"))?
    })
}
