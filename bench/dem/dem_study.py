#!/usr/bin/python3
"""The DEM part of the speed-against-error study (issue 9): the stripping distance
d_first_loss of the cohesionless Phobos rubble pile (real shape) against the particle count and
against the self-gravity refresh interval, with the cost of each run.

usage: dem_study.py --roche PATH --work DIR --out DIR [--quick] [--force] [--jobs N]

  --roche  the roche executable (`roche dem` runs every configuration)
  --work   run folders, rubble piles (<work>/piles, shared by the configurations that differ only
           after construction) and one JSON per configuration (<work>/<key>.json; a cached
           configuration is not run again unless --force)
  --out    writes <out>/dem.md (a markdown section) and its pictures <out>/dem-*.png, also as
           <out>/images/performance/dem-*.png, the path dem.md links (relative to docs/)
  --quick  small piles and fewer configurations (about 2 minutes on 2 cores): checks the
           script; the numbers say little
  --jobs   configurations run at once, one thread each (default 2: one per core of the
           machine this was written on; one thread per run keeps the runs independent of each
           other's synchronisation)

Each run is the paper's protocol shortened for a study: it starts near the stripping distance
instead of at 2.76 R_M, shrinks the orbit by 0.01 R_M per orbit instead of one Phobos diameter
(0.0073 R_M) or radius, holds one quiet orbit instead of ten after an event, and stops at the
first orbit whose largest clump lost a particle. d_first_loss is therefore resolved to 0.01 R_M.
"""
import argparse
import json
import os
import subprocess
import sys
import time

sys.dont_write_bytecode = True  # keep bench/study free of __pycache__
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "study"))
from common import last_line, load_average  # noqa: E402  (shared with the FE study)

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
CASE = os.path.join(REPO, "cases", "phobos-dem", "phobos-dem.prm")
RM_KM = 3389.5

# The default of DEM/Gravity refresh interval (steps) (dem/dem_parameters.cc; keep equal).
DEFAULT_REFRESH = 200

FULL = {
    "start_RM": 2.34,
    "step_RM": 0.01,
    "counts": [250, 500, 1000, 2000],
    "seeds": [1, 2, 3],           # at the smallest count: the scatter between piles
    "refresh_count": 250,
    "refresh": [1, 10, 50, 100, 300, 500],  # and the default
}
QUICK = {
    "start_RM": 2.30,
    "step_RM": 0.02,
    "counts": [100, 200],
    "seeds": [1, 2],
    "refresh_count": 100,
    "refresh": [1, 50],
}


def config_list(plan):
    """(key, settings) of every configuration of the plan, without duplicates."""
    configs = {}

    def add(count, seed, refresh):
        key = f"phobos-n{count}-seed{seed}-refresh{refresh}"
        configs[key] = {"count": count, "seed": seed, "refresh": refresh}

    for count in plan["counts"]:
        add(count, 1, DEFAULT_REFRESH)
    for seed in plan["seeds"]:
        add(plan["counts"][0], seed, DEFAULT_REFRESH)
    for refresh in plan["refresh"] + [DEFAULT_REFRESH]:
        add(plan["refresh_count"], 1, refresh)
    return configs


def pile_path(work, c):
    return os.path.join(work, "piles", f"phobos-n{c['count']}-seed{c['seed']}.txt")


def command(args, plan, key, c):
    step_km = plan["step_RM"] * RM_KM
    settings = {
        "DEM/Particle count": c["count"],
        "DEM/Seed": c["seed"],
        "DEM/Gravity refresh interval (steps)": c["refresh"],
        "DEM/Start distance (primary radii)": plan["start_RM"],
        "DEM/End distance (primary radii)": 1.8,
        "DEM/Step above switch (km)": f"{step_km:.4f}",
        "DEM/Step below switch (km)": f"{step_km:.4f}",
        "DEM/Orbits to hold": 1,
        "DEM/Stop at first loss": "true",
        "DEM/Maximum orbits": 80,
        "DEM/Threads": 1,
        "DEM/Pile file": pile_path(args.work, c),
    }
    cmd = [args.roche, "dem", CASE, "--output", os.path.join(args.work, key), "--no-plots"]
    for name, value in settings.items():
        cmd += ["--set", f"{name}={value}"]
    return cmd


class Running:
    def __init__(self, key, c, process, log):
        self.key, self.c, self.process, self.log = key, c, process, log
        self.start = time.monotonic()
        self.load_start = load_average()


def finish(args, run, status, rusage):
    """Collect a finished configuration into its JSON (returns the result)."""
    wall = time.monotonic() - run.start
    run.log.close()
    folder = os.path.join(args.work, run.key)
    result = {"key": run.key, **run.c, "wall_s": wall,
              "cpu_s": rusage.ru_utime + rusage.ru_stime,
              "load_start": run.load_start, "load_end": load_average(),
              "measured_at": time.strftime("%Y-%m-%d %H:%M:%S")}
    code = os.waitstatus_to_exitcode(status)
    try:
        with open(os.path.join(folder, "dem-summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError):
        s = None
    if code != 0 or s is None or not s.get("complete"):
        result["status"] = "failed"
        result["error"] = f"exit {code}: " + last_line(os.path.join(folder, "run.log"))
    else:
        prof = s.get("step_profile", {})
        steps = prof.get("steps", 0)
        n = s["n_particles"]
        result.update({
            "status": "ok",
            "n_particles": n,
            "d_first_loss_RM": s.get("d_first_loss_RM"),
            "d_strip_deeve_RM": s.get("d_strip_deeve_RM"),
            "first_loss_angles_deg": s.get("first_loss_angles_deg"),
            "orbits": s.get("orbits"),
            "stop_reason": s.get("stop_reason"),
            "pile_loaded": s["rubble_pile"].get("loaded_from_file", False),
            "build_s": 0.0 if s["rubble_pile"].get("loaded_from_file") else
            s["rubble_pile"]["build_s"],
            "protocol_wall_s": s.get("protocol_wall_s"),
            "time_step_s": s["rubble_pile"]["time_step_s"],
            "steps": steps,
            "profile": prof,
            # Thread CPU time of the steps per particle and step: the cost that does not
            # depend on what else runs on the machine.
            "us_per_particle_step": 1e6 * prof.get("total_s", 0) / (steps * n) if steps else None,
            "gravity_share": (prof.get("gravity_build_s", 0) + prof.get("gravity_walk_s", 0)) /
            prof["total_s"] if prof.get("total_s") else None,
        })
    with open(os.path.join(args.work, run.key + ".json.tmp"), "w") as f:
        json.dump(result, f, indent=1)
    os.replace(os.path.join(args.work, run.key + ".json.tmp"),
               os.path.join(args.work, run.key + ".json"))
    return result


def run_all(args, plan, configs):
    """Run the configurations not cached, `jobs` at a time. A configuration whose pile another
    running configuration is still building waits for it (one build per pile)."""
    results, pending = {}, []
    for key, c in configs.items():
        path = os.path.join(args.work, key + ".json")
        if os.path.exists(path) and not args.force:
            with open(path) as f:
                results[key] = json.load(f)
            print(f"  {key}: cached", flush=True)
        else:
            pending.append(key)
    # The most expensive first (cost ~ count^4/3, times ~7 when gravity is evaluated every
    # step), so the longest run does not start last and finish alone.
    def cost(k):
        c = configs[k]
        return c["count"] ** (4 / 3) * (7 if c["refresh"] == 1 else 1)

    pending.sort(key=lambda k: (-cost(k), k))
    running = {}
    os.makedirs(os.path.join(args.work, "piles"), exist_ok=True)
    t0 = time.monotonic()
    while pending or running:
        busy_piles = {pile_path(args.work, r.c) for r in running.values()}
        for key in list(pending):
            if len(running) >= args.jobs:
                break
            c = configs[key]
            pile = pile_path(args.work, c)
            if pile in busy_piles and not os.path.exists(pile):
                continue
            folder = os.path.join(args.work, key)
            os.makedirs(folder, exist_ok=True)
            log = open(os.path.join(folder, "run.log"), "w")
            env = dict(os.environ, OMP_NUM_THREADS="1")
            process = subprocess.Popen(command(args, plan, key, c), stdout=log,
                                       stderr=subprocess.STDOUT, cwd=REPO, env=env)
            running[process.pid] = Running(key, c, process, log)
            busy_piles.add(pile)
            pending.remove(key)
            print(f"  {key}: started (load {load_average():.1f})", flush=True)
        pid, status, rusage = os.wait4(-1, 0)
        if pid not in running:
            continue
        run = running.pop(pid)
        run.process.returncode = os.waitstatus_to_exitcode(status)
        result = finish(args, run, status, rusage)
        results[run.key] = result
        what = (f"d_first_loss = {result.get('d_first_loss_RM')} R_M, {result.get('orbits')} "
                f"orbits" if result["status"] == "ok" else result.get("error"))
        print(f"  {run.key}: {what}; {result['wall_s']:.0f} s wall, {result['cpu_s']:.0f} s CPU "
              f"({time.monotonic() - t0:.0f} s since the start)", flush=True)
    return results


# --- the section -------------------------------------------------------------------------------

def fmt(v, f="{:.3f}"):
    return "—" if v is None else f.format(v)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out) + "\n"


def row(r, first, start):
    if r.get("status") != "ok":
        return [r["key"]] + ["failed: " + r.get("error", "?")] + [""] * (len(first) - 2)
    d = r["d_first_loss_RM"]
    note = ""
    if d is not None and d >= start - 1e-9:
        note = " (at the start distance: may lie above it)"
    lost = len(r.get("first_loss_angles_deg") or [])
    return [r["count"], r["n_particles"], r["seed"], r["refresh"],
            f"{r['refresh'] * r['time_step_s']:.0f}",
            fmt(d) + note if d is not None else "not reached", lost or "—", r["orbits"],
            fmt(r["us_per_particle_step"], "{:.3f}"),
            fmt(100 * r["gravity_share"] if r.get("gravity_share") is not None else None,
                "{:.0f} %"),
            f"{r['cpu_s']:.0f}", f"{r['wall_s']:.0f}"]


HEADER = ["target count", "particles", "seed", "gravity refresh (steps)", "field age (s)",
          "d_first_loss [R_M]",
          "particles in the first loss", "orbits", "µs per particle-step", "gravity share",
          "CPU s", "wall s"]


def spread(values):
    values = [v for v in values if v is not None]
    return (max(values) - min(values)) if len(values) > 1 else None


def write_section(args, plan, configs, results):
    ok = {k: r for k, r in results.items() if r.get("status") == "ok"}
    by_count = [ok.get(f"phobos-n{n}-seed1-refresh{DEFAULT_REFRESH}") for n in plan["counts"]]
    by_seed = [ok.get(f"phobos-n{plan['counts'][0]}-seed{s}-refresh{DEFAULT_REFRESH}")
               for s in plan["seeds"]]
    refreshes = sorted(set(plan["refresh"] + [DEFAULT_REFRESH]))
    by_refresh = [ok.get(f"phobos-n{plan['refresh_count']}-seed1-refresh{k}") for k in refreshes]
    step = plan["step_RM"]
    d_strip = next((r["d_strip_deeve_RM"] for r in ok.values() if r.get("d_strip_deeve_RM")),
                   None)

    md = []
    md.append("### DEM: stripping distance against resolution and gravity refresh\n\n")
    md.append(
        "`bench/dem/dem_study.py`: the cohesionless rubble pile of the real Phobos shape "
        "(`cases/phobos-dem/phobos-dem.prm`: gravel-like contact coefficients, quadrupole tree "
        "at opening angle 0.5), one thread per run. To keep the runs short each starts near the "
        f"stripping distance, at {plan['start_RM']:.2f} R_M instead of 2.76 R_M, shrinks the "
        f"orbit by {step:g} R_M ({step * RM_KM:.1f} km) per orbit instead of one Phobos diameter "
        "or radius, holds one quiet orbit instead of ten after an event, and stops at the first "
        "orbit whose largest clump lost a particle: d_first_loss is the distance of that orbit, "
        f"resolved to {step:g} R_M. Costs are the thread CPU time of the time steps per particle "
        "and step (independent of what else runs on the machine); wall times include building "
        "the pile (shared by the runs that differ only in the refresh interval, built once) and "
        f"the machine's other load.{' Quick mode: tiny piles; the numbers say little.' if args.quick else ''}\n")
    md.append("\n**Particle count** (gravity refresh every %d steps, the default):\n\n"
              % DEFAULT_REFRESH)
    start = plan["start_RM"]
    rows = [row(r, HEADER, start) for r in by_count if r] + \
           [row(r, HEADER, start) for r in by_seed[1:] if r]
    md.append(table(HEADER, rows))
    md.append("\n![d_first_loss against particle count](images/performance/dem-count.png)\n")
    md.append("\n**Gravity refresh interval** (%d particles):\n\n" % plan["refresh_count"])
    md.append(table(HEADER, [row(r, HEADER, start) for r in by_refresh if r]))
    md.append("\n![d_first_loss and cost against the gravity refresh interval]"
              "(images/performance/dem-refresh.png)\n")

    # Interpretation from the numbers (no claim the numbers do not carry).
    text = []
    dc = [(r["n_particles"], r["d_first_loss_RM"]) for r in by_count if r and
          r["d_first_loss_RM"] is not None]
    seed_spread = spread([r["d_first_loss_RM"] for r in by_seed if r])
    if len(dc) >= 2:
        text.append(
            f"From {dc[0][0]} to {dc[-1][0]} particles d_first_loss goes from {dc[0][1]:.3f} to "
            f"{dc[-1][1]:.3f} R_M (change {dc[-1][1] - dc[0][1]:+.3f} R_M)")
        if seed_spread is not None:
            text[-1] += (f"; three piles of {plan['counts'][0]} particles built from different "
                         f"seeds spread over {seed_spread:.3f} R_M" if len(by_seed) == 3 else
                         f"; piles of {plan['counts'][0]} particles from different seeds spread "
                         f"over {seed_spread:.3f} R_M")
            if abs(dc[-1][1] - dc[0][1]) <= seed_spread + step:
                text[-1] += (", so with one pile per count the trend with resolution is not "
                             "separated from the scatter between piles")
            else:
                text[-1] += (", so the change with resolution exceeds the scatter between piles "
                             "and the step")
        text[-1] += "."
    all_d = [r["d_first_loss_RM"] for r in by_count + by_seed if r and
             r["d_first_loss_RM"] is not None]
    if len(all_d) >= 2:
        text.append(f"Over all counts and seeds d_first_loss lies between {min(all_d):.3f} and "
                    f"{max(all_d):.3f} R_M.")
    if d_strip and all_d:
        side = ("farther out than" if min(all_d) > d_strip else
                "closer in than" if max(all_d) < d_strip else "on both sides of")
        text.append(f"Every run sheds {side} the rigid DEEVE's d_strip (paper Eq. 16), "
                    f"{d_strip:.3f} R_M.")
    dr = [(k, r["d_first_loss_RM"], r["us_per_particle_step"], k * r["time_step_s"])
          for k, r in zip(refreshes, by_refresh) if r and r["d_first_loss_RM"] is not None]
    low = [x for x in dr if x[0] <= DEFAULT_REFRESH]
    high = [x for x in dr if x[0] > DEFAULT_REFRESH]
    if len(low) >= 2:
        ds = [x[1] for x in low]
        moved = (f"leaves d_first_loss at {ds[0]:.3f} R_M in every run" if max(ds) == min(ds)
                 else f"moves d_first_loss by at most {max(ds) - min(ds):.3f} R_M")
        text.append(
            f"Refreshing self-gravity every {low[0][0]} to every {low[-1][0]} steps (a stored "
            f"field up to {low[-1][3]:.0f} s old) {moved} (the orbit step is {step:g} R_M) while "
            f"the cost per particle and step falls from {low[0][2]:.3f} to {low[-1][2]:.3f} µs: "
            "in the co-rotating frame the body is at rest and its field changes slowly.")
    if high and low:
        ref = low[0][1]
        shifts = ", ".join(f"{x[0]} steps ({x[3]:.0f} s): {x[1] - ref:+.3f} R_M" for x in high)
        text.append(f"Older fields shift the first loss against every-step gravity: {shifts}. "
                    "Across particle counts the shift sets in at a similar age in time "
                    "(~150-300 s) rather than at a similar number of steps (the time step "
                    "scales with the smallest radius): `docs/dem.md` has the same scan at 100 "
                    "to 1000 particles.")
    if dr:
        lost = [len(r.get("first_loss_angles_deg") or []) for r in by_refresh if r]
        if lost and max(lost) > 3 * max(1, min(lost)):
            text.append(
                f"What leaves first is not reproducible in detail: between {min(lost)} and "
                f"{max(lost)} particles are missing at the first check that finds any, in runs "
                "that differ only in the refresh interval; where the first loss happens is "
                "reproducible while the field is young.")
    if text:
        md.append("\n" + " ".join(text) + "\n")
    total_cpu = sum(r.get("cpu_s", 0) for r in results.values())
    md.append(f"\n{len(results)} runs, {total_cpu:.0f} s CPU in total.\n")

    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "dem.md"), "w") as f:
        f.write("".join(md))
    plots(args, plan, by_count, by_seed, refreshes, by_refresh, d_strip)


def plots(args, plan, by_count, by_seed, refreshes, by_refresh, d_strip):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not available: no pictures", file=sys.stderr)
        return

    def save(fig, name):
        paths = [os.path.join(args.out, name),
                 os.path.join(args.out, "images", "performance", name)]
        for path in paths:
            os.makedirs(os.path.dirname(path), exist_ok=True)
            for dpi in (100, 80, 60):
                fig.savefig(path, dpi=dpi)
                if os.path.getsize(path) <= 150 * 1024:
                    break
        plt.close(fig)

    step = plan["step_RM"]
    fig, ax = plt.subplots(figsize=(6, 3.6))
    pts = [(r["n_particles"], r["d_first_loss_RM"]) for r in by_count if r and
           r.get("d_first_loss_RM") is not None]
    if pts:
        # The loss happened between the orbit before (no loss) and this one.
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts],
                    yerr=[[0] * len(pts), [step] * len(pts)], marker="o", capsize=3,
                    label="seed 1 (bar up to the last orbit without loss)")
    seeds = [(r["n_particles"], r["d_first_loss_RM"], r["seed"]) for r in by_seed[1:] if r and
             r.get("d_first_loss_RM") is not None]
    if seeds:
        ax.plot([s[0] for s in seeds], [s[1] for s in seeds], "s", color="tab:orange",
                label="other seeds")
    if d_strip:
        ax.axhline(d_strip, color="black", linestyle="--", linewidth=1,
                   label=f"d_strip, rigid DEEVE ({d_strip:.3f})")
    ax.set_xscale("log")
    ax.set_xticks(plan["counts"])
    ax.set_xticklabels([str(c) for c in plan["counts"]], fontsize=8)
    ax.minorticks_off()
    ax.set_xlabel("particles in the body")
    ax.set_ylabel("d_first_loss [R_M]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, "dem-count.png")

    fig, ax = plt.subplots(figsize=(6, 3.6))
    pts = [(k, r["d_first_loss_RM"], r["us_per_particle_step"]) for k, r in
           zip(refreshes, by_refresh) if r and r.get("d_first_loss_RM") is not None]
    if pts:
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts],
                    yerr=[[0] * len(pts), [step] * len(pts)], marker="o", capsize=3,
                    color="tab:blue")
        ax2 = ax.twinx()
        ax2.plot([p[0] for p in pts], [p[2] for p in pts], "^--", color="tab:red")
        ax2.set_ylabel("µs per particle-step (CPU)", color="tab:red")
        ax2.set_ylim(bottom=0)
    ax.set_xscale("log")
    ax.set_xlabel("gravity refresh interval [steps]")
    ax.set_ylabel("d_first_loss [R_M]", color="tab:blue")
    ax.set_title(f"{plan['refresh_count']} particles (target)", fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, "dem-refresh.png")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--roche", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--force", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    args.roche = os.path.abspath(args.roche)
    if not os.access(args.roche, os.X_OK):
        print(f"dem_study.py: {args.roche} is not an executable", file=sys.stderr)
        return 2
    args.work = os.path.abspath(args.work)
    args.out = os.path.abspath(args.out)
    plan = QUICK if args.quick else FULL
    configs = config_list(plan)
    os.makedirs(args.work, exist_ok=True)
    t0 = time.monotonic()
    print(f"DEM study ({'quick' if args.quick else 'full'}): {len(configs)} configurations, "
          f"{args.jobs} at a time", flush=True)
    results = run_all(args, plan, configs)
    write_section(args, plan, configs, results)
    print(f"DEM study: wrote {os.path.join(args.out, 'dem.md')} in "
          f"{time.monotonic() - t0:.0f} s", flush=True)
    return 0 if all(r.get("status") == "ok" for r in results.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
