/* YAML documents: a small immutable tree built from libfyaml's event stream.
 *
 * Why events and not libfyaml's own document tree: its public API (0.7) gives no
 * position for mappings and sequences, and every diagnostic here needs one. Building
 * from events gives each node the start mark of its event. Anchors are registered when
 * their node is complete, so an alias can never point into an unfinished node and the
 * tree stays acyclic. */
#include <errno.h>
#include <libfyaml.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/base.h>

#include "base/yaml_internal.h"

struct ms_yaml_doc {
  char *name;
  char *source; /* the bytes parsed (libfyaml reads them in place) */
  struct ms_yaml_node *root;
  struct ms_yaml_node **nodes; /* every node, for freeing (aliases share nodes) */
  size_t n_nodes, cap_nodes;
};

typedef struct anchor {
  char *name;
  struct ms_yaml_node *node;
} anchor;

typedef struct frame {
  struct ms_yaml_node *node;
  char *anchor; /* registered when the collection ends */
} frame;

typedef struct builder {
  ms_yaml_doc *doc;
  yaml_report *rep;
  frame stack[MS_YAML_MAX_DEPTH];
  int depth;
  anchor *anchors;
  size_t n_anchors, cap_anchors;
  size_t *slots;           /* hash index of anchors: 1 + index into anchors, 0 = empty */
  size_t n_slots;          /* a power of two, at least twice n_anchors */
  int last_line, last_col; /* 1-based end of the last positioned event */
  bool failed;
  bool nomem;
  ms_status fail; /* status of the first error when failed */
  size_t source_len;
} builder;

static void *grow(void *p, size_t *cap, size_t need, size_t elem) {
  if (need <= *cap) return p;
  size_t c = *cap ? *cap * 2 : 8;
  while (c < need) c *= 2;
  void *q = realloc(p, c * elem);
  if (q) *cap = c;
  return q;
}

static char *token_copy(struct fy_token *t, size_t *lenp) {
  size_t len = 0;
  const char *s = t ? fy_token_get_text(t, &len) : NULL;
  if (!s) len = 0;
  char *c = malloc(len + 1);
  if (!c) return NULL;
  if (len) memcpy(c, s, len);
  c[len] = '\0';
  if (lenp) *lenp = len;
  return c;
}

static struct ms_yaml_node *node_new(builder *b, ms_yaml_type type, struct fy_event *ev) {
  ms_yaml_doc *doc = b->doc;
  if (doc->n_nodes >= MS_YAML_MAX_NODES) {
    yaml_report_at(b->rep, MS_ERR_LIMIT, b->last_line, b->last_col,
                   "more than %d nodes in one document", MS_YAML_MAX_NODES);
    b->fail = MS_ERR_LIMIT;
    b->failed = true;
    return NULL;
  }
  struct ms_yaml_node **nodes =
      grow(doc->nodes, &doc->cap_nodes, doc->n_nodes + 1, sizeof *doc->nodes);
  struct ms_yaml_node *n = nodes ? calloc(1, sizeof *n) : NULL;
  if (!n) {
    if (nodes) doc->nodes = nodes;
    b->nomem = b->failed = true;
    return NULL;
  }
  doc->nodes = nodes;
  doc->nodes[doc->n_nodes++] = n;
  n->type = type;
  const struct fy_mark *m = fy_event_start_mark(ev);
  if (m && m->line >= 0) {
    n->line = m->line + 1;
    n->col = m->column + 1;
  } else { /* an empty scalar has no token: place it after what came before */
    n->line = b->last_line;
    n->col = b->last_col;
  }
  return n;
}

static bool node_append(builder *b, struct ms_yaml_node *parent, struct ms_yaml_node *child) {
  size_t raw =
      parent->type == MS_YAML_MAPPING ? parent->count * 2 + (parent->len & 1) : parent->count;
  struct ms_yaml_node **items = grow(parent->items, &parent->cap, raw + 1, sizeof *items);
  if (!items) {
    b->nomem = b->failed = true;
    return false;
  }
  parent->items = items;
  items[raw++] = child;
  /* For mappings, len holds the parity of the raw item count (a key waiting). */
  if (parent->type == MS_YAML_MAPPING) {
    parent->count = raw / 2;
    parent->len = raw & 1;
  } else {
    parent->count = raw;
  }
  return true;
}

/* Places a finished node (scalar, alias target or just-started collection). */
static void attach(builder *b, struct ms_yaml_node *n) {
  if (b->depth == 0) {
    if (!b->doc->root) b->doc->root = n;
    return;
  }
  node_append(b, b->stack[b->depth - 1].node, n);
}

static size_t anchor_hash(const char *name) {
  return (size_t)ms_hash_bytes(MS_HASH_INIT, name, strlen(name));
}

/* Slot of name in the hash index: its slot, or the empty slot where it would go. */
static size_t anchor_slot(const builder *b, const char *name) {
  size_t mask = b->n_slots - 1, i = anchor_hash(name) & mask;
  while (b->slots[i] && strcmp(b->anchors[b->slots[i] - 1].name, name)) i = (i + 1) & mask;
  return i;
}

/* Registers an anchor (taking ownership of name); a later definition of the same name
 * replaces the earlier one, as YAML says. Hashed, so hostile files with many anchors
 * and aliases stay linear. */
static void anchor_register(builder *b, char *name, struct ms_yaml_node *n) {
  anchor *a = grow(b->anchors, &b->cap_anchors, b->n_anchors + 1, sizeof *a);
  if (!a) {
    free(name);
    b->nomem = b->failed = true;
    return;
  }
  b->anchors = a;
  a[b->n_anchors].name = name;
  a[b->n_anchors].node = n;
  b->n_anchors++;
  if (2 * b->n_anchors > b->n_slots) { /* rebuild the index, twice as large */
    size_t ns = b->n_slots ? b->n_slots * 2 : 16;
    size_t *slots = calloc(ns, sizeof *slots);
    if (!slots) {
      b->nomem = b->failed = true;
      return;
    }
    free(b->slots);
    b->slots = slots;
    b->n_slots = ns;
    for (size_t i = 0; i < b->n_anchors; i++)
      b->slots[anchor_slot(b, b->anchors[i].name)] = i + 1;
    return;
  }
  b->slots[anchor_slot(b, name)] = b->n_anchors;
}

static struct ms_yaml_node *anchor_find(const builder *b, const char *name) {
  if (!b->n_slots) return NULL;
  size_t i = b->slots[anchor_slot(b, name)];
  return i ? b->anchors[i - 1].node : NULL;
}

static void anchor_add(builder *b, struct fy_token *tok, struct ms_yaml_node *n) {
  if (!tok) return;
  char *name = token_copy(tok, NULL);
  if (!name) {
    b->nomem = b->failed = true;
    return;
  }
  anchor_register(b, name, n);
}

static bool is_blank(char c) { return c == ' ' || c == '\t'; }

/* Appends a[0..n) to out with '' turned into '. */
static size_t sq_unescape(char *out, size_t k, const char *a, size_t n) {
  for (size_t i = 0; i < n; i++) {
    out[k++] = a[i];
    if (a[i] == '\'' && i + 1 < n && a[i + 1] == '\'') i++;
  }
  return k;
}

/* The value of a single-quoted scalar from its raw content (between the quotes): ''
 * is a quote, and line breaks fold as in YAML 1.2 section 7.3.2 (one break between text
 * becomes a space, each further empty line a newline; spaces around breaks go).
 * Why not fy_token_get_text: libfyaml 0.7.12 leaks 1 KiB in it for single-quoted
 * scalars with five or more '' escapes (found by fuzz_config). */
static char *sq_text(const char *raw, size_t n, size_t *lenp) {
  char *out = malloc(n + 1);
  if (!out) return NULL;
  size_t k = 0, pos = 0;
  bool first = true;
  int breaks = 0;
  while (pos <= n) {
    size_t e = pos;
    while (e < n && raw[e] != '\n' && raw[e] != '\r') e++;
    bool last = e >= n;
    size_t a = pos, z = e;
    if (!first)
      while (a < z && is_blank(raw[a])) a++;
    if (!last)
      while (z > a && is_blank(raw[z - 1])) z--;
    if (first) {
      k = sq_unescape(out, k, raw + a, z - a);
    } else if (a == z && !last) {
      breaks++;
    } else {
      if (breaks)
        while (breaks-- > 0) out[k++] = '\n';
      else
        out[k++] = ' ';
      breaks = 0;
      k = sq_unescape(out, k, raw + a, z - a);
    }
    first = false;
    if (last) break;
    pos = e + (raw[e] == '\r' && e + 1 < n && raw[e + 1] == '\n' ? 2 : 1);
  }
  out[k] = '\0';
  *lenp = k;
  return out;
}

static void on_scalar(builder *b, struct fy_event *ev) {
  struct fy_token *v = ev->scalar.value;
  bool quoted = v && fy_token_scalar_style(v) != FYSS_PLAIN;
  size_t len = 0;
  char *text = NULL;
  const struct fy_mark *m0 = v ? fy_token_start_mark(v) : NULL;
  const struct fy_mark *m1 = v ? fy_token_end_mark(v) : NULL;
  if (v && fy_token_scalar_style(v) == FYSS_SINGLE_QUOTED && m0 && m1 &&
      m0->input_pos <= m1->input_pos && m1->input_pos <= b->source_len)
    text = sq_text(b->doc->source + m0->input_pos, m1->input_pos - m0->input_pos, &len);
  else
    text = token_copy(v, &len);
  if (!text) {
    b->nomem = b->failed = true;
    return;
  }
  ms_yaml_type type = MS_YAML_SCALAR;
  if (!quoted && (!strcmp(text, "") || !strcmp(text, "~") || !strcmp(text, "null") ||
                  !strcmp(text, "Null") || !strcmp(text, "NULL")))
    type = MS_YAML_NULL;
  struct ms_yaml_node *n = node_new(b, type, ev);
  if (!n) {
    free(text);
    return;
  }
  n->text = text;
  n->len = len;
  n->quoted = quoted;
  /* libfyaml marks a quoted scalar after its quote; point at the quote. */
  enum fy_scalar_style style = fy_token_scalar_style(v);
  if ((style == FYSS_SINGLE_QUOTED || style == FYSS_DOUBLE_QUOTED) && n->col > 1) n->col--;
  attach(b, n);
  anchor_add(b, ev->scalar.anchor, n);
}

static void on_alias(builder *b, struct fy_event *ev) {
  size_t len = 0;
  char *name = token_copy(ev->alias.anchor, &len);
  if (!name) {
    b->nomem = b->failed = true;
    return;
  }
  struct ms_yaml_node *target = anchor_find(b, name);
  if (!target) {
    const struct fy_mark *m = fy_event_start_mark(ev);
    /* The mark is after the '*'; point at it. */
    yaml_report_at(b->rep, MS_ERR_PARSE, m ? m->line + 1 : b->last_line,
                   m ? (m->column > 0 ? m->column : 1) : b->last_col, "unknown anchor '%.40s'",
                   name);
    b->failed = true;
  } else {
    attach(b, target);
  }
  free(name);
}

static void on_start(builder *b, struct fy_event *ev, ms_yaml_type type,
                     struct fy_token *anchor_tok) {
  if (b->depth >= MS_YAML_MAX_DEPTH) {
    const struct fy_mark *m = fy_event_start_mark(ev);
    yaml_report_at(b->rep, MS_ERR_LIMIT, m ? m->line + 1 : b->last_line,
                   m ? m->column + 1 : b->last_col, "nesting deeper than %d levels",
                   MS_YAML_MAX_DEPTH);
    b->fail = MS_ERR_LIMIT;
    b->failed = true;
    return;
  }
  struct ms_yaml_node *n = node_new(b, type, ev);
  if (!n) return;
  attach(b, n);
  if (b->failed) return;
  char *a = NULL;
  if (anchor_tok && !(a = token_copy(anchor_tok, NULL))) {
    b->nomem = b->failed = true;
    return;
  }
  b->stack[b->depth].node = n;
  b->stack[b->depth].anchor = a;
  b->depth++;
}

static void on_end(builder *b) {
  if (b->depth == 0) return;
  frame *f = &b->stack[--b->depth];
  if (f->node->type == MS_YAML_MAPPING) f->node->len = 0;
  if (f->anchor) {
    char *name = f->anchor;
    f->anchor = NULL;
    anchor_register(b, name, f->node);
  }
}

static void diag_sink(struct fy_diag *diag, void *user, const char *buf, size_t len) {
  (void)diag;
  (void)user;
  (void)buf;
  (void)len; /* libfyaml must not print; errors are collected instead */
}

/* Checks that the input is UTF-8 made of YAML's printable characters (YAML 1.2 section
 * 5.1: tab, LF, CR, U+0020-U+007E, U+0085, U+00A0-U+D7FF, U+E000-U+FFFD,
 * U+10000-U+10FFFF), reporting the first offence with its position.
 * Why before libfyaml: 0.7.12 accepts invalid UTF-8 in scalars and loops forever on
 * some in directives ("%\xff", found by fuzz_config). */
static bool check_text(const char *src, size_t n, yaml_report *rep) {
  const unsigned char *s = (const unsigned char *)src;
  int line = 1, col = 1;
  size_t i = 0;
  while (i < n) {
    unsigned c = s[i];
    size_t k = 1;
    unsigned long cp = c;
    if (c >= 0x80) {
      if (c >= 0xc2 && c <= 0xdf)
        k = 2, cp = c & 0x1f;
      else if (c >= 0xe0 && c <= 0xef)
        k = 3, cp = c & 0x0f;
      else if (c >= 0xf0 && c <= 0xf4)
        k = 4, cp = c & 0x07;
      else
        k = 0;
      for (size_t j = 1; k && j < k; j++) {
        if (i + j >= n || (s[i + j] & 0xc0) != 0x80) {
          k = 0;
          break;
        }
        cp = (cp << 6) | (s[i + j] & 0x3f);
      }
      /* Overlong forms, surrogates and code points past U+10FFFF. */
      if (k && ((k == 3 && cp < 0x800) || (k == 4 && (cp < 0x10000 || cp > 0x10ffff)) ||
                (cp >= 0xd800 && cp <= 0xdfff)))
        k = 0;
      if (!k) {
        yaml_report_at(rep, MS_ERR_PARSE, line, col, "invalid UTF-8 byte 0x%02x", c);
        return false;
      }
    }
    bool printable = cp == 0x9 || cp == 0xa || cp == 0xd || (cp >= 0x20 && cp <= 0x7e) ||
                     cp == 0x85 || (cp >= 0xa0 && cp <= 0xd7ff) ||
                     (cp >= 0xe000 && cp <= 0xfffd) || cp >= 0x10000;
    if (!printable) {
      yaml_report_at(rep, MS_ERR_PARSE, line, col, "invalid character U+%04lX", cp);
      return false;
    }
    if (cp == 0xa || (cp == 0xd && !(i + 1 < n && s[i + 1] == 0xa))) {
      line++;
      col = 1;
    } else if (cp != 0xd) {
      col++;
    }
    i += k;
  }
  return true;
}

/* Parses doc->source into doc->root. */
static ms_status doc_parse(ms_yaml_doc *doc, size_t len, yaml_report *rep) {
  if (!check_text(doc->source, len, rep)) return MS_ERR_PARSE;
  struct fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  dcfg.fp = NULL;
  dcfg.output_fn = diag_sink;
  dcfg.user = NULL;
  dcfg.level = FYET_ERROR;
  dcfg.colorize = false;
  struct fy_diag *diag = fy_diag_create(&dcfg);
  if (!diag) {
    yaml_report_at(rep, MS_ERR_NOMEM, 0, 0, "out of memory");
    return MS_ERR_NOMEM;
  }
  fy_diag_set_collect_errors(diag, true);
  struct fy_parse_cfg pcfg;
  memset(&pcfg, 0, sizeof pcfg);
  pcfg.flags = FYPCF_QUIET | FYPCF_JSON_NONE;
  pcfg.diag = diag;
  struct fy_parser *fyp = fy_parser_create(&pcfg);
  if (!fyp || fy_parser_set_string(fyp, doc->source, len) != 0) {
    fy_parser_destroy(fyp);
    fy_diag_destroy(diag);
    yaml_report_at(rep, MS_ERR_NOMEM, 0, 0, "out of memory");
    return MS_ERR_NOMEM;
  }

  builder *b = calloc(1, sizeof *b);
  if (!b) {
    fy_parser_destroy(fyp);
    fy_diag_destroy(diag);
    yaml_report_at(rep, MS_ERR_NOMEM, 0, 0, "out of memory");
    return MS_ERR_NOMEM;
  }
  b->doc = doc;
  b->source_len = len;
  b->rep = rep;
  b->last_line = b->last_col = 1;
  int n_docs = 0;
  struct fy_event *ev;
  /* After a failure the stream is still drained: destroying a libfyaml parser in the
   * middle of a stream can leak its buffers. */
  while ((ev = fy_parser_parse(fyp))) {
    if (b->failed) {
      fy_parser_event_free(fyp, ev);
      continue;
    }
    switch (ev->type) {
      case FYET_DOCUMENT_START:
        if (++n_docs > 1) {
          const struct fy_mark *m = fy_event_start_mark(ev);
          yaml_report_at(rep, MS_ERR_PARSE, m && m->line >= 0 ? m->line + 1 : b->last_line,
                         m && m->line >= 0 ? m->column + 1 : b->last_col,
                         "a configuration file holds one YAML document, found a second");
          b->failed = true;
        }
        break;
      case FYET_SCALAR:
        on_scalar(b, ev);
        break;
      case FYET_ALIAS:
        on_alias(b, ev);
        break;
      case FYET_SEQUENCE_START:
        on_start(b, ev, MS_YAML_SEQUENCE, ev->sequence_start.anchor);
        break;
      case FYET_MAPPING_START:
        on_start(b, ev, MS_YAML_MAPPING, ev->mapping_start.anchor);
        break;
      case FYET_SEQUENCE_END:
      case FYET_MAPPING_END:
        on_end(b);
        break;
      default:
        break;
    }
    const struct fy_mark *e = fy_event_end_mark(ev);
    if (e && e->line >= 0) {
      b->last_line = e->line + 1;
      b->last_col = e->column + 1;
    }
    fy_parser_event_free(fyp, ev);
  }

  ms_status st = MS_OK;
  if (b->nomem) {
    yaml_report_at(rep, MS_ERR_NOMEM, 0, 0, "out of memory");
    st = MS_ERR_NOMEM;
  } else if (b->failed) {
    st = b->fail != MS_OK ? b->fail : MS_ERR_PARSE;
  } else if (fy_parser_get_stream_error(fyp)) {
    int found = 0;
    void *it = NULL;
    struct fy_diag_error *de;
    while ((de = fy_diag_errors_iterate(diag, &it))) {
      if (de->type < FYET_ERROR) continue;
      yaml_report_at(rep, MS_ERR_PARSE, de->line > 0 ? de->line : 1,
                     de->column > 0 ? de->column : 1, "%s", de->msg ? de->msg : "syntax error");
      found++;
    }
    if (!found) yaml_report_at(rep, MS_ERR_PARSE, b->last_line, b->last_col, "syntax error");
    st = MS_ERR_PARSE;
  }
  for (int i = 0; i < b->depth; i++) free(b->stack[i].anchor);
  for (size_t i = 0; i < b->n_anchors; i++) free(b->anchors[i].name);
  free(b->anchors);
  free(b->slots);
  free(b);
  fy_parser_destroy(fyp);
  fy_diag_destroy(diag);
  if (st == MS_OK && !doc->root) { /* an empty file: a null root */
    struct ms_yaml_node **nodes =
        grow(doc->nodes, &doc->cap_nodes, doc->n_nodes + 1, sizeof *doc->nodes);
    struct ms_yaml_node *n = nodes ? calloc(1, sizeof *n) : NULL;
    char *t = n ? calloc(1, 1) : NULL;
    if (nodes) doc->nodes = nodes;
    if (!t) {
      free(n);
      yaml_report_at(rep, MS_ERR_NOMEM, 0, 0, "out of memory");
      return MS_ERR_NOMEM;
    }
    n->type = MS_YAML_NULL;
    n->line = n->col = 1;
    n->text = t;
    doc->nodes[doc->n_nodes++] = n;
    doc->root = n;
  }
  return st;
}

void ms_yaml_doc_close(ms_yaml_doc *doc) {
  if (!doc) return;
  for (size_t i = 0; i < doc->n_nodes; i++) {
    free(doc->nodes[i]->text);
    free(doc->nodes[i]->items);
    free(doc->nodes[i]);
  }
  free(doc->nodes);
  free(doc->source);
  free(doc->name);
  free(doc);
}

ms_status ms_yaml_doc_open_buffer(ms_yaml_doc **out, const char *name, const char *buf,
                                  size_t len, ms_diags *diags, ms_error *err) {
  yaml_report rep = {diags, err, name ? name : "<input>", 0};
  if (!out || (!buf && len)) {
    yaml_report_at(&rep, MS_ERR_ARG, 0, 0, "invalid argument");
    return MS_ERR_ARG;
  }
  *out = NULL;
  if (len > MS_YAML_MAX_FILE_SIZE) {
    yaml_report_at(&rep, MS_ERR_LIMIT, 0, 0, "larger than %u bytes", MS_YAML_MAX_FILE_SIZE);
    return MS_ERR_LIMIT;
  }
  ms_yaml_doc *doc = calloc(1, sizeof *doc);
  size_t nlen = strlen(rep.file);
  if (doc) doc->name = malloc(nlen + 1);
  if (doc && doc->name) doc->source = malloc(len + 1);
  if (!doc || !doc->name || !doc->source) {
    ms_yaml_doc_close(doc);
    yaml_report_at(&rep, MS_ERR_NOMEM, 0, 0, "out of memory");
    return MS_ERR_NOMEM;
  }
  memcpy(doc->name, rep.file, nlen + 1);
  if (len) memcpy(doc->source, buf, len);
  doc->source[len] = '\0';
  rep.file = doc->name;
  ms_status st = doc_parse(doc, len, &rep);
  if (st != MS_OK) {
    ms_yaml_doc_close(doc);
    return st;
  }
  *out = doc;
  return MS_OK;
}

ms_status ms_yaml_doc_open_file(ms_yaml_doc **out, const char *path, ms_diags *diags,
                                ms_error *err) {
  yaml_report rep = {diags, err, path ? path : "<input>", 0};
  if (!out || !path) {
    yaml_report_at(&rep, MS_ERR_ARG, 0, 0, "invalid argument");
    return MS_ERR_ARG;
  }
  *out = NULL;
  FILE *f = NULL;
  ms_error oerr;
  ms_status ost = ms_file_open_regular(path, MS_YAML_MAX_FILE_SIZE, "a YAML file", &f, &oerr);
  if (ost != MS_OK) {
    /* The message starts with the path; the diagnostic adds it again. */
    size_t lp = strlen(path);
    const char *tail = oerr.message;
    if (!strncmp(tail, path, lp) && tail[lp] == ':' && tail[lp + 1] == ' ') tail += lp + 2;
    yaml_report_at(&rep, ost == MS_ERR_NOTFOUND ? MS_ERR_IO : ost, 0, 0, "%s", tail);
    return ost == MS_ERR_NOTFOUND ? MS_ERR_IO : ost;
  }
  size_t cap = 4096, len = 0;
  char *buf = malloc(cap);
  ms_status st = buf ? MS_OK : MS_ERR_NOMEM;
  while (st == MS_OK) {
    if (len == cap) {
      if (cap > MS_YAML_MAX_FILE_SIZE) {
        st = MS_ERR_LIMIT;
        break;
      }
      char *nb = realloc(buf, cap * 2);
      if (!nb) {
        st = MS_ERR_NOMEM;
        break;
      }
      buf = nb;
      cap *= 2;
    }
    size_t k = fread(buf + len, 1, cap - len, f);
    len += k;
    if (k == 0) {
      if (ferror(f)) st = MS_ERR_IO;
      break;
    }
  }
  if (st == MS_OK && len > MS_YAML_MAX_FILE_SIZE) st = MS_ERR_LIMIT;
  int saved = errno;
  fclose(f);
  if (st != MS_OK) {
    free(buf);
    if (st == MS_ERR_IO)
      yaml_report_at(&rep, st, 0, 0, "cannot read: %s", strerror(saved));
    else if (st == MS_ERR_LIMIT)
      yaml_report_at(&rep, st, 0, 0, "larger than %u bytes", MS_YAML_MAX_FILE_SIZE);
    else
      yaml_report_at(&rep, st, 0, 0, "out of memory");
    return st;
  }
  st = ms_yaml_doc_open_buffer(out, path, buf, len, diags, err);
  free(buf);
  return st;
}

const char *ms_yaml_doc_name(const ms_yaml_doc *doc) { return doc ? doc->name : NULL; }
const ms_yaml_node *ms_yaml_doc_root(const ms_yaml_doc *doc) { return doc ? doc->root : NULL; }

ms_yaml_type ms_yaml_node_type(const ms_yaml_node *node) {
  return node ? node->type : MS_YAML_NULL;
}
int ms_yaml_node_line(const ms_yaml_node *node) { return node ? node->line : 0; }
int ms_yaml_node_col(const ms_yaml_node *node) { return node ? node->col : 0; }

const char *ms_yaml_node_text(const ms_yaml_node *node, size_t *len) {
  if (!node || !node->text) {
    if (len) *len = 0;
    return NULL;
  }
  if (len) *len = node->len;
  return node->text;
}

bool ms_yaml_node_quoted(const ms_yaml_node *node) { return node && node->quoted; }

size_t ms_yaml_node_count(const ms_yaml_node *node) {
  if (!node || (node->type != MS_YAML_SEQUENCE && node->type != MS_YAML_MAPPING)) return 0;
  return node->count;
}

const ms_yaml_node *ms_yaml_node_item(const ms_yaml_node *node, size_t i) {
  if (!node || node->type != MS_YAML_SEQUENCE || i >= node->count) return NULL;
  return node->items[i];
}

const ms_yaml_node *ms_yaml_node_key(const ms_yaml_node *node, size_t i) {
  if (!node || node->type != MS_YAML_MAPPING || i >= node->count) return NULL;
  return node->items[2 * i];
}

const ms_yaml_node *ms_yaml_node_value(const ms_yaml_node *node, size_t i) {
  if (!node || node->type != MS_YAML_MAPPING || i >= node->count) return NULL;
  return node->items[2 * i + 1];
}

const ms_yaml_node *ms_yaml_node_lookup(const ms_yaml_node *node, const char *key) {
  if (!node || !key || node->type != MS_YAML_MAPPING) return NULL;
  size_t klen = strlen(key);
  for (size_t i = 0; i < node->count; i++) {
    const struct ms_yaml_node *k = node->items[2 * i];
    if (k->type == MS_YAML_SCALAR && k->len == klen && !memcmp(k->text, key, klen))
      return node->items[2 * i + 1];
  }
  return NULL;
}

const ms_yaml_node *ms_yaml_node_get(const ms_yaml_node *node, const char *path) {
  if (!node || !path) return NULL;
  const char *p = path;
  char key[256];
  while (*p && node) {
    if (*p == '[') {
      char *end;
      errno = 0;
      long idx = strtol(p + 1, &end, 10);
      if (end == p + 1 || *end != ']' || idx < 0 || errno) return NULL;
      node = ms_yaml_node_item(node, (size_t)idx);
      p = end + 1;
      if (*p == '.') {
        p++;
        if (!*p) return NULL;
      }
      continue;
    }
    size_t n = strcspn(p, ".[");
    if (n == 0 || n >= sizeof key) return NULL;
    memcpy(key, p, n);
    key[n] = '\0';
    node = ms_yaml_node_lookup(node, key);
    p += n;
    if (*p == '.') {
      p++;
      if (!*p) return NULL;
    }
  }
  return node;
}

ms_status ms_yaml_node_error(const ms_yaml_doc *doc, const ms_yaml_node *node, ms_error *err,
                             ms_status status, const char *fmt, ...) {
  if (!err) return status;
  char msg[MS_ERROR_MESSAGE_SIZE];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  const char *file = doc ? doc->name : "<input>";
  if (node && node->line > 0)
    return ms_error_set_at(err, status, file, node->line, node->col, "%s", msg);
  return ms_error_set(err, status, "%s: %s", file, msg);
}

void ms_yaml_file_kind(const char *path, char *kind, size_t n) {
  if (!kind || n == 0) return;
  kind[0] = '\0';
  ms_yaml_doc *doc = NULL;
  if (!path || ms_yaml_doc_open_file(&doc, path, NULL, NULL) != MS_OK) return;
  const ms_yaml_node *k = ms_yaml_node_lookup(ms_yaml_doc_root(doc), "kind");
  const char *text = ms_yaml_node_type(k) == MS_YAML_SCALAR ? ms_yaml_node_text(k, NULL) : NULL;
  if (text) snprintf(kind, n, "%s", text);
  ms_yaml_doc_close(doc);
}
