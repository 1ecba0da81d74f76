"""Determinism: the same input, parameters and seed give byte-identical native output and the
same FemMesh, in separate processes (other address-space layout, other Python hash seed), so a
result can be reproduced from the part and the mesh object's properties alone."""
import os
import subprocess
import sys
import textwrap

import pytest

from conftest import REPOSITORY

CHILD = textwrap.dedent("""
    import hashlib, sys, tempfile
    sys.path[:0] = [{tests!r}]
    import conftest, FreeCAD, parts, freecad_mesher
    from conftest import add_part
    from freecad_mesher.app.pipeline import mesh_shape
    from freecad_mesher.core.parameters import MeshParameters

    def digest(data):
        return hashlib.sha256(data).hexdigest()

    shape = parts.plate_with_fillets_and_holes()
    with tempfile.TemporaryDirectory() as folder:
        parameters = MeshParameters(max_size=2.5, element_order="2nd", seed={seed})
        mesh_shape(shape, parameters, work_dir=folder)
        for name in ("input.mesh", "output.mesh"):
            with open(f"{{folder}}/{{name}}", "rb") as exchange_file:
                print(name, digest(exchange_file.read()))
    doc = FreeCAD.newDocument("Determinism")
    femmesh = freecad_mesher.make_mesh(doc, add_part(doc, shape, "Plate"), max_size=2.5,
                                       element_order="2nd", seed={seed}).FemMesh
    coordinates = femmesh.Nodes
    print("nodes", digest(repr([(n, tuple(coordinates[n])) for n in sorted(coordinates)]).encode()))
    print("volumes", digest(repr([femmesh.getElementNodes(v) for v in femmesh.Volumes]).encode()))
""")


def fingerprints(seed, hash_seed):
    script = CHILD.format(tests=str(REPOSITORY / "tests"), seed=seed)
    completed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                               timeout=900, env={**os.environ, "PYTHONHASHSEED": str(hash_seed)})
    assert completed.returncode == 0, completed.stderr[-2000:]
    return dict(line.split() for line in completed.stdout.splitlines() if line.count(" ") == 1)


@pytest.fixture(scope="module")
def first_run():
    return fingerprints(seed=3, hash_seed=1)


def test_same_input_parameters_and_seed_give_identical_output_across_processes(first_run):
    assert set(first_run) == {"input.mesh", "output.mesh", "nodes", "volumes"}
    assert fingerprints(seed=3, hash_seed=2) == first_run


def test_another_seed_reaches_the_mesher(first_run):
    """The seed drives the sliver perturbation: other seed, same surface input, other vertices
    (so the fingerprints above would see a difference)."""
    other = fingerprints(seed=4, hash_seed=1)
    assert other["input.mesh"] == first_run["input.mesh"]
    assert other["output.mesh"] != first_run["output.mesh"] and other["nodes"] != first_run["nodes"]
