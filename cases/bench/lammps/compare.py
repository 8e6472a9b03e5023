#!/usr/bin/env python3
"""soilpen against LAMMPS on the issue-3 bench bed, in the same minutes.

    cargo build --release -p soilpen-core --example bench_bed
    python3 cases/bench/lammps/compare.py [--rounds 3] [--steps 1000] [--skin 5e-5]

Runs, alternately and ``--rounds`` times: soilpen's ``bench_bed`` example on 1
and 2 threads, and LAMMPS (``lmp``, gran/hertz/history, ``in.bed_50k``) on 1
and 2 MPI ranks, all on the bed file ``cases/bench/generated/bed_50k.csv``
(made by the first ``bench_bed`` run; converted here to a LAMMPS data file
beside it). Prints particle-steps per second of each run, the ratios of each
round (soilpen / LAMMPS at equal cores) and the load average, then per core
count the median of the rounds' ratios and the ratio of the best runs.
LAMMPS's figure is its ``Loop time`` (the time steps only, no set-up);
soilpen's is the wall clock of its steps. This is a benchmark, not a test: the host is shared and
its speed drifts by ±15 % over hours, so only ratios of one round mean much.

Needs LAMMPS with the GRANULAR package (Debian: ``apt-get install lammps``)
and ``mpirun``. As root, Open MPI wants ``--allow-run-as-root`` (added).

``--side-by-side`` compares one core against one core at the same time
instead: each round runs soilpen on one core and LAMMPS on the other
(``taskset``), then again with the cores swapped, so that both codes meet
the same host in the same seconds (each also meets the other's use of the
shared cache and memory). soilpen runs twice LAMMPS's steps, so that the
two runs take about the same time; each code's figure is its own loop's,
and where one finishes first the other runs its tail alone (at ratios far
from 2, a few seconds).
"""

import argparse
import csv
import os
import re
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
BED = ROOT / "cases" / "bench" / "generated" / "bed_50k.csv"
DENSITY = 2650.0  # cases/bench/bed_50k.toml


def write_data(bed: Path, data: Path) -> int:
    """Writes the bed CSV as a LAMMPS data file (atom_style sphere); returns N."""
    with bed.open() as f:
        rows = list(csv.DictReader(f))
    tmp = data.with_suffix(".tmp")
    with tmp.open("w") as f:
        f.write(f"soilpen bench bed {bed.name}\n\n{len(rows)} atoms\n1 atom types\n\n")
        f.write("0.0 0.08 xlo xhi\n0.0 0.08 ylo yhi\n0.0 0.2 zlo zhi\n\n")
        f.write("Atoms # sphere\n\n")
        for k, r in enumerate(rows, 1):
            d = 2.0 * float(r["radius"])
            f.write(f"{k} 1 {d!r} {DENSITY} {r['x']} {r['y']} {r['z']}\n")
        f.write("\nVelocities\n\n")
        for k, r in enumerate(rows, 1):
            v = [r.get(c) or "0" for c in ("vx", "vy", "vz")]
            f.write(f"{k} {v[0]} {v[1]} {v[2]} 0 0 0\n")
    os.replace(tmp, data)
    return len(rows)


def run_lammps(ranks: int, data: Path, skin: float, steps: int) -> float:
    """LAMMPS particle-steps per second of the loop on `ranks` MPI ranks."""
    # The report goes to a log per rank count, beside the data file.
    cmd, log = lammps_cmd(ranks, data, skin, steps)
    subprocess.run(cmd, check=True, env=lammps_env(), stdout=subprocess.DEVNULL)
    return lammps_rate(log)


def lammps_cmd(ranks: int, data: Path, skin: float, steps: int) -> tuple[list[str], Path]:
    """The LAMMPS command line on `ranks` MPI ranks, and its log file."""
    cmd = ["mpirun", "-np", str(ranks)]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    log = data.with_name(f"lammps_{ranks}.log")
    cmd += ["lmp", "-in", str(HERE / "in.bed_50k"), "-log", str(log), "-screen", "none"]
    cmd += ["-var", "data", str(data), "-var", "skin", repr(skin), "-var", "steps", str(steps)]
    return cmd, log


def lammps_env() -> dict:
    """The environment LAMMPS runs in: one OpenMP thread per rank."""
    return dict(os.environ, OMP_NUM_THREADS="1")


def lammps_rate(log: Path) -> float:
    """Particle-steps per second of the loop in a LAMMPS log."""
    text = log.read_text()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        sys.exit(f"no 'Loop time' line in {log}")
    return int(m[3]) * int(m[2]) / float(m[1])


def soilpen_rates(out: str, threads: set[int]) -> dict:
    """soilpen particle-steps per second (wall) per thread count, from bench_bed's output."""
    rates = {}
    for m in re.finditer(r"(\d+) thread\(s\): .*?= ([0-9.]+) M particle-steps/s", out):
        rates[int(m[1])] = float(m[2]) * 1e6
    if set(rates) != threads:
        sys.exit(f"unexpected bench_bed output:\n{out}")
    return rates


def side_by_side(
    bench: Path, data: Path, skin: float, steps: int, cores: tuple[int, int]
) -> tuple[float, float]:
    """soilpen (one thread, on CPU `cores[0]`) and LAMMPS (one rank, on CPU
    `cores[1]`) at the same time: their particle-steps per second."""
    cmd, log = lammps_cmd(1, data, skin, steps)
    # Open MPI binds rank 0 to a core of its own choosing unless told not to.
    cmd.insert(1, "--bind-to")
    cmd.insert(2, "none")
    theirs = subprocess.Popen(
        ["taskset", "-c", str(cores[1])] + cmd, env=lammps_env(), stdout=subprocess.DEVNULL
    )
    try:
        ours = subprocess.run(
            ["taskset", "-c", str(cores[0]), str(bench), str(2 * steps), "--threads", "1"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    except BaseException:
        # No LAMMPS left running on the other core.
        theirs.kill()
        theirs.wait()
        raise
    if theirs.wait() != 0:
        sys.exit("LAMMPS failed")
    return soilpen_rates(ours, {1})[1], lammps_rate(log)


def side_by_side_rounds(bench: Path, data: Path, skin: float, steps: int, rounds: int) -> None:
    """`rounds` rounds of [`side_by_side`], each on the two CPUs both ways:
    a line per run, then the median ratio."""
    cpus = sorted(os.sched_getaffinity(0))[:2]
    if shutil.which("taskset") is None or len(cpus) < 2:
        sys.exit("--side-by-side needs taskset and two CPUs")
    print("round | soilpen on core | soilpen 1 | LAMMPS 1 | ratio | load")
    ratios = []
    for k in range(1, rounds + 1):
        for core, other in (cpus, cpus[::-1]):
            ours, theirs = side_by_side(bench, data, skin, steps, (core, other))
            ratios.append(ours / theirs)
            print(
                f"{k} | {core} | {ours / 1e6:.2f} M | {theirs / 1e6:.2f} M | "
                f"{ours / theirs:.2f} | {os.getloadavg()[0]:.1f}",
                flush=True,
            )
    print(
        f"1 core against 1 core, side by side: median ratio {statistics.median(ratios):.2f} "
        f"(range {min(ratios):.2f}-{max(ratios):.2f}, {len(ratios)} runs)"
    )


def run_soilpen(bench: Path, steps: int) -> dict:
    """soilpen particle-steps per second (wall) on 1 and 2 threads."""
    out = subprocess.run(
        [str(bench), str(steps), "--threads", "1,2"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return soilpen_rates(out, {1, 2})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bench", type=Path, help="bench_bed binary (default: the target dir's)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--skin", type=float, default=5e-5, help="LAMMPS neighbour skin [m]")
    ap.add_argument(
        "--side-by-side",
        action="store_true",
        help="one core each, at the same time (then the cores swapped)",
    )
    a = ap.parse_args()
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    bench = a.bench or target / "release" / "examples" / "bench_bed"
    for tool in ("lmp", "mpirun"):
        if shutil.which(tool) is None:
            sys.exit(f"{tool}: not found on PATH; install LAMMPS with MPI (Debian: apt-get install lammps)")
    if not bench.exists():
        sys.exit(f"{bench}: not found; build it: cargo build --release -p soilpen-core --example bench_bed")
    if not BED.exists():
        print("making the bed (one bench_bed run of 1 step)...", flush=True)
        subprocess.run([str(bench), "1", "--threads", "1"], check=True, stdout=subprocess.DEVNULL)
    data = BED.with_suffix(".lammps.data")
    n = write_data(BED, data)
    print(f"bed {BED.name}: {n} spheres; {a.steps} steps; LAMMPS skin {a.skin} m")
    if a.side_by_side:
        side_by_side_rounds(bench, data, a.skin, a.steps, a.rounds)
        return
    print("round | soilpen 1 | LAMMPS 1 | ratio 1 | soilpen 2 | LAMMPS 2 | ratio 2 | load")
    # Per core count, each round's rates: soilpen's and LAMMPS's.
    rounds: dict[int, list[tuple[float, float]]] = {1: [], 2: []}
    for k in range(1, a.rounds + 1):
        ours = run_soilpen(bench, a.steps)
        cells = []
        for c in (1, 2):
            theirs = run_lammps(c, data, a.skin, a.steps)
            rounds[c].append((ours[c], theirs))
            cells.append(f"{ours[c] / 1e6:.2f} M | {theirs / 1e6:.2f} M | {ours[c] / theirs:.2f}")
        print(f"{k} | {cells[0]} | {cells[1]} | {os.getloadavg()[0]:.1f}", flush=True)
    # On a host whose speed drifts, the median of the rounds' ratios and the
    # ratio of the best runs (each code at its least disturbed) say more
    # than any one round.
    for c, runs in rounds.items():
        ratios = [o / t for o, t in runs]
        best_ours, best_theirs = max(o for o, _ in runs), max(t for _, t in runs)
        print(
            f"{c} core(s): median ratio {statistics.median(ratios):.2f} "
            f"(range {min(ratios):.2f}-{max(ratios):.2f}); best runs "
            f"{best_ours / 1e6:.2f} M against {best_theirs / 1e6:.2f} M, "
            f"ratio {best_ours / best_theirs:.2f}"
        )


if __name__ == "__main__":
    main()
