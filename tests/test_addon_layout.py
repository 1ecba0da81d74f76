"""The repository folder is a FreeCAD add-on: linked into a user Mod folder, FreeCADCmd loads it."""
import os
import subprocess
import xml.etree.ElementTree as ElementTree

from conftest import REPOSITORY


def test_freecadcmd_imports_the_addon_from_a_linked_mod_folder(tmp_path):
    mod = tmp_path / ".local" / "share" / "FreeCAD" / "Mod"
    mod.mkdir(parents=True)
    (mod / "freecad_mesher").symlink_to(REPOSITORY)
    script = tmp_path / "probe.py"
    script.write_text("import freecad_mesher, os\n"
                      "print('ADDON', os.path.realpath(freecad_mesher.__file__))\n"
                      "print('API', callable(freecad_mesher.make_mesh))\n")
    completed = subprocess.run(["freecadcmd", str(script)], capture_output=True, text=True,
                               env={**os.environ, "HOME": str(tmp_path)}, cwd=tmp_path, timeout=120)
    assert f"ADDON {REPOSITORY / 'freecad_mesher' / '__init__.py'}" in completed.stdout, completed.stdout
    assert "API True" in completed.stdout


def test_package_xml_names_the_workbench_and_its_icon():
    root = ElementTree.parse(REPOSITORY / "package.xml").getroot()
    namespace = {"p": "https://wiki.freecad.org/Package_Metadata"}
    workbench = root.find("p:content/p:workbench", namespace)
    assert workbench.find("p:classname", namespace).text == "FemMesherWorkbench"
    assert (REPOSITORY / workbench.find("p:icon", namespace).text).is_file()
    assert "class FemMesherWorkbench" in (REPOSITORY / "InitGui.py").read_text()
