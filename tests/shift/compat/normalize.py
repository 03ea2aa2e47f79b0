#!/usr/bin/env python3
"""Normalises a transition trace to the compatibility suite's form (README.md here).

  normalize.py 1998 TRACE98.txt STEP       the 1998 tty debugger's output (dtt of every type)
  normalize.py mobshift TRACE.jsonl STEP   mobshift shift --trace (JSON lines, "c" groups)

One line per collective transition, in the order taken:
  STEP MEMBER MEMBER ...
STEP is the integration step the transition follows (0: the first discrete phase),
MEMBER is Type:serial:from>to, members sorted by type then serial, and consecutive
serials of one type with the same from>to written as a range Type:a-b:from>to.
"""
import json
import re
import sys


def compress(members):
    members.sort(key=lambda m: (m[0], m[1]))
    out, i = [], 0
    while i < len(members):
        t, a, f, to = members[i]
        j = i
        while (j + 1 < len(members) and members[j + 1][0] == t and members[j + 1][1] == members[j][1] + 1
               and members[j + 1][2:] == (f, to)):
            j += 1
        b = members[j][1]
        out.append(f"{t}:{a}:{f}>{to}" if a == b else f"{t}:{a}-{b}:{f}>{to}")
        i = j + 1
    return " ".join(out)


def read98(path):
    step, lines = 0, []
    cur, comp, frm, to = None, None, None, None
    head = re.compile(r"^\{collective transition \d+ (.*)\}$")
    for raw in open(path, errors="replace"):
        s = raw.strip()
        m = re.match(r"^\{TimeStamp (\d+)\}$", s)
        if m:
            step = int(m.group(1))
            continue
        m = head.match(s)
        if m:
            if cur is not None:
                lines.append((cstep, cur))
            cur, cstep = [], step
            continue
        if cur is None:
            continue
        m = re.match(r"^\{(\w+) (\d+)$", s)
        if m:
            comp, frm, to = (m.group(1), int(m.group(2))), None, None
            continue
        m = re.match(r"^\{transition (\w+) -> (\w+)\}$", s)
        if m and comp:
            to = m.group(2)
            continue
        m = re.match(r"^\{discrete (\w+)\}$", s)
        if m and comp:
            frm = m.group(1)
            continue
        if s == "}" and comp:
            cur.append((comp[0], comp[1], frm, to))
            comp = None
    if cur is not None:
        lines.append((cstep, cur))
    return lines


def readms(path, h):
    groups = {}
    order = []
    for raw in open(path):
        o = json.loads(raw)
        c = o["c"]
        if c not in groups:
            groups[c] = (int(round(o["t"] / h)), [])
            order.append(c)
        groups[c][1].append((o["type"], o["id"], o["from"], o["to"]))
    return [groups[c] for c in order]


def main():
    kind, path, h = sys.argv[1], sys.argv[2], float(sys.argv[3])
    lines = read98(path) if kind == "1998" else readms(path, h)
    for step, members in lines:
        print(step, compress(members))


if __name__ == "__main__":
    main()
