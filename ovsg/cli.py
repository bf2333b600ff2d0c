"""The ``ovsg`` command line: ground, show, bench.

Every user-facing failure (bad file, bad query, unknown method) ends as one line
on stderr and exit code 2; tracebacks are for bugs only.
"""

from __future__ import annotations

import argparse
import importlib
import json
import logging
import sys
from collections.abc import Sequence
from typing import Any

from ovsg import __version__
from ovsg.encoders.instance_options import add_instance_encoder_arguments, encoder_config
from ovsg.grounding.config import (
    GroundingConfig,
    add_ablate_argument,
    add_method_argument,
    add_spatial_scorer_argument,
)
from ovsg.grounding.documents import ground_document, parse_document
from ovsg.parsing import PARSERS, SceneVocabulary, parse_query, parse_query_with_report
from ovsg.quoting import excerpt
from ovsg.scenes import SCENE_HELP
from ovsg.spatial.frames import FRAMES

log = logging.getLogger("ovsg")
#: ``ovsg eval NAME``: each module has ``add_arguments(parser)`` and ``run(args) -> int`` and imports lazily.
EVAL_COMMANDS: dict[str, str] = {
    "referit3d": "ovsg.evaluation.referit3d",
    "scanrefer": "ovsg.evaluation.scanrefer",
    "parse": "ovsg.evaluation.parse_eval",
    "emulated": "ovsg.evaluation.emulated",
    "srp": "ovsg.evaluation.srp_eval",
    "ablations": "ovsg.evaluation.ablations",
}
#: Other commands that live in their own modules, built the same way (``add_arguments``, ``run``).
COMMANDS: dict[str, str] = {
    "serve": "ovsg.serve.command",
    "view": "ovsg.view.command",
    "convert": "ovsg.scenes.formats.command",
}


def _add_scene_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", metavar="SCENE", help=SCENE_HELP)
    p.add_argument(
        "--data-root", default=None, help="folder holding scannet/ (default: $OVSG_DATA_ROOT or ../shared/data)"
    )


def _add_batch_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--queries",
        metavar="FILE",
        default=None,
        help="ground every query of FILE (text: one a line; JSONL: 'query' and optional 'id') instead of QUERY",
    )
    p.add_argument(
        "-o", "--output", default=None, help="with --queries: write the JSONL results here (default: stdout)"
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ovsg", description="Context-aware entity grounding with open-vocabulary 3D scene graphs."
    )
    parser.add_argument("--version", action="version", version=f"ovsg {__version__}")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("-v", "--verbose", action="store_true", help="log progress (warnings are always shown)")
    sub = parser.add_subparsers(dest="command", required=True)

    ground = sub.add_parser("ground", parents=[common], help="find the entity a query refers to")
    _add_scene_args(ground)
    ground.add_argument(
        "query",
        metavar="QUERY",
        nargs="?",
        help="the query in English ('the cup on the table') or the DSL ('target @ cup; cup -- on -- table')",
    )
    _add_batch_args(ground)
    ground.add_argument("--dsl", action="store_true", help="read the query as DSL (default: when it has 'target @')")
    ground.add_argument("--parser", default="offline", choices=PARSERS.names(), help="English query parser")
    add_method_argument(ground)
    add_spatial_scorer_argument(ground)
    add_ablate_argument(ground)
    ground.add_argument(
        "--frame",
        default=GroundingConfig.frame,
        choices=FRAMES,
        help=f"frame of left/right/front/behind without a viewpoint (default: {GroundingConfig.frame})",
    )
    ground.add_argument("--top-k", type=int, default=5)
    ground.add_argument("--json", action="store_true", help="print JSON")
    add_instance_encoder_arguments(ground)

    demo = sub.add_parser(
        "demo", parents=[common], help="ground the example queries on the bundled demo scene, baseline vs OVSG-L"
    )
    add_method_argument(demo, help="method compared with the baseline")

    parse = sub.add_parser("parse", parents=[common], help="print the query graph (DSL) of an English query")
    parse.add_argument("query", metavar="QUERY", help="the query in English, e.g. 'the chair closest to the door'")
    parse.add_argument("--parser", default="offline", choices=PARSERS.names(), help="query parser")
    parse.add_argument("--scene", default=None, help="take agent and region names from this scene")
    parse.add_argument("--data-root", default=None, help="folder holding scannet/ (for --scene scannet:<id>)")
    parse.add_argument("--json", action="store_true")

    show = sub.add_parser("show", parents=[common], help="summarise a scene")
    _add_scene_args(show)
    show.add_argument("--objects", action="store_true", help="list every node: id, label, box (and colour)")
    show.add_argument("--label", default=None, help="with --objects: only the nodes of this label or name")
    show.add_argument("--json", action="store_true")

    bench = sub.add_parser("bench", parents=[common], help="measure graph build and match latency")
    bench.add_argument(
        "--sizes", type=int, nargs="+", default=[100, 1000, 10000], help="synthetic scene sizes (objects)"
    )
    bench.add_argument(
        "--building",
        type=int,
        default=100_000,
        metavar="OBJECTS",
        help="objects of the multi-floor building row (default: 100,000; 0: no building row)",
    )
    bench.add_argument("--floors", type=int, default=10, help="storeys of the building row (1-10, default: 10)")
    bench.add_argument("--queries", type=int, default=50, help="queries per scene")
    bench.add_argument("--seed", type=int, default=0)
    bench.add_argument("--data-root", default=None, help="for the ScanNet scene row (skipped when the data is absent)")
    bench.add_argument("--json", action="store_true")
    bench.add_argument(
        "--serve", action="store_true", help="measure `ovsg serve` over HTTP instead (latency and throughput)"
    )
    bench.add_argument(
        "--clients", type=int, nargs="+", default=[1, 4, 16], help="with --serve: numbers of concurrent clients"
    )

    for name, module_name in COMMANDS.items():
        module = importlib.import_module(module_name)
        module.add_arguments(sub.add_parser(name, parents=[common], help=module.__doc__.strip().splitlines()[0]))

    evaluate = sub.add_parser("eval", parents=[common], help="evaluate on a benchmark")
    eval_sub = evaluate.add_subparsers(dest="benchmark", required=True)
    for name, module_name in EVAL_COMMANDS.items():
        module = importlib.import_module(module_name)
        module.add_arguments(eval_sub.add_parser(name, parents=[common], help=module.__doc__.strip().splitlines()[0]))
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING, format="ovsg: %(levelname)s: %(message)s"
    )
    try:
        if args.command == "ground":
            return _ground(args)
        if args.command == "demo":
            return _demo(args)
        if args.command == "parse":
            return _parse(args)
        if args.command == "show":
            return _show(args)
        if args.command in COMMANDS:
            return importlib.import_module(COMMANDS[args.command]).run(args)
        if args.command == "eval":
            return importlib.import_module(EVAL_COMMANDS[args.benchmark]).run(args)
        return _bench(args)
    except (ValueError, FileNotFoundError) as err:
        print(f"ovsg: error: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return 0


def _ground(args: argparse.Namespace) -> int:
    import ovsg

    if (args.query is None) == (args.queries is None):
        raise ValueError("give either QUERY or --queries FILE (one of them)")
    if args.queries is not None:
        return _ground_batch(args)

    from ovsg.session import GroundOptions

    # everything the user typed is checked before any encoder or checkpoint loads: a typo fails at once
    config = GroundOptions.from_args(args).config()
    encoders = encoder_config(args)
    spec = ovsg.load_scene_spec(args.scene, data_root=args.data_root)
    vocabulary = SceneVocabulary.from_spec(spec)
    parsed = parse_query_with_report(args.query, args.parser, vocabulary, dsl=True if args.dsl else None)
    query = parsed.graph
    spatial = config.create_spatial_scorer()
    results = ovsg.Grounder(spec.build(ovsg.EncoderSet.from_config(encoders)), config, spatial).ground(query)
    if args.json:
        print(json.dumps(ground_document(args.query, query, parsed.unread, args.method, results), indent=2))
        return 0
    print("query graph:\n  " + ovsg.format_dsl(query).replace("\n", "\n  "))
    print(f"method: {args.method}   scene: {spec.name}")
    for rank, r in enumerate(results, start=1):
        print(
            f"{rank}. {r.node.text} (id {r.node.id})  score {r.score:.4f}  "
            f"box min {_fmt(r.node.box[:3])} max {_fmt(r.node.box[3:])}"
        )
        _print_matched_edges(r.explanation["edges"], indent=5)
        for ignored in r.explanation.get("ignored", []):
            print(f"     ignored: {ignored}")
    if results and results[0].tied:
        print(
            f"note: the best result ties with {_count(results[0].tied, 'other candidate')} at score "
            f"{results[0].score:.4f}; their order is the scene's node order, not evidence"
        )
    return 0


def _ground_batch(args: argparse.Namespace) -> int:
    from ovsg.batch import ground_batch, read_queries, write_batch
    from ovsg.encoders.encoder_set import EncoderSet
    from ovsg.session import GroundOptions, Session

    options = GroundOptions.from_args(args)
    options.config()  # a bad flag fails before the file or any encoder is read
    encoders = encoder_config(args)
    queries = read_queries(args.queries)
    session = Session(encoders=EncoderSet.from_config(encoders), data_root=args.data_root)
    scene = session.load(args.scene, name="batch").name
    out = sys.stdout if args.output is None else open(args.output, "w", encoding="utf-8")  # noqa: SIM115
    try:
        written, failed = write_batch(ground_batch(session, scene, queries, options), out)
    finally:
        if out is not sys.stdout:
            out.close()
    if failed:
        print(f"ovsg: {failed} of {written} queries could not be grounded (their lines have 'error')", file=sys.stderr)
        return 1
    return 0


def _demo(args: argparse.Namespace) -> int:
    import ovsg
    from ovsg.scenes import DEMO_QUERIES

    graph = ovsg.load_scene("demo")
    vocabulary = SceneVocabulary.from_graph(graph)
    baseline = ovsg.Grounder(graph, GroundingConfig(method="semantic"))
    method = ovsg.Grounder(graph, GroundingConfig(method=args.method))
    print(f"scene: {graph.name} ({_count(len(graph), 'node')}); `ovsg show demo --objects` lists them")
    for line in DEMO_QUERIES.read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        query = parse_query(line, "offline", vocabulary)
        first, best = baseline.ground(query, top_k=1)[0], method.ground(query, top_k=1)[0]
        print(f"\n{line!r}\n  query graph: " + ovsg.format_dsl(query).replace("\n", "; "))
        print(
            f"  semantic baseline: {_count(first.tied + 1, 'object')} tie at score {first.score:.3f} (no context used)"
        )
        print(f"  {args.method:<17}: {best.node.text} (id {best.node.id}), score {best.score:.3f}")
        for e in best.explanation["edges"]:
            m = e["matched"]
            print(
                f"     {e['query']}  ->  "
                + ("no match" if m is None else f"{m['label']} (id {m['id']}) via {e['relation']}")
            )
    return 0


def _print_matched_edges(entries: list[dict], indent: int) -> None:
    """One line per matched relation; an anchor's own relations (a query tree) indented under it."""
    for e in entries:
        m = e["matched"]
        what = (
            "no match"
            if m is None
            else (
                f"{m['label']} (id {m['id']})"
                + (f" & {e['matched2']['label']} (id {e['matched2']['id']})" if "matched2" in e else "")
                + f" via {e['relation']}: "
                f"node {e['node_likelihood']:.3f}, edge {e['edge_likelihood']:.3f}"
            )
        )
        print(f"{' ' * indent}{e['query']}  ->  {what}")
        _print_matched_edges(e.get("context", []), indent + 3)


def _parse(args: argparse.Namespace) -> int:
    import ovsg

    vocabulary = None
    if args.scene is not None:
        vocabulary = SceneVocabulary.from_spec(ovsg.load_scene_spec(args.scene, data_root=args.data_root))
    parsed = parse_query_with_report(args.query, args.parser, vocabulary, dsl=False)
    if args.json:
        print(json.dumps(parse_document(args.query, args.parser, parsed), indent=2))
    else:
        print(ovsg.format_dsl(parsed.graph))
    return 0


def _show(args: argparse.Namespace) -> int:
    import ovsg

    if args.label is not None and not args.objects:
        raise ValueError("--label selects what --objects lists; add --objects")
    spec = ovsg.load_scene_spec(args.scene, data_root=args.data_root)
    summary = spec.summary()
    if args.objects:
        summary["objects"] = spec.listing(args.label)
        if args.label is not None and not summary["objects"]:
            raise ValueError(f"no node of scene {spec.name!r} is called {excerpt(args.label)}; `ovsg show` lists them")
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(f"scene {summary['name']}: {_count(summary['nodes'], 'node')}")
    by_type: dict[str, dict[str, int]] = summary["by_type"]  # type: ignore[assignment]
    for type_name, labels in by_type.items():
        print(
            f"  {type_name} ({sum(labels.values())}): "
            + ", ".join(f"{k} x{v}" if v > 1 else k for k, v in labels.items())
        )
    relations: list[str] = summary["relations"]  # type: ignore[assignment]
    print(f"  relations ({len(relations)}):")
    for rel in relations:
        print(f"    {rel}")
    for row in summary.get("objects", []):
        color = f"  colour {_fmt(row['color'], 0)}" if "color" in row else ""
        print(
            f"  id {row['id']}  {row['type']} {row['label']!r}  "
            f"box min {_fmt(row['box']['min'])} max {_fmt(row['box']['max'])}{color}"
        )
    return 0


def _bench(args: argparse.Namespace) -> int:
    from ovsg.bench import run_benchmark

    if args.serve:
        return _bench_serve(args)

    report: dict[str, Any] = run_benchmark(
        sizes=args.sizes,
        queries=args.queries,
        seed=args.seed,
        data_root=args.data_root,
        building=args.building,
        floors=args.floors,
    )
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"encoders loaded in {report['encoder_load_s']:.2f} s")
    print(f"{'scene':<30}{'objects':>8}{'build ms':>10}{'match p50 ms':>14}{'match p95 ms':>14}{'peak MiB':>10}")
    for row in report["rows"]:
        print(
            f"{row['scene']:<30}{row['objects']:>8}{row['build_ms']:>10.1f}{row['p50_ms']:>14.2f}"
            f"{row['p95_ms']:>14.2f}{row['peak_rss_mib']:>10.0f}"
        )
    parse = report["offline_parse"]
    print(f"offline parse (English -> query graph): p50 {parse['p50_ms']:.2f} ms, p95 {parse['p95_ms']:.2f} ms")
    real = report["offline_parse_real"]
    print(f"offline parse, real descriptions (dev): p50 {real['p50_ms']:.2f} ms, p95 {real['p95_ms']:.2f} ms")
    if report["srp_batch"] is not None:
        srp = report["srp_batch"]
        print(f"SRP, one batch of {srp['pairs']} pose pairs: p50 {srp['p50_ms']:.2f} ms, p95 {srp['p95_ms']:.2f} ms")
    return 0


def _bench_serve(args: argparse.Namespace) -> int:
    from ovsg.serve.bench import run_serve_benchmark

    report = run_serve_benchmark(args.clients, queries=args.queries, seed=args.seed, data_root=args.data_root)
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(
        f"ovsg serve, POST /ground: {report['scene']} ({report['objects']} objects), {report['queries']} DSL queries; "
        f"{report['cpus']} CPUs, load average {report['load_average_1min'][0]} -> {report['load_average_1min'][1]}"
    )
    print(f"{'clients':>8}{'requests':>10}{'p50 ms':>9}{'p95 ms':>9}{'queries/s':>11}")
    for row in report["rows"]:
        print(
            f"{row['clients']:>8}{row['requests']:>10}{row['p50_ms']:>9.2f}{row['p95_ms']:>9.2f}"
            f"{row['queries_per_s']:>11.1f}"
        )
    return 0


def _fmt(v: Any, digits: int = 2) -> str:
    return "[" + ", ".join(f"{x:.{digits}f}" for x in v) + "]"


def _count(n: int, noun: str) -> str:
    """ "1 node", "2 nodes"."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


if __name__ == "__main__":
    sys.exit(main())
