#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Seedlings against VTK on one session, in the same run (docs/benchmarks.md, issue 13).

Alternates `seedlings-cli bench SESSION --json` and scripts/bench_vtk.py (VTK's
vtkFixedPointVolumeRayCastMapper, offscreen under Xvfb) for --rounds rounds and prints a
Markdown table of the medians over the rounds: first image (our sampler + cache build against
VTK's first render of a new mapper), TF change per transfer function, and our ratios. Also the
compositor loop figures of the last round (scalar and each SIMD target, ns per visited sample,
bytes against the measured bandwidth). Needs `scripts/install-deps.sh --bench`.

  xvfb-run -a scripts/bench_vs_vtk.py assets/sessions/ch2.json --rounds 3 [--json out.json]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("session")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--cli", default=os.path.join(HERE, "..", "build", "app", "seedlings-cli"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--json", help="also write every round's raw figures here")
    args = ap.parse_args()

    ours, peer, loads = [], [], []
    for _ in range(max(1, args.rounds)):
        ours.append(run_json([args.cli, "bench", args.session, "--json", "--repeats", "15",
                              "--set", "/threads=%d" % args.threads]))
        peer.append(run_json([sys.executable, os.path.join(HERE, "bench_vtk.py"), args.session,
                              "--threads", str(args.threads)]))
        loads.append(open("/proc/loadavg").read().split()[0])

    med = statistics.median
    first_ours = med(o["sampler_ms"] + o["cache_build_ms"] for o in ours)
    first_vtk = med(p["first_render_ms"] for p in peer)
    rows = [("first image (ours: sampler + cache build; VTK: first render)", first_ours, first_vtk, first_vtk / first_ours)]
    for name in sorted(peer[0]["tf_change_ms"]):
        key = "recomposite_%s_ms" % name
        if key not in ours[0] or ours[0][key] is None:
            continue
        a = med(o[key] for o in ours)
        b = med(p["tf_change_ms"][name] for p in peer)
        rows.append(("TF change, %s" % name, a, b, b / a))
    print("%s, %dx%d, %d threads, %d rounds, load average %s" %
          (ours[0]["source"], ours[0]["width"], ours[0]["height"], args.threads, len(ours), " / ".join(loads)))
    print()
    print("| | Seedlings (ms) | VTK (ms) | VTK / Seedlings |")
    print("|---|---|---|---|")
    for label, a, b, r in rows:
        print("| %s | %.1f | %.1f | %.2fx |" % (label, a, b, r))
    loops = ours[-1].get("compositor_loops", {})
    if loops:
        print()
        print("| TF | visited samples | scalar loop (ms) | its shading table | same loop, float table (ms) | "
              "wall ns per visited sample (2 threads) | " +
              " | ".join("SIMD %s (ms)" % t for t in next(iter(loops.values()))["simd"]) +
              " | bytes read / bandwidth floor |")
        print("|---|---|---|---|---|---|" + "---|" * len(next(iter(loops.values()))["simd"]) + "---|")
        for name, l in sorted(loops.items()):
            simd = " | ".join("%.2f%s" % (v["ms"], "" if v["identical_to_scalar"] else " (differs!)")
                              for v in l["simd"].values())
            ft = l.get("float_table")
            ftext = "-" if not ft else "%.2f%s" % (ft["ms"], "" if ft["identical_to_scalar"] else " (differs!)")
            print("| %s | %d | %.2f | %s | %s | %.2f | %s | %.0f B/sample, %.2f ms at %.1f GB/s |" %
                  (name, l["visited_samples"], l["scalar_ms"], l.get("scalar_shading_table", "float"), ftext,
                   l["scalar_ms"] * 1e6 / max(1, l["visited_samples"]),
                   simd, l["bytes_per_visited_sample"], l["bandwidth_floor_ms"], l["bandwidth_gb_s"]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"ours": ours, "vtk": peer, "load": loads}, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
