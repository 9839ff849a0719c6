"""Define a case in Python, run it, and look at the result.

    python examples/custom_case.py

The same keys as the TOML files (see `evapsph show-config single-evaporation`).
"""
import evapsph
from evapsph.analysis import theory

case = {
    "domain": {"width": 2.4e-3, "height": 2.4e-3, "dx": 6e-5},
    "liquid": {"rho": 757.0, "mu": 6e-4, "k": 0.16, "cp": 2600.0, "sigma": 0.019, "T0": 330.0,
               "latent_heat": 8.5e5, "molar_mass": 0.046, "boiling_point": 351.4},
    "gas": {"T0": 373.0, "D": 1.2e-5},
    "droplets": [{"x": 1.2e-3, "y": 1.2e-3, "radius": 3e-4}],
    "evaporation": {"enabled": True},
    "run": {"name": "ethanol-python", "end_time": 5e-3, "output_interval": 1e-3},
}

if __name__ == "__main__":
    data = evapsph.run(case, "runs/ethanol-python", progress=True, force=True)
    h = data.history
    cfg = data.config
    sat = evapsph.Saturation.from_config(cfg)
    Y_s = sat(cfg.liquid.T0)
    R_inf = theory.conformal_radius_square(cfg.domain.width)
    rate = theory.rate_2d(3e-4, R_inf, cfg.gas.rho, cfg.gas.D, Y_s)
    print(f"Y_s(T0) = {Y_s:.4f}; 2D quasi-steady rate at T0 {rate:.3e} kg/(m s); "
          f"SPH rate at the end {h['evaporation_rate'][-1]:.3e} kg/(m s)")
    print("figures:", sorted(p.name for p in (data.path / "figures").iterdir()))
