"""A freely floating barge FMU: rigid-body modes from mass properties (`wetmodes model add-rigid`)
and hydrostatic restoring, under fmpy.

The barge of conftest.py (20 m x 6 m x 3 m draught) with its two flexible modes, mass properties
of a body floating at that draught (m = rho L B T, G on the centreline 1 m below the waterline,
0.5 m above B: GM_T = B^2/12T - 0.5 = 0.5 m) and the six rigid-body modes appended.
"""

import json
import math
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import BREADTH, DENSITY, DRAUGHT, LENGTH, TARGET, barge_model

GRAVITY = 9.80665  # wetmodes' standard gravity
MASS = DENSITY * LENGTH * BREADTH * DRAUGHT
Z_G = -1.0
HEIGHT = 8.0  # of the solid block whose inertia the barge is given


def flexible_barge():
    """conftest's barge with its two flexible modes (its hand-made "heave" mode dropped) and mass
    properties, without rigid-body modes."""
    model = barge_model()
    model["name"] = "floating_barge"
    model["modes"] = [m for m in model["modes"] if m["frequency_hz"] > 0 and m["name"] != "heave"]
    model["mass_properties"] = {
        "mass": MASS,
        "centre_of_gravity": [0.0, 0.0, Z_G],
        "inertia": [
            [MASS * (BREADTH**2 + HEIGHT**2) / 12, 0.0, 0.0],
            [0.0, MASS * (LENGTH**2 + HEIGHT**2) / 12, 0.0],
            [0.0, 0.0, MASS * (LENGTH**2 + BREADTH**2) / 12],
        ],
    }
    return model


def run(*args):
    return subprocess.run([str(TARGET / "wetmodes"), *map(str, args)], check=True, capture_output=True, text=True)


@pytest.fixture(scope="session")
def floating(fmu_path, tmp_path_factory):
    """(flexible-only model, floating model, their FMUs); fmu_path builds the release binaries."""
    folder = tmp_path_factory.mktemp("floating")
    flexible = folder / "flexible_barge.json"
    flexible.write_text(json.dumps(flexible_barge()))
    floating = folder / "floating_barge.json"
    run("model", "add-rigid", flexible, "-o", floating)
    fmus = []
    for model in (flexible, floating):
        fmu = model.with_suffix(".fmu")
        run("fmu", model, "-o", fmu, "--library", TARGET / "libwetmodes.so")
        fmus.append(str(fmu))
    return flexible, floating, fmus[0], fmus[1]


def test_add_rigid_appends_six_rigid_body_modes(floating):
    _, path, _, _ = floating
    model = json.loads(path.read_text())
    assert [m["name"] for m in model["modes"]] == [
        "2-node vertical bending", "horizontal bending", "surge", "sway", "heave", "roll", "pitch", "yaw"]
    assert model["hydrostatics"] is True
    assert [m["generalized_mass"] for m in model["modes"][2:5]] == [MASS] * 3


def test_constant_heave_force_gives_the_static_sinkage(floating):
    """F on the heave coordinate (p = heave in m) ends at F / (rho g A_wp): the box's waterplane is
    exact on its flat panels, its G is above the centre of flotation, so heave does not couple with
    pitch or roll in the restoring. Critical damping in every wet mode and 300 s (the slowest
    restored wet mode, roll, decays as exp(-w t), w > 0.5 rad/s: below exp(-150)) leave round-off;
    surge, sway and yaw get no force but its round-off."""
    _, _, _, fmu = floating
    m = 8
    force = 1.0e6
    start = {f"zeta[{j}]": 1.0 for j in range(1, m + 1)}
    start["f[5]"] = force
    outputs = [f"p[{i}]" for i in range(1, m + 1)]
    result = simulate_fmu(fmu, stop_time=300.0, step_size=0.1, output_interval=1.0, start_values=start,
                          output=outputs)
    sinkage = force / (DENSITY * GRAVITY * LENGTH * BREADTH)
    heave = result["p[5]"][-1]
    assert abs(heave - sinkage) <= 1e-12 * sinkage, (heave, sinkage)
    for i in (1, 2, 6, 7):  # flexible modes, roll, pitch: restored, at rest
        assert abs(result[f"p[{i}]"][-1]) <= 1e-12 * sinkage, (i, result[f"p[{i}]"][-1])
    # Surge, sway, yaw have no restoring: the round-off of the force's projection on them (~1e-16
    # of F) makes them drift as t^2, measured 1.1e-12 m at 300 s; 1e-9 bounds that round-off.
    for i in (3, 4, 8):
        assert abs(result[f"p[{i}]"][-1]) <= 1e-9, (i, result[f"p[{i}]"][-1])


def calculated_parameters(fmu, m):
    """wet_frequency[j] and added_mass[i,j] as the FMU reports them after initialization."""
    outputs = [f"wet_frequency[{j}]" for j in range(1, m + 1)]
    outputs += [f"added_mass[{i},{j}]" for i in range(1, m + 1) for j in range(1, m + 1)]
    result = simulate_fmu(fmu, stop_time=0.1, step_size=0.1, output=outputs)
    wet = np.array([result[n][0] for n in outputs[:m]])
    added = np.array([result[n][0] for n in outputs[m:]]).reshape(m, m)
    return wet, added


@pytest.mark.parametrize("which", ["flexible", "floating"])
def test_fmu_matches_analyze_with_and_without_rigid_modes(floating, which):
    """The FMU's wet frequencies and added mass are those of `wetmodes analyze` for the same model
    (same BEM, same wet analysis with the hydrostatic restoring: equal to the GMRES tolerance's
    effect, measured ~1e-15), for the flexible-only model and for the floating one."""
    flexible, floating_path, flexible_fmu, floating_fmu = floating
    path, fmu = (flexible, flexible_fmu) if which == "flexible" else (floating_path, floating_fmu)
    report = json.loads(run("analyze", path, "--json").stdout)
    m = len(report["wet_frequencies_hz"])
    wet, added = calculated_parameters(fmu, m)
    want = np.array(report["wet_frequencies_hz"])
    assert np.allclose(wet, want, rtol=1e-12, atol=1e-12 * want.max()), (wet, want)
    assert np.allclose(added, np.array(report["added_mass"]), rtol=1e-12, atol=1e-12 * np.abs(added).max())
    if which == "floating":
        rigid = np.array(report["rigid_body_share"])
        assert list(rigid > 0.5) == [True] * 6 + [False] * 2
        assert all(f == 0.0 for f in want[:3])  # surge, sway, yaw


def test_flexible_wet_frequencies_change_with_the_rigid_modes(floating):
    """The rigid-body modes add inertia coupling to the flexible modes: the flexible wet frequencies
    of the floating barge differ from the flexible-only ones (the issue's reason), but not by much."""
    flexible, floating_path, _, _ = floating
    alone = json.loads(run("analyze", flexible, "--json").stdout)["wet_frequencies_hz"]
    free = json.loads(run("analyze", floating_path, "--json").stdout)["wet_frequencies_hz"][6:]
    for a, b in zip(alone, free):
        assert b != a and abs(b / a - 1) < 0.5, (a, b)
