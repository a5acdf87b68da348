"""Worked example of docs/fit.md: fit α, ζ, a factor on both σ laws and a factor on the C_V
law to synthetic "measurements" of a thicker actuator (h_S = 20 µm, h_P = 5 µm, L = 8 mm),
then check the fit on a held-out experiment and write the report.

    python examples/fit_thicker_actuator.py [--out out/fit_thicker] [--workers 2] [--quick]

The measurements are the FMU's own output at known "true" values plus 1 % noise, written as
CSV next to an experiments file (experiments.toml), which is then fitted exactly as a user's
file would be (`python -m trilayer_sweep fit out/fit_thicker/experiments.toml` does the same).
"""

import argparse
import math
from pathlib import Path

from trilayer_sweep import synthetic
from trilayer_sweep.fit import fit, load_fit_file
from trilayer_sweep.fit_report import write_outputs
from trilayer_sweep.fmu import FmuInfo, default_fmu_path

GEOMETRY = {"L": 8e-3, "h_S": 20e-6, "h_P": 5e-6}
TRUE = {"alpha": 1.4, "zeta": 0.6, "sigma": 0.7, "C_V": 1.3}  # factors on the paper's values

EXPERIMENTS_TOML = """\
# Experiments of one (synthetic) thicker actuator: docs/fit.md explains every key.
[fit]
{fit_options}

[parameters.alpha]
lower = {alpha_lo}
upper = {alpha_hi}

[parameters.zeta]
lower = 0.05
upper = 1.0

[parameters."c_sigma_top+c_sigma_bot*"]   # one factor on both conductivity laws
lower = 0.25
upper = 4.0

[parameters."c_C_V*"]                     # a factor on the capacitance law
lower = 0.25
upper = 4.0

[[experiment]]
name = "step +-1 V"
csv = "step.csv"
input = "hold"
params = {geometry}
channels = [
  {{ name = "i", sigma = 5e-5 }},
  {{ name = "laser", spot = 6e-3, sigma = 3e-5 }},
]

[[experiment]]
name = "sine 1 Hz"
csv = "sine.csv"
params = {geometry}
channels = [
  {{ name = "i", sigma = 5e-5 }},
  {{ name = "theta_tip", sigma = 0.01 }},
]

[[experiment]]
name = "strain amplitude vs frequency"
kind = "frequency"
csv = "frequency.csv"
vpp = 2.0
sigma_phase = 2.0
params = {geometry}
channel = {{ name = "strain", sigma = 2e-5 }}
validation = true          # held out: not fitted, shown in the report
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="out/fit_thicker", help="directory of the data, experiments file and report")
    ap.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--fmu", default=None, help="FMU file (default: $TRILAYER_FMU or target/fmu/)")
    ap.add_argument("--quick", action="store_true", help="3 s experiments, one start, no profile (for the tests)")
    a = ap.parse_args()
    t_end = 3.0 if a.quick else 10.0
    fit_options = "starts = 1" if a.quick else 'starts = 3\nprofile = "zeta"'
    fmu = Path(a.fmu) if a.fmu else default_fmu_path()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    info = FmuInfo(fmu)
    base = {n: info.start(n) for n in info.parameters}
    truth = dict(GEOMETRY)
    truth["alpha"] = base["alpha"] * TRUE["alpha"]
    truth["zeta"] = base["zeta"] * TRUE["zeta"]
    truth.update(synthetic.scaled_laws(info, base, {"c_sigma_top": TRUE["sigma"], "c_sigma_bot": TRUE["sigma"]}))
    truth.update(synthetic.scaled_laws(info, base, {"c_C_V": TRUE["C_V"]}))
    geometry = "{ " + ", ".join(f"{k} = {v!r}" for k, v in GEOMETRY.items()) + " }"
    toml = EXPERIMENTS_TOML.format(
        alpha_lo=base["alpha"] / 4, alpha_hi=base["alpha"] * 4, geometry=geometry, fit_options=fit_options
    )
    (out / "experiments.toml").write_text(toml)

    import tomllib

    tables = {t["name"]: t for t in tomllib.loads(toml)["experiment"]}
    synthetic.synthesize(fmu, tables["step +-1 V"], out, truth, seed=1, inputs=synthetic.step_input(t_end, 0.01))
    synthetic.synthesize(fmu, tables["sine 1 Hz"], out, truth, seed=2, inputs=synthetic.sine_input(t_end, 0.01))
    synthetic.synthesize(
        fmu, tables["strain amplitude vs frequency"], out, truth, seed=3, freqs=[1, 10] if a.quick else [0.3, 1, 3, 10]
    )

    problem = load_fit_file(out / "experiments.toml")
    res = fit(problem, workers=a.workers, progress=print)
    paths = write_outputs(res, problem, out)
    print(res.table())
    expect = {
        "alpha": truth["alpha"],
        "zeta": truth["zeta"],
        "c_sigma_top+c_sigma_bot*": TRUE["sigma"],
        "c_C_V*": TRUE["C_V"],
    }
    print("\nparameter                  true        fitted      inside 95 %")
    for p in res.parameters:
        t = expect[p["label"]]
        inside = p["lower95"] <= t <= p["upper95"]
        print(f"{p['label']:26s} {t:<11.4g} {p['fitted']:<11.4g} {inside}")
    print(f"\n{res.message}; s² = {res.chi2_reduced:.3g}; validation rms/σ: {res.validation}")
    print(f"report: {paths['report']}")
    return 0 if res.success and all(math.isfinite(p["upper95"]) for p in res.parameters) else 1


if __name__ == "__main__":
    raise SystemExit(main())
