"""results.json -> results.md, results.csv and the dihedral-angle histograms (PNG).

    bench/.venv/bin/python bench/report.py [RESULTS_DIR]      # re-render without re-running
"""
import csv
import json
import math
import os
import statistics
import sys
import textwrap

MESHER_NAMES = {
    "ours": "ours (fcm-tet)",
    "gmsh_del": "Gmsh Delaunay",
    "gmsh_hxt": "Gmsh HXT",
    "netgen": "Netgen",
    "cgal": "CGAL Mesh_3",
    "tetgen": "TetGen",
}

TIMED = {
    "ours": "`mesh_shape()`: B-rep inventory, tagged tessellation, PSC file, the fcm-tet process, "
            "reading its output, snapping boundary nodes onto the CAD, its quality report",
    "gmsh_del": "1D + 2D + 3D (`Mesh.Algorithm3D=1`) with the default `Mesh.Optimize=1`, nodes and tets "
                "copied out of Gmsh",
    "gmsh_hxt": "1D + 2D + 3D (`Mesh.Algorithm3D=10`) + `Mesh.Optimize=1`, nodes and tets copied out",
    "netgen": "`OCCGeometry(step).GenerateMesh(maxh=h)` (surface, volume, its default optimisation "
              "steps), nodes and tets copied out",
    "cgal": "our inventory + tessellation (the same PSC our mesher gets), the cgal-mesh3 process "
            "(polyhedral domain; the sharp B-rep edges, where the two faces' normals differ by more "
            "than 10 degrees, as feature polylines; refinement, ODT, perturb, exude, MEDIT output), "
            "reading its output. Tangent edges and seams are not given as features: CGAL 5.5's "
            "feature protection does not terminate where protected curves meet tangentially "
            "(fillets_holes with every edge protected: still in Protect_edges_sizing_field after 400 s)",
    "tetgen": "Gmsh 1D + 2D surface mesh at `MeshSizeMax=h`, then `tetgen` (PyPI; TetGen 1.6) with "
              "switches `pq` + `a<h^3/(6 sqrt 2)>` (the volume of the regular tet of edge h)",
}

SIZE_MAPPING = (
    "Every mesher gets the same length h (mm) per part and size, chosen so that *our* mesher "
    "lands near 10k and 200k tets (`bench/sizes.json`, `run.py --calibrate`): ours `max_size=h` "
    "(and its default 12 elements per 2 pi radians on curved faces, `size_from_curvature`); "
    "Gmsh `Mesh.MeshSizeMax=h` and `Mesh.MeshSizeFromCurvature=12`, the default of FreeCAD's Gmsh "
    "mesh objects (TetGen's Gmsh surface too); Netgen `maxh=h` (its own curvature safety, default); "
    "TetGen surface at h and `-a h^3/(6 sqrt 2)`; "
    "CGAL `edge_size=h`, `facet_size=h/sqrt3` and `cell_size=h sqrt6/4` (CGAL's sizes are "
    "circumradii: those of the equilateral triangle and regular tet of edge h), "
    "`facet_distance=h/10` and `cell_radius_edge_ratio=2` as ours, `facet_angle=25`. "
    "The meshers read h differently (ours as a strict maximum edge length, Gmsh and Netgen as a "
    "target length), so at the same h the tet counts differ: compare tets/s and quality, not counts. "
    "On parts with small radii the curvature sizes, not h, set most of the count: no h gives ours "
    "10k tets on fillets_holes or flange (the calibration's closest is kept).")


def _fmt(value, digits=2):
    if value is None:
        return ""
    if isinstance(value, int):
        return str(value)
    if abs(value) >= 1e5:
        return f"{value:.3g}"
    return f"{value:.{digits}f}"


def _ok(record):
    return record.get("status", "").startswith("ok")


def _ours_rate(runs, record, key="tets_per_s"):
    ours = next((r for r in runs if r["part"] == record["part"] and r["size"] == record["size"]
                 and r["mesher"] == "ours" and _ok(r)), None)
    if ours is None or not _ok(record):
        return None
    return ours[key] / record[key]


def write(folder):
    with open(os.path.join(folder, "results.json")) as stream:
        data = json.load(stream)
    env, runs = data["environment"], data["runs"]
    histograms = _histograms(folder, runs)
    _csv(folder, runs)
    with open(os.path.join(folder, "results.md"), "w") as out:
        out.write(_markdown(env, runs, histograms))


def _csv(folder, runs):
    columns = ["part", "size", "max_size", "mesher", "status", "wall_s", "cpu_s", "mesh_step_s", "tets_per_s",
               "tets_per_cpu_s", "ours_over_this_tets_per_s", "vertices", "tets", "min_dihedral", "max_dihedral",
               "tets_under_5", "tets_under_10", "tets_under_15", "min_radius_ratio", "mean_radius_ratio",
               "peak_rss_mib", "rss_before_job_mib", "edge_length_mean", "volume_error_pct", "inverted_tets",
               "load_average_before"]
    with open(os.path.join(folder, "results.csv"), "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(columns)
        for r in runs:
            q = r.get("quality") or {}
            row = dict(r, **q, ours_over_this_tets_per_s=_ours_rate(runs, r))
            writer.writerow(["" if row.get(c) is None else row.get(c) for c in columns])


def _versions(env, runs):
    versions = {}
    for r in runs:
        if _ok(r) and r["mesher"] not in versions:
            versions[r["mesher"]] = r.get("version")
            if r["mesher"] in ("ours", "cgal"):
                versions["freecad"] = r.get("meta", {}).get("freecad")
            if r["mesher"] == "tetgen":
                versions["tetgen"] = f"{r.get('version')} = TetGen 1.6, surface by Gmsh {r.get('meta', {}).get('gmsh')}"
    return versions


def _markdown(env, runs, histograms):
    m = env["machine"]
    versions = _versions(env, runs)
    snapshot = env.get("ours_snapshot") or {}
    lines = ["# Tetrahedral mesher benchmark", ""]
    lines += [f"- date: {env['date']}; whole run {env.get('elapsed_s', 0) / 60:.1f} min",
              f"- reproduce: `{env['command'].strip()}` (in the repository root; `bench/run.sh` installs what it needs)",
              f"- machine: {m['nproc']} cores, {m['cpu']}, {m['memory']}, Linux {m['kernel']}, Debian {m['debian']}, "
              f"Python {m['python']}",
              f"- load average (1 min) at start {env['load_average_start'][0]:.2f}, at end "
              f"{env.get('load_average_end', [float('nan')])[0]:.2f}; each job's own is in results.csv. "
              f"The machine may be shared: CPU s next to wall s shows how much of the wall time the job ran.",
              f"- ours: {versions.get('ours', '?')}, repository {env.get('git_head')}"
              f"{' (native/ or freecad_mesher/ modified)' if env.get('git_dirty_ours') else ''}, fcm-tet sha256 "
              f"{snapshot.get('fcm_tet_sha256_16', '?')}… built {snapshot.get('fcm_tet_mtime', '?')}; FreeCAD "
              f"{versions.get('freecad', '?')}",
              f"- peers: Gmsh {versions.get('gmsh_hxt') or versions.get('gmsh_del') or '?'} (PyPI `gmsh`), Netgen "
              f"{versions.get('netgen', '?')} (PyPI `netgen-mesher`), {versions.get('cgal', 'CGAL ?')} (Debian "
              f"libcgal-dev, driver `bench/cgal_mesh3`), {versions.get('tetgen', 'TetGen ?')}",
              "- single-threaded: every job runs with OMP/TBB/OpenBLAS threads = 1; Gmsh `General.NumThreads=1`, "
              "`Mesh.MaxNumThreads1D/2D/3D=1`; Netgen `pyngcore.SetNumThreads(1)`; the CGAL driver is built "
              "with `Sequential_tag` and without TBB; TetGen and ours are sequential code"
              + ("; every job is pinned to one CPU (`sched_setaffinity`)." if any(
                  r.get("meta", {}).get("cpu_affinity") not in (None, "none") for r in runs) else
                 "; jobs were not pinned to one CPU in this run (see the notes under Failures)."),
              f"- timeouts: {env['timeouts_s']['small']:g} s (small), {env['timeouts_s']['large']:g} s (large); "
              "a large job whose small job predicts more (small wall x tet ratio) is not run and is recorded "
              "as a timeout.",
              "", "## What is measured", "",
              "Each mesher x part x size runs in its own process (`bench/jobs.py`). Loading the geometry "
              "(BREP into FreeCAD for ours and CGAL, STEP into Gmsh / Netgen) is not timed; the timed "
              "**wall s** is the meshing job from the geometry in memory to the tets in memory:", ""]
    for key in MESHER_NAMES:
        if key in env["meshers"]:
            lines.append(f"- **{MESHER_NAMES[key]}**: {TIMED[key]}")
    lines += ["", SIZE_MAPPING, "",
              "Columns: **CPU s** user + system time of the job (with its child processes); **step s** the "
              "mesher's own core step (ours / CGAL: the native process; Gmsh: the 3D step; TetGen: "
              "tetrahedralize; Netgen: not separable, blank); **tets/s** = tets / wall s; **ours÷** = our tets/s over "
              "this mesher's on the same part and size; **tets/CPU s** and **ours÷ CPU** the same on CPU time (less "
              "sensitive to other load on the machine); **edge/h** mean edge length over h; dihedral "
              "angles in degrees; **<5/<10/<15** tets whose smallest dihedral angle is under 5/10/15 "
              "degrees; **RR** radius ratio 3 r_in / R_circ (1 = regular); **peak MiB** the largest "
              "resident set of the job's process tree (Python interpreter and libraries included; "
              "**base** is the job process before meshing); **vol err %** mesh volume against the CAD "
              "volume. All quality numbers come from one function, `freecad_mesher.core.quality`, "
              "applied to every mesher's output.", ""]
    lines += _summary(env, runs)
    lines += ["", "## All runs", ""]
    header = ["part", "size", "h", "mesher", "wall s", "CPU s", "step s", "tets/s", "ours÷", "tets/CPU s",
              "ours÷ CPU", "vertices", "tets",
              "edge/h", "min dih", "max dih", "<5", "<10", "<15", "min RR", "mean RR", "peak MiB", "base",
              "vol err %"]
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|" + "---|" * len(header))
    for r in runs:
        if not _ok(r):
            lines.append(f"| {r['part']} | {r['size']} | {_fmt(r.get('max_size'), 4)} | {MESHER_NAMES[r['mesher']]} | "
                         f"{r['status'].replace('|', '/')} |" + " |" * (len(header) - 5))
            continue
        q = r["quality"]
        ratio = _ours_rate(runs, r)
        cpu_ratio = _ours_rate(runs, r, "tets_per_cpu_s")
        lines.append("| " + " | ".join([
            r["part"], r["size"], f"{r['max_size']:.4g}", MESHER_NAMES[r["mesher"]] + ("" if r["status"] == "ok" else f" ({r['status']})"),
            _fmt(r["wall_s"]), _fmt(r["cpu_s"]), _fmt(r.get("mesh_step_s")), f"{r['tets_per_s']:.0f}",
            "" if ratio is None or r["mesher"] == "ours" else f"{ratio:.2f}",
            f"{r['tets_per_cpu_s']:.0f}",
            "" if cpu_ratio is None or r["mesher"] == "ours" else f"{cpu_ratio:.2f}",
            str(q["vertices"]), str(q["tets"]), _fmt(r["edge_length_mean"] / r["max_size"]),
            _fmt(q["min_dihedral"]), _fmt(q["max_dihedral"]), str(q["tets_under_5"]), str(q["tets_under_10"]),
            str(q["tets_under_15"]), _fmt(q["min_radius_ratio"], 3), _fmt(q["mean_radius_ratio"], 3),
            f"{r['peak_rss_mib']:.0f}", f"{r.get('rss_before_job_mib') or 0:.0f}", _fmt(r["volume_error_pct"])]) + " |")
    failures = [r for r in runs if not _ok(r)]
    lines += ["", "## Failures and timeouts", ""]
    if not failures:
        lines.append("None.")
    for r in failures:
        lines.append(f"- {MESHER_NAMES[r['mesher']]} on {r['part']} ({r['size']}, h={_fmt(r.get('max_size'), 4)}): "
                     f"{r['status']}")
    threaded = [r for r in runs if _ok(r) and r["cpu_s"] > 1.15 * r["wall_s"] and r["cpu_s"] > 0.5]
    for r in threaded:
        lines.append(f"- {MESHER_NAMES[r['mesher']]} on {r['part']} ({r['size']}) used more than one CPU: "
                     f"{r['cpu_s']:.2f} CPU s in {r['wall_s']:.2f} s wall"
                     + ("" if r.get("meta", {}).get("cpu_affinity") not in (None, "none") else
                        " (this run did not pin jobs to one CPU; later runs do, see bench/jobs.py)"))
    inverted = [r for r in runs if _ok(r) and (r.get("inverted_tets") or r.get("zero_volume_tets"))]
    for r in inverted:
        lines.append(f"- {MESHER_NAMES[r['mesher']]} on {r['part']} ({r['size']}): {r['inverted_tets']} inverted, "
                     f"{r['zero_volume_tets']} zero-volume tets")
    lines += ["", "## Dihedral-angle histograms", "",
              "One PNG per part and size, one panel per mesher (1-degree bins, logarithmic count axis so "
              "that the few slivers show; the red lines are the minimum and maximum angle):", ""]
    for name in histograms:
        lines.append(f"- [{name}](histograms/{name}.png)")
    lines.append("")
    return "\n".join(lines)


def _summary(env, runs):
    lines = ["## Summary per mesher", "",
             "Over the runs of that mesher and size that finished (ok / runs). \"parts < 15°\" counts the "
             "parts with at least one tet whose smallest dihedral angle is under 15 degrees; \"median ours÷\" "
             "is the median over parts where both finished of our tets/s over this mesher's.", ""]
    header = ["mesher", "size", "ok / runs", "worst min dih", "median min dih", "parts < 15°", "median tets/s",
              "median ours÷", "median ours÷ CPU", "median peak MiB"]
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|" + "---|" * len(header))
    for label in env["size_labels"]:
        for key in MESHER_NAMES:
            if key not in env["meshers"]:
                continue
            mine = [r for r in runs if r["mesher"] == key and r["size"] == label]
            ok = [r for r in mine if _ok(r)]
            if not mine:
                continue
            if not ok:
                lines.append(f"| {MESHER_NAMES[key]} | {label} | 0 / {len(mine)} | | | | | | | |")
                continue
            worst = min(ok, key=lambda r: r["quality"]["min_dihedral"])
            ratios = [x for x in (_ours_rate(runs, r) for r in ok) if x is not None]
            cpu_ratios = [x for x in (_ours_rate(runs, r, "tets_per_cpu_s") for r in ok) if x is not None]
            lines.append("| " + " | ".join([
                MESHER_NAMES[key], label, f"{len(ok)} / {len(mine)}",
                f"{worst['quality']['min_dihedral']:.2f} ({worst['part']})",
                f"{statistics.median(r['quality']['min_dihedral'] for r in ok):.2f}",
                str(sum(r["quality"]["tets_under_15"] > 0 for r in ok)),
                f"{statistics.median(r['tets_per_s'] for r in ok):.0f}",
                "" if key == "ours" or not ratios else f"{statistics.median(ratios):.2f}",
                "" if key == "ours" or not cpu_ratios else f"{statistics.median(cpu_ratios):.2f}",
                f"{statistics.median(r['peak_rss_mib'] for r in ok):.0f}"]) + " |")
    return lines + _input_angle_bounds(runs)


def _input_angle_bounds(runs, target=20.0):
    """Parts whose own surface has a crease angle under `target` (fcm-tet's psc_min_crease_angle,
    on the tessellation): the tets on such a crease share that angle (on curved patches, give or take
    what the mesh's chords add), whatever the mesher."""
    bounds = {}
    for r in runs:
        stats = r.get("native_stats") or {}
        if r["mesher"] == "ours" and stats.get("psc_min_crease_angle", 180) < target:
            bounds[r["part"]] = (stats["psc_min_crease_angle"], int(stats["psc_min_crease_angle_edge"]))
    if not bounds:
        return []
    return ["", f"Parts whose input has a crease angle under {target:g} degrees (the interior dihedral angle of "
            "the solid there, on the tessellation): the tets on that crease share it, so no mesher's smallest "
            "dihedral angle exceeds it by more than what the chords of a curved patch there add: " + "; ".join(
                f"{part} {angle:.2f} (Edge{edge})" for part, (angle, edge) in sorted(bounds.items())) + "."]


def _histograms(folder, runs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    target = os.path.join(folder, "histograms")
    os.makedirs(target, exist_ok=True)
    written = []
    keys = []
    for r in runs:
        key = (r["part"], r["size"])
        if key not in keys:
            keys.append(key)
    for part, size in keys:
        mine = [r for r in runs if r["part"] == part and r["size"] == size]
        columns = 3
        rows = math.ceil(len(mine) / columns)
        figure, axes = plt.subplots(rows, columns, figsize=(12, 3.0 * rows), squeeze=False, sharex=True)
        for axis, r in zip(axes.flat, mine):
            axis.set_title(MESHER_NAMES[r["mesher"]], fontsize=10)
            axis.set_xlim(0, 180)
            axis.set_xticks(range(0, 181, 30))
            if not _ok(r):
                axis.text(90, 0.5, textwrap.fill(r["status"][:160], 48), ha="center", va="center", fontsize=8,
                          transform=axis.get_xaxis_transform())
                axis.set_yticks([])
                continue
            counts = r["dihedral_histogram_1deg"]
            axis.bar(range(180), counts, width=1.0, align="edge", color="#4a7ab5")
            axis.set_yscale("log")
            q = r["quality"]
            for angle in (q["min_dihedral"], q["max_dihedral"]):
                axis.axvline(angle, color="red", linewidth=0.8)
            axis.text(0.98, 0.95, f"{q['tets']} tets\nmin {q['min_dihedral']:.2f}°\nmax {q['max_dihedral']:.2f}°",
                      ha="right", va="top", fontsize=8, transform=axis.transAxes)
        for axis in list(axes.flat)[len(mine):]:
            axis.axis("off")
        for axis in axes[-1]:
            axis.set_xlabel("dihedral angle (degrees)")
        h = next((r.get("max_size") for r in mine if r.get("max_size")), None)
        figure.suptitle(f"{part}, {size} (h = {h:.4g} mm): dihedral angles" if h else part, fontsize=11)
        figure.tight_layout()
        name = f"{part}-{size}"
        figure.savefig(os.path.join(target, name + ".png"), dpi=70)
        plt.close(figure)
        written.append(name)
    return written


if __name__ == "__main__":
    write(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "results"))
