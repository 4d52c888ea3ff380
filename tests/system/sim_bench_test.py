#!/usr/bin/env python3
"""pushgrasp-sim bench ends after its simulated seconds whatever the solver does.

With `bullet_solver_iterations: 10` (sim.yaml's engine section, in a copy of the project's
config) Bullet's solver lets the iCub's joints past their limits when the random trajectories
drive the arm into the table (r_shoulder_yaw 1.3 rad past its limit); the track scenario then
refused every command (its first waypoint outside the limits) without advancing the clock and
never ended. Now the world's end stops keep the measured posture on the limits and every pass
of the bench advances the clock: the bench ends (ctest's TIMEOUT bounds it), every
scenario has its simulated seconds, no command is refused, the end stops are counted.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import yaml

BIN = os.environ["PUSHGRASP_BIN_DIR"]
SRC = os.environ["PUSHGRASP_SOURCE_DIR"]


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def main():
    d = tempfile.mkdtemp(prefix="pushgrasp-sim-bench-")
    try:
        cfg = os.path.join(d, "config")
        shutil.copytree(os.path.join(SRC, "config"), cfg)
        path = os.path.join(cfg, "sim.yaml")
        with open(path) as f:
            sim = yaml.safe_load(f)
        sim["sim"].setdefault("engine", {})["bullet_solver_iterations"] = 10
        with open(path, "w") as f:
            yaml.safe_dump(sim, f)
        seconds = 10
        r = subprocess.run([f"{BIN}/pushgrasp-sim", "bench", "--seconds", str(seconds), "--json",
                            "--config", os.path.join(cfg, "pushgrasp.yaml")], capture_output=True, text=True)
        check(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
        out = json.loads(r.stdout)
        rows = {x["scenario"]: x for x in out["results"]}
        for name in ("hold", "track", "gripper"):
            check(rows[name]["sim_s"] >= seconds - 1e-9, f"{name}: {rows[name]['sim_s']} simulated s")
        track = rows["track"]
        check(track["refused"] == 0, f"track: {track['refused']} commands refused: {track['first_refusal']}")
        check(track["commands"] >= 5, f"track: {track['commands']} commands")
        check(track["max_measured_excess_rad"] <= 0.002 + 1e-9,
              f"track: the measured posture {track['max_measured_excess_rad']} rad past a limit")
        # the solver did leave a limit (what made the bench hang): the end stops caught it
        check(track["end_stops"] > 0 and track["max_limit_excess_rad"] > 0.002,
              f"track: end stops {track['end_stops']}, excess {track['max_limit_excess_rad']}")
        print(f"sim bench with 10 solver iterations: ok (track: {track['commands']} commands, "
              f"{track['end_stops']} end stops, solver excess {track['max_limit_excess_rad']:.3f} rad)")
    finally:
        shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
