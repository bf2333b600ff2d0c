"""Show a query's answer in the scene: a self-contained interactive 3D page, or a PNG (the view extra).

``ovsg view SCENE QUERY [-o view.html] [--png view.png]``; plotly (and matplotlib for the PNG)
are imported only when it runs.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ovsg.encoders.instance_options import add_instance_encoder_arguments, encoder_config
from ovsg.grounding.config import GroundingConfig, add_method_argument, add_spatial_scorer_argument
from ovsg.parsing import PARSERS
from ovsg.scenes import SCENE_HELP
from ovsg.spatial.frames import FRAMES


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", metavar="SCENE", help=SCENE_HELP)
    p.add_argument("query", metavar="QUERY", help="the query, English or DSL (as for ovsg ground)")
    p.add_argument("-o", "--output", default="view.html", help="the page to write (default: view.html)")
    p.add_argument("--png", default=None, metavar="FILE", help="also write a static top view as PNG")
    p.add_argument("--selected", type=int, default=1, help="the rank whose matches are drawn first (default: 1)")
    p.add_argument("--top-k", type=int, default=5)
    p.add_argument("--dsl", action="store_true", help="read the query as DSL (default: when it has 'target @')")
    p.add_argument("--parser", default="offline", choices=PARSERS.names(), help="English query parser")
    p.add_argument("--frame", default=GroundingConfig.frame, choices=FRAMES, help="frame of left/right/front/behind")
    p.add_argument("--data-root", default=None, help="folder holding scannet/ (for scannet:<id>)")
    add_method_argument(p)
    add_spatial_scorer_argument(p)
    add_instance_encoder_arguments(p)


def run(args: argparse.Namespace) -> int:
    from ovsg.encoders.encoder_set import EncoderSet
    from ovsg.session import GroundOptions, Session

    options = GroundOptions.from_args(args)
    options.config()  # a bad flag fails before anything loads
    encoders = encoder_config(args)
    if not 1 <= args.selected <= args.top_k:
        raise ValueError(f"--selected must be a rank from 1 to --top-k ({args.top_k}), got {args.selected}")
    try:
        from ovsg.view.figure import answer_figure
        from ovsg.view.page import file_page
    except ImportError as err:
        raise ValueError(
            f"ovsg view needs the 'view' extra ({err.name} is missing): pip install 'ovsg[view]'"
        ) from None
    session = Session(encoders=EncoderSet.from_config(encoders), data_root=args.data_root)
    scene = session.load(args.scene, name="view")
    document = session.ground(scene.name, args.query, options)
    figure = answer_figure(scene.spec, document, args.selected - 1)
    Path(args.output).write_text(file_page(figure, document, args.selected - 1), encoding="utf-8")
    print(f"ovsg: wrote {args.output} ({len(document['results'])} results)", file=sys.stderr)
    if args.png is not None:
        from ovsg.view.png import write_png

        write_png(figure, args.png)
        print(f"ovsg: wrote {args.png}", file=sys.stderr)
    return 0
