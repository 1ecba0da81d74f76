#!/usr/bin/env python3
"""Meshes the real FreeCAD PSC inputs and prints one line of STATS per part (stdlib only).

usage: parts_report.py FCM_TET PSC_DIR [extra fcm-tet options...]
Not a test: a measurement helper for the numbers reported in native/README.md.
"""
import json
import subprocess
import sys
import time

PARTS = [
    ("cantilever_8000x1000x1000", 1000), ("cantilever_8000x1000x1000", 1200),
    ("cantilever_8000x1000x1000", 1500), ("bracket", 4), ("plate_fillets_hole", 1.5),
    ("cylinder_r3_h10", 1), ("sphere_r5", 1), ("torus_10_2", 1), ("wedge30", 2),
]
KEYS = ["vertices", "tets", "min_dihedral", "max_dihedral", "tets_dihedral_under_5", "tets_dihedral_under_10",
        "tets_dihedral_under_15", "boundary_caps", "tet10_inverted", "topology_violations", "mean_edge_over_max_size",
        "time_total"]


def main():
    fcm, psc_dir, extra = sys.argv[1], sys.argv[2], sys.argv[3:]
    only = [a[len("--only="):] for a in extra if a.startswith("--only=")]
    extra = [a for a in extra if not a.startswith("--only=")]
    print("%-28s %6s " % ("part", "size") + " ".join("%8s" % k[-8:] for k in KEYS))
    for name, size in PARTS:
        if only and name not in only:
            continue
        out = "/tmp/parts_report_%s_%s.mesh" % (name, size)
        start = time.time()
        run = subprocess.run([fcm, "%s/%s.mesh" % (psc_dir, name), out, "--max-size", str(size)] + extra,
                             capture_output=True, text=True)
        stats = {}
        for line in run.stdout.splitlines():
            if line.startswith("STATS "):
                stats = json.loads(line[6:])
        if not stats:
            print("%-28s %6s exit %d %s" % (name, size, run.returncode, run.stderr.strip()[:200]))
            continue
        stats.setdefault("time_total", time.time() - start)
        print("%-28s %6s " % (name, size) + " ".join(
            "%8s" % ("%.4g" % stats[k] if k in stats else "-") for k in KEYS), flush=True)


if __name__ == "__main__":
    main()
