#!/usr/bin/env python3
"""Medians and ratios of first-frame runs (JSON lines of measure.js).

usage: summarize.py RESULTS_JSONL [A/B ...] [--floor NAME]
  A/B           print median(A) / median(B)
  --floor NAME  also print each page's median above NAME's, and A's over B's above it
"""
import json
import statistics
import sys


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    path, ratios, floor = args[0], [], None
    rest = iter(args[1:])
    for a in rest:
        if a == "--floor":
            floor = next(rest, None)
        elif "/" in a:
            ratios.append(a.split("/", 1))
        else:
            sys.exit(__doc__)
    runs, errors, notes, reopened = {}, {}, {}, {}
    for line in open(path):
        r = json.loads(line)
        name = r["name"]
        runs.setdefault(name, [])
        if isinstance(r.get("ms"), (int, float)):
            runs[name].append(r["ms"])
            seen = notes.setdefault(name, set())
            if r.get("backend"):
                seen.add(f"backend {r['backend']}")
            if (r.get("documents") or 1) > 1:
                reopened[name] = reopened.get(name, 0) + 1
        else:
            errors.setdefault(name, []).append(r.get("error"))
    med = {n: statistics.median(v) for n, v in runs.items() if v}
    for name, v in runs.items():
        text = f"{name:<16} median {med[name]:6.0f} ms" if name in med else f"{name:<16} median      — ms"
        text += f"   runs {[round(x) for x in v]}"
        if name in reopened:
            notes[name].add(f"reopened itself in {reopened[name]} of {len(v)} runs")
        if name in notes and notes[name]:
            text += "   (" + "; ".join(sorted(notes[name])) + ")"
        print(text)
        for e in errors.get(name, []):
            print(f"{'':<16} failed: {e}")
    if floor in med:
        above = {n: m - med[floor] for n, m in med.items() if n != floor}
        print(f"above the floor ({floor}): " + ", ".join(f"{n} {a:.0f} ms" for n, a in above.items()))
    for a, b in ratios:
        if a in med and b in med:
            line = f"{a} / {b} = {med[a] / med[b]:.2f}"
            if floor in med and a != floor and b != floor and med[b] > med[floor]:
                line += f"   above {floor}: {(med[a] - med[floor]) / (med[b] - med[floor]):.2f}"
            print(line)
    if any(n not in med for n in runs):
        sys.exit(1)  # a page that never drew


if __name__ == "__main__":
    main()
