#!/usr/bin/env bash
# Installs what Embody's build and tests need on Debian 12 (bookworm); idempotent.
# Runs apt as root, through sudo when started as another user.
set -euo pipefail

as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)

if ! command -v cargo >/dev/null 2>&1; then
    echo "setup: cargo not found; install Rust 1.95 or newer (rustup) first" >&2
    exit 1
fi

packages=(
    # The C toolchain for -sys crates.
    build-essential pkg-config
    # Offscreen rendering on Mesa: Vulkan lavapipe, and llvmpipe through EGL surfaceless.
    mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri
    # ROS 1 peers for the robot tests: a real roscore, rostopic/rospy, genpy (the tests generate
    # Baxter's Python messages from Embody's own .msg files, and for Rethink's SDK in
    # ../shared/rethink_sdk from the upstream ones) and the standard Python messages.
    ros-core python3-rospy python3-rostopic python3-rosservice python3-genpy
    python3-std-msgs python3-sensor-msgs python3-geometry-msgs
    # The SDK's action servers and their clients: actionlib, dynamic_reconfigure (its server;
    # the test generates the SDK's .cfg modules with its generator), numpy, trajectory_msgs,
    # and what the test generates control_msgs with (Debian has no control_msgs): actionlib's
    # genaction.py and the definitions of the messages control_msgs uses.
    python3-actionlib python3-actionlib-msgs python3-dynamic-reconfigure python3-numpy
    python3-trajectory-msgs libactionlib-msgs-dev ros-std-msgs ros-actionlib-msgs
    ros-trajectory-msgs ros-geometry-msgs
    # The workstation's window: winit loads X11 or Wayland and xkbcommon at run time.
    libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon-x11-0 libwayland-client0
    libwayland-cursor0 libwayland-egl1
    # The OpenXR loader the headset crate loads at run time (the build needs no OpenXR library).
    libopenxr-loader1
    # The font of the plots `embody demo` writes (DejaVu Sans).
    fonts-dejavu-core
    # The real-window test (scripts/window-first-hour.py): an X server, a session bus, the
    # accessibility bus and its Python client that press the panel's buttons, and ImageMagick's
    # `import` for the last screenshot.
    xvfb dbus-bin dbus-daemon at-spi2-core python3-pyatspi imagemagick
    # The venv of the LeRobot export's independent readers (below).
    python3-venv
    # OpenH264's x86 assembly (the LeRobot export's encoder): without nasm its build script
    # falls back to plain C++, several times slower.
    nasm
)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    "${as_root[@]}" apt-get update -qq
    "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
        apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The LeRobot export's tests read the dataset back with pyarrow (and pandas, as LeRobot reads its tasks) and PyAV (FFmpeg's decoders),
# from a venv in the workspace (`.venv`, git-ignored; `$EMBODY_PYTHON` names another Python).
venv="$(dirname "$0")/../.venv"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet pyarrow pandas av

# Monado, the OpenXR runtime the XR tests open sessions on: built once from ../shared/monado
# (cached; its script installs its own build packages). Without it the XR tests skip, or fail
# under CI=true, saying why.
monado="$(dirname "$0")/../../shared/monado/build.sh"
if [ -f "$monado" ]; then
    bash "$monado" >/dev/null || echo "setup: building Monado failed; the XR tests will say why" >&2
else
    echo "setup: $monado is missing; the XR tests will say they skipped" >&2
fi
