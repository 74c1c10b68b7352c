#!/usr/bin/python3
"""A newcomer's first five minutes in a real workstation window: EMBODY in a 1600x1000 window
under Xvfb on its built-in simulated Baxter, driven through the panel's buttons by the
accessibility tree a screen reader sees (AT-SPI, pyatspi): Demonstrate for me records six,
Train chooses a K by the criterion (the leave-one-out column unticked: it takes minutes in a
debug build), Reproduce puts the cube in the box. Prints one JSON object (each phase's wall
seconds, the K, what the panel said, Embody's first line on stderr) and exits 0 when every step
happened within the time limit, else 1 saying which did not.

Needs a session bus (run it under `dbus-run-session`), Debian's xvfb, python3-pyatspi and
at-spi2-core (scripts/setup-debian.sh). Usage: window-first-hour.py EMBODY WORKDIR [LIMIT_S]
"""

import json
import os
import subprocess
import sys
import time

import pyatspi


def start_xvfb(workdir):
    """Xvfb on a display it picks itself (-displayfd); returns (process, ":N")."""
    read, write = os.pipe()
    xvfb = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "1600x1000x24", "-nolisten", "tcp"],
        pass_fds=[write],
        stdout=subprocess.DEVNULL,
        stderr=open(os.path.join(workdir, "xvfb.log"), "w"),
    )
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()
    if not number:
        raise RuntimeError("Xvfb gave no display number")
    return xvfb, ":" + number


def enable_accessibility():
    """Tells toolkits a screen reader listens (AccessKit builds its tree only then)."""
    subprocess.run(
        ["dbus-send", "--session", "--print-reply", "--dest=org.a11y.Bus", "/org/a11y/bus",
         "org.freedesktop.DBus.Properties.Set", "string:org.a11y.Status",
         "string:IsEnabled", "variant:boolean:true"],
        check=True, stdout=subprocess.DEVNULL)


def application(name, deadline):
    while time.time() < deadline:
        for app in pyatspi.Registry.getDesktop(0):
            if app is not None and app.name == name and app.childCount > 0:
                return app
        time.sleep(0.5)
    raise TimeoutError(f"no application {name!r} in the accessibility tree")


def nodes(app):
    """(name, role, node) of every node of the application (a window's tree is a few hundred);
    the application found afresh, as its tree is rebuilt while it runs."""
    try:
        root = application(app, time.time() + 10)
    except TimeoutError:
        return []
    found, stack = [], [root]
    while stack:
        node = stack.pop()
        try:
            found.append((node.name, node.getRoleName(), node))
            stack.extend(node.getChildAtIndex(i) for i in range(node.childCount))
        except Exception:  # A node gone while walking: the next walk sees the new tree.
            continue
    return found


def labels(app):
    return [name for name, _, _ in nodes(app) if name]


def wait_for(app, what, found, deadline, every=1.0):
    """Waits until `found(labels)` gives something; returns it."""
    while time.time() < deadline:
        result = found(labels(app))
        if result:
            return result
        time.sleep(every)
    raise TimeoutError(f"{what}; the window shows: {labels(app)}")


def click(app, name, deadline, role="push button"):
    """Presses the control called `name` (by its accessible action, as a screen reader does)."""
    def button(_):
        return next((n for label, found_role, n in nodes(app)
                     if label == name and found_role == role), None)
    node = wait_for(app, f"a button {name!r}", button, deadline, every=0.5)
    node.queryAction().doAction(0)


def containing(part):
    return lambda shown: next((l for l in shown if part in l), None)


def main():
    embody, workdir = sys.argv[1], sys.argv[2]
    limit_s = float(sys.argv[3]) if len(sys.argv) > 3 else 300.0
    home = os.path.join(workdir, "home")
    os.makedirs(home, exist_ok=True)
    report = {"limit_s": limit_s}
    xvfb, display = start_xvfb(workdir)
    app_process = None
    start = time.time()
    deadline = start + limit_s
    try:
        enable_accessibility()
        env = dict(os.environ, DISPLAY=display, HOME=home)
        env.pop("WAYLAND_DISPLAY", None)
        env.pop("XDG_RUNTIME_DIR", None)  # As a bare session has it: Embody makes its own.
        stderr_file = os.path.join(workdir, "embody.log")
        app_process = subprocess.Popen(
            [embody], cwd=workdir, env=env, stdout=subprocess.DEVNULL,
            stderr=open(stderr_file, "w"))
        application("embody", deadline)
        app = "embody"
        report["window_s"] = round(time.time() - start, 1)

        phase = time.time()
        click(app, "Demonstrate for me", deadline)
        report["demonstrated"] = wait_for(
            app, "six demonstrations", containing("recorded 6 demonstrations"), deadline)
        report["demonstrations_s"] = round(time.time() - phase, 1)

        phase = time.time()
        # K by the criterion over its range; the leave-one-out column (minutes in a debug
        # build) left out.
        click(app, "leave-one-out column", deadline, role="check box")
        click(app, "Train on 6 demonstrations", deadline)
        report["trained"] = wait_for(
            app, "training", containing("trained on 6 demonstrations"), deadline)
        report["k"] = wait_for(app, "the K", containing("K = "), deadline)
        report["training_s"] = round(time.time() - phase, 1)

        phase = time.time()
        click(app, "Reproduce", deadline)
        report["reproduced"] = wait_for(app, "the reproduction's end", containing(" after "),
                                        deadline)
        report["reproduction_s"] = round(time.time() - phase, 1)
        report["in_box"] = "the object is in the box" in " ".join(labels(app))
        subprocess.run(["import", "-display", display, "-window", "root",
                        os.path.join(workdir, "end.png")], check=False)
        report["total_s"] = round(time.time() - start, 1)
        ok = report["in_box"] and report["total_s"] < limit_s
    except Exception as e:  # Whatever stopped the run is the report's to say.
        report["failed"] = str(e)
        ok = False
    finally:
        if app_process is not None:
            app_process.terminate()
            app_process.wait(timeout=30)
        xvfb.terminate()
        xvfb.wait(timeout=30)
    with open(os.path.join(workdir, "embody.log")) as f:
        lines = [l.rstrip() for l in f if l.strip()]
    report["first_stderr_line"] = lines[0] if lines else None
    report["xdg_noise"] = any("XDG_RUNTIME_DIR" in l for l in lines)
    print(json.dumps(report))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
