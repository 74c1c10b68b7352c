//! The demonstrations read back from their MCAP recordings instead of their CSVs: each MCAP
//! makes its CSV again ([`embody_robot::csv_from_mcap`]), those are read as the run read its
//! CSVs, and both sets are trained on with the run's K; how far the samples and the two models
//! lie apart says whether the MCAP alone keeps what learning needs.

use std::path::Path;

use embody_lbd::{Demonstration, Gmm, KChoice, TrainingSettings, train};
use embody_robot::Baxter;
use serde::Serialize;

use super::demo::{DemoError, DemoRun, read_back};

/// How the models from the MCAPs and from the CSVs compare.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct McapAgreement {
    /// Demonstrations compared.
    pub demonstrations: usize,
    /// Samples over all demonstrations, from the CSVs.
    pub csv_samples: usize,
    /// Samples over all demonstrations, from the MCAPs.
    pub mcap_samples: usize,
    /// The largest difference between a sample's value from the CSV and from the MCAP (the
    /// hand, metres; the gripper, 0 or 1; the frames, metres).
    pub max_sample_difference: f64,
    /// The K both were trained with (the run's).
    pub k: usize,
    /// The largest difference between the two mixtures' weights.
    pub max_weight_difference: f64,
    /// The largest difference between their components' means.
    pub max_mean_difference: f64,
    /// The largest difference between their components' covariances' entries.
    pub max_covariance_difference: f64,
}

/// The CSVs `run` trained on against the ones its MCAPs make again (written to `dir`, one per
/// demonstration, named as the CSV), both trained with the run's K and no leave-one-out column.
pub fn compare(run: &DemoRun, dir: &Path) -> Result<McapAgreement, DemoError> {
    std::fs::create_dir_all(dir).map_err(|e| DemoError::io(dir, &e))?;
    let baxter = Baxter::embedded().map_err(|e| DemoError::Scene(e.to_string()))?;
    let from_mcap = run
        .demos
        .iter()
        .map(|d| {
            let csv = embody_robot::csv_from_mcap(&d.mcap, &baxter).map_err(|e| {
                DemoError::Demonstration {
                    path: d.mcap.clone(),
                    reason: e.to_string(),
                }
            })?;
            let name = d.csv.file_name().unwrap_or(d.mcap.as_os_str());
            let path = dir.join(name);
            std::fs::write(&path, csv).map_err(|e| DemoError::io(&path, &e))?;
            read_back(&run.training.model.task, &path)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let k = run.training.model.selection.k;
    let settings = TrainingSettings {
        k: KChoice::Fixed(k),
        leave_one_out: false,
        ..run.settings.training.clone()
    };
    let csv_gmm = train(&run.demonstrations, &settings)?.model.gmm;
    let mcap_gmm = train(&from_mcap, &settings)?.model.gmm;
    let samples = |demos: &[Demonstration]| demos.iter().map(Demonstration::len).sum();
    Ok(McapAgreement {
        demonstrations: from_mcap.len(),
        csv_samples: samples(&run.demonstrations),
        mcap_samples: samples(&from_mcap),
        max_sample_difference: run
            .demonstrations
            .iter()
            .zip(&from_mcap)
            .map(|(a, b)| largest_difference(a.values().iter(), b.values().iter()))
            .fold(0.0, f64::max),
        k,
        max_weight_difference: largest_difference(
            csv_gmm.weights().iter(),
            mcap_gmm.weights().iter(),
        ),
        max_mean_difference: component_difference(&csv_gmm, &mcap_gmm, |g| {
            g.means().iter().flat_map(|m| m.iter().copied()).collect()
        }),
        max_covariance_difference: component_difference(&csv_gmm, &mcap_gmm, |g| {
            g.covariances()
                .iter()
                .flat_map(|c| c.iter().copied())
                .collect()
        }),
    })
}

/// The largest absolute difference, entry by entry; infinite when the lengths differ.
fn largest_difference<'a>(
    a: impl ExactSizeIterator<Item = &'a f64>,
    b: impl ExactSizeIterator<Item = &'a f64>,
) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    a.zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn component_difference(a: &Gmm, b: &Gmm, entries: impl Fn(&Gmm) -> Vec<f64>) -> f64 {
    largest_difference(entries(a).iter(), entries(b).iter())
}

/// The section of the experiments' report.
pub fn markdown(agreement: &McapAgreement, md: &mut String) {
    use std::fmt::Write as _;
    let a = agreement;
    let _ = write!(
        md,
        "\n## The model from the MCAP recordings\n\nEach of the {} demonstrations' MCAP made its \
         CSV again (its states with the robot's stamps, resampled as the recorder resampled them; \
         the task frames from its `csv` metadata record), and both sets were trained on with \
         K = {} and no leave-one-out column. Samples: {} from the CSVs, {} from the MCAPs; the \
         largest difference of a sample's value {:.1e}. The mixtures' largest differences: \
         weights {:.1e}, means {:.1e}, covariances {:.1e}. (`tests/demo_ros.rs` checks the \
         same for demonstrations recorded over ROS from `embody sim`.)\n",
        a.demonstrations,
        a.k,
        a.csv_samples,
        a.mcap_samples,
        a.max_sample_difference,
        a.max_weight_difference,
        a.max_mean_difference,
        a.max_covariance_difference,
    );
}
