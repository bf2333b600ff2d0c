"""The viewer page: one HTML template for the file ``ovsg view`` writes and the page ``ovsg serve`` serves.

The written file is self-contained (plotly's script, which ships in the plotly wheel, is inlined)
and works offline; the served page loads the same script from the server and adds a query box that
asks ``POST /view`` for a new figure. Either way the page only shows figures that
``ovsg.view.figure`` built: its script draws them, switches which result's explanation is shown
(the traces tagged ``meta.explains``), and lists the ranked results.
"""

from __future__ import annotations

import functools
import html
import json
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import plotly.graph_objects as go

    from ovsg.session import Session

_TEMPLATE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font-family: system-ui, sans-serif; margin: 0; display: flex; height: 100vh; }}
#side {{ width: 340px; padding: 12px; overflow-y: auto; border-right: 1px solid #ddd; font-size: 14px; }}
#plot {{ flex: 1; }}
#results li {{ cursor: pointer; padding: 2px 0; }}
#results li.selected {{ font-weight: bold; }}
#explanation li {{ color: #1b9e77; margin-bottom: 4px; }}
#error {{ color: #c0392b; }}
form label {{ display: block; margin-top: 6px; }}
form input[type=text], form select {{ width: 100%; box-sizing: border-box; }}
</style>
{plotly}
</head><body>
<div id="side">
<h3>ovsg</h3>
{form}
<div id="error"></div>
<p id="graph-title"><b>Ranked results</b> (click one to see its matches)</p>
<ol id="results"></ol>
<p><b>Why the selected one</b></p>
<ol id="explanation"></ol>
<pre id="graph" style="font-size: 11px; white-space: pre-wrap;"></pre>
</div>
<div id="plot"></div>
<script>
const INITIAL = {initial};
function text(tag, content, cls) {{
  const el = document.createElement(tag); el.textContent = content; if (cls) el.className = cls; return el;
}}
function select(rank) {{
  const gd = document.getElementById("plot"), idx = [], visible = [], captions = [];
  gd.data.forEach((t, i) => {{
    if (t.meta && t.meta.explains !== undefined) {{
      idx.push(i); visible.push(t.meta.explains === rank);
      if (t.meta.explains === rank && t.meta.part === "scores") captions.push(...t.hovertext);
    }}
  }});
  if (idx.length) Plotly.restyle(gd, {{visible: visible}}, idx);
  document.querySelectorAll("#results li").forEach((li) => li.classList.toggle("selected", +li.dataset.rank === rank));
  const ul = document.getElementById("explanation"); ul.replaceChildren();
  (captions.length ? captions : ["no matched relation"]).forEach((c) => ul.appendChild(text("li", c)));
}}
function show(view) {{
  Plotly.react("plot", view.figure.data, view.figure.layout, {{responsive: true}});
  const ol = document.getElementById("results"); ol.replaceChildren();
  view.answer.results.forEach((r, rank) => {{
    const li = text("li", `${{r.label}} (id ${{r.id}}, ${{r.type}}) score ${{r.score.toFixed(4)}}`);
    li.dataset.rank = rank; li.onclick = () => select(rank); ol.appendChild(li);
  }});
  document.getElementById("graph").textContent = view.answer.graph;
  select(view.selected || 0);
}}
async function ask(event) {{
  event.preventDefault();
  const form = event.target, body = {{scene: form.scene.value, query: form.query.value,
    method: form.method.value, top_k: +form.top_k.value}};
  const headers = {{"Content-Type": "application/json"}};
  if (form.token && form.token.value) headers["Authorization"] = "Bearer " + form.token.value;
  const error = document.getElementById("error"); error.textContent = "grounding...";
  const answer = await fetch("view", {{method: "POST", headers: headers, body: JSON.stringify(body)}});
  const doc = await answer.json();
  if (!answer.ok) {{ error.textContent = `${{doc.error.field || "request"}}: ${{doc.error.message}}`; return; }}
  error.textContent = ""; show(doc);
}}
if (INITIAL) show(INITIAL);
</script>
</body></html>
"""

_FORM = """<form id="ask" onsubmit="ask(event)">
<label>scene <select name="scene">{scenes}</select></label>
<label>query <input type="text" name="query" value="{query}"></label>
<label>method <select name="method">{methods}</select></label>
<label>top k <input type="number" name="top_k" value="5" min="1" max="100"></label>
{token}<p><button type="submit">Ground</button></p>
</form>"""


@functools.cache
def plotly_script() -> str:
    """plotly.js from the plotly wheel (no network)."""
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


def _render(title: str, plotly: str, form: str, initial: dict[str, Any] | None) -> str:
    # "</" inside a JSON string would end the script element early
    data = json.dumps(initial).replace("</", "<\\/")
    return _TEMPLATE.format(title=html.escape(title), plotly=plotly, form=form, initial=data)


def file_page(figure: go.Figure, answer: dict[str, Any], selected: int = 0) -> str:
    """A self-contained page: the figure and its answer, plotly.js inlined; result ``selected`` explained."""
    script = "<script>" + plotly_script().replace("</script", "<\\/script") + "</script>"
    initial = {"figure": json.loads(figure.to_json()), "answer": answer, "selected": selected}
    return _render(f"ovsg: {answer.get('query', '')}", script, "", initial)


def server_page(session: Session, needs_token: bool) -> str:
    """The served page: a query box over the session's scenes; figures come from ``POST /view``."""
    from ovsg.scorers import SCORERS

    scenes = "".join(f"<option>{html.escape(name)}</option>" for name in session.scenes)
    methods = "".join(
        f"<option{' selected' if m == 'likelihood' else ''}>{html.escape(m)}</option>" for m in SCORERS.names()
    )
    token = '<label>token <input type="password" name="token"></label>' if needs_token else ""
    form = _FORM.format(scenes=scenes, query="the cup closest to the sofa", methods=methods, token=token)
    return _render("ovsg serve", '<script src="plotly.min.js"></script>', form, None)
