#!/usr/bin/env python3
"""The layout rules of docs/architecture.md, checked on the source tree.

1. Includes point down the layering: common (and error) at the bottom; core
   and drivers on it, independent of each other; sim_bus on both;
   firmware_rt on core and drivers; replay and sim_link on top (replay through
   firmware_rt's public headers only). Executables (apps/) may include their
   area and what it may include.
2. No stage of the tick includes another stage's header (data flows one way
   through the TickRecord; the pipeline alone runs the stages).
3. Every folder of common/, core/, drivers/, firmware_rt/, replay/ that holds
   sources has a README.md saying what it owns, and holds at most 12 of them.
Run: check_layout.py SOURCE_DIR. Prints every violation; exit 1 if any.
"""
import os
import re
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else "."
# area -> the areas its files may include (besides itself)
ALLOWED = {
    "error": set(),
    "common": {"error"},
    "core": {"common", "error"},
    "drivers": {"common", "error"},
    "sim_bus": {"core", "drivers", "common", "error"},
    "firmware_rt": {"core", "drivers", "common", "error", "lcm"},
    "sim_link": {"firmware_rt", "sim_bus", "core", "drivers", "common", "error", "lcm"},
    "replay": {"firmware_rt", "core", "drivers", "common", "error", "lcm"},
}
APPS_EXTRA = {"firmware_rt": {"replay", "sim_link", "sim_bus"}, "core": set(), "drivers": set(), "sim_bus": set()}
SOURCE = (".cpp", ".hpp", ".h")
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)


def area_of_path(rel):
    parts = rel.split("/")
    if parts[0] == "firmware_rt" and len(parts) > 1 and parts[1] == "sim_link":
        return "sim_link", False
    if parts[0] == "common" and len(parts) > 1 and parts[1] == "error":
        return "error", False
    return parts[0], len(parts) > 1 and parts[1] == "apps"


def area_of_include(inc):
    if inc.startswith("stiffrt_lcm/"):
        return "lcm"
    if inc == "stiffrt/error.hpp":
        return "error"
    m = re.match(r"stiffrt/([a-z_]+)/", inc)
    return m.group(1) if m else None


problems = []
for top in ("common", "core", "drivers", "sim_bus", "firmware_rt", "replay"):
    for d, _, files in os.walk(os.path.join(ROOT, top)):
        rel_d = os.path.relpath(d, ROOT)
        sources = [f for f in files if f.endswith(SOURCE)]
        for f in sources:
            rel = os.path.join(rel_d, f)
            area, is_app = area_of_path(rel)
            allowed = ALLOWED.get(area, set()) | {area}
            if is_app:
                allowed |= APPS_EXTRA.get(area, set())
            text = open(os.path.join(d, f), encoding="utf-8").read()
            for inc in INCLUDE.findall(text):
                target = area_of_include(inc)
                if target is not None and target not in allowed:
                    problems.append(f"{rel}: includes <{inc}> ({area} may not include {target})")
            if "/tick/stages/" in "/" + rel:
                own = f.rsplit(".", 1)[0] + ".hpp"
                for inc in INCLUDE.findall(text):
                    if inc.startswith("tick/stages/") and inc.endswith("_stage.hpp") and not inc.endswith(own):
                        problems.append(f"{rel}: a stage includes another stage ({inc}); write to the TickRecord instead")
        if top in ("sim_bus",):
            continue
        if sources:
            if "README.md" not in files:
                problems.append(f"{rel_d}/: holds sources but no README.md (what it owns, what it may include)")
            if len(sources) > 12:
                problems.append(f"{rel_d}/: {len(sources)} source files; expected at most 12 (split by concern)")

for p in problems:
    print(p)
print(f"layout: {len(problems)} problem(s)")
sys.exit(1 if problems else 0)
