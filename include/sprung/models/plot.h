/* sprung — plot.h: small SVG line charts for the studies' figures (no dependencies).
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_PLOT_H
#define SPRUNG_PLOT_H

#include "../base.h"

typedef struct sprSeries {
  const char* name;  ///< legend entry
  const double* x;   ///< (n)
  const double* y;   ///< (n); NAN values break the line
  int n;
  int dashed;        ///< draw dashed (e.g. a reference or desired value)
  int color;         ///< 0: by position in the panel; k > 0: the k-th palette colour
} sprSeries;

typedef struct sprPanel {
  const char* title;
  const char* xlabel;
  const char* ylabel;
  const sprSeries* series;
  int nseries;
} sprPanel;

/// Write panels stacked vertically into one SVG file. SPR_ERR_IO if the file cannot be written.
SPR_API sprStatus spr_plot_svg(const char* path, const char* title, const sprPanel* panels, int npanels);

#endif
