"""The architecture, checked: subpackages import downwards only, the core loads without OMPL or FCL."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "sds_ompl"

#: What each part of the package may import from the package (itself included), lowest first.
ALLOWED = {
    "errors": set(),
    "shutdown": set(),
    "wording": set(),
    "files": {"errors"},
    "core": {"core"},
    "geometry": {"core", "geometry", "wording"},
    "scene": {"core", "geometry", "scene", "errors", "files", "wording"},
    "planners": {"core", "geometry", "scene", "planners"},
    "robots": {"core", "geometry", "scene", "planners", "robots", "wording"},
    "query": {"core", "geometry", "scene", "planners", "robots", "query"},
    "viz": {"core", "geometry", "scene", "robots", "viz", "errors", "files"},
    "bench": {"core", "geometry", "scene", "planners", "robots", "query", "viz", "bench", "errors", "files", "shutdown",
              "wording"},
    "cli": {"core", "geometry", "scene", "planners", "robots", "query", "viz", "bench", "cli", "errors", "files",
            "shutdown", "wording"},
    "__init__": {"core", "geometry", "scene", "planners", "errors"},
}
#: Third-party packages each part must not import, at any depth of the module (late imports included).
FORBIDDEN = {
    "core": {"ompl", "fcl", "trimesh", "scipy", "coacd", "pandas", "matplotlib", "yaml", "jsonschema"},
    "geometry": {"ompl"},
    "scene": {"ompl", "fcl"},
    "robots": {"fcl"},
    "viz": {"ompl", "fcl"},
}


def module_name(path):
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path):
    """Absolute names imported anywhere in a module (late imports inside functions included)."""
    module = module_name(path)
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module
            names.add(source)
            names.update(f"{source}.{alias.name}" for alias in node.names)  # "from package import module"
    return names


def part_of(module):
    parts = module.split(".")
    return "__init__" if len(parts) == 1 else parts[1]


MODULES = sorted(PACKAGE.rglob("*.py"))


@pytest.mark.parametrize("path", MODULES, ids=lambda path: module_name(path))
def test_imports_point_downwards(path):
    part = part_of(module_name(path))
    for name in imports_of(path):
        top = name.split(".")[0]
        if top == "sds_ompl":
            assert part_of(name) in ALLOWED[part], f"{module_name(path)} imports {name}"
        assert top not in FORBIDDEN.get(part, set()), f"{module_name(path)} imports {name}"


def test_no_import_cycles_between_modules():
    known = {module_name(path) for path in MODULES}
    graph = {}
    for path in MODULES:
        module = module_name(path)
        # An import of a package's own ancestors is Python finishing a package it is already loading, not a cycle.
        graph[module] = {
            name for name in imports_of(path) if name in known and name != module and not module.startswith(name + ".")
        }
    state = {}

    def visit(node, trail):
        state[node] = "open"
        for target in sorted(graph[node]):
            if state.get(target) == "open":
                pytest.fail("import cycle: " + " -> ".join([*trail, node, target]))
            if target not in state:
                visit(target, [*trail, node])
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [])


@pytest.mark.parametrize("module", ["sds_ompl.core", "sds_ompl.core.search", "sds_ompl", "sds_ompl.geometry",
                                    "sds_ompl.viz"])
def test_the_core_and_the_package_import_without_ompl_or_fcl(module):
    program = (
        f"import sys, {module}\n"
        "loaded = sorted(m for m in sys.modules if m.split('.')[0] in ('ompl', 'fcl'))\n"
        "assert not loaded, loaded\n"
    )
    result = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr


def test_public_names_load_lazily_and_resolve():
    program = (
        "import sys, sds_ompl\n"
        "assert 'ompl' not in sys.modules\n"
        "from sds_ompl import SDS, IRRT, scene_setup, load_scene, EnergyParams\n"
        "assert 'ompl' in sys.modules and SDS.__module__ == 'sds_ompl.planners.sds'\n"
        "assert set(sds_ompl.__all__) <= set(dir(sds_ompl))\n"
    )
    result = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    with pytest.raises(AttributeError, match="has no attribute 'nothing_here'"):
        import sds_ompl

        sds_ompl.nothing_here  # noqa: B018 - the attribute access is the test
