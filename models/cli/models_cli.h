/* sprung — models/cli/models_cli.h: the commands of the models layer (drop, walk, study) and
 * the studies they run. They use the CLI's shared pieces (cli/cli.h) and libsprung_models. */
#ifndef SPRUNG_MODELS_CLI_H
#define SPRUNG_MODELS_CLI_H

#include "cli.h"
#include "sprung/models/plot.h"
#include "sprung/models/robots.h"

int cmd_drop(int argc, char** argv);
void help_drop(FILE* out);
int cmd_walk(int argc, char** argv);
void help_walk(FILE* out);
int cmd_study(int argc, char** argv);
void help_study(FILE* out);
int study_seed000(int argc, char** argv);
int study_seed001(int argc, char** argv);
int study_seed002(int argc, char** argv);
int study_seed003(int argc, char** argv);
/// `study seed003 --sensitivity`: seed 003's unpublished choices (all, or the one named `only`)
/// over their values against the default model base; critical: also the critical heights.
int study_seed003_sensitivity(const sprBioBipedParams* base, const char* dir, const char* only, int critical, int fresh,
                              int jobs);

// figures (models/cli/figure.c): --plot FILE.svg|FILE.pdf, --figure-width single|double|MM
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
