/* sprung — json/json_out.c: the one JSON writer (json_out.h). */
#include "json_out.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

// the text of v with p significant digits, and whether it reads back as v
static int reads_back(double v, int p, char* buf) {
  snprintf(buf, SJ_NUM_MAX, "%.*g", p, v);
  return strtod(buf, NULL) == v;
}

void sj_num_text(double v, char* buf) {
  if (!isfinite(v)) {
    strcpy(buf, "null");
    return;
  }
  // The fewest digits from 6 up (the text the writers have always printed) that read back;
  // %.17g always does. More digits never read back worse (the p + 1 digit rounding is at least
  // as near), and the doubles that read back form an interval symmetric about v except at a
  // power of two (the gap below is half the gap above): there the digits are tried one by one,
  // elsewhere by bisection.
  int e;
  if (frexp(v, &e) == 0.5 || frexp(v, &e) == -0.5) {
    for (int p = 6; p <= 17; p++)
      if (reads_back(v, p, buf)) return;
    return;
  }
  // A computed double mostly needs 16 or 17 digits: try those first (two tries instead of four),
  // and bisect below 16 only for the ones 15 digits already give
  char t[SJ_NUM_MAX];
  if (!reads_back(v, 16, t)) {
    reads_back(v, 17, buf);
    return;
  }
  if (!reads_back(v, 15, buf)) {
    memcpy(buf, t, SJ_NUM_MAX);
    return;
  }
  int lo = 6, hi = 15; // buf holds the text of hi
  while (lo < hi) {
    int mid = (lo + hi) / 2;
    if (reads_back(v, mid, t)) {
      hi = mid;
      memcpy(buf, t, SJ_NUM_MAX);
    } else {
      lo = mid + 1;
    }
  }
}

cJSON* sj_num(double v) {
  char t[SJ_NUM_MAX];
  sj_num_text(v, t);
  return cJSON_CreateRaw(t);
}

cJSON* sj_int(long long v) {
  char t[SJ_NUM_MAX];
  snprintf(t, sizeof t, "%lld", v);
  return cJSON_CreateRaw(t);
}

// A failed add marks the parent invalid (no allocation needed): printing the document then
// fails as a whole, so a document missing a node is never printed as if it were complete.
cJSON* sj_add(cJSON* parent, const char* key, cJSON* item) {
  if (!parent) {
    cJSON_Delete(item);
    return NULL;
  }
  int ok = item != NULL;
  if (ok) ok = key ? cJSON_AddItemToObject(parent, key, item) : cJSON_AddItemToArray(parent, item);
  if (!ok) {
    cJSON_Delete(item);
    parent->type = cJSON_Invalid;
    return NULL;
  }
  return item;
}

cJSON* sj_add_num(cJSON* parent, const char* key, double v) { return parent ? sj_add(parent, key, sj_num(v)) : NULL; }
cJSON* sj_add_int(cJSON* parent, const char* key, long long v) {
  return parent ? sj_add(parent, key, sj_int(v)) : NULL;
}
cJSON* sj_add_str(cJSON* parent, const char* key, const char* s) {
  return parent ? sj_add(parent, key, cJSON_CreateString(s ? s : "")) : NULL;
}
cJSON* sj_add_bool(cJSON* parent, const char* key, int b) {
  return parent ? sj_add(parent, key, cJSON_CreateBool(b)) : NULL;
}
cJSON* sj_add_null(cJSON* parent, const char* key) { return parent ? sj_add(parent, key, cJSON_CreateNull()) : NULL; }
cJSON* sj_add_obj(cJSON* parent, const char* key) { return parent ? sj_add(parent, key, cJSON_CreateObject()) : NULL; }
cJSON* sj_add_arr(cJSON* parent, const char* key) { return parent ? sj_add(parent, key, cJSON_CreateArray()) : NULL; }

cJSON* sj_add_num_digits(cJSON* parent, const char* key, double v, int digits) {
  if (isfinite(v)) {
    char t[SJ_NUM_MAX];
    snprintf(t, sizeof t, "%.*g", digits, v);
    v = strtod(t, NULL);
  }
  return sj_add_num(parent, key, v);
}

cJSON* sj_add_nums(cJSON* parent, const char* key, const double* v, int n) {
  cJSON* a = sj_add_arr(parent, key);
  for (int i = 0; a && i < n; i++) sj_add_num(a, NULL, v[i]);
  return a;
}

// the characters SJ_HTML_SAFE escapes; they occur only inside strings (numbers, keywords and
// punctuation never hold them), so escaping the printed text is escaping the strings
static size_t html_len(const unsigned char* s, int* any) {
  size_t n = 0;
  for (; *s; s++, n++) {
    if (*s == '<' || *s == '>' || *s == '&' || *s == 0x7f)
      n += 5, *any = 1;
    else if (s[0] == 0xe2 && s[1] == 0x80 && (s[2] == 0xa8 || s[2] == 0xa9))
      n += 5, s += 2, *any = 1; // three bytes in, six characters out (the loop counts one)
  }
  return n;
}

static char* html_escape(char* s) {
  int any = 0;
  size_t n = html_len((const unsigned char*)s, &any);
  if (!any) return s;
  char* o = malloc(n + 1);
  if (o) {
    char* w = o;
    for (const unsigned char* p = (const unsigned char*)s; *p; p++) {
      if (*p == '<' || *p == '>' || *p == '&' || *p == 0x7f) {
        w += sprintf(w, "\\u%04x", *p);
      } else if (p[0] == 0xe2 && p[1] == 0x80 && (p[2] == 0xa8 || p[2] == 0xa9)) {
        w += sprintf(w, "\\u%04x", p[2] == 0xa8 ? 0x2028 : 0x2029);
        p += 2;
      } else {
        *w++ = (char)*p;
      }
    }
    *w = 0;
  }
  cJSON_free(s);
  return o;
}

char* sj_print(const cJSON* doc, int flags) {
  if (!doc) return NULL;
  char* s = cJSON_PrintUnformatted(doc); // NULL also when a node is marked invalid (sj_add)
  if (!s) return NULL;
  if (flags & SJ_HTML_SAFE) return html_escape(s); // malloc'd, like cJSON's default hooks
  return s;
}

int sj_write(FILE* f, const cJSON* doc, int flags) {
  char* s = sj_print(doc, flags);
  if (!s) return -1;
  int bad = fputs(s, f) == EOF;
  free(s);
  return bad ? -1 : 0;
}

size_t sj_snprint(const cJSON* doc, int flags, char* buf, size_t n) {
  char* s = sj_print(doc, flags);
  size_t len = s ? strlen(s) : 0;
  if (buf && n) {
    size_t k = len < n ? len : n - 1;
    if (s) memcpy(buf, s, k);
    buf[k] = 0;
  }
  free(s);
  return len;
}
