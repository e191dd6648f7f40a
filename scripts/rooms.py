#!/usr/bin/env python3
"""rooms.py [ROOT] [--baseline FILE] - the rooms' include rule (issue 22):
each room includes only the rooms below it.

  bench/render                     0  the bottom
  bench/ref                        1
  bench/scene, bench/io, bench/judge 2  (none includes another of these)
  bench/run                        3
  reports, techniques              4  (neither includes the other)
  bench/run/main.c                 5  the binary

An `#include "ROOM/..."` of a room at the same level (sideways) or above
(up) is forbidden. Prints each forbidden include as FILE: includes TARGET
(room -> room). With --baseline, the lines listed there are the known ones
still to be broken (they are reported, not failed), a forbidden include
not listed fails, and a listed one that no longer occurs fails too (the
baseline only shrinks). Exit 0 when nothing new, 1 otherwise.
"""
import os
import re
import sys

LEVELS = {"bench/render": 0, "bench/ref": 1, "bench/scene": 2, "bench/io": 2, "bench/judge": 2, "bench/run": 3,
          "reports": 4, "techniques": 4}
BINARY = {"bench/run/main.c": 5}


def room_of(path):
    for room in sorted(LEVELS, key=len, reverse=True):
        if path == room or path.startswith(room + "/"):
            return room
    return None


def level_of(path, room):
    return BINARY.get(path, LEVELS[room])


def forbidden(root):
    out = []
    for top in ("bench", "reports", "techniques"):
        for d, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".c", ".h", ".cpp")):
                    continue
                path = os.path.relpath(os.path.join(d, name), root)
                room = room_of(path)
                if room is None:
                    continue
                with open(os.path.join(root, path), errors="replace") as f:
                    for line in f:
                        m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
                        if not m:
                            continue
                        target = m.group(1)
                        # reports/ includes its own headers by bare name
                        troom = room_of(target) or (room if "/" not in target else None)
                        if troom is None or troom == room:
                            continue
                        if level_of(target, troom) >= level_of(path, room):
                            how = "up" if LEVELS[troom] > LEVELS[room] and path not in BINARY else "sideways"
                            out.append("%s: includes %s (%s -> %s, %s)" % (path, target, room, troom, how))
    return sorted(set(out))


def main(argv):
    root, baseline = ".", None
    args = argv[1:]
    while args:
        a = args.pop(0)
        if a == "--baseline":
            baseline = args.pop(0)
        else:
            root = a
    found = forbidden(root)
    known = []
    if baseline:
        with open(baseline) as f:
            known = [l.strip() for l in f if l.strip() and not l.startswith("#")]
    new = [l for l in found if l not in known]
    gone = [l for l in known if l not in found]
    for l in found:
        print(("known  " if l in known else "NEW    ") + l)
    for l in gone:
        print("GONE   %s (remove it from %s)" % (l, baseline))
    print("%d forbidden includes: %d new, %d known, %d known ones gone" % (len(found), len(new), len(found) - len(new),
                                                                            len(gone)))
    return 1 if new or gone else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
