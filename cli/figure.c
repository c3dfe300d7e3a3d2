/* sprung — cli/figure.c: the commands' --plot (SVG or PDF by the file's ending) and
 * --figure-width options. */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "commands.h"
#include "sprung/file.h"

static int ends_with(const char* s, const char* tail) {
  size_t n = strlen(s), m = strlen(tail);
  return n >= m && strcmp(s + n - m, tail) == 0;
}

int cli_plot_check(const char* path) {
  if (ends_with(path, ".pdf")) {
    if (!spr_plot_pdf_available()) {
      cli_error(
          "--plot %s: this sprung was built without cairo, so PDF is unavailable (install libcairo2-dev "
          "and reconfigure; or write .svg)",
          path);
      return -1;
    }
    return 0;
  }
  if (ends_with(path, ".svg")) return 0;
  cli_error("--plot %s: the file must end in .svg or .pdf", path);
  return -1;
}

int cli_figure_width(const char* text, double* width_mm) {
  if (!strcmp(text, "single"))
    *width_mm = SPR_FIGURE_SINGLE;
  else if (!strcmp(text, "double"))
    *width_mm = SPR_FIGURE_DOUBLE;
  else {
    double m;
    char msg[128];
    *width_mm = spr_parse_quantity(text, "m", &m, msg, sizeof msg) == SPR_OK ? 1e3 * m : NAN;
  }
  if (!(*width_mm >= 40 && *width_mm <= 500)) {
    cli_error("--figure-width must be single (88 mm), double (180 mm) or a width within 40-500 mm (got '%s')", text);
    return -1;
  }
  return 0;
}

static int parse_plot(const CliOpt* o, const char* v, void* base) {
  (void)o;
  ((CliPlotOpts*)base)->path = v;
  return cli_plot_check(v) ? CLI_USAGE : 0;
}

static int parse_width(const CliOpt* o, const char* v, void* base) {
  (void)o;
  return cli_figure_width(v, &((CliPlotOpts*)base)->width_mm) ? CLI_USAGE : 0;
}

const CliOpt cli_plot_group[] = {{.name = "--plot",
                                  .kind = CLI_OPT_CUSTOM,
                                  .parse = parse_plot,
                                  .meta = "FILE.svg|FILE.pdf",
                                  .help = "plot the run against time (SVG or PDF by the ending)"},
                                 {.name = "--figure-width",
                                  .kind = CLI_OPT_CUSTOM,
                                  .parse = parse_width,
                                  .meta = "single|double|MM",
                                  .help = "PDF width: one column (88 mm), two (180 mm) or a width (e.g. 120mm)",
                                  .dflt = "double"},
                                 {.name = NULL}};

int cli_plot(const char* path, const char* title, const sprPanel* panels, int npanels, double width_mm) {
  // drawn under a temporary name and renamed: a failed plot leaves an existing file as it was
  char err[4400];
  sprAtomicFile* out = spr_atomic_open(path, err, sizeof err);
  if (!out) {
    cli_error("%s", err); // says why (no such folder, ...)
    return -1;
  }
  const char* tmp = spr_atomic_temp_path(out);
  errno = 0;
  sprStatus st = ends_with(path, ".pdf") ? spr_plot_pdf(tmp, title, panels, npanels, width_mm)
                                         : spr_plot_svg(tmp, title, panels, npanels);
  int e = errno;
  if (st != SPR_OK) {
    spr_atomic_abort(out);
    if (st == SPR_ERR_IO)
      cli_error("cannot write the plot '%s': %s", path, e ? strerror(e) : "write error");
    else if (ends_with(path, ".pdf") && !spr_plot_pdf_available())
      cli_error("cannot draw the plot '%s': this sprung was built without cairo (no PDF)", path);
    else
      cli_error("cannot draw the plot '%s': %s (no data to draw?)", path, spr_status_string(st));
    return -1;
  }
  if (spr_atomic_commit(out, err, sizeof err) != SPR_OK) {
    cli_error("%s", err);
    return -1;
  }
  return 0;
}

static double g_study_pdf_mm = 0; // the studies' --pdf width, mm (0: SVG only)

void cli_study_pdf(double width_mm) { g_study_pdf_mm = width_mm; }

sprStatus cli_study_figure(const char* svg_path, const char* title, const sprPanel* panels, int npanels) {
  if (cli_plot(svg_path, title, panels, npanels, 0)) return SPR_ERR_IO;
  if (!(g_study_pdf_mm > 0)) return SPR_OK;
  char pdf[4096];
  size_t n = strlen(svg_path);
  if (n < 4 || n + 1 > sizeof pdf) return SPR_ERR_INVALID;
  memcpy(pdf, svg_path, n - 4);
  memcpy(pdf + n - 4, ".pdf", 5);
  return cli_plot(pdf, title, panels, npanels, g_study_pdf_mm) ? SPR_ERR_IO : SPR_OK;
}
