#!/usr/bin/env python3
"""Reads the services' final counters lines (common/node/include/orcamesh/node/counters.hpp):

    counters <service> <drone>: key=value key=value ...

The one reader of that line for scripts, with the C++ parser's grammar: a line that does not
match whole is not a counters line. As a command:

    counters.py LOG [LOG ...]        prints every counters line found as JSON, one per line
    counters.py --get KEY LOG        prints the value of KEY in the last counters line of LOG
"""
import json
import re
import sys

_NAME = r"[a-z0-9_]+"
_LINE = re.compile(r"^counters (%s) (%s):((?: %s=[^ =]+)*)$" % (_NAME, _NAME, _NAME))


def parse(text):
    """The line as (service, drone, {key: float}), or None when it is not a counters line."""
    m = _LINE.match(text.rstrip("\n"))
    if not m:
        return None
    fields = {}
    for item in m.group(3).split():
        key, value = item.split("=", 1)
        try:
            v = float(value)
        except ValueError:
            return None
        if v != v or v in (float("inf"), float("-inf")):
            return None
        fields[key] = v
    return m.group(1), m.group(2), fields


def last_in(path):
    """The last counters line of a log file, or None."""
    found = None
    with open(path, errors="replace") as f:
        for line in f:
            p = parse(line)
            if p:
                found = p
    return found


def main(argv):
    if len(argv) >= 3 and argv[0] == "--get":
        p = last_in(argv[2])
        if not p or argv[1] not in p[2]:
            print("counters.py: no %s in a counters line of %s" % (argv[1], argv[2]), file=sys.stderr)
            return 1
        v = p[2][argv[1]]
        print(int(v) if v == int(v) else v)
        return 0
    for path in argv:
        with open(path, errors="replace") as f:
            for line in f:
                p = parse(line)
                if p:
                    print(json.dumps({"service": p[0], "drone": p[1], "fields": p[2]}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
