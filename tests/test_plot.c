/* labels: unit */
/* sprung tests — test_plot.c: the figure writer. A one-sample spike in 100 001 points must reach
 * its pixel (min/max per pixel column), the reduction must bound the points drawn, dashed series
 * come after solid ones, legends fit their longest label, ticks use U+2212, markers are drawn,
 * and the PDF has the requested column width. */
#include "fixtures.h"

#include <stdlib.h>

#include "sprung/analysis/plot.h"
#include "../analysis/svg_number.h"

#define SVG SPRUNG_BINARY_DIR "/test_plot.svg"
#define PDF SPRUNG_BINARY_DIR "/test_plot.pdf"
#define N 100001

static char* slurp(const char* path, long* size) {
  FILE* f = fopen(path, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* s = malloc((size_t)n + 1);
  assert_non_null(s);
  assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
  s[n] = 0;
  fclose(f);
  if (size) *size = n;
  return s;
}

static double *X, *Y, *Z;
static const char* const kLong = "reaction torque -tau of the left knee (N m)"; // 43 characters

static int setup(void** state) {
  (void)state;
  X = malloc(N * sizeof(double));
  Y = malloc(N * sizeof(double));
  Z = malloc(N * sizeof(double));
  for (int i = 0; i < N; i++) {
    X[i] = 1e-4 * i; // 10 s at 0.1 ms
    Y[i] = 100 * sin(X[i]);
    Z[i] = Y[i];
  }
  Y[50001] = 1859; // one sample, 0.1 ms wide: 1/18 of a pixel column
  return 0;
}

static int teardown(void** state) {
  (void)state;
  free(X);
  free(Y);
  free(Z);
  remove(SVG);
  remove(PDF);
  return 0;
}

static void figure(sprSeries* s, sprPanel* p) {
  static const double kx[4] = {4.24, 4.46, 4.94, 5.84}, ky[4] = {-300, -320, -400, -380};
  s[0] = (sprSeries){"q_d (dashed, declared first)", X, Z, N, SPR_SERIES_DASHED, 1};
  s[1] = (sprSeries){kLong, X, Y, N, 0, 1};
  s[2] = (sprSeries){"peaks", kx, ky, 4, SPR_SERIES_MARKERS, 2};
  p[0] = (sprPanel){"spike", "t [s]", "torque [N m]", s, 2};
  p[1] = (sprPanel){"peaks against stiffness", "log10 K", "P [W]", s + 2, 1};
}

// the polylines' coordinates (spr__svg_f1) are printf's "%.1f", digit for digit: exact ties and
// their neighbours one ulp away, random values over twenty decades, signed zeros and tiny
// negatives ("-0.0"), and what is left to printf (NaN, infinities, 1e8 and above)
static void expect_f1(double x) {
  char a[64], b[64];
  const int n = spr__svg_f1(a, x);
  if (n < 0) { // left to printf: only what it must not take
    if (isfinite(x) && fabs(x) < 1e8) fail_msg("%.17g left to printf", x);
    return;
  }
  snprintf(b, sizeof b, "%.1f", x);
  if (strcmp(a, b) != 0 || n != (int)strlen(b)) fail_msg("%.17g: \"%s\" for printf's \"%s\"", x, a, b);
}

static void test_svg_numbers(void** state) {
  (void)state;
  for (int k = -200000; k <= 200000; k++) {
    const double x = k / 20.0; // every multiple of 0.05: the ties and the exact tenths
    expect_f1(x);
    expect_f1(nextafter(x, INFINITY));
    expect_f1(nextafter(x, -INFINITY));
  }
  uint64_t seed = 3;
  for (int i = 0; i < 1000000; i++) {
    const double u = 0.5 * (fx_rand(&seed) + 1.0), e = 20 * fx_rand(&seed) - 10;
    expect_f1((fx_rand(&seed) < 0 ? -1 : 1) * u * pow(10.0, e));
  }
  const double special[] = {
      0.0, -0.0,     1e-300,    -1e-300,    0.04999999999999999, -0.05, 0.15, 0.25, 1e8, 99999999.95, 1e9, -1e15, 1e300,
      NAN, INFINITY, -INFINITY, 123456.789, 4503599627370495.5};
  for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) expect_f1(special[i]);
}

static void test_svg(void** state) {
  (void)state;
  sprSeries s[3];
  sprPanel p[2];
  figure(s, p);
  assert_int_equal(spr_plot_svg(SVG, "test", p, 2), SPR_OK);
  char* svg = slurp(SVG, NULL);
  double W = 0;
  assert_int_equal(sscanf(strstr(svg, "width=\""), "width=\"%lf", &W), 1);
  // the first panel's frame (drawn after its curves): x, y, width, height of the plot area
  const char* fr = strstr(svg, "fill=\"none\" stroke=\"#444444\"");
  assert_non_null(fr);
  while (fr > svg && strncmp(fr, "<rect", 5)) fr--;
  double px, py, pw, ph;
  assert_int_equal(sscanf(fr, "<rect x=\"%lf\" y=\"%lf\" width=\"%lf\" height=\"%lf\"", &px, &py, &pw, &ph), 4);
  // data -100..1859: nice step 500, axis -500..2000 (the layout's closed form)
  const double y_spike = py + ph - (1859.0 + 500) / 2500 * ph;
  // the solid curve: its highest point is the spike's pixel row, and it has at most 4 points per column
  const char* solid = strstr(svg, "<polyline fill=\"none\" stroke=\"#1f77b4\"");
  const char* dashed = strstr(svg, "stroke-dasharray");
  assert_non_null(solid);
  assert_non_null(dashed);
  assert_true(dashed > solid); // the dashed series is drawn on top although declared first
  const char* pts = strstr(solid, "points=\"") + 8;
  const char* end = strchr(pts, '"');
  double ymin = INFINITY;
  int npts = 0;
  for (const char* q = pts; q < end;) {
    double x, y;
    int used;
    if (sscanf(q, "%lf,%lf %n", &x, &y, &used) != 2) break;
    ymin = fmin(ymin, y);
    npts++;
    q += used;
  }
  assert_near(ymin, y_spike, 0.06); // coordinates are written to 0.1 px
  assert_true(npts <= 4 * ((int)pw + 2));
  assert_true(npts > (int)pw); // and it is not decimated to less than a point per column
  // tick labels: U+2212, never an ASCII hyphen before a digit
  assert_contains(svg,
                  ">\xe2\x88\x92"
                  "500</text>");
  assert_null(strstr(svg, ">-5"));
  // the long label: shown whole, and the figure is wide enough for it (0.6 em per character)
  const char* lab = strstr(svg, kLong);
  assert_non_null(lab);
  while (lab > svg && strncmp(lab, "<text x=\"", 9)) lab--;
  double lx;
  assert_int_equal(sscanf(lab, "<text x=\"%lf\"", &lx), 1);
  assert_true(lx + 0.6 * 12 * (double)strlen(kLong) <= W);
  // markers: one per point of the marked series and one in its legend entry
  int dots = 0;
  for (const char* q = svg; (q = strstr(q, "<circle")); q++) dots++;
  assert_int_equal(dots, 5);
  free(svg);
}

static void test_pdf(void** state) {
  (void)state;
  sprSeries s[3];
  sprPanel p[2];
  figure(s, p);
  if (!spr_plot_pdf_available()) {
    assert_int_equal(spr_plot_pdf(PDF, "test", p, 2, SPR_FIGURE_SINGLE), SPR_ERR_INVALID);
    skip();
  }
  assert_int_equal(spr_plot_pdf(PDF, "test", p, 2, 10), SPR_ERR_INVALID); // 10 mm: not a figure width
  assert_int_equal(spr_plot_pdf(SPRUNG_BINARY_DIR "/no/such/dir/x.pdf", "test", p, 2, SPR_FIGURE_SINGLE), SPR_ERR_IO);
  const double widths[2] = {SPR_FIGURE_SINGLE, SPR_FIGURE_DOUBLE};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(spr_plot_pdf(PDF, "test", p, 2, widths[k]), SPR_OK);
    long n;
    char* pdf = slurp(PDF, &n);
    assert_memory_equal(pdf, "%PDF-", 5);
    assert_true(n > 5000);
    const char* box = NULL;
    for (long i = 0; i + 9 < n && !box; i++)
      if (!memcmp(pdf + i, "/MediaBox", 9)) box = pdf + i;
    assert_non_null(box);
    double x0, y0, w, h;
    assert_int_equal(sscanf(box, "/MediaBox [ %lf %lf %lf %lf", &x0, &y0, &w, &h), 4);
    assert_near(w, widths[k] / 25.4 * 72, 1e-3); // mm to pt
    assert_true(h > 0.5 * w);
    free(pdf);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_svg_numbers),
      cmocka_unit_test(test_svg),
      cmocka_unit_test(test_pdf),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
