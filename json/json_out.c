/* sprung — json/json_out.c: the one JSON writer (json_out.h). */
#include "json_out.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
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

static const char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

cJSON* sj_add_f64s(cJSON* parent, const char* key, const double* v, int n) {
  if (n < 0 || (size_t)n > (SIZE_MAX / 8 - 3) / 4 * 3 / 8) return sj_add(parent, key, NULL);
  const size_t nb = (size_t)n * 8, len = (nb + 2) / 3 * 4;
  char* text = malloc(len + 1);
  if (!text) return sj_add(parent, key, NULL); // marks the parent: its print fails
  char* w = text;
  unsigned char b[3];
  int k = 0;
  for (int i = 0; i < n; i++) {
    uint64_t u;
    memcpy(&u, &v[i], 8);
    for (int j = 0; j < 8; j++, u >>= 8) {
      b[k++] = (unsigned char)(u & 0xff);
      if (k == 3) {
        *w++ = kB64[b[0] >> 2];
        *w++ = kB64[((b[0] & 3) << 4) | (b[1] >> 4)];
        *w++ = kB64[((b[1] & 15) << 2) | (b[2] >> 6)];
        *w++ = kB64[b[2] & 63];
        k = 0;
      }
    }
  }
  if (k) { // one or two bytes left: padded to four characters
    if (k == 1) b[1] = 0;
    *w++ = kB64[b[0] >> 2];
    *w++ = kB64[((b[0] & 3) << 4) | (b[1] >> 4)];
    *w++ = k == 2 ? kB64[(b[1] & 15) << 2] : '=';
    *w++ = '=';
  }
  *w = 0;
  cJSON* item = cJSON_CreateString(text);
  free(text);
  return sj_add(parent, key, item);
}

// the value of each base64 character, -1 for every other byte
static signed char kB64Value[256];
static pthread_once_t kB64Once = PTHREAD_ONCE_INIT;
static void b64_table(void) {
  memset(kB64Value, -1, sizeof kB64Value);
  for (int v = 0; v < 64; v++) kB64Value[(unsigned char)kB64[v]] = (signed char)v;
}

int sj_read_f64s(const cJSON* item, int n, double* out) {
  if (n < 0 || !item) return -1;
  if (cJSON_IsArray(item)) {
    if (cJSON_GetArraySize(item) != n) return -1;
    int i = 0;
    const cJSON* e;
    cJSON_ArrayForEach(e, item) {
      if (!cJSON_IsNumber(e) && !cJSON_IsNull(e)) return -1;
      out[i++] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
    }
    return 0;
  }
  if (!cJSON_IsString(item) || (size_t)n > SIZE_MAX / 8) return -1;
  pthread_once(&kB64Once, b64_table);
  const unsigned char* s = (const unsigned char*)item->valuestring;
  const size_t nb = (size_t)n * 8, len = strlen((const char*)s);
  if (len != (nb + 2) / 3 * 4) return -1;
  // whole groups of four characters to three bytes, straight into out; the last group (one to
  // three bytes, padded with '=') on its own
  unsigned char* o = (unsigned char*)out;
  const size_t full = nb / 3;
  for (size_t g = 0; g < full; g++, s += 4, o += 3) {
    const int a = kB64Value[s[0]], b = kB64Value[s[1]], c = kB64Value[s[2]], d = kB64Value[s[3]];
    if ((a | b | c | d) < 0) return -1;
    const unsigned v = (unsigned)a << 18 | (unsigned)b << 12 | (unsigned)c << 6 | (unsigned)d;
    o[0] = (unsigned char)(v >> 16);
    o[1] = (unsigned char)(v >> 8);
    o[2] = (unsigned char)v;
  }
  const size_t left = nb - 3 * full; // 0, 1 or 2 bytes
  if (left) {
    const int a = kB64Value[s[0]], b = kB64Value[s[1]], c = left == 2 ? kB64Value[s[2]] : 0;
    if ((a | b | c) < 0 || (left == 1 && s[2] != '=') || s[3] != '=') return -1;
    o[0] = (unsigned char)(a << 2 | b >> 4);
    if (left == 2) o[1] = (unsigned char)((b & 15) << 4 | c >> 2);
  }
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  for (int i = 0; i < n; i++) { // the bytes are little-endian (sj_add_f64s)
    uint64_t u;
    memcpy(&u, &out[i], 8);
    u = __builtin_bswap64(u);
    memcpy(&out[i], &u, 8);
  }
#endif
  return 0;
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
