"""The particle loops take named records (engine/records.py), and a parallel loop takes
each record field into a local of its own before its prange.

Numba compiles a prange body as a gufunc, which takes arrays, not tuples. A record that
reaches the body, read there by attribute or unpacked in one tuple assignment (``a, b =
rec``, ``a, b = rec.a, rec.b``), compiles, but writes to some of its arrays are lost
(numba 0.68: a 7-field record unpacked in one statement kept its last field unwritten; fields
read in the body were not written at all). One local per field, assigned before the loop,
is the form that works, and the one these checks enforce.
"""
from __future__ import annotations

import ast
import pathlib

import numpy as np
import pytest

import evapsph

SRC = pathlib.Path(evapsph.__file__).parent
LOOPS = [SRC / "engine", SRC / "physics"]
#: an array argument's own attributes, which a gufunc takes
ARRAY_ATTRIBUTES = {"size", "shape", "ndim"}


def _parallel_functions(tree):
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef):
            for d in node.decorator_list:
                if isinstance(d, ast.Call) and any(k.arg == "parallel" and getattr(k.value, "value", False)
                                                   for k in d.keywords):
                    yield node


def _record_misuse(fn) -> list[str]:
    """Where a parallel loop lets a record (one of its arguments) reach the prange body or
    unpacks it in one tuple assignment."""
    params = {a.arg for a in fn.args.args}
    bad = []
    for node in ast.walk(fn):
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Tuple):
            v = node.value
            if isinstance(v, ast.Name) and v.id in params:
                bad.append(f"{fn.name}: unpacks {v.id} (line {node.lineno})")
            if isinstance(v, ast.Tuple) and any(isinstance(e, ast.Attribute) and isinstance(e.value, ast.Name)
                                                and e.value.id in params for e in v.elts):
                bad.append(f"{fn.name}: unpacks fields in one statement (line {node.lineno})")
        if isinstance(node, ast.For) and isinstance(node.iter, ast.Call) and getattr(node.iter.func, "id", "") == "prange":
            for inner in (n for stmt in node.body for n in ast.walk(stmt)):
                if (isinstance(inner, ast.Attribute) and isinstance(inner.value, ast.Name) and inner.value.id in params
                        and inner.attr not in ARRAY_ATTRIBUTES):
                    bad.append(f"{fn.name}: reads {inner.value.id}.{inner.attr} in its prange (line {inner.lineno})")
    return bad


def test_parallel_loops_take_record_fields_as_locals():
    bad = []
    for folder in LOOPS:
        for path in sorted(folder.glob("*.py")):
            for fn in _parallel_functions(ast.parse(path.read_text())):
                bad += [f"{path.name}: {b}" for b in _record_misuse(fn)]
    assert not bad, bad


def test_the_check_can_fail():
    src = '''
@njit(cache=True, parallel=True)
def f(rows, out):
    a, b = out
    c, d = out.c, out.d
    for i in prange(3):
        out.e[i] = rows.w[i]
'''
    found = _record_misuse(next(_parallel_functions(ast.parse(src))))
    assert len(found) == 4, found


def test_no_particle_loop_takes_more_than_twelve_arguments():
    """The loops' signatures are records and a few scalars, not dozens of arrays."""
    long = []
    for folder in LOOPS:
        for path in sorted(folder.glob("*.py")):
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.FunctionDef) and any("njit" in ast.unparse(d) for d in node.decorator_list):
                    if len(node.args.args) > 12 and not node.name.endswith("_pair"):
                        long.append(f"{path.name}: {node.name} ({len(node.args.args)})")
    assert not long, long


@pytest.mark.parametrize("case, sets", [
    ("single-evaporation-axisymmetric", ["domain.dx=1e-4", "liquid.emissivity=0.9"]),
    ("single-evaporation", ["domain.dx=1e-4", "numerics.gradient_correction=true"]),
])
def test_every_output_of_the_passes_is_written(case, sets):
    """Each array of the force and transport passes' output records holds what its pass wrote
    (a lost write leaves the zeros or the unfilled memory it started with)."""
    sim = evapsph.Simulation(evapsph.load_config(case, sets))
    for name in ("acc", "hoop", "dT", "hv_used", "interface", "ptr", "qdot", "mdot", "vdot", "qrad", "L"):
        a = getattr(sim, name)
        a[...] = 0
    sim.state.v[:, 1] = 1e-3  # a moving drop: the transferred mass carries momentum
    sim.compute_rates()
    sim.compute_transfer()
    liquid = sim.state.phase == evapsph.engine.state.LIQUID
    written = {"acc": sim.acc, "dT": sim.dT[liquid], "hv_used": sim.hv_used[liquid], "interface": sim.interface,
               "ptr": sim.ptr, "qdot": sim.qdot, "mdot": sim.mdot, "vdot": sim.vdot}
    if sim.axis:
        written.update(hoop=sim.hoop, qrad=sim.qrad)
    if sim.kgc:
        written["L"] = sim.L
    assert [k for k, a in written.items() if not np.any(a)] == []
    np.testing.assert_array_equal(sim.hv_used[liquid], sim.cfg.liquid.latent_heat)
