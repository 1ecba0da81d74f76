"""The whole data path for one shape, independent of any document (so a failure touches none):

inventory -> tagged tessellation -> fcm-tet subprocess (one per solid group) -> snapping and curving
-> VolumeMesh
"""
import dataclasses
import os
import tempfile
import time

import numpy as np

from ..core.errors import (InvalidParameterError, LocalDefectError, MesherCrashedError, MeshingCancelledError,
                           MeshingError, MeshingLimitError)
from ..core.local_refinement import FINEST_FRACTION_OF_MIN_SIZE, RefinementSpots
from ..core.medit import read_mesh, write_mesh
from ..core.metric import metric_field_from
from ..core.native_runner import TETRAHEDRAL_PROGRAM, NativeCall, run_mesher
from .anisotropic import anisotropic_call, merge_failure_hint
from .curvature_sizes import curvature_local_sizes
from .inventory import take_inventory
from .self_check import check_constraint_nodes, check_volume_mesh, small_feature_hint
from .shape_checks import check_shape
from .solid_groups import (group_label, local_sizes_of_group, merged_native_meshes, merged_native_stats,
                           with_part_solid_names)
from .tessellation import tessellate
from .volume_mesh import build_volume_mesh


def mesh_shape(shape, parameters, progress=None, should_cancel=None, executable=None, work_dir=None,
               metric=None, check_face_nodes=False):
    """Mesh `shape` with `parameters` (MeshParameters); returns a VolumeMesh or raises MeshingError.

    check_face_nodes runs FreeCAD's own node search on every face (self_check.check_constraint_nodes,
    about 1 ms a boundary node; make_mesh does), so that nodes off their face are refined like
    inverted elements (parameters.local_refinement_retries).

    metric None meshes with the interleaved isotropic mesher (fcm-tet); a metric (any form
    core.metric.metric_field_from accepts) with the anisotropic star-set mesher (fcm-aniso), whose
    sizes come from the metric alone. work_dir keeps the exchange files (input.mesh, output.mesh,
    local_sizes.txt or the metric's files) for inspection; by default they go to a temporary folder
    that is removed afterwards.
    """
    report = progress or (lambda *args: None)
    field = metric_field_from(metric) if metric is not None else None  # a bad metric fails first
    if field is not None and (parameters.local_sizes or parameters.size_field is not None):
        what = "local sizes (mesh regions) apply" if parameters.local_sizes else "a size field applies"
        raise InvalidParameterError(
            f"{what} to the interleaved mesher; the anisotropic mesher takes its sizes "
            f"from the metric: put the sizes into the metric field instead")
    report("inventory", 0, 1, "reading the B-rep")
    inventory = take_inventory(shape, parameters.fragment_overlaps)
    parameters = _with_sampled_size_field(parameters, inventory)
    check_shape(inventory, parameters)
    if field is not None and len(inventory.solids) > 1:
        raise InvalidParameterError(
            f"the anisotropic mesher meshes a single solid and this part has "
            f"{len(inventory.solids)}: mesh it with the interleaved mesher (algorithm='interleaved'), "
            f"which keeps the interfaces conforming")
    local_sizes = (meshed_local_sizes(inventory, parameters.local_sizes)
                   + curvature_local_sizes(inventory.faces, parameters)) if field is None else []
    _check_size(parameters, inventory, local_sizes)
    if field is None:
        def native_call(folder, sizes, attempt_parameters):
            return isotropic_call(folder, sizes, attempt_parameters, executable)
    else:
        # The metric sets the sizes, so no size field can refine where the mesh failed a check.
        parameters = dataclasses.replace(parameters, local_refinement_retries=0)

        def native_call(folder, sizes, attempt_parameters):
            return anisotropic_call(folder, field, inventory, attempt_parameters)
    report("tessellation", 0, 1, "tessellating faces and edges")
    surface = tessellate(inventory, parameters.max_size)
    if work_dir is not None:
        os.makedirs(work_dir, exist_ok=True)
        return _mesh_in(work_dir, inventory, surface, native_call, local_sizes, parameters, report, should_cancel,
                        check_face_nodes)
    with tempfile.TemporaryDirectory(prefix="freecad_mesher_") as folder:
        return _mesh_in(folder, inventory, surface, native_call, local_sizes, parameters, report, should_cancel,
                        check_face_nodes)


def _check_size(parameters, inventory, local_sizes):
    parameters.check_size_for(sum(solid.Volume for solid in inventory.solids),
                              _finer_solids(inventory, local_sizes), _box_of(inventory))


def meshed_local_sizes(inventory, local_sizes):
    """The user's (kind, index, size) regions on the entities of the shape meshed; an index the
    part does not have is an InvalidParameterError naming it."""
    counts = {"Solid": len(inventory.source.Solids), "Face": len(inventory.source.Faces),
              "Edge": len(inventory.source.Edges), "Vertex": len(inventory.source.Vertexes)}
    meshed = []
    for kind, index, size in local_sizes:
        if index > counts[kind]:
            raise InvalidParameterError(
                f"local size for {kind}{index}: the part has {counts[kind]} {kind.lower()}(s)")
        meshed += [(kind, number, size) for number in inventory.meshed_numbers(kind, index)]
    return meshed


def _with_sampled_size_field(parameters, inventory):
    """`parameters` with a size function sampled over the part (a file's field is already
    sampled); a min_size left to its default then follows the field's smallest size too."""
    if parameters.size_field is None:
        return parameters
    low, high = _box_of(inventory)
    sampled = parameters.size_field.sampled(low, high)
    samples_low, samples_high = sampled.points.min(axis=0), sampled.points.max(axis=0)
    if np.any(samples_high < low) or np.any(samples_low > high):
        raise InvalidParameterError(
            f"the size field's samples ({_box_text(samples_low, samples_high)}) do not reach the part "
            f"({_box_text(low, high)}): it would give its nearest sample's size everywhere; are its "
            f"coordinates in mm, in the part's placement?")
    if sampled is parameters.size_field:
        return parameters
    return _with_size_field(parameters, sampled)


def _with_size_field(parameters, field):
    """`parameters` with `field` for size field; a min_size left to its default follows it."""
    return dataclasses.replace(parameters, size_field=field,
                               min_size=None if parameters.min_size_is_default else parameters.min_size)


def _box_of(inventory):
    box = inventory.source.BoundBox
    return np.array([box.XMin, box.YMin, box.ZMin]), np.array([box.XMax, box.YMax, box.ZMax])


def _box_text(low, high):
    return " .. ".join("(" + ", ".join(f"{c:g}" for c in corner) + ")" for corner in (low, high))


def _finer_solids(inventory, local_sizes):
    """(name, volume, size) of each meshed solid with a local size below max_size."""
    sizes = {}
    for kind, number, size in local_sizes:
        if kind == "Solid":
            sizes[number] = min(size, sizes.get(number, size))
    return [(f"Solid{n}", inventory.solids[n - 1].Volume, size) for n, size in sorted(sizes.items())]


def isotropic_call(folder, local_sizes, parameters, executable):
    """fcm-tet's options; writes the local sizes file into `folder` when there are regions."""
    arguments = parameters.native_arguments()
    if local_sizes:
        sizes_path = os.path.join(folder, "local_sizes.txt")
        with open(sizes_path, "w", encoding="ascii") as out:
            out.writelines(f"{kind} {number} {size!r}\n" for kind, number, size in local_sizes)
        arguments += ["--local-sizes", sizes_path]
    if parameters.size_field is not None:
        arguments += parameters.size_field.native_arguments(folder)
    return NativeCall(TETRAHEDRAL_PROGRAM, arguments, executable)


# A refined attempt (its native run and the Python stages after it) may take this many times the
# first attempt's time, and at least REFINED_RUN_LEAST_S, unless the user's time_limit_s says
# otherwise: a default min_size follows the finest spot / 50 over the whole part, and such a run
# can explode (Idflibs MSOP_10: 3.6 GB, over 20 minutes, where its first run took 27 s); the user
# then gets the defect in minutes.
REFINED_RUN_TIME_FACTOR = 5
REFINED_RUN_LEAST_S = 60


def _mesh_in(folder, inventory, surface, native_call, local_sizes, parameters, report, should_cancel,
             check_face_nodes):
    """Mesh, snap, curve and check; where the mesh fails a check at known places (elements inside
    out on the CAD, nodes off their face), mesh the part again refined there, up to
    parameters.local_refinement_retries times. The time limit counts from the first run and
    covers the stages after each run as well as the run."""
    started = time.monotonic()
    spots = RefinementSpots()
    attempt_parameters = parameters
    defects_per_run = []
    retries = parameters.local_refinement_retries

    def checkpoint():
        """Between the Python stages (and the faces of the node check): stop when cancelled or
        past the attempt's time limit."""
        _stop_if_cancelled(should_cancel)
        limit = attempt_parameters.time_limit_s
        if limit is not None and time.monotonic() - started > limit:
            raise MeshingLimitError(f"meshing did not finish within time_limit_s = {limit:g} s; "
                                    f"raise the limit or choose a larger max_size")

    def refinement_stopped(limit_error):
        """The defect being refined is what the user needs; the limit says why it stays."""
        own_limit_reached = (attempt_parameters.time_limit_s != parameters.time_limit_s
                             and time.monotonic() - started >= attempt_parameters.time_limit_s)
        stopped = (f"it did not finish within {refined_run_s:.0f} s ({REFINED_RUN_TIME_FACTOR:g} times the "
                   f"first attempt's {first_attempt_s:.0f} s, at least {REFINED_RUN_LEAST_S:g}); set "
                   f"time_limit_s to let it run longer" if own_limit_reached else str(limit_error))
        return _final_error(failure, RefinementSpots(), [f"meshing again with {spots.describe()} stopped: {stopped}"],
                            stats, inventory, parameters.min_size)

    while True:
        try:
            native_mesh, stats = _native_runs(folder, inventory, surface, native_call, local_sizes,
                                              attempt_parameters, report, should_cancel, started)
        except MeshingLimitError as error:
            if not spots.rounds:
                raise
            raise refinement_stopped(error) from None
        try:
            checkpoint()
            report("snapping", 0, 1, "snapping boundary nodes onto the CAD")
            stats["tessellation_deflection"] = surface.deflection
            stats["psc_triangles"] = len(surface.triangles)
            volume_mesh = build_volume_mesh(native_mesh, inventory, parameters.element_order, stats, checkpoint)
            volume_mesh.inventory = inventory
            per_solid = check_volume_mesh(volume_mesh, inventory)
            if check_face_nodes:
                check_constraint_nodes(volume_mesh, report, attempt_parameters.min_size, checkpoint)
            break
        except MeshingCancelledError:
            raise
        except MeshingLimitError as error:
            if not spots.rounds:
                raise
            raise refinement_stopped(error) from None
        except LocalDefectError as error:
            if not spots.rounds:
                first_attempt_s = time.monotonic() - started
            defects_per_run.append(f"{len(error.sizes)} {error.defect}")
            failure, why_not = error, []
            if spots.rounds < retries:
                try:
                    attempt_parameters, spots = _refined_at(error, spots, parameters, inventory, local_sizes)
                    refined_run_s = max(REFINED_RUN_LEAST_S, REFINED_RUN_TIME_FACTOR * first_attempt_s)
                    attempt_parameters = _with_own_time_limit(
                        attempt_parameters, time.monotonic() - started + refined_run_s)
                    report("refinement", spots.rounds, retries,
                           f"{defects_per_run[-1]}: meshing again refined there ({spots.rounds} of {retries})")
                    continue
                except _NotRefined as refusal:
                    why_not = [f"not refined {'again' if spots.rounds else 'there'}: {refusal}"]
            elif retries:
                why_not = [f"local_refinement_retries = {retries} spent"]
        except MeshingError as error:
            failure, why_not = error, []
        raise _final_error(failure, spots, why_not, stats, inventory, parameters.min_size) from None
    if spots.rounds:
        stats["local_refinement_retries"] = spots.rounds
        stats["defects_per_run"] = defects_per_run
        stats["refinement_spot_sizes"] = [round(float(size), 6) for size in spots.sizes]
    stats["mesh_volume"] = sum(per_solid.values())
    stats["cad_volume"] = sum(solid.Volume for solid in inventory.solids)
    if len(inventory.solids) > 1:
        stats["mesh_volume_per_solid"] = per_solid
        stats["cad_volume_per_solid"] = {n: s.Volume for n, s in enumerate(inventory.solids, start=1)}
        stats["interface_faces"] = [f"Face{k}" for k in sorted(
            {k for n in inventory.interface_faces for k in inventory.source_names("Face", n)})]
    _stop_if_cancelled(should_cancel)
    return volume_mesh


def _native_runs(folder, inventory, surface, native_call, local_sizes, parameters, report, should_cancel,
                 started):
    """(native output mesh, its STATS): one run for a part whose solids all hang together, else
    one run per solid group (solid_groups.py) in a subfolder each, merged."""
    groups = inventory.solid_groups
    if len(groups) == 1:
        return _native_run(folder, surface, native_call, local_sizes, parameters, report, should_cancel,
                           started)
    meshes, runs_stats = [], []
    for number, solids in enumerate(groups, start=1):
        label = group_label(inventory, solids)
        group_surface = surface.of_solids(solids)

        def group_report(phase, done, total, text, prefix=f"{label} ({number} of {len(groups)}): "):
            report(phase, done, total, prefix + text)
        try:
            mesh, stats = _native_run(
                os.path.join(folder, f"solid_group{number}"), group_surface, native_call,
                local_sizes_of_group(local_sizes, group_surface, solids), parameters, group_report,
                should_cancel, started)
        except MeshingCancelledError:
            raise
        except MeshingError as error:
            raise error.reworded(f"meshing {label}, which touches no other solid: "
                                 f"{with_part_solid_names(str(error), solids)}") from None
        meshes.append(mesh)
        runs_stats.append(stats)
    return merged_native_meshes(meshes, groups), merged_native_stats(runs_stats)


def _native_run(folder, surface, native_call, local_sizes, parameters, report, should_cancel, started):
    input_path = os.path.join(folder, "input.mesh")
    output_path = os.path.join(folder, "output.mesh")
    try:
        os.makedirs(folder, exist_ok=True)
        write_mesh(input_path, surface.to_medit())
        call = native_call(folder, local_sizes, parameters)
    except OSError as error:
        raise MeshingError(
            f"cannot write the mesher input in {folder}: {error}; free disk space there or "
            f"point TMPDIR elsewhere") from None
    stats = run_mesher(
        [input_path, output_path, *call.arguments],
        executable=call.executable,
        program=call.program,
        progress=report,
        should_cancel=should_cancel,
        time_limit_s=parameters.time_limit_s,
        memory_limit_mb=parameters.memory_limit_mb,
        started=started,
    )
    native_mesh = read_mesh(output_path)
    if len(native_mesh.tetrahedra) == 0:
        raise MesherCrashedError("the mesher returned no tetrahedra")
    return native_mesh, stats


def _final_error(failure, spots, why_not, stats, inventory, min_size):
    """`failure` saying what local refinement did before it and why it went no further, with a
    hint at the likely cause from the failing run's `stats` or the part's small features."""
    after = "; ".join(([f"after {spots.describe()}"] if spots.rounds else []) + why_not)
    hint = merge_failure_hint(stats) or small_feature_hint(inventory.source, min_size)
    return failure.reworded(f"{failure}{f' ({after})' if after else ''}{hint}")


def _with_own_time_limit(parameters, limit_s):
    """`parameters` with time limit `limit_s` (counted from the first run), unless the user set
    one: a user who gives time_limit_s gives the refined runs that time (the error at the own
    limit tells them to)."""
    if parameters.time_limit_s is not None:
        return parameters
    return dataclasses.replace(parameters, time_limit_s=limit_s)


class _NotRefined(Exception):
    """Why a mesh failing at known places is not meshed again refined there."""


def _refined_at(defect, spots, parameters, inventory, local_sizes):
    """(parameters, spots) of the next run, refined at the `defect`'s spots as well as at `spots`;
    _NotRefined when they are all far under min_size, scipy is missing, or the refined mesh would
    ask for more tets than max_tets."""
    finest = FINEST_FRACTION_OF_MIN_SIZE * parameters.min_size
    refined_spots = spots.with_spots(defect.spots, defect.sizes, parameters.min_size)
    if refined_spots is None:
        places = f"the {len(defect.sizes)} places ask" if len(defect.sizes) > 1 else "the place asks"
        raise _NotRefined(f"{places} for sizes of at most {max(defect.sizes):.3g} mm, under "
                          f"min_size / {1 / FINEST_FRACTION_OF_MIN_SIZE:g} = {finest:.3g} mm")
    try:
        field = refined_spots.size_field(parameters.max_size, _box_of(inventory), parameters.sampled_size_field)
    except ImportError:  # Debian's python3-scipy; FreeCAD's own bundles carry it
        raise _NotRefined("local refinement needs scipy, which this FreeCAD's Python lacks") from None
    # A default min_size follows the field's / 50, as for a user's field. The resistors' markings
    # need it (0805 and 1206 keep 9 and 6 inverted after two rounds at the finest spot's size), and
    # over the whole part (RefinementSpots.size_field), so the refined run resolves every micron
    # feature of the part.
    refined = _with_size_field(parameters, field)
    try:
        _check_size(refined, inventory, local_sizes)
    except InvalidParameterError as error:
        raise _NotRefined(f"the refined mesh: {error}") from None
    return refined, refined_spots


def _stop_if_cancelled(should_cancel):
    """The native run polls should_cancel itself; the Python stages after it check here."""
    if should_cancel is not None and should_cancel():
        raise MeshingCancelledError("meshing was cancelled; the previous mesh is kept")
