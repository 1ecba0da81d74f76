"""Set up and run a static FEM analysis with CalculiX (FreeCAD's ccxtools)."""
import os

import ObjectsFem
from femtools import ccxtools

from .fem_compat import make_ccx_solver


class CalculixError(RuntimeError):
    """CalculiX could not be run on the analysis, or gave no result."""


def new_static_analysis(doc, material="Steel", youngs_modulus="210000 MPa", poisson_ratio=0.30):
    """An analysis with a static CalculiX solver and one linear elastic solid material; the
    caller adds the constraints and the mesh."""
    analysis = ObjectsFem.makeAnalysis(doc, "Analysis")
    solver = make_ccx_solver(doc)
    solver.AnalysisType = "static"
    analysis.addObject(solver)
    solid = ObjectsFem.makeMaterialSolid(doc, material)
    properties = solid.Material
    properties.update({"Name": material, "YoungsModulus": youngs_modulus, "PoissonRatio": f"{poisson_ratio}"})
    solid.Material = properties
    analysis.addObject(solid)
    return analysis


def run_static_analysis(analysis, working_dir):
    """Write the input, run ccx and load the results; the last result object (the last
    increment's). Raises CalculixError with the reason."""
    return run_analysis(analysis, working_dir)[-1]


def run_analysis(analysis, working_dir):
    """Run the analysis's CalculiX solver of any analysis type; its result objects, one per
    increment or eigenmode. Raises CalculixError with the reason."""
    os.makedirs(working_dir, exist_ok=True)
    fea = ccxtools.FemToolsCcx(analysis=analysis)
    fea.update_objects()
    fea.setup_working_dir(working_dir)
    fea.setup_ccx()
    problems = fea.check_prerequisites()
    if problems:
        raise CalculixError(f"the analysis is not ready for CalculiX: {problems}")
    fea.write_inp_file()
    fea.ccx_run()
    fea.load_results()
    results = [o for o in analysis.Group if o.isDerivedFrom("Fem::FemResultObject")]
    if not results:
        raise CalculixError(f"CalculiX produced no result; see {fea.inp_file_name} and ccx's output")
    return results
