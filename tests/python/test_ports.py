"""The FMU's point ports: fmpy validation, point loads against their generalized forces, the
OSP-IS description, and the worked system (a resilient engine mount, a pythonfmu FMU, coupled
port to port with the hull in libcosim) against the closed-form coupled eigenproblem.

Measured (this machine) against the tolerances used:
- point loads versus their generalized forces through f[i], 400 fmpy steps: identical
  (max relative difference 0; tolerance 1e-14, as the issue asks);
- the point outputs against U p from the p outputs: 0 (tolerance 1e-14);
- the worked system, h = 2e-4 s, 6 s: the three excited coupled frequencies (0.357, 1.039,
  2.021 Hz) within 2.5e-5 of the eigenproblem's (tolerance 0.5 %), the mount mode's damping
  ratio 0.15301 against 0.15307 (3.6e-4 relative; tolerance 2 %). The error is the
  co-simulation's zero-order hold of the coupling variables, O(omega h): at h = 1e-4 s the
  errors halve (1.3e-5 and 1.8e-4). The two hull-dominated modes have damping ratios of
  order 5e-5, which the hold's lag shifts by as much (the heave-dominated one comes out
  slightly negative, -1e-4): they are not checked.
"""

import json
import math
import pathlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import MODES, POINTS, SLOPES

M = 3
OSP = "{https://open-simulation-platform.com/OspModelDescription/1.0.0}"


def point_vectors(name):
    """The shape and rotation rows (per mode) of a barge point, as the model gives them."""
    for point, (x, y, z), rotations in POINTS:
        if point == name:
            shape = [m[3](x, y, z) for m in MODES]
            rotation = [s(x) for s in SLOPES] if rotations else None
            return shape, rotation
    raise KeyError(name)


def test_fmpy_validation_finds_no_problem_with_points(ported_fmu_path):
    assert validate_fmu(ported_fmu_path) == []
    md = read_model_description(ported_fmu_path)
    names = {v.name: v for v in md.modelVariables}
    assert names["engine.force[3]"].causality == "input"
    units = {"engine.force[1]": "N", "engine.moment[2]": "N.m", "engine.displacement[3]": "m",
             "engine.velocity[1]": "m/s", "engine.acceleration[2]": "m/s2", "engine.rotation[3]": "rad",
             "engine.angular_velocity[1]": "rad/s", "bow.force[3]": "N"}
    for name, unit in units.items():
        assert names[name].unit == unit, name
    assert "bow.moment[1]" not in names and "bow.rotation[1]" not in names
    # ModelStructure: accelerations depend on every input, displacements and velocities on none.
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    for unknown in md.outputs:
        name = unknown.variable.name
        deps = {d.name for d in (unknown.dependencies or [])}
        if name.endswith(tuple(f"acceleration[{i}]" for i in (1, 2, 3))) or name.startswith("pddot"):
            assert deps == inputs, name
        else:
            assert deps == set(), name


def run(fmu, start_values, signal, outputs, steps=400, h=0.01):
    return simulate_fmu(fmu, stop_time=steps * h, step_size=h, output_interval=h,
                        start_values=start_values, input=signal, output=outputs)


def test_a_point_force_is_its_generalized_forces(ported_fmu_path):
    """engine.force and engine.moment against f[i] = sum u_r F + theta_r M, to 1e-14."""
    shape, rotation = point_vectors("engine")
    load = [1.0e4, -2.0e3, 3.0e4, 5.0e3, -8.0e4, 1.0e3]
    # f_r summed in the FMU's order: the force components, then the moment components, from 0.
    f = []
    for r in range(M):
        total = 0.0
        for axis in range(3):
            total += shape[r][axis] * load[axis]
        for axis in range(3):
            total += rotation[r][axis] * load[3 + axis]
        f.append(total)
    names = [f"engine.force[{i}]" for i in (1, 2, 3)] + [f"engine.moment[{i}]" for i in (1, 2, 3)]
    outputs = ([f"p[{i + 1}]" for i in range(M)] + [f"pdot[{i + 1}]" for i in range(M)]
               + [f"pddot[{i + 1}]" for i in range(M)]
               + [f"engine.{q}[{i}]" for q in ("displacement", "velocity", "acceleration", "rotation",
                                                 "angular_velocity") for i in (1, 2, 3)])
    start = {"zeta[1]": 0.02, "zeta[2]": 0.03, "zeta[3]": 0.05}

    def signal(columns, values):
        dtype = [("time", float)] + [(c, float) for c in columns]
        # A step at t = 0.5 s: zero before, the load after (fmpy sets the value at each step).
        return np.array([(0.0, *[0.0] * len(values)), (0.5, *[0.0] * len(values)), (0.5, *values),
                         (10.0, *values)], dtype=dtype)

    by_point = run(ported_fmu_path, start, signal(names, load), outputs)
    by_force = run(ported_fmu_path, start, signal([f"f[{i + 1}]" for i in range(M)], f), outputs)
    worst = 0.0
    for name in outputs:
        a, b = by_point[name], by_force[name]
        scale = np.abs(b).max()
        if scale == 0.0:  # the barge's modes have no x displacement
            assert np.abs(a).max() == 0.0, name
            continue
        worst = max(worst, np.abs(a - b).max() / scale)
    assert worst <= 1e-14, worst
    print(f"point loads against f: max relative difference {worst:e}")
    # The point outputs are U p and its rates.
    worst = 0.0
    for q, base in (("displacement", "p"), ("velocity", "pdot"), ("acceleration", "pddot")):
        p = np.array([by_point[f"{base}[{r + 1}]"] for r in range(M)])
        for axis in range(3):
            want = sum(shape[r][axis] * p[r] for r in range(M))
            got = by_point[f"engine.{q}[{axis + 1}]"]
            scale = max(np.abs(want).max(), 1e-300)
            worst = max(worst, np.abs(got - want).max() / scale)
    assert worst <= 1e-14, worst
    print(f"point outputs against U p: max relative difference {worst:e}")


def test_the_osp_description_declares_the_ports(ported_fmu_path):
    folder = pathlib.Path(ported_fmu_path).parent
    osp = folder / "barge_ports_OspModelDescription.xml"
    root = ET.parse(osp).getroot()
    assert root.tag == f"{OSP}OspModelDescription"
    md = read_model_description(ported_fmu_path)
    variables = {v.name: v for v in md.modelVariables}
    units = {u.get("name") for u in root.find(f"{OSP}UnitDefinitions")}
    groups = root.find(f"{OSP}VariableGroups")
    seen = {}

    def walk(element):
        refs = []
        for child in element:
            if child.tag == f"{OSP}Variable":
                ref = child.get("ref")
                assert ref in variables, ref
                assert child.get("unit") in units, child.get("unit")
                refs.append(ref)
            else:
                name = child.get("name")
                assert name not in seen, f"group name {name} twice"
                seen[name] = (child.tag[len(OSP):], walk(child))
        return refs

    walk(groups)
    assert seen["engine.linear_port"][0] == "LinearMechanicalPort"
    assert seen["engine.linear_port.force"] == ("Force", [f"engine.force[{i}]" for i in (1, 2, 3)])
    assert seen["engine.linear_port.velocity"] == ("LinearVelocity", [f"engine.velocity[{i}]" for i in (1, 2, 3)])
    assert seen["engine.linear_quasi_port.displacement"][0] == "LinearDisplacement"
    assert seen["engine.angular_port.moment"] == ("Torque", [f"engine.moment[{i}]" for i in (1, 2, 3)])
    assert seen["engine.angular_quasi_port.rotation"][0] == "AngularDisplacement"
    assert "bow.angular_port" not in seen and seen["bow.linear_port"][0] == "LinearMechanicalPort"
    assert seen["generalized_forces"] == ("Generic", [f"f[{i + 1}]" for i in range(M)])
    assert seen["principal_coordinates"] == ("Generic", [f"p[{i + 1}]" for i in range(M)])


# The worked system: a 20 t engine on mounts of 2 Hz and damping ratio 0.15 at the engine point.
MOUNT_MASS = 2.0e4
MOUNT_HZ = 2.0
MOUNT_ZETA = 0.15
MOUNT_STIFFNESS = MOUNT_MASS * (2 * math.pi * MOUNT_HZ) ** 2
MOUNT_DAMPING = 2 * MOUNT_ZETA * math.sqrt(MOUNT_STIFFNESS * MOUNT_MASS)
STEP = 2e-4
DURATION = 6.0
SAMPLE_EVERY = 25

MOUNT_OSP = """<?xml version="1.0" encoding="UTF-8"?>
<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">
  <UnitDefinitions>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
  </UnitDefinitions>
  <VariableGroups>
    <LinearMechanicalPort name="mount.port">
      <Force name="mount.port.force">
        <Variable ref="mount.force[1]" unit="N"/><Variable ref="mount.force[2]" unit="N"/>
        <Variable ref="mount.force[3]" unit="N"/>
      </Force>
      <LinearVelocity name="mount.port.velocity">
        <Variable ref="mount.velocity[1]" unit="m/s"/><Variable ref="mount.velocity[2]" unit="m/s"/>
        <Variable ref="mount.velocity[3]" unit="m/s"/>
      </LinearVelocity>
    </LinearMechanicalPort>
    <LinearDisplacement name="mount.displacement">
      <Variable ref="mount.displacement[1]" unit="m"/><Variable ref="mount.displacement[2]" unit="m"/>
      <Variable ref="mount.displacement[3]" unit="m"/>
    </LinearDisplacement>
  </VariableGroups>
</OspModelDescription>
"""


def system_structure(hull_fmu, mount_fmu):
    values = {"mass": MOUNT_MASS, "stiffness": MOUNT_STIFFNESS, "damping": MOUNT_DAMPING,
              "start_displacement[3]": 1e-3}
    initial = "".join(f'<InitialValue variable="{k}"><Real value="{v!r}"/></InitialValue>'
                      for k, v in values.items())
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <BaseStepSize>{STEP!r}</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="hull" source="{hull_fmu}"/>
    <Simulator name="mount" source="{mount_fmu}"><InitialValues>{initial}</InitialValues></Simulator>
  </Simulators>
  <Connections>
    <VariableGroupConnection>
      <VariableGroup simulator="hull" name="engine.linear_port"/>
      <VariableGroup simulator="mount" name="mount.port"/>
    </VariableGroupConnection>
    <VariableGroupConnection>
      <VariableGroup simulator="hull" name="engine.linear_quasi_port.displacement"/>
      <VariableGroup simulator="mount" name="mount.displacement"/>
    </VariableGroupConnection>
  </Connections>
</OspSystemStructure>
"""


def hull_mass_and_stiffness(fmu_path):
    """a + A and c of the hull, with A read from the FMU (the BEM's), a and c from the model."""
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="probe")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    added = np.array(fmu.getReal([vr[f"added_mass[{i + 1},{j + 1}]"] for i in range(M) for j in range(M)]))
    fmu.exitInitializationMode()
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)
    a = np.array([m[2] for m in MODES])
    c = np.array([(2 * math.pi * m[1]) ** 2 * m[2] for m in MODES])
    return np.diag(a) + added.reshape(M, M), np.diag(c)


def coupled_poles(total_mass, stiffness, shape):
    """The eigenvalues of the hull's wet modes and the mount as one linear system:
    q = [p (M), x (3)], u(P) = U p, mount force k (x - U p) + c (x' - U p')."""
    u = np.array(shape).T  # 3 x M
    n = M + 3
    mass = np.zeros((n, n))
    mass[:M, :M] = total_mass
    mass[M:, M:] = MOUNT_MASS * np.eye(3)

    def coupling(k, hull):
        out = np.zeros((n, n))
        out[:M, :M] = hull + k * u.T @ u
        out[:M, M:] = -k * u.T
        out[M:, :M] = -k * u
        out[M:, M:] = k * np.eye(3)
        return out

    k = coupling(MOUNT_STIFFNESS, stiffness)
    d = coupling(MOUNT_DAMPING, np.zeros((M, M)))
    inv = np.linalg.inv(mass)
    system = np.block([[np.zeros((n, n)), np.eye(n)], [-inv @ k, -inv @ d]])
    return np.linalg.eigvals(system)


def matrix_pencil(signals, dt, order):
    """The poles of a sum of `order` damped exponentials sampled every dt (noise-free data):
    the matrix pencil of the stacked Hankel matrices, truncated to `order` singular values."""
    rows = []
    length = signals.shape[1] // 2
    for y in signals:
        y = y / np.abs(y).max()
        rows.append(np.array([y[i:i + length + 1] for i in range(len(y) - length)]))
    h = np.vstack(rows)
    u, s, vt = np.linalg.svd(h, full_matrices=False)
    v = vt[:order].T
    v1, v2 = v[:-1], v[1:]
    z = np.linalg.eigvals(np.linalg.pinv(v1) @ v2)
    return np.log(z.astype(complex)) / dt


def test_engine_on_mounts_couples_port_to_port_in_libcosim(ported_fmu_path, tmp_path):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    mount_source = pathlib.Path(__file__).parent / "mount" / "Mount.py"
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", str(mount_source), "-d", str(tmp_path)],
                   check=True, capture_output=True)
    (tmp_path / "Mount_OspModelDescription.xml").write_text(MOUNT_OSP)
    hull = tmp_path / "barge_ports.fmu"
    shutil.copy(ported_fmu_path, hull)
    shutil.copy(pathlib.Path(ported_fmu_path).parent / "barge_ports_OspModelDescription.xml", tmp_path)
    config = tmp_path / "OspSystemStructure.xml"
    config.write_text(system_structure(hull.name, "Mount.fmu"))

    execution = CosimExecution.from_osp_config_file(osp_path=str(config))
    infos = {s.name.decode(): s.index for s in execution.slave_infos()}
    hull_index, mount_index = infos["hull"], infos["mount"]

    def references(index, names):
        by_name = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
        return [by_name[n] for n in names]

    hull_names = [f"p[{i + 1}]" for i in range(M)] + ["engine.force[3]"]
    hull_refs = references(hull_index, hull_names)
    mount_refs = references(mount_index, ["mass.displacement[3]", "mount.force[3]"])
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    samples = []
    steps = int(round(DURATION / STEP))
    for n in range(steps // SAMPLE_EVERY):
        hull_values = observer.last_real_values(hull_index, hull_refs)
        mount_values = observer.last_real_values(mount_index, mount_refs)
        samples.append([*hull_values, *mount_values])
        assert execution.step(SAMPLE_EVERY)
    samples = np.array(samples).T
    # The coupling is in place: the hull's engine force is the mount's force (one step later).
    assert np.abs(samples[3]).max() > 0.0
    # Vertical motion only: heave, vertical bending, the mass's z (the lateral mode stays at rest).
    assert np.abs(samples[2]).max() <= 1e-12 * np.abs(samples[0]).max()
    signals = samples[[0, 1, 4]][:, 1:]  # from the first step on: the start values are exact
    identified = matrix_pencil(signals, STEP * SAMPLE_EVERY, 6)

    total_mass, stiffness = hull_mass_and_stiffness(ported_fmu_path)
    shape, _ = point_vectors("engine")
    closed = coupled_poles(total_mass, stiffness, shape)
    report = []
    for pole in identified[identified.imag > 0]:
        want = closed[np.argmin(np.abs(closed - pole))]
        frequency_error = abs(pole.imag - want.imag) / want.imag
        zeta, zeta_want = -pole.real / abs(pole), -want.real / abs(want)
        report.append((want.imag / (2 * math.pi), frequency_error, zeta, zeta_want))
    report.sort()
    assert len(report) == 3, report
    for hz, frequency_error, zeta, zeta_want in report:
        assert frequency_error < 0.005, report
    # The mount mode: the most damped of the three.
    hz, _, zeta, zeta_want = max(report, key=lambda r: r[3])
    assert zeta_want > 0.05, report
    assert abs(zeta - zeta_want) / zeta_want < 0.02, report
    print("coupled modes (Hz, frequency error, zeta simulated, zeta closed form):", report)
