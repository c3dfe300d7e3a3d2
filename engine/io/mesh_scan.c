/* sprung — engine/io/mesh_scan.c: a mesh file's bytes checked before assimp reads them. assimp's
 * parsers recurse once per nesting level (XML elements, JSON values, node trees: a file nested
 * tens of thousands deep overflows the stack) and allocate what a header claims before reading it
 * (a PLY's `element vertex 4000000000`), so both are bounded here from the bytes alone: nesting
 * by SPR_MESH_MAX_DEPTH, node trees by SPR_MESH_MAX_NODES, every stated count by what the file's
 * length can hold (at least one to two bytes per item, or the item's binary size) and by a
 * memory budget. The scanners only count; none builds a document, none recurses.
 * SPDX-License-Identifier: MIT */
#define _GNU_SOURCE // memmem
#include "mesh_scan.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "sprung/mesh.h"
#include "util.h"

// bytes assimp keeps per stated item (a vertex's position, normal and colour, a face's indices),
// for the memory budget: a generous average, not an exact figure
#define BYTES_PER_ITEM 64

static int is_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

static int line_of(const sprMeshScan* in, size_t pos) {
  int ln = 1;
  for (size_t i = 0; i < pos && i < in->len; i++) ln += in->buf[i] == '\n';
  return ln;
}

// a non-negative decimal integer; saturates at UINT64_MAX (a count beyond any file)
static uint64_t read_u64(const unsigned char* p, const unsigned char* end, const unsigned char** next) {
  uint64_t v = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    unsigned d = (unsigned)(*p++ - '0');
    v = v > (UINT64_MAX - d) / 10 ? UINT64_MAX : v * 10 + d;
  }
  if (next) *next = p;
  return v;
}

static uint64_t mul_sat(uint64_t a, uint64_t b) { return a && b > UINT64_MAX / a ? UINT64_MAX : a * b; }
static uint64_t add_sat(uint64_t a, uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }

static int over_budget(const sprMeshScan* in, uint64_t items, const char* what, char* err, size_t errsz) {
  if (mul_sat(items, BYTES_PER_ITEM) <= in->budget) return 0;
  spr__err(err, errsz,
           "mesh '%s': %s (%llu items) would need about %llu MB, more than the %llu MB a mesh may use "
           "(a quarter of physical memory)",
           in->path, what, (unsigned long long)items, (unsigned long long)(mul_sat(items, BYTES_PER_ITEM) >> 20),
           (unsigned long long)(in->budget >> 20));
  return 1;
}

// ---------------------------------------------------------------- node graphs

typedef struct {
  int n, cap;    // nodes
  int ne, cap_e; // edges
  int (*e)[2];   // parent -> child (a nested node or an instanced one)
  int nomem;
} Graph;

static void graph_edge(Graph* g, int a, int b) {
  if (g->ne == g->cap_e) {
    int c = g->cap_e ? 2 * g->cap_e : 64;
    void* p = realloc(g->e, (size_t)c * sizeof *g->e);
    if (!p) {
      g->nomem = 1;
      return;
    }
    g->e = p;
    g->cap_e = c;
  }
  g->e[g->ne][0] = a;
  g->e[g->ne][1] = b;
  g->ne++;
}

static int cmp_edge(const void* a, const void* b) {
  const int* x = a;
  const int* y = b;
  return x[0] != y[0] ? (x[0] < y[0] ? -1 : 1) : (x[1] < y[1] ? -1 : x[1] > y[1]);
}

// The tree assimp builds from the graph (every path from a root is a node of its own): refuse a
// cycle, a depth over SPR_MESH_MAX_DEPTH or more than SPR_MESH_MAX_NODES nodes. Iterative DFS with
// memoised subtree sizes and depths (saturating), so a chain or a DAG of any shape costs O(n + e).
static int graph_check(const sprMeshScan* in, Graph* g, const char* what, char* err, size_t errsz) {
  if (g->nomem) {
    spr__err(err, errsz, "out of memory checking mesh '%s'", in->path);
    return -1;
  }
  if (g->n == 0) return 0;
  if (g->ne) qsort(g->e, (size_t)g->ne, sizeof *g->e, cmp_edge); // (NULL, 0) is undefined
  int* first = calloc((size_t)g->n + 1, sizeof *first);
  int* indeg = calloc((size_t)g->n, sizeof *indeg);
  unsigned char* state = calloc((size_t)g->n, 1);
  uint64_t* size = calloc((size_t)g->n, sizeof *size);
  int* depth = calloc((size_t)g->n, sizeof *depth);
  int(*stack)[2] = malloc((size_t)g->n * sizeof *stack);
  int rc = 0;
  if (!first || !indeg || !state || !size || !depth || !stack) {
    spr__err(err, errsz, "out of memory checking mesh '%s'", in->path);
    rc = -1;
    goto done;
  }
  for (int i = 0; i < g->ne; i++) {
    first[g->e[i][0] + 1]++;
    indeg[g->e[i][1]]++;
  }
  for (int i = 0; i < g->n; i++) first[i + 1] += first[i];
  uint64_t total = 0;
  int maxdepth = 0;
  // roots first (in-degree 0), then whatever is left: only cycles remain unvisited
  for (int pass = 0; pass < 2 && !rc; pass++)
    for (int r = 0; r < g->n && !rc; r++) {
      if (state[r] || (pass == 0 && indeg[r])) continue;
      int sp = 0;
      stack[sp][0] = r;
      stack[sp][1] = first[r];
      sp++;
      state[r] = 1;
      while (sp && !rc) {
        int v = stack[sp - 1][0];
        int k = stack[sp - 1][1];
        if (k < first[v + 1]) {
          stack[sp - 1][1]++;
          int w = g->e[k][1];
          if (state[w] == 1) {
            spr__err(err, errsz, "mesh '%s': its %s form a cycle (node %d is its own descendant)", in->path, what, w);
            rc = -1;
          } else if (state[w] == 0) {
            state[w] = 1;
            stack[sp][0] = w;
            stack[sp][1] = first[w];
            sp++;
          }
          continue;
        }
        uint64_t s = 1;
        int d = 0;
        for (int j = first[v]; j < first[v + 1]; j++) {
          s = add_sat(s, size[g->e[j][1]]);
          if (depth[g->e[j][1]] > d) d = depth[g->e[j][1]];
        }
        size[v] = s;
        depth[v] = d + 1 > SPR_MESH_MAX_DEPTH + 1 ? SPR_MESH_MAX_DEPTH + 1 : d + 1;
        state[v] = 2;
        sp--;
      }
      if (rc) break;
      total = add_sat(total, size[r]);
      if (depth[r] > maxdepth) maxdepth = depth[r];
    }
  if (!rc && maxdepth > SPR_MESH_MAX_DEPTH) {
    spr__err(err, errsz, "mesh '%s': its %s nest more than %d levels deep (the limit)", in->path, what,
             SPR_MESH_MAX_DEPTH);
    rc = -1;
  } else if (!rc && total > SPR_MESH_MAX_NODES) {
    spr__err(err, errsz, "mesh '%s': its %s expand to %llu nodes, more than the limit of %d", in->path, what,
             (unsigned long long)total, SPR_MESH_MAX_NODES);
    rc = -1;
  }
done:
  free(first);
  free(indeg);
  free(state);
  free(size);
  free(depth);
  free(stack);
  return rc;
}

// ---------------------------------------------------------------- XML (COLLADA)

typedef struct {
  const unsigned char* id; // <node id=...>, into the buffer
  size_t idlen;
} XNode;

typedef struct {
  const unsigned char* url; // <instance_node url="#X"> without '#'
  size_t len;
  int parent; // the node it sits in
} XInst;

// a data array (<float_array id count>) or an accessor into one (<accessor source="#id" count
// stride offset>): assimp 5.2 reads an accessor's values without checking them against the
// array, and takes a missing count= as 0 (its reads then start at a null pointer)
typedef struct {
  const unsigned char* id; // the array's id, or the accessor's source without '#'
  size_t len;
  uint64_t count, stride, offset;
  size_t pos;
} XArr;

// the primitive elements whose count= assimp multiplies by the inputs' offsets
static int is_prim(const unsigned char* n, size_t len) {
  static const char* k[] = {"triangles", "polylist",  "polygons", "lines",         "linestrips",
                            "trifans",   "tristrips", "vertices", "vertex_weights"};
  for (size_t i = 0; i < sizeof k / sizeof *k; i++)
    if (strlen(k[i]) == len && !memcmp(k[i], n, len)) return 1;
  return 0;
}

static int name_is(const unsigned char* n, size_t len, const char* s) { return strlen(s) == len && !memcmp(n, s, len); }

typedef struct {
  const unsigned char* name;
  size_t len;
  int node;        // innermost <node> (index into nodes) or -1
  int prim;        // this element is a primitive
  uint64_t count;  // its count=
  uint64_t maxoff; // largest offset= of its <input>s
  uint64_t vsum;   // sum of its <vcount>
  size_t pos;
} XFrame;

static const unsigned char* find(const unsigned char* p, const unsigned char* end, const char* s) {
  size_t n = strlen(s);
  for (; p + n <= end; p++)
    if (!memcmp(p, s, n)) return p;
  return NULL;
}

static int xml_scan(const sprMeshScan* in, char* err, size_t errsz) {
  const unsigned char *p = in->buf, *end = in->buf + in->len;
  XFrame st[SPR_MESH_MAX_DEPTH + 1];
  int depth = 0, rc = 0;
  XNode* nodes = NULL;
  XInst* inst = NULL;
  XArr *arrs = NULL, *accs = NULL;
  int nnodes = 0, capn = 0, ninst = 0, capi = 0, narr = 0, capar = 0, nacc = 0, capac = 0;
  Graph g;
  memset(&g, 0, sizeof g);
  const uint64_t len = in->len;
  while (p < end && !rc) {
    if (*p != '<') {
      // text: only the index lists matter. A <vcount>'s sum sizes an index array; a <p> is read
      // by assimp 5.2 until its text ends, one integer at a time, and a character that is not
      // a digit, a sign or a space is never consumed: it pushes zeros until memory runs out
      const unsigned char* q = memchr(p, '<', (size_t)(end - p));
      if (!q) q = end;
      if (depth >= 2 && name_is(st[depth - 1].name, st[depth - 1].len, "p") && st[depth - 2].prim) {
        for (const unsigned char* c = p; c < q; c++)
          if (!((*c >= '0' && *c <= '9') || *c == '-' || *c == '+' || *c == ' ' || *c == '\t' || *c == '\n' ||
                *c == '\r')) {
            char what[16];
            if (*c >= 0x21 && *c < 0x7f)
              snprintf(what, sizeof what, "'%c'", *c);
            else
              snprintf(what, sizeof what, "byte 0x%02x", *c);
            spr__err(err, errsz,
                     "mesh '%s' line %d: the <p> of <%.*s> holds %s, not an index: an index list is whole numbers "
                     "separated by spaces",
                     in->path, line_of(in, (size_t)(c - in->buf)), (int)st[depth - 2].len,
                     (const char*)st[depth - 2].name, what);
            rc = -1;
            break;
          }
        if (rc) break;
      }
      if (depth > 0 && name_is(st[depth - 1].name, st[depth - 1].len, "vcount") && depth >= 2) {
        uint64_t sum = 0;
        while (p < q) {
          if (*p >= '0' && *p <= '9')
            sum = add_sat(sum, read_u64(p, q, &p));
          else
            p++;
        }
        st[depth - 2].vsum = add_sat(st[depth - 2].vsum, sum);
      }
      p = q;
      continue;
    }
    const char* close = NULL;
    if (end - p >= 4 && !memcmp(p, "<!--", 4))
      close = "-->";
    else if (end - p >= 9 && !memcmp(p, "<![CDATA[", 9))
      close = "]]>";
    else if (end - p >= 2 && p[1] == '?')
      close = "?>";
    else if (end - p >= 2 && p[1] == '!')
      close = ">";
    if (close) {
      const unsigned char* q = find(p + 2, end, close);
      p = q ? q + strlen(close) : end;
      continue;
    }
    if (end - p >= 2 && p[1] == '/') { // end tag
      const unsigned char* q = memchr(p, '>', (size_t)(end - p));
      p = q ? q + 1 : end;
      if (depth == 0) continue; // unbalanced: the XML parser will say so
      XFrame* f = &st[--depth];
      uint64_t per = f->maxoff + 1;
      if (f->prim && (mul_sat(f->count, per) > len || mul_sat(f->vsum, per) > len)) {
        spr__err(err, errsz,
                 "mesh '%s' line %d: <%.*s count=\"%llu\"> with %llu indices per vertex (vcount sum %llu) cannot "
                 "fit in the file's %llu bytes",
                 in->path, line_of(in, f->pos), (int)f->len, (const char*)f->name, (unsigned long long)f->count,
                 (unsigned long long)per, (unsigned long long)f->vsum, (unsigned long long)len);
        rc = -1;
      }
      continue;
    }
    // a start tag: name, attributes, then '>' or "/>"
    size_t pos = (size_t)(p - in->buf);
    const unsigned char* n = ++p;
    while (p < end && !is_space(*p) && *p != '>' && *p != '/') p++;
    size_t nlen = (size_t)(p - n);
    const unsigned char* colon = memchr(n, ':', nlen); // a namespace prefix does not change the element
    if (colon) {
      nlen -= (size_t)(colon + 1 - n);
      n = colon + 1;
    }
    XFrame f = {n, nlen, depth ? st[depth - 1].node : -1, is_prim(n, nlen), 0, 0, 0, pos};
    int is_node = name_is(n, nlen, "node"), is_inst = name_is(n, nlen, "instance_node");
    const unsigned char *id = NULL, *url = NULL;
    size_t idlen = 0, urllen = 0;
    uint64_t count = 0, stride = 1, offset = 0;
    int selfclose = 0, has_count = 0;
    const int is_array = nlen > 6 && !memcmp(n + nlen - 6, "_array", 6), is_acc = name_is(n, nlen, "accessor");
    const unsigned char* src = NULL;
    size_t srclen = 0;
    while (p < end && !rc) {
      while (p < end && is_space(*p)) p++;
      if (p >= end) break;
      if (*p == '>') {
        p++;
        break;
      }
      if (*p == '/') {
        selfclose = 1;
        p++;
        continue;
      }
      const unsigned char* a = p;
      while (p < end && !is_space(*p) && *p != '=' && *p != '>' && *p != '/') p++;
      size_t alen = (size_t)(p - a);
      while (p < end && is_space(*p)) p++;
      if (p >= end || *p != '=') continue;
      p++;
      while (p < end && is_space(*p)) p++;
      if (p >= end || (*p != '"' && *p != '\'')) continue;
      unsigned char qc = *p++;
      const unsigned char* v = p;
      const unsigned char* ve = memchr(p, qc, (size_t)(end - p));
      if (!ve) ve = end;
      p = ve < end ? ve + 1 : end;
      const unsigned char* vs = v;
      while (vs < ve && is_space(*vs)) vs++;
      uint64_t num = vs < ve && *vs >= '0' && *vs <= '9' ? read_u64(vs, ve, NULL) : 0;
      if (name_is(a, alen, "count") || name_is(a, alen, "offset") || name_is(a, alen, "set") ||
          name_is(a, alen, "stride")) {
        if (num > len) {
          spr__err(err, errsz, "mesh '%s' line %d: <%.*s %.*s=\"%llu\"> is more than the file's %llu bytes can hold",
                   in->path, line_of(in, pos), (int)nlen, (const char*)n, (int)alen, (const char*)a,
                   (unsigned long long)num, (unsigned long long)len);
          rc = -1;
        }
        if (name_is(a, alen, "count")) count = num, has_count = 1;
        if (name_is(a, alen, "stride")) stride = num;
        if (name_is(a, alen, "offset")) offset = num;
        if (name_is(a, alen, "offset") && depth > 0 && st[depth - 1].prim && num > st[depth - 1].maxoff)
          st[depth - 1].maxoff = num;
      } else if (name_is(a, alen, "id")) {
        id = v;
        idlen = (size_t)(ve - v);
      } else if (name_is(a, alen, "url")) {
        url = v;
        urllen = (size_t)(ve - v);
      } else if (name_is(a, alen, "source")) {
        src = v;
        srclen = (size_t)(ve - v);
      }
    }
    if (rc) break;
    if (is_array && !has_count) {
      spr__err(err, errsz, "mesh '%s' line %d: <%.*s> has no count= (the number of its values)", in->path,
               line_of(in, pos), (int)nlen, (const char*)n);
      rc = -1;
      break;
    }
    if (is_array || (is_acc && src && srclen > 1 && src[0] == '#')) {
      XArr** list = is_array ? &arrs : &accs;
      int *nl = is_array ? &narr : &nacc, *cl = is_array ? &capar : &capac;
      if (*nl == *cl) {
        *cl = *cl ? 2 * *cl : 16;
        void* q = realloc(*list, (size_t)*cl * sizeof **list);
        if (!q) {
          g.nomem = 1;
          break;
        }
        *list = q;
      }
      XArr* x = &(*list)[(*nl)++];
      x->id = is_array ? id : src + 1;
      x->len = is_array ? (id ? idlen : 0) : srclen - 1;
      x->count = count, x->stride = stride, x->offset = offset, x->pos = pos;
    }
    if (mul_sat(count, stride) > len) {
      spr__err(err, errsz,
               "mesh '%s' line %d: <%.*s count=\"%llu\" stride=\"%llu\"> cannot fit in the file's %llu bytes", in->path,
               line_of(in, pos), (int)nlen, (const char*)n, (unsigned long long)count, (unsigned long long)stride,
               (unsigned long long)len);
      rc = -1;
      break;
    }
    f.count = count;
    if (is_node) {
      if (nnodes == capn) {
        capn = capn ? 2 * capn : 64;
        void* q = realloc(nodes, (size_t)capn * sizeof *nodes);
        if (!q) {
          g.nomem = 1;
          break;
        }
        nodes = q;
      }
      nodes[nnodes].id = id;
      nodes[nnodes].idlen = idlen;
      if (f.node >= 0) graph_edge(&g, f.node, nnodes);
      f.node = nnodes++;
    }
    if (is_inst && url && f.node >= 0) {
      if (ninst == capi) {
        capi = capi ? 2 * capi : 64;
        void* q = realloc(inst, (size_t)capi * sizeof *inst);
        if (!q) {
          g.nomem = 1;
          break;
        }
        inst = q;
      }
      if (urllen && url[0] == '#') {
        url++;
        urllen--;
      }
      inst[ninst].url = url;
      inst[ninst].len = urllen;
      inst[ninst].parent = f.node;
      ninst++;
    }
    if (selfclose) continue;
    if (depth == SPR_MESH_MAX_DEPTH) {
      spr__err(err, errsz, "mesh '%s' line %d: XML nested more than %d elements deep (the limit)", in->path,
               line_of(in, pos), SPR_MESH_MAX_DEPTH);
      rc = -1;
      break;
    }
    st[depth++] = f;
  }
  if (!rc) {
    // instance_node targets by id
    g.n = nnodes;
    for (int i = 0; i < ninst; i++) {
      for (int j = 0; j < nnodes; j++) // linear: files with instances have few nodes; capped below
        if (nodes[j].id && nodes[j].idlen == inst[i].len && !memcmp(nodes[j].id, inst[i].url, inst[i].len)) {
          graph_edge(&g, inst[i].parent, j);
          break;
        }
      if ((uint64_t)i * (uint64_t)nnodes > 100000000u) { // a quadratic lookup that long is an attack
        spr__err(err, errsz, "mesh '%s': %d <instance_node>s among %d nodes, too many to resolve", in->path, ninst,
                 nnodes);
        rc = -1;
        break;
      }
    }
    if (!rc) rc = graph_check(in, &g, "<node>s and <instance_node>s", err, errsz);
  }
  // each accessor within the array it names (offset + count x stride values); an accessor naming
  // no array of the file is assimp's to refuse
  for (int i = 0; i < nacc && !rc; i++) {
    const XArr* c = &accs[i];
    if ((uint64_t)i * (uint64_t)narr > 100000000u) {
      spr__err(err, errsz, "mesh '%s': %d <accessor>s among %d arrays, too many to resolve", in->path, nacc, narr);
      rc = -1;
      break;
    }
    for (int j = 0; j < narr; j++) {
      const XArr* a = &arrs[j];
      if (!a->id || a->len != c->len || memcmp(a->id, c->id, c->len)) continue;
      if (c->count > 0 && add_sat(c->offset, mul_sat(c->count, c->stride)) > a->count) {
        spr__err(err, errsz,
                 "mesh '%s' line %d: <accessor count=\"%llu\" stride=\"%llu\" offset=\"%llu\"> reads past its "
                 "array '%.*s' of %llu values",
                 in->path, line_of(in, c->pos), (unsigned long long)c->count, (unsigned long long)c->stride,
                 (unsigned long long)c->offset, (int)c->len, (const char*)c->id, (unsigned long long)a->count);
        rc = -1;
      }
      break;
    }
  }
  if (g.nomem && !rc) {
    spr__err(err, errsz, "out of memory checking mesh '%s'", in->path);
    rc = -1;
  }
  free(arrs);
  free(accs);
  free(nodes);
  free(inst);
  free(g.e);
  return rc;
}

// ---------------------------------------------------------------- JSON (glTF)

typedef struct {
  double stated;   // byteLength
  long long avail; // bytes the uri or the GLB chunk holds (-1: not known yet)
  char uri[1024];  // decoded; empty: none
  int has_uri;
  char key[128]; // glTF 1: its name
} JBuf;

typedef struct {
  double count, sparse, comp;
  char type[8];
  int has_view;
  double view, offset; // glTF 2: its bufferView's index (-1: named, glTF 1) and byteOffset
} JAcc;

typedef struct {
  double buffer, offset, length, stride; // glTF 2 bufferView (buffer -1: named, glTF 1)
} JView;

typedef struct {
  char key[128]; // glTF 1: its name
} JNode;

typedef struct {
  int node;      // parent index
  double num;    // child index (glTF 2) or -1
  char key[128]; // child name (glTF 1)
} JChild;

typedef struct {
  const unsigned char* key; // the member being read (objects) or NULL (arrays)
  size_t keylen;
  char isobj;
  long idx; // item index (arrays and objects alike)
} JFrame;

// decode a JSON string's contents (escapes included) into out; returns 0 if it did not fit
static int jstr(const unsigned char* s, size_t n, char* out, size_t outsz) {
  size_t o = 0;
  for (size_t i = 0; i < n; i++) {
    unsigned c = s[i];
    if (c == '\\' && i + 1 < n) {
      c = s[++i];
      switch (c) {
        case 'b': c = '\b'; break;
        case 'f': c = '\f'; break;
        case 'n': c = '\n'; break;
        case 'r': c = '\r'; break;
        case 't': c = '\t'; break;
        case 'u': {
          unsigned v = 0;
          for (int k = 0; k < 4 && i + 1 < n; k++) {
            unsigned h = s[++i];
            v = v * 16 + (h >= '0' && h <= '9'   ? h - '0'
                          : h >= 'a' && h <= 'f' ? h - 'a' + 10
                          : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                 : 0);
          }
          if (v >= 0x80) { // UTF-8 (a surrogate half stands as itself: nothing interesting is outside ASCII)
            if (o + 3 >= outsz) return 0;
            if (v >= 0x800) {
              out[o++] = (char)(0xE0 | (v >> 12));
              out[o++] = (char)(0x80 | ((v >> 6) & 0x3F));
            } else {
              out[o++] = (char)(0xC0 | (v >> 6));
            }
            c = 0x80 | (v & 0x3F);
          } else {
            c = v;
          }
          break;
        }
        default: break;
      }
    }
    if (o + 1 >= outsz) return 0;
    out[o++] = (char)c;
  }
  out[o] = 0;
  return 1;
}

static int jkey_is(const JFrame* f, const char* s) {
  if (!f->isobj || !f->key) return 0;
  char k[64];
  return jstr(f->key, f->keylen, k, sizeof k) && !strcmp(k, s);
}

typedef struct {
  JBuf* buf;
  JAcc* acc;
  JView* view;
  JNode* node;
  JChild* child;
  int nbuf, nacc, nview, nnode, nchild, capb, capa, capv, capn, capc;
  int nomem;
} JDoc;

static void* grow(void* p, int* cap, int n, size_t elem, int* nomem) {
  if (n < *cap) return p;
  int c = *cap ? 2 * *cap : 16;
  void* q = realloc(p, (size_t)c * elem);
  if (!q) {
    *nomem = 1;
    return p;
  }
  memset((char*)q + (size_t)*cap * elem, 0, (size_t)(c - *cap) * elem);
  *cap = c;
  return q;
}

// a value at the top of the stack: st[0] is the document, st[1] a top-level collection
// (buffers/accessors/nodes), st[2] one item, st[3] a member of it
static void jvalue(JDoc* d, JFrame* st, int depth, int is_str, const unsigned char* s, size_t n) {
  if (depth < 3) return;
  int which = jkey_is(&st[0], "buffers")       ? 1
              : jkey_is(&st[0], "accessors")   ? 2
              : jkey_is(&st[0], "nodes")       ? 3
              : jkey_is(&st[0], "bufferViews") ? 4
                                               : 0;
  if (!which) return;
  // the item is the one opened last (jopen): a scalar among the items has no record
  int item = (which == 1 ? d->nbuf : which == 2 ? d->nacc : which == 3 ? d->nnode : d->nview) - 1;
  if (item < 0) return;
  char tmp[1024];
  double num = 0;
  if (!is_str) {
    num = jstr(s, n, tmp, 64) ? strtod(tmp, NULL) : 1e300; // a number that long: refuse what it counts
  }
  if (which == 1 && depth == 3) {
    JBuf* b = &d->buf[item];
    if (jkey_is(&st[2], "byteLength") && !is_str) b->stated = num;
    if (jkey_is(&st[2], "uri") && is_str) {
      b->has_uri = 1;
      if (!jstr(s, n, b->uri, sizeof b->uri)) b->uri[0] = 0, b->avail = 0;
      if (!strncmp(b->uri, "data:", 5)) {
        const char* comma = strchr(b->uri, ','); // base64: 3 bytes per 4 characters
        b->avail = comma ? (long long)(n - (size_t)(comma + 1 - b->uri)) * 3 / 4 + 3 : 0;
      }
    }
  } else if (which == 2 && depth == 3) {
    JAcc* a = &d->acc[item];
    if (jkey_is(&st[2], "count") && !is_str) a->count = num;
    if (jkey_is(&st[2], "componentType") && !is_str) a->comp = num;
    if (jkey_is(&st[2], "bufferView")) a->has_view = 1, a->view = is_str ? -1 : num;
    if (jkey_is(&st[2], "byteOffset") && !is_str) a->offset = num;
    if (jkey_is(&st[2], "type") && is_str) jstr(s, n, a->type, sizeof a->type);
  } else if (which == 4 && depth == 3) {
    JView* v = &d->view[item];
    if (jkey_is(&st[2], "buffer")) v->buffer = is_str ? -1 : num;
    if (jkey_is(&st[2], "byteOffset") && !is_str) v->offset = num;
    if (jkey_is(&st[2], "byteLength") && !is_str) v->length = num;
    if (jkey_is(&st[2], "byteStride") && !is_str) v->stride = num;
  } else if (which == 2 && depth == 4 && jkey_is(&st[2], "sparse") && jkey_is(&st[3], "count") && !is_str) {
    d->acc[item].sparse = num;
  } else if (which == 3 && depth == 4 && jkey_is(&st[2], "children")) {
    d->child = grow(d->child, &d->capc, d->nchild, sizeof *d->child, &d->nomem);
    if (d->nomem) return;
    JChild* c = &d->child[d->nchild++];
    c->node = item;
    c->num = is_str ? -1 : num;
    c->key[0] = 0;
    if (is_str && !jstr(s, n, c->key, sizeof c->key)) c->key[0] = 0;
  }
}

// a container opens at depth (st[depth] is its frame): items of the top-level collections get records
static void jopen(JDoc* d, JFrame* st, int depth) {
  if (depth != 2 || st[1].idx < 0) return;
  char key[128] = "";
  if (st[1].isobj && st[1].key && !jstr(st[1].key, st[1].keylen, key, sizeof key)) key[0] = 0;
  if (jkey_is(&st[0], "buffers")) {
    d->buf = grow(d->buf, &d->capb, d->nbuf, sizeof *d->buf, &d->nomem);
    if (d->nomem) return;
    d->buf[d->nbuf].avail = -1;
    snprintf(d->buf[d->nbuf++].key, sizeof d->buf->key, "%s", key);
  } else if (jkey_is(&st[0], "accessors")) {
    d->acc = grow(d->acc, &d->capa, d->nacc, sizeof *d->acc, &d->nomem);
    if (!d->nomem) d->acc[d->nacc++].view = -1;
  } else if (jkey_is(&st[0], "bufferViews")) {
    d->view = grow(d->view, &d->capv, d->nview, sizeof *d->view, &d->nomem);
    if (!d->nomem) d->view[d->nview++].buffer = -2; // -2: no buffer stated

  } else if (jkey_is(&st[0], "nodes")) {
    d->node = grow(d->node, &d->capn, d->nnode, sizeof *d->node, &d->nomem);
    if (!d->nomem) snprintf(d->node[d->nnode++].key, sizeof d->node->key, "%s", key);
  }
}

static int comp_bytes(double t) { // compared as doubles: a fuzzed value need not fit an int
  return t == 5120 || t == 5121 ? 1 : t == 5122 || t == 5123 ? 2 : 4;
}

static int type_comps(const char* t) {
  static const struct {
    const char* n;
    int c;
  } k[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}};
  for (size_t i = 0; i < sizeof k / sizeof *k; i++)
    if (!strcmp(t, k[i].n)) return k[i].c;
  return 16;
}

static int json_scan(const sprMeshScan* in, const unsigned char* js, size_t jlen, long long glb_bin, char* err,
                     size_t errsz) {
  JFrame st[SPR_MESH_MAX_DEPTH + 1];
  int depth = 0, rc = 0;
  JDoc d;
  memset(&d, 0, sizeof d);
  const unsigned char *p = js, *end = js + jlen;
  // a tokenizer: containers push and pop frames; an object's key is remembered until its value
  int expect_key = 0;
  while (p < end && !rc && !d.nomem) {
    unsigned char c = *p;
    if (is_space(c) || c == ',' || c == ':') {
      if (c == ',' && depth > 0) {
        st[depth - 1].idx++;
        expect_key = st[depth - 1].isobj;
      }
      p++;
      continue;
    }
    if (c == '{' || c == '[') {
      if (depth == SPR_MESH_MAX_DEPTH) {
        spr__err(err, errsz, "mesh '%s' byte %ld: JSON nested more than %d levels deep (the limit)", in->path,
                 (long)(p - in->buf), SPR_MESH_MAX_DEPTH);
        rc = -1;
        break;
      }
      st[depth].isobj = c == '{';
      st[depth].key = NULL;
      st[depth].keylen = 0;
      st[depth].idx = 0;
      depth++;
      jopen(&d, st, depth - 1);
      expect_key = c == '{';
      p++;
      continue;
    }
    if (c == '}' || c == ']') {
      if (depth > 0) depth--;
      expect_key = 0;
      p++;
      continue;
    }
    if (c == '"') {
      const unsigned char* s = ++p;
      while (p < end && *p != '"') p += *p == '\\' ? 2 : 1;
      size_t n = (size_t)((p < end ? p : end) - s);
      p = p < end ? p + 1 : end;
      if (expect_key && depth > 0) {
        st[depth - 1].key = s;
        st[depth - 1].keylen = n;
        expect_key = 0;
      } else {
        jvalue(&d, st, depth, 1, s, n);
      }
      continue;
    }
    // a number or a literal
    const unsigned char* s = p;
    while (p < end && !is_space(*p) && *p != ',' && *p != '}' && *p != ']' && *p != ':') p++;
    jvalue(&d, st, depth, 0, s, (size_t)(p - s));
    if (p == s) p++; // a stray byte: rapidjson will refuse the file
  }
  if (d.nomem && !rc) {
    spr__err(err, errsz, "out of memory checking mesh '%s'", in->path);
    rc = -1;
  }
  // buffers: what each stated length can really draw on
  uint64_t total = 0;
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", in->path);
  char* sl = strrchr(dir, '/');
  if (sl)
    sl[1] = 0;
  else
    dir[0] = 0;
  for (int i = 0; i < d.nbuf && !rc; i++) {
    JBuf* b = &d.buf[i];
    if (!b->has_uri || !strcmp(b->key, "binary_glTF")) { // glTF 1's KHR_binary_glTF names the body so
      b->avail = glb_bin >= 0 ? glb_bin : 0;
    } else if (b->avail < 0) {
      char full[8192];
      snprintf(full, sizeof full, "%s%s", b->uri[0] == '/' ? "" : dir, b->uri);
      char msg[SPR_ERROR_SIZE];
      long long sz = in->res_size ? in->res_size(in->user, full, msg, sizeof msg) : -2;
      if (sz == -1) {
        spr__err(err, errsz, "mesh '%s': buffer %d: %s", in->path, i, msg);
        rc = -1;
        break;
      }
      b->avail = sz < 0 ? 0 : sz;
    }
    if (!(b->stated >= 0) || b->stated > (double)b->avail) {
      spr__err(err, errsz, "mesh '%s': buffer %d states byteLength %.0f but %s holds %lld bytes", in->path, i,
               b->stated, b->has_uri ? (strncmp(b->uri, "data:", 5) ? b->uri : "its data: URI") : "the binary chunk",
               b->avail);
      rc = -1;
      break;
    }
    total = add_sat(total, (uint64_t)b->stated);
  }
  uint64_t items = 0;
  for (int i = 0; i < d.nacc && !rc; i++) {
    const JAcc* a = &d.acc[i];
    double elem = (double)comp_bytes(a->comp) * type_comps(a->type);
    double need = a->count * elem;
    if (!(a->count >= 0) || !(a->sparse >= 0) || a->sparse > a->count || (a->has_view && need > (double)total)) {
      spr__err(err, errsz, "mesh '%s': accessor %d states count %.0f (%.0f bytes) but its buffers hold %llu bytes",
               in->path, i, a->count, need, (unsigned long long)total);
      rc = -1;
      break;
    }
    items = add_sat(items, a->count < 1e18 ? (uint64_t)a->count : UINT64_MAX);
  }
  if (!rc && over_budget(in, items, "its accessors", err, errsz)) rc = -1;
  // glTF 2's ranges, each within what holds it (assimp 5.2 checks some of them in arithmetic that
  // wraps, and reads past its buffers otherwise): a view within its buffer, an accessor's
  // elements within its view. Compared as doubles: fuzzed values need not fit an integer
  for (int i = 0; i < d.nview && !rc; i++) {
    const JView* v = &d.view[i];
    if (v->buffer == -1) continue; // glTF 1: buffers by name
    const double blen =
        v->buffer >= 0 && v->buffer < d.nbuf && v->buffer == floor(v->buffer) ? d.buf[(int)v->buffer].stated : -1;
    if (!(blen >= 0) || !(v->offset >= 0) || !(v->length >= 0) || v->offset + v->length > blen || !(v->stride >= 0) ||
        v->stride > 252) {
      spr__err(err, errsz,
               "mesh '%s': bufferView %d (buffer %.0f, byteOffset %.0f, byteLength %.0f, byteStride %.0f) does not lie "
               "within a buffer of the file (%d buffers%s)",
               in->path, i, v->buffer, v->offset, v->length, v->stride, d.nbuf,
               blen >= 0 ? ", that one holds fewer bytes" : "");
      rc = -1;
    }
  }
  for (int i = 0; i < d.nacc && !rc; i++) {
    const JAcc* a = &d.acc[i];
    if (!a->has_view || a->view == -1) continue; // no view (zeros, or sparse only), or glTF 1
    if (!(a->view >= 0) || a->view >= d.nview || a->view != floor(a->view) || d.view[(int)a->view].buffer == -1) {
      spr__err(err, errsz, "mesh '%s': accessor %d names bufferView %.0f, but the file has %d", in->path, i, a->view,
               d.nview);
      rc = -1;
      break;
    }
    const JView* v = &d.view[(int)a->view];
    const double elem = (double)comp_bytes(a->comp) * type_comps(a->type);
    const double stride = v->stride > 0 ? v->stride : elem;
    const double span = a->count > 0 ? (a->count - 1) * stride + elem : 0;
    if (!(a->offset >= 0) || a->offset + span > v->length) {
      spr__err(err, errsz,
               "mesh '%s': accessor %d (byteOffset %.0f, count %.0f of %.0f bytes, stride %.0f) reaches past its "
               "bufferView %d of %.0f bytes",
               in->path, i, a->offset, a->count, elem, stride, (int)a->view, v->length);
      rc = -1;
    }
  }
  if (!rc && !d.nomem) {
    Graph g;
    memset(&g, 0, sizeof g);
    g.n = d.nnode;
    // glTF 1 names nodes: look the children up among the names (sorted would be faster; the node
    // count is bounded by the file and the product below)
    if ((uint64_t)d.nchild * (uint64_t)(d.nnode ? d.nnode : 1) > 100000000u && d.nchild && d.child[0].num < 0) {
      spr__err(err, errsz, "mesh '%s': %d named children among %d nodes, too many to resolve", in->path, d.nchild,
               d.nnode);
      rc = -1;
    }
    for (int i = 0; i < d.nchild && !rc; i++) {
      const JChild* c = &d.child[i];
      int to = -1;
      if (c->num >= 0 && c->num < d.nnode)
        to = (int)c->num;
      else if (c->num < 0)
        for (int j = 0; j < d.nnode; j++)
          if (!strcmp(d.node[j].key, c->key)) {
            to = j;
            break;
          }
      if (to >= 0) graph_edge(&g, c->node, to);
    }
    if (!rc) rc = graph_check(in, &g, "nodes' children", err, errsz);
    free(g.e);
  }
  free(d.buf);
  free(d.view);
  free(d.acc);
  free(d.node);
  free(d.child);
  return rc;
}

static uint32_t le32(const unsigned char* p) {
  return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static int glb_scan(const sprMeshScan* in, char* err, size_t errsz) {
  const unsigned char* b = in->buf;
  size_t len = in->len;
  uint32_t ver = len >= 12 ? le32(b + 4) : 0;
  if (ver == 1 && len >= 20) { // glTF 1 + KHR_binary_glTF: the JSON length at 12, the body after it
    uint64_t jl = le32(b + 12);
    if (jl > len - 20) {
      spr__err(err, errsz, "mesh '%s': binary glTF content length %llu exceeds the file's %zu bytes", in->path,
               (unsigned long long)jl, len);
      return -1;
    }
    return json_scan(in, b + 20, (size_t)jl, (long long)(len - 20 - jl), err, errsz);
  }
  if (len < 20) return 0; // assimp refuses it
  uint64_t jl = le32(b + 12);
  if (jl > len - 20) {
    spr__err(err, errsz, "mesh '%s': GLB JSON chunk length %llu exceeds the file's %zu bytes", in->path,
             (unsigned long long)jl, len);
    return -1;
  }
  size_t at = 20 + (size_t)((jl + 3) & ~(uint64_t)3);
  long long bin = -1;
  if (at + 8 <= len) {
    uint64_t bl = le32(b + at);
    if (bl > len - at - 8) {
      spr__err(err, errsz, "mesh '%s': GLB binary chunk length %llu exceeds the file's %zu bytes", in->path,
               (unsigned long long)bl, len);
      return -1;
    }
    bin = (long long)bl;
  }
  return json_scan(in, b + 20, (size_t)jl, bin, err, errsz);
}

// ---------------------------------------------------------------- PLY, OFF, STL

static int ply_prop_size(const unsigned char* t, size_t n) {
  static const struct {
    const char* n;
    int s;
  } k[] = {{"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
           {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
           {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (size_t i = 0; i < sizeof k / sizeof *k; i++)
    if (strlen(k[i].n) == n && !memcmp(k[i].n, t, n)) return k[i].s;
  return 0;
}

static int all_digits(const unsigned char* w, size_t n) {
  if (!n) return 0;
  for (size_t i = 0; i < n; i++)
    if (w[i] < '0' || w[i] > '9') return 0;
  return 1;
}

// next whitespace-separated word of the line [p, e)
static const unsigned char* word(const unsigned char** p, const unsigned char* e, size_t* n) {
  while (*p < e && is_space(**p)) (*p)++;
  const unsigned char* w = *p;
  while (*p < e && !is_space(**p)) (*p)++;
  *n = (size_t)(*p - w);
  return w;
}

static int ply_scan(const sprMeshScan* in, char* err, size_t errsz) {
  const unsigned char *p = in->buf, *end = in->buf + in->len;
  int binary = 0, ln = 0;
  // elements: name, count, minimum bytes each
  struct {
    const unsigned char* name;
    size_t nlen;
    uint64_t count, minb;
    int line;
  } el[64];
  int nel = 0;
  size_t body = 0;
  while (p < end) {
    const unsigned char* e = memchr(p, '\n', (size_t)(end - p));
    if (!e) e = end;
    ln++;
    const unsigned char* q = p;
    size_t n;
    const unsigned char* w = word(&q, e, &n);
    if (n == 10 && !memcmp(w, "end_header", 10)) {
      body = (size_t)((e < end ? e + 1 : end) - in->buf);
      break;
    }
    // every header line is one of the keywords, with well-formed fields: assimp 5.2.5 reads a
    // malformed one its own way (a garbled element line made it allocate 45 GB), so what the
    // counts below check must be what assimp will read
    int bad = 0;
    if (ln == 1 || n == 0 || (n == 7 && !memcmp(w, "comment", 7)) || (n == 8 && !memcmp(w, "obj_info", 8))) {
      // the magic (checked by the caller), a blank line, free text
    } else if (n == 6 && !memcmp(w, "format", 6)) {
      w = word(&q, e, &n);
      binary = n > 6 && !memcmp(w, "binary", 6);
    } else if (n == 7 && !memcmp(w, "element", 7)) {
      if (nel == (int)(sizeof el / sizeof *el)) {
        spr__err(err, errsz, "mesh '%s' line %d: more than %d PLY elements", in->path, ln, nel);
        return -1;
      }
      el[nel].name = word(&q, e, &el[nel].nlen);
      size_t cn;
      const unsigned char* c = word(&q, e, &cn);
      bad = !el[nel].nlen || !all_digits(c, cn) || (word(&q, e, &n), n != 0);
      el[nel].count = read_u64(c, c + cn, NULL);
      el[nel].minb = 0;
      el[nel].line = ln;
      nel++;
    } else if (n == 8 && !memcmp(w, "property", 8) && nel) {
      w = word(&q, e, &n);
      int size = ply_prop_size(w, n);
      if (n == 4 && !memcmp(w, "list", 4)) { // list COUNT_TYPE ITEM_TYPE NAME: an empty list is its count
        w = word(&q, e, &n);
        size = ply_prop_size(w, n);
        const unsigned char* t = word(&q, e, &n);
        bad = !ply_prop_size(t, n);
      }
      bad = bad || !size || (word(&q, e, &n), n == 0);
      el[nel - 1].minb += binary ? (uint64_t)size : 2; // ascii: a digit and a separator
    } else {
      bad = 1;
    }
    if (bad) {
      size_t ll = (size_t)(e - p);
      spr__err(err, errsz,
               "mesh '%s' line %d: PLY header line '%.*s' is not 'format', 'comment', 'obj_info', 'element NAME "
               "COUNT', 'property TYPE NAME', 'property list TYPE TYPE NAME' or 'end_header'",
               in->path, ln, (int)(ll > 60 ? 60 : ll), (const char*)p);
      return -1;
    }
    p = e < end ? e + 1 : end;
  }
  if (!body) { // assimp 5.2.5 loops forever looking for it (found by fuzz_mesh)
    spr__err(err, errsz, "mesh '%s': PLY header has no end_header line", in->path);
    return -1;
  }
  uint64_t room = in->len - body, need = 0, items = 0;
  for (int i = 0; i < nel; i++) {
    uint64_t b = mul_sat(el[i].count, el[i].minb ? el[i].minb : 1);
    need = add_sat(need, b);
    items = add_sat(items, el[i].count);
    if (need > room) {
      spr__err(err, errsz,
               "mesh '%s' line %d: element %.*s claims %llu items (at least %llu bytes) but the file holds %llu bytes "
               "after its header",
               in->path, el[i].line, (int)el[i].nlen, (const char*)el[i].name, (unsigned long long)el[i].count,
               (unsigned long long)b, (unsigned long long)room);
      return -1;
    }
  }
  return over_budget(in, items, "its PLY elements", err, errsz) ? -1 : 0;
}

static int off_scan(const sprMeshScan* in, char* err, size_t errsz) {
  const unsigned char *p = in->buf, *end = in->buf + in->len;
  uint64_t num[2];
  int got = 0, hdr = 0, dimfirst = 0;
  while (p < end && got < 2) {
    if (*p == '#') { // a comment to the line's end
      const unsigned char* e = memchr(p, '\n', (size_t)(end - p));
      p = e ? e + 1 : end;
      continue;
    }
    size_t n;
    const unsigned char* w = word(&p, end, &n);
    if (!n) break;
    if (!hdr && got == 0 && n >= 3 && !memcmp(w + n - 3, "OFF", 3)) {
      hdr = 1;
      dimfirst = memchr(w, 'n', n - 3) != NULL; // nOFF: the dimension comes first
      continue;
    }
    hdr = 1;
    if (w[0] < '0' || w[0] > '9') return 0; // not OFF: assimp decides
    if (dimfirst) {
      dimfirst = 0;
      continue;
    }
    num[got++] = read_u64(w, w + n, NULL);
  }
  if (got < 2) return 0;
  // a vertex is at least one number and a separator, a face its index count and a separator
  uint64_t need = add_sat(mul_sat(num[0], 2), mul_sat(num[1], 2));
  if (need > in->len) {
    spr__err(err, errsz, "mesh '%s': OFF header claims %llu vertices and %llu faces, more than its %zu bytes can hold",
             in->path, (unsigned long long)num[0], (unsigned long long)num[1], in->len);
    return -1;
  }
  return over_budget(in, add_sat(num[0], num[1]), "its OFF vertices and faces", err, errsz) ? -1 : 0;
}

static int stl_scan(const sprMeshScan* in, int is_stl, char* err, size_t errsz) {
  if (in->len < 84) return 0;
  uint64_t n = le32(in->buf + 80);
  // assimp takes the file as binary when the 32-bit size it computes matches (it may wrap)
  int binary = (uint32_t)(n * 50 + 84) == (uint32_t)in->len;
  const unsigned char* p = in->buf;
  while (p < in->buf + in->len && is_space(*p)) p++;
  if (!binary && (!is_stl || ((size_t)(in->buf + in->len - p) >= 5 && !memcmp(p, "solid", 5))))
    return 0; // ASCII (no count), or another format
  if (84 + 50 * n > in->len) {
    spr__err(err, errsz, "mesh '%s': binary STL header claims %llu triangles (%llu bytes) but the file has %zu bytes",
             in->path, (unsigned long long)n, (unsigned long long)(84 + 50 * n), in->len);
    return -1;
  }
  return 0;
}

static int ext_is(const char* path, const char* ext) {
  size_t n = strlen(path), e = strlen(ext);
  if (n < e) return 0;
  for (size_t i = 0; i < e; i++) {
    char c = path[n - e + i];
    if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
    if (c != ext[i]) return 0;
  }
  return 1;
}

int spr__mesh_scan(const sprMeshScan* in, char* err, size_t errsz) {
  const unsigned char* p = in->buf;
  size_t len = in->len;
  if (len >= 3 && p[0] == 0xEF && p[1] == 0xBB && p[2] == 0xBF) p += 3; // UTF-8 byte order mark
  while (p < in->buf + len && is_space(*p)) p++;
  size_t rest = (size_t)(in->buf + len - p);
  // by content and by name: assimp chooses its importer by the extension and falls back to the
  // content, so every format a file could be read as is checked (a ".ply" holding "<COLLADA"
  // gets both the PLY and the XML checks)
  if (len >= 12 && !memcmp(in->buf, "glTF", 4)) return glb_scan(in, err, errsz);
  // PLY by its extension or its magic in any case: assimp reads a ".ply" (or a "Ply" file) as PLY,
  // and loops for ever on one without end_header
  const int ply = ext_is(in->path, ".ply") || (len >= 3 && !strncasecmp((const char*)in->buf, "ply", 3));
  if (ply && ply_scan(in, err, errsz)) return -1;
  // COLLADA also behind bytes that are not XML (assimp reads a .dae past them)
  const int xml = (rest && *p == '<') || ext_is(in->path, ".dae") ||
                  (len && memmem(in->buf, len < 4096 ? len : 4096, "<COLLADA", 8));
  if (xml && xml_scan(in, err, errsz)) return -1;
  const int json = (rest && (*p == '{' || *p == '[')) || ext_is(in->path, ".gltf");
  if (json && json_scan(in, p, rest, -1, err, errsz)) return -1;
  const int named = ply || xml || json;
  if (ext_is(in->path, ".off") || (!named && rest >= 3 && memmem(p, rest < 8 ? rest : 8, "OFF", 3)))
    return off_scan(in, err, errsz);
  if (named && !ext_is(in->path, ".stl")) return 0;
  return stl_scan(in, ext_is(in->path, ".stl"), err, errsz);
}
