/* sprung — models/cli/figure.c: the commands' --plot (SVG or PDF by the file's ending) and
 * --figure-width options. */
#include <math.h>
#include <string.h>

#include "models_cli.h"

static int ends_with(const char* s, const char* tail) {
  size_t n = strlen(s), m = strlen(tail);
  return n >= m && strcmp(s + n - m, tail) == 0;
}

int cli_plot_check(const char* path) {
  if (ends_with(path, ".pdf")) {
    if (!spr_plot_pdf_available()) {
      cli_error("--plot %s: this sprung was built without cairo, so PDF is unavailable (install libcairo2-dev "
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
  if (!strcmp(text, "single")) *width_mm = SPR_FIGURE_SINGLE;
  else if (!strcmp(text, "double")) *width_mm = SPR_FIGURE_DOUBLE;
  else {
    double m;
    if (cli_number("--figure-width", text, "m", &m)) return -1;
    *width_mm = 1e3 * m;
  }
  if (!(*width_mm >= 40 && *width_mm <= 500)) {
    cli_error("--figure-width must be single (88 mm), double (180 mm) or a width within 40-500 mm (got '%s')", text);
    return -1;
  }
  return 0;
}

int cli_plot(const char* path, const char* title, const sprPanel* panels, int npanels, double width_mm) {
  sprStatus st = ends_with(path, ".pdf") ? spr_plot_pdf(path, title, panels, npanels, width_mm)
                                         : spr_plot_svg(path, title, panels, npanels);
  if (st != SPR_OK) {
    cli_error("writing '%s' failed%s", path, st == SPR_ERR_INVALID && !spr_plot_pdf_available() ? " (no PDF: built without cairo)" : "");
    return -1;
  }
  return 0;
}
