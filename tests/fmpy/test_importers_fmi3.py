"""Two more importers on both FMUs: fmutool's -check (PyPI fmu-manipulation-toolbox: the FMI
2.0 / 3.0 XSD and its semantic rules) finds both compliant, and ecospy (the Ecos
co-simulation engine, loading FMI 2.0 and 3.0) runs both and gets the same numbers from
each, bit for bit."""

import os
import re
import subprocess
import sys
import zipfile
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


# fmi-sim (crates.io, the rust-fmi project's simulator CLI), installed by scripts/fmi-sim.sh
# into target/tools/fmi-sim; $TRILAYER_FMI_SIM names another binary.
FMI_SIM = Path(
    os.environ.get("TRILAYER_FMI_SIM", Path(__file__).resolve().parents[2] / "target/tools/fmi-sim/bin/fmi-sim")
)
OUTPUTS = ("i", "theta_tip")


def fmi_sim(fmu, tmp_path, tag, input_csv=None):
    """fmi-sim's Co-Simulation run of the default experiment (0 … 20 s, outputs every 0.01 s):
    its output CSV as a dict name -> numpy array, and what it printed."""
    import numpy as np

    if not FMI_SIM.is_file():
        pytest.skip(f"{FMI_SIM} is not installed: bash scripts/fmi-sim.sh")
    out = tmp_path / f"{tag}.csv"
    cmd = [str(FMI_SIM), "--model", str(fmu), "-o", str(out)]
    if input_csv is not None:
        cmd += ["-i", str(input_csv)]
    r = subprocess.run([*cmd, "co-simulation"], capture_output=True, text=True, timeout=300)
    printed = r.stdout + r.stderr
    assert r.returncode == 0, printed
    data = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    return {n: data[n] for n in data.dtype.names}, printed


def fmi_sim_readable(tmp_path):
    """A copy of the FMI 3.0 FMU that fmi-sim 0.7.0 (fmi-schema 0.8.0) can parse: its reader
    spells BaseUnit's `A` (and `K`) attributes in lower case and has no `unit`/`displayUnit`
    attribute on a Float64 variable, both legal FMI 3.0 it refuses. Only those attributes
    are changed; the binary and every other byte of modelDescription.xml stay."""
    dst = tmp_path / "fmi3-for-fmi-sim.fmu"
    with zipfile.ZipFile(FMU3) as zi, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zo:
        for item in zi.infolist():
            data = zi.read(item)
            if item.filename == "modelDescription.xml":
                data = re.sub(rb'(<BaseUnit[^>]*?) A="', rb'\1 a="', data)
                for _ in range(2):
                    data = re.sub(rb'(<Float64 [^>]*?) (?:unit|displayUnit)="[^"]*"', rb"\1", data)
            zo.writestr(item, data)
    return dst


def test_fmi_sim_refuses_the_fmi3_model_description_as_it_is(tmp_path):
    """fmi-sim 0.7.0 stops at parsing with this error (its defect: FMI 3.0's BaseUnit has an
    `A` attribute). When a newer fmi-sim reads it, this fails: then drop fmi_sim_readable."""
    if not FMI_SIM.is_file():
        pytest.skip(f"{FMI_SIM} is not installed: bash scripts/fmi-sim.sh")
    r = subprocess.run(
        [str(FMI_SIM), "--model", str(FMU3), "-o", str(tmp_path / "x.csv"), "co-simulation"],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "RUST_BACKTRACE": "0"},
    )
    assert r.returncode != 0
    assert 'unknown field "A" in element "BaseUnit"' in r.stderr, r.stderr


def square_input(tmp_path):
    """U sampled on the output grid as a CSV for fmi-sim and the same array for FMPy: both
    interpolate linearly between rows, and at the grid times they read the row itself."""
    import numpy as np

    t = np.arange(2001) * 0.01
    u = np.array([square(x) for x in t])
    path = tmp_path / "u.csv"
    path.write_text("time,U\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, u)))
    return path, np.rec.fromarrays([t, u], names=["time", "U"])


def compare(sim, ref):
    """The largest absolute difference of each output between fmi-sim and FMPy, after
    checking both give the same time grid."""
    import numpy as np

    assert len(sim["time"]) == len(ref["time"]) == 2001
    np.testing.assert_allclose(sim["time"], ref["time"], rtol=0, atol=1e-12)
    return {n: float(np.max(np.abs(sim[n] - ref[n]))) for n in OUTPUTS}


@pytest.mark.parametrize("driven", [False, True], ids=["default", "U-square"])
def test_fmi_sim_runs_the_fmi3_fmu_as_fmpy_does(tmp_path, driven):
    """fmi-sim runs the FMI 3.0 FMU (its binary; the model description as fmi_sim_readable
    rewrites it) on the default experiment with U at its start value (0 V: every
    output stays 0) or U a ±1.1 V square wave read from an input CSV, with no FMI error, and
    gets the numbers FMPy's simulate_fmu gets from the same FMU on the same communication
    points, to 1e-12 of each output's largest magnitude."""
    import numpy as np
    from fmpy import simulate_fmu

    input_csv, u = square_input(tmp_path) if driven else (None, None)
    sim, printed = fmi_sim(fmi_sim_readable(tmp_path), tmp_path, "fmi3", input_csv)
    assert "rror" not in printed and "panic" not in printed, printed
    ref = simulate_fmu(str(FMU3), fmi_type="CoSimulation", input=u, output=list(OUTPUTS), output_interval=0.01)
    diffs = compare(sim, ref)
    print("fmi-sim - FMPy, max |diff|:", diffs)
    if not driven:
        # U starts at 0 V: no current, no bending, in both
        for n in OUTPUTS:
            assert not np.any(sim[n]) and not np.any(ref[n]), n
        return
    for n in OUTPUTS:
        scale = float(np.max(np.abs(ref[n])))
        assert diffs[n] <= 1e-12 * scale, (n, diffs[n], scale)
    # the drive reverses the tip: not a frozen or ignored input
    assert np.max(sim["theta_tip"]) > 1.0 and np.min(sim["theta_tip"]) < -1.0


def test_fmi_sim_runs_both_fmus_to_the_same_bits(fmu_path, tmp_path):
    """fmi-sim through its FMI 2.0 and its FMI 3.0 import, driven by the same input CSV: the
    two FMUs (one library) give the same outputs to 1e-12 of each output's magnitude."""
    input_csv, _ = square_input(tmp_path)
    s2, _ = fmi_sim(fmu_path, tmp_path, "fmi2", input_csv)
    s3, _ = fmi_sim(fmi_sim_readable(tmp_path), tmp_path, "fmi3", input_csv)
    import numpy as np

    # its FMI 2.0 loop adds the step to the time (19.990000000000002), its FMI 3.0 loop
    # multiplies: the step sizes differ in the last bits, so the outputs do too
    np.testing.assert_allclose(s2["time"], s3["time"], rtol=0, atol=1e-12)
    for n in OUTPUTS:
        scale = float(np.max(np.abs(s3[n])))
        assert float(np.max(np.abs(s2[n] - s3[n]))) <= 1e-12 * scale, n
