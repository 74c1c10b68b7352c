#!/usr/bin/env bash
# Embody's checks: formatting, lints, and every test. Needs what scripts/setup-debian.sh installs.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked
