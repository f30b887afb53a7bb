#!/usr/bin/env python3
"""Checks that the module graph of every crate in crates/ is a DAG (no import cycles).

A node is a module file (src/a.rs or src/a/mod.rs is `a`, src/a/b.rs is `a::b`; lib.rs and
main.rs are the crate root `crate`). An edge A -> B is a path in A's code that names module B
or an item in it: `crate::b::…`, `super::…`, `self::x::…` and child modules named in `use`
(a parent that declares `mod b;` and uses `b::…`). A path to an item of the crate root
(`crate::Pose`) is an edge to `crate`, which depends on every module it declares: that is how
a re-export used from inside the crate shows up as a cycle. `#[cfg(test)] mod tests { … }`
blocks at the end of a file belong to the file and are left out.

    python3 scripts/module_graph.py            # check every crate, print cycles, exit 1 if any
    python3 scripts/module_graph.py --print    # also print each crate's edges
"""

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
IDENT = r"[A-Za-z_][A-Za-z0-9_]*"


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    lines = []
    for line in text.splitlines():
        # Drop // comments (doc comments included) but keep strings simple: good enough here.
        idx = line.find("//")
        if idx >= 0 and line[:idx].count('"') % 2 == 0:
            line = line[:idx]
        lines.append(line)
    return "\n".join(lines)


def strip_test_module(text):
    m = re.search(r"#\[cfg\(test\)\]\s*mod\s+tests\s*\{", text)
    return text[: m.start()] if m else text


def module_files(src):
    mods = {}
    for path in sorted(src.rglob("*.rs")):
        rel = path.relative_to(src)
        parts = list(rel.parts)
        if parts[-1] in ("lib.rs", "main.rs") and len(parts) == 1:
            name = "crate"
        else:
            if parts[-1] == "mod.rs":
                parts = parts[:-1]
            else:
                parts[-1] = parts[-1][:-3]
            if parts[0] == "bin":
                continue
            name = "::".join(parts)
        mods[name] = path
    return mods


def expand_use(tree):
    """`a::{b, c::{d, e}}` -> ['a::b', 'a::c::d', 'a::c::e'] (aliases and globs kept as paths)."""
    tree = re.sub(r"\s+", "", tree)
    out = []

    def walk(prefix, s):
        depth = 0
        start = 0
        parts = []
        for i, ch in enumerate(s):
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
            elif ch == "," and depth == 0:
                parts.append(s[start:i])
                start = i + 1
        parts.append(s[start:])
        for p in parts:
            if not p:
                continue
            if "{" in p:
                head, rest = p.split("{", 1)
                walk(prefix + head, rest[: rest.rfind("}")])
            else:
                out.append(prefix + p.split("as")[0] if "as" in p.split("::")[-1] else prefix + p)

    walk("", tree)
    return out


def resolve(path, here, mods):
    """The module that a path used in module `here` refers to (the longest module prefix)."""
    segs = [s for s in path.split("::") if s]
    if not segs:
        return None
    if segs[0] == "crate":
        base = []
        segs = segs[1:]
    elif segs[0] in ("super", "self"):
        base = [] if here == "crate" else here.split("::")
        while segs and segs[0] in ("super", "self"):
            if segs[0] == "super":
                base = base[:-1]
            segs = segs[1:]
    else:
        # A relative path: a child module of `here` (e.g. `lm::X` in ik/mod.rs).
        base = [] if here == "crate" else here.split("::")
        child = "::".join(base + [segs[0]])
        if child not in mods:
            return None
    best = "crate" if not base else "::".join(base)
    for k in range(1, len(segs) + 1):
        cand = "::".join(base + segs[:k])
        if cand in mods:
            best = cand
        else:
            break
    if best not in mods:
        best = "crate"
    return best


def edges_of(mods):
    edges = {m: set() for m in mods}
    for name, path in mods.items():
        text = strip_test_module(strip_comments(path.read_text()))
        paths = []
        for m in re.finditer(r"\buse\s+([^;]+);", text):
            paths.extend(expand_use(m.group(1)))
        for m in re.finditer(rf"\b((?:crate|super|self)(?:::{IDENT})+)", text):
            paths.append(m.group(1))
        # `mod x;` declarations: the parent depends on its children.
        for m in re.finditer(rf"^\s*(?:pub(?:\([a-z]+\))?\s+)?mod\s+({IDENT})\s*;", text, re.M):
            child = m.group(1) if name == "crate" else f"{name}::{m.group(1)}"
            if child in mods:
                edges[name].add(child)
        for p in paths:
            target = resolve(p, name, mods)
            if target and target != name:
                edges[name].add(target)
    return edges


def find_cycles(edges):
    index, low, on, stack, sccs = {}, {}, set(), [], []
    counter = [0]

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                sccs.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            strong(v)
    return sccs


def main():
    show = "--print" in sys.argv
    bad = False
    for src in sorted((ROOT / "crates").glob("*/src")):
        crate = src.parent.name
        mods = module_files(src)
        edges = edges_of(mods)
        cycles = find_cycles(edges)
        n_edges = sum(len(e) for e in edges.values())
        status = "ok" if not cycles else "CYCLES"
        print(f"module graph {crate}: {len(mods)} modules, {n_edges} edges: {status}")
        if show:
            for m in sorted(edges):
                print(f"  {m} -> {', '.join(sorted(edges[m])) or '(nothing)'}")
        for comp in cycles:
            bad = True
            print(f"  cycle among: {', '.join(comp)}")
            for m in comp:
                inside = sorted(e for e in edges[m] if e in comp)
                print(f"    {m} -> {', '.join(inside)}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
