/* labels: unit -- the one JSON writer (json/json_out.h): numbers as the shortest text that reads
 * back as the same double (NAN and infinities null), nested documents in order, strings escaped
 * (and made safe for an HTML <script> element), snprintf's contract, and a failed node never
 * printed as a complete document; doubles packed bit for bit (sj_add_f64s) and read back. */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "json_out.h"

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static void test_numbers_read_back(void** state) {
  const double v[] = {1e-300, 0.1,  -0.0,          0.0,       1.0 / 3, DBL_MAX, -DBL_MAX, DBL_MIN,
                      5e-324, 1e21, 123456789.123, 2.0 / 3e8, 100000,  1e6,     -42,      0.30000000000000004};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
    char t[SJ_NUM_MAX];
    sj_num_text(v[i], t);
    double back = strtod(t, NULL);
    if (!same_bits(back, v[i])) fail_msg("%.17g printed as '%s' reads back as %.17g", v[i], t, back);
    // no shorter text of at least 6 digits reads back (the 6 keeps the text the writers always had)
    int p = 6;
    char s[SJ_NUM_MAX];
    for (; p <= 17; p++) {
      snprintf(s, sizeof s, "%.*g", p, v[i]);
      if (strtod(s, NULL) == v[i]) break;
    }
    assert_string_equal(t, s);
  }
  char t[SJ_NUM_MAX];
  sj_num_text(0.1, t);
  assert_string_equal(t, "0.1");
  sj_num_text(1e-300, t);
  assert_string_equal(t, "1e-300");
  sj_num_text(-0.0, t);
  assert_string_equal(t, "-0"); // the sign survives
  sj_num_text(1.0 / 3, t);
  assert_string_equal(t, "0.3333333333333333");
  sj_num_text(DBL_MAX, t);
  assert_string_equal(t, "1.7976931348623157e+308");
  sj_num_text(NAN, t);
  assert_string_equal(t, "null");
  sj_num_text(INFINITY, t);
  assert_string_equal(t, "null");
  sj_num_text(-INFINITY, t);
  assert_string_equal(t, "null");
}

// the reference: every digit count from 6 up, one by one
static void linear_text(double v, char* s) {
  for (int p = 6; p <= 17; p++) {
    snprintf(s, SJ_NUM_MAX, "%.*g", p, v);
    if (strtod(s, NULL) == v) return;
  }
}

// the bisection gives the text the one-by-one search gives, for any double: random bit
// patterns, powers of two (where the doubles that read back are not symmetric about v), short
// decimals, whole numbers and their neighbours
static void test_same_text_as_linear_search(void** state) {
  uint64_t x = 88172645463325252ull;
  for (int i = 0; i < 300000; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17; // xorshift64
    double v;
    switch (i % 6) {
      case 0: memcpy(&v, &x, sizeof v); break;
      case 1: v = ldexp(1.0, (int)(x % 2090) - 1070) * (x & 1 ? -1 : 1); break;
      case 2: v = (double)(int64_t)(x % 2000001 - 1000000) / 1000.0; break;
      case 3: v = (double)(x >> 11) * 0x1p-53; break;
      case 4: v = nextafter(ldexp(1.0, (int)(x % 200) - 100), x & 1 ? INFINITY : 0); break;
      default: v = (double)(int64_t)(x >> 20); break;
    }
    if (!isfinite(v)) continue;
    char a[SJ_NUM_MAX], b[SJ_NUM_MAX];
    sj_num_text(v, a);
    linear_text(v, b);
    if (strcmp(a, b) != 0) fail_msg("%a: '%s', one by one '%s'", v, a, b);
    if (!same_bits(strtod(a, NULL), v)) fail_msg("%a printed as '%s' does not read back", v, a);
  }
}

// a whole document printed, parsed back by cJSON: every number the same double
static void test_document_round_trip(void** state) {
  const double v[] = {1e-300, 0.1, -0.0, 1.0 / 3, DBL_MAX, NAN};
  cJSON* o = cJSON_CreateObject();
  sj_add_nums(o, "v", v, 6);
  char* s = sj_print(o, 0);
  assert_non_null(s);
  assert_string_equal(s, "{\"v\":[1e-300,0.1,-0,0.3333333333333333,1.7976931348623157e+308,null]}");
  cJSON* back = cJSON_Parse(s);
  assert_non_null(back);
  const cJSON* a = cJSON_GetObjectItemCaseSensitive(back, "v");
  assert_int_equal(cJSON_GetArraySize(a), 6);
  for (int i = 0; i < 5; i++) assert_true(same_bits(cJSON_GetArrayItem(a, i)->valuedouble, v[i]));
  assert_true(cJSON_IsNull(cJSON_GetArrayItem(a, 5)));
  cJSON_Delete(back);
  free(s);
  cJSON_Delete(o);
}

static void test_nested_in_order(void** state) {
  cJSON* o = cJSON_CreateObject();
  sj_add_str(o, "z", "first");
  cJSON* in = sj_add_obj(o, "inner");
  sj_add_int(in, "steps", 1000000); // whole numbers in full, never 1e+06
  sj_add_bool(in, "ok", 1);
  sj_add_null(in, "none");
  cJSON* deep = sj_add_obj(sj_add_arr(in, "list"), NULL);
  sj_add_num(deep, "x", 2.5);
  sj_add_arr(o, "empty");
  sj_add_num(o, "a", -1e-7);
  char* s = sj_print(o, 0);
  assert_string_equal(s,
                      "{\"z\":\"first\",\"inner\":{\"steps\":1000000,\"ok\":true,\"none\":null,\"list\":[{\"x\":2.5}]},"
                      "\"empty\":[],\"a\":-1e-07}");
  free(s);
  cJSON_Delete(o);
}

static void test_strings_escaped(void** state) {
  const char* text = "say \"hi\" \\ back\n\t\x01\x1f end";
  cJSON* o = cJSON_CreateObject();
  sj_add_str(o, "k\"ey", text);
  sj_add_str(o, "null", NULL); // NULL is ""
  char* s = sj_print(o, 0);
  assert_non_null(s);
  assert_non_null(strstr(s, "\\\"hi\\\""));
  assert_non_null(strstr(s, "\\\\ back"));
  assert_non_null(strstr(s, "\\u0001"));
  assert_non_null(strstr(s, "\\u001f"));
  for (const char* p = s; *p; p++) assert_true((unsigned char)*p >= 0x20); // no raw control character
  cJSON* back = cJSON_Parse(s);
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(back, "k\"ey")->valuestring, text);
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(back, "null")->valuestring, "");
  cJSON_Delete(back);
  free(s);
  cJSON_Delete(o);
}

// SJ_HTML_SAFE: no name can end the <script> element the page's data stands in
static void test_html_safe(void** state) {
  const char* text = "</script><b>&amp;\x7f \xe2\x80\xa8 \xe2\x80\xa9 caf\xc3\xa9";
  cJSON* o = cJSON_CreateObject();
  sj_add_str(o, "name", text);
  sj_add_num(o, "x", 0.5);
  char* s = sj_print(o, SJ_HTML_SAFE);
  assert_non_null(s);
  assert_null(strpbrk(s, "<>&\x7f"));
  assert_null(strstr(s, "\xe2\x80\xa8"));
  assert_null(strstr(s, "\xe2\x80\xa9"));
  assert_non_null(strstr(s, "\\u003c/script\\u003e"));
  assert_non_null(strstr(s, "caf\xc3\xa9")); // other UTF-8 stays as it is
  cJSON* back = cJSON_Parse(s);
  assert_non_null(back);
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(back, "name")->valuestring, text);
  cJSON_Delete(back);
  free(s);
  cJSON_Delete(o);
}

static void test_snprint_contract(void** state) {
  cJSON* o = cJSON_CreateObject();
  sj_add_num(o, "height", 0.1);
  char small[8];
  size_t n = sj_snprint(o, 0, small, sizeof small);
  assert_int_equal(n, strlen("{\"height\":0.1}"));
  assert_string_equal(small, "{\"heigh"); // cut, terminated
  assert_int_equal(sj_snprint(o, 0, NULL, 0), n);
  char big[64];
  assert_int_equal(sj_snprint(o, 0, big, sizeof big), n);
  assert_string_equal(big, "{\"height\":0.1}");
  cJSON_Delete(o);
}

// a node that could not be made marks its parent: the document does not print at all
static void test_failed_node_fails_the_print(void** state) {
  cJSON* o = cJSON_CreateObject();
  cJSON* in = sj_add_obj(o, "inner");
  sj_add_num(in, "a", 1);
  assert_null(sj_add(in, "b", NULL));    // as when out of memory
  assert_null(sj_add_num(NULL, "c", 1)); // adding under a failed parent is a no-op
  assert_null(sj_print(o, 0));
  char buf[16] = "x";
  assert_int_equal(sj_snprint(o, 0, buf, sizeof buf), 0);
  assert_string_equal(buf, "");
  FILE* f = tmpfile();
  assert_int_equal(sj_write(f, o, 0), -1);
  fclose(f);
  cJSON_Delete(o);
}

// packed doubles: every bit survives (NAN payload and sign, infinities, -0, subnormals), every
// length's padding (8n bytes: n mod 3 = 0, 1, 2 leave 0, 2 and 1 bytes for the last group) reads
// back, the encoding is RFC 4648's (a known vector), and a damaged string is refused
static void test_packed_doubles(void** state) {
  (void)state;
  uint64_t nan_bits = 0x7ff8dead0000beefULL;
  double v[7] = {1.0 / 3, -0.0, INFINITY, -INFINITY, 4.9e-324, DBL_MAX, 0};
  memcpy(&v[6], &nan_bits, 8);
  for (int n = 0; n <= 7; n++) {
    cJSON* o = cJSON_CreateObject();
    assert_non_null(sj_add_f64s(o, "v", v, n));
    char* s = sj_print(o, 0);
    assert_non_null(s);
    cJSON* back = cJSON_Parse(s);
    double w[7];
    assert_int_equal(sj_read_f64s(cJSON_GetObjectItemCaseSensitive(back, "v"), n, w), 0);
    for (int i = 0; i < n; i++) assert_true(same_bits(v[i], w[i]));
    assert_int_equal(sj_read_f64s(cJSON_GetObjectItemCaseSensitive(back, "v"), n + 1, w), -1); // wrong count
    cJSON_Delete(back);
    free(s);
    cJSON_Delete(o);
  }
  // 1.0 is 00 00 00 00 00 00 f0 3f least significant byte first: base64 "AAAAAAAA8D8="
  double one = 1.0, two[2] = {1.0, 1.0}, r[2];
  cJSON* o = cJSON_CreateObject();
  sj_add_f64s(o, "x", &one, 1);
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(o, "x")->valuestring, "AAAAAAAA8D8=");
  sj_add_f64s(o, "y", two, 2);
  assert_string_equal(cJSON_GetObjectItemCaseSensitive(o, "y")->valuestring, "AAAAAAAA8D8AAAAAAADwPw==");
  const char* bad[] = {"AAAAAAAA8D8", "AAAAAAAA8D8==", "AAAAAAA*8D8=", "AAAAAAAA8D==", "AAAAAAAA=D8="};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cJSON* b = cJSON_CreateString(bad[i]);
    assert_int_equal(sj_read_f64s(b, 1, r), -1);
    cJSON_Delete(b);
  }
  // the array form (older databases) reads too, null as NAN; other elements are refused
  cJSON* a = cJSON_Parse("[1.5,null]");
  assert_int_equal(sj_read_f64s(a, 2, r), 0);
  assert_true(r[0] == 1.5 && isnan(r[1]));
  cJSON_Delete(a);
  a = cJSON_Parse("[1.5,\"x\"]");
  assert_int_equal(sj_read_f64s(a, 2, r), -1);
  cJSON_Delete(a);
  assert_int_equal(sj_read_f64s(NULL, 0, r), -1);
  cJSON_Delete(o);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_numbers_read_back),   cmocka_unit_test(test_same_text_as_linear_search),
      cmocka_unit_test(test_document_round_trip), cmocka_unit_test(test_nested_in_order),
      cmocka_unit_test(test_strings_escaped),     cmocka_unit_test(test_html_safe),
      cmocka_unit_test(test_snprint_contract),    cmocka_unit_test(test_failed_node_fails_the_print),
      cmocka_unit_test(test_packed_doubles),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
