"""Wall times of several commands run in alternation, so that a machine whose speed drifts slows each of them
alike (hyperfine runs each command's repetitions back to back). One warm-up run of each, then ROUNDS rounds in
which every command runs once; each round starts one command further on, so none always runs first.
Writes hyperfine's JSON shape (results[i].median, .times, .command) and, per round, every command's time.
Usage: interleaved.py OUT.json ROUNDS COMMAND...   (each COMMAND one string; a failing command stops it, exit 1)"""
import json
import shlex
import statistics
import subprocess
import sys
import time


def wall(cmd):
    t = time.perf_counter()
    r = subprocess.run(shlex.split(cmd), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if r.returncode != 0:
        sys.exit(f"interleaved.py: {cmd!r} exited with {r.returncode}: {r.stderr.decode(errors='replace').strip()}")
    return time.perf_counter() - t


def main():
    if len(sys.argv) < 4 or not sys.argv[2].isdigit() or int(sys.argv[2]) < 1:
        sys.exit("usage: interleaved.py OUT.json ROUNDS COMMAND...   (ROUNDS >= 1)")
    out, rounds, cmds = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    for c in cmds:
        wall(c)
    times = [[0.0] * len(cmds) for _ in range(rounds)]
    for r in range(rounds):
        for j in range(len(cmds)):
            i = (r + j) % len(cmds)
            times[r][i] = wall(cmds[i])
    results = [{"command": c, "times": [t[i] for t in times], "median": statistics.median(t[i] for t in times)}
               for i, c in enumerate(cmds)]
    with open(out, "w") as f:
        json.dump({"rounds": times, "results": results}, f, indent=1)


if __name__ == "__main__":
    main()
