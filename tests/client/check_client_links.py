#!/usr/bin/env python3
"""No client target may depend on the plant, the controllers, the study or the motion code,
directly or through another target: the clients speak DDS and analyse signals (isa::signal),
nothing more. Configures the source tree into a scratch build tree under --out (never the
build tree the tests run from: re-configuring it mid-run refreshed the git revision the
programs are stamped with) with cmake --graphviz, reads the target graph and fails naming
each offending path, e.g. "isactl -> isactl_core -> isa_sim".

    check_client_links.py --source-dir SRC --out DIR [--cmake CMAKE] [--print-graph]

--print-graph prints the direct dependencies of our libraries and programs (targets named
isa*, not the tests' own), one line each: the compact graph service/README.md shows.
"""
import argparse
import os
import re
import subprocess
import sys

CLIENTS = ["isa_client", "isactl", "isactl_core", "isa-record", "isa_record_core"]
FORBIDDEN = ["isa_plant", "isa_control", "isa_sim", "isa_motion"]

NODE = re.compile(r'^\s*"(node\d+)" \[ label = "([^"\\]+)')
EDGE = re.compile(r'^\s*"(node\d+)" -> "(node\d+)"')


def ours(name):
    """Our libraries and programs, not the tests' targets nor the generated-code step."""
    return (name.startswith("isa") and "test" not in name
            and name not in ("isa_cvode_reference", "isa_idl_generated"))


def read_graph(path):
    names, edges = {}, {}
    with open(path) as f:
        for line in f:
            if m := NODE.match(line):
                names[m.group(1)] = m.group(2)
            elif m := EDGE.match(line):
                edges.setdefault(m.group(1), []).append(m.group(2))
    graph = {}
    for source, targets in edges.items():
        graph[names[source]] = sorted({names[t] for t in targets if names[t] != names[source]})
    for name in names.values():
        graph.setdefault(name, [])
    return graph


def offending_paths(graph, root):
    """Every shortest path from root to a forbidden target (breadth first)."""
    paths, seen, queue = [], {root}, [[root]]
    while queue:
        path = queue.pop(0)
        for nxt in graph.get(path[-1], []):
            if nxt in seen:
                continue
            seen.add(nxt)
            if nxt in FORBIDDEN:
                paths.append(path + [nxt])
            else:
                queue.append(path + [nxt])
    return paths


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--out", required=True, help="folder for the graphviz files")
    parser.add_argument("--cmake", default="cmake")
    parser.add_argument("--print-graph", action="store_true")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    dot = os.path.join(args.out, "deps.dot")
    subprocess.run([args.cmake, "-S", args.source_dir, "-B", os.path.join(args.out, "tree"),
                    f"--graphviz={dot}"], check=True, stdout=subprocess.DEVNULL)
    graph = read_graph(dot)
    if args.print_graph:
        ours_only = sorted(n for n in graph if ours(n))
        for name in ours_only:
            ours_deps = [t for t in graph[name] if ours(t)]
            print(f"{name} -> {', '.join(ours_deps) if ours_deps else '(none of ours)'}")
        return 0
    missing = [c for c in CLIENTS if c not in graph]
    if missing:
        print("client targets not in the graph (renamed?): " + ", ".join(missing))
        return 1
    failures = [p for c in CLIENTS for p in offending_paths(graph, c)]
    for path in failures:
        print("client target depends on " + path[-1] + ": " + " -> ".join(path))
    if not failures:
        print("no client target (" + ", ".join(CLIENTS) + ") depends on " + ", ".join(FORBIDDEN))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
