/* labels: unit;hostile */
/* sprung tests — hostile/test_hostile_mesh.c: hostile mesh files (issue 29). Each case is
 * written at test time into a private folder and must be refused with the status and a message
 * naming the file, the count, the depth or the path: nesting tens of thousands deep (COLLADA,
 * glTF), headers claiming billions of items (PLY, binary STL, OFF, COLLADA, glTF), a FIFO and a
 * folder as the mesh, sub-resources outside the allowed folders (../, an absolute path, a
 * symbolic link, an OBJ's mtllib), two threads loading glTF and COLLADA at once, and the mesh
 * fuzzer's regression inputs replayed (tests/hostile/corpus_mesh/). */
#define _GNU_SOURCE // mkdtemp
#include <dirent.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "fixtures.h"
#include "replay.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static char g_dir[256]; // the private folder: g_dir/in (the mesh's root), g_dir/out (outside it)

static void path_in(char* out, size_t sz, const char* sub, const char* name) {
  snprintf(out, sz, "%s/%s/%s", g_dir, sub, name);
}

static void write_file(const char* path, const void* data, size_t len) {
  FILE* f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(data, 1, len, f), len);
  assert_int_equal(fclose(f), 0);
}

static void write_str(const char* sub, const char* name, const char* text) {
  char p[512];
  path_in(p, sizeof p, sub, name);
  write_file(p, text, strlen(text));
}

// load g_dir/in/name; returns the status, err holds the message
static sprStatus load(const char* name, sprMesh* m, char* err, size_t errsz) {
  char p[512];
  path_in(p, sizeof p, "in", name);
  return spr_mesh_load(p, NULL, m, err, errsz);
}

static void expect_refused(const char* name, sprStatus want, const char* fragment) {
  char err[SPR_ERROR_SIZE] = "";
  sprMesh m;
  sprStatus st = load(name, &m, err, sizeof err);
  if (st != want) fail_msg("%s: status %d (want %d): %s", name, (int)st, (int)want, err);
  assert_contains(err, name); // the message names the file
  assert_contains(err, fragment);
  assert_int_equal(m.nvert, 0);
  assert_null(m.vert);
}

static int setup(void** state) {
  (void)state;
  snprintf(g_dir, sizeof g_dir, "/tmp/sprung-hostile-mesh-XXXXXX");
  assert_non_null(mkdtemp(g_dir));
  char p[512];
  snprintf(p, sizeof p, "%s/in", g_dir);
  assert_int_equal(mkdir(p, 0700), 0);
  snprintf(p, sizeof p, "%s/out", g_dir);
  assert_int_equal(mkdir(p, 0700), 0);
  spr_set_log_level(SPR_LOG_ERROR);
  return 0;
}

static int teardown(void** state) {
  (void)state;
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
  return system(cmd) == 0 ? 0 : -1;
}

// ---------------------------------------------------------------- a tetrahedron in glTF

// 4 float32 vertices (48 bytes) then 12 uint16 indices (24 bytes): the unit corner tetrahedron,
// outward-facing
static void tet_bin(unsigned char out[72]) {
  const float v[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const unsigned short t[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  memcpy(out, v, 48);
  memcpy(out + 48, t, 24);
}

static void tet_gltf(char* out, size_t sz, const char* uri, long byte_length, long count, const char* extra) {
  snprintf(out, sz,
           "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],%s"
           "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}],"
           "\"buffers\":[{\"byteLength\":%ld,\"uri\":\"%s\"}],"
           "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},"
           "{\"buffer\":0,\"byteOffset\":48,\"byteLength\":24}],"
           "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":%ld,\"type\":\"VEC3\","
           "\"min\":[0,0,0],\"max\":[1,1,1]},"
           "{\"bufferView\":1,\"componentType\":5123,\"count\":12,\"type\":\"SCALAR\"}]}",
           extra ? extra : "\"nodes\":[{\"mesh\":0}],", byte_length, uri, count);
}

static void write_tet(const char* name, const char* uri) {
  char js[2048];
  tet_gltf(js, sizeof js, uri, 72, 4, NULL);
  write_str("in", name, js);
}

// a valid glTF with its buffer in a .bin beside it loads (the baseline the refusals differ from)
static void test_gltf_external_buffer_loads(void** state) {
  (void)state;
  unsigned char bin[72];
  tet_bin(bin);
  char p[512];
  path_in(p, sizeof p, "in", "tet.bin");
  write_file(p, bin, sizeof bin);
  write_tet("tet.gltf", "tet.bin");
  char err[SPR_ERROR_SIZE];
  sprMesh m;
  sprSpec* s = spr_spec_new();
  sprMeshOptions o = spr_mesh_options_default();
  o.spec = s;
  path_in(p, sizeof p, "in", "tet.gltf");
  sprStatus st = spr_mesh_load_opt(p, NULL, &o, &m, err, sizeof err);
  if (st != SPR_OK) fail_msg("%s", err);
  assert_int_equal(m.nvert, 4);
  assert_int_equal(m.ntri, 4);
  double mass, com[3], I[9];
  assert_int_equal(spr_mesh_mass_properties(&m, 6, &mass, com, I, err, sizeof err), SPR_OK);
  assert_near(mass, 1.0, 1e-9); // volume 1/6 m^3 at 6 kg/m^3 (closed form)
  spr_mesh_free(&m);
  // the spec lists the mesh and its buffer
  int found_bin = 0, found_gltf = 0;
  for (int i = 0; i < spr_spec_file_count(s); i++) {
    found_bin += strstr(spr_spec_file(s, i), "tet.bin") != NULL;
    found_gltf += strstr(spr_spec_file(s, i), "tet.gltf") != NULL;
  }
  assert_int_equal(found_bin, 1);
  assert_int_equal(found_gltf, 1);
  spr_spec_free(s);
}

// ---------------------------------------------------------------- nesting

static void test_deep_collada(void** state) {
  (void)state;
  const int depth = 30000;
  size_t cap = (size_t)depth * 40 + 1024;
  char* x = malloc(cap);
  assert_non_null(x);
  size_t n = (size_t)snprintf(x, cap,
                              "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
                              "version=\"1.4.1\"><library_visual_scenes><visual_scene id=\"s\">");
  for (int i = 0; i < depth; i++) n += (size_t)snprintf(x + n, cap - n, "<node id=\"n%d\">", i);
  for (int i = 0; i < depth; i++) n += (size_t)snprintf(x + n, cap - n, "</node>");
  n += (size_t)snprintf(x + n, cap - n, "</visual_scene></library_visual_scenes></COLLADA>");
  char p[512];
  path_in(p, sizeof p, "in", "deep.dae");
  write_file(p, x, n);
  free(x);
  expect_refused("deep.dae", SPR_ERR_INVALID, "nested more than 256 elements deep");
}

// instance_node: a chain deeper than the limit, a cycle, and a DAG that expands to 2^20 nodes
static void test_collada_instances(void** state) {
  (void)state;
  char* x = malloc(200000);
  assert_non_null(x);
  const char* head = "<?xml version=\"1.0\"?><COLLADA version=\"1.4.1\"><library_nodes>";
  const char* tail =
      "</library_nodes><library_visual_scenes><visual_scene id=\"s\"><node id=\"top\">"
      "<instance_node url=\"#n0\"/></node></visual_scene></library_visual_scenes></COLLADA>";
  size_t n = (size_t)sprintf(x, "%s", head);
  for (int i = 0; i < 400; i++)
    n += (size_t)sprintf(x + n, "<node id=\"n%d\"><instance_node url=\"#n%d\"/></node>", i, i + 1);
  n += (size_t)sprintf(x + n, "<node id=\"n400\"/>%s", tail);
  write_str("in", "chain.dae", x);
  expect_refused("chain.dae", SPR_ERR_INVALID, "nest more than 256 levels deep");
  n = (size_t)sprintf(x,
                      "%s<node id=\"n0\"><instance_node url=\"#n1\"/></node>"
                      "<node id=\"n1\"><instance_node url=\"#n0\"/></node>%s",
                      head, tail);
  write_str("in", "cycle.dae", x);
  expect_refused("cycle.dae", SPR_ERR_INVALID, "form a cycle");
  n = (size_t)sprintf(x, "%s", head);
  for (int i = 0; i < 20; i++)
    n += (size_t)sprintf(x + n, "<node id=\"n%d\"><instance_node url=\"#n%d\"/><instance_node url=\"#n%d\"/></node>", i,
                         i + 1, i + 1);
  n += (size_t)sprintf(x + n, "<node id=\"n20\"/>%s", tail);
  write_str("in", "dag.dae", x);
  expect_refused("dag.dae", SPR_ERR_INVALID, "expand to 2097152 nodes"); // 2^21 - 1 below n0, plus top
  free(x);
}

static void test_deep_gltf(void** state) {
  (void)state;
  // JSON nesting: an extras value 50000 arrays deep
  const int depth = 50000;
  char* x = malloc((size_t)depth * 2 + 4096);
  assert_non_null(x);
  char extra[64] = "\"extras\":";
  char js[4096];
  tet_gltf(js, sizeof js, "tet.bin", 72, 4, NULL);
  size_t n = (size_t)sprintf(x, "{%s", extra);
  for (int i = 0; i < depth; i++) x[n++] = '[';
  for (int i = 0; i < depth; i++) x[n++] = ']';
  n += (size_t)sprintf(x + n, ",%s", js + 1);
  write_str("in", "deepjson.gltf", x);
  expect_refused("deepjson.gltf", SPR_ERR_INVALID, "JSON nested more than 256 levels deep");
  // a node tree 1000 deep through children indices (shallow JSON)
  n = (size_t)sprintf(x, "\"nodes\":[");
  for (int i = 0; i < 1000; i++) n += (size_t)sprintf(x + n, "%s{\"children\":[%d]}", i ? "," : "", i + 1);
  n += (size_t)sprintf(x + n, ",{\"mesh\":0}],");
  char* js2 = malloc(n + 4096);
  assert_non_null(js2);
  tet_gltf(js2, n + 4096, "tet.bin", 72, 4, x);
  write_str("in", "deepnodes.gltf", js2);
  expect_refused("deepnodes.gltf", SPR_ERR_INVALID, "nest more than 256 levels deep");
  tet_gltf(js2, n + 4096, "tet.bin", 72, 4, "\"nodes\":[{\"children\":[1]},{\"children\":[0],\"mesh\":0}],");
  write_str("in", "cyclenodes.gltf", js2);
  expect_refused("cyclenodes.gltf", SPR_ERR_INVALID, "form a cycle");
  free(js2);
  free(x);
}

// ---------------------------------------------------------------- counts

static void test_huge_counts(void** state) {
  (void)state;
  write_str("in", "huge.ply",
            "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n");
  expect_refused("huge.ply", SPR_ERR_INVALID, "element vertex claims 4000000000 items");
  write_str("in", "hugebin.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 100000000\nproperty list uchar int vertex_indices\nend_header\n"
            "012345678901234567890123456789012345");
  expect_refused("hugebin.ply", SPR_ERR_INVALID, "element face claims 100000000 items");
  // binary STL: 84-byte header whose count says 10^8 triangles, one triangle of data
  unsigned char stl[134];
  memset(stl, 0, sizeof stl);
  unsigned n = 100000000u;
  memcpy(stl + 80, &n, 4);
  char p[512];
  path_in(p, sizeof p, "in", "huge.stl");
  write_file(p, stl, sizeof stl);
  expect_refused("huge.stl", SPR_ERR_INVALID, "claims 100000000 triangles");
  write_str("in", "huge.off", "OFF\n1000000000 1000000000 0\n0 0 0\n");
  expect_refused("huge.off", SPR_ERR_INVALID, "claims 1000000000 vertices and 1000000000 faces");
  write_str("in", "huge.dae",
            "<?xml version=\"1.0\"?><COLLADA version=\"1.4.1\"><library_geometries><geometry id=\"g\"><mesh>"
            "<source id=\"p\"><float_array id=\"a\" count=\"999999999999\">0 0 0</float_array></source>"
            "</mesh></geometry></library_geometries></COLLADA>");
  expect_refused("huge.dae", SPR_ERR_INVALID, "count=\"999999999999\"");
  // a triangles element whose count times its inputs' offsets outgrows the file
  write_str("in", "hugeoff.dae",
            "<?xml version=\"1.0\"?><COLLADA version=\"1.4.1\"><library_geometries><geometry id=\"g\"><mesh>"
            "<triangles count=\"100\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"100\"/><p>0 0 0</p>"
            "</triangles></mesh></geometry></library_geometries></COLLADA>");
  expect_refused("hugeoff.dae", SPR_ERR_INVALID, "<triangles count=\"100\"> with 101 indices per vertex");
  // glTF: an accessor counting 10^9 vertices in a 72-byte buffer, a buffer claiming 10^12 bytes
  unsigned char bin[72];
  tet_bin(bin);
  path_in(p, sizeof p, "in", "tet.bin");
  write_file(p, bin, sizeof bin);
  char js[4096];
  tet_gltf(js, sizeof js, "tet.bin", 72, 1000000000, NULL);
  write_str("in", "hugeacc.gltf", js);
  expect_refused("hugeacc.gltf", SPR_ERR_INVALID, "accessor 0 states count 1000000000");
  tet_gltf(js, sizeof js, "tet.bin", 1000000000000L, 4, NULL);
  write_str("in", "hugebuf.gltf", js);
  expect_refused("hugebuf.gltf", SPR_ERR_INVALID, "buffer 0 states byteLength 1000000000000 but tet.bin holds 72");
  tet_gltf(js, sizeof js, "data:application/octet-stream;base64,AAAA", 1000000000000L, 4, NULL);
  write_str("in", "hugedata.gltf", js);
  expect_refused("hugedata.gltf", SPR_ERR_INVALID, "buffer 0 states byteLength 1000000000000 but its data: URI");
}

// COLLADA data arrays and their accessors: assimp 5.2 takes a <float_array> without count= as
// empty and reads an accessor's values without checking them against the array, so both ran
// off their storage (a null-pointer read; found by fuzz_mesh, tests/hostile/corpus_mesh/
// dae-segv-array-without-count; valgrind showed the reads). Refused with the line; the box itself
// loads (test_collada_index_text)
static void test_collada_accessors(void** state) {
  (void)state;
  static const char kBox[] =
      "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
      "version=\"1.4.1\">\n<library_geometries><geometry id=\"box\"><mesh>\n"
      "<source id=\"pos\"><float_array id=\"pa\" %s>-1 -1 -1 -1 -1 1 -1 1 -1 -1 1 1 1 -1 -1 1 -1 1 1 1 "
      "-1 1 1 1</float_array>\n<technique_common><accessor source=\"#pa\" %s><param "
      "name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" "
      "type=\"float\"/></accessor></technique_common></source>\n"
      "<vertices id=\"vtx\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
      "<triangles count=\"12\"><input semantic=\"VERTEX\" source=\"#vtx\" offset=\"0\"/>\n"
      "<p>1 3 2 1 2 0 4 6 7 4 7 5 0 4 5 0 5 1 3 7 6 3 6 2 2 6 4 2 4 0 1 5 7 1 7 3</p></triangles>\n"
      "</mesh></geometry></library_geometries>\n<library_visual_scenes><visual_scene id=\"s\"><node "
      "id=\"n\"><instance_geometry url=\"#box\"/></node></visual_scene></library_visual_scenes>\n"
      "<scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
  static const struct {
    const char *array, *acc, *what;
  } kCase[] = {
      {"fount=\"24\"", "count=\"8\" stride=\"3\"", "line 4: <float_array> has no count="},
      {"count=\"20\"", "count=\"8\" stride=\"3\"",
       "line 5: <accessor count=\"8\" stride=\"3\" offset=\"0\"> reads past its array 'pa' of 20 values"},
      {"count=\"24\"", "count=\"9\" stride=\"3\"", "reads past its array 'pa' of 24 values"},
      {"count=\"24\"", "count=\"8\" stride=\"3\" offset=\"1\"", "offset=\"1\"> reads past"},
  };
  char text[2048];
  for (size_t i = 0; i < sizeof kCase / sizeof kCase[0]; i++) {
    snprintf(text, sizeof text, kBox, kCase[i].array, kCase[i].acc);
    write_str("in", "acc.dae", text);
    expect_refused("acc.dae", SPR_ERR_INVALID, kCase[i].what);
  }
  snprintf(text, sizeof text, kBox, "count=\"24\"", "count=\"8\" stride=\"3\"");
  write_str("in", "accok.dae", text);
  sprMesh m;
  char err[SPR_ERROR_SIZE];
  if (load("accok.dae", &m, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  assert_int_equal(m.ntri, 12);
  spr_mesh_free(&m);
}

// glTF ranges: a bufferView past its buffer, an accessor past its view (by its count, or by a
// byteOffset near 2^64 that wraps a size_t sum, the class of assimp's glTF2 read overflows) and
// a view named that does not exist are refused with the item, before assimp reads the buffer
static void test_gltf_ranges(void** state) {
  (void)state;
  unsigned char bin[72];
  tet_bin(bin);
  char p[512];
  path_in(p, sizeof p, "in", "tet.bin");
  write_file(p, bin, sizeof bin);
  static const struct {
    const char *from, *to, *what;
  } kCase[] = {
      {"\"byteOffset\":48,\"byteLength\":24", "\"byteOffset\":48,\"byteLength\":40",
       "bufferView 1 (buffer 0, byteOffset 48, byteLength 40, byteStride 0) does not lie within"},
      {"{\"buffer\":0,\"byteOffset\":0", "{\"buffer\":3,\"byteOffset\":0", "bufferView 0 (buffer 3"},
      {"\"count\":4,", "\"count\":5,", "accessor 0 (byteOffset 0, count 5 of 12 bytes, stride 12) reaches past"},
      {"{\"bufferView\":1,", "{\"bufferView\":1,\"byteOffset\":18446744073709551608,", "accessor 1 (byteOffset"},
      {"{\"bufferView\":1,", "{\"bufferView\":7,", "accessor 1 names bufferView 7, but the file has 2"},
  };
  char js[2048], bad[2300];
  tet_gltf(js, sizeof js, "tet.bin", 72, 4, NULL);
  for (size_t i = 0; i < sizeof kCase / sizeof kCase[0]; i++) {
    const char* at = strstr(js, kCase[i].from);
    assert_non_null(at);
    snprintf(bad, sizeof bad, "%.*s%s%s", (int)(at - js), js, kCase[i].to, at + strlen(kCase[i].from));
    write_str("in", "range.gltf", bad);
    expect_refused("range.gltf", SPR_ERR_INVALID, kCase[i].what);
  }
}

// ---------------------------------------------------------------- what a file is

// a face with no vertex (PLY and OFF can state one): assimp 5.2's triangulation aborts the process
// on it (an assertion), so the loader refuses it before that step; the same file without that
// face loads (4 triangles of a tetrahedron)
static void test_face_without_vertices(void** state) {
  (void)state;
  const char* head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face %d\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n%s";
  char text[512];
  snprintf(text, sizeof text, head, 5, "0\n");
  write_str("in", "emptyface.ply", text);
  expect_refused("emptyface.ply", SPR_ERR_INVALID, "face 4 of mesh 0 has no vertices");
  // a PLY whose magic is not lower case, without end_header (assimp reads it as PLY by its
  // extension and loops for ever): found by fuzz_mesh, refused like "ply", at its first line
  // that is not a header line (the data), or at the end when there is none
  write_str("in", "mixed.ply", "Ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n0\n");
  expect_refused("mixed.ply", SPR_ERR_INVALID, "line 5: PLY header line '0' is not 'format'");
  write_str("in", "noend.ply", "Ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  expect_refused("noend.ply", SPR_ERR_INVALID, "PLY header has no end_header line");
  // header lines assimp would read its own way: a garbled keyword (found by fuzz_mesh: assimp
  // asked for 45 GB; tests/hostile/corpus_mesh/ply-oom-garbled-element), a count that is not a
  // number, an unknown property type
  static const struct {
    const char *line, *what;
  } kBad[] = {{"elemen\xff\xff f1 1.0", "line 3: PLY header line 'elemen"},
              {"element vertex 4x", "line 3: PLY header line 'element vertex 4x'"},
              {"element vertex 4\nproperty quad x", "line 4: PLY header line 'property quad x'"},
              {"element vertex 4\nproperty list uchar", "line 4: PLY header line 'property list uchar'"},
              // a PLY holding "<COLLADA" is still checked as PLY (found by fuzz_mesh: the XML check
              // alone let assimp's PLY reader loop; tests/hostile/corpus_mesh/ply-hang-*)
              {"element vertex 4\nprope<COLLADA x", "line 4: PLY header line 'prope<COLLADA x'"}};
  for (size_t i = 0; i < sizeof kBad / sizeof kBad[0]; i++) {
    snprintf(text, sizeof text, "ply\nformat ascii 1.0\n%s\nend_header\n", kBad[i].line);
    write_str("in", "badhead.ply", text);
    expect_refused("badhead.ply", SPR_ERR_INVALID, kBad[i].what);
  }
  snprintf(text, sizeof text, head, 4, "");
  write_str("in", "tet.ply", text);
  sprMesh m;
  char err[SPR_ERROR_SIZE];
  if (load("tet.ply", &m, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  assert_int_equal(m.ntri, 4);
  spr_mesh_free(&m);
}

// a COLLADA index list with a character that is not a digit, a sign or a space: assimp 5.2
// reads a <p> until its text ends and never consumes such a character, pushing zero indices
// until memory runs out (1.2 GB asked for within a second; found by fuzz_mesh, both inputs in
// tests/hostile/corpus_mesh/dae-oom-*); refused by the pre-scan with the line, before assimp runs.
// The same box with a clean list loads (12 triangles)
static void test_collada_index_text(void** state) {
  (void)state;
  static const char kBox[] =
      "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
      "version=\"1.4.1\">\n<library_geometries><geometry id=\"box\"><mesh>\n"
      "<source id=\"pos\"><float_array id=\"pa\" count=\"24\">-1 -1 -1 -1 -1 1 -1 1 -1 -1 1 1 1 -1 -1 1 -1 1 1 1 "
      "-1 1 1 1</float_array><technique_common><accessor source=\"#pa\" count=\"8\" stride=\"3\"><param "
      "name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" "
      "type=\"float\"/></accessor></technique_common></source>\n"
      "<vertices id=\"vtx\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
      "<triangles count=\"12\"><input semantic=\"VERTEX\" source=\"#vtx\" offset=\"0\"/>\n"
      "<p>1 3 2 1 2 0 4 6 7 4 7 5 0 4 5 0 5 1 3 7 6 3 6 2 2 6 4 2 4 0 1 5 7 1 7 %s</p></triangles>\n"
      "</mesh></geometry></library_geometries>\n<library_visual_scenes><visual_scene id=\"s\"><node "
      "id=\"n\"><instance_geometry url=\"#box\"/></node></visual_scene></library_visual_scenes>\n"
      "<scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
  char text[2048];
  static const struct {
    const char *tail, *what;
  } kBad[] = {{"3.0", "holds '.'"}, {"3,", "holds ','"}, {"x3", "holds 'x'"}, {"3\x01", "holds byte 0x01"}};
  for (size_t i = 0; i < sizeof kBad / sizeof kBad[0]; i++) {
    snprintf(text, sizeof text, kBox, kBad[i].tail);
    write_str("in", "badp.dae", text);
    expect_refused("badp.dae", SPR_ERR_INVALID, "line 7: the <p> of <triangles>");
    expect_refused("badp.dae", SPR_ERR_INVALID, kBad[i].what);
  }
  // the same behind bytes that are not XML (assimp reads a .dae past them; found by fuzz_mesh,
  // tests/hostile/corpus_mesh/dae-oom-prefix-before-xml): the scan finds the file by its name
  snprintf(text, sizeof text, "\xee\xdf%s", kBox);
  char text2[2100];
  snprintf(text2, sizeof text2, text, "3.0");
  write_str("in", "prefixp.dae", text2);
  expect_refused("prefixp.dae", SPR_ERR_INVALID, "the <p> of <triangles> holds '.'");
  snprintf(text, sizeof text, kBox, "+3");
  write_str("in", "goodp.dae", text);
  sprMesh m;
  char err[SPR_ERROR_SIZE];
  if (load("goodp.dae", &m, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  assert_int_equal(m.ntri, 12);
  spr_mesh_free(&m);
}

static void test_not_regular(void** state) {
  (void)state;
  char p[512];
  path_in(p, sizeof p, "in", "pipe.stl");
  assert_int_equal(mkfifo(p, 0600), 0);
  time_t t0 = time(NULL);
  expect_refused("pipe.stl", SPR_ERR_INVALID, "is a FIFO, not a regular file");
  assert_true(time(NULL) - t0 < 5); // refused at once, not blocked waiting for a writer
  path_in(p, sizeof p, "in", "folder.obj");
  assert_int_equal(mkdir(p, 0700), 0);
  expect_refused("folder.obj", SPR_ERR_INVALID, "is a directory");
  char err[SPR_ERROR_SIZE];
  sprMesh m;
  assert_int_equal(spr_mesh_load("/dev/zero", NULL, &m, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "'/dev/zero' is a character device");
  // a glTF whose buffer is a FIFO: refused, not blocked
  path_in(p, sizeof p, "in", "pipe.bin");
  assert_int_equal(mkfifo(p, 0600), 0);
  write_tet("pipebuf.gltf", "pipe.bin");
  expect_refused("pipebuf.gltf", SPR_ERR_INVALID, "pipe.bin' is a FIFO");
}

// ---------------------------------------------------------------- sub-resources outside the root

static void test_outside_root(void** state) {
  (void)state;
  unsigned char bin[72];
  tet_bin(bin);
  char p[512], q[512];
  path_in(p, sizeof p, "out", "secret.bin");
  write_file(p, bin, sizeof bin);
  write_tet("dotdot.gltf", "../out/secret.bin");
  expect_refused("dotdot.gltf", SPR_ERR_INVALID, "is outside the folders a mesh may read");
  write_tet("absolute.gltf", p);
  expect_refused("absolute.gltf", SPR_ERR_INVALID, "secret.bin");
  expect_refused("absolute.gltf", SPR_ERR_INVALID, "is outside the folders a mesh may read");
  path_in(q, sizeof q, "in", "link.bin");
  assert_int_equal(symlink(p, q), 0);
  write_tet("symlink.gltf", "link.bin");
  expect_refused("symlink.gltf", SPR_ERR_INVALID, "link.bin' (");
  expect_refused("symlink.gltf", SPR_ERR_INVALID, "is outside the folders a mesh may read");
  // an OBJ's mtllib outside: assimp would go on without it; the load is refused instead
  write_str("out", "secret.mtl", "newmtl m\nKd 1 0 0\n");
  write_str("in", "mtl.obj",
            "mtllib ../out/secret.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  expect_refused("mtl.obj", SPR_ERR_INVALID, "secret.mtl");
  // allowed when the outside folder is given as a root
  char err[SPR_ERROR_SIZE];
  sprMesh m;
  char root[512];
  snprintf(root, sizeof root, "%s/out", g_dir);
  const char* roots[] = {root};
  sprMeshOptions o = spr_mesh_options_default();
  o.roots = roots;
  o.nroots = 1;
  path_in(p, sizeof p, "in", "dotdot.gltf");
  sprStatus st = spr_mesh_load_opt(p, NULL, &o, &m, err, sizeof err);
  if (st != SPR_OK) fail_msg("%s", err);
  assert_int_equal(m.ntri, 4);
  spr_mesh_free(&m);
}

// through the URDF loader: the sub-resource inside the URDF's folder is listed in spr_spec_file,
// one outside makes the mesh a warning (the model runs without it)
static void test_urdf_lists_subresources(void** state) {
  (void)state;
  unsigned char bin[72];
  tet_bin(bin);
  char p[512];
  path_in(p, sizeof p, "in", "u.bin");
  write_file(p, bin, sizeof bin);
  write_tet("u.gltf", "u.bin");
  write_str("in", "r.urdf",
            "<robot name=\"r\"><link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" "
            "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><visual><geometry><mesh filename=\"u.gltf\"/></geometry>"
            "</visual><visual><geometry><mesh filename=\"dotdot.gltf\"/></geometry></visual></link></robot>");
  write_tet("dotdot.gltf", "../out/secret.bin");
  path_in(p, sizeof p, "in", "r.urdf");
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_load(p, err, sizeof err);
  if (!s) fail_msg("%s", err);
  int bin_listed = 0, secret_listed = 0;
  for (int i = 0; i < spr_spec_file_count(s); i++) {
    bin_listed += strstr(spr_spec_file(s, i), "u.bin") != NULL;
    secret_listed += strstr(spr_spec_file(s, i), "secret") != NULL;
  }
  assert_int_equal(bin_listed, 1);
  assert_int_equal(secret_listed, 0);
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) fail_msg("%s", err);
  assert_int_equal(spr_model_visual_count(m), 1); // u.gltf only
  spr_model_free(m);
}

// ---------------------------------------------------------------- two threads

typedef struct {
  const char* path;
  int ntri, nfile, fails;
  char err[SPR_ERROR_SIZE];
} Job;

static void* worker(void* arg) {
  Job* j = arg;
  for (int k = 0; k < 20; k++) {
    sprSpec* s = spr_spec_new();
    sprMeshOptions o = spr_mesh_options_default();
    o.spec = s;
    sprMesh m;
    if (spr_mesh_load_opt(j->path, NULL, &o, &m, j->err, sizeof j->err) != SPR_OK) {
      j->fails++;
    } else {
      j->ntri = m.ntri;
      j->nfile = spr_spec_file_count(s);
    }
    spr_mesh_free(&m);
    spr_spec_free(s);
    // a refused load in the same loop: its message is this thread's, not the other's
    char e2[SPR_ERROR_SIZE];
    char bad[512];
    path_in(bad, sizeof bad, "in", "dotdot.gltf");
    if (spr_mesh_load(bad, NULL, &m, e2, sizeof e2) == SPR_OK || !strstr(e2, "dotdot.gltf")) j->fails++;
  }
  return NULL;
}

static void test_two_threads(void** state) {
  (void)state;
  unsigned char bin[72];
  tet_bin(bin);
  char p[512];
  path_in(p, sizeof p, "in", "t.bin");
  write_file(p, bin, sizeof bin);
  write_tet("t.gltf", "t.bin");
  write_tet("dotdot.gltf", "../out/secret.bin");
  char gl[512];
  path_in(gl, sizeof gl, "in", "t.gltf");
  Job j[2] = {{gl, 0, 0, 0, ""}, {SPRUNG_SOURCE_DIR "/tests/data/meshes/box_cm_zup.dae", 0, 0, 0, ""}};
  pthread_t t[2];
  for (int i = 0; i < 2; i++) assert_int_equal(pthread_create(&t[i], NULL, worker, &j[i]), 0);
  for (int i = 0; i < 2; i++) pthread_join(t[i], NULL);
  for (int i = 0; i < 2; i++)
    if (j[i].fails) fail_msg("thread %d: %d failures: %s", i, j[i].fails, j[i].err);
  assert_int_equal(j[0].ntri, 4);
  assert_int_equal(j[0].nfile, 2); // t.gltf and t.bin
  assert_int_equal(j[1].ntri, 12); // the box: 6 faces, 2 triangles each
  assert_int_equal(j[1].nfile, 1);
}

// ---------------------------------------------------------------- the fuzzer's regression inputs

static void test_replay(void** state) {
  (void)state;
  int n = replay_dir(SPRUNG_SOURCE_DIR "/tests/hostile/corpus_mesh", "", LLVMFuzzerTestOneInput);
  int seeds = replay_dir(SPRUNG_SOURCE_DIR "/tests/fuzz/mesh_seeds", "", LLVMFuzzerTestOneInput);
  print_message("replayed %d mesh regression inputs and %d seeds\n", n, seeds);
  assert_true(seeds >= 6);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gltf_external_buffer_loads),
      cmocka_unit_test(test_deep_collada),
      cmocka_unit_test(test_collada_instances),
      cmocka_unit_test(test_deep_gltf),
      cmocka_unit_test(test_huge_counts),
      cmocka_unit_test(test_face_without_vertices),
      cmocka_unit_test(test_collada_index_text),
      cmocka_unit_test(test_gltf_ranges),
      cmocka_unit_test(test_collada_accessors),
      cmocka_unit_test(test_not_regular),
      cmocka_unit_test(test_outside_root),
      cmocka_unit_test(test_urdf_lists_subresources),
      cmocka_unit_test(test_two_threads),
      cmocka_unit_test(test_replay),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
