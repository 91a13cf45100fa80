"""The FMU under fmpy: validation, free decay, statics, closed-form responses, FMU state.

Run: .venv/bin/python -m pytest tests/python (from the repository root).
"""

import math
import shutil

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu, extract
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

M = 3


def names(prefix):
    return [f"{prefix}[{i + 1}]" for i in range(M)]


@pytest.fixture(scope="session")
def calculated(fmu_path):
    """added_mass (M x M) and wet_frequency read from the FMU in initialization mode."""
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="probe")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    added = np.array(fmu.getReal([vr[f"added_mass[{i + 1},{j + 1}]"] for i in range(M) for j in range(M)])).reshape(M, M)
    wet = np.array(fmu.getReal([vr[n] for n in names("wet_frequency")]))
    fmu.exitInitializationMode()
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)
    return added, wet


def wet_modes(model_dry, added):
    """Φ (Φᵀ(a+A)Φ = I) and ω from numpy, independently of the FMU."""
    a, c = model_dry
    total = np.diag(a) + added
    lower = np.linalg.cholesky(total)
    inv = np.linalg.inv(lower)
    w2, v = np.linalg.eigh(inv @ np.diag(c) @ inv.T)
    return inv.T @ v, np.sqrt(np.maximum(w2, 0.0)), total


def test_fmpy_validation_finds_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_free_decay_frequencies_equal_the_wet_frequencies(fmu_path, calculated):
    _, wet = calculated
    start = {n: 0.01 for n in names("p_start")}
    dt, stop = 0.02, 400.0
    result = simulate_fmu(fmu_path, stop_time=stop, output_interval=dt, step_size=dt, start_values=start,
                          output=names("p"))
    signal = sum(result[n] for n in names("p"))
    signal = (signal - signal.mean()) * np.hanning(len(signal))
    pad = 16 * len(signal)
    spectrum = np.abs(np.fft.rfft(signal, pad))
    freqs = np.fft.rfftfreq(pad, dt)
    for f in wet:
        window = (freqs > 0.95 * f) & (freqs < 1.05 * f)
        peak = freqs[window][np.argmax(spectrum[window])]
        assert abs(peak - f) / f < 2e-3, (peak, f)


def test_constant_force_with_damping_settles_at_the_static_deflection(fmu_path, model_dry):
    _, c = model_dry
    force = [1.0e4, 5.0e3, -2.0e3]
    start = {n: 0.3 for n in names("zeta")}
    signal = np.array([(0.0, *force), (200.0, *force)], dtype=[("time", float)] + [(n, float) for n in names("f")])
    result = simulate_fmu(fmu_path, stop_time=200.0, step_size=0.05, output_interval=0.05, start_values=start,
                          input=signal, output=names("p"))
    for i, n in enumerate(names("p")):
        want = force[i] / c[i]
        assert abs(result[n][-1] - want) <= 1e-6 * abs(want), (n, result[n][-1], want)


def modal_response(w, zeta, g0, r, t):
    """q̈ + 2ζωq̇ + ω²q = g0 + r t from rest (ζ < 1, ω > 0)."""
    k = w * w
    xp = lambda s: (g0 + r * s) / k - 2 * zeta * w * r / (k * k)
    y0, u0 = -xp(0.0), -r / k
    s = zeta * w
    wd = w * math.sqrt(1 - zeta * zeta)
    return np.exp(-s * t) * (y0 * np.cos(wd * t) + (u0 + s * y0) / wd * np.sin(wd * t)) + xp(t)


@pytest.mark.parametrize("kind", ["step", "ramp"])
def test_step_and_ramp_force_match_the_closed_form(fmu_path, tmp_path, model_dry, calculated, kind):
    added, _ = calculated
    phi, omega, _ = wet_modes(model_dry, added)
    zeta = np.array([0.02, 0.05, 0.1])
    stop, dt = 10.0, 0.01
    f0 = np.array([2.0e4, -1.0e4, 5.0e3]) if kind == "step" else np.zeros(M)
    rate = np.zeros(M) if kind == "step" else np.array([3.0e3, 1.0e3, -2.0e3])
    start = {f"zeta[{j + 1}]": zeta[j] for j in range(M)}
    t, result = drive(fmu_path, tmp_path, start, lambda s: (f0 + rate * s, rate), stop, dt)
    g0, r = phi.T @ f0, phi.T @ rate
    q = np.array([modal_response(omega[j], zeta[j], g0[j], r[j], t) for j in range(M)])
    p = phi @ q
    for i, n in enumerate(names("p")):
        scale = np.max(np.abs(p[i]))
        err = np.max(np.abs(result[n] - p[i])) / scale
        assert err < 1e-9, (n, err)


def test_sinusoidal_force_matches_the_closed_form(fmu_path, tmp_path, model_dry, calculated):
    """F sin(Ωt) from rest, first-order hold of the input between communication points.

    The FMU extrapolates f(t) + ḟ(t)·τ over each step, which errs by O(h²): measured max
    relative error of p 5.33e-4 at h = 0.01 s, 1.33e-4 at 0.005 s, 3.33e-5 at 0.0025 s (ratio 4.0,
    second order; Ωh = 0.028 at 0.005 s). The test runs h = 0.005 s with tolerance 2e-4.
    """
    added, _ = calculated
    phi, omega, _ = wet_modes(model_dry, added)
    zeta = np.array([0.05, 0.05, 0.05])
    amplitude = np.array([1.0e4, 2.0e4, -1.0e4])
    big_omega = 2 * math.pi * 0.9
    stop, dt = 10.0, 0.005
    start = {f"zeta[{j + 1}]": zeta[j] for j in range(M)}
    forcing = lambda s: (amplitude * math.sin(big_omega * s), amplitude * big_omega * math.cos(big_omega * s))
    t, result = drive(fmu_path, tmp_path, start, forcing, stop, dt)
    g = phi.T @ amplitude
    q = []
    for j in range(M):
        w, z = omega[j], zeta[j]
        # Steady state X sin(Ωt − θ) plus the homogeneous part that starts from rest.
        den = complex(w * w - big_omega ** 2, 2 * z * w * big_omega)
        h = g[j] / den
        xs = lambda s: (h * np.exp(1j * big_omega * s)).imag
        vs0 = (h * 1j * big_omega).imag
        y0, u0 = -xs(0.0), -vs0
        s = z * w
        wd = w * math.sqrt(1 - z * z)
        q.append(np.exp(-s * t) * (y0 * np.cos(wd * t) + (u0 + s * y0) / wd * np.sin(wd * t)) + xs(t))
    p = phi @ np.array(q)
    for i, n in enumerate(names("p")):
        err = np.max(np.abs(result[n] - p[i])) / np.max(np.abs(p[i]))
        assert err < 2e-4, (n, err)


def slave(fmu_path, unzipped, name):
    md = read_model_description(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=name)
    fmu.instantiate()
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


def drive(fmu_path, tmp_path, start, forcing, stop, dt):
    """A minimal master: at each communication point t set f(t) and df/dt(t), step dt.

    (fmpy's simulate_fmu cannot pass derivatives of several inputs in 0.3.32.)
    Returns the times and p at every point.
    """
    unzipped = extract(fmu_path, unzipdir=str(tmp_path / "drive"))
    fmu, vr = slave(fmu_path, unzipped, "driven")
    fmu.setReal([vr[k] for k in start], list(start.values()))
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    f_vrs = [vr[n] for n in names("f")]
    p_vrs = [vr[n] for n in names("p")]
    steps = int(round(stop / dt))
    times, ps = [0.0], [fmu.getReal(p_vrs)]
    for n in range(steps):
        t = n * dt
        f, rate = forcing(t)
        fmu.setReal(f_vrs, list(f))
        fmu.setRealInputDerivatives(f_vrs, [1] * M, list(rate))
        fmu.doStep(t, dt)
        times.append((n + 1) * dt)
        ps.append(fmu.getReal(p_vrs))
    fmu.terminate()
    fmu.freeInstance()
    ps = np.array(ps).T
    return np.array(times), {n: ps[i] for i, n in enumerate(names("p"))}


def test_fmu_state_rollback_and_serialization_continue_exactly(fmu_path, tmp_path):
    unzipped = extract(fmu_path, unzipdir=str(tmp_path / "unzipped"))
    fmu, vr = slave(fmu_path, unzipped, "a")
    fmu.setReal([vr["p_start[2]"], vr["zeta[1]"]], [0.02, 0.1])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    outputs = [vr[n] for n in names("p") + names("pdot") + names("pddot")]
    fmu.setReal([vr["f[1]"]], [1.0e4])
    fmu.doStep(0.0, 0.1)
    state = fmu.getFMUstate()

    def run(f, t0):
        trace = []
        for n in range(50):
            f.setReal([vr["f[2]"]], [1.0e3 * math.sin(n)])
            f.doStep(t0 + n * 0.05, 0.05)
            trace.append(f.getReal(outputs))
        return trace

    first = run(fmu, 0.1)
    fmu.setFMUstate(state)
    assert run(fmu, 0.1) == first
    serialized = fmu.serializeFMUstate(state)
    other, _ = slave(fmu_path, unzipped, "b")
    restored = other.deSerializeFMUstate(serialized)
    other.setFMUstate(restored)
    assert run(other, 0.1) == first
    other.freeFMUstate(restored)
    other.freeInstance()
    fmu.freeFMUstate(state)
    fmu.terminate()
    fmu.freeInstance()
