/* sprung — engine/io/units.c: numbers with unit suffixes, converted to SI once at the edge. */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "sprung/units.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct {
  const char* suffix;
  double factor;
  const char* si;
} Unit;

static const Unit kUnits[] = {
    {"rad", 1.0, "rad"},
    {"deg", M_PI / 180.0, "rad"},
    {"m", 1.0, "m"},
    {"cm", 1e-2, "m"},
    {"mm", 1e-3, "m"},
    {"s", 1.0, "s"},
    {"ms", 1e-3, "s"},
    {"N/m", 1.0, "N/m"},
    {"N/mm", 1e3, "N/m"},
    {"N*m/rad", 1.0, "N*m/rad"},
    {"Nm/rad", 1.0, "N*m/rad"},
    {"N*m/deg", 180.0 / M_PI, "N*m/rad"},
    {"kg*m^2", 1.0, "kg*m^2"},
    {"g*cm^2", 1e-7, "kg*m^2"},
    {"kg", 1.0, "kg"},
    {"g", 1e-3, "kg"},
    {"m/s", 1.0, "m/s"},
    {"rad/s", 1.0, "rad/s"},
    {"deg/s", M_PI / 180.0, "rad/s"},
    {"N", 1.0, "N"},
    {"kN", 1e3, "N"},
    {"N*m", 1.0, "N*m"},
    {"Nm", 1.0, "N*m"},
};

// does unit u appear among the alternatives of spec ("a | b")?
static int unit_allowed(const char* spec, const char* u) {
  size_t n = strlen(u);
  const char* p = spec;
  while (*p) {
    while (*p == ' ' || *p == '|') p++;
    const char* q = p;
    while (*q && *q != '|' && *q != ' ') q++;
    if ((size_t)(q - p) == n && strncmp(p, u, n) == 0) return 1;
    p = q;
  }
  return 0;
}

sprStatus spr_parse_quantity(const char* text, const char* si_unit, double* out, char* err, size_t errsz) {
  if (!text || !out) return spr__fail(err, errsz, SPR_ERR_INVALID, "spr_parse_quantity: text or output is NULL");
  while (isspace((unsigned char)*text)) text++;
  char* end = NULL;
  double v = strtod(text, &end);
  if (end == text) {
    spr__err(err, errsz, "'%.64s%s' is not a number", text, strlen(text) > 64 ? "..." : "");
    return SPR_ERR_INVALID;
  }
  while (isspace((unsigned char)*end)) end++;
  double factor = 1.0;
  if (*end) {
    size_t n = strlen(end);
    while (n > 0 && isspace((unsigned char)end[n - 1])) n--;
    size_t i = 0;
    for (; i < sizeof kUnits / sizeof kUnits[0]; i++)
      if (strlen(kUnits[i].suffix) == n && strncmp(end, kUnits[i].suffix, n) == 0) break;
    if (i == sizeof kUnits / sizeof kUnits[0]) {
      spr__err(err, errsz, "'%.64s': unknown unit '%.32s'", text, end);
      return SPR_ERR_INVALID;
    }
    // "" is a pure number: no unit fits it; NULL accepts any known unit
    if (si_unit && (!si_unit[0] || !unit_allowed(si_unit, kUnits[i].si))) {
      if (!si_unit[0])
        spr__err(err, errsz, "'%.64s': a plain number is expected, without a unit", text);
      else
        spr__err(err, errsz, "'%.64s': unit '%s' does not fit a quantity in %s", text, kUnits[i].suffix, si_unit);
      return SPR_ERR_INVALID;
    }
    factor = kUnits[i].factor;
  }
  v *= factor;
  if (!isfinite(v)) {
    spr__err(err, errsz, "'%.64s' is not a finite number", text);
    return SPR_ERR_INVALID;
  }
  *out = v;
  return SPR_OK;
}
