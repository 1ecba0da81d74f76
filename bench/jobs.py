"""One meshing job in its own process (run.py starts one per mesher x part x size):

    python bench/jobs.py MESHER PART_JSON MAX_SIZE OUT_PREFIX

Loads the part (not timed), runs the whole meshing job of MESHER (timed: wall and CPU), writes
OUT_PREFIX.npz (nodes (n, 3), tets (t, 4), 0-based) and OUT_PREFIX.json (times, versions,
the mesher's own statistics, the resident memory before the job). Quality is measured by run.py,
with the same function for every mesher.

What the timed section holds, per mesher (the results table repeats it):
  ours        mesh_shape(): B-rep inventory, tagged tessellation, PSC file, fcm-tet subprocess,
              reading its output, snapping boundary nodes onto the CAD, the quality report
  cgal        the same inventory + tessellation + PSC file, the cgal-mesh3 subprocess
              (domain, refinement, ODT, perturb, exude, MEDIT output), reading its output
  gmsh_del    1D + 2D + 3D (Delaunay, Algorithm3D=1) + default optimisation, nodes/tets to numpy
  gmsh_hxt    1D + 2D + 3D (HXT, Algorithm3D=10) + Optimize, nodes/tets to numpy
              (both, and TetGen's Gmsh surface, with FreeCAD's MeshSizeFromCurvature = 12)
  netgen      OCCGeometry.GenerateMesh(maxh) (surface, volume, optimisation), nodes/tets to numpy
  tetgen      Gmsh 1D + 2D surface of the STEP, then TetGen -pq -a<V> (V = volume of the regular
              tet of edge max_size) through the `tetgen` package, nodes/tets to numpy
"""
import json
import math
import os
import resource
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

for _key, _value in common.SINGLE_THREAD_ENV.items():
    os.environ[_key] = _value

import numpy as np  # noqa: E402

MESHERS = ("ours", "gmsh_del", "gmsh_hxt", "netgen", "cgal", "tetgen")


def rss_mib(field="VmRSS"):
    """This process's resident set (VmRSS) or its peak since exec (VmHWM), MiB."""
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def cpu_seconds():
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


class Timer:
    def __enter__(self):
        self.wall0, self.cpu0 = time.perf_counter(), cpu_seconds()
        return self

    def __exit__(self, *exc):
        self.wall = time.perf_counter() - self.wall0
        self.cpu = cpu_seconds() - self.cpu0


# ---------------------------------------------------------------- ours and CGAL (FreeCAD side)

def _freecad_shape(part):
    common.add_ours_to_path()
    common.add_freecad_to_path()
    import FreeCAD  # noqa: F401
    import Part
    shape = Part.read(part["brep"])
    return shape, FreeCAD


def load_ours(part, h):
    shape, FreeCAD = _freecad_shape(part)
    from freecad_mesher.app.pipeline import mesh_shape
    from freecad_mesher.core.parameters import MeshParameters
    executable = common.ours_executable()
    version = subprocess.run([executable, "--version"], capture_output=True, text=True).stdout.strip()

    def job():
        parameters = MeshParameters(max_size=h, element_order="1st")
        mesh = mesh_shape(shape, parameters, executable=executable)
        stats = dict(mesh.native_stats)
        return mesh.nodes, mesh.volumes, {"native_stats": stats,
                                          "mesh_step_s": stats.get("time_total"),
                                          "parameters": parameters.native_arguments()}
    return job, {"version": version, "freecad": ".".join(FreeCAD.Version()[:3])}


def cgal_arguments(h):
    """Our max_size is an edge length; CGAL's facet and cell sizes are circumradii. Map h to the
    circumradius of the equilateral triangle / regular tet of edge h; edge_size (distance of
    protecting balls on features) is h itself; facet distance and radius-edge as ours."""
    return ["--edge-size", repr(h), "--facet-size", repr(h / math.sqrt(3.0)),
            "--facet-distance", repr(h / 10.0), "--cell-size", repr(h * math.sqrt(6.0) / 4.0),
            "--facet-angle", "25", "--cell-radius-edge", "2", "--seed", "0"]


SHARP_DEGREES = 10.0


def sharp_edges(inventory):
    """B-rep edge numbers along which the two faces' normals differ by more than SHARP_DEGREES
    somewhere (sampled at 7 points): the creases. Tangent edges (fillet borders) and seams are
    left out of CGAL's features: CGAL 5.5's protection of feature curves does not terminate
    where protected curves meet tangentially (seen on fillets_holes: stuck in
    Protect_edges_sizing_field), and Mesh_3 is normally given sharp features only."""
    faces_of = {}
    for face_number, edge_numbers in inventory.face_edges.items():
        for number in edge_numbers:
            faces_of.setdefault(number, []).append(face_number)
    sharp = set()
    for number, face_numbers in faces_of.items():
        distinct = sorted(set(face_numbers))
        if len(distinct) != 2:
            continue  # a seam (one face on both sides)
        edge = inventory.edge(number)
        first, last = edge.ParameterRange
        for k in range(7):
            point = edge.valueAt(first + (last - first) * (k + 0.5) / 7.0)
            normals = []
            for face_number in distinct:
                face = inventory.face(face_number)
                u, v = face.Surface.parameter(point)
                normals.append(face.normalAt(u, v))
            cosine = max(-1.0, min(1.0, normals[0].dot(normals[1]) / (normals[0].Length * normals[1].Length)))
            if math.degrees(math.acos(cosine)) > SHARP_DEGREES:
                sharp.add(number)
                break
    return sharp


def load_cgal(part, h, workdir):
    shape, FreeCAD = _freecad_shape(part)
    from freecad_mesher.app.inventory import take_inventory
    from freecad_mesher.app.tessellation import tessellate
    from freecad_mesher.core.medit import read_mesh, write_mesh
    driver = common.CGAL_DRIVER
    version = subprocess.run([driver, "--version"], capture_output=True, text=True).stdout.strip()
    psc = os.path.join(workdir, "cgal_input.mesh")
    output = os.path.join(workdir, "cgal_output.mesh")

    def job():
        t0 = time.perf_counter()
        inventory = take_inventory(shape)
        surface = tessellate(inventory, h)
        sharp = sharp_edges(inventory)
        keep = np.isin(surface.crease_ids, sorted(sharp))
        surface.crease_segments, surface.crease_ids = surface.crease_segments[keep], surface.crease_ids[keep]
        write_mesh(psc, surface.to_medit())
        t_tessellation = time.perf_counter() - t0
        run = subprocess.run([driver, psc, output, *cgal_arguments(h)], capture_output=True, text=True)
        if run.returncode != 0:
            raise RuntimeError(f"cgal-mesh3 exit {run.returncode}: {run.stderr.strip()[-300:]}")
        stats = json.loads([line for line in run.stdout.splitlines() if line.startswith("STATS ")][-1][6:])
        mesh = read_mesh(output)
        stats["time_tessellation"] = t_tessellation
        stats["psc_triangles"] = len(surface.triangles)
        stats["feature_edges"] = f"{len(sharp)} sharp of {len(inventory.edges)} B-rep edges"
        return mesh.vertices, mesh.tetrahedra, {"native_stats": stats, "mesh_step_s": stats["time_total"],
                                                "parameters": cgal_arguments(h)}
    return job, {"version": version, "freecad": ".".join(FreeCAD.Version()[:3])}


# ---------------------------------------------------------------- Gmsh, Netgen, TetGen

# Elements per 2 pi radians on curved surfaces: FreeCAD's Gmsh mesh objects default to 12
# (MeshSizeFromCurvature; Gmsh alone to 0), and so does our size_from_curvature.
GMSH_SIZE_FROM_CURVATURE = 12


def _gmsh_session(part):
    import gmsh
    gmsh.initialize(["-noenv"])
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", GMSH_SIZE_FROM_CURVATURE)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", 1)
    for dim in ("1D", "2D", "3D"):
        gmsh.option.setNumber(f"Mesh.MaxNumThreads{dim}", 1)
    gmsh.model.add(part["name"])
    gmsh.model.occ.importShapes(part["step"])
    gmsh.model.occ.synchronize()
    return gmsh


def _gmsh_mesh(gmsh, dim):
    """Gmsh's nodes (n, 3) and its elements of dimension `dim` (tets or triangles), 0-based."""
    tags, coords, _ = gmsh.model.mesh.getNodes()
    index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    expected_type, corners = {3: (4, 4), 2: (2, 3)}[dim]
    elements = []
    for element_type, _, node_tags in zip(*gmsh.model.mesh.getElements(dim)):
        if element_type != expected_type:
            raise RuntimeError(f"Gmsh made {dim}D elements of type {element_type}, not {expected_type}")
        elements.append(index[node_tags.astype(np.int64)].reshape(-1, corners))
    if not elements:
        raise RuntimeError(f"Gmsh made no {dim}D elements")
    return coords.reshape(-1, 3), np.vstack(elements)


def load_gmsh(part, h, algorithm):
    gmsh = _gmsh_session(part)

    def job():
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        gmsh.option.setNumber("Mesh.Algorithm3D", algorithm)
        gmsh.option.setNumber("Mesh.Optimize", 1)
        t0 = time.perf_counter()
        gmsh.model.mesh.generate(2)
        t1 = time.perf_counter()
        gmsh.model.mesh.generate(3)
        t2 = time.perf_counter()
        nodes, tets = _gmsh_mesh(gmsh, 3)
        return nodes, tets, {"mesh_step_s": t2 - t1, "surface_s": t1 - t0,
                                        "parameters": {"Mesh.MeshSizeMax": h, "Mesh.Algorithm3D": algorithm,
                                                       "Mesh.Optimize": 1,
                                                       "Mesh.MeshSizeFromCurvature": GMSH_SIZE_FROM_CURVATURE}}
    return job, {"version": gmsh.__version__}


def load_netgen(part, h):
    import netgen
    import pyngcore
    from netgen.occ import OCCGeometry
    pyngcore.SetNumThreads(1)
    geometry = OCCGeometry(part["step"])

    def job():
        mesh = geometry.GenerateMesh(maxh=h)
        nodes = np.array([point.p for point in mesh.Points()], dtype=float)
        tets = mesh.Elements3D().NumPy()["nodes"].astype(np.int64) - 1  # Netgen points are 1-based
        if tets.shape[1] != 4:
            raise RuntimeError(f"Netgen made elements with {tets.shape[1]} nodes")
        return nodes, tets, {"parameters": {"maxh": h}}
    return job, {"version": netgen.__version__, "threads": pyngcore.GetNumThreads()}


def tetgen_switches(h):
    return "pqa%.6gQ" % (h ** 3 / (6.0 * math.sqrt(2.0)))


def load_tetgen(part, h):
    import tetgen
    gmsh = _gmsh_session(part)

    def job():
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        t0 = time.perf_counter()
        gmsh.model.mesh.generate(2)
        nodes, triangles = _gmsh_mesh(gmsh, 2)
        used = np.unique(triangles)
        remap = np.full(len(nodes), -1, dtype=np.int64)
        remap[used] = np.arange(len(used))
        t1 = time.perf_counter()
        result = tetgen.TetGen(nodes[used], remap[triangles]).tetrahedralize(switches=tetgen_switches(h))
        t2 = time.perf_counter()
        return np.asarray(result[0], dtype=float), np.asarray(result[1], dtype=np.int64), {
            "mesh_step_s": t2 - t1, "surface_s": t1 - t0, "surface_triangles": len(triangles),
            "parameters": {"gmsh Mesh.MeshSizeMax": h, "gmsh Mesh.MeshSizeFromCurvature": GMSH_SIZE_FROM_CURVATURE,
                           "switches": tetgen_switches(h)}}
    return job, {"version": f"tetgen (PyPI) {tetgen.__version__}", "gmsh": gmsh.__version__}


def pin_to_one_cpu():
    """Single-threaded for real: the job and every thread or process it starts may run on one CPU
    only (BENCH_CPU, default the last one; BENCH_CPU=none to leave it free). Netgen uses a second
    thread now and then despite SetNumThreads(1) (CPU time above wall time on two parts)."""
    choice = os.environ.get("BENCH_CPU", str(os.cpu_count() - 1))
    if choice != "none":
        os.sched_setaffinity(0, {int(choice)})
    return choice


def main(argv):
    mesher, part_json, h, prefix = argv[1], argv[2], float(argv[3]), argv[4]
    cpu = pin_to_one_cpu()
    with open(part_json) as stream:
        part = json.load(stream)
    workdir = os.path.dirname(prefix)
    meta = {"mesher": mesher, "part": part["name"], "max_size": h, "pid": os.getpid(), "cpu_affinity": cpu}
    with Timer() as load:
        if mesher == "ours":
            job, info = load_ours(part, h)
        elif mesher == "cgal":
            job, info = load_cgal(part, h, workdir)
        elif mesher == "gmsh_del":
            job, info = load_gmsh(part, h, 1)
        elif mesher == "gmsh_hxt":
            job, info = load_gmsh(part, h, 10)
        elif mesher == "netgen":
            job, info = load_netgen(part, h)
        elif mesher == "tetgen":
            job, info = load_tetgen(part, h)
        else:
            raise SystemExit(f"unknown mesher {mesher!r}; known: {', '.join(MESHERS)}")
    meta.update(info)
    meta["load_s"] = load.wall
    meta["rss_before_job_mib"] = rss_mib()
    with Timer() as timed:
        nodes, tets, details = job()
    meta.update(details)
    meta["wall_s"] = timed.wall
    meta["cpu_s"] = timed.cpu
    # Peak memory, read here rather than from the parent's wait4: a child's ru_maxrss starts at
    # its parent's resident set at fork (the benchmark process's, ~100 MiB late in a run). VmHWM
    # is this process's own peak since exec; a child process of the job (fcm-tet, cgal-mesh3)
    # reports at least the job's RSS at its fork, which is below VmHWM, so the max is exact.
    meta["job_peak_rss_mib"] = rss_mib("VmHWM")
    meta["children_max_rss_mib"] = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    np.savez(prefix + ".npz", nodes=np.asarray(nodes, dtype=float), tets=np.asarray(tets, dtype=np.int64))
    with open(prefix + ".json", "w") as out:
        json.dump(meta, out, indent=1, default=str)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
