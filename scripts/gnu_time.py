"""The two figures sphv's scripts read from GNU time's report
(`/usr/bin/time -v -o FILE`, Debian package `time`): the wall-clock time and
the peak resident set. One parser for scale-2d.sh, solver-table.sh and
scale-study-report.py. Each returns None when the report lacks the line (a
run killed before time wrote it, or no report at all)."""
import re

_WALL = re.compile(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)")
_RSS = re.compile(r"Maximum resident set size \(kbytes\): (\d+)")


def wall_seconds(text):
    """Seconds of 'Elapsed (wall clock) time', given as m:ss.ss or h:mm:ss."""
    m = _WALL.search(text or "")
    if not m:
        return None
    s = 0.0
    for part in m.group(1).split(":"):
        s = s * 60.0 + float(part)
    return s


def peak_rss_kib(text):
    """'Maximum resident set size' in KiB (GNU time says kbytes: KiB)."""
    m = _RSS.search(text or "")
    return int(m.group(1)) if m else None
