"""The parameter sets shipped in the FMU (FMI-LS-REF: extra/org.fmi-standard.fmi-ls-ref/): the
manifest names every file that is there, each .ssv passes the SSP 1.0 check, and each set
loads into two importers and simulates: FMPy (values as start values) and libcosim (which
reads the .ssv itself, through an SSP system structure's ParameterBinding). The paper set
applied in FMPy reproduces the packed reference result bit for bit; the mass-removed set
has no kinetic energy in both importers while the paper set has some."""

import shutil
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu
from lxml import etree
from support import INTERVAL, STOP, grid, outputs, signals, square_wave
from test_reference import read_reference
from trilayer_sweep.fmu import FmuInfo
from trilayer_sweep.parameter_sets import LS_REF_DIR, SETS, set_values
from trilayer_sweep.ssp import SsvError, check_ssv, read_ssv, ssv_text

NS = "{http://fmi-standard.org/fmi-ls-manifest}"


def _manifest(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        names = set(z.namelist())
        root = etree.fromstring(z.read(f"{LS_REF_DIR}/fmi-ls-manifest.xml"))
    return names, root


def test_the_manifest_names_every_shipped_file(fmu_path):
    names, root = _manifest(fmu_path)
    assert root.tag == "fmiReferences"
    assert root.get(f"{NS}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    assert root.get(f"{NS}fmi-ls-version") == "1.0.0-alpha.1"
    related = {r.get("source"): r for r in root.findall("Related")}
    for file, _, _ in SETS.values():
        assert related[file].get("type") == "application/x-ssp-parameter-set"
        assert related[file].get("role") == "parameter"
    results = [r for r in related.values() if r.get("role") == "result"]
    assert len(results) == 1
    for src in related:
        # relative URIs resolve against the manifest's folder
        parts = []
        for p in (LS_REF_DIR + "/" + src).split("/"):
            parts = parts[:-1] if p == ".." else parts + [p]
        assert "/".join(parts) in names, src
    assert not validate_fmu(fmu_path)


@pytest.mark.parametrize("name", list(SETS))
def test_each_set_is_valid_ssp_and_complete(fmu_path, tmp_path, name):
    info = FmuInfo(fmu_path)
    with zipfile.ZipFile(fmu_path) as z:
        data = z.read(f"{LS_REF_DIR}/{SETS[name][0]}")
    check_ssv(data)
    path = tmp_path / "set.ssv"
    path.write_bytes(data)
    values = read_ssv(path)
    assert values == set_values(info, name)
    assert set(values) == set(info.parameters)


def test_the_ssp_check_refuses_broken_files():
    good = ssv_text("x", {"a": 1.5, "n": 3, "b": True})
    check_ssv(good)
    for broken, words in [
        (good.replace('version="1.0"', 'version="2.0"'), "version"),
        (good.replace('name="n"', 'name="a"'), "twice"),
        (good.replace('<ssv:Integer value="3"/>', '<ssv:Integer value="3.5"/>'), "32-bit integer"),
        (good.replace('<ssv:Real value="1.5"/>', '<ssv:Real value="1.5" unit="m"/>'), "not defined in Units"),
        (good.replace('<ssv:Boolean value="true"/>', '<ssv:Boolean value="yes"/>'), "not a boolean"),
        (good.replace('<ssv:Real value="1.5"/>', '<ssv:Real value="1.5"/><ssv:Integer value="1"/>'), "exactly one"),
        (good.replace("ssv:Parameters>", "ssv:Params>"), "Parameters"),
        ("<ssv:ParameterSet", "well-formed"),
    ]:
        with pytest.raises(SsvError, match=words):
            check_ssv(broken.encode())


def _read_set(fmu_path, tmp_path, name):
    with zipfile.ZipFile(fmu_path) as z:
        p = tmp_path / SETS[name][0]
        p.write_bytes(z.read(f"{LS_REF_DIR}/{SETS[name][0]}"))
    return p


@pytest.mark.parametrize("name", list(SETS))
def test_fmpy_simulates_each_set(fmu_path, md, tmp_path, name):
    values = read_ssv(_read_set(fmu_path, tmp_path, name))
    t = grid()
    res = simulate_fmu(
        fmu_path,
        stop_time=STOP,
        output_interval=INTERVAL,
        input=signals(t, square_wave(t)),
        output=outputs(md),
        start_values=values,
    )
    assert np.all(np.isfinite(res["theta_tip"])) and np.max(np.abs(res["theta_tip"])) > 0.1
    if name == "paper":
        ref = read_reference(fmu_path)
        for n in outputs(md):
            assert np.array_equal(res[n], ref[n]), n
    if name == "mass-removed":
        assert np.all(res["E_kin"] == 0.0)
    else:
        assert np.max(res["E_kin"]) > 0.0


SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    version="1.0" name="trilayer">
  <ssd:System name="trilayer">
    <ssd:Elements>
      <ssd:Component name="trilayer" source="TrilayerActuator.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding source="{ssv}"/></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
  </ssd:System>
</ssd:SystemStructureDescription>
"""


@pytest.mark.parametrize("name", list(SETS))
def test_libcosim_reads_and_simulates_each_set(fmu_path, tmp_path, name):
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    ssv = _read_set(fmu_path, tmp_path, name)
    shutil.copy(fmu_path, tmp_path / "TrilayerActuator.fmu")
    (tmp_path / "SystemStructure.ssd").write_text(SSD.format(ssv=ssv.name))
    ex = CosimExecution.from_ssp_file(str(tmp_path), step_size=10_000_000)
    assert ex.num_slaves() == 1, get_last_error_message()
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(0)}
    assert ex.real_initial_value(0, vr["U"], 1.0)
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    e_kin = 0.0
    for _ in range(50):  # 0.5 s at 1 V
        assert ex.step(), get_last_error_message()
        e_kin = max(e_kin, obs.last_real_values(0, [vr["E_kin"]])[0])
    theta = obs.last_real_values(0, [vr["theta_tip"]])[0]
    assert obs.last_boolean_values(0, [vr["massless"]]) == [name == "mass-removed"]
    assert abs(theta) > 0.05, theta
    assert (e_kin == 0.0) if name == "mass-removed" else (e_kin > 0.0)


def test_simulate_and_the_sweeps_take_an_ssv(fmu_path, tmp_path):
    import subprocess
    import sys

    from trilayer_sweep import Drive, RunSpec, simulate

    ssv = _read_set(fmu_path, tmp_path, "mass-removed")
    spec = RunSpec(drive=Drive("step", vpp=2.0), t_end=0.5)
    assert np.all(simulate(fmu_path, spec, parameter_set=ssv)["series"]["E_kin"] == 0.0)
    assert np.max(simulate(fmu_path, spec)["series"]["E_kin"]) > 0.0
    p = subprocess.run(
        [sys.executable, "-m", "trilayer_sweep", "run", "--parameter-set", str(ssv), "--set", "zeta=0.5", "--dry-run"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    assert "'massless': True" in p.stdout and "'zeta': 0.5" in p.stdout
    bad = tmp_path / "bad.ssv"
    bad.write_text(ssv_text("bad", {"zeta": 0.3, "no_such_parameter": 1.0}))
    with pytest.raises(KeyError, match="no_such_parameter"):
        simulate(fmu_path, spec, parameter_set=bad)


def test_the_committed_sets_are_what_the_generator_writes(tmp_path):
    """`cargo fmu package` packs modelDescription/fmi-ls-ref/ as committed (it needs only
    cargo); this fails when those files drift from the modelDescription's start values. To
    regenerate: python -m trilayer_sweep.parameter_sets --model-description
    modelDescription/modelDescription.xml --out modelDescription/fmi-ls-ref"""
    from pathlib import Path

    from trilayer_sweep.parameter_sets import write_all

    root = Path(__file__).resolve().parents[2]
    committed = root / "modelDescription" / "fmi-ls-ref"
    written = {p.name: p.read_bytes() for p in write_all(root / "modelDescription" / "modelDescription.xml", tmp_path)}
    assert written == {p.name: p.read_bytes() for p in committed.iterdir()}
