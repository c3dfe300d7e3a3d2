/* sprung — cli/commands.h: the commands that run the bundled robots (drop, walk) and the paper
 * studies (study), and the figure writer they share. They use the CLI's shared pieces (cli.h)
 * and libsprung_models. */
#ifndef SPRUNG_CLI_COMMANDS_H
#define SPRUNG_CLI_COMMANDS_H

#include "cli.h"
#include "sprung/analysis/plot.h"
#include "sprung/robots/robots.h"

int cmd_drop(int argc, char** argv);
void help_drop(FILE* out);
/// `sprung drop MODEL.urdf --height H`: drop any robot (cli/cmd_drop_urdf.c)
int cmd_drop_urdf(int argc, char** argv);
void help_drop_urdf(FILE* out);
int cmd_walk(int argc, char** argv);
void help_walk(FILE* out);
int cmd_study(int argc, char** argv);
void help_study(FILE* out);

// figures (cli/figure.c): --plot FILE.svg|FILE.pdf, --figure-width single|double|MM
/// The plot group of drop and walk: --plot FILE (checked when given), --figure-width.
typedef struct {
  const char* path;
  double width_mm;
} CliPlotOpts;
extern const CliOpt cli_plot_group[];
/// Write the figure as SVG or PDF by the path's ending; width_mm applies to PDF. 0 or -1
/// (after an error naming the file).
int cli_plot(const char* path, const char* title, const sprPanel* panels, int npanels, double width_mm);
/// Check a --plot path's ending (.svg, .pdf; PDF needs cairo); prints the error and returns -1.
int cli_plot_check(const char* path);
/// Parse --figure-width: single (88 mm), double (180 mm) or a width with unit (e.g. 120mm).
int cli_figure_width(const char* text, double* width_mm);
/// The studies' figures: an SVG file, and beside it (same name, .pdf) a PDF width_mm wide once
/// cli_study_pdf(width_mm > 0) was called (the studies' --pdf option).
void cli_study_pdf(double width_mm);
sprStatus cli_study_figure(const char* svg_path, const char* title, const sprPanel* panels, int npanels);

#endif
