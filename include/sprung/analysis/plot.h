/** @file
 * sprung — analysis/plot.h: line charts for the studies' figures, as SVG (no dependencies) or as PDF
 * (through cairo, when sprung was built with it) at a journal's column width.
 *
 * Every series has its colour and a legend entry; NAN values break a line; dashed series are
 * drawn after the solid ones (so a dashed setpoint stays visible on a coincident solid curve);
 * a series with more points than pixel columns is drawn with the first, lowest, highest and last
 * point of each column, so every peak shows; tick labels use a real minus sign (U+2212).
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_PLOT_H
#define SPRUNG_PLOT_H

#include "../base.h"

/// One curve of a panel.
typedef struct sprSeries {
  const char* name; ///< legend entry (UTF-8; shown whole: the legend widens to fit it)
  const double* x;  ///< (n)
  const double* y;  ///< (n); NAN values break the line
  int n;            ///< number of points
  int style;        ///< sprSeriesStyle bits: 0 solid, SPR_SERIES_DASHED, | SPR_SERIES_MARKERS
  int color;        ///< 0: by position in the panel; k > 0: the k-th palette colour
} sprSeries;

/// Style bits of a sprSeries.
typedef enum sprSeriesStyle {
  SPR_SERIES_DASHED = 1,  ///< draw dashed (e.g. a reference or desired value)
  SPR_SERIES_MARKERS = 2, ///< a dot on every point (a curve of a few measured points)
} sprSeriesStyle;

/// One chart: axes, labels and its curves.
typedef struct sprPanel {
  const char* title;       ///< shown above the chart (may be NULL)
  const char* xlabel;      ///< x axis label, with its unit
  const char* ylabel;      ///< y axis label, with its unit
  const sprSeries* series; ///< (nseries) the curves
  int nseries;             ///< number of curves
} sprPanel;

/// Figure widths for spr_plot_pdf, mm: one column and two columns of a two-column journal page.
#define SPR_FIGURE_SINGLE 88.0
/// Two columns, mm (see SPR_FIGURE_SINGLE).
#define SPR_FIGURE_DOUBLE 180.0

/// Write panels stacked vertically into one SVG file. SPR_ERR_IO if the file cannot be written.
SPR_API sprStatus spr_plot_svg(const char* path, const char* title, const sprPanel* panels, int npanels);
/// The same figure as a one-page PDF, width_mm wide (e.g. SPR_FIGURE_SINGLE; fonts 7 pt at one
/// column, 8 pt wider). SPR_ERR_IO if the file cannot be written; SPR_ERR_INVALID if sprung was
/// built without cairo (spr_plot_pdf_available() == 0) or width_mm is not within 40-500 mm.
SPR_API sprStatus spr_plot_pdf(const char* path, const char* title, const sprPanel* panels, int npanels,
                               double width_mm);
/// 1 if spr_plot_pdf can write PDF (sprung built with cairo), else 0.
SPR_API int spr_plot_pdf_available(void);

#endif
