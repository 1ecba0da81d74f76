"""Solids that share no point with each other are meshed in separate native runs, then merged.

Meshing them in one Delaunay triangulation would mesh nothing more (the space between them is
air) and would have to resolve every gap between them: terminals standing 0.01 mm off a
component body then need elements of 0.01 mm. Each run sees one solid group (inventory.
solid_groups) with its solids numbered 1..k, as the native mesher wants; the face, edge and vertex
numbers stay those of the whole part, so the merged output reads as one run's.
"""
import re

import numpy as np

from ..core.medit import MeditMesh


def group_label(inventory, solids):
    """"Solid3" or "Solid1, Solid2": the group in the user's numbering."""
    return ", ".join(f"Solid{n}" for solid in solids for n in inventory.source_names("Solid", solid))


def local_sizes_of_group(local_sizes, group_surface, solids):
    """The (kind, number, size) regions on entities of the group, its solids renumbered 1.. as
    in its surface (TaggedSurface.of_solids)."""
    local_solid = {solid: number for number, solid in enumerate(solids, start=1)}
    present = {"Face": set(group_surface.patch_sides), "Edge": set(group_surface.crease_ids.tolist()),
               "Vertex": set(group_surface.corner_ids.tolist())}
    kept = []
    for kind, number, size in local_sizes:
        if kind == "Solid" and number in local_solid:
            kept.append((kind, local_solid[number], size))
        elif kind != "Solid" and number in present[kind]:
            kept.append((kind, number, size))
    return kept


def with_part_solid_names(message, solids):
    """A native message about a group run, its "SolidK" (numbered in the group) renamed to the
    solid's number in the part."""
    def renamed(match):
        local = int(match.group(1))
        return f"Solid{solids[local - 1]}" if 1 <= local <= len(solids) else match.group(0)
    return re.sub(r"\bSolid(\d+)\b", renamed, message)


def merged_native_meshes(meshes, groups):
    """One MeditMesh of the runs' outputs: vertices appended run after run, element indices
    shifted to match, tetrahedron refs (and PatchSubdomains) back to the part's solid numbers."""
    parts = {name: [] for name in ("vertices", "vertex_refs", "edges", "edge_refs", "triangles",
                                   "triangle_refs", "tetrahedra", "tetrahedron_refs", "corners",
                                   "patch_subdomains")}
    offset = 0
    for mesh, solids in zip(meshes, groups):
        part_solid = np.array([0, *solids], dtype=np.int64)  # local subdomain -> part solid (0 is outside)
        parts["vertices"].append(mesh.vertices)
        parts["vertex_refs"].append(mesh.vertex_refs)
        for indices, refs in (("edges", "edge_refs"), ("triangles", "triangle_refs")):
            parts[indices].append(getattr(mesh, indices) + offset)
            parts[refs].append(getattr(mesh, refs))
        parts["tetrahedra"].append(mesh.tetrahedra + offset)
        parts["tetrahedron_refs"].append(part_solid[mesh.tetrahedron_refs])
        parts["corners"].append(mesh.corners + offset)
        sides = np.asarray(mesh.patch_subdomains, dtype=np.int64).reshape(-1, 3)
        parts["patch_subdomains"].append(np.column_stack([sides[:, 0], part_solid[sides[:, 1:]]]))
        offset += len(mesh.vertices)
    return MeditMesh(**{name: np.concatenate(arrays) for name, arrays in parts.items()})


# The native STATS keys that hold an extreme; the ones naming where it is, beside them.
_SMALLEST = ("min_dihedral", "min_radius_ratio", "tet10_min_jacobian_ratio", "psc_min_crease_angle",
             "psc_min_corner_angle")
_LARGEST = ("max_dihedral",)
_WHERE = {"psc_min_crease_angle": "psc_min_crease_angle_edge",
          "psc_min_corner_angle": "psc_min_corner_angle_vertex"}


def merged_native_stats(runs_stats):
    """The runs' STATS as one: extremes are the extreme run's (with the entity named beside it),
    mean_* are weighted by each run's tets, other numbers (counts, times) add up; text and
    anything a run lacks are the first run's."""
    merged = dict(runs_stats[0])
    tets = [float(stats.get("tets", 0)) for stats in runs_stats]
    for key, first in runs_stats[0].items():
        values = [stats.get(key) for stats in runs_stats]
        if key in _WHERE.values() or not all(_is_number(value) for value in values):
            continue
        if key in _SMALLEST or key in _LARGEST:
            chosen = values.index(min(values) if key in _SMALLEST else max(values))
            merged[key] = values[chosen]
            if _WHERE.get(key) in runs_stats[chosen]:
                merged[_WHERE[key]] = runs_stats[chosen][_WHERE[key]]
        elif key.startswith("mean_"):
            merged[key] = float(np.average(values, weights=tets)) if sum(tets) > 0 else first
        else:
            merged[key] = sum(values)
    merged["solid_group_runs"] = len(runs_stats)
    return merged


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)
