//! Records the git revision for run manifests (best effort: "unknown" outside a checkout).
fn main() {
    println!("cargo:rerun-if-changed=.git/HEAD");
    println!("cargo:rerun-if-changed=.git/refs");
    if let Ok(o) = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
    {
        if o.status.success() {
            let rev = String::from_utf8_lossy(&o.stdout).trim().to_string();
            println!("cargo:rustc-env=FLOTILLA_GIT_REVISION={rev}");
        }
    }
}
