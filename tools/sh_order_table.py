#!/usr/bin/env python3
"""Radiance mode's time and error against the SH order of its records.

    tools/sh_order_table.py [--scene S] [--orders 4,6,8,10,15,20] [--resolution WxH] [--spp N]
        [--ref-spp N] [--out DIR] [--trc PATH]

For each order n, `trc compare SCENE --sh-order n --sh-order-policy fixed` renders the scene's first
frame in radiance mode with every glossy material on radiance records of order n (whatever its
band-limit error), next to diffuse mode and a converged pt reference (cached, so rendered once).
Writes DIR/table.md (and prints it): order, seconds, radiance records, relMSE over glossy pixels and
over all pixels, time in SH rotation / projection / gradients (thread-seconds), and the diffuse mode row.

Options and defaults:
  --scene S         scene (default scenes/glossy-spheres.json)
  --orders LIST     SH orders (default 4,6,8,10,15,20)
  --resolution WxH  image size (default 128x128)
  --spp N           samples per pixel of the cache modes (default 16)
  --ref-spp N       samples per pixel of the pt reference (default 2048)
  --out DIR         compare outputs and table.md (default out/sh-orders)
  --trc PATH        trc executable (default build/release/trc)

Exit status 0, or 2 on bad input (one line).
"""

import argparse
import json
import os
import subprocess
import sys

from tool_util import write_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def compare(trc, scene, out, args):
    """Runs trc compare; returns (compare.json, stats.json)."""
    subprocess.run([trc, "compare", scene, "--quiet", "--out", out] + args, check=True, stdout=subprocess.DEVNULL)
    return json.load(open(os.path.join(out, "compare.json"))), json.load(open(os.path.join(out, "stats.json")))


def sh_seconds(stats):
    """Thread-seconds of radiance mode in SH rotation, projection and gradients."""
    f = stats["modes"]["radiance"]["frame_stats"]
    return tuple(f[k] for k in ("thread_seconds_sh_rotation", "thread_seconds_sh_projection", "thread_seconds_sh_gradients"))


def main():
    p = argparse.ArgumentParser(description="radiance mode's time and error against the SH order")
    p.add_argument("--scene", default="scenes/glossy-spheres.json")
    p.add_argument("--orders", default="4,6,8,10,15,20")
    p.add_argument("--resolution", default="128x128")
    p.add_argument("--spp", type=int, default=16)
    p.add_argument("--ref-spp", type=int, default=2048)
    p.add_argument("--out", default="out/sh-orders")
    p.add_argument("--trc", default=os.path.join(ROOT, "build/release/trc"))
    a = p.parse_args()
    if not os.path.isfile(a.scene):
        print("sh_order_table.py: error: %s: no such scene file" % a.scene, file=sys.stderr)
        return 2
    try:
        orders = [int(x) for x in a.orders.split(",")]
    except ValueError:
        print("sh_order_table.py: error: --orders: expected comma-separated integers (got '%s')" % a.orders, file=sys.stderr)
        return 2
    common = ["--resolution", a.resolution, "--spp", str(a.spp), "--ref-spp", str(a.ref_spp), "--ref-cache", os.path.join(a.out, "reference")]
    lines = ["| mode | SH order | seconds | radiance records | relMSE glossy | relMSE all | SH rotation s | projection s | gradients s |",
             "|---|---|---|---|---|---|---|---|---|"]
    diffuse_row = None
    for n in orders:
        c, stats = compare(a.trc, a.scene, os.path.join(a.out, "order-%d" % n), common + ["--sh-order", str(n), "--sh-order-policy", "fixed"])
        r = c["modes"]["radiance"]
        rot, proj, grad = sh_seconds(stats)
        lines.append("| radiance | %d | %.2f | %d | %.4g | %.4g | %.2f | %.2f | %.2f |" % (n, r["seconds"], r["radiance_records"], r["relmse_glossy"], r["relmse_all"],
                                                                                 rot, proj, grad))
        d = c["modes"]["diffuse"]
        diffuse_row = "| diffuse | - | %.2f | 0 | %.4g | %.4g | - | - | - |" % (d["seconds"], d["relmse_glossy"], d["relmse_all"])
    lines.append(diffuse_row)
    write_table(a.out, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())
