#!/usr/bin/env python3
"""Times Pillow's JPEG decode (libjpeg-turbo) on the files the camera_plane benchmark wrote, and
prints the ratio of embody-render's decode time (criterion's median, same run) to Pillow's.

Run by `cargo bench -p embody-render --bench camera_plane`; alone:
    python3 scripts/bench_jpeg_reference.py --criterion-dir target/criterion target/bench-jpeg/*.jpg
"""

import argparse
import io
import json
import pathlib
import statistics
import sys
import time

from PIL import Image, features


def median_decode_ns(data: bytes, mode: str, seconds: float) -> float:
    """Median over repeated decodes for about `seconds`, as criterion reports a median."""
    samples = []
    deadline = time.perf_counter() + seconds
    while time.perf_counter() < deadline or len(samples) < 20:
        start = time.perf_counter_ns()
        image = Image.open(io.BytesIO(data))
        image.load()
        if mode == "rgba":
            image = image.convert("RGBA")
        samples.append(time.perf_counter_ns() - start)
    return statistics.median(samples)


def criterion_median_ns(criterion_dir: pathlib.Path, group: str, function: str, size: str):
    path = criterion_dir / group / function / size / "new" / "estimates.json"
    try:
        return json.loads(path.read_text())["median"]["point_estimate"]
    except (OSError, KeyError, ValueError) as error:
        print(f"no criterion result at {path}: {error}", file=sys.stderr)
        return None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--criterion-dir", type=pathlib.Path, required=True)
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("files", type=pathlib.Path, nargs="+")
    args = parser.parse_args()

    turbo = features.version_feature("libjpeg_turbo")
    print(f"reference: Pillow {Image.__version__}, libjpeg-turbo {turbo or 'NOT FOUND'}")
    if not turbo:
        print("Pillow is not built with libjpeg-turbo: no reference", file=sys.stderr)
        return 1
    print(f"{'file':<14}{'mode':<6}{'embody ms':>11}{'pillow ms':>11}{'ratio':>8}")
    for path in args.files:
        data = path.read_bytes()
        size = path.stem
        for mode in ("rgb", "rgba"):
            ours = criterion_median_ns(args.criterion_dir, "decode", mode, size)
            theirs = median_decode_ns(data, mode, args.seconds)
            ratio = f"{ours / theirs:8.2f}" if ours else "     n/a"
            ours_ms = f"{ours / 1e6:11.3f}" if ours else "        n/a"
            print(f"{size:<14}{mode:<6}{ours_ms}{theirs / 1e6:11.3f}{ratio}")
    print("ratio = embody-render decode time / Pillow decode time (target: at most 1.5)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
