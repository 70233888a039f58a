#!/usr/bin/env python3
"""Prints the tables of scripts/study from its output folder (see scripts/study)."""
import glob
import json
import os
import re
import sys

if len(sys.argv) != 2 or sys.argv[1].startswith("-") or not os.path.isdir(sys.argv[1]):
    # One line, not a traceback (an IndexError without the argument).
    sys.exit("study_table.py: usage: scripts/study_table.py DIR (the folder scripts/study wrote)"
             + (f"; {sys.argv[1]} is not a folder" if len(sys.argv) == 2 else ""))
out = sys.argv[1]
RULE_NAME = "hand-written rule table (scripts/rule_table.py, not learned)"


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError, RecursionError) as e:  # a run of scripts/study that did not finish, or nested deep
        sys.exit(f"study_table.py: {path}: a JSON file scripts/study writes ({e})")


def by_name(tasks):
    return {t["name"]: t for t in tasks}


pd_courses = by_name(load(os.path.join(out, "pd-courses.json"))["tasks"])
pd_held = by_name(load(os.path.join(out, "pd-heldout.json"))["tasks"])
pd_all = {**pd_courses, **pd_held}


# The routes through real maps are the tasks scripts/study copies into the held-out set from
# scripts/study-tasks/*.tasks.yaml, listed there by name; every other held-out task is a generated
# course (a name's trailing number says nothing: a real route may be "lab-1000").
TASKS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "study-tasks")
REAL_TASKS = set()
for tasks_file in glob.glob(os.path.join(TASKS_DIR, "*.tasks.yaml")):
    with open(tasks_file) as f:
        REAL_TASKS.update(re.findall(r"\bname:\s*([^,}\s]+)", f.read()))


def is_real(name):
    return name in REAL_TASKS


def runs_of(d):
    return sorted(glob.glob(os.path.join(d, "run-*")))


def recipe_runs(d):
    """Each run of a recipe as (its tasks grouped by set, its summary)."""
    out = []
    for r in runs_of(d):
        sets = {}
        for t in load(os.path.join(r, "eval.json"))["tasks"]:
            sets.setdefault(t.get("set", ""), []).append(t)
        out.append((sets, load(os.path.join(r, "summary.json"))))
    return out


def rule_runs(d):
    """The rule table as one run without training (scripts/study's rule/ folder)."""
    sets = {name: load(os.path.join(d, f"{f}.json"))["tasks"]
            for name, f in (("courses", "courses"), ("courses_noisy", "noisy"), ("suite", "heldout"))}
    return [(sets, None)]


def row(runs):
    n = len(runs)
    six = six_clean = noisy = gen_all = real_all = held_all = 0
    gen_pass = gen_total = real_pass = real_total = 0
    families = {}
    speed = pd_speed = 0.0
    time = steps_per_s = 0.0
    for sets, summary in runs:
        if summary is not None:
            time += summary["wall_time_s"]
            steps_per_s += summary["steps_per_s"]
        courses = sets.get("courses", [])
        six += all(t["success"] for t in courses)
        six_clean += all(t["success"] for t in courses) and not any(t["collided"] for t in courses)
        noisy += all(t["success"] for t in sets.get("courses_noisy", []))
        ok_gen = ok_real = True
        for t in sets.get("suite", []):
            ref = pd_held.get(t["name"])
            if ref is None or not ref["success"]:
                continue  # only the courses the PD controller passes count
            if is_real(t["name"]):
                real_total += 1
                real_pass += t["success"]
                ok_real &= t["success"]
            else:
                gen_total += 1
                gen_pass += t["success"]
                ok_gen &= t["success"]
                f = families.setdefault(t["name"].rsplit("-", 1)[0], [0, 0])
                f[0] += t["success"]
                f[1] += 1
        gen_all += ok_gen
        real_all += ok_real
        held_all += ok_gen and ok_real
        for t in courses + sets.get("suite", []):
            ref = pd_all.get(t["name"])
            if ref is not None and ref["success"] and t["success"]:
                speed += t["mean_speed_mps"]
                pd_speed += ref["distance_m"] / ref["sim_time_s"]
    worst = min(families.items(), key=lambda kv: (kv[1][0] / kv[1][1], kv[0])) if families else None
    trained = any(summary is not None for _, summary in runs)
    return {
        "n": n, "six": six, "six_clean": six_clean, "noisy": noisy, "gen_all": gen_all,
        "real_all": real_all, "held_all": held_all,
        "gen_rate": gen_pass / gen_total if gen_total else 0.0,
        "real_rate": real_pass / real_total if real_total else 0.0,
        "worst": f"{worst[0]} {worst[1][0] / worst[1][1]:.2f}" if worst else "-",
        "speed": speed / pd_speed if pd_speed else 0.0,
        "time": f"{time / n:.2f}" if trained else "-",
        "steps_per_s": f"{steps_per_s / n:.0f}" if trained else "-",
    }


def print_row(name, r):
    n = r["n"]
    print(f"| {name} | {r['six_clean']}/{n} | {r['noisy']}/{n} | {r['held_all']}/{n} | "
          f"{r['gen_all']}/{n} / {r['gen_rate']:.3f} / {r['worst']} | {r['real_all']}/{n} / "
          f"{r['real_rate']:.3f} | {r['speed']:.2f} | {r['time']} | {r['steps_per_s']} |")


dirs = sorted(glob.glob(os.path.join(out, "recipe-*")), key=lambda p: int(p.rsplit("-", 1)[1]))
gen_pd = sum(1 for k, t in pd_held.items() if not is_real(k) and t["success"])
gen_n = sum(1 for k in pd_held if not is_real(k))
real_pd = sum(1 for k, t in pd_held.items() if is_real(k) and t["success"])
real_n = sum(1 for k in pd_held if is_real(k))
print(f"Held-out set: {gen_n} generated courses (the PD controller passes {gen_pd}) and "
      f"{real_n} routes through real maps (it passes {real_pd}); only the courses it passes count.")
print()
print("| recipe | seeds passing all six (no collision) | with noise + dropout | seeds passing every "
      "held-out course | generated: all / pass rate / worst family | real maps: all / pass rate | "
      "speed / PD's | train s / seed | steps/s |")
print("|---|---|---|---|---|---|---|---|---|")
for d in dirs:
    if not os.path.exists(os.path.join(d, "sweep.json")):
        continue
    print_row(open(os.path.join(d, "recipe.txt")).read().strip(), row(recipe_runs(d)))
rule_dir = os.path.join(out, "rule")
if os.path.exists(os.path.join(rule_dir, "heldout.json")):
    print_row(RULE_NAME, row(rule_runs(rule_dir)))

robust_names = open(os.path.join(out, "robust.txt")).read().split("\n")
robust_names = [x for x in robust_names if x]
rows = []
for d in dirs:
    files = glob.glob(os.path.join(d, "run-*", "robust-0.json"))
    if not files:
        continue
    name = open(os.path.join(d, "recipe.txt")).read().strip()
    runs = runs_of(d)
    cells = []
    for k in range(len(robust_names)):
        ok = 0
        for r in runs:
            p = os.path.join(r, f"robust-{k}.json")
            ok += os.path.exists(p) and load(p)["passed"] == load(p)["total"]
        cells.append(f"{ok}/{len(runs)}")
    rows.append(f"| {name} | " + " | ".join(cells) + " |")
if os.path.exists(os.path.join(rule_dir, "robust-0.json")):
    cells = []
    for k in range(len(robust_names)):
        p = os.path.join(rule_dir, f"robust-{k}.json")
        cells.append(f"{int(os.path.exists(p) and load(p)['passed'] == load(p)['total'])}/1")
    rows.append(f"| {RULE_NAME} | " + " | ".join(cells) + " |")
if rows:
    print()
    print("| seeds passing all six shipped courses with | " + " | ".join(robust_names) + " |")
    print("|---|" + "---|" * len(robust_names))
    print("\n".join(rows))
