"""The import table of DESIGN.md section 2, checked on the source with ast."""
import ast

from conftest import REPOSITORY

PACKAGE = REPOSITORY / "freecad_mesher"
FORBIDDEN = {
    "core": {"FreeCAD", "FreeCADGui", "PySide", "Part", "Fem", "MeshPart", "freecad_mesher.app",
             "freecad_mesher.gui"},
    "app": {"FreeCADGui", "PySide", "freecad_mesher.gui"},
    "gui": {"freecad_mesher.core.native_runner"},
}


def imported_modules(path):
    tree = ast.parse(path.read_text(), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against the package path
                parts = path.relative_to(REPOSITORY).with_suffix("").parts[:-node.level]
                yield ".".join(parts + ((node.module,) if node.module else ()))
            else:
                yield node.module


def test_each_layer_imports_only_what_it_may():
    violations = []
    for layer, forbidden in FORBIDDEN.items():
        files = sorted((PACKAGE / layer).rglob("*.py"))
        assert files, f"layer {layer} has no Python files"
        for path in files:
            for module in imported_modules(path):
                if any(module == f or module.startswith(f + ".") for f in forbidden):
                    violations.append(f"{path.relative_to(REPOSITORY)} imports {module}")
    assert violations == []


def test_initgui_imports_the_package_only_inside_initialize():
    tree = ast.parse((REPOSITORY / "InitGui.py").read_text())
    top_level = [n for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom))]
    names = [alias.name for n in top_level for alias in n.names] + [
        n.module for n in top_level if isinstance(n, ast.ImportFrom)]
    assert not any(name and name.startswith("freecad_mesher") for name in names)
    assert "freecad_mesher.gui" in (REPOSITORY / "InitGui.py").read_text()
