"""Property-based: random and malformed configs give a one-line error or a valid config."""
import math
import tomllib

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from evapsph.config import Config, ConfigError, from_dict, to_toml

SECTIONS = {name: list(field.annotation.model_fields) if hasattr(field.annotation, "model_fields") else []
            for name, field in Config.model_fields.items() if name not in ("droplets", "drop_row")}
SECTIONS["drop_row"] = ["count", "radius", "spacing_ratio", "box_spacing_ratio", "margin"]
DROP_KEYS = ["x", "y", "radius", "side", "velocity", "mode", "amplitude"]

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6),
    st.floats(allow_nan=True, allow_infinity=True), st.floats(1e-6, 1e-2),
    st.text(max_size=8), st.sampled_from(["hyperbolic", "quintic", "mean", "gas", "true"]),
)
values = st.one_of(scalars, st.lists(scalars, max_size=3), st.dictionaries(st.text(max_size=4), scalars, max_size=2))


def section(keys):
    names = st.one_of(st.sampled_from(keys), st.text(min_size=1, max_size=10)) if keys else st.text(min_size=1,
                                                                                                     max_size=10)
    return st.dictionaries(names, values, max_size=4)


configs = st.one_of(
    st.fixed_dictionaries({}, optional={
        **{name: st.one_of(section(keys), values) for name, keys in SECTIONS.items()},
        "droplets": st.one_of(st.lists(section(DROP_KEYS), max_size=3), values),
    }),
    st.dictionaries(st.text(max_size=10), values, max_size=3),
    values,
)


@settings(max_examples=400, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(configs)
def test_random_configs_give_a_one_line_error_or_a_valid_config(data):
    try:
        cfg = from_dict(data)
    except ConfigError as err:
        msg = str(err)
        assert msg and "\n" not in msg
        assert "[" in msg or "config" in msg, msg  # names the section/key, or says what the whole is
        return
    # valid: finite, positive geometry, and it round-trips through its resolved TOML
    assert cfg.domain.dx > 0 and math.isfinite(cfg.domain.dx)
    again = from_dict(tomllib.loads(to_toml(cfg)))
    assert again.model_dump() == cfg.model_dump()


@settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(SECTIONS)), st.data(), values)
def test_one_mutated_key_of_a_real_case(sec, data, value):
    """A built-in case with one key set to an arbitrary value: an error naming that section, or valid."""
    from evapsph.config import case_dict

    raw = case_dict("single-evaporation")
    keys = SECTIONS[sec] or ["x"]
    key = data.draw(st.one_of(st.sampled_from(keys), st.text(min_size=1, max_size=6)))
    raw.setdefault(sec, {})
    if not isinstance(raw[sec], dict):
        raw[sec] = {}
    raw[sec][key] = value
    try:
        cfg = from_dict(raw)
    except ConfigError as err:
        msg = str(err)
        assert "\n" not in msg and (f"[{sec}]" in msg or "[[droplets]]" in msg or "[domain]" in msg), msg
        return
    # a valid config gives a valid run: build it and take two steps (small systems only)
    cells = (cfg.domain.width / cfg.domain.dx) * (cfg.domain.height / cfg.domain.dx)
    if cells <= 20000:
        from evapsph import Simulation, SimulationUnstable

        try:
            Simulation(cfg).advance(1.0, max_steps=2)
        except SimulationUnstable as err:
            assert "\n" not in str(err)
        except ConfigError as err:  # a clock whose transport would crawl (SUBSTEPS_MAX)
            assert "\n" not in str(err) and str(err).startswith("[evaporation] acceleration"), err
