#!/usr/bin/env python3
"""Benchmark: the paper's low-resolution Phobos (~5500 particles, real shape, cohesionless)
through the full DEM protocol (`roche dem cases/phobos-dem/phobos-dem.prm`).

Reports d_first_loss_RM, d_half_mass_RM and the wall time. With --hours H the run stops after
H hours of wall time (DEM/Wall-clock limit) and the full-protocol wall time is estimated from the
measured cost per simulated second and the simulated time the protocol needs from the start
distance down to the paper's disruption distance (2.09 R_M), with `--events` hold periods of ten
orbits each.

The estimate is given twice: from the wall time of the partial run (what it cost on the
machine as it was, other jobs included) and from the thread CPU time of its time steps
(dem-summary.json's step_profile: what it costs on an otherwise idle machine with the same
number of threads, when the threads are not descheduled).

Long runs go in segments: with --hours H each invocation stops after H hours, leaving
dem-checkpoint.bin in --output, and `--resume` continues from it (bit for bit as one
uninterrupted run); the wall time reported is summed over the segments.

usage: phobos_dem.py [--roche build/bin/roche] [--output DIR] [--hours H] [--threads N]
                     [--pile-file FILE] [--passive] [--resume] [--plots]
  --pile-file: DEM/Pile file (read the pile from FILE if it was built from the same inputs,
               else build it and write it there): repeated partial runs skip the ~4 min build.
  --passive:   OMP_WAIT_POLICY=passive, for a machine busy with other jobs (2 threads spinning
               there are slower than 1 thread; on an idle machine spinning is faster).
  --resume:    continue the run in --output from its checkpoint (same case and settings but
               --hours and --threads); without a checkpoint there the run starts afresh, and
               a run that has reached its end is only reported.
  --plots:     let roche dem draw its pictures at the end (default: data files only).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

RM_KM = 3389.5
GM = 4.282837e13


def period_s(d_rm):
    d = d_rm * RM_KM * 1e3
    return 2 * math.pi * math.sqrt(d ** 3 / GM)


def protocol_time(d0, d_end, switch, step_above_km, step_below_km, events, hold):
    """Simulated time [s] of the protocol from d0 to d_end with `events` holds of `hold` orbits."""
    t, d, n = 0.0, d0, 0
    while d >= d_end:
        t += period_s(d)
        n += 1
        d -= (step_above_km if d > switch + 1e-9 else step_below_km) / RM_KM
    # Holds happen near the end (shedding), at roughly the disruption distance's period.
    t += events * hold * period_s(d_end)
    return t, n + events * hold


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--roche", default=os.path.join(root, "build", "bin", "roche"))
    ap.add_argument("--case", default=os.path.join(root, "cases", "phobos-dem", "phobos-dem.prm"))
    ap.add_argument("--output", default=os.path.join(root, "results", "bench-dem-phobos"))
    ap.add_argument("--hours", type=float, default=0.0, help="wall-clock limit (0: none)")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--events", type=int, default=10,
                    help="hold periods assumed for the estimate (paper: several shedding events)")
    ap.add_argument("--disruption", type=float, default=2.09,
                    help="disruption distance assumed for the estimate [R_M] (paper: 2.09)")
    ap.add_argument("--pile-file", default="",
                    help="DEM/Pile file: reuse the rubble pile built by an earlier run")
    ap.add_argument("--passive", action="store_true",
                    help="OMP_WAIT_POLICY=passive: for a machine shared with other jobs")
    ap.add_argument("--plots", action="store_true",
                    help="let roche dem draw its pictures when the run ends (mass loss, debris, "
                    "snapshots; a few seconds after the timed part)")
    ap.add_argument("--resume", action="store_true",
                    help="continue from dem-checkpoint.bin in --output if there is one")
    args = ap.parse_args()

    cmd = [args.roche, "dem", args.case, "--output", args.output]
    if not args.plots:
        cmd.append("--no-plots")
    checkpoint = os.path.join(args.output, "dem-checkpoint.bin")
    summary_file = os.path.join(args.output, "dem-summary.json")
    finished = False
    if args.resume:
        # A run that reached a final stop is reported, not resumed again from its last
        # checkpoint (which would recompute its last orbits).
        if os.path.exists(summary_file):
            with open(summary_file) as f:
                previous = json.load(f)
            finished = previous.get("complete") and previous.get("stop_reason") not in (
                "wall-clock limit", "maximum number of orbits")
        if finished:
            print("the run in %s is complete (stop: %s): reporting it" %
                  (args.output, previous.get("stop_reason")))
        elif os.path.exists(checkpoint):
            cmd.append("--resume")
        else:
            print("no checkpoint in %s: starting afresh" % args.output)
    if args.hours > 0:
        cmd += ["--set", "DEM/Wall-clock limit (h)=%g" % args.hours]
    if args.threads > 0:
        cmd += ["--set", "DEM/Threads=%d" % args.threads]
    if args.pile_file:
        cmd += ["--set", "DEM/Pile file=%s" % os.path.abspath(args.pile_file)]
    if not finished:
        print(" ".join(cmd), flush=True)
    t0 = time.time()
    load0 = os.getloadavg()[0]
    # --passive: threads that wait at the end of a parallel loop sleep instead of spinning. On
    # a machine busy with other jobs a spinning thread takes the core its descheduled partner
    # needs (measured at load 3: 2 threads 4.9-8.3 ms per step spinning, 1.2-1.4 ms passive, 1
    # thread 1.4-1.8 ms); on an idle machine sleeping costs most of the gain (2 threads 0.65 ms
    # spinning, 1.2 ms passive, 1 thread 1.2 ms). An OMP_WAIT_POLICY in the environment wins.
    env = dict(os.environ)
    if args.passive:
        env.setdefault("OMP_WAIT_POLICY", "passive")
    print("OMP_WAIT_POLICY=%s, load average %.1f" % (env.get("OMP_WAIT_POLICY", "(default)"),
                                                      os.getloadavg()[0]), flush=True)
    rc = 0 if finished else subprocess.call(cmd, env=env)
    wall = time.time() - t0
    load1 = os.getloadavg()[0]
    if rc != 0:
        print("roche dem failed with exit code %d" % rc)
        return rc

    with open(summary_file) as f:
        summary = json.load(f)
    with open(os.path.join(args.output, "dem-steps.csv")) as f:
        rows = list(csv.DictReader(f))
    inputs = summary["inputs"]
    build_s = summary["rubble_pile"]["build_s"]
    print("\nbenchmark: Phobos DEM, %d particles, %d threads" %
          (summary["n_particles"], summary["threads"]))
    print("  d_first_loss_RM = %s" % summary["d_first_loss_RM"])
    print("  d_half_mass_RM  = %s" % summary["d_half_mass_RM"])
    # roche's own account, summed over the invocations (each up to its last checkpoint).
    segments = summary.get("segments") or [{"wall_s": summary["wall_s"], "orbits": len(rows)}]
    print("  wall time       = %.0f s in %d segment(s) (rubble-pile build %.0f s; this call %.0f s "
          "with start-up), stop: %s" % (summary["wall_s"], len(segments), build_s, wall,
                                         summary.get("stop_reason")))
    if len(segments) > 1:
        print("  segments: " + ", ".join("%.0f s / %d orbits" % (g["wall_s"], g["orbits"])
                                         for g in segments))
    partial = summary.get("stop_reason") in ("wall-clock limit", "maximum number of orbits")
    if partial:
        print("  continue with the same command and --resume (checkpoint %s)" % checkpoint)
    else:
        print("  the protocol ran to its end: these are measured figures, no estimate needed")
    if rows:
        sim_t = float(rows[-1]["time_s"])
        run_wall = float(rows[-1]["wall_s"])
        per_sim_s = run_wall / sim_t
        need_t, need_orbits = protocol_time(inputs["start_distance_RM"], args.disruption,
                                            inputs["switch_distance_RM"],
                                            inputs["step_above_switch_km"],
                                            inputs["step_below_switch_km"], args.events,
                                            inputs["orbits_to_hold"])
        print("  measured: %d orbits, %.2f simulated days in %.0f s -> %.3f s wall per simulated "
              "second" % (len(rows), sim_t / 86400, run_wall, per_sim_s))
        if not partial:
            return 0
        print("  estimate for the full protocol to %.2f R_M (%d orbits incl. %d holds of %d): "
              "%.1f h + build (from wall time; load average %.1f at the start, %.1f at the end)"
              % (args.disruption, need_orbits, args.events, inputs["orbits_to_hold"],
                 need_t * per_sim_s / 3600, load0, load1))
        prof = summary.get("step_profile")
        if prof and prof.get("steps"):
            cpu_per_step = prof["total_s"] / prof["steps"]
            dt = summary["rubble_pile"]["time_step_s"]
            need_steps = need_t / dt
            print("  thread CPU time per step %.3f ms (%.3f us per particle and step, %d "
                  "threads): full protocol %.3g steps -> %.1f h + build if the threads are not "
                  "descheduled" % (1e3 * cpu_per_step,
                                   1e6 * cpu_per_step / summary["n_particles"],
                                   summary["threads"], need_steps,
                                   need_steps * cpu_per_step / 3600))
    return 0


if __name__ == "__main__":
    sys.exit(main())
