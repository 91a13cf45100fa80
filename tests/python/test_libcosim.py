"""The FMU in libcosim (libcosimpy 0.0.6), compared with fmpy.

libcosim counts time in integer nanoseconds, fmpy in floats, so the communication points differ
by rounding; the FMU takes time from the communication point and its step is exact, so the two
masters must agree to rounding. Measured relative difference 3e-16 after 300 steps; tolerance
1e-10.
"""

import numpy as np
from fmpy import read_model_description, simulate_fmu
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

M = 3
STEP = 0.01
STEPS = 300


def test_libcosim_matches_fmpy(fmu_path):
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    start = {"p_start[1]": 0.01, "pdot_start[2]": 0.05, "zeta[1]": 0.03, "zeta[2]": 0.05}
    force = [2.0e4, -1.0e4, 3.0e3]

    execution = CosimExecution.from_step_size(step_size=int(STEP * 1e9))
    slave = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu_path, instance_name="hull"))
    assert slave >= 0
    for name, value in start.items():
        assert execution.real_initial_value(slave, vr[name], value)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator)
    manipulator.slave_real_values(slave, [vr[f"f[{i + 1}]"] for i in range(M)], force)
    assert execution.step(STEPS)
    outputs = [f"p[{i + 1}]" for i in range(M)] + [f"pdot[{i + 1}]" for i in range(M)]
    cosim = np.array(observer.last_real_values(slave, [vr[n] for n in outputs]))

    signal = np.array([(0.0, *force), (10.0, *force)],
                      dtype=[("time", float)] + [(f"f[{i + 1}]", float) for i in range(M)])
    result = simulate_fmu(fmu_path, stop_time=STEPS * STEP, step_size=STEP, output_interval=STEP,
                          start_values=start, input=signal, output=outputs)
    assert abs(result["time"][-1] - STEPS * STEP) < 1e-9
    fmpy_last = np.array([result[n][-1] for n in outputs])
    scale = np.abs(fmpy_last).max()
    assert np.abs(cosim - fmpy_last).max() / scale < 1e-10, (cosim, fmpy_last)
