"""`roche dem --resume` end to end on a tiny pile (tests/dem/CMakeLists.txt).

A run stopped at its orbit limit and resumed, a run killed after a checkpoint and resumed, and
a run in segments stopped by its wall-clock limit and resumed until complete write the same
dem-steps.csv (wall times aside) and the same distances as an uninterrupted run; the summary of
a resumed run says so and sums the wall time of its segments; resuming with another parameter
fails with one line naming it (exit 2) unless --force; a truncated or damaged checkpoint is
refused with one line naming it.

usage: check_dem_resume.py ROCHE WORKDIR
"""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

CASE = "cases/phobos-dem/phobos-dem.prm"


def tiny(work):
    # The pile is shared through DEM/Pile file (not part of the checkpoint's key).
    return ["--no-plots", "--set", "DEM/Particle count=80", "--set", "DEM/Orbits to hold=1",
            "--set", "DEM/Start distance (primary radii)=2.5",
            "--set", "DEM/End distance (primary radii)=2.3",
            "--set", "DEM/Step above switch (km)=100", "--set", "DEM/Step below switch (km)=100",
            "--set", "DEM/Pile file=" + os.path.join(work, "pile.txt")]


def run(roche, args, check=True):
    print("$ roche " + " ".join(args), flush=True)
    result = subprocess.run([roche] + args, capture_output=True, text=True, timeout=300)
    print(result.stdout[-2500:])
    print(result.stderr[-1500:], file=sys.stderr)
    if check and result.returncode != 0:
        sys.exit(f"FAIL: roche exited {result.returncode}")
    return result


def expect(condition, message):
    print(("ok:   " if condition else "FAIL: ") + message, flush=True)
    if not condition:
        sys.exit(1)


def rows(folder):
    with open(os.path.join(folder, "dem-steps.csv")) as f:
        return list(csv.DictReader(f))


def summary(folder):
    with open(os.path.join(folder, "dem-summary.json")) as f:
        return json.load(f)


def same_steps(a, b):
    """dem-steps.csv of two runs agree in every column but the wall time."""
    ra, rb = rows(a), rows(b)
    if len(ra) != len(rb):
        return False, f"{len(ra)} vs {len(rb)} rows"
    for i, (x, y) in enumerate(zip(ra, rb)):
        for k in x:
            if k != "wall_s" and x[k] != y[k]:
                return False, f"row {i + 1} column {k}: {x[k]} vs {y[k]}"
    return True, ""


def same_results(a, b):
    sa, sb = summary(a), summary(b)
    for k in ("d_first_loss_RM", "d_half_mass_RM", "t_first_loss_days", "first_loss_angles_deg",
              "stop_reason", "orbits"):
        if sa.get(k) != sb.get(k):
            return False, f"{k}: {sa.get(k)} vs {sb.get(k)}"
    return True, ""


def main():
    roche, work = sys.argv[1:3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    base = tiny(work)
    a, b, c = (os.path.join(work, n) for n in ("a", "b", "c"))

    run(roche, ["dem", "--output", a] + base + [CASE])
    n_orbits = len(rows(a))
    expect(n_orbits >= 4, f"uninterrupted run: {n_orbits} orbits")

    # Stopped at the orbit limit (a checkpoint is left), then resumed without the limit.
    run(roche, ["dem", "--output", b, "--set", "DEM/Maximum orbits=2"] + base + [CASE])
    expect(summary(b)["stop_reason"] == "maximum number of orbits", "stopped at the orbit limit")
    expect(os.path.exists(os.path.join(b, "dem-checkpoint.bin")), "checkpoint left at the stop")
    bad = run(roche, ["dem", "--resume", "--output", b,
                      "--set", "DEM/Gravity refresh interval (steps)=100"] + base + [CASE],
              check=False)
    lines = [line for line in bad.stderr.splitlines() if line.strip()]
    expect(bad.returncode == 2 and len(lines) == 1 and
           "--resume: DEM/Gravity refresh interval (steps) is 100 here but 200 in the checkpoint"
           in lines[0] and "dem-checkpoint.bin" in lines[0] and "--resume --force" in lines[0],
           "resuming with another gravity refresh fails with one line naming it: "
           f"{lines}")
    # --force overrides (on a copy: b is resumed properly below); a truncated or damaged
    # checkpoint is refused with one line naming it.
    forced = os.path.join(work, "b-forced")
    shutil.copytree(b, forced)
    result = run(roche, ["dem", "--resume", "--force", "--output", forced,
                         "--set", "DEM/Gravity refresh interval (steps)=100"] + base + [CASE])
    expect("note: --resume --force: DEM/Gravity refresh interval (steps)" in result.stdout,
           "--force proceeds, with a note")
    for size, what in ((100, "truncated"), (None, "damaged")):
        broken = os.path.join(work, "b-" + what)
        shutil.copytree(b, broken)
        path = os.path.join(broken, "dem-checkpoint.bin")
        if size:
            os.truncate(path, size)
        else:
            with open(path, "r+b") as f:
                f.seek(os.path.getsize(path) // 2)
                byte = f.read(1)
                f.seek(-1, 1)
                f.write(bytes([byte[0] ^ 0x20]))
        bad = run(roche, ["dem", "--resume", "--output", broken] + base + [CASE], check=False)
        lines = [line for line in bad.stderr.splitlines() if line.strip()]
        expect(bad.returncode == 2 and len(lines) == 1 and path in lines[0] and what in lines[0],
               f"a {what} checkpoint is refused with one line naming it: {lines}")
    run(roche, ["dem", "--resume", "--output", b] + base + [CASE])
    same, where = same_steps(a, b)
    expect(same, f"stopped + resumed: same dem-steps.csv as uninterrupted {where}")
    same, where = same_results(a, b)
    expect(same, f"stopped + resumed: same summary results {where}")
    s = summary(b)
    expect(s["resumed"] is True and s["complete"] is True, "summary: resumed and complete")
    segments = s["segments"]
    expect(len(segments) == 2 and segments[0]["orbits"] == 2 and
           segments[1]["orbits"] == n_orbits - 2, f"two segments of 2 and {n_orbits - 2} "
           f"orbits: {segments}")
    expect(abs(s["wall_s"] - sum(g["wall_s"] for g in segments)) < 1e-6 * (1 + s["wall_s"]),
           "wall_s is the sum over the segments")

    # Killed after a checkpoint (one per orbit here), then resumed: rows written after the
    # checkpoint are not duplicated.
    process = subprocess.Popen([roche, "dem", "--output", c,
                                "--set", "DEM/Checkpoint interval (min)=1e-6"] + base + [CASE],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    checkpoint = os.path.join(c, "dem-checkpoint.bin")
    steps = os.path.join(c, "dem-steps.csv")
    deadline = time.time() + 120
    while time.time() < deadline and process.poll() is None:
        if os.path.exists(checkpoint) and os.path.exists(steps):
            with open(steps) as f:
                if sum(1 for _ in f) - 1 >= 2:
                    break
        time.sleep(0.01)
    expect(process.poll() is None, "run still going when killed")
    process.send_signal(signal.SIGKILL)
    process.wait()
    killed_rows = len(rows(c))
    expect(not summary(c)["complete"], f"killed after {killed_rows} orbits, incomplete")
    # As if the killed run had written a row after its last checkpoint.
    with open(steps, "a") as f:
        f.write("99,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,0,0,0,1\n")
    run(roche, ["dem", "--resume", "--output", c] + base + [CASE])
    same, where = same_steps(a, c)
    expect(same, f"killed + resumed: same dem-steps.csv as uninterrupted {where}")
    same, where = same_results(a, c)
    expect(same, f"killed + resumed: same summary results {where}")
    expect(len(summary(c)["segments"]) == 2, "two segments")

    # In segments of at most 0.3 s of protocol wall time each (how the benchmark runs across
    # sessions): every segment stops at the wall-clock limit with a checkpoint and the next one
    # resumes it, until the run is complete.
    d = os.path.join(work, "d")
    limit = ["--set", "DEM/Wall-clock limit (h)=%g" % (0.3 / 3600)]
    run(roche, ["dem", "--output", d] + limit + base + [CASE])
    invocations = 1
    while summary(d)["stop_reason"] == "wall-clock limit" and invocations < 20:
        expect(os.path.exists(os.path.join(d, "dem-checkpoint.bin")), "checkpoint at the limit")
        run(roche, ["dem", "--resume", "--output", d] + limit + base + [CASE])
        invocations += 1
    s = summary(d)
    expect(s["complete"] and s["stop_reason"] == summary(a)["stop_reason"],
           f"complete after {invocations} invocations: {s['stop_reason']}")
    expect(invocations >= 2, "the limit stopped the first invocation")
    same, where = same_steps(a, d)
    expect(same, f"in segments: same dem-steps.csv as uninterrupted {where}")
    same, where = same_results(a, d)
    expect(same, f"in segments: same summary results {where}")
    segments = s["segments"]
    expect(len(segments) == invocations and sum(g["orbits"] for g in segments) == n_orbits,
           f"{invocations} segments, {n_orbits} orbits in all: {segments}")


if __name__ == "__main__":
    main()
