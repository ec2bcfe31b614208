"""The report's interactive page: speed against error, filtered by family, solver and machine.

``OUT/interactive/index.html`` is one self-contained file (its data, script and style inline,
nothing fetched, so it opens offline from disk): every solved task as a point of wall time
against error on log axes, each solver's median over the tasks shown as a diamond, check boxes
that filter by family, solver and machine, and a tooltip on hover that names the task (problem,
solver, seed, error, time, status, machine). The script is rodbench's own, a few dozen lines of
plain JavaScript drawing SVG, so the page needs no library.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import matplotlib.colors
import pandas as pd

from rodbench.report.pooling import machine_names, machines
from rodbench.report.units import time_label

INTERACTIVE_DIR = "interactive"

_PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>__TITLE__</title>
<style>
body { font-family: system-ui, sans-serif; margin: 1em; color: #222; display: flex; gap: 1em; }
#filters { width: 300px; font-size: 0.8em; max-height: 95vh; overflow-y: auto; }
#filters fieldset { margin-bottom: 0.6em; } #filters label { display: block; }
#tip { position: absolute; pointer-events: none; background: #fff; border: 1px solid #888;
       padding: 0.3em 0.5em; font-size: 0.8em; display: none; white-space: pre; }
svg text { font-size: 11px; } .count { color: #555; font-size: 0.85em; }
</style></head><body>
<div id="filters"><h3>__TITLE__</h3><p class="count" id="count"></p></div>
<div><svg id="plot" width="1000" height="720"></svg></div><div id="tip"></div>
<script>
const DATA = __DATA__;
const COLORS = __COLORS__;
const XLABEL = __XLABEL__;
const W = 1000, H = 720, M = {l: 70, r: 20, t: 20, b: 50};
const keys = ["family", "label", "machine"], names = {family: "Families", label: "Solvers",
  machine: "Machines"};
const shown = {};
const filters = document.getElementById("filters");
for (const key of keys) {
  const values = [...new Set(DATA.map(d => d[key]))].sort();
  shown[key] = new Set(values);
  const box = document.createElement("fieldset");
  box.innerHTML = "<legend>" + names[key] + "</legend>";
  const all = document.createElement("label");
  all.innerHTML = "<input type=checkbox checked> all";
  all.firstChild.onchange = e => { box.querySelectorAll("input.v").forEach(i => {
    i.checked = e.target.checked; }); shown[key] = new Set(e.target.checked ? values : []);
    draw(); };
  box.appendChild(all);
  for (const v of values) {
    const row = document.createElement("label");
    const swatch = key === "label" ? "<span style='color:" + COLORS[v] + "'>&#9679;</span> " : "";
    row.innerHTML = "<input class=v type=checkbox checked> " + swatch + v;
    row.firstChild.onchange = e => { e.target.checked ? shown[key].add(v) : shown[key].delete(v);
      draw(); };
    box.appendChild(row);
  }
  filters.appendChild(box);
}
const log = Math.log10, svg = document.getElementById("plot"), tip = document.getElementById("tip");
function el(name, attrs, parent) {
  const e = document.createElementNS("http://www.w3.org/2000/svg", name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  (parent || svg).appendChild(e); return e;
}
function median(xs) { const s = [...xs].sort((a, b) => a - b), n = s.length;
  return n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2; }
function hover(e, text) { tip.style.display = "block"; tip.textContent = text;
  tip.style.left = (e.pageX + 12) + "px"; tip.style.top = (e.pageY + 12) + "px"; }
function draw() {
  svg.innerHTML = "";
  const pts = DATA.filter(d => keys.every(k => shown[k].has(d[k])));
  document.getElementById("count").textContent =
    pts.length + " of " + DATA.length + " solved tasks shown";
  if (!pts.length) return;
  const xs = pts.map(d => log(d.time)), ys = pts.map(d => log(d.error));
  const x0 = Math.floor(Math.min(...xs)), x1 = Math.ceil(Math.max(...xs) + 1e-9);
  const y0 = Math.floor(Math.min(...ys)), y1 = Math.ceil(Math.max(...ys) + 1e-9);
  const X = v => M.l + (log(v) - x0) / Math.max(x1 - x0, 1) * (W - M.l - M.r);
  const Y = v => H - M.b - (log(v) - y0) / Math.max(y1 - y0, 1) * (H - M.t - M.b);
  for (let p = x0; p <= x1; p++) { el("line", {x1: X(10 ** p), x2: X(10 ** p), y1: M.t,
    y2: H - M.b, stroke: "#eee"}); el("text", {x: X(10 ** p), y: H - M.b + 16,
    "text-anchor": "middle"}).textContent = "1e" + p; }
  for (let p = y0; p <= y1; p++) { el("line", {x1: M.l, x2: W - M.r, y1: Y(10 ** p),
    y2: Y(10 ** p), stroke: "#eee"}); el("text", {x: M.l - 6, y: Y(10 ** p) + 4,
    "text-anchor": "end"}).textContent = "1e" + p; }
  el("text", {x: (W + M.l) / 2, y: H - 10, "text-anchor": "middle"}).textContent = XLABEL;
  el("text", {x: 16, y: (H - M.b) / 2, transform: "rotate(-90 16 " + (H - M.b) / 2 + ")",
    "text-anchor": "middle"}).textContent = "error (eq. 7)";
  for (const d of pts) {
    const c = el("circle", {cx: X(d.time), cy: Y(d.error), r: 3.5, fill: COLORS[d.label],
      "fill-opacity": 0.55});
    c.onmousemove = e => hover(e, d.problem + "\\n" + d.label + ", seed " + d.repeat +
      "\\nerror " + d.error.toExponential(2) + ", time " + d.time.toPrecision(3) +
      "\\n" + d.status + ", " + d.machine);
    c.onmouseleave = () => { tip.style.display = "none"; };
  }
  for (const label of [...new Set(pts.map(d => d.label))]) {
    const mine = pts.filter(d => d.label === label);
    const mx = median(mine.map(d => d.time)), my = median(mine.map(d => d.error));
    const cx = X(mx), cy = Y(my);
    const m = el("path", {d: `M${cx},${cy - 8}L${cx + 8},${cy}L${cx},${cy + 8}L${cx - 8},${cy}Z`,
      fill: COLORS[label], stroke: "#000"});
    m.onmousemove = e => hover(e, label + ": median over " + mine.length +
      " solved tasks\\nerror " + my.toExponential(2) + ", time " + mx.toPrecision(3));
    m.onmouseleave = () => { tip.style.display = "none"; };
  }
}
draw();
</script></body></html>
"""


def _json(value: object) -> str:
    """JSON safe inside a ``<script>`` element."""
    return json.dumps(value).replace("</", "<\\/")


def page_data(frame: pd.DataFrame) -> list[dict]:
    """The solved tasks of ``frame`` as the page's points."""
    names = machine_names(frame)
    by_machine = machines(frame)
    points = []
    for (_, row), machine in zip(frame.iterrows(), by_machine, strict=True):
        error, time = float(row["score"]), float(row["wall_time_s"])
        if not (row["solved"] and math.isfinite(error) and math.isfinite(time) and time > 0):
            continue
        points.append({"problem": str(row["problem"]), "family": str(row["family"]),
                       "label": str(row["label"]), "machine": names[machine],
                       "repeat": int(row["repeat"]) if pd.notna(row["repeat"]) else 0,
                       "status": str(row["status"]), "error": max(error, 1e-17), "time": time})
    return points


def write_interactive(out: Path, title: str, frame: pd.DataFrame,
                      palette: dict[str, tuple]) -> Path:
    """Write ``out/interactive/index.html``; returns its path."""
    folder = out / INTERACTIVE_DIR
    folder.mkdir(parents=True, exist_ok=True)
    colors = {label: matplotlib.colors.to_hex(color) for label, color in palette.items()}
    page = (_PAGE.replace("__TITLE__", title.replace("<", "&lt;"))
            .replace("__DATA__", _json(page_data(frame)))
            .replace("__COLORS__", _json(colors))
            .replace("__XLABEL__", _json(time_label())))
    path = folder / "index.html"
    path.write_text(page)
    return path
