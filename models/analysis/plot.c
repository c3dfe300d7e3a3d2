/* sprung — analysis/plot.c: SVG line charts (see include/sprung/plot.h). Axes get "nice" ticks;
 * every series has its colour and a legend entry; NAN gaps break lines. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sprung/models/plot.h"

static const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

static double nice_step(double range, int target) {
  double raw = range / target;
  double mag = pow(10, floor(log10(raw)));
  double r = raw / mag;
  return (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
}

static void esc(FILE* f, const char* s) {
  for (; s && *s; s++) {
    if (*s == '<') fputs("&lt;", f);
    else if (*s == '>') fputs("&gt;", f);
    else if (*s == '&') fputs("&amp;", f);
    else fputc(*s, f);
  }
}

sprStatus spr_plot_svg(const char* path, const char* title, const sprPanel* panels, int npanels) {
  if (!path || npanels < 1 || !panels) return SPR_ERR_INVALID;
  FILE* f = fopen(path, "w");
  if (!f) return SPR_ERR_IO;
  const double W = 760, H = 250, top = title ? 40 : 10, ml = 70, mr = 160, mt = 30, mb = 45;
  fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" font-size=\"12\">\n",
          W, top + H * npanels);
  fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
  if (title) {
    fprintf(f, "<text x=\"%.0f\" y=\"24\" font-size=\"15\" text-anchor=\"middle\">", W / 2);
    esc(f, title);
    fputs("</text>\n", f);
  }
  for (int p = 0; p < npanels; p++) {
    const sprPanel* pn = &panels[p];
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (int s = 0; s < pn->nseries; s++)
      for (int i = 0; i < pn->series[s].n; i++) {
        double x = pn->series[s].x[i], y = pn->series[s].y[i];
        if (!isfinite(x) || !isfinite(y)) continue;
        x0 = fmin(x0, x); x1 = fmax(x1, x); y0 = fmin(y0, y); y1 = fmax(y1, y);
      }
    if (!(x1 > x0)) { x0 = 0; x1 = 1; }
    if (!(y1 > y0)) { y0 = isfinite(y0) ? y0 - 1 : 0; y1 = y0 + 2; }
    double dy = nice_step(y1 - y0, 5), dx = nice_step(x1 - x0, 8);
    y0 = floor(y0 / dy) * dy;
    y1 = ceil(y1 / dy) * dy;
    const double oy = top + H * p, px = ml, py = oy + mt, pw = W - ml - mr, ph = H - mt - mb;
#define SX(v) (px + ((v) - x0) / (x1 - x0) * pw)
#define SY(v) (py + ph - ((v) - y0) / (y1 - y0) * ph)
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#444\"/>\n", px, py, pw, ph);
    for (double v = y0; v <= y1 + 1e-9 * dy; v += dy) {
      fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>", px, px + pw, SY(v), SY(v));
      fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n", px - 5, SY(v) + 4, fabs(v) < 1e-12 * dy ? 0.0 : v);
    }
    for (double v = ceil(x0 / dx) * dx; v <= x1 + 1e-9 * dx; v += dx)
      fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", SX(v), py + ph + 15, fabs(v) < 1e-12 * dx ? 0.0 : v);
    if (pn->title) {
      fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-weight=\"bold\">", px, py - 8);
      esc(f, pn->title);
      fputs("</text>\n", f);
    }
    if (pn->xlabel) {
      fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", px + pw / 2, py + ph + 33);
      esc(f, pn->xlabel);
      fputs("</text>\n", f);
    }
    if (pn->ylabel) {
      fprintf(f, "<text transform=\"translate(%.1f,%.1f) rotate(-90)\" text-anchor=\"middle\">", px - 52, py + ph / 2);
      esc(f, pn->ylabel);
      fputs("</text>\n", f);
    }
    for (int s = 0; s < pn->nseries; s++) {
      const sprSeries* se = &pn->series[s];
      const char* col = kColors[(se->color > 0 ? se->color - 1 : s) % 8];
      int open = 0;
      for (int i = 0; i < se->n; i++) {
        double x = se->x[i], y = se->y[i];
        if (!isfinite(x) || !isfinite(y)) {
          if (open) fputs("\"/>\n", f);
          open = 0;
          continue;
        }
        if (!open) {
          fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s points=\"", col,
                  se->dashed ? " stroke-dasharray=\"5,3\"" : "");
          open = 1;
        }
        fprintf(f, "%.1f,%.1f ", SX(x), SY(y));
      }
      if (open) fputs("\"/>\n", f);
      double ly = py + 12 + 16 * s;
      fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"2\"%s/>", px + pw + 10,
              px + pw + 30, ly, ly, col, se->dashed ? " stroke-dasharray=\"5,3\"" : "");
      fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">", px + pw + 35, ly + 4);
      esc(f, se->name ? se->name : "");
      fputs("</text>\n", f);
    }
#undef SX
#undef SY
  }
  fputs("</svg>\n", f);
  return fclose(f) == 0 ? SPR_OK : SPR_ERR_IO;
}
