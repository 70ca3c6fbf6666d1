"""The same mesh for the same input, however many roche processes start at the same time (issue
18, defect 5; docs/mesh.md#reproducibility): ROUNDS rounds of three concurrent `roche mesh` of
the flat pebble of the hard cases at 4 km (five attempts, the first four rejected), into folders
whose names differ in length, one with 2 OpenMP and deal.II threads, while a fourth process
keeps starting `roche --version`. Every mesh.msh must be byte-identical to the first.

What it guards against: libfltk, loaded with gmsh, reads and rewrites
/etc/fltk/fltk.org/fltk.prefs in its static initialisers when it may (as root); a roche that
started while another rewrote it read part of the file, its heap then differed, and gmsh (which
orders some sets by address) made another mesh: 7 to 12 of 45 concurrent meshings differed
before the mesh worker meshed on a thread of its own (a fresh malloc arena).

usage: check_mesh_reproducible.py ROCHE WORKDIR [ROUNDS]
"""
import json
import os
import shutil
import subprocess
import sys
import threading

PEBBLE = "tests/hard_cases/data/pebble.obj"
ELLIPSOID = "cases/phobos-ellipsoid/phobos-ellipsoid.prm"


def main():
    roche, work = sys.argv[1:3]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 4
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    args = ["--set", "Mesh/Element size (km)=4", "--set", "Output/Plots=false",
            "--set", "Body/Shape=file", "--set", f"Body/Shape file={os.path.abspath(PEBBLE)}",
            ELLIPSOID]
    stop = threading.Event()

    def disturb():
        # Start-ups of other roche processes during the meshings (each loads libfltk).
        while not stop.is_set():
            subprocess.run([roche, "--version"], stdout=subprocess.DEVNULL)

    disturber = threading.Thread(target=disturb)
    disturber.start()
    meshes, failed = [], False
    try:
        for r in range(rounds):
            folders = [os.path.join(work, f"{r}-{n}") for n in ("a", "b" * 23, "c-threads")]
            processes = []
            for folder in folders:
                env = dict(os.environ)
                if folder.endswith("threads"):
                    env.update(OMP_NUM_THREADS="2", DEAL_II_NUM_THREADS="2")
                processes.append(subprocess.Popen([roche, "mesh", "--output", folder] + args,
                                                  env=env, stdout=subprocess.DEVNULL,
                                                  stderr=subprocess.PIPE, text=True))
            for folder, p in zip(folders, processes):
                _, err = p.communicate(timeout=600)
                if p.returncode != 0:
                    print(f"FAIL: roche mesh into {folder} exited {p.returncode}: {err}")
                    failed = True
                    continue
                with open(os.path.join(folder, "mesh.msh"), "rb") as f:
                    meshes.append((folder, f.read()))
                with open(os.path.join(folder, "mesh-report.json")) as f:
                    report = json.load(f)
                print(f"{os.path.basename(folder)}: {report['n_cells']} tetrahedra, "
                      f"{report['n_vertices']} vertices, volume {report['straight_volume_km3']} "
                      f"km^3, attempts {len(report['notes']) + 1}")
    finally:
        stop.set()
        disturber.join()
    if failed:
        sys.exit(1)
    differing = [folder for folder, mesh in meshes[1:] if mesh != meshes[0][1]]
    for folder in differing:
        print(f"FAIL: {folder}/mesh.msh differs from {meshes[0][0]}/mesh.msh")
    print(("ok:   " if not differing else "FAIL: ") +
          f"{len(meshes) - len(differing)} of {len(meshes)} meshes byte-identical")
    sys.exit(1 if differing else 0)


if __name__ == "__main__":
    main()
