"""The cohort workflow (workflow/Snakefile) with Snakemake on a synthetic cohort (label e2e).

Two groups of breathing ellipsoids, the second 1.2 times the first in every axis (so 1.728
times its volumes), 3 subjects each, 5 phases: cohort.csv has a row per subject with EDV,
ESV and EF within 0.5 % of the ellipsoids' own volumes, the group ratio recovered; a
corrupted subject is listed as failed with its reason while the others complete, and after
its file is fixed a second invocation runs that subject only. The SLURM profile's dry run
lists the jobs without submitting. CTest runs this with RVMEDIAL_CLI and RVMEDIAL_SOURCE_DIR.
"""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess

import pytest

CLI = os.environ.get("RVMEDIAL_CLI", "rvmedial")
SOURCE_DIR = os.environ.get("RVMEDIAL_SOURCE_DIR", "")
SNAKEFILE = os.path.join(SOURCE_DIR, "workflow", "Snakefile")
AXES = (14.0, 10.0, 8.0)           # mm, group "small" at end-diastole
GROUP_SCALE = {"small": 1.0, "large": 1.2}
SUBJECT_SCALE = (1.0, 1.06, 0.94)  # the subjects of a group differ a little
BREATH = (1.0, 0.94, 0.88, 0.91, 0.97)  # the axes' scale over the 5 phases: ED 0, ES 2


def ellipsoid_ml(axes):
    return 4 / 3 * math.pi * axes[0] * axes[1] * axes[2] / 1000


def phantom(path, axes):
    subprocess.run([CLI, "phantom", "--size", *map(str, axes), "--spacing", "0.5", "0.5", "0.5",
                    "-o", str(path)], check=True, capture_output=True)


def snakemake(*args, cwd):
    return subprocess.run(["snakemake", "-s", SNAKEFILE, *args], cwd=cwd, capture_output=True,
                          text=True, stdin=subprocess.DEVNULL)


def rows(path):
    with open(path, newline="") as f:
        return {r["subject"]: r for r in csv.DictReader(f)}


@pytest.fixture(scope="module")
def cohort(tmp_path_factory):
    root = tmp_path_factory.mktemp("cohort")
    truth = {}
    lines = ["subject,group,path,frame_time_ms"]
    for group, g in GROUP_SCALE.items():
        for k, s in enumerate(SUBJECT_SCALE):
            name = f"{group}{k}"
            folder = root / "data" / name
            folder.mkdir(parents=True)
            volumes = []
            for p, b in enumerate(BREATH):
                axes = [a * g * s * b for a in AXES]
                phantom(folder / f"phase_{p:03d}.nii.gz", axes)
                volumes.append(ellipsoid_ml(axes))
            truth[name] = volumes
            lines.append(f"{name},{group},data/{name},40")
    (root / "cohort.csv").write_text("\n".join(lines) + "\n")
    # large2's end-systole, cut short: that subject fails, with the file named.
    bad = root / "data" / "large2" / "phase_002.nii.gz"
    good = bad.read_bytes()
    bad.write_bytes(good[: len(good) // 2])
    out = root / "out"
    first = snakemake("--cores", "2", "--config", f"cohort={root / 'cohort.csv'}", f"out={out}",
                      f"rvmedial={CLI}", "threads=1", cwd=root)
    return dict(root=root, out=out, truth=truth, bad=bad, good=good, first=first)


def test_every_subject_has_a_row_and_the_corrupted_one_its_reason(cohort):
    assert cohort["first"].returncode == 0, cohort["first"].stderr[-3000:]
    table = rows(cohort["out"] / "cohort.csv")
    assert sorted(table) == sorted(cohort["truth"])
    failed = table["large2"]
    assert failed["ok"] == "0" and "phase_002.nii.gz" in failed["error"], failed
    assert failed["edv_ml"] == ""  # no figures from an incomplete cycle
    for name, r in table.items():
        if name != "large2":
            assert r["ok"] == "1" and r["error"] == "" and r["phases"] == "5", r


def check_figures(r, volumes):
    edv, esv = max(volumes), min(volumes)
    assert int(r["ed_phase"]) == volumes.index(edv) and int(r["es_phase"]) == volumes.index(esv)
    assert float(r["edv_ml"]) == pytest.approx(edv, rel=0.005), r["subject"]
    assert float(r["esv_ml"]) == pytest.approx(esv, rel=0.005), r["subject"]
    assert float(r["sv_ml"]) == pytest.approx(edv - esv, rel=0.03), r["subject"]
    assert float(r["ef"]) == pytest.approx(1 - esv / edv, abs=0.005), r["subject"]
    assert int(r["sheets_ed"]) >= 1 and int(r["pieces_ed"]) >= 1
    assert float(r["mean_radius_ed_mm"]) > float(r["mean_radius_es_mm"]) > 0


def test_cycle_figures_are_the_ellipsoids_and_the_groups_differ_by_their_factor(cohort):
    table = rows(cohort["out"] / "cohort.csv")
    for name, r in table.items():
        if r["ok"] == "1":
            check_figures(r, cohort["truth"][name])
    mean = {g: sum(float(r["edv_ml"]) for r in table.values() if r["group"] == g and r["ok"] == "1")
            / sum(1 for r in table.values() if r["group"] == g and r["ok"] == "1")
            for g in GROUP_SCALE}
    # The same subject scales in both groups (large2 missing: compare like with like).
    small = [float(table[f"small{k}"]["edv_ml"]) for k in (0, 1)]
    large = [float(table[f"large{k}"]["edv_ml"]) for k in (0, 1)]
    assert sum(large) / sum(small) == pytest.approx(1.2 ** 3, rel=0.005)
    assert mean["large"] > mean["small"]
    regions = list(csv.DictReader(open(cohort["out"] / "cohort_regions.csv", newline="")))
    assert {r["subject"] for r in regions} == {n for n in table if n != "large2"}
    for name in ("small0", "large1"):
        for p in range(5):
            total = sum(float(r["volume_ml"]) for r in regions
                        if r["subject"] == name and int(r["phase"]) == p)
            assert total == pytest.approx(cohort["truth"][name][p], rel=0.005)


def test_the_cohort_page_holds_every_subject_and_links_their_reports(cohort):
    page = (cohort["out"] / "cohort.html").read_text()
    start = page.index('id="rvmedial-data">') + len('id="rvmedial-data">')
    data = json.loads(page[start:page.index("</script>", start)])
    assert len(data["subjects"]) == 6 and {m["key"] for m in data["metrics"]} >= {"edv_ml", "ef"}
    for s in data["subjects"]:
        if s["ok"]:
            assert s["report"] == f"subjects/{s['subject']}/report.html"
            assert (cohort["out"] / s["report"]).exists()
        else:
            assert s["subject"] == "large2" and "phase_002" in s["error"]


def test_after_the_fix_only_the_fixed_subject_runs(cohort):
    out = cohort["out"]
    before = {n: os.stat(out / "subjects" / n / "status.json").st_mtime_ns
              for n in cohort["truth"]}
    cohort["bad"].write_bytes(cohort["good"])
    again = snakemake("--cores", "2", "--config", f"cohort={cohort['root'] / 'cohort.csv'}",
                      f"out={out}", f"rvmedial={CLI}", "threads=1", cwd=cohort["root"])
    assert again.returncode == 0, again.stderr[-3000:]
    after = {n: os.stat(out / "subjects" / n / "status.json").st_mtime_ns
             for n in cohort["truth"]}
    assert [n for n in before if after[n] != before[n]] == ["large2"]
    table = rows(out / "cohort.csv")
    assert table["large2"]["ok"] == "1"
    check_figures(table["large2"], cohort["truth"]["large2"])
    edv = {g: [float(r["edv_ml"]) for r in table.values() if r["group"] == g] for g in GROUP_SCALE}
    assert sum(edv["large"]) / sum(edv["small"]) == pytest.approx(1.2 ** 3, rel=0.005)


def test_retry_failed_reruns_a_failed_subject_whose_files_did_not_change(cohort):
    # A failure that was not the files' (say, out of memory): its status says so, and
    # `rvmedial cohort --retry-failed` runs that subject again, and no other.
    out = cohort["out"]
    status = out / "subjects" / "small1" / "status.json"
    record = json.loads(status.read_text())
    status.write_text(json.dumps(dict(record, ok=False, error="out of memory")))
    before = {n: os.stat(out / "subjects" / n / "status.json").st_mtime_ns
              for n in cohort["truth"]}
    p = subprocess.run([CLI, "cohort", str(cohort["root"] / "cohort.csv"), "-o", str(out),
                        "--cores", "2", "--subject-threads", "1", "--retry-failed"],
                       capture_output=True, text=True, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "subject small1 failed before: run again" in p.stderr
    after = {n: os.stat(out / "subjects" / n / "status.json").st_mtime_ns
             for n in cohort["truth"]}
    assert [n for n in before if after[n] != before[n]] == ["small1"]
    assert rows(out / "cohort.csv")["small1"]["ok"] == "1"


def test_the_cohort_page_draws_every_group_in_headless_chromium(cohort, tmp_path):
    # After the fix: 6 subjects, 2 groups; every measure a strip per group with 3 points each.
    page = cohort["out"] / "cohort.html"
    dom = subprocess.run(
        ["timeout", "180", "chromium", "--headless", "--no-sandbox", "--disable-gpu",
         "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", f"--user-data-dir={tmp_path}",
         "--dump-dom", f"file://{page}#selftest"],
        capture_output=True, text=True, stdin=subprocess.DEVNULL).stdout
    start = dom.index('<pre id="selftest" hidden="">') + len('<pre id="selftest" hidden="">')
    text = dom[start:dom.index("</pre>", start)]
    for entity, c in (("&quot;", '"'), ("&lt;", "<"), ("&gt;", ">"), ("&amp;", "&")):
        text = text.replace(entity, c)
    result = json.loads(text)
    assert result["errors"] == [] and result["rows"] == 6
    plots = {p["key"]: p for p in result["plots"]}
    for key in ("edv_ml", "esv_ml", "sv_ml", "ef", "mean_radius_ed_mm", "pieces_ed"):
        assert plots[key]["traces"] == 2 and plots[key]["points"] == 6, plots.get(key)


def test_the_slurm_profile_dry_run_lists_the_jobs_without_submitting(cohort, tmp_path):
    profile = os.path.join(SOURCE_DIR, "workflow", "profiles", "slurm")
    p = subprocess.run([CLI, "cohort", str(cohort["root"] / "cohort.csv"), "-o",
                        str(tmp_path / "out"), "--profile", profile, "--dry-run"],
                       capture_output=True, text=True, stdin=subprocess.DEVNULL,
                       cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    text = p.stdout + p.stderr
    assert text.count("rule subject:") == 6 and "rule gather:" in text, text[-3000:]
    assert not (tmp_path / "out" / "subjects").exists()  # nothing ran


def test_a_bad_cohort_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "c.csv"
    bad.write_text("subject,path\nA,x\n")
    p = subprocess.run([CLI, "cohort-list", str(bad)], capture_output=True, text=True)
    assert p.returncode == 1 and 'no column "group"' in p.stderr and str(bad) in p.stderr
    bad.write_text("subject,group,path\nA,g,x\nA,g,y\n")
    p = subprocess.run([CLI, "cohort", str(bad), "-o", str(tmp_path / "o")], capture_output=True,
                       text=True)
    assert p.returncode == 1 and "listed twice" in p.stderr and "row 3" in p.stderr
    # A bad option for the subjects' runs: refused before any job starts (exit 2).
    good = tmp_path / "ok.csv"
    good.write_text("subject,group,path\nA,g,x\n")
    p = subprocess.run([CLI, "cohort", str(good), "-o", str(tmp_path / "o"), "--run-args",
                        "--theta 200"], capture_output=True, text=True)
    assert p.returncode == 2 and "--run-args" in p.stderr and "theta" in p.stderr, p.stderr
    assert not (tmp_path / "o").exists()
    # Without Snakemake on PATH: says how to get it (exit 3), runs nothing.
    bad.write_text("subject,group,path\nA,g,x\n")
    p = subprocess.run([CLI, "cohort", str(bad), "-o", str(tmp_path / "o")], capture_output=True,
                       text=True, env=dict(os.environ, PATH=str(tmp_path)))
    assert p.returncode == 3 and "apt-get install snakemake" in p.stderr, p.stderr
    assert not (tmp_path / "o").exists()
