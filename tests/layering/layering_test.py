#!/usr/bin/env python3
"""The layering the build promises, checked on the sources (unit test, no build needed).

- No #include by a relative path into another folder ("../x.hpp").
- Vendor headers (Fast DDS, Fast CDR, Cyclone) only in dds/backends/, bench/ and tests/.
- The pure cores see no DDS header: sim_bridge's stepper and scenario, the agent's decision
  core, perception's library (its camera sources excepted); the decision core does not see the
  world stepper (only swarm::match, the in-process runner, does).
- The folders' dependency graph (from their #include lines) has no cycle.
Exit 0 when all hold; else every violation is printed and the exit code is 1.
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2])
include_re = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')
vendor_re = re.compile(r'^(fastdds/|fastrtps/|fastcdr/|dds/dds\.h|dds/ddsi/|dds/ddsrt/|dds/security/)')

# A folder's unit: the layer it belongs to (the scenario description is a layer of its own).
def unit_of_path(rel: str) -> str:
    if rel.startswith("sim_bridge/scenario/"):
        return "scenario"
    return rel.split("/", 1)[0]

SCENARIO_HEADERS = {"geometry.hpp", "scenario.hpp", "rng.hpp", "command.hpp"}

def unit_of_include(inc: str):
    parts = inc.split("/")
    if len(parts) < 3 or parts[0] != "swarm":
        return None
    area = parts[1]
    if area == "sim":
        return "scenario" if parts[2] in SCENARIO_HEADERS else "sim_bridge"
    return {"core": "core", "msg": "idl", "dds": "dds", "cli": "cli", "perception": "perception",
            "agent": "agent", "cc": "command_center", "mcap": "recording", "render": "recording",
            "launch": "deploy", "security": "deploy", "view": "view"}.get(area)

def pure(rel: str) -> bool:
    if rel.startswith(("sim_bridge/src/", "sim_bridge/include/", "sim_bridge/scenario/", "agent/src/", "agent/include/")):
        return True
    if rel.startswith(("perception/src/", "perception/include/")):
        return not re.search(r"frame_(source|message)\.(hpp|cpp)$", rel)
    return False

def decision_core(rel: str) -> bool:
    return rel.startswith(("agent/src/", "agent/include/")) and not re.search(r"match\.(hpp|cpp)$", rel)

errors = []
edges = {}
sources = [p for p in root.rglob("*") if p.suffix in (".hpp", ".cpp", ".h", ".c") and ".git" not in p.parts
           and not p.relative_to(root).parts[0].startswith("build")]
for path in sources:
    rel = path.relative_to(root).as_posix()
    unit = unit_of_path(rel)
    for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
        m = include_re.match(line)
        if not m:
            continue
        inc = m.group(1)
        where = f"{rel}:{n}"
        if inc.startswith("../"):
            errors.append(f"{where}: includes '{inc}' by a relative path into another folder")
        if vendor_re.match(inc) and not rel.startswith(("dds/backends/", "bench/", "tests/")):
            errors.append(f"{where}: vendor header '{inc}' outside dds/backends/")
        target = unit_of_include(inc)
        if pure(rel) and target == "dds":
            errors.append(f"{where}: the pure core includes the DDS header '{inc}'")
        if decision_core(rel) and target == "sim_bridge":
            errors.append(f"{where}: the agent's decision core includes the world stepper's '{inc}'")
        if target and target != unit and unit not in ("tests", "bench"):
            edges.setdefault(unit, {}).setdefault(target, where)

# A cycle among the folders: depth-first search, reporting one include per edge of it.
state = {}
def visit(u, stack):
    state[u] = "open"
    stack.append(u)
    for v in sorted(edges.get(u, {})):
        if state.get(v) == "open":
            cycle = stack[stack.index(v):] + [v]
            hops = [f"{a} -> {b} ({edges[a][b]})" for a, b in zip(cycle, cycle[1:])]
            errors.append("folder cycle: " + "; ".join(hops))
        elif v not in state:
            visit(v, stack)
    stack.pop()
    state[u] = "done"
for u in sorted(edges):
    if u not in state:
        visit(u, [])

order = " ".join(f"{u}->{','.join(sorted(edges[u]))}" for u in sorted(edges))
print(f"layering: {len(sources)} files, folders: {order}")
for e in errors:
    print("layering:", e)
print(f"layering: {'ok' if not errors else str(len(errors)) + ' violations'}")
sys.exit(1 if errors else 0)
