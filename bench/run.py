"""The benchmark: CAD parts x two sizes x {ours, Gmsh Delaunay, Gmsh HXT, Netgen, CGAL Mesh_3,
TetGen}, each job in its own process with a timeout, quality measured by one function for all.

    bash bench/run.sh                 # setup + full run (bench/results/)
    bash bench/run.sh --quick         # three parts, small size only (bench/results-quick/)
    bench/.venv/bin/python bench/run.py --calibrate   # re-pick the sizes (bench/sizes.json)

Options: --parts a,b  --meshers ours,netgen  --sizes small,large  --out DIR
         --timeout-small S  --timeout-large S  --no-snapshot
"""
import argparse
import datetime
import hashlib
import json
import math
import os
import platform
import shlex
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402
import report  # noqa: E402

import numpy as np  # noqa: E402

PYTHON = sys.executable
MESHERS = ("ours", "gmsh_del", "gmsh_hxt", "netgen", "cgal", "tetgen")
PART_ORDER = ("long_box", "fillets_holes", "flange", "thin_plate", "wedge30", "sphere", "torus",
              "step_capacitor", "step_dpak", "step_bracket")
QUICK_PARTS = ("long_box", "fillets_holes", "wedge30")
TARGETS = {"small": 10_000, "large": 200_000}
SIZES_FILE = os.path.join(common.BENCH, "sizes.json")
WORK = os.path.join(common.BENCH, "work")
GEOMETRY = os.path.join(WORK, "geometry")
RUNS = os.path.join(WORK, "runs")  # main() makes it per results folder
# Tets per (volume / max_size^3) of our mesher, measured on the long box; only a first guess.
OURS_TETS_PER_VOLUME = 35.6


# ---------------------------------------------------------------- processes

def _descendants(pid):
    children = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as stat:
                fields = stat.read().rsplit(")", 1)[1].split()
            children.setdefault(int(fields[1]), []).append(int(entry))
        except (OSError, IndexError, ValueError):
            continue
    found, stack = [], [pid]
    while stack:
        for child in children.get(stack.pop(), []):
            found.append(child)
            stack.append(child)
    return found


def _kill_tree(pid):
    """Kill the job process and every process it started (fcm-tet runs in its own session)."""
    for victim in reversed(_descendants(pid)):
        try:
            os.kill(victim, signal.SIGKILL)
        except ProcessLookupError:
            pass
    try:
        os.killpg(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def run_process(command, timeout, log_path):
    """Run `command`; return (exit code or None on timeout, wall s, rusage of its process tree)."""
    env = dict(os.environ, **common.SINGLE_THREAD_ENV)
    with open(log_path, "w") as log:
        started = time.perf_counter()
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL, start_new_session=True, env=env)
        timed_out = False
        while True:
            pid, status, usage = os.wait4(process.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() - started > timeout:
                timed_out = True
                _kill_tree(process.pid)
                pid, status, usage = os.wait4(process.pid, 0)
                break
            time.sleep(0.02)
        wall = time.perf_counter() - started
        process.returncode = os.waitstatus_to_exitcode(status)
    return (None if timed_out else process.returncode), wall, usage


def _log_tail(path, lines=6):
    try:
        with open(path, errors="replace") as stream:
            text = [line.strip() for line in stream if line.strip()]
    except OSError:
        return ""
    errors = [line for line in text if "Error" in line or "ERROR" in line or "error" in line]
    chosen = errors[-1:] if errors else text[-lines:]
    return " | ".join(chosen)[-400:]


# ---------------------------------------------------------------- one job

def measure(nodes, tets, part_volume):
    from freecad_mesher.core.quality import dihedral_angles, quality_report, signed_volumes
    quality = quality_report(nodes, tets).as_dict()
    angles = dihedral_angles(nodes, tets)
    histogram, _ = np.histogram(angles, bins=180, range=(0.0, 180.0))
    volumes = signed_volumes(nodes, tets)
    positive, negative = int((volumes > 0).sum()), int((volumes < 0).sum())
    edges = np.sort(np.vstack([tets[:, [i, j]] for i in range(4) for j in range(i + 1, 4)]), axis=1)
    edges = np.unique(edges, axis=0)
    lengths = np.linalg.norm(nodes[edges[:, 0]] - nodes[edges[:, 1]], axis=1)
    return {
        "quality": quality,
        "dihedral_histogram_1deg": histogram.tolist(),
        "mesh_volume": float(np.abs(volumes).sum()),
        "volume_error_pct": float(100.0 * (np.abs(volumes).sum() - part_volume) / part_volume),
        "inverted_tets": min(positive, negative),
        "zero_volume_tets": int(len(volumes) - positive - negative),
        "edge_length_mean": float(lengths.mean()),
        "edge_length_max": float(lengths.max()),
    }


def run_job(mesher, part, size_label, h, timeout):
    tag = f"{part['name']}-{size_label}-{mesher}"
    folder = os.path.join(RUNS, tag)
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    prefix = os.path.join(folder, "job")
    command = [PYTHON, os.path.join(common.BENCH, "jobs.py"), mesher, os.path.join(GEOMETRY, f"{part['name']}.json"),
               repr(h), prefix]
    record = {"part": part["name"], "size": size_label, "max_size": h, "mesher": mesher,
              "timeout_s": timeout, "load_average_before": os.getloadavg()[0]}
    code, process_wall, usage = run_process(command, timeout, prefix + ".log")
    record["process_wall_s"] = process_wall
    # Not the peak of the job: a child's ru_maxrss starts at this process's RSS at fork (see jobs.py).
    record["wait4_max_rss_mib"] = usage.ru_maxrss / 1024.0
    record["process_cpu_s"] = usage.ru_utime + usage.ru_stime
    if code is None:
        record["status"] = f"timeout: killed after {timeout:g} s"
    elif code != 0 or not os.path.exists(prefix + ".npz"):
        reason = _log_tail(prefix + ".log") or f"exit code {code}"
        record["status"] = f"failed: {reason}" + ("" if code == 0 else f" (exit {code})")
    else:
        with open(prefix + ".json") as stream:
            meta = json.load(stream)
        data = np.load(prefix + ".npz")
        nodes, tets = data["nodes"], data["tets"]
        record.update({key: meta.get(key) for key in
                       ("wall_s", "cpu_s", "load_s", "mesh_step_s", "surface_s", "rss_before_job_mib",
                        "children_max_rss_mib", "version", "parameters", "native_stats")})
        record["peak_rss_mib"] = max(meta["job_peak_rss_mib"], meta["children_max_rss_mib"])
        record["meta"] = {k: v for k, v in meta.items() if k not in record}
        if len(tets) == 0:
            record["status"] = "failed: no tetrahedra"
        else:
            record.update(measure(nodes, tets, part["volume"]))
            record["tets_per_s"] = len(tets) / meta["wall_s"]
            record["tets_per_cpu_s"] = len(tets) / max(meta["cpu_s"], 1e-9)
            record["status"] = "ok"
            status = (meta.get("native_stats") or {}).get("status")
            if mesher == "ours" and status not in (None, "success"):
                record["status"] = f"ok (native status {status})"
    shutil.rmtree(folder, ignore_errors=True) if record["status"].startswith("ok") else None
    record["load_average_after"] = os.getloadavg()[0]
    return record


# ---------------------------------------------------------------- setup of a run

def snapshot_ours(folder):
    """Freeze our mesher for the run: fcm-tet and the freecad_mesher package copied to `folder`
    (another engineer may rebuild native/ meanwhile); the jobs find it through the environment."""
    executable = os.path.join(common.REPOSITORY, "native", "build", "fcm-tet")
    if not os.path.isfile(executable):
        raise SystemExit(f"{executable} is missing: build native/ first "
                         f"(cmake -S native -B native/build -DCMAKE_BUILD_TYPE=Release && cmake --build native/build)")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    shutil.copy2(executable, os.path.join(folder, "fcm-tet"))
    shutil.copytree(os.path.join(common.REPOSITORY, "freecad_mesher"), os.path.join(folder, "freecad_mesher"),
                    ignore=shutil.ignore_patterns("__pycache__", "gui"))
    os.environ["BENCH_OURS_ROOT"] = folder
    os.environ["BENCH_OURS_EXE"] = os.path.join(folder, "fcm-tet")
    with open(os.path.join(folder, "fcm-tet"), "rb") as stream:
        digest = hashlib.sha256(stream.read()).hexdigest()[:16]
    return {"fcm_tet_sha256_16": digest,
            "fcm_tet_mtime": datetime.datetime.fromtimestamp(os.path.getmtime(executable)).isoformat(timespec="seconds")}


def _git(*args):
    try:
        return subprocess.run(["git", "-C", common.REPOSITORY, *args], capture_output=True, text=True,
                              timeout=30).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return ""


def machine():
    cpu = ""
    with open("/proc/cpuinfo") as info:
        for line in info:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    memory = ""
    with open("/proc/meminfo") as info:
        for line in info:
            if line.startswith("MemTotal"):
                memory = f"{int(line.split()[1]) / 1024 / 1024:.1f} GiB"
    debian = open("/etc/debian_version").read().strip() if os.path.exists("/etc/debian_version") else ""
    return {"nproc": os.cpu_count(), "cpu": cpu, "memory": memory, "kernel": platform.release(),
            "debian": debian, "python": platform.python_version()}


def prepare_geometry(names):
    os.makedirs(GEOMETRY, exist_ok=True)
    code, _, _ = run_process([PYTHON, os.path.join(common.BENCH, "parts.py"), GEOMETRY, *names], 600,
                             os.path.join(WORK, "parts.log"))
    with open(os.path.join(WORK, "parts.log")) as stream:
        print(stream.read(), end="")
    parts = {}
    for name in names:
        path = os.path.join(GEOMETRY, f"{name}.json")
        if os.path.exists(path):
            with open(path) as stream:
                parts[name] = json.load(stream)
    return parts


def load_sizes():
    with open(SIZES_FILE) as stream:
        return json.load(stream)


# ---------------------------------------------------------------- calibration

def calibrate(parts, timeout):
    """Pick max_size per part and size so that OUR mesher lands near 10k and 200k tets."""
    sizes = load_sizes() if os.path.exists(SIZES_FILE) else {}
    sizes.pop("_comment", None)
    for name, part in parts.items():
        entry = {}
        h = (OURS_TETS_PER_VOLUME * part["volume"] / TARGETS["small"]) ** (1.0 / 3.0)
        for label in ("small", "large"):
            target = TARGETS[label]
            best = None
            first_try = h
            for _ in range(5):
                record = run_job("ours", part, f"calibrate-{label}", h, timeout)
                if not record["status"].startswith("ok"):
                    print(f"  {name} {label} h={h:.4g}: {record['status']}", flush=True)
                    # Our mesher failed at this size: try between it and the best size so far.
                    h = math.sqrt(h * best[0]) if best else h * 0.93
                    continue
                tets = record["quality"]["tets"]
                print(f"  {name} {label} h={h:.4g}: {tets} tets", flush=True)
                if best is None or abs(np.log(tets / target)) < abs(np.log(best[1] / target)):
                    best = (h, tets)
                if abs(tets / target - 1.0) < 0.12:
                    break
                h = h * (tets / target) ** (1.0 / 3.0)
            if best is None:
                # Never succeeded: keep the size the volume scaling predicts; the run records the failure.
                best = (first_try, None)
                entry[f"{label}_note"] = "our mesher failed at every size tried during calibration"
            entry[label] = float(f"{best[0]:.4g}")
            entry[f"{label}_tets_at_calibration"] = best[1]
            if best[1] is None:
                h = best[0] * (TARGETS[label] / TARGETS["large"]) ** (1.0 / 3.0)
                continue
            h = best[0] * (best[1] / TARGETS["large"]) ** (1.0 / 3.0)
        sizes[name] = entry
        with open(SIZES_FILE, "w") as out:
            json.dump({"_comment": "max_size (mm) per part, picked by `run.py --calibrate` so that our "
                                   "mesher lands near 10k (small) and 200k (large) tets; every peer gets "
                                   "the same max_size", **sizes}, out, indent=1)
    print(f"wrote {SIZES_FILE}")


# ---------------------------------------------------------------- main

def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="three parts, small size only")
    parser.add_argument("--parts", help="comma-separated part names (default: all)")
    parser.add_argument("--meshers", help=f"comma-separated, of {','.join(MESHERS)}")
    parser.add_argument("--sizes", help="small,large (default both; --quick: small)")
    parser.add_argument("--out", help="results folder (default bench/results, --quick: bench/results-quick)")
    parser.add_argument("--timeout-small", type=float, default=300.0)
    parser.add_argument("--timeout-large", type=float, default=600.0)
    parser.add_argument("--calibrate", action="store_true", help="re-pick bench/sizes.json with our mesher")
    parser.add_argument("--no-snapshot", action="store_true", help="use native/build and freecad_mesher/ directly")
    parser.add_argument("--matched-from", metavar="RESULTS_JSON",
                        help="run the peers (default gmsh_del,gmsh_hxt,netgen,tetgen) at the large size once "
                             "more, with h scaled so that each lands near our tet count of that run "
                             "(h x (N_peer / N_ours)^(1/3)); results in bench/results-matched/")
    args = parser.parse_args()
    if args.matched_from:
        args.meshers = args.meshers or "gmsh_del,gmsh_hxt,netgen,tetgen"
        args.sizes = "large"
        args.out = args.out or os.path.join(common.BENCH, "results-matched")

    names = args.parts.split(",") if args.parts else list(QUICK_PARTS if args.quick else PART_ORDER)
    meshers = args.meshers.split(",") if args.meshers else list(MESHERS)
    size_labels = args.sizes.split(",") if args.sizes else (["small"] if args.quick else ["small", "large"])
    unknown = [m for m in meshers if m not in MESHERS] + [s for s in size_labels if s not in TARGETS]
    if unknown:
        raise SystemExit(f"unknown mesher or size: {unknown}")
    out = args.out or os.path.join(common.BENCH, "results-quick" if args.quick else "results")
    if args.calibrate:
        out = os.path.join(common.BUILD, "calibration")

    global RUNS
    RUNS = os.path.join(WORK, "runs-" + os.path.basename(os.path.abspath(out)))
    started = time.time()
    snapshot = {} if args.no_snapshot else snapshot_ours(
        os.path.join(common.BUILD, "snapshot-" + os.path.basename(os.path.abspath(out))))
    common.add_ours_to_path()
    parts = prepare_geometry(names)
    if args.calibrate:
        calibrate(parts, args.timeout_large)
        return 0
    sizes = load_sizes()

    environment = {
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "command": "bash bench/run.sh " + " ".join(shlex.quote(a) for a in sys.argv[1:]),
        "machine": machine(),
        "load_average_start": os.getloadavg(),
        "git_head": _git("rev-parse", "--short", "HEAD"),
        "git_dirty_ours": bool(_git("status", "--porcelain", "--", "native", "freecad_mesher")),
        "ours_snapshot": snapshot,
        "parts": {name: parts[name] for name in parts},
        "sizes": {name: sizes.get(name) for name in parts},
        "meshers": meshers,
        "size_labels": size_labels,
        "timeouts_s": {"small": args.timeout_small, "large": args.timeout_large},
    }
    records = []
    os.makedirs(out, exist_ok=True)

    def save():
        environment["elapsed_s"] = time.time() - started
        environment["load_average_end"] = os.getloadavg()
        with open(os.path.join(out, "results.json"), "w") as stream:
            json.dump({"environment": environment, "runs": records}, stream, indent=1, default=str)

    if args.matched_from:
        environment["matched_from"] = os.path.relpath(os.path.abspath(args.matched_from), common.REPOSITORY)
        environment["size_labels"] = ["large_matched"]
        environment["meshers"] = ["ours"] + [m for m in meshers if m != "ours"]
        run_matched(args, parts, meshers, records, save)
        save()
        report.write(out)
        print(f"done in {time.time() - started:.0f} s: {out}/results.md")
        return 0

    # All parts at the small size first, then the large: a run cut short still has a full table.
    for label in size_labels:
        for name in names:
            if name not in parts:
                for mesher in meshers:
                    records.append({"part": name, "size": label, "mesher": mesher,
                                    "status": "failed: the part could not be built (see work/parts.log)"})
                continue
            h = (sizes.get(name) or {}).get(label)
            if h is None:
                raise SystemExit(f"no {label} size for {name} in {SIZES_FILE}: run with --calibrate")
            timeout = args.timeout_small if label == "small" else args.timeout_large
            for mesher in meshers:
                skip = _predicted_timeout(records, name, mesher, label, sizes.get(name), timeout)
                if skip:
                    record = {"part": name, "size": label, "max_size": h, "mesher": mesher, "status": skip}
                else:
                    record = run_job(mesher, parts[name], label, h, timeout)
                records.append(record)
                print(_one_line(record), flush=True)
                save()
    save()
    report.write(out)
    print(f"done in {time.time() - started:.0f} s: {out}/results.md")
    return 0


def run_matched(args, parts, meshers, records, save):
    """Each peer again at the large size, at the h that should give it our tet count."""
    with open(args.matched_from) as stream:
        previous = json.load(stream)["runs"]

    def find(part, mesher):
        return next((r for r in previous if r["part"] == part and r["size"] == "large" and r["mesher"] == mesher
                     and r["status"].startswith("ok")), None)

    for name in parts:
        ours = find(name, "ours")
        if ours is None:
            continue
        records.append(dict(ours, size="large_matched", note=f"copied from {args.matched_from}"))
        for mesher in meshers:
            peer = find(name, mesher)
            if peer is None:
                continue
            h = peer["max_size"] * (peer["quality"]["tets"] / ours["quality"]["tets"]) ** (1.0 / 3.0)
            record = run_job(mesher, parts[name], "large_matched", float(f"{h:.4g}"), args.timeout_large)
            record["same_h_tets"] = peer["quality"]["tets"]
            records.append(record)
            print(_one_line(record), flush=True)
            save()


def _predicted_timeout(records, part, mesher, label, part_sizes, timeout):
    """Skip a large job that would not finish in time, judged from the same mesher's small job."""
    if label != "large":
        return None
    small = next((r for r in records if r["part"] == part and r["mesher"] == mesher and r["size"] == "small"), None)
    if small is None:
        return None
    if small["status"].startswith("timeout"):
        return f"timeout: not run, the small job already timed out ({small['status']})"
    if not small["status"].startswith("ok"):
        return None
    # How many times more tets the large job makes: our calibration counts where both are known;
    # for ours with only the large count known, that count over what the small job made (a part
    # whose tet count ignores h, such as the step capacitor's 0.1 mm slot, would otherwise be
    # predicted 6x too slow); else the volume scaling (h_small / h_large)^3.
    known = part_sizes.get("large_tets_at_calibration"), part_sizes.get("small_tets_at_calibration")
    small_tets = (small.get("quality") or {}).get("tets")
    if all(known):
        ratio = known[0] / known[1]
    elif mesher == "ours" and known[0] and small_tets:
        ratio = known[0] / small_tets
    else:
        ratio = (part_sizes["small"] / part_sizes["large"]) ** 3
    predicted = small["wall_s"] * ratio
    if predicted > timeout:
        return (f"timeout: not run, predicted {predicted:.0f} s > {timeout:g} s "
                f"(small job {small['wall_s']:.0f} s x {ratio:.0f})")
    return None


def _one_line(record):
    if not record["status"].startswith("ok"):
        return f"{record['part']:15s} {record['size']:5s} {record['mesher']:9s} {record['status']}"
    q = record["quality"]
    return (f"{record['part']:15s} {record['size']:5s} {record['mesher']:9s} h={record['max_size']:<7.4g} "
            f"{q['tets']:8d} tets {record['wall_s']:7.2f} s {record['tets_per_s']:9.0f} tets/s "
            f"min/max dih {q['min_dihedral']:5.2f}/{q['max_dihedral']:6.2f} <5/10/15 "
            f"{q['tets_under_5']}/{q['tets_under_10']}/{q['tets_under_15']} peak {record['peak_rss_mib']:.0f} MiB "
            f"cpu {record['cpu_s']:.2f} s")


if __name__ == "__main__":
    sys.exit(main())
