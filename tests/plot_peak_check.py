#!/usr/bin/env python3
"""sprung tests — plot_peak_check.py: the highest point of a curve in an SVG figure of spr_plot_svg
against the largest value of a trace column (an independent record of the same run, every step).
usage: plot_peak_check.py FIG.svg PANEL COLOR TRACE.csv COLUMN   (PANEL counts from 1)
Prints both values; exit 1 if they differ by more than one pixel's worth of the axis."""
import re
import sys

svg_path, panel, color, csv_path, column = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
svg = open(svg_path, encoding="utf-8").read()
# each panel ends with its frame: the curves of panel k lie between frames k-1 and k
frames = [m for m in re.finditer(r'<rect x="([\d.]+)" y="([\d.]+)" width="([\d.]+)" height="([\d.]+)" fill="none" stroke="#444444"/>', svg)]
fr = frames[panel - 1]
top, height = float(fr.group(2)), float(fr.group(4))
start = frames[panel - 2].end() if panel > 1 else 0
body = svg[start:fr.start()]
# the y tick labels of the panel: right-aligned numbers (U+2212 is the minus sign)
ticks = []
for m in re.finditer(r'<text x="[\d.]+" y="([\d.]+)" font-size="[\d.]+" text-anchor="end">([^<]+)</text>', body):
    y, v = float(m.group(1)), m.group(2).replace("\u2212", "-")
    try:
        ticks.append((y, float(v)))
    except ValueError:
        pass
# each label belongs to a grid line (drawn just before it) at the value's exact height
grid = [float(m.group(1)) for m in re.finditer(r'<polyline fill="none" stroke="#dddddd"[^>]*points="[\d.]+,([\d.]+) ', body)]
assert len(grid) == len(ticks), "grid lines and tick labels do not pair up"
(y0, v0), (y1, v1) = (grid[0], ticks[0][1]), (grid[-1], ticks[-1][1])
per_px = (v1 - v0) / (y1 - y0)
# the curve: the first polyline of that colour inside the frame (the previous panel's legend
# is drawn after its frame, so it is in this stretch of the file too)
ymin = None
for m in re.finditer(r'<polyline fill="none" stroke="%s"[^>]*points="([^"]+)"' % color, body):
    ys = [float(p.split(",")[1]) for p in m.group(1).split()]
    if all(top - 0.1 <= y <= top + height + 0.1 for y in ys):
        ymin = min(ys)
        break
plot_max = v0 + (ymin - y0) * per_px
rows = [l for l in open(csv_path) if not l.startswith("#")]
idx = rows[0].rstrip("\n").split(",").index(column)
trace_max = max(float(r.split(",")[idx]) for r in rows[1:])
tol = abs(per_px) * 1.0
print("plot max %.1f, trace max %.1f (one pixel = %.2f)" % (plot_max, trace_max, abs(per_px)))
sys.exit(0 if abs(plot_max - trace_max) <= tol else 1)
