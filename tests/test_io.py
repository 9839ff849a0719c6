import csv

import h5py
import numpy as np
import pytest

import evapsph
from evapsph.config import ConfigError
from evapsph.analysis.diagnostics import HISTORY_COLUMNS


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    from evapsph.config import load_config
    cfg = load_config("static-droplet", ["domain.width=8e-4", "domain.height=8e-4", "domain.dx=4e-5",
                                         "droplets.0.x=4e-4", "droplets.0.y=4e-4", "droplets.0.radius=2e-4",
                                         "run.end_time=1e-4", "run.output_interval=5e-5"])
    out = tmp_path_factory.mktemp("run") / "static"
    data = evapsph.run(cfg, out)
    return out, data


@pytest.mark.xdist_group("io_run_dir")
def test_run_directory_contents(run_dir):
    out, data = run_dir
    for name in ("config.toml", "history.csv", "particles.h5", "particles.pvd", "status.txt",
                 "figures/phase.png", "figures/pressure.png", "figures/history.png"):
        assert (out / name).is_file(), name
    with open(out / "history.csv") as fh:
        header = next(csv.reader(fh))
    for col in ("t", "step", "dt", "n_liquid", "n_gas", "liquid_mass", "total_mass", "equivalent_radius",
                "kinetic_energy", "max_speed", "liquid_pressure_mean", "gas_pressure_mean"):
        assert col in header
    assert tuple(header) == HISTORY_COLUMNS
    assert data.status == "complete"
    assert np.isclose(data.history["t"][-1], 1e-4)


@pytest.mark.xdist_group("io_run_dir")
def test_hdf5_frames_schema(run_dir):
    out, data = run_dir
    with h5py.File(out / "particles.h5") as f:
        names = sorted(k for k in f if k.startswith("frame_"))
        assert len(names) == 3  # t = 0, 5e-5, 1e-4
        g = f[names[-1]]
        n = g["rho"].shape[0]
        assert g["x"].shape == (n, 2) and g["v"].shape == (n, 2)
        for key in ("p", "m", "phase"):
            assert g[key].shape == (n,)
        assert set(np.unique(g["phase"][()])) == {0, 1, 2}
        assert np.isclose(g.attrs["t"], 1e-4) and g.attrs["step"] > 0


@pytest.mark.xdist_group("io_run_dir")
def test_load_gives_the_same_data_as_run(run_dir):
    out, data = run_dir
    again = evapsph.load(out)
    assert again.config == data.config
    for k, v in data.history.items():
        assert np.array_equal(v, again.history[k], equal_nan=True)
    a, b = data.frame(-1), again.frame(-1)
    assert np.array_equal(a["x"], b["x"]) and a["t"] == b["t"]
    assert np.allclose(data.times, [0, 5e-5, 1e-4])


@pytest.mark.xdist_group("io_run_dir")
def test_paraview_series_reads_back_with_vtk(run_dir):
    vtk = pytest.importorskip("vtk")
    out, data = run_dir
    import xml.etree.ElementTree as ET
    files = [d.get("file") for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    assert len(files) == data.n_frames
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(out / files[-1]))
    r.Update()
    grid = r.GetOutput()
    frame = data.frame(-1)
    assert grid.GetNumberOfPoints() == frame["rho"].size
    from vtk.util.numpy_support import vtk_to_numpy
    pts = vtk_to_numpy(grid.GetPoints().GetData())
    assert np.allclose(pts[:, :2], frame["x"])
    assert np.allclose(vtk_to_numpy(grid.GetPointData().GetArray("p")), frame["p"])


@pytest.mark.xdist_group("io_run_dir")
def test_refuses_to_overwrite_a_run(run_dir):
    out, data = run_dir
    with pytest.raises(ConfigError, match="already holds a run"):
        evapsph.run(data.config, out)


def test_load_of_a_non_run_directory(tmp_path):
    with pytest.raises(ConfigError, match="not an evapsph run directory"):
        evapsph.load(tmp_path)


def test_resume_clears_what_a_kill_left_half_written(tmp_path):
    """A SIGKILL while a frame or its ParaView file is written leaves a temporary behind
    (``frame_00001.h5.tmp``, ``frame_00001.tmp.vtu``); going back to a checkpoint removes it
    with the frames after the checkpoint and keeps the frames before."""
    from evapsph.io.output import RunWriter

    cfg = evapsph.load_config("static-droplet")
    assert cfg.output.vtk
    for folder, names in {"frames": ("frame_00000.h5", "frame_00001.h5", "frame_00002.h5.tmp"),
                          "paraview": ("frame_00000.vtu", "frame_00001.tmp.vtu", "frame_00001.vtu")}.items():
        (tmp_path / folder).mkdir()
        for name in names:
            (tmp_path / folder / name).write_bytes(b"")
    RunWriter(tmp_path, cfg, resume={"history_rows": 0, "n_frames": 1, "frame_times": [0.0]})
    assert sorted(p.name for p in (tmp_path / "frames").iterdir()) == ["frame_00000.h5"]
    assert sorted(p.name for p in (tmp_path / "paraview").iterdir()) == ["frame_00000.vtu"]
