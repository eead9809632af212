#!/usr/bin/env python3
"""The measured tendon catheter in Python: identify data_1_1 from pandas, validate on
data_1_5, sweep the smooth inverse on a servo-driven backlash plant, run its best point
in memory (numpy arrays, no file), plot the loop and the tracking.

    PYTHONPATH=build/python python3 examples/catheter.py      # from the repository
    python3 examples/catheter.py [FOLDER]                     # after `pip install .`

FOLDER: the catheter logs (default ../shared/data/tendon-catheter beside the repository,
or CABLELASH_SHARED_DIR/data/tendon-catheter). Tendon displacement in mm in, bending angle
in deg out. Writes catheter-out/ in the current folder."""
import os
import pathlib
import sys

import cablelash

repo = pathlib.Path(__file__).resolve().parents[1]
shared = pathlib.Path(os.environ.get("CABLELASH_SHARED_DIR", repo.parent / "shared"))
folder = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else shared / "data" / "tendon-catheter"
fit_log, check_log = folder / "data_1_1.csv", folder / "data_1_5.csv"
for log in (fit_log, check_log):
    if not log.is_file():
        sys.exit(f"catheter.py: {log} is absent: the measured catheter logs live in the shared folder "
                 f"(give their folder as the argument, or set CABLELASH_SHARED_DIR)")
out = pathlib.Path("catheter-out")
out.mkdir(exist_ok=True)

try:
    import pandas as pd
    frame = pd.read_csv(fit_log, float_precision="round_trip")  # the exact doubles: the command's numbers
except ImportError:  # the module's own reader gives the same columns as arrays
    frame = cablelash.read_log(fit_log)
print(f"cablelash {cablelash.__version__}: {fit_log.name}, {len(frame['Time'])} rows")

# 1. identify from the frame: tendon mm in, angle deg out.
fit = cablelash.identify(frame, input="Tendon Disp.", output="Angle x", time="Time",
                         input_units="mm", output_units="deg")
p, se = fit.params, fit.standard_errors
print(f"identify: m = {p['m']:.5g} ± {se['m']:.2g} deg/mm, c_r = {p['c_r']:.5g} ± {se['c_r']:.2g} mm, "
      f"c_l = {p['c_l']:.5g} ± {se['c_l']:.2g} mm; rms {fit.fit['rms_simulation']:.4g} deg "
      f"(a line: {fit.fit['rms_linear']:.4g} deg)")
fit.save(out / "data_1_1.params.json")

# 2. validate on a log it was not fitted on.
scores = cablelash.validate(str(check_log), out / "data_1_1.params.json", input_col="Tendon Disp.",
                            output_col="Angle x", time_col="Time")
for entry in scores["logs"]:
    print(f"validate on {check_log.name}: rms {entry['rms']:.4g} deg, max {entry['max']:.4g} deg (a line: rms {entry['rms_linear']:.4g})")

# 3. sweep zeta, omega of the smooth inverse on the backlash plant driven by a 20 Hz servo (mm).
loop = dict(servo="bandwidth=20", trajectory="sine:amp=20,freq=0.2", duration=20, settle=5)  # [mm servo; deg, s]
result = cablelash.sweep(out / "data_1_1.params.json", **loop, zeta="0.2:2:5", omega="20:1000:6",
                         spacing="log", zhou_k="none",
                         out=out / "sweep.csv", summary=out / "sweep.json")
best = result.summary["best"]
none = next(b for b in result.summary["baselines"] if b["inverse"] == "none")
print(f"sweep: {len(result.table)} runs; best zeta {best['zeta']:.3g}, omega {best['omega_rad_s']:.3g} rad/s: "
      f"max error {best['metrics']['max_error_deg']:.4g} deg (no compensation: "
      f"{none['metrics']['max_error_deg']:.4g} deg)")
if result.summary.get("best_on_edge"):
    print("sweep: note: " + result.summary["best_on_edge"]["message"])

# 4. the best point again, in memory: the run's series as numpy arrays, beside no compensation.
series, metrics = cablelash.evaluate(fit, zeta=best["zeta"], omega=best["omega_rad_s"], **loop)
plain, plain_metrics = cablelash.evaluate(fit, inverse="none", **loop)
worst = metrics["metrics"]["max_error_deg"]  # [deg]
same = "the sweep's" if worst == best["metrics"]["max_error_deg"] else "NOT the sweep's"
print(f"evaluate at the best point: max error {worst:.4g} deg over {len(series['t'])} samples ({same}); "
      f"no compensation {plain_metrics['metrics']['max_error_deg']:.4g} deg")

# 5. a look: the command's loop figure, and matplotlib's where installed.
cablelash.plot("loop", fit_log, out / "data_1_1.params.json", out=out / "loop.png")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print(f"wrote {out}/ (loop.png from cablelash; matplotlib is not installed for its own figure)")
else:
    v = frame["Tendon Disp."].to_numpy() if hasattr(frame, "to_numpy") else frame["Tendon Disp."]
    u = frame["Angle x"].to_numpy() if hasattr(frame, "to_numpy") else frame["Angle x"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(v, u, ".", ms=1, label="measured")
    ax.plot(v, fit.simulate(v, u[0]), lw=1, label="identified backlash")
    ax.set(xlabel="tendon displacement [mm]", ylabel="angle x [deg]", title=fit_log.name)
    ax.legend()
    fig.savefig(out / "loop-matplotlib.png", dpi=120)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(plain["t"], plain["error"], lw=0.8, label="no compensation")
    ax.plot(series["t"], series["error"], lw=0.8,
            label=f"smooth inverse, zeta {best['zeta']:.3g}, omega {best['omega_rad_s']:.3g} rad/s")
    ax.set(xlabel="t [s]", ylabel="u_d - u [deg]", title="tracking error, servo-driven backlash plant")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "tracking-matplotlib.png", dpi=120)
    print(f"wrote {out}/ (loop.png, loop-matplotlib.png, tracking-matplotlib.png)")
