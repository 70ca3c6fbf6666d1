"""What every section of the speed-against-error study (bench/run-all) shares: the study context
(paths, mode, number of processes), running one configuration with its wall time and peak
memory, the per-configuration JSON cache, and small helpers for markdown tables and plots.

A configuration is one process (a `roche run`, or one bench program call). Its result is cached
as <work>/<section>/<key>.json the moment it finishes, so an interrupted study continues where
it stopped; a configuration that fails is cached too, with the last line it printed, and the
study goes on.
"""
import json
import os
import platform
import re
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class Context:
    """Paths and switches of one study run (filled in by bench/run-all)."""

    def __init__(self, roche, build, work, out, images, quick, force, np, only=None,
                 log=print):
        self.roche = roche            # the roche executable
        self.build = build            # its build tree (bench programs live under bench/)
        self.work = work              # cache and run folders
        self.out = out                # where the markdown sections are written
        self.images = images          # where the PNGs go
        self.images_link = os.path.relpath(images, out)  # as written in the markdown
        self.quick = quick            # tiny meshes: checks the scripts, not the numbers
        self.force = force            # redo cached configurations
        self.np = np                  # MPI processes per configuration
        self.only = only              # regex on "<section>/<key>": run only those (others
                                      # come from the cache or are left out)
        self.log = log
        self.counter = 0              # configurations handled so far (progress lines)
        self.total_wall = 0.0         # wall time of the configurations run now (not cached)

    def mpi_prefix(self, np=None):
        n = self.np if np is None else np
        if n <= 1:
            return []
        return ["mpirun", "--oversubscribe", "-np", str(n)]

    def sphere_program(self):
        return os.path.join(self.build, "bench", "solver", "bench_gravitating_sphere")


def mpi_environment():
    env = dict(os.environ)
    # The study may run as root in a container; Open MPI refuses that unless told.
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    # One thread per MPI process: the wall times then compare solvers, not thread counts.
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def _descendants(pid):
    """Process ids below `pid` (read from /proc; Linux)."""
    children = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                stat = f.read()
        except OSError:
            continue
        # The command name is in parentheses and may contain spaces: split after the last ')'.
        fields = stat[stat.rfind(")") + 2:].split()
        children.setdefault(int(fields[1]), []).append(int(entry))
    found, stack = [], [pid]
    while stack:
        p = stack.pop()
        for c in children.get(p, []):
            found.append(c)
            stack.append(c)
    return found


def _peak_rss_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def run_measured(command, log_path, env=None, timeout=None):
    """Run `command`, its output to `log_path`. Returns (exit code, wall seconds, peak MB).

    Peak memory: the sum over the process and all its descendants (the MPI ranks) of each
    one's peak resident set size (VmHWM, polled every 0.2 s), or the kernel's maximum resident
    set size of the process itself if that is larger (a process shorter than one poll).
    """
    start = time.monotonic()
    peaks = {}
    own_peak_kb = 0
    with open(log_path, "w") as log:
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                                   cwd=REPO)
        code = None
        while code is None:
            # wait4 gives this child's own resource usage (not the running maximum over every
            # child this script ever waited for, which RUSAGE_CHILDREN would).
            pid, status, usage = os.wait4(process.pid, os.WNOHANG)
            if pid == process.pid:
                code = os.waitstatus_to_exitcode(status)
                process.returncode = code
                own_peak_kb = usage.ru_maxrss
                break
            for p in [process.pid] + _descendants(process.pid):
                peaks[p] = max(peaks.get(p, 0), _peak_rss_kb(p))
            if timeout is not None and time.monotonic() - start > timeout:
                process.kill()
                process.wait()
                code = "timeout"
                break
            time.sleep(0.2)
    wall = time.monotonic() - start
    peak_mb = max(sum(peaks.values()), own_peak_kb) / 1024.0
    return code, wall, peak_mb


def last_line(path):
    try:
        with open(path, errors="replace") as f:
            lines = [line.strip() for line in f if line.strip()]
    except OSError:
        return "no log"
    # An error line is more useful than a trailing timing line.
    for line in reversed(lines[-40:]):
        if re.search(r"error|Error|ERROR|failed|abort", line):
            return line[:300]
    return lines[-1][:300] if lines else "no output"


def cached(ctx, section, key, compute, describe):
    """The result of configuration `key` of `section`: from the cache, else computed by
    compute(folder) -> dict (which may raise) and stored. Prints one progress line."""
    folder = os.path.join(ctx.work, section)
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, key + ".json")
    ctx.counter += 1
    if os.path.exists(path) and not ctx.force:
        with open(path) as f:
            result = json.load(f)
        ctx.log(f"[{ctx.counter:3d}] {section}/{key}: cached ({_status(result)})")
        return result
    if ctx.only and not re.search(ctx.only, f"{section}/{key}"):
        ctx.log(f"[{ctx.counter:3d}] {section}/{key}: not run (--only)")
        return {"status": "not run", "error": "not run (--only)", "key": key}
    ctx.log(f"[{ctx.counter:3d}] {section}/{key}: {describe} ...", end="")
    start = time.monotonic()
    load = load_average()
    try:
        result = compute(os.path.join(folder, key))
        result.setdefault("status", "ok")
    except Exception as error:  # a failed configuration is a result; the study goes on
        result = {"status": "failed", "error": str(error)}
    result.setdefault("key", key)
    elapsed = time.monotonic() - start
    ctx.total_wall += elapsed
    result["measured_at"] = time.strftime("%Y-%m-%d %H:%M:%S")
    # Other work on the machine inflates wall times: keep the load the run started under.
    result["load_average_at_start"] = load
    with open(path + ".tmp", "w") as f:
        json.dump(result, f, indent=1)
    os.replace(path + ".tmp", path)
    ctx.log(f" {elapsed:.1f} s ({_status(result)})")
    return result


def _status(result):
    if result.get("status") != "ok":
        return "FAILED: " + result.get("error", "?")
    parts = []
    for name, fmt in (("n_dofs", "{} DOFs"), ("wall_s", "{:.1f} s"), ("error", "error {:.2e}")):
        if result.get(name) is not None:
            parts.append(fmt.format(result[name]))
    return ", ".join(parts) if parts else "ok"


def roche_run(ctx, folder, case, settings, np=None, timeout=None):
    """`roche run` of `case` with `settings` ({"Section/Parameter": value}) into `folder`.
    Returns summary.json plus the measured wall time and peak memory; raises on failure."""
    os.makedirs(folder, exist_ok=True)
    command = ctx.mpi_prefix(np) + [ctx.roche, "run", "--output", folder]
    # No pictures and no fields: the study times the computation a user waits for.
    base = {"Output/Plots": "false", "Solver/Output format": "none"}
    base.update(settings)
    for name, value in base.items():
        command += ["--set", f"{name}={value}"]
    command.append(os.path.join(REPO, case))
    log = os.path.join(folder, "run.log")
    code, wall, peak = run_measured(command, log, env=mpi_environment(), timeout=timeout)
    if code != 0:
        raise RuntimeError(f"exit {code}: {last_line(log)}")
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    return {"wall_s": wall, "peak_memory_mb": peak, "summary": summary,
            "n_dofs": summary["mesh"]["n_dofs"], "settings": settings,
            "np": ctx.np if np is None else np}


def bracket_mid(bracket):
    """Midpoint of [last converged, first failed] (None when there is no collapse)."""
    if not bracket or bracket[0] is None or bracket[1] is None:
        return None
    return 0.5 * (bracket[0] + bracket[1])


def machine_description():
    model, cores = "unknown CPU", os.cpu_count()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    memory = ""
    try:
        with open("/proc/meminfo") as f:
            total_kb = int(f.readline().split()[1])
        memory = f", {total_kb / 1024 ** 2:.0f} GB memory"
    except (OSError, ValueError, IndexError):
        pass
    return f"{model}, {cores} cores{memory}, {platform.system()} {platform.release()}"


def git_commit():
    """The checked-out commit, read from .git (no git process: the study must not touch the
    repository's state, and reading files cannot)."""
    git_dir = os.path.join(REPO, ".git")
    try:
        if os.path.isfile(git_dir):  # a worktree: "gitdir: <path>"
            with open(git_dir) as f:
                git_dir = os.path.join(REPO, f.read().split(":", 1)[1].strip())
        with open(os.path.join(git_dir, "HEAD")) as f:
            head = f.read().strip()
        if not head.startswith("ref:"):
            return head[:12]
        ref = head.split(":", 1)[1].strip()
        path = os.path.join(git_dir, ref)
        if os.path.exists(path):
            with open(path) as f:
                return f.read().strip()[:12] + f" ({ref.split('/')[-1]})"
        common_dir = git_dir
        if os.path.exists(os.path.join(git_dir, "commondir")):
            with open(os.path.join(git_dir, "commondir")) as f:
                common_dir = os.path.join(git_dir, f.read().strip())
        with open(os.path.join(common_dir, "packed-refs")) as f:
            for line in f:
                if line.strip().endswith(" " + ref):
                    return line.split()[0][:12] + f" ({ref.split('/')[-1]})"
    except (OSError, IndexError):
        pass
    return "unknown"


def load_average():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def table(header, rows):
    """A markdown table; cells are converted with str()."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in rows:
        lines.append("| " + " | ".join("" if c is None else str(c) for c in row) + " |")
    return "\n".join(lines) + "\n"


def fmt(value, digits=3):
    if value is None:
        return "—"
    if isinstance(value, float):
        if value != 0 and (abs(value) < 1e-3 or abs(value) >= 1e5):
            return f"{value:.{digits - 1}e}"
        return f"{value:.{digits}g}" if abs(value) < 1 else f"{value:.{digits + 1}g}"
    return str(value)


def pct(value, digits=2):
    return "—" if value is None else f"{100 * value:.{digits}g} %"


def save_png(figure, path, max_kb=150):
    """Save a matplotlib figure as PNG below `max_kb`, lowering the resolution if needed."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    for dpi in (110, 90, 75, 60, 50):
        figure.savefig(path, dpi=dpi)
        if os.path.getsize(path) <= max_kb * 1024:
            break
    import matplotlib.pyplot as plt
    plt.close(figure)
    return os.path.basename(path)


def pareto_front(points):
    """Indices of the points (time, error) no other point beats in both."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], float("inf")
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def stderr(message):
    print(message, file=sys.stderr, flush=True)
