"""Two more importers on both FMUs: fmutool's -check (PyPI fmu-manipulation-toolbox: the FMI
2.0 / 3.0 XSD and its semantic rules) finds both compliant, and ecospy (the Ecos
co-simulation engine, loading FMI 2.0 and 3.0) runs both and gets the same numbers from
each, bit for bit."""

import subprocess
import sys
from pathlib import Path

import pytest
from test_fmi3 import FMU3

FMUTOOL = Path(sys.executable).with_name("fmutool")


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_fmutool_check_finds_both_fmus_compliant(fmu_path, version):
    fmu = fmu_path if version == "2.0" else str(FMU3)
    r = subprocess.run([str(FMUTOOL), "-input", fmu, "-check"], capture_output=True, text=True, timeout=120)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert f"This FMU seems to be compliant with FMI-{version}." in out, out
    assert f"No semantic error against the FMI-{version[0]} standard." in out, out
    assert "ERROR" not in out and "WARNING" not in out, out


def square(t):
    return 1.1 if int(t / 5.0 + 1e-9) % 2 == 0 else -1.1


def ecos_run(fmu, steps=300, h=0.01):
    from ecospy import EcosSimulation, EcosSimulationStructure

    rows = []
    with EcosSimulationStructure() as ss:
        ss.add_model("act", fmu)
        with EcosSimulation(structure=ss, step_size=h) as sim:
            sim.init()
            for k in range(steps):
                sim.set_real("act::U", square(k * h))
                sim.step()
                rows.append((sim.get_time(), sim.get_real("act::theta_tip"), sim.get_real("act::i")))
    return rows


def test_ecospy_runs_both_fmus_to_the_same_bits(fmu_path):
    r2 = ecos_run(fmu_path)
    r3 = ecos_run(str(FMU3))
    assert len(r2) == len(r3) == 300
    assert abs(r3[-1][0] - 3.0) < 1e-9
    assert r2 == r3
    # the tip bends with the drive: plausible, not a frozen output
    assert 1.0 < r3[-1][1] < 10.0
