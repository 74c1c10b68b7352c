#!/usr/bin/env bash
# Embody's checks: formatting, lints, and every test. Needs what scripts/setup-debian.sh installs.
set -euo pipefail
cd "$(dirname "$0")/.."
# Mesa warns on every device without it.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"

cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
# Render tests draw offscreen on Mesa: the whole suite on Vulkan (lavapipe), then the renderer's own
# tests again on GL (llvmpipe, EGL surfaceless). The XR tests open sessions on Monado, which
# scripts/setup-debian.sh builds (they find it through ../shared/monado/build.sh, or
# $XR_RUNTIME_JSON when set).
WGPU_BACKEND=vulkan cargo test --workspace --locked
WGPU_BACKEND=gl cargo test -p embody-render --locked
