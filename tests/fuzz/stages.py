"""Per stage: which files it reads, the command that runs it on the base job, and the bad options.

``cases(stage, rng, n, corpus)`` draws ``n`` seeded cases for one stage: mutants of its
input files (artifacts, YAML, meshes, TSPLIB), options out of range, unsafe outputs, and
a few unmutated runs (which must succeed). ``@name`` in an argument is a file of the
work folder (see harness).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tests.fuzz.harness import Case
from tests.fuzz.mutate import mutate_artifact, mutate_stl, mutate_tsplib

# ----------------------------------------------------------------------------- field rules
COMMON = {
    "**.position": "exact", "**.quaternion": "exact", "**.origin": "exact", "**.axis": "exact",
    "**.approach": "exact", "**.direction": "exact", "**.min": "exact", "**.max": "exact",
}
# references to another file (or the file system): a single-file check (validate) cannot see them
CROSS = {
    "data.components[*].mesh", "data.target", "data.visible[*]", "data.accessible[*]", "data.precedences[*].before",
    "data.precedences[*].after", "data.excluded[*].primitive", "data.freed[*].primitive", "data.components[*].id",
    "data.assembly.model", "data.paths[*].primitive", "data.map", "data.voxelmap", "data.assembly", "data.scene",
}
RULES: dict[str, dict[str, str]] = {
    "assembly.yaml": {
        "data.unit_to_m": "pos", "data.connections[*].a": "ref", "data.connections[*].b": "ref",
        "data.connections[*].features[*].radius": "nonneg", "data.connections[*].features[*].extent": "nonneg",
        "data.components[*].mesh": "ref", "data.components": "exact", "data.components[*].id": "ref",
    },
    "relgraph.json": {
        "data.n_samples": "int_pos", "data.connections[*].a": "ref", "data.connections[*].b": "ref",
        "data.components[*].neighbours[*]": "ref", "data.components[*].id": "ref",
        "data.assembly.components[*].id": "ref", "data.assembly.connections[*].a": "ref",
        "data.assembly.connections[*].b": "ref", "data.assembly.unit_to_m": "pos", "data.components": "exact",
        "data.assembly.components": "exact", "data.components[*].space.summary.half_angle": "nonneg",
        "data.components[*].space.summary.n_allowed": "nonneg",
    },
    "mpset.json": {
        "data.target": "ref", "data.primitives[*].requires[*]": "ref", "data.primitives[*].component": "ref",
        "data.primitives[*].id": "ref", "data.primitives[*].tool": "ref", "data.primitives[*].pose.distance": "nonneg",
        "data.primitives[*].force": "nonneg", "data.primitives[*].torque": "nonneg", "data.tool_change.*.*": "nonneg",
        "data.primitives": "exact", "data.tools.*.force": "nonneg", "data.tools.*.torque": "nonneg",
        "data.tools.*.envelope.radius": "nonneg", "data.tools.*.envelope.length": "nonneg",
    },
    "detections.json": {
        "data.frames[*].detections[*].p": "prob_open", "data.p_miss": "prob_open", "data.priors.*": "prob_open",
        "data.p_trust.*": "prob", "data.fov_deg": "pos", "data.max_range": "pos",
    },
    "beliefs.json": {
        "data.components[*].probability[*]": "prob", "data.components[*].p_trust": "prob",
        "data.components[*].prior": "prob", "data.components[*].updates": "nonneg", "data.visible[*]": "ref",
        "data.accessible[*]": "ref", "data.precedences[*].before": "ref", "data.precedences[*].after": "ref",
        "data.components[*].id": "ref", "data.excluded[*].primitive": "ref", "data.freed[*].primitive": "ref",
    },
    "sequence.json": {
        "data.order[*]": "ref", "data.order": "exact", "data.steps": "exact", "data.steps[*].id": "ref",
        "data.steps[*].travel": "nonneg", "data.steps[*].tool_change": "nonneg", "data.steps[*].cost": "nonneg",
        "data.cost": "nonneg",
    },
    "voxelmap.json": {
        "data.resolution": "pos", "data.shape[*]": "int_pos", "data.shape": "exact", "data.sensor.*": "prob_open",
        "data.counts.*": "nonneg",
    },
    "asdmap.json": {
        "data.leaves[*].occupancy": "prob", "data.leaves[*].step": "pos", "data.params.s_max": "pos",
        "data.params.rho_limit": "prob", "data.params.max_depth": "nonneg", "data.s_min": "pos",
        "data.resolution": "pos", "data.shape[*]": "int_pos", "data.shape": "exact", "data.leaves[*].depth": "nonneg",
        "data.voxelmap": "ref", "data.rho_global": "prob", "data.leaves": "exact",
        "data.leaves[*].index_min": "exact", "data.leaves[*].index_max": "exact",
    },
    "paths.json": {
        "data.paths[*].metrics.length": "nonneg", "data.paths[*].trajectory.time_from_start[*]": "nonneg",
        "data.paths[*].primitive": "ref", "data.map": "ref",
    },
    "scene.yaml": {
        "data.resolution": "pos", "data.static[*].box[*]": "pos", "data.static[*].box": "exact",
        "data.static[*].unit_to_m": "pos", "data.cameras[*].fov_deg": "pos", "data.cameras[*].width": "int_pos",
        "data.cameras[*].height": "int_pos", "data.cameras[*].max_range": "pos", "data.assembly.model": "ref",
    },
    "run.yaml": {
        "data.assembly": "ref", "data.scene": "ref", "data.target": "ref",
        "data.stages.relgraph.options.samples": "int_pos", "data.stages.simulate.options.frames": "int_pos",
    },
}
for _r in RULES.values():
    _r.update(COMMON)

# the command on the base job; the first listed file is mutated most often
STAGES: dict[str, dict] = {
    "relgraph": {
        "argv": ["relgraph", "@assembly.yaml", "-o", "@out.json", "-n", "300"],
        "files": ["assembly.yaml", "block.stl", "screw_1.stl"],
        "options": [
            (["--samples", "0"], "reject"), (["--samples", "-5"], "reject"), (["--samples", "1000000000000"], "reject"),
            (["--clearance", "nan"], "reject"), (["--clearance", "-1"], "reject"), (["--clearance", "inf"], "reject"),
            (["--unit", "furlong"], "reject"), (["--samples", "2"], "any"),
        ],
    },
    "mp-plan": {
        "argv": ["mp-plan", "@relgraph.json", "--target", "block", "-o", "@out.json"],
        "files": ["relgraph.json"],
        "options": [
            (["--target", "nosuch"], "reject"), (["--target", ""], "reject"), (["--base", "nosuch"], "reject"),
            (["--assembly", "@scene.yaml"], "reject"), (["--kb", "@mpset.json"], "reject"),
        ],
    },
    "simulate-detections": {
        "argv": ["simulate-detections", "@mpset.json", "--scene", "@scene.yaml", "--frames", "3", "-o", "@out.json"],
        "files": ["mpset.json", "scene.yaml"],
        "options": [
            (["--frames", "1000000000000"], "reject"), (["--frames", "-1"], "reject"), (["--dt", "nan"], "reject"),
            (["--dt", "-1"], "reject"), (["--dt", "inf"], "reject"), (["--p-hit", "1.5"], "reject"),
            (["--miss-rate", "2"], "reject"), (["--pose-noise", "-1"], "reject"), (["--pose-noise", "inf"], "reject"),
            (["--angle-noise-deg", "nan"], "reject"), (["--absent", "nosuch"], "reject"),
            (["--displace", "block:nan,0,0"], "reject"), (["--displace", "block:1,2"], "reject"),
            (["--scene", "@scene.yaml", "--camera", "nosuch"], "reject"),
            (["--frames", "0"], "any"),
        ],
        "noscene_options": [
            (["--fov-deg", "nan"], "reject"), (["--fov-deg", "1e400"], "reject"), (["--fov-deg", "0"], "reject"),
            (["--fov-deg", "-5"], "reject"), (["--fov-deg", "360"], "reject"), (["--eye", "nan,0,0"], "reject"),
            (["--eye", "1,2"], "reject"), (["--eye", "a,b,c"], "reject"), (["--eye", "inf,0,0"], "reject"),
            (["--eye", "0,0,0.05", "--look-at", "0,0,0.05"], "reject"), (["--look-at", "nan,0,0"], "reject"),
            (["--look-at", "0,0,0"], "reject"),
        ],
    },
    "fuse": {
        "argv": ["fuse", "@mpset.json", "@detections.json", "--scene", "@scene.yaml", "-o", "@out.json"],
        "files": ["detections.json", "mpset.json", "scene.yaml"],
        "options": [
            (["--p-trust", "1.5"], "reject"), (["--p-trust", "-0.1"], "reject"), (["--p-trust", "nan"], "reject"),
            (["--p-reject", "2"], "reject"), (["--p-trust", "0.2", "--p-reject", "0.5"], "reject"),
            (["--clamp", "0.9,0.1"], "reject"), (["--clamp", "nan,1"], "reject"), (["--clamp", "0.1"], "reject"),
            (["--clamp", "a,b"], "reject"), (["--p-miss", "0"], "reject"), (["--p-miss", "1"], "reject"),
            (["--p-miss", "nan"], "reject"), (["--prior", "1.5"], "reject"), (["--min-visible", "-1"], "reject"),
            (["--min-visible", "2"], "reject"), (["--min-visible", "nan"], "reject"), (["--pose-tol", "-1"], "reject"),
            (["--pose-tol", "nan"], "reject"), (["--pose-tol", "inf"], "reject"), (["--angle-tol-deg", "-1"], "reject"),
            (["--angle-tol-deg", "nan"], "reject"), (["--camera", "nosuch"], "reject"),
            (["--kb", "@detections.json"], "reject"), (["--no-clamp"], "any"),
        ],
    },
    "sequence": {
        "argv": ["sequence", "@mpset.json", "--beliefs", "@beliefs.json", "--scene", "@scene.yaml", "-o", "@out.json"],
        "files": ["beliefs.json", "mpset.json", "scene.yaml"],
        "options": [
            (["--time-limit", "-1"], "reject"), (["--time-limit", "nan"], "reject"),
            (["--time-limit", "1e400"], "reject"), (["--time-limit", "0"], "reject"), (["--speed", "0"], "reject"),
            (["--speed", "-1"], "reject"), (["--speed", "nan"], "reject"), (["--speed", "inf"], "reject"),
            (["--start", "nan,0,0"], "reject"), (["--start", "1,2"], "reject"), (["--start", "a"], "reject"),
            (["--solver", "nosuch"], "reject"), (["--start-tool", "nosuch.tool"], "reject"),
            (["--costs", "@mpset.json"], "reject"), (["--solver", "nn"], "any"),
        ],
    },
    "sequence-tsplib": {
        "argv": ["sequence", "--tsplib", "@fuzz5.sop", "-o", "@out.json", "--time-limit", "1"],
        "files": ["fuzz5.sop", "fuzz4.atsp"],
        "options": [
            (["--solver", "nosuch"], "reject"), (["--time-limit", "-1"], "reject"), (["--time-limit", "nan"], "reject"),
            (["--solver", "astar-mst"], "any"), (["--solver", "ls"], "any"),
        ],
    },
    "voxelize": {
        "argv": ["voxelize", "--scene", "@scene.yaml", "-o", "@out.json"],
        "files": ["scene.yaml", "block.stl"],
        "options": [
            (["--noise", "-1"], "reject"), (["--noise", "nan"], "reject"), (["--p-hit", "0.3"], "reject"),
            (["--p-hit", "1.5"], "reject"), (["--p-miss", "0.6"], "reject"), (["--p-miss", "nan"], "reject"),
            (["--clamp-min", "0.9", "--clamp-max", "0.1"], "reject"), (["--occupancy-threshold", "1.5"], "reject"),
            (["--occupancy-threshold", "nan"], "reject"), (["--unknown", "maybe"], "reject"),
            (["--export-npy", "@dataset"], "reject"), (["--export-binvox", "@dataset"], "reject"),
            (["--export-npy", "@scene.yaml"], "reject"), (["--fov", "nan"], "reject"), (["--fov", "0"], "reject"),
            (["--max-range", "-1"], "reject"), (["--max-range", "nan"], "reject"),
            (["--export-npy", "@scene.yaml/x.npy"], "reject"), (["--mesh", "@block.stl", "--unit", "0"], "reject"),
            (["--mesh", "@block.stl", "--unit", "nan"], "reject"), (["--mesh", "@block.stl", "--unit", "-1"], "reject"),
            (["--export-npy", "@out.npy"], "any"),
        ],
        "box_options": [
            (["--box", "0,0,0,1,1,1", "--resolution", "0"], "reject"),
            (["--box", "0,0,0,1,1,1", "--resolution", "-0.1"], "reject"),
            (["--box", "0,0,0,1,1,1", "--resolution", "nan"], "reject"),
            (["--box", "0,0,0,1,1,1", "--resolution", "1e-4"], "reject"),   # 10^12 voxels
            (["--box", "0,0,0,1,1", "--resolution", "0.1"], "reject"),
            (["--box", "1,1,1,0,0,0", "--resolution", "0.1"], "reject"),
            (["--box", "nan,0,0,1,1,1", "--resolution", "0.1"], "reject"),
            (["--box", "0,0,0,1e300,1,1", "--resolution", "0.1"], "reject"),
            (["--box", "0,0,0,0.2,0.2,0.2", "--resolution", "0.05"], "any"),
        ],
    },
    "asd": {
        "argv": ["asd", "@voxelmap.json", "-o", "@out.json"],
        "files": ["voxelmap.json"],
        "options": [
            (["--max-depth", "-1"], "reject"), (["--max-depth", "1000000000"], "reject"), (["--max-depth", "50"], "reject"),
            (["--s-max", "0"], "reject"), (["--s-max", "-1"], "reject"), (["--s-max", "nan"], "reject"),
            (["--s-max", "inf"], "reject"), (["--s-max", "1e300"], "reject"), (["--rho-limit", "-0.1"], "reject"),
            (["--rho-limit", "1.5"], "reject"), (["--rho-limit", "nan"], "reject"), (["--unknown", "maybe"], "reject"),
            (["--plot", "@scene.yaml"], "reject"), (["--max-depth", "0"], "any"), (["--max-depth", "2"], "any"),
        ],
    },
    "pathplan": {
        "argv": ["pathplan", "@asdmap.json", "--scene", "@scene.yaml", "--planner", "greedy", "--start",
                 "0.2,0.1,0.15", "--goal", "0.4,-0.1,0.15", "-o", "@out.json"],
        "files": ["asdmap.json", "scene.yaml"],
        "options": [
            (["--time-limit", "1e400"], "reject"), (["--time-limit", "nan"], "reject"), (["--time-limit", "-1"], "reject"),
            (["--time-limit", "0"], "reject"), (["--goal-bias", "2"], "reject"), (["--goal-bias", "-1"], "reject"),
            (["--goal-bias", "nan"], "reject"), (["--tool-length", "-1"], "reject"), (["--tool-length", "nan"], "reject"),
            (["--part-radius", "-1"], "reject"), (["--part-radius", "inf"], "reject"), (["--step", "-0.1"], "reject"),
            (["--step", "nan"], "reject"), (["--step", "0"], "reject"), (["--step", "abc"], "reject"),
            (["--planner", "nosuch"], "reject"), (["--space", "nosuch"], "reject"), (["--robot", "sphere:-1"], "reject"),
            (["--robot", "sphere:nan"], "reject"), (["--robot", "sphere:0"], "any"), (["--robot", "nosuch"], "reject"),
            (["--start", "nan,0,0.1"], "reject"), (["--start", "1,2"], "reject"), (["--goal", "inf,0,0.1"], "reject"),
            (["--png", "@dataset"], "reject"), (["--unknown", "maybe"], "reject"),
            (["--planner", "birrt"], "any"), (["--step", "0.04"], "any"),
        ],
    },
    "pathplan-sequence": {
        "argv": ["pathplan", "@asdmap.json", "--sequence", "@sequence.json", "--scene", "@scene.yaml", "--planner",
                 "greedy", "-o", "@out.json"],
        "files": ["sequence.json", "asdmap.json"],
        "options": [],
    },
    "compile-dsl": {
        "argv": ["compile-dsl", "@sequence.json", "--paths", "@paths.json", "--scene", "@scene.yaml", "-o", "@out.mpl"],
        "files": ["sequence.json", "paths.json", "beliefs.json"],
        "options": [
            (["--guard", "nan"], "reject"), (["--guard", "-0.1"], "any"), (["--guard", "1.5"], "reject"),
            (["--guard", "inf"], "reject"), (["--retry", "11"], "reject"), (["--retry", "-1"], "reject"),
            (["--robot", "nosuch"], "reject"), (["--beliefs", "@mpset.json"], "reject"), (["--retry", "2"], "any"),
        ],
    },
    "run": {
        "argv": ["run", "@run.yaml", "-o", "@runout", "--stage", "relgraph", "--stage", "mp-plan"],
        "files": ["run.yaml"],
        "options": [
            (["--stage", "nosuch"], "reject"),
        ],
    },
    "validate": {
        "argv": ["validate", "@relgraph.json"],
        "files": ["relgraph.json", "mpset.json", "detections.json", "beliefs.json", "sequence.json", "voxelmap.json",
                  "asdmap.json", "paths.json", "scene.yaml", "assembly.yaml", "run.yaml"],
        "options": [],
    },
}

BAD_OUTPUTS = ["@{input}", "@dataset", "@scene.yaml/out.json", "@link_to_input"]


def _swap_file(argv: list[str], old: str, new: str) -> list[str]:
    return [a.replace(f"@{old}", f"@{new}") if a.endswith(f"@{old}") else a for a in argv]


def _out_index(argv: list[str]) -> int | None:
    for i, a in enumerate(argv):
        if a in ("-o", "--output"):
            return i + 1
    return None


def cases(stage: str, rng: np.random.Generator, n: int, corpus: Path) -> list[Case]:
    """``n`` seeded cases of one stage (files read from ``corpus``)."""
    spec = STAGES[stage]
    base = list(spec["argv"])
    out_i = _out_index(base)
    outputs = (base[out_i][1:],) if out_i is not None else ()
    outs = outputs + ("out.npy", "runout") + tuple(f"runout/{x}" for x in (
        "relgraph.json", "mpset.json", ".maintplan-run.json", ".maintplan-run.json.lock", "logs", "logs/relgraph.log",
        "logs/mp-plan.log"))
    input_names = [a.split("@", 1)[1] for a in base if "@" in a and a.split("@", 1)[1] not in outputs]
    result: list[Case] = [Case(stage, "unmutated", base, outputs=outs)]
    files = spec["files"]
    options = list(spec.get("options", []))
    for _ in range(n - 1):
        r = rng.random()
        if r < 0.72 or not options:
            # a mutant of one input file, given in its place
            name = files[0] if rng.random() < 0.5 else files[int(rng.integers(len(files)))]
            raw = (corpus / name).read_bytes()
            ext = Path(name).suffix
            mname = f"mut{ext}"
            if ext == ".stl":
                label, payload, expect = mutate_stl(raw, rng)
            elif ext in (".sop", ".atsp"):
                label, payload, expect = mutate_tsplib(raw, rng)
            else:
                fmt = "yaml" if ext == ".yaml" else "json"
                rules = RULES.get(name, {})
                if stage == "validate":
                    rules = {k: v for k, v in rules.items() if k not in CROSS or name == "relgraph.json"}
                if stage == "simulate-detections" and name == "mpset.json":  # it only looks up the model
                    rules = {k: v for k, v in rules.items() if v != "ref"}
                label, payload, expect = mutate_artifact(raw, fmt, rng, rules)
            if ext == ".stl":  # a part mesh in a mesh folder (relgraph derives the model), or a scene mesh
                if stage == "voxelize":
                    argv, files_, names = base + ["--mesh", f"@{mname}"], {mname: payload}, (mname,)
                else:
                    files_ = {f"meshes/{p.name}": p.read_bytes() for p in sorted(corpus.glob("*.stl"))}
                    files_[f"meshes/{name}"] = payload
                    argv = ["relgraph", "@meshes", "--unit", "m", "-o", "@out.json", "-n", "300"]
                    names = (name, "meshes")
            elif stage == "validate":
                argv, files_, names = ["validate", f"@{mname}"], {mname: payload}, (mname,)
            elif stage == "sequence-tsplib":
                argv = _swap_file(base, "fuzz5.sop", mname)
                files_, names = {mname: payload}, (mname,)
            elif f"@{name}" in base:
                argv, files_, names = _swap_file(base, name, mname), {mname: payload}, (mname,)
            else:  # an optional input the base command does not name
                opt = {"beliefs.json": "--beliefs", "scene.yaml": "--scene", "mpset.json": "--mpset"}[name]
                argv, files_, names = base + [opt, f"@{mname}"], {mname: payload}, (mname,)
            result.append(Case(stage, f"{name}:{label}", argv, files_, expect, names, outs))
        elif r < 0.92:
            pool = options + list(spec.get("noscene_options", [])) + list(spec.get("box_options", []))
            extra, expect = pool[int(rng.integers(len(pool)))]
            argv = list(base)
            if (extra, expect) in spec.get("noscene_options", []):
                argv = [a for j, a in enumerate(argv) if a != "--scene" and (j == 0 or argv[j - 1] != "--scene")]
            if (extra, expect) in spec.get("box_options", []):
                argv = [a for j, a in enumerate(argv) if a != "--scene" and (j == 0 or argv[j - 1] != "--scene")]
            argv = argv + extra
            names = tuple(x for x in extra if x.startswith("--")) + tuple(x[1:] for x in extra if x.startswith("@"))
            result.append(Case(stage, "option:" + " ".join(extra), argv, {}, expect, names, outs))
        elif out_i is not None:
            bad = BAD_OUTPUTS[int(rng.integers(len(BAD_OUTPUTS)))]
            victim = input_names[int(rng.integers(len(input_names)))]
            argv = list(base)
            argv[out_i] = bad.format(input=victim)
            case = Case(stage, f"output:{bad}", argv, {}, "reject",
                        (victim, "dataset", "nofolder", "scene.yaml", "link_to_input", "out.json", "out.mpl"), outs)
            if bad == "@link_to_input":
                case.links = {"link_to_input": victim}
            result.append(case)
        else:
            result.append(Case(stage, "unmutated", base, outputs=outs))
    return result
