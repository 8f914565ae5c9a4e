#!/usr/bin/env python3
"""Tables of scripts/accuracy-suite from the results in its work folder (see that script).

Reads <results>/<preset>/<sequence>/{run.txt,scans.csv,eval.json}, and real-oxford/,
real-rerendered-<scan>/ and real-mulran/ beside the sequences, and writes markdown between the
GENERATED markers of --doc
(or prints it when --doc is empty).
"""
import argparse
import csv
import json
import os
import statistics

LOST_PCT = 10.0  # a run whose KITTI translation error exceeds this has lost track
PUBLISHED = ("cfear-1", "cfear-2", "cfear-3")


def load(out):
    """One replay's outcome, or None when it was not run."""
    run = os.path.join(out, "run.txt")
    if not os.path.exists(run):
        return None
    status, wall_ms = open(run).read().split()
    res = {"exit": int(status), "ok": False}
    scans = os.path.join(out, "scans.csv")
    rows = list(csv.DictReader(open(scans))) if os.path.exists(scans) else []
    res["scans"] = len(rows)
    count = lambda s: sum(1 for r in rows if r["status"] == s)
    res["degraded"], res["pred"] = count("degraded"), count("prediction-only")
    res["bad"] = count("invalid-input") + count("dropped")
    totals = [float(r["total_ms"]) for r in rows[1:] if r.get("total_ms")]
    res["median_ms"] = statistics.median(totals) if totals else float("nan")
    res["p99_ms"] = sorted(totals)[min(len(totals) - 1, int(0.99 * len(totals)))] if totals else float("nan")
    try:
        s = json.load(open(os.path.join(out, "eval.json")))["sequences"][0]
        res.update(rpe=s["rpe"]["mean_translation_m"], rpe_deg=s["rpe"]["mean_rotation_deg"], length=s["length_m"],
                   path_err=s.get("distance_error_pct"))
        # The first pair (the registration made before any velocity was known) and the rest.
        res.update(first=s["rpe"]["first_translation_m"], first_deg=s["rpe"]["first_rotation_deg"],
                   later=s["rpe"]["later_mean_translation_m"], later_deg=s["rpe"]["later_mean_rotation_deg"], ok=True)
        if s.get("kitti"):
            res.update(trans=s["kitti"]["translation_pct"], rot=s["kitti"]["rotation_deg_per_100m"])
    except (OSError, KeyError, ValueError, IndexError, TypeError) as e:
        res["error"] = str(e)
    res["lost"] = res["exit"] != 0 or not res["ok"] or res.get("trans", 0.0) > LOST_PCT
    return res


def runs_ok(args, preset, names):
    """The replays `names` of a preset that went through, and whether any was run at all."""
    rs = [load(os.path.join(args.results, preset, n)) for n in names]
    return [r for r in rs if r and r.get("ok")], any(rs)


def failed_row(preset, got, wanted, columns):
    return f"| {preset} | failed on {wanted - got} of {wanted} |" + " |" * (columns - 2)


def series_table(args, presets, names, intro, header, row):
    """One real-data series (replays `names` per preset) as a table under `intro`, or nothing if
    none was run. row(preset, results) gives a preset's line from all of its replays, or None if
    they cannot be read as one; a preset without every replay gets a failed row."""
    runs = {p: runs_ok(args, p, names) for p in presets}
    if not any(ran for _, ran in runs.values()):
        return []
    columns = header.count("|") - 1
    lines = [intro, header, "|" + "---|" * columns]
    for p in presets:
        rs = runs[p][0]
        line = row(p, rs) if len(rs) == len(names) else None
        lines.append(line if line is not None else failed_row(p, len(rs), len(names), columns))
    return lines


def num(v, d=2):
    return "—" if v is None or v != v else f"{v:.{d}f}"


def condition_of(name):
    return name.rsplit("-", 1)[0]


def half_of(name):
    if name.startswith("long-"):  # the held-out long drives, a set of their own
        return "long"
    return "test" if int(name.rsplit("-", 1)[1]) % 2 == 1 else "tuning"


def suite_tables(args, sequences):
    presets = args.presets.split()
    res = {(p, n): load(os.path.join(args.results, p, n)) for p in presets for n, _ in sequences}
    lines = [f"Measured with `scripts/accuracy-suite` at commit {args.commit} on {args.cpu}, release build, "
             "one thread. KITTI metric per sequence: pooled mean over its (start frame, length) segments, "
             "lengths 100–800 m, step 10 frames; condition and half rows are means of per-sequence values. "
             "Time: the estimator's own per-scan total (filter, de-skew, surface points, registration), "
             f"thread wall clock while other jobs ran, so medians only. Lost = replay failed or > {LOST_PCT:.0f} %."
             + (f" **Variant:** `{args.variant}`." if args.variant else "") + "\n"]
    halves = [h for h in ("test", "tuning", "long") if any(half_of(n) == h for n, _ in sequences)]
    # Another sensor's tables sit beside the CTS350-X suite's: their headings say which.
    sensor = "" if args.sensor == "cts350x" else args.sensor.upper() + " "
    title = lambda half: ("Long drives" if half == "long" else
                          f"{sensor}{half} half" if sensor else f"{half.capitalize()} half")
    for half in halves:
        names = [n for n, _ in sequences if half_of(n) == half]
        lines.append(f"\n### {title(half)} ({len(names)} sequences)\n")
        # A lost sequence's error says only how far it wandered off: the mean over the
        # sequences a preset tracked is the figure to compare, beside its lost count.
        lines.append("| preset | trans. % | trans. % of tracked | rot. deg/100 m | worst trans. % | lost | degraded / prediction-only scans | median ms |")
        lines.append("|---|---|---|---|---|---|---|---|")
        means = {}
        for p in presets:
            rs = [res[(p, n)] for n in names if res[(p, n)]]
            ok = [r for r in rs if r["ok"] and "trans" in r]
            if not ok:
                continue
            means[p] = statistics.fmean(r["trans"] for r in ok)
            tracked = [r["trans"] for r in ok if not r["lost"]]
            lines.append(f"| {p} | {means[p]:.2f} | {num(statistics.fmean(tracked) if tracked else None)} | "
                         f"{statistics.fmean(r['rot'] for r in ok):.2f} | "
                         f"{max(r['trans'] for r in ok):.2f} | {sum(r['lost'] for r in rs)} of {len(rs)} | "
                         f"{sum(r['degraded'] for r in rs)} / {sum(r['pred'] for r in rs)} | "
                         f"{statistics.median(r['median_ms'] for r in ok):.2f} |")
        # Per condition: mean over its seeds of this half.
        conds = list(dict.fromkeys(condition_of(n) for n in names))
        lines.append(f"\n{title(half)} per condition (mean translation % over its seeds; rotation deg/100 m in brackets):\n")
        lines.append("| condition | " + " | ".join(presets) + " |")
        lines.append("|---|" + "---|" * len(presets))
        for c in conds:
            cells = []
            for p in presets:
                ok = [res[(p, n)] for n in names if condition_of(n) == c and res[(p, n)] and "trans" in res[(p, n)]]
                cells.append(f"{statistics.fmean(r['trans'] for r in ok):.2f} ({statistics.fmean(r['rot'] for r in ok):.2f})"
                             if ok else "—")
            lines.append(f"| {c} | " + " | ".join(cells) + " |")
        # The acceptance lines for the default, computed rather than eyeballed.
        default = presets[0]
        published = [p for p in presets if p in PUBLISHED and p in means]
        if default not in PUBLISHED and published and default in means:
            best = min(published, key=lambda p: means[p])
            worse = []
            for n in names:
                d = res[(default, n)]
                b = min((res[(p, n)]["trans"] for p in published if res[(p, n)] and "trans" in res[(p, n)]), default=None)
                if d is None or "trans" not in d or (b is not None and d["trans"] > b):
                    worse.append(f"{n} ({num(d.get('trans') if d else None)} vs {num(b)})")
            ok = [res[(default, n)] for n in names if res[(default, n)] and "trans" in res[(default, n)]]
            where = "long drives" if half == "long" else f"{half} half"
            lines.append(f"\n{default} on the {where}: mean {means[default]:.2f} % = "
                         f"{means[default] / means[best]:.2f} × the best published preset's ({best}, {means[best]:.2f} %); "
                         f"no worse than every published preset on {len(names) - len(worse)} of {len(names)} sequences"
                         + (f" (worse on: {', '.join(worse)})" if worse else "") +
                         f"; sequences above 1.0 %: {sum(r['trans'] > 1.0 for r in ok)}; lost: "
                         f"{sum(res[(default, n)]['lost'] for n in names if res[(default, n)])}.")
        # Issue 11, item 4: the first registration, made without a velocity, against the later ones.
        lines.append(f"\n{title(half)}, the first registration (made before any velocity is known) "
                     "against the later pairs of the same runs, per-pair error over the sequences:\n")
        lines.append("| preset | first pair cm, mean / median | later pairs cm, mean / median | first / later (means) | first pair deg | later pairs deg |")
        lines.append("|---|---|---|---|---|---|")
        for p in presets:
            ok = [res[(p, n)] for n in names if res[(p, n)] and res[(p, n)]["ok"]]
            if not ok:
                continue
            first = [100 * r["first"] for r in ok]
            later = [100 * r["later"] for r in ok]
            lines.append(f"| {p} | {statistics.fmean(first):.2f} / {statistics.median(first):.2f} | "
                         f"{statistics.fmean(later):.2f} / {statistics.median(later):.2f} | "
                         f"{statistics.fmean(first) / statistics.fmean(later):.2f} | "
                         f"{statistics.fmean(r['first_deg'] for r in ok):.3f} | "
                         f"{statistics.fmean(r['later_deg'] for r in ok):.3f} |")
    # Every sequence, for the record.
    lines.append(f"\n### {sensor + 'every' if sensor else 'Every'} sequence (translation % / rotation deg/100 m)\n")
    lines.append("| sequence | half | km | scans | " + " | ".join(presets) + " |")
    lines.append("|---|---|---|---|" + "---|" * len(presets))
    for n, sim_args in sequences:
        first = next((res[(p, n)] for p in presets if res[(p, n)] and res[(p, n)]["ok"]), None)
        km = num(first["length"] / 1000, 2) if first else "—"
        cells = [("**lost** " if r["lost"] else "") + f"{num(r.get('trans'))} / {num(r.get('rot'))}" if r else "not run"
                 for r in (res[(p, n)] for p in presets)]
        lines.append(f"| {n} | {half_of(n)} | {km} | {first['scans'] if first else '—'} | " + " | ".join(cells) + " |")
    lines.append(f"\nSimulator arguments: `cfear sim <condition's arguments> --seed <seed> --sensor {args.sensor}`, the "
                 "condition table is in `scripts/accuracy-suite`; simulator model 2 (returns carry the FMCW "
                 "Doppler range shift of the ego motion, as a real Navtech's do; the published presets do "
                 "not correct it, cfeard does).")
    return lines


RERENDERED_SOURCES = (0, 5, 10)  # scripts/accuracy-suite's rerendered_sources
OXFORD_STARTS = range(1, 10)  # scripts/accuracy-suite's oxford_starts


def real_tables(args):
    presets = args.presets.split()
    lines = []
    ox = {p: load(os.path.join(args.results, p, "real-oxford")) for p in presets}
    mu = {p: load(os.path.join(args.results, p, "real-mulran")) for p in presets}
    if not any(ox.values()):
        return ["Real data not run (../shared/data/real absent)."]
    lines.append("Oxford Radar RobotCar sample (11 consecutive CTS350-X scans, 10 pairs, 19.4 m; reference: the "
                 "dataset's own radar odometry). Per-pair error = RPE over consecutive scans; distance error = "
                 "estimated path length against the reference's, end to end.\n")
    lines.append("| preset | per-pair translation cm | first pair cm | later pairs cm | per-pair yaw deg | distance error % | median ms | status |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for p in presets:
        r = ox[p]
        if r is None:
            continue
        ok = r.get("ok")
        lines.append(f"| {p} | {num(100 * r['rpe'] if ok else None, 2)} | {num(100 * r['first'] if ok else None, 2)} | "
                     f"{num(100 * r['later'] if ok else None, 2)} | {num(r.get('rpe_deg'), 3)} | "
                     f"{num(r.get('path_err'), 2)} | {num(r['median_ms'])} | "
                     f"{'ok' if ok else 'failed: ' + r.get('error', '')} |")
    # Item 4: pairs 2..10 registered first (a replay started at the pair's first scan) against
    # the same pairs registered later (the whole drive's pairs after its first).
    def first_row(p, rs):
        later = ox[p]["later"] if ox[p] and ox[p].get("ok") else None
        if later is None:
            return None
        first = statistics.fmean(r["first"] for r in rs)
        return (f"| {p} | {num(100 * first, 2)} / {num(100 * max(r['first'] for r in rs), 2)} | "
                f"{num(100 * later, 2)} | {first / later:.2f} |")
    lines += series_table(
        args, presets, [f"real-oxford-from-{s}" for s in OXFORD_STARTS],
        "\nThe first registration on real data: pairs 2–10 of the sample, each registered as the first "
        "registration of a replay started at its first scan (no velocity, one keyframe), against the "
        "same nine pairs registered later in the whole drive (the table above's later pairs):\n",
        "| preset | as first registrations, cm mean / worst | registered later, cm mean | first / later |", first_row)

    def rerendered_row(p, rs):
        mean = lambda key: sum(r[key] for r in rs) / len(rs)
        return (f"| {p} | {num(100 * mean('rpe'), 2)} | {num(mean('rpe_deg'), 3)} | {num(mean('path_err'), 2)} | "
                f"{num(100 * max(r['rpe'] for r in rs), 2)} |")
    lines += series_table(
        args, presets, [f"real-rerendered-{s}" for s in RERENDERED_SOURCES],
        "\nThe same real scene with an exact truth: scan 0, 5 or 10 of the sample re-rendered along the "
        "reference (`cfear rerender`: each azimuth from the sensor's pose at its own time, so the "
        "drive has the sweep's motion distortion, and with the Doppler range shift of its own speed, "
        "the source's own taken out), three drives of 19.4 m. Nothing else changes between these "
        "scans but the viewpoint: no speckle that decorrelates, nothing moving, and the reference is "
        "the truth. Means over the three drives:\n",
        "| preset | per-pair translation cm | per-pair yaw deg | distance error % | worst drive's per-pair cm |",
        rerendered_row)
    lines.append("\nMulRan CIR204 scan (real, one scan) against a copy of itself turned by 6 azimuths (5.4°), "
                 "standing still, `motion.compensate=false` (the turn is not a motion during the sweep):\n")
    lines.append("| preset | yaw error deg | translation error mm |")
    lines.append("|---|---|---|")
    for p in presets:
        r = mu[p]
        if r and r.get("ok"):
            lines.append(f"| {p} | {r['rpe_deg']:.4f} | {1000 * r['rpe']:.1f} |")
    return lines


def figure_section(args):
    """The CFEAR workshop paper's P2L vs P2P figure (cfear-1, r = 2 .. 4 m), table and SVG."""
    rs_ = [2, 2.5, 3, 3.5, 4]
    seqs = ["urban-102", "suburban-202"]
    series = {(n, c): [load(os.path.join(args.work, "est", "figure", f"{n}-{c}-{r:g}")) for r in rs_]
              for n in seqs for c in ("p2l", "p2p")}
    lines = ["\n### P2L vs P2P against grid resolution r (preset cfear-1, `--set registration.cost=… "
             "--set surface.resolution_m=r`, tuning-half sequences urban-102 and suburban-202)\n",
             "| sequence | cost | " + " | ".join(f"r = {r:g} m" for r in rs_) + " |",
             "|---|---|" + "---|" * len(rs_)]
    for (n, c), rs in series.items():
        lines.append(f"| {n} | {c.upper()} trans. % | " + " | ".join(num(x.get("trans") if x else None) for x in rs) + " |")
        lines.append(f"| {n} | {c.upper()} RPE m | " + " | ".join(num(x.get("rpe") if x else None, 3) for x in rs) + " |")
    W, H, pad = 900, 380, 60
    colors = {"p2l": "#1f77b4", "p2p": "#d62728"}
    dashes = {seqs[0]: "", seqs[1]: "6,4"}
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>']

    def panel(x0, title, key, unit):
        pw, ph = W / 2 - 1.5 * pad, H - 2 * pad
        vals = [x.get(key) for rs in series.values() for x in rs if x and x.get(key) is not None]
        if not vals:
            return
        hi = max(vals) * 1.15
        sx = lambda r: x0 + (r - rs_[0]) / (rs_[-1] - rs_[0]) * pw
        sy = lambda v: pad + ph - v / hi * ph
        out.append(f'<text x="{x0 + pw / 2}" y="{pad - 25}" text-anchor="middle" font-size="14">{title}</text>')
        out.append(f'<line x1="{x0}" y1="{pad + ph}" x2="{x0 + pw}" y2="{pad + ph}" stroke="black"/>')
        out.append(f'<line x1="{x0}" y1="{pad}" x2="{x0}" y2="{pad + ph}" stroke="black"/>')
        for r in rs_:
            out.append(f'<text x="{sx(r)}" y="{pad + ph + 16}" text-anchor="middle">{r:g}</text>')
        out.append(f'<text x="{x0 + pw / 2}" y="{pad + ph + 34}" text-anchor="middle">grid resolution r (m)</text>')
        for k in range(6):
            v = hi * k / 5
            out.append(f'<line x1="{x0}" y1="{sy(v)}" x2="{x0 + pw}" y2="{sy(v)}" stroke="#ddd"/>')
            out.append(f'<text x="{x0 - 6}" y="{sy(v) + 4}" text-anchor="end">{v:.3g}</text>')
        out.append(f'<text x="{x0 - 45}" y="{pad + ph / 2}" text-anchor="middle" '
                   f'transform="rotate(-90 {x0 - 45} {pad + ph / 2})">{unit}</text>')
        for (n, c), rs in series.items():
            pts = [(sx(r), sy(x[key])) for r, x in zip(rs_, rs) if x and x.get(key) is not None]
            if pts:
                d = " ".join(f"{a:.1f},{b:.1f}" for a, b in pts)
                out.append(f'<polyline points="{d}" fill="none" stroke="{colors[c]}" stroke-width="2" '
                           f'stroke-dasharray="{dashes[n]}"/>')
    panel(pad + 10, "KITTI translation error", "trans", "translation error (%)")
    panel(W / 2 + pad / 2 + 10, "Relative pose error (consecutive scans)", "rpe", "RPE (m)")
    lx = pad
    for n in seqs:
        for c in ("p2l", "p2p"):
            out.append(f'<line x1="{lx}" y1="{H - 16}" x2="{lx + 30}" y2="{H - 16}" stroke="{colors[c]}" '
                       f'stroke-width="2" stroke-dasharray="{dashes[n]}"/>')
            out.append(f'<text x="{lx + 36}" y="{H - 12}">{c.upper()} {n}</text>')
            lx += 190
    out.append("</svg>")
    open(args.svg, "w").write("\n".join(out) + "\n")
    lines.append(f"\n![P2L vs P2P]({os.path.basename(args.svg)})")
    return lines


def write_sections(doc, sections):
    text = open(doc).read() if os.path.exists(doc) else "# Accuracy\n"
    for key, body in sections.items():
        begin, end = f"<!-- BEGIN GENERATED {key} by scripts/accuracy-suite -->", f"<!-- END GENERATED {key} -->"
        if begin not in text:
            text += f"\n{begin}\n{end}\n"
        head, rest = text.split(begin, 1)
        tail = rest.split(end, 1)[1] if end in rest else ""
        text = head + begin + "\n" + "\n".join(body) + "\n" + end + tail
    open(doc, "w").write(text)


def main():
    ap = argparse.ArgumentParser()
    for opt in ("--work", "--results", "--presets", "--half", "--commit", "--cpu", "--doc", "--svg", "--variant"):
        ap.add_argument(opt, default="")
    ap.add_argument("--sensor", default="cts350x")
    ap.add_argument("--section", default="suite")  # the GENERATED block the suite's tables go to
    ap.add_argument("--figure", default="0")
    ap.add_argument("sequences", nargs="*")
    args = ap.parse_args()
    sequences = [tuple(s.split("|", 1)) for s in args.sequences]
    # --half real leaves the simulated suite's tables in the document as they are.
    sections = {} if args.half == "real" else {args.section: suite_tables(args, sequences)}
    if args.half not in ("tune", "long") and args.sensor == "cts350x":  # real data is held out like the test half
        sections["real"] = real_tables(args)
    if args.figure == "1":
        sections["figure"] = figure_section(args)
    for body in sections.values():
        print("\n".join(body))
    if args.doc:
        write_sections(args.doc, sections)


if __name__ == "__main__":
    main()
