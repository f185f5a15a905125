#!/usr/bin/python3
"""Writes docs/benchmarks.md from the Google Benchmark JSON that tools/bench_report.sh collected.

    tools/bench_report.py JSON_DIR OUT.md MIN_TIME TIMEOUT

JSON_DIR holds NAME.json (or NAME.json.partial with NAME.failed when the run did not finish),
NAME.cmd (the command). Standard library only.
"""

import glob
import json
import os
import platform
import re
import subprocess
import sys

UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def load(path):
    with open(path) as f:
        text = f.read()
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        # A run stopped by its timeout: close what was written so far.
        for tail in ("\n  ]\n}\n", "}\n  ]\n}\n"):
            try:
                return json.loads(text.rstrip().rstrip(",") + tail)
            except json.JSONDecodeError:
                continue
        return {"context": {}, "benchmarks": []}


def fmt_ns(ns):
    if ns is None:
        return "–"
    if ns >= 1e9:
        return "%.2f s" % (ns / 1e9)
    if ns >= 1e6:
        return "%.2f ms" % (ns / 1e6)
    if ns >= 1e3:
        return "%.2f µs" % (ns / 1e3)
    return "%.1f ns" % ns


def fmt_ratio(r):
    if r is None:
        return "–"
    return "%.0f×" % r if r >= 10 else "%.1f×" % r


def machine():
    model = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    nproc = os.cpu_count()
    try:
        load = open("/proc/loadavg").read().split()[:3]
    except OSError:
        load = ["?"] * 3
    return model, nproc, load


COUNTER_SKIP = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
                "iterations", "real_time", "cpu_time", "time_unit", "family_index",
                "per_family_instance_index", "aggregate_name", "aggregate_unit", "label",
                "error_occurred", "error_message"}


def rows(data):
    out = []
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate":
            continue
        unit = UNIT_NS.get(b.get("time_unit", "ns"), 1.0)
        counters = {k: v for k, v in b.items() if k not in COUNTER_SKIP and isinstance(v, (int, float))}
        out.append({"name": b["name"], "real": b.get("real_time", 0) * unit,
                    "cpu": b.get("cpu_time", 0) * unit, "iterations": b.get("iterations", 0),
                    "counters": counters, "label": b.get("label", ""),
                    "error": b.get("error_message") if b.get("error_occurred") else None})
    return out


def fmt_counter(k, v):
    if abs(v) >= 1e6:
        return "%s=%.3g" % (k, v)
    if float(v).is_integer():
        return "%s=%d" % (k, v)
    return "%s=%.3g" % (k, v)


def by_name(all_rows):
    return {r["name"]: r for rs in all_rows.values() for r in rs}


def ratios(index):
    """Side-by-side ratios measured in the same run."""
    out = []
    # Incremental STN additions against the full recomputation, at the same size.
    stn = []
    for name, r in sorted(index.items()):
        m = re.fullmatch(r"BM_Add/(\d+)(/.*)?", name)
        if not m:
            continue
        n = m.group(1)
        full = next((v for k, v in sorted(index.items())
                     if re.fullmatch(r"BM_FullRecompute/%s(/.*)?" % n, k)), None)
        if full:
            stn.append((int(n), r, full))
    if stn:
        out += ["### Incremental STN against full recomputation (`stn_bench`)", "",
                "Adding one ordering between two steps of a plan-shaped network of N timepoints "
                "(incremental propagation, refused when it breaks a deadline, then undone "
                "untimed; `BM_Add`: mean and median of the timed additions) against "
                "recomputing every bound from scratch with Boost's Bellman-Ford "
                "(`BM_FullRecompute`), same N, same run.", "",
                "| timepoints | add: mean (real) | add: median | full recomputation (real) | full recomputation (CPU) | full / mean add | full / median add |",
                "|---:|---:|---:|---:|---:|---:|---:|"]
        for n, add, full in sorted(stn, key=lambda x: x[0]):
            median = add["counters"].get("median_us")
            median_ns = median * 1e3 if median is not None else None
            out.append("| %d | %s | %s | %s | %s | %s | %s |" % (
                n, fmt_ns(add["real"]), fmt_ns(median_ns), fmt_ns(full["real"]),
                fmt_ns(full["cpu"]), fmt_ratio(full["real"] / add["real"] if add["real"] else None),
                fmt_ratio(full["real"] / median_ns if median_ns else None)))
        out.append("")
    # cached against paper, per decision and per tick.
    ex = []
    for name, r in index.items():
        m = re.fullmatch(r"(PolicyFor|Tick|Bind)/paper/(\d+)(/\d+)?", name)
        if not m:
            continue
        cached = index.get(name.replace("/paper/", "/cached/"))
        temporal = index.get(name.replace("/paper/", "/temporal/"))
        ex.append((m.group(1), int(m.group(2)), m.group(3) or "", r, cached, temporal))
    if ex:
        out += ["### `cached` and `temporal` against `paper` (`executive_bench`, CPU time)", "",
                "CPU time per operation (the machine's load inflates real time), same run.", "",
                "| benchmark | steps | paper | cached | temporal | paper / cached | temporal / cached |",
                "|---|---:|---:|---:|---:|---:|---:|"]
        order = {"PolicyFor": 0, "Tick": 1, "Bind": 2}
        for kind, n, extra, p, c, t in sorted(ex, key=lambda x: (order[x[0]], x[2], x[1])):
            out.append("| %s%s | %d | %s | %s | %s | %s | %s |" % (
                kind, extra, n, fmt_ns(p["cpu"]), fmt_ns(c["cpu"] if c else None),
                fmt_ns(t["cpu"] if t else None),
                fmt_ratio(p["cpu"] / c["cpu"] if c and c["cpu"] else None),
                fmt_ratio(t["cpu"] / c["cpu"] if c and t and c["cpu"] else None)))
        out += ["", "`Tick/.../0` and `/1`: without and with explanations."
                " `PolicyFor`: one policy question for one step.", ""]
    return out


def main():
    if len(sys.argv) != 5:
        sys.exit("usage: tools/bench_report.py JSON_DIR OUT.md MIN_TIME TIMEOUT")
    src, out_path, min_time, timeout = sys.argv[1:]
    names = sorted({os.path.basename(p).split(".")[0] for p in glob.glob(os.path.join(src, "*.cmd"))})
    all_rows, commands, failed, contexts = {}, {}, {}, {}
    for n in names:
        path = os.path.join(src, n + ".json")
        if not os.path.exists(path):
            path += ".partial"
        data = load(path) if os.path.exists(path) else {"benchmarks": []}
        all_rows[n] = rows(data)
        contexts[n] = data.get("context", {})
        with open(os.path.join(src, n + ".cmd")) as f:
            commands[n] = f.read().strip()
        fpath = os.path.join(src, n + ".failed")
        if os.path.exists(fpath):
            failed[n] = open(fpath).read().strip()
    model, nproc, load_avg = machine()
    build_type = next((c.get("library_build_type") for c in contexts.values() if c.get("library_build_type")), "")
    text = ["# Benchmarks", "",
            "Generated by `tools/bench_report.sh` (`tools/bench_report.py`); do not edit by hand. "
            "Regenerate with `tools/bench_report.sh [BUILD_DIR]` (Release build; every `*_bench` "
            "target under `bench/`).", "",
            "## Machine", "",
            "| | |", "|---|---|",
            "| CPU | %s |" % model,
            "| cores (`nproc`) | %s |" % nproc,
            "| load average when the report was written | %s |" % " ".join(load_avg),
            "| kernel | %s |" % platform.release(),
            "| runs | %s |" % ", ".join(sorted({c.get("date", "")[:16] for c in contexts.values() if c.get("date")})),
            "| Google Benchmark library (as Debian's package reports its build) | %s |" % (build_type or "?"),
            "| `--benchmark_min_time` | as in each benchmark's command below (%s s in the last run; benchmarks that fix their own time or iterations keep them) |" % min_time,
            "",
            "The machine is shared: other builds ran at the same time, so absolute times and "
            "especially tails are inflated; the ratios below compare figures measured in the "
            "same run, side by side.", "",
            "## Side-by-side ratios", ""]
    text += ratios(by_name(all_rows)) or ["(no benchmark of the ratios ran)", ""]
    all_path = os.path.join(src, "ALL_TARGETS")
    never = []
    if os.path.exists(all_path):
        never = [t for t in open(all_path).read().split() if t not in names]
    if never:
        text += ["## Not run in this report", "",
                 "Benchmarks of the project that this report does not cover (not run: "
                 "`tools/bench_report.sh --only` left them out): %s. Run "
                 "`tools/bench_report.sh` without `--only` to include them." %
                 ", ".join("`%s`" % t for t in never), ""]
    text += ["## Every benchmark", ""]
    for n in names:
        text += ["### `%s`" % n, "", "    " + commands[n], ""]
        if contexts[n].get("date"):
            text += ["Run %s." % contexts[n]["date"], ""]
        if n in failed:
            rc, _, limit = failed[n].partition(" ")
            text += ["**Did not finish** (exit status %s; a status of 124 is the timeout of %s s): "
                     "the rows below are those it completed." % (rc, limit or timeout), ""]
        if not all_rows[n]:
            text += ["(no results)", ""]
            continue
        text += ["| benchmark | real time | CPU time | iterations | counters |",
                 "|---|---:|---:|---:|---|"]
        for r in all_rows[n]:
            counters = ", ".join(fmt_counter(k, v) for k, v in sorted(r["counters"].items()))
            if r["label"]:
                counters = (r["label"] + "; " + counters).strip("; ")
            if r["error"]:
                counters = "error: " + r["error"]
            text.append("| `%s` | %s | %s | %d | %s |" % (r["name"], fmt_ns(r["real"]),
                                                           fmt_ns(r["cpu"]), r["iterations"],
                                                           counters))
        text.append("")
    with open(out_path, "w") as f:
        f.write("\n".join(text).rstrip("\n") + "\n")


if __name__ == "__main__":
    main()
