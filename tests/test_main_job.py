"""README's main job in real FreeCADCmd: the bracket meshed, constrained on curved faces, solved."""
import re
import subprocess
from pathlib import Path

import pytest

from conftest import REPOSITORY

WORK = Path("/tmp/freecad_mesher_main_job")


@pytest.fixture(scope="module")
def main_job_output():
    completed = subprocess.run(["freecadcmd", str(REPOSITORY / "tools" / "main_job.py")],
                               capture_output=True, text=True, timeout=900)
    assert completed.returncode == 0, completed.stdout[-3000:] + completed.stderr[-3000:]
    return completed.stdout


def test_freecad_finds_all_nodes_of_the_fixed_and_loaded_curved_faces(main_job_output):
    found = re.findall(r"FreeCAD finds (\d+) of the (\d+) nodes", main_job_output)
    assert len(found) == 2
    for got, expected in found:
        assert int(got) == int(expected) > 0


def test_calculix_solves_with_every_element_valid(main_job_output):
    match = re.search(r"max displacement ([0-9.e+-]+) mm, max von Mises stress ([0-9.e+-]+) MPa",
                      main_job_output)
    assert match, main_job_output[-2000:]
    displacement, stress = map(float, match.groups())
    # 10 MPa in an R8 bore of a 10 mm plate fixed at two R4 holes: small, finite, non-zero.
    assert 0 < displacement < 0.1 and 10 < stress < 1000
    messages = "".join(p.read_text(errors="replace") for p in WORK.glob("*.sta")) + main_job_output
    assert "nonpositive jacobian" not in messages.lower()


def test_pressure_is_applied_on_every_boundary_facet_of_the_bore(main_job_output):
    lines = next(WORK.glob("*.inp")).read_text().splitlines()
    loaded_facets = []
    for line in lines[lines.index("*DLOAD") + 1:]:
        if line.startswith("*") and not line.startswith("**"):
            break  # the next keyword ends the block; "**" lines are comments
        if line.strip() and not line.startswith("**"):
            loaded_facets.append(line)
    bore = re.search(r"BorePressure: .* \((\d+) boundary facets\)", main_job_output)
    assert bore and len(loaded_facets) == int(bore.group(1)) > 0
