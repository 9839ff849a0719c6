"""The package layout shows the model: imports run one way, from the physics up."""
import ast
import pathlib

import evapsph

SRC = pathlib.Path(evapsph.__file__).parent
#: each layer may import itself and those listed (config is the case schema, below all)
ALLOWED = {
    "config": {"fluids"},
    "fluids": set(),
    "physics": set(),
    "theory": {"physics"},
    "analysis": {"physics", "theory"},
    "engine": {"physics", "theory", "config"},
    "io": {"physics", "theory", "analysis", "config"},
    "driver": {"physics", "theory", "analysis", "config", "engine", "io"},
    "studies": {"physics", "theory", "analysis", "config", "engine", "io", "driver"},
    "verification": {"physics", "theory", "analysis", "config", "engine", "io"},
    "cli": {"physics", "theory", "analysis", "config", "fluids", "engine", "io", "driver", "studies", "verification"},
    "__init__": {"physics", "theory", "analysis", "config", "engine", "io", "driver", "studies"},
    "__main__": {"cli"},
}


def _module_name(path: pathlib.Path) -> str:
    rel = path.relative_to(SRC).with_suffix("")
    parts = ["evapsph", *rel.parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: pathlib.Path) -> set[str]:
    """Every evapsph module that a file imports, at any depth of the file."""
    tree = ast.parse(path.read_text())
    pkg = _module_name(path) if path.name == "__init__.py" else _module_name(path).rpartition(".")[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("evapsph")}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            if base.startswith("evapsph"):
                out.add(base)
                out |= {f"{base}.{a.name}" for a in node.names}
    return out


def _graph():
    files = {_module_name(p): p for p in SRC.rglob("*.py")}
    return {m: {i for i in _imports(p) if i in files and i != m} for m, p in files.items()}


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _violations(graph) -> list[str]:
    bad = []
    for mod, deps in graph.items():
        layer = _layer(mod)
        for d in deps:
            other = _layer(d)
            if other != layer and other not in ALLOWED[layer] and d != "evapsph":
                bad.append(f"{mod} -> {d}")
    return bad


def _cycles(graph) -> list[list[str]]:
    """Cycles of the import graph (a child importing its own package's __init__ is not one)."""
    state, cycles = {}, []

    def visit(m, path):
        state[m] = 1
        for d in sorted(graph.get(m, ())):
            if d == "evapsph" or m.startswith(d + "."):
                continue
            if state.get(d) == 1:
                cycles.append(path[path.index(d):] + [d])
            elif d not in state:
                visit(d, path + [d])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    return cycles


def test_every_import_goes_down_the_layers():
    assert not _violations(_graph())


def test_no_import_cycle():
    assert not _cycles(_graph())


def test_the_checks_can_fail():
    """A physics module importing the engine, and two modules importing each other."""
    graph = {"evapsph.physics.kernels": {"evapsph.engine.solver"}, "evapsph.engine.solver": set()}
    assert _violations(graph) == ["evapsph.physics.kernels -> evapsph.engine.solver"]
    cyc = {"evapsph.verification.a": {"evapsph.verification.b"}, "evapsph.verification.b": {"evapsph.verification.a"}}
    assert _cycles(cyc) == [["evapsph.verification.a", "evapsph.verification.b", "evapsph.verification.a"]]
    # the parser sees a function-level import
    src = SRC / "driver" / "runner.py"
    assert "evapsph.io.plotting" in _imports(src)


def test_each_package_says_what_lives_there_and_what_it_may_import():
    for pkg in ("physics", "theory", "analysis", "engine", "io", "driver", "studies", "verification"):
        doc = ast.get_docstring(ast.parse((SRC / pkg / "__init__.py").read_text()))
        assert doc and "Imports:" in doc, pkg


def test_the_public_api():
    import evapsph.analysis.diagnostics as dg

    for name in ("run", "load", "load_config", "Simulation", "diagnostics"):
        assert hasattr(evapsph, name), name
    assert dg.history_row is evapsph.analysis.diagnostics.history_row
