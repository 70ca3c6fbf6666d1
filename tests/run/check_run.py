"""End-to-end checks of `roche run`, `roche sweep` on small cases (the physics asserted against
closed forms; see tests/run/CMakeLists.txt for what each check means).

usage: check_run.py ROCHE CHECK WORKDIR
"""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

ELLIPSOID = "cases/phobos-ellipsoid/phobos-ellipsoid.prm"
COARSE = ["--set", "Mesh/Element size (km)=4", "--set", "Output/Plots=false"]


def run(roche, args, check=True):
    print("$ roche " + " ".join(args), flush=True)
    result = subprocess.run([roche] + args, capture_output=True, text=True)
    print(result.stdout[-3000:])
    print(result.stderr[-2000:], file=sys.stderr)
    if check and result.returncode != 0:
        sys.exit(f"FAIL: roche exited {result.returncode}")
    return result


def summary(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)


def expect(condition, message):
    print(("ok:   " if condition else "FAIL: ") + message)
    if not condition:
        sys.exit(1)


def cohesionless_ellipsoid(roche, work):
    # Cohesionless ellipsoid with associated flow: all points fail together, so the Holsapple
    # volume-averaged distance is exact (paper Sect. 2.2). On the default settings collapse is
    # the loss of equilibrium, located to 1e-3 R_M: the bracket's midpoint must lie within
    # 0.1 % of Holsapple even on this coarse mesh (measured +0.023 %).
    out = os.path.join(work, "c0")
    run(roche, ["run", "--output", out] + COARSE + [ELLIPSOID])
    s = summary(out)
    d_disrupt = s["d_disrupt_RM"]
    outer, inner = s["d_collapse_RM"]
    print(f"collapse bracket [{outer}, {inner}] R_M, Holsapple {d_disrupt} R_M")
    expect(outer - inner <= s["collapse_tolerance_RM"] + 1e-9, "bracket within the tolerance")
    mid = s["d_collapse_mid_RM"]
    expect(abs(mid - 0.5 * (outer + inner)) < 1e-12, "d_collapse_mid_RM is the bracket midpoint")
    expect(abs(mid - d_disrupt) / d_disrupt < 1e-3,
           f"collapse midpoint {mid} within 0.1 % of Holsapple {d_disrupt}")
    expect(s["d_bound_average_RM"] == d_disrupt, "the average bound is Holsapple's distance")
    expect(s["d_onset_RM"] >= outer, "onset precedes collapse")


def cohesion_ordering(roche, work):
    # With cohesion 0.4 and 40 kPa: onset precedes collapse, both distances decrease as cohesion
    # grows, and each run records Holsapple's d_disrupt of the same body beside them.
    results = {}
    for c in ("0.4", "40"):
        out = os.path.join(work, "c" + c)
        run(roche, ["run", "--output", out, "--set", f"Material/Cohesion (kPa)={c}",
                    "--set", "Orbit/End distance (primary radii)=1.2"] + COARSE + [ELLIPSOID])
        results[c] = summary(out)
    for c, s in results.items():
        expect(s["d_collapse_RM"] is not None, f"C = {c} kPa collapses above 1.2 R_M")
        expect(s["d_onset_RM"] is not None and s["d_onset_RM"] >= s["d_collapse_RM"][0],
               f"C = {c} kPa: d_onset {s['d_onset_RM']} >= d_collapse {s['d_collapse_RM'][0]}")
        expect(isinstance(s["d_disrupt_RM"], float), f"C = {c} kPa: Holsapple recorded")
    weak, strong = results["0.4"], results["40"]
    expect(strong["d_onset_RM"] < weak["d_onset_RM"], "onset moves inward with cohesion")
    expect(strong["d_collapse_RM"][0] < weak["d_collapse_RM"][0],
           "collapse moves inward with cohesion")
    expect(strong["d_disrupt_RM"] < weak["d_disrupt_RM"], "Holsapple moves inward too")


def two_mesh_error_estimate(roche, work):
    # Accuracy/Error estimate = two-mesh: the coarse companion run (sqrt(2) coarser) is in
    # error-estimate/, and each error is half the bracket + |d_fine - d_coarse| / (r^p - 1)
    # with p = 2 for collapse and 1 for yield (app/summaries/error_estimate.h).
    out = os.path.join(work, "two-mesh")
    run(roche, ["run", "--output", out, "--set", "Mesh/Element size (km)=4",
                "--set", "Output/Plots=false", "--set", "Solver/Element degree=1",
                "--set", "Accuracy/Error estimate=two-mesh", ELLIPSOID])
    fine = summary(out)
    coarse = summary(os.path.join(out, "error-estimate"))
    r = 2 ** 0.5
    expect(abs(coarse["mesh"]["element_size_km"] - r * fine["mesh"]["element_size_km"]) < 1e-6,
           "the coarse run's mesh is sqrt(2) coarser")
    expect(fine["error_estimate"]["method"] == "two-mesh", "method two-mesh")

    def mid(b):
        return 0.5 * (b[0] + b[1])

    collapse = abs(mid(fine["d_collapse_RM"]) - mid(coarse["d_collapse_RM"])) / (r ** 2 - 1)
    half = 0.5 * abs(fine["d_collapse_RM"][0] - fine["d_collapse_RM"][1])
    expect(abs(fine["d_collapse_error_RM"] - (half + collapse)) < 1e-9,
           f"d_collapse_error_RM {fine['d_collapse_error_RM']} = {half} + {collapse}")
    yield_half = 0.5 * abs(fine["d_yield_bracket_RM"][0] - fine["d_yield_bracket_RM"][1])
    yield_diff = abs(fine["d_yield_RM"] - coarse["d_yield_RM"]) / (r - 1)
    expect(abs(fine["d_yield_error_RM"] - (yield_half + yield_diff)) < 1e-9,
           f"d_yield_error_RM {fine['d_yield_error_RM']} = {yield_half} + {yield_diff}")
    expect(fine["d_collapse_error_RM"] < 0.01 * mid(fine["d_collapse_RM"]),
           "the collapse error estimate is below 1 % (P1, 4 km)")


def same_steps(path_a, path_b):
    """Two steps.csv are identical but for the wall time: the run is deterministic. Returns
    (True, "") or (False, where they first differ) so a failure says which row and column
    diverged."""
    with open(path_a) as f:
        a = list(csv.DictReader(f))
    with open(path_b) as f:
        b = list(csv.DictReader(f))
    for row, (ra, rb) in enumerate(zip(a, b)):
        for k in ra:
            if not k.endswith("_s") and ra[k] != rb.get(k):  # times differ
                return False, f"row {row} ({ra['phase']}, d = {ra['d_RM']}) column {k}: " \
                              f"{ra[k]} vs {rb.get(k)}"
    if len(a) != len(b):
        return False, f"{len(a)} vs {len(b)} rows"
    return True, ""


def mesh_and_dofs(folder):
    s = summary(folder)
    return f"{s['mesh']['n_cells']} cells, {s['mesh']['n_dofs']} DOFs"


def determinism_and_resume(roche, work):
    # The same case twice gives identical steps.csv (wall time aside); a run killed mid-way and
    # continued with --resume gives the same summary distances.
    args = COARSE + ["--set", "Orbit/End distance (primary radii)=1.95", ELLIPSOID]
    a, b, c = (os.path.join(work, n) for n in ("a", "b", "c"))
    for folder in (a, b, c):
        shutil.rmtree(folder, ignore_errors=True)
    run(roche, ["run", "--output", a] + args)
    # b and c start from a's cached mesh. gmsh 4.8 itself is not reproducible from process to
    # process in rare runs (the 4 km DEEVE: 587 instead of 600 tetrahedra, about 1 run in 20 on
    # a loaded machine; docs/mesh.md), and this test is about the solver and the resume.
    for folder in (b, c):
        shutil.copytree(os.path.join(a, "mesh-cache"), os.path.join(folder, "mesh-cache"))
    run(roche, ["run", "--output", b] + args)
    same, where = same_steps(os.path.join(a, "steps.csv"), os.path.join(b, "steps.csv"))
    expect(same, "identical steps.csv (but for the *_s times); first "
           f"difference: {where}; run a: {mesh_and_dofs(a)}, run b: {mesh_and_dofs(b)}")
    process = subprocess.Popen([roche, "run", "--output", c] + args,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    checkpoint = os.path.join(c, "checkpoint-stepper.bin")
    deadline = time.time() + 600
    # Kill it once it has committed at least ten inward steps.
    while time.time() < deadline and process.poll() is None:
        if os.path.exists(os.path.join(c, "steps.csv")):
            with open(os.path.join(c, "steps.csv")) as f:
                steps = sum(1 for line in f if ",step,1,1," in line)
            if steps >= 10 and os.path.exists(checkpoint):
                break
        time.sleep(0.2)
    expect(process.poll() is None, "run still going when killed")
    process.send_signal(signal.SIGKILL)
    process.wait()
    expect(not os.path.exists(os.path.join(c, "summary.json")), "killed before the summary")
    run(roche, ["run", "--resume", "--output", c] + args)
    full, resumed = summary(a), summary(c)
    # Within the collapse tolerance (the runs are reproducible to round-off, not bit for bit).
    tol = full["collapse_tolerance_RM"] * 1.01
    expect(abs(full["d_onset_RM"] - resumed["d_onset_RM"]) <= tol,
           f"d_onset: {full['d_onset_RM']} vs {resumed['d_onset_RM']} after resume")
    for f, r in zip(full["d_collapse_RM"], resumed["d_collapse_RM"]):
        expect(abs(f - r) <= tol, f"d_collapse: {f} vs {r} after resume")


def sweep_with_impossible_case(roche, work):
    # A sweep whose second variant is impossible (negative cohesion) completes the others and
    # reports the failure in table.csv.
    sweep = os.path.join(work, "sweep.prm")
    os.makedirs(work, exist_ok=True)
    with open(sweep, "w") as f:
        f.write(f"""subsection Sweep
  set Case file = {os.path.abspath(ELLIPSOID)}
  set Command = run
  set Parameter 1 = Material/Cohesion (kPa)
  set Values 1 = 40; -5; 400
  set Fixed = Mesh/Element size (km)=5; Output/Plots=false; Orbit/End distance (primary radii)=2.3
end
""")
    out = os.path.join(work, "out")
    run(roche, ["sweep", "-j", "2", "--output", out, sweep])
    with open(os.path.join(out, "table.csv")) as f:
        rows = list(csv.DictReader(f))
    expect(len(rows) == 3, "three rows")
    expect([r["status"] for r in rows] == ["ok", "failed", "ok"], "the impossible one failed")
    expect("Cohesion" in rows[1]["error"], f"its error names the parameter: {rows[1]['error']}")
    expect(rows[0]["d_strip_RM"] != "" and rows[2]["d_strip_RM"] != "", "others have results")


def resume_integrity(roche, work):
    # Every file of a checkpoint set carries the key of the run's inputs, a checksum and the
    # run's id (docs/run.md, "Checkpoints and --resume"). --resume with a changed case stops
    # with exit 2 and one line naming the first parameter that differs, --force overrides it; a
    # truncated or damaged file, or files of two runs, are refused with one line naming the
    # file; an unchanged resume of a complete run gives the same steps.csv and results.
    settings = COARSE + ["--set", "Orbit/End distance (primary radii)=2.4"]
    args = settings + [ELLIPSOID]
    a, b = os.path.join(work, "a"), os.path.join(work, "b")
    run(roche, ["run", "--output", a] + args)
    shutil.copytree(os.path.join(a, "mesh-cache"), os.path.join(b, "mesh-cache"))
    run(roche, ["run", "--output", b] + args)
    stepper, load_path = "checkpoint-stepper.bin", "checkpoint-load-path.bin"
    for f in (stepper, load_path):
        expect(os.path.exists(os.path.join(a, f)), f"{f} written")
    copies = [0]

    def resume(extra, edit=None):
        copies[0] += 1
        folder = os.path.join(work, f"resume-{copies[0]}")
        shutil.copytree(a, folder)
        if edit:
            edit(folder)
        result = run(roche, ["run", "--resume", "--output", folder] + settings + extra + [ELLIPSOID],
                     check=False)
        lines = [line for line in result.stderr.splitlines() if line.strip()]
        return folder, result, lines

    def refused(result, lines, *parts):
        return result.returncode == 2 and len(lines) == 1 and all(p in lines[0] for p in parts)

    _, r, lines = resume(["--set", "Material/Cohesion (kPa)=40"])
    expect(refused(r, lines, "--resume: Material/Cohesion (kPa) is 40 here but 0 in the "
                             "checkpoint", stepper, "--resume --force"),
           f"changed cohesion refused with one line naming it: {lines}")
    _, r, lines = resume(["--set", "Mesh/Element size (km)=5"])
    expect(refused(r, lines, "Mesh/Element size (km) is 5 here but 4 in the checkpoint"),
           f"changed mesh refused with one line naming it: {lines}")
    folder, r, lines = resume(["--force", "--set", "Material/Cohesion (kPa)=40"])
    expect(r.returncode == 0 and "note: --resume --force: Material/Cohesion (kPa)" in r.stdout,
           "--force proceeds, with a note")
    folder, r, lines = resume([])
    expect(r.returncode == 0, "unchanged resume of the complete run proceeds")
    same, where = same_steps(os.path.join(a, "steps.csv"), os.path.join(folder, "steps.csv"))
    expect(same, f"and gives the same steps.csv {where}")
    for k in ("d_onset_RM", "d_collapse_RM", "n_attempts", "plastic_volume_fraction_after_ramp"):
        expect(summary(a)[k] == summary(folder)[k], f"and the same {k}")

    def truncate(name, size):
        return lambda folder: os.truncate(os.path.join(folder, name), size)

    def flip(name):
        def edit(folder):
            with open(os.path.join(folder, name), "r+b") as f:
                f.seek(os.path.getsize(os.path.join(folder, name)) // 2)
                byte = f.read(1)
                f.seek(-1, 1)
                f.write(bytes([byte[0] ^ 0x20]))
        return edit

    for name, edit, what in ((stepper, truncate(stepper, 100), "truncated"),
                             (load_path, truncate(load_path, 1000), "truncated"),
                             (load_path, flip(load_path), "damaged")):
        _, r, lines = resume([], edit)
        expect(refused(r, lines, name, what), f"{what} {name} refused naming it: {lines}")

    _, r, lines = resume([], lambda folder: shutil.copy(os.path.join(b, load_path),
                                                        os.path.join(folder, load_path)))
    expect(refused(r, lines, load_path, "belongs to another run"),
           f"the load-path file of another run refused: {lines}")


def main():
    roche, check, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    {"cohesionless_ellipsoid": cohesionless_ellipsoid, "cohesion_ordering": cohesion_ordering,
     "determinism_and_resume": determinism_and_resume, "resume_integrity": resume_integrity,
     "sweep_with_impossible_case": sweep_with_impossible_case,
     "two_mesh_error_estimate": two_mesh_error_estimate}[check](roche, work)


if __name__ == "__main__":
    main()
