//! Generates Rust types for Embody's ROS 1 messages (`assets/ros`) when the `ros` feature is on.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    #[cfg(feature = "ros")]
    generate_ros_messages()?;
    Ok(())
}

#[cfg(feature = "ros")]
fn generate_ros_messages() -> Result<(), Box<dyn std::error::Error>> {
    let manifest = std::path::PathBuf::from(std::env::var("CARGO_MANIFEST_DIR")?);
    let messages = manifest.join("../assets/ros");
    println!("cargo:rerun-if-changed={}", messages.display());
    let (source, files) =
        roslibrust_codegen::find_and_generate_ros_messages_without_ros_package_path(vec![messages])
            .map_err(|e| format!("generating ROS messages: {e}"))?;
    for file in files {
        println!("cargo:rerun-if-changed={}", file.display());
    }
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR")?).join("ros_messages.rs");
    std::fs::write(out, source.to_string())?;
    Ok(())
}
