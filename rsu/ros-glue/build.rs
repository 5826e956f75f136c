//! Point rosrust's message generator at the vendored definitions, so the
//! crate builds with no ROS installed. The folder is read when the script
//! runs (not baked in when it is compiled: a cached script from another
//! checkout would point at that checkout's messages).
fn main() {
    let root = std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_else(|| ".".into());
    let dir = std::path::Path::new(&root).join("msg");
    println!("cargo:rustc-env=ROSRUST_MSG_PATH={}", dir.display());
    println!("cargo:rerun-if-changed=msg");
}
