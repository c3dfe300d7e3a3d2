/* sprung — json/json_out.h: the one JSON writer of libsprung_models and the CLI (private: not
 * installed, not exported). Documents are cJSON trees; numbers go in as raw text from
 * sj_num_text, so every number prints as the shortest text that reads back as the same double
 * (cJSON's own %1.15g / %1.17g is not shortest) and NAN and infinities print as null. */
#ifndef SPRUNG_JSON_OUT_H
#define SPRUNG_JSON_OUT_H

#include <stdio.h>

#include <cjson/cJSON.h>

#define SJ_NUM_MAX 32 ///< room for the text of any number of sj_num_text

/// The shortest text of %.6g .. %.17g that reads back as v (strtod gives v again), or "null"
/// for NAN and infinities. buf holds at least SJ_NUM_MAX bytes.
void sj_num_text(double v, char* buf);

/// Nodes; each returns the new node, or NULL when out of memory (the parent is left as it was).
cJSON* sj_num(double v);    ///< a number (null when not finite)
cJSON* sj_int(long long v); ///< a whole number, printed in full (no exponent)
/// Add a member to an object (or, with key NULL, an element to an array) and return it.
cJSON* sj_add(cJSON* parent, const char* key, cJSON* item);
cJSON* sj_add_num(cJSON* parent, const char* key, double v);
cJSON* sj_add_int(cJSON* parent, const char* key, long long v);
cJSON* sj_add_str(cJSON* parent, const char* key, const char* s); ///< NULL s is ""
cJSON* sj_add_bool(cJSON* parent, const char* key, int b);
cJSON* sj_add_null(cJSON* parent, const char* key);
cJSON* sj_add_obj(cJSON* parent, const char* key);
cJSON* sj_add_arr(cJSON* parent, const char* key);
/// A number rounded to digits significant digits first (a table's or a page's precision: the
/// value read back is the rounded one), then printed as sj_num prints it.
cJSON* sj_add_num_digits(cJSON* parent, const char* key, double v, int digits);
/// An array of n numbers.
cJSON* sj_add_nums(cJSON* parent, const char* key, const double* v, int n);
/// n doubles packed, bit for bit, as one string: base64 (RFC 4648, padded) of their IEEE-754
/// binary64 bytes, least significant byte first. For long time series: a number's shortest
/// text costs a few conversions each way, the packed form a table look-up per byte, and NAN
/// and infinities survive it.
cJSON* sj_add_f64s(cJSON* parent, const char* key, const double* v, int n);
/// Read n doubles into out from a node sj_add_f64s wrote, or from an array of n numbers (null
/// reads as NAN): 0, or -1 if the node is neither or does not hold exactly n values.
int sj_read_f64s(const cJSON* item, int n, double* out);

enum {
  /// also escape '<', '>', '&', DEL and U+2028/U+2029 in strings (as \uXXXX), so the text can
  /// stand inside an HTML <script> element and no name can end it
  SJ_HTML_SAFE = 1
};
/// The document as one line (no spaces), malloc'd (free()), or NULL when out of memory or when
/// a node could not be made (*bad set by the sj_add_* calls is the caller's to check).
char* sj_print(const cJSON* doc, int flags);
/// Print into f: 0, or -1 when out of memory or on a write error.
int sj_write(FILE* f, const cJSON* doc, int flags);
/// Print into buf as snprintf does (at most n bytes, terminated when n > 0) and return the
/// length the whole text needs; 0 (and "" in buf) when out of memory.
size_t sj_snprint(const cJSON* doc, int flags, char* buf, size_t n);

#endif
