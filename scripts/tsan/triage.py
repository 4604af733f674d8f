#!/usr/bin/env python3
"""Sorts ThreadSanitizer reports (files tsan.PID from TSAN_OPTIONS=log_path) into those that
involve iaco3d's own code and those that lie wholly inside the uninstrumented ROS/boost libraries.

Debian's roscpp, nodeletlib, tf2_ros and boost are not built with -fsanitize=thread: TSan cannot
see their atomic operations (boost::shared_ptr reference counts, roscpp's queues), so a pointer
released in an instrumented header and deleted in, say, ros::Connection::~Connection is reported
as a race although the library orders the two. A report counts as iaco3d's when, in one of its
access stacks (the racing reads/writes, or the lock acquisitions of a lock-order inversion; not
the stacks that only say where a mutex or thread was created), the innermost frame that is not a
sanitizer interceptor (operator new/delete, pthread_*, mem*) nor a C++ standard-library template
(/usr/include/c++/) lies in a file of this repository: the memory access or the lock is then made
by iaco3d's code, not inside roscpp, tf2 or boost. Reports in the planner (src/, include/iaco3d/)
fail the run; those in the rostest client (test/) are listed as warnings about the test harness. Usage: triage.py REPORT_DIR REPO; exits 1 when any report is
iaco3d's, and prints a summary of both kinds.
"""
import collections
import glob
import os
import re
import sys


def sections(report):
    """Yields (title, frames) for each stack of a report."""
    title, frames = None, []
    for line in report.splitlines():
        m = re.match(r"\s*#\d+ (.*?) (\S+?)(?::\d+)*(?::\d+)? \((\S+?)\+", line)
        if m:
            frames.append((m.group(1), m.group(2), m.group(3)))
        elif line.strip():
            if title is not None:
                yield title, frames
            title, frames = line.strip(), []
    if title is not None:
        yield title, frames


def is_access(title):
    return not re.match(r"(Mutex M\d+ .*created at|Thread T\d+ .*created by|Location is)", title)


def where(path, repo):
    """'planner' (src/, include/iaco3d/), 'test client' (test/) or None (not this repository)."""
    p = os.path.realpath(path) if path.startswith("/") else path
    for d, name in (("src/", "planner"), ("include/iaco3d/", "planner"), ("test/", "test client")):
        if p.startswith(os.path.join(repo, d)) or re.search(r"/iaco3d/" + d, path):
            return name
    return None


INTERCEPTOR = re.compile(r"^(operator (new|delete)|pthread_|mem(cpy|move|set|cmp)|str\w+|free|malloc|"
                         r"calloc|realloc|__tsan|__interceptor)")


def innermost(frames):
    """The first frame of a stack that is neither an interceptor nor a standard-library template."""
    for fn, path, _module in frames:
        if INTERCEPTOR.match(fn) or path.startswith("/usr/include/c++/") or \
                "/gcc/x86_64-linux-gnu/" in path:
            continue
        return fn, path, _module
    return None


def main():
    report_dir, repo = sys.argv[1], os.path.realpath(sys.argv[2])
    counts = collections.Counter()
    mine = []
    for f in sorted(glob.glob(os.path.join(report_dir, "tsan.*"))):
        text = open(f, errors="replace").read()
        for report in text.split("==================")[1:]:
            m = re.search(r"WARNING: ThreadSanitizer: ([a-z -]+)", report)
            if not m:
                continue
            kind = m.group(1).strip()
            hit = [(where(fr[1], repo), fr) for title, frames in sections(report)
                   if is_access(title) for fr in [innermost(frames)] if fr and where(fr[1], repo)]
            hit.sort(key=lambda h: h[0] != "planner")
            place = hit[0][0] if hit else "uninstrumented ROS/boost libraries"
            counts[(kind, place)] += 1
            if hit:
                mine.append((f, kind, place, hit[0][1], report))
    for (kind, place), n in sorted(counts.items()):
        print(f"  {n:5d} {kind} in {place}")
    for place in ("planner", "test client"):
        shown = [m for m in mine if m[2] == place][:3]
        for f, kind, _place, fr, report in shown:
            print(f"\n{place}: {f}: {kind} at {fr[0][:120]} ({fr[1]})\n{report[:2500]}")
    return 1 if any(m[2] == "planner" for m in mine) else 0


if __name__ == "__main__":
    sys.exit(main())
