"""``ovsg eval emulated``'s outputs: the paper's table in markdown, a bar chart, and the files in ``--out``.

Everything here reads a finished report (``ovsg.evaluation.emulated.summarize_records``) and
its per-query records; nothing is computed again.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

log = logging.getLogger(__name__)

#: Table labels of the paper's methods; other registered scorers appear under their own name.
METHOD_LABELS = {
    "semantic": "OVIR-3D (semantic)",
    "jaccard": "OVSG-J",
    "simpson": "OVSG-S",
    "likelihood": "OVSG-L",
    "gnn": "OVSG-GNN (learned)",
}
PAPER_METHODS = ("semantic", "jaccard", "simpson", "likelihood")
#: The paper's ScanNet table: top-1 grounding success (IoU_BB >= 0.5), percent.
PAPER_TOP1_BB = {
    "object-only": {"semantic": 38.52, "jaccard": 15.29, "simpson": 40.99, "likelihood": 52.18},
    "whole": {"semantic": 38.56, "jaccard": 24.33, "simpson": 47.77, "likelihood": 58.85},
}


def method_label(name: str) -> str:
    """The table label of a method: the paper's name where it has one."""
    return METHOD_LABELS.get(name, name)


def _cell(value: float | None, digits: int = 1) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def format_markdown(report: dict[str, Any]) -> str:
    """The paper's table (per variant) with the paper's figures in the caption."""
    m = report["manifest"]
    lines = [
        "# Emulated ScanNet protocol: grounding success (IoU_BB)",
        "",
        f"`{report.get('command', 'ovsg eval emulated')}`: {m['buildings']} buildings of "
        f"{m['config']['rooms_per_building']} ScanNet {m['config']['split']} scans ({m['scans']} distinct scans, "
        f"{m['objects']} objects, {m['agents']} agents, "
        f"{m['abstract_relations']} abstract relations), seed {m['seed']}; parser {report['parser']}, spatial scorer "
        f"{report['spatial_scorer']}, {report['frame']} frame"
        + (f", ablated: {', '.join(report['ablate'])}" if report.get("ablate") else "")
        + f"; generator {m['generator']} v{m['version']}.",
        "",
    ]
    for variant, body in report["variants"].items():
        title = "Standard wording" if variant == "standard" else "Vocabulary study (object synonyms, held-out wording)"
        lines += [f"## {title}", "", *_kinds_table(body), "", *_variant_table(report, body), ""]
        q = body["queries"]
        lines.append(
            "Queries: "
            + "; ".join(
                f"{kind} {q[kind]['n']} ({_cell(q[kind]['unique_pct'])}% uniquely identified by the rules, "
                f"parse agrees with the generated graph {_cell(q[kind]['parse_agrees_pct'])}%, "
                f"{q[kind]['not_parsed']} not parsed)"
                for kind in q
            )
            + "."
        )
        lines.append("")
    if "study" in report["variants"]:
        lines += ["## Change with the vocabulary study (top-1 success @0.5, points)", "", *_delta_table(report), ""]
    paper = PAPER_TOP1_BB
    lines += [
        "Top-k @t: share of queries (%) with one of the k best predictions at IoU_BB >= t; mIoU: mean top-1 "
        "IoU_BB; failed: queries a method could not answer (counted as misses). Paper (Chang et al. 2023, ScanNet, "
        "top-1 success @0.5): object-only "
        + " / ".join(f"{method_label(k)} {v:.2f}" for k, v in paper["object-only"].items())
        + "; whole "
        + " / ".join(f"{method_label(k)} {v:.2f}" for k, v in paper["whole"].items())
        + ". IoU_3D: ScanNet ground truth here has no point sets, so it is not reported.",
        "",
        f"Time: {report['seconds']['total']:.0f} s ({report['seconds']['generate']:.0f} s generating), "
        f"{report['workers']} worker(s).",
    ]
    return "\n".join(lines)


def _kinds_table(body: dict[str, Any]) -> list[str]:
    """Top-1 success @0.5 of every method on every query kind: the headline, one line per method."""
    kinds = list(body["queries"])
    lines = ["| top-1 @0.5, % | " + " | ".join(f"{k} (n={body['queries'][k]['n']})" for k in kinds) + " |"]
    lines.append("|---|" + "---:|" * len(kinds))
    for row in body["methods"].values():
        lines.append("| " + " | ".join([row["label"], *(_cell(_top1_at_half(row.get(k))) for k in kinds)]) + " |")
    return lines


def _variant_table(report: dict[str, Any], body: dict[str, Any]) -> list[str]:
    """One table per query kind: rows methods, columns top-k success at each threshold, mIoU, failed."""
    ks, ts = report["top_k"], report["thresholds"]
    lines: list[str] = []
    for kind in body["queries"]:
        n = body["queries"][kind]["n"]
        head = [f"{kind} (n={n})"] + [f"top-{k} @{t:g}" for k in ks for t in ts] + ["mIoU", "failed"]
        lines += ["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(head) - 1)]
        for row in body["methods"].values():
            s = row.get(kind)
            if s is None:
                cells = ["–"] * (len(ks) * len(ts) + 2)
            else:
                cells = [_cell(s["bb"]["success"][f"top-{k}"][f"{t:g}"]) for k in ks for t in ts]
                cells += [_cell(s["bb"]["mean_iou"], 3), str(s["failed"])]
            lines.append("| " + " | ".join([row["label"], *cells]) + " |")
        lines.append("")
    return lines[:-1]


def _top1_at_half(summary: dict[str, Any] | None) -> float | None:
    return None if summary is None else summary["bb"]["success"]["top-1"]["0.5"]


def _delta_table(report: dict[str, Any]) -> list[str]:
    std, study = report["variants"]["standard"]["methods"], report["variants"]["study"]["methods"]
    kinds = list(report["variants"]["standard"]["queries"])
    lines = ["| method | " + " | ".join(f"{k} standard | {k} study | change" for k in kinds) + " |"]
    lines.append("|---|" + "---:|" * (3 * len(kinds)))
    for m, row in std.items():
        cells = [row["label"]]
        for kind in kinds:
            a, b = _top1_at_half(row.get(kind)), _top1_at_half(study[m].get(kind))
            cells += [_cell(a), _cell(b), _cell(None if a is None or b is None else b - a)]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def plot(report: dict[str, Any], path: Path, variant: str | None = None) -> bool:
    """Bar chart of success rates (rows top-1/top-3, columns query kinds); False when matplotlib is missing."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log.warning("matplotlib is not installed (it comes with the [train] extra): no %s", path.name)
        return False
    variant = variant or list(report["variants"])[-1]
    methods = report["variants"][variant]["methods"]
    kinds = list(report["variants"][variant]["queries"])
    ks, ts = report["top_k"], report["thresholds"]
    fig, axes = plt.subplots(len(ks), len(kinds), figsize=(5.5 * len(kinds), 3.6 * len(ks)), sharey=True, squeeze=False)
    width = 0.8 / max(1, len(methods))
    colours = plt.get_cmap("tab10")
    x = np.arange(len(ts))
    for row, k in enumerate(ks):
        for col, kind in enumerate(kinds):
            ax = axes[row][col]
            for i, (m, entry) in enumerate(methods.items()):
                s = entry.get(kind)
                values = [s["bb"]["success"][f"top-{k}"][f"{t:g}"] if s else 0.0 for t in ts]
                pos = x - 0.4 + width * (i + 0.5)
                ax.bar(pos, values, width, label=entry["label"], color=colours(i))
                paper = PAPER_TOP1_BB.get(kind, {}).get(m)
                if k == 1 and paper is not None and 0.5 in ts:
                    j = ts.index(0.5)
                    ax.plot(pos[j], paper, marker="*", color="black", markersize=9, zorder=3)
            ax.set_xticks(x, [f"IoU ≥ {t:g}" for t in ts])
            ax.set_title(f"{kind}, top-{k}")
            ax.set_ylim(0, 100)
            ax.grid(axis="y", alpha=0.3)
            if col == 0:
                ax.set_ylabel("grounding success (%)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], marker="*", color="black", linestyle="none", markersize=9))
    labels.append("paper, top-1 @0.5")
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), frameon=False)
    name = "standard wording" if variant == "standard" else "vocabulary study"
    fig.suptitle(
        f"Emulated ScanNet protocol ({name}; parser {report['parser']}, spatial scorer {report['spatial_scorer']})"
    )
    fig.tight_layout(rect=(0, 0.06, 1, 0.97))
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


def write_outputs(report: dict[str, Any], records: Sequence[dict[str, Any]], out: Path) -> None:
    """``table.md``, ``table.json``, ``table.png`` and ``queries.jsonl`` in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.md").write_text(format_markdown(report) + "\n", encoding="utf-8")
    (out / "table.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    with (out / "queries.jsonl").open("w", encoding="utf-8") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")
    plot(report, out / "table.png")
