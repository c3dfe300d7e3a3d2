/* sprung — analysis/plot.c: line charts (see include/sprung/analysis/plot.h). One layout and one
 * drawing routine; two backends draw its lines and text: SVG text, and cairo for PDF. Axes get
 * "nice" ticks; the legend is measured so that no label is cut. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef SPRUNG_HAVE_CAIRO
#include <cairo-pdf.h>
#include <cairo.h>
#endif

#include "sprung/analysis/plot.h"
#include "svg_number.h"

static const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                      "#9467bd", "#8c564b", "#e377c2", "#17becf"};
#define MINUS "\xe2\x88\x92" // U+2212, the typographic minus sign

// ------------------------------------------------------------------ backends
typedef struct Canvas Canvas;
struct Canvas {
  void (*path)(Canvas*, const double* xy, int n, const char* color, double width, int dashed);
  void (*rect)(Canvas*, double x, double y, double w, double h, const char* stroke, const char* fill);
  // anchor 0: start, 1: middle, 2: end; vertical: rotated -90 degrees about (x, y)
  void (*text)(Canvas*, double x, double y, const char* s, double size, int anchor, int bold, int vertical);
  void (*dot)(Canvas*, double x, double y, double r, const char* color);
  double (*width)(Canvas*, const char* s, double size);
  FILE* f;
  void* cr;
  double unit; // drawing units per output pixel (the column width of the min/max reduction)
};

static void svg_esc(FILE* f, const char* s) {
  for (; s && *s; s++) {
    if (*s == '<')
      fputs("&lt;", f);
    else if (*s == '>')
      fputs("&gt;", f);
    else if (*s == '&')
      fputs("&amp;", f);
    else if (*s == '"')
      fputs("&quot;", f);
    else
      fputc(*s, f);
  }
}

static void svg_path(Canvas* c, const double* xy, int n, const char* color, double width, int dashed) {
  fprintf(c->f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%.2g\" stroke-linejoin=\"round\"%s points=\"",
          color, width, dashed ? " stroke-dasharray=\"6,3\"" : "");
  for (int i = 0; i < n; i++) { // "%.1f,%.1f " per point
    char b[72];
    const int k = spr__svg_f1(b, xy[2 * i]), k2 = k < 0 ? -1 : spr__svg_f1(b + k + 1, xy[2 * i + 1]);
    if (k2 < 0) {
      fprintf(c->f, "%.1f,%.1f ", xy[2 * i], xy[2 * i + 1]);
      continue;
    }
    b[k] = ',';
    b[k + 1 + k2] = ' ';
    fwrite(b, 1, (size_t)(k + k2 + 2), c->f);
  }
  fputs("\"/>\n", c->f);
}

static void svg_rect(Canvas* c, double x, double y, double w, double h, const char* stroke, const char* fill) {
  fprintf(c->f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\" stroke=\"%s\"/>\n", x, y, w, h,
          fill ? fill : "none", stroke ? stroke : "none");
}

static void svg_text(Canvas* c, double x, double y, const char* s, double size, int anchor, int bold, int vertical) {
  static const char* const an[3] = {"start", "middle", "end"};
  if (vertical)
    fprintf(c->f, "<text transform=\"translate(%.1f,%.1f) rotate(-90)\"", x, y);
  else
    fprintf(c->f, "<text x=\"%.1f\" y=\"%.1f\"", x, y);
  fprintf(c->f, " font-size=\"%.3g\" text-anchor=\"%s\"%s>", size, an[anchor], bold ? " font-weight=\"bold\"" : "");
  svg_esc(c->f, s);
  fputs("</text>\n", c->f);
}

static void svg_dot(Canvas* c, double x, double y, double r, const char* color) {
  fprintf(c->f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.2g\" fill=\"%s\" stroke=\"white\" stroke-width=\"0.8\"/>\n", x,
          y, r, color);
}

// SVG has no font metrics at write time: a generous average advance of sans-serif (0.6 em;
// typical faces average 0.5-0.55 em), so that a measured legend is never too narrow
static double svg_width(Canvas* c, const char* s, double size) {
  (void)c;
  int n = 0;
  for (; s && *s; s++)
    if ((*s & 0xc0) != 0x80) n++; // count UTF-8 characters, not bytes
  return 0.6 * size * n;
}

#ifdef SPRUNG_HAVE_CAIRO
static void cr_color(cairo_t* cr, const char* hex) {
  unsigned v = 0;
  sscanf(hex + 1, "%6x", &v);
  cairo_set_source_rgb(cr, ((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0);
}

static void cr_path(Canvas* c, const double* xy, int n, const char* color, double width, int dashed) {
  cairo_t* cr = c->cr;
  if (n < 1) return;
  cairo_new_path(cr);
  cairo_move_to(cr, xy[0], xy[1]);
  for (int i = 1; i < n; i++) cairo_line_to(cr, xy[2 * i], xy[2 * i + 1]);
  double d[2] = {4 * width, 2 * width};
  cairo_set_dash(cr, d, dashed ? 2 : 0, 0);
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cr_color(cr, color);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
}

static void cr_rect(Canvas* c, double x, double y, double w, double h, const char* stroke, const char* fill) {
  cairo_t* cr = c->cr;
  cairo_rectangle(cr, x, y, w, h);
  if (fill) {
    cr_color(cr, fill);
    if (stroke)
      cairo_fill_preserve(cr);
    else
      cairo_fill(cr);
  }
  if (stroke) {
    cairo_set_line_width(cr, 0.5);
    cr_color(cr, stroke);
    cairo_stroke(cr);
  }
}

static void cr_font(cairo_t* cr, double size, int bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

static void cr_text(Canvas* c, double x, double y, const char* s, double size, int anchor, int bold, int vertical) {
  cairo_t* cr = c->cr;
  cr_font(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s, &e);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (vertical) cairo_rotate(cr, -M_PI / 2);
  cairo_move_to(cr, -0.5 * anchor * e.x_advance, 0);
  cr_color(cr, "#000000");
  cairo_show_text(cr, s);
  cairo_restore(cr);
}

static void cr_dot(Canvas* c, double x, double y, double r, const char* color) {
  cairo_t* cr = c->cr;
  cairo_new_path(cr);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  cr_color(cr, color);
  cairo_fill_preserve(cr);
  cairo_set_line_width(cr, 0.4);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_stroke(cr);
}

static double cr_width(Canvas* c, const char* s, double size) {
  cr_font(c->cr, size, 0);
  cairo_text_extents_t e;
  cairo_text_extents(c->cr, s, &e);
  return e.x_advance;
}
#endif

// ------------------------------------------------------------------ layout
static double nice_step(double range, int target) {
  double raw = range / target;
  double mag = pow(10, floor(log10(raw)));
  double r = raw / mag;
  return (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
}

// a tick label: %g, with U+2212 for every minus sign (also an exponent's)
static void tick_label(char* out, size_t n, double v, double step) {
  char raw[64];
  snprintf(raw, sizeof raw, "%g", fabs(v) < 1e-9 * step ? 0.0 : v);
  size_t k = 0;
  for (const char* p = raw; *p && k + 4 < n; p++) {
    if (*p == '-') {
      memcpy(out + k, MINUS, 3);
      k += 3;
    } else
      out[k++] = *p;
  }
  out[k] = 0;
}

typedef struct {
  double x0, x1, y0, y1, dx, dy; // data ranges and tick steps
  double top, ml, pw, ph;        // panel origin (y), plot area left, width, height
  int legend_below;
  double legend_h; // height of the legend rows below the plot (0 when at the right)
  double height;   // whole panel
} PanelLayout;

typedef struct {
  double W, fs, mr_legend, title_h, H;
} Figure;

static void data_range(const sprPanel* pn, PanelLayout* L) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int s = 0; s < pn->nseries; s++)
    for (int i = 0; i < pn->series[s].n; i++) {
      double x = pn->series[s].x[i], y = pn->series[s].y[i];
      if (!isfinite(x) || !isfinite(y)) continue;
      x0 = fmin(x0, x);
      x1 = fmax(x1, x);
      y0 = fmin(y0, y);
      y1 = fmax(y1, y);
    }
  if (!(x1 > x0)) {
    x0 = isfinite(x0) ? x0 - 0.5 : 0;
    x1 = x0 + 1;
  }
  if (!(y1 > y0)) {
    y0 = isfinite(y0) ? y0 - 1 : 0;
    y1 = y0 + 2;
  }
  L->dy = nice_step(y1 - y0, 5);
  L->dx = nice_step(x1 - x0, 8);
  L->y0 = floor(y0 / L->dy) * L->dy;
  L->y1 = ceil(y1 / L->dy) * L->dy;
  L->x0 = x0;
  L->x1 = x1;
}

static double legend_item_w(Canvas* c, const sprSeries* s, double fs) {
  return 2.2 * fs + c->width(c, s->name ? s->name : "", fs) + fs;
}

// fixed_w > 0: the figure is that wide (PDF); else as wide as plot and legend need (SVG)
static void layout(Canvas* c, Figure* F, PanelLayout* L, const char* title, const sprPanel* panels, int np,
                   double fixed_w, double fs) {
  F->fs = fs;
  F->title_h = title ? 2.2 * fs : 0.6 * fs;
  double legend_w = 0, ml = 0;
  for (int p = 0; p < np; p++) {
    data_range(&panels[p], &L[p]);
    for (int s = 0; s < panels[p].nseries; s++) legend_w = fmax(legend_w, legend_item_w(c, &panels[p].series[s], fs));
    char lab[64];
    for (double v = L[p].y0; v <= L[p].y1 + 1e-9 * L[p].dy; v += L[p].dy) {
      tick_label(lab, sizeof lab, v, L[p].dy);
      ml = fmax(ml, c->width(c, lab, fs));
    }
  }
  ml += 2.2 * fs; // the rotated y label and a gap
  const double mr = 0.8 * fs;
  int below = 0;
  if (fixed_w > 0) {
    F->W = fixed_w;
    below = legend_w > 0.3 * fixed_w; // a narrow figure: legends go under their plots
  } else {
    F->W = ml + 560 + mr + legend_w + fs;
  }
  double pw = F->W - ml - mr - (below ? 0 : legend_w + fs);
  double ph = fixed_w > 0 ? fmin(fmax(0.42 * pw, 70), 160) : 175;
  double y = F->title_h;
  for (int p = 0; p < np; p++) {
    PanelLayout* P = &L[p];
    P->ml = ml;
    P->pw = pw;
    P->ph = ph;
    P->legend_below = below;
    P->legend_h = 0;
    double right_h = 0;
    if (below) { // rows of items
      double x = 0;
      int rows = panels[p].nseries ? 1 : 0;
      for (int s = 0; s < panels[p].nseries; s++) {
        double w = legend_item_w(c, &panels[p].series[s], fs);
        if (x > 0 && x + w > pw) {
          rows++;
          x = 0;
        }
        x += w;
      }
      P->legend_h = rows * 1.4 * fs + (rows ? 0.3 * fs : 0);
    } else {
      right_h = panels[p].nseries * 1.35 * fs;
    }
    P->top = y;
    const double mt = 1.8 * fs, mb = 3.0 * fs;
    P->height = mt + fmax(ph, right_h) + mb + P->legend_h;
    y += P->height;
  }
  F->H = y + 0.4 * fs;
}

// ------------------------------------------------------------------ drawing
// A series' colour; dashed series get a darker shade of it, so that their pattern shows even on
// a coincident solid curve of the same palette colour (a setpoint the motion tracks exactly)
static const char* series_color(const sprSeries* se, int s, char buf[8]) {
  const char* col = kColors[(se->color > 0 ? se->color - 1 : s) % 8];
  if (!(se->style & SPR_SERIES_DASHED)) return col;
  unsigned v = 0;
  sscanf(col + 1, "%6x", &v);
  unsigned r = ((v >> 16) & 255) * 55 / 100, g = ((v >> 8) & 255) * 55 / 100, b = (v & 255) * 55 / 100;
  snprintf(buf, 8, "#%02x%02x%02x", r, g, b);
  return buf;
}

// Append the series' polyline in drawing units; a run of points in one pixel column becomes its
// first, lowest, highest and last point (in time order), so no peak is lost.
static int reduce(const sprSeries* se, int i0, int i1, double (*sx)(const PanelLayout*, double),
                  double (*sy)(const PanelLayout*, double), const PanelLayout* L, double unit, double* xy) {
  int n = 0;
  int i = i0;
  while (i < i1) {
    const double col = floor(sx(L, se->x[i]) / unit);
    int j = i, jmin = i, jmax = i;
    while (j + 1 < i1 && floor(sx(L, se->x[j + 1]) / unit) == col) {
      j++;
      if (se->y[j] < se->y[jmin]) jmin = j;
      if (se->y[j] > se->y[jmax]) jmax = j;
    }
    int idx[4] = {i, jmin < jmax ? jmin : jmax, jmin < jmax ? jmax : jmin, j};
    for (int k = 0; k < 4; k++) {
      if (k > 0 && idx[k] == idx[k - 1]) continue;
      xy[2 * n] = sx(L, se->x[idx[k]]);
      xy[2 * n + 1] = sy(L, se->y[idx[k]]);
      n++;
    }
    i = j + 1;
  }
  return n;
}

static double SX(const PanelLayout* L, double v) { return L->ml + (v - L->x0) / (L->x1 - L->x0) * L->pw; }
// (in draw, L->top is the plot area's top)
static double SY(const PanelLayout* L, double v) { return L->top + L->ph - (v - L->y0) / (L->y1 - L->y0) * L->ph; }

static int draw(Canvas* c, const Figure* F, PanelLayout* L, const char* title, const sprPanel* panels, int np) {
  const double fs = F->fs;
  double* xy = NULL;
  int cap = 0;
  c->rect(c, 0, 0, F->W, F->H, NULL, "#ffffff");
  if (title) c->text(c, F->W / 2, 1.45 * fs, title, 1.2 * fs, 1, 0, 0);
  for (int p = 0; p < np; p++) {
    const sprPanel* pn = &panels[p];
    PanelLayout P = L[p];
    const double mt = 1.8 * fs;
    P.top += mt; // SX/SY take the plot area's top
    const double px = P.ml, py = P.top, pw = P.pw, ph = P.ph;
    char lab[64];
    for (double v = P.y0; v <= P.y1 + 1e-9 * P.dy; v += P.dy) {
      double g[4] = {px, SY(&P, v), px + pw, SY(&P, v)};
      c->path(c, g, 2, "#dddddd", 0.5 * fs / 12 + 0.3, 0);
      tick_label(lab, sizeof lab, v, P.dy);
      c->text(c, px - 0.4 * fs, SY(&P, v) + 0.35 * fs, lab, fs, 2, 0, 0);
    }
    for (double v = ceil(P.x0 / P.dx) * P.dx; v <= P.x1 + 1e-9 * P.dx; v += P.dx) {
      tick_label(lab, sizeof lab, v, P.dx);
      c->text(c, SX(&P, v), py + ph + 1.25 * fs, lab, fs, 1, 0, 0);
    }
    if (pn->title) c->text(c, px, py - 0.6 * fs, pn->title, fs, 0, 1, 0);
    if (pn->xlabel) c->text(c, px + pw / 2, py + ph + 2.6 * fs, pn->xlabel, fs, 1, 0, 0);
    if (pn->ylabel) c->text(c, px - P.ml + 1.0 * fs, py + ph / 2, pn->ylabel, fs, 1, 0, 1);
    // solid series first, dashed on top
    for (int pass = 0; pass < 2; pass++)
      for (int s = 0; s < pn->nseries; s++) {
        const sprSeries* se = &pn->series[s];
        if (((se->style & SPR_SERIES_DASHED) != 0) != pass) continue;
        char cb[8];
        const char* col = series_color(se, s, cb);
        if (4 * se->n > cap) {
          cap = 4 * se->n;
          double* nx = realloc(xy, (size_t)cap * 2 * sizeof(double));
          if (!nx) {
            free(xy);
            return -1;
          }
          xy = nx;
        }
        const double lw = (pass ? 1.4 : 1.1) * fs / 8.0;
        for (int i = 0; i < se->n;) { // the finite runs
          while (i < se->n && !(isfinite(se->x[i]) && isfinite(se->y[i]))) i++;
          int j = i;
          while (j < se->n && isfinite(se->x[j]) && isfinite(se->y[j])) j++;
          if (j > i) {
            int n = reduce(se, i, j, SX, SY, &P, c->unit, xy);
            if (n == 1)
              c->dot(c, xy[0], xy[1], 0.9 * lw, col);
            else
              c->path(c, xy, n, col, lw, (se->style & SPR_SERIES_DASHED));
          }
          i = j;
        }
        if ((se->style & SPR_SERIES_MARKERS))
          for (int i = 0; i < se->n; i++)
            if (isfinite(se->x[i]) && isfinite(se->y[i])) c->dot(c, SX(&P, se->x[i]), SY(&P, se->y[i]), 0.3 * fs, col);
      }
    c->rect(c, px, py, pw, ph, "#444444", NULL);
    // legend
    double lx = px + pw + fs, ly = py + 0.9 * fs;
    if (P.legend_below) {
      lx = px;
      ly = py + ph + 3.0 * fs + 0.9 * fs;
    }
    for (int s = 0; s < pn->nseries; s++) {
      const sprSeries* se = &pn->series[s];
      char cb[8];
      const char* col = series_color(se, s, cb);
      double w = legend_item_w(c, se, fs);
      if (P.legend_below && lx > px && lx + w > px + pw) {
        lx = px;
        ly += 1.4 * fs;
      }
      double seg[4] = {lx, ly - 0.3 * fs, lx + 1.8 * fs, ly - 0.3 * fs};
      c->path(c, seg, 2, col, 1.6 * fs / 8.0, (se->style & SPR_SERIES_DASHED));
      if ((se->style & SPR_SERIES_MARKERS)) c->dot(c, lx + 0.9 * fs, ly - 0.3 * fs, 0.3 * fs, col);
      c->text(c, lx + 2.2 * fs, ly, se->name ? se->name : "", fs, 0, 0, 0);
      if (P.legend_below)
        lx += w;
      else
        ly += 1.35 * fs;
    }
  }
  free(xy);
  return 0;
}

sprStatus spr_plot_svg(const char* path, const char* title, const sprPanel* panels, int npanels) {
  if (!path || npanels < 1 || !panels) return SPR_ERR_INVALID;
  PanelLayout* L = calloc((size_t)npanels, sizeof *L);
  if (!L) return SPR_ERR_NOMEM;
  FILE* f = fopen(path, "w");
  if (!f) {
    free(L);
    return SPR_ERR_IO;
  }
  Canvas c = {svg_path, svg_rect, svg_text, svg_dot, svg_width, f, NULL, 1.0};
  Figure F;
  layout(&c, &F, L, title, panels, npanels, 0, 12);
  fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\">\n",
          ceil(F.W), ceil(F.H));
  int bad = draw(&c, &F, L, title, panels, npanels);
  fputs("</svg>\n", f);
  free(L);
  if (ferror(f)) bad = 1;
  if (fclose(f) != 0) bad = 1;
  return bad ? SPR_ERR_IO : SPR_OK;
}

int spr_plot_pdf_available(void) {
#ifdef SPRUNG_HAVE_CAIRO
  return 1;
#else
  return 0;
#endif
}

sprStatus spr_plot_pdf(const char* path, const char* title, const sprPanel* panels, int npanels, double width_mm) {
  if (!path || npanels < 1 || !panels || !(width_mm >= 40 && width_mm <= 500)) return SPR_ERR_INVALID;
#ifdef SPRUNG_HAVE_CAIRO
  PanelLayout* L = calloc((size_t)npanels, sizeof *L);
  if (!L) return SPR_ERR_NOMEM;
  const double W = width_mm / 25.4 * 72; // pt
  const double fs = width_mm < 120 ? 7 : 8;
  // measure with a scratch surface, then draw on a page of the measured height
  cairo_surface_t* scratch = cairo_pdf_surface_create_for_stream(NULL, NULL, W, W);
  cairo_t* cr = cairo_create(scratch);
  Canvas c = {cr_path, cr_rect, cr_text, cr_dot, cr_width, NULL, cr, 0.25}; // 0.25 pt: ~1200 dpi
  Figure F;
  layout(&c, &F, L, title, panels, npanels, W, fs);
  cairo_destroy(cr);
  cairo_surface_destroy(scratch);
  cairo_surface_t* surf = cairo_pdf_surface_create(path, W, F.H);
  sprStatus st = SPR_OK;
  if (cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) {
    st = SPR_ERR_IO;
  } else {
    cr = cairo_create(surf);
    c.cr = cr;
    if (draw(&c, &F, L, title, panels, npanels)) st = SPR_ERR_NOMEM;
    cairo_show_page(cr);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) st = SPR_ERR_IO;
    cairo_destroy(cr);
    cairo_surface_finish(surf);
    if (cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) st = SPR_ERR_IO;
  }
  cairo_surface_destroy(surf);
  free(L);
  return st;
#else
  (void)title;
  return SPR_ERR_INVALID;
#endif
}
