"""Run a FEM analysis with CalculiX (FreeCAD's ccxtools) and return the result object."""
import os

from femtools import ccxtools


class CalculixError(RuntimeError):
    """CalculiX could not be run on the analysis, or gave no result."""




def run_static_analysis(analysis, working_dir):
    """Write the input, run ccx and load the results; raises CalculixError with the reason."""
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
    return results[-1]
