"""Long run with its memory watched: runs a command (a case or seepsph for about 1e5 steps),
samples its resident set size (VmRSS, /proc) every half second, and fails when the command fails
(a tolerance missed) or when memory grows once warmed up: the largest RSS of the last fifth of
the samples may exceed the largest of the second fifth by at most --max-growth-mb. (A leak of
20 bytes a step is 2 MB over 1e5 steps.)

Run: /usr/bin/python3 long_run_memory.py --max-growth-mb 2 -- COMMAND ARGS...
"""
import argparse
import subprocess
import sys
import time


def rss_mb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--max-growth-mb", type=float, required=True)
    parser.add_argument("--interval", type=float, default=0.5, help="seconds between samples")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command

    start = time.monotonic()
    proc = subprocess.Popen(command)
    samples = []  # (seconds, MB)
    while proc.poll() is None:
        try:
            mb = rss_mb(proc.pid)
        except OSError:  # it ended between poll() and the read
            break
        if mb is not None:
            samples.append((time.monotonic() - start, mb))
        time.sleep(args.interval)
    code = proc.wait()
    wall = time.monotonic() - start

    if len(samples) < 10:
        print("long_run_memory: only %d RSS samples in %.1f s: too short to judge" % (len(samples), wall))
        return 1
    fifth = len(samples) // 5
    warm = max(mb for _, mb in samples[fifth:2 * fifth])
    late = max(mb for _, mb in samples[-fifth:])
    growth = late - warm
    print("long_run_memory: %d samples over %.0f s; RSS %.1f MB after warm-up (second fifth), "
          "%.1f MB at the end (last fifth), growth %+.2f MB (limit %.2f); peak %.1f MB"
          % (len(samples), wall, warm, late, growth, args.max_growth_mb, max(mb for _, mb in samples)))
    for t, mb in samples[:: max(1, len(samples) // 10)]:
        print("  t = %7.1f s  RSS %7.2f MB" % (t, mb))
    if code != 0:
        print("long_run_memory: the case failed (exit %d)" % code)
        return 1
    if growth > args.max_growth_mb:
        print("long_run_memory: memory grew by %.2f MB > %.2f MB" % (growth, args.max_growth_mb))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
