/* mobshift — configuration files: YAML documents read against schemas.
 *
 * Every configuration file of mobshift (module files, environment files, test plans) is
 * one YAML document whose top level is a mapping. A caller describes the C struct it
 * wants filled with a const table of fields (ms_config_field: key, kind, offset, range,
 * default, unit, description) and one call reads a file or a buffer into the struct.
 * Errors are collected as diagnostics "file:line:col: key.path: message" (1-based line
 * and column), up to a limit, so one run can report several mistakes.
 *
 * Conventions (docs/config.md): plain numbers in SI units; fields of kind duration also
 * take "3h", "10min", "30s", "1h30min"; relative paths resolve against the directory
 * of the file that names them; unknown keys, wrong types, missing required keys,
 * out-of-range values and wrong array lengths are all errors.
 *
 * Two layers: the schema reader (ms_config_*) and, below it, a small document API
 * (ms_yaml_*) for code that walks documents itself. Both are built on libfyaml, which
 * stays out of this header. */
#ifndef MOBSHIFT_CONFIG_H
#define MOBSHIFT_CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include <mobshift/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------
 * Diagnostics
 * ------------------------------------------------------------------------------- */

/* Diagnostics stored by default before the rest are only counted. */
#define MS_DIAGS_DEFAULT_LIMIT 20

/* One diagnostic. */
typedef struct ms_diag {
  ms_status status;                    /* MS_ERR_PARSE (syntax) or MS_ERR_SCHEMA */
  int line, col;                       /* 1-based; 0 when the position is unknown */
  char message[MS_ERROR_MESSAGE_SIZE]; /* "file:line:col: key.path: message" */
} ms_diag;

/* A list of diagnostics, owned by the caller. Zero-initialised is valid (default limit). */
typedef struct ms_diags {
  ms_diag *items; /* the first `count` diagnostics found */
  int count;      /* stored */
  int limit;      /* most stored; <= 0 means MS_DIAGS_DEFAULT_LIMIT */
  int total;      /* found, including those past the limit */
} ms_diags;

/* Empties the list and sets its limit (<= 0: the default). */
void ms_diags_init(ms_diags *diags, int limit);
/* Frees the stored diagnostics (the limit is kept). diags may be NULL. */
void ms_diags_free(ms_diags *diags);
/* Prints the stored diagnostics, one per line, then "... N more error(s) not shown"
 * when some were past the limit. */
void ms_diags_print(const ms_diags *diags, FILE *out);
/* Appends a diagnostic (counted always, stored while under the limit); the message is
 * printf-formatted and prefixed by "file:line:col: " (line 0: "file: "; line < 0: no
 * prefix, for a message that carries its own, such as an ms_error's). Returns status.
 * diags may be NULL. */
ms_status ms_diags_add(ms_diags *diags, ms_status status, const char *file, int line, int col,
                       const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* ---------------------------------------------------------------------------------
 * Documents (low level)
 * ------------------------------------------------------------------------------- */

/* A parsed YAML document: an immutable tree of nodes with their positions. Aliases
 * (*name) refer to the anchored node, so a node may appear under several parents.
 * Tags are ignored; merge keys (<<) are not supported (an ordinary key). */
typedef struct ms_yaml_doc ms_yaml_doc;
/* A node; owned by its document and valid until ms_yaml_doc_close. */
typedef struct ms_yaml_node ms_yaml_node;

typedef enum ms_yaml_type {
  MS_YAML_NULL,     /* empty, ~, null, Null, NULL (plain) */
  MS_YAML_SCALAR,   /* any other scalar */
  MS_YAML_SEQUENCE, /* [a, b] or block "- a" */
  MS_YAML_MAPPING   /* {k: v} or block "k: v" */
} ms_yaml_type;

/* Largest file read (bytes); bigger files are refused with MS_ERR_LIMIT. */
#define MS_YAML_MAX_FILE_SIZE (16u * 1024u * 1024u)
/* Deepest nesting of collections accepted. */
#define MS_YAML_MAX_DEPTH 64
/* Most nodes in one document (a bound on memory for hostile input). */
#define MS_YAML_MAX_NODES 1000000

/* Reads and parses the file at path. On a syntax error returns MS_ERR_PARSE with
 * libfyaml's position and message in err and diags; MS_ERR_IO if the file cannot be read.
 * A file must hold exactly one document; an empty file gives a document whose root is
 * null. diags and err may be NULL. */
ms_status ms_yaml_doc_open_file(ms_yaml_doc **out, const char *path, ms_diags *diags,
                                ms_error *err);
/* The top-level `kind:` of the YAML file at path into kind (n bytes); "" when the file
 * does not read or has no scalar `kind`. */
void ms_yaml_file_kind(const char *path, char *kind, size_t n);
/* As ms_yaml_doc_open_file, from len bytes of buf; name is used in messages and as the
 * base of relative paths. The bytes are copied. */
ms_status ms_yaml_doc_open_buffer(ms_yaml_doc **out, const char *name, const char *buf,
                                  size_t len, ms_diags *diags, ms_error *err);
/* Frees a document and all its nodes. doc may be NULL. */
void ms_yaml_doc_close(ms_yaml_doc *doc);
/* The file name given at opening. */
const char *ms_yaml_doc_name(const ms_yaml_doc *doc);
/* The root node (never NULL for an open document). */
const ms_yaml_node *ms_yaml_doc_root(const ms_yaml_doc *doc);

ms_yaml_type ms_yaml_node_type(const ms_yaml_node *node);
/* 1-based line and column of the node's first character. */
int ms_yaml_node_line(const ms_yaml_node *node);
int ms_yaml_node_col(const ms_yaml_node *node);
/* A scalar's text (NUL-terminated, escapes processed), its length in *len if len is not
 * NULL; "" for null; NULL for collections. */
const char *ms_yaml_node_text(const ms_yaml_node *node, size_t *len);
/* True if the scalar was quoted ('x' or "x") or a block scalar (| or >). */
bool ms_yaml_node_quoted(const ms_yaml_node *node);
/* Number of items of a sequence or of pairs of a mapping; 0 for scalars. */
size_t ms_yaml_node_count(const ms_yaml_node *node);
/* Item i of a sequence, NULL if out of range or not a sequence. */
const ms_yaml_node *ms_yaml_node_item(const ms_yaml_node *node, size_t i);
/* Key and value of pair i of a mapping, NULL if out of range or not a mapping. */
const ms_yaml_node *ms_yaml_node_key(const ms_yaml_node *node, size_t i);
const ms_yaml_node *ms_yaml_node_value(const ms_yaml_node *node, size_t i);
/* Value of the first pair of a mapping whose key is the scalar `key`; NULL if none. */
const ms_yaml_node *ms_yaml_node_lookup(const ms_yaml_node *node, const char *key);
/* Node at a path of keys and indices from node: "mass.inertia.izz", "thrusters[2].x",
 * "[0]". NULL if any step is missing, or the path is malformed. */
const ms_yaml_node *ms_yaml_node_get(const ms_yaml_node *node, const char *path);

/* Reports an error at node: err gets "file:line:col: message" and status. Returns
 * status. node may be NULL (the position is then omitted: "file: message"). */
ms_status ms_yaml_node_error(const ms_yaml_doc *doc, const ms_yaml_node *node, ms_error *err,
                             ms_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Scalar readers: each converts node to a value or returns MS_ERR_SCHEMA with
 * "file:line:col: what: expected ..., got '...'" in err (what names the value in the
 * message, usually its key path; it may be NULL). *out is untouched on error. */
/* A finite decimal number or .inf/-.inf: 12, -3.5, 1e-3. */
ms_status ms_yaml_node_number(const ms_yaml_doc *doc, const ms_yaml_node *node,
                              const char *what, double *out, ms_error *err);
/* A decimal integer that fits in int. */
ms_status ms_yaml_node_integer(const ms_yaml_doc *doc, const ms_yaml_node *node,
                               const char *what, int *out, ms_error *err);
/* true/false (also True, TRUE, False, FALSE: YAML 1.2 core schema). */
ms_status ms_yaml_node_bool(const ms_yaml_doc *doc, const ms_yaml_node *node, const char *what,
                            bool *out, ms_error *err);
/* A duration in seconds: a plain number [s], or number-unit parts with units ms, s, min,
 * h, d: "30s", "10min", "3h", "1h30min", "1.5 h", "-2s". */
ms_status ms_yaml_node_duration(const ms_yaml_doc *doc, const ms_yaml_node *node,
                                const char *what, double *out, ms_error *err);

/* Parses a duration text as above into seconds; returns false if malformed. */
bool ms_duration_parse(const char *text, double *seconds);

/* Opens path for reading if it is a regular file of at most max_size bytes. A FIFO, a
 * device, a socket or a directory is refused before anything is read (MS_ERR_IO,
 * "path: is a FIFO (named pipe), expected <expected>"), a bigger file gives MS_ERR_LIMIT,
 * a missing one MS_ERR_NOTFOUND. expected names what the caller wants ("a YAML file");
 * NULL means "a regular file". Every reader of mobshift opens its files through this.
 * On success *out is open (fclose it); on error *out is NULL. */
ms_status ms_file_open_regular(const char *path, size_t max_size, const char *expected,
                               FILE **out, ms_error *err);

/* Resolves rel against the directory of the file `base` (a file name, not a directory):
 * "data/x.1" named in "models/mob/module.yaml" is "models/mob/data/x.1". Absolute paths
 * and bases without a directory leave rel as it is. MS_ERR_LIMIT if the result does not
 * fit in n bytes (out then holds ""). */
ms_status ms_config_resolve_path(const char *base, const char *rel, char *out, size_t n,
                                 ms_error *err);

/* ---------------------------------------------------------------------------------
 * Schemas
 * ------------------------------------------------------------------------------- */

typedef enum ms_config_kind {
  MS_CFG_KIND_NUMBER,   /* double; plain number in SI units */
  MS_CFG_KIND_INTEGER,  /* int */
  MS_CFG_KIND_BOOL,     /* bool */
  MS_CFG_KIND_DURATION, /* double [s]; "3h", "10min", "30s" or a number of seconds */
  MS_CFG_KIND_STRING,   /* char[size], copied; longer strings are an error */
  MS_CFG_KIND_STRDUP,   /* char *, allocated (free with ms_config_free) */
  MS_CFG_KIND_PATH,     /* char[size]; relative paths resolved against the file's dir */
  MS_CFG_KIND_ENUM,     /* int: index into names (a NULL-terminated list) */
  MS_CFG_KIND_ARRAY,    /* double[len_max]; len_min..len_max numbers; count at
                           count_offset when variable (len_min < len_max) */
  MS_CFG_KIND_MATRIX,   /* double[rows*cols] (or [rows][cols]), row-major; a sequence
                           of rows sequences */
  MS_CFG_KIND_OBJECT,   /* struct described by sub, at offset */
  MS_CFG_KIND_LIST      /* inline array of up to len_max structs of sub (stride = size),
                           int count at count_offset; len_min..len_max items */
} ms_config_kind;

struct ms_config_schema;

/* One field of a schema. Write tables with the MS_CFG_* macros below; every member not
 * set is zero, which means "none" (no default, no range, not required). */
typedef struct ms_config_field {
  const char *key; /* YAML key */
  ms_config_kind kind;
  size_t offset;                      /* offsetof the member in the struct */
  size_t size;                        /* STRING/PATH: buffer size; LIST: stride */
  bool required;                      /* a missing key is an error */
  bool has_default;                   /* a missing key takes def / def_str */
  double def;                         /* default: number, integer, bool (0/1), duration [s],
                                         enum index; arrays and matrices: every element */
  const char *def_str;                /* default of STRING/STRDUP/PATH */
  bool has_min, has_max;              /* range of numbers (each element of arrays) */
  double min, max;                    /* inclusive bounds, in the field's unit */
  int len_min, len_max;               /* ARRAY/LIST lengths */
  size_t count_offset;                /* offsetof the int count (variable ARRAY, LIST) */
  int rows, cols;                     /* MATRIX shape */
  const char *const *names;           /* ENUM names, NULL-terminated */
  const struct ms_config_schema *sub; /* OBJECT, LIST */
  const char *unit;                   /* "kg", "m/s", "N" (documentation and messages) */
  const char *doc;                    /* one-line description */
} ms_config_field;

/* A schema: the fields of one struct. */
typedef struct ms_config_schema {
  const char *name; /* "module", "thruster" (documentation) */
  const char *doc;  /* description */
  size_t size;      /* sizeof the struct */
  const ms_config_field *fields;
  int n_fields;
  /* Top-level only: if not NULL, the document may have a key `kind:` whose value must be
   * this string (mobshift check dispatches on it); otherwise `kind` is unknown. */
  const char *kind;
} ms_config_schema;

/* ---- Field options (the last macro argument; several are separated by commas). --- */
#define MS_CFG_REQUIRED .required = true
#define MS_CFG_OPTIONAL .required = false /* no default: the member keeps its value */
#define MS_CFG_DEFAULT(x) .has_default = true, .def = (x)
#define MS_CFG_DEFAULT_STR(s) .has_default = true, .def_str = (s)
#define MS_CFG_MIN(x) .has_min = true, .min = (x)
#define MS_CFG_MAX(x) .has_max = true, .max = (x)
#define MS_CFG_RANGE(lo, hi) .has_min = true, .min = (lo), .has_max = true, .max = (hi)

#define MS_CFG_MEMBER_SIZE_(T, m) sizeof(((T *)0)->m)
#define MS_CFG_MEMBER_COUNT_(T, m) (sizeof(((T *)0)->m) / sizeof(((T *)0)->m[0]))

/* ---- Field macros: MS_CFG_<KIND>(key, struct type, member, ..., options). ---- */
#define MS_CFG_NUMBER(key_, T, m, unit_, doc_, ...)                                       \
  {                                                                                       \
    .key = (key_), .kind = MS_CFG_KIND_NUMBER, .offset = offsetof(T, m), .unit = (unit_), \
    .doc = (doc_), __VA_ARGS__                                                            \
  }
#define MS_CFG_INTEGER(key_, T, m, unit_, doc_, ...)                                       \
  {                                                                                        \
    .key = (key_), .kind = MS_CFG_KIND_INTEGER, .offset = offsetof(T, m), .unit = (unit_), \
    .doc = (doc_), __VA_ARGS__                                                             \
  }
#define MS_CFG_BOOL(key_, T, m, doc_, ...)                                            \
  {                                                                                   \
    .key = (key_), .kind = MS_CFG_KIND_BOOL, .offset = offsetof(T, m), .doc = (doc_), \
    __VA_ARGS__                                                                       \
  }
#define MS_CFG_DURATION(key_, T, m, doc_, ...)                                          \
  {                                                                                     \
    .key = (key_), .kind = MS_CFG_KIND_DURATION, .offset = offsetof(T, m), .unit = "s", \
    .doc = (doc_), __VA_ARGS__                                                          \
  }
/* m is a char array; its size is the buffer size. */
#define MS_CFG_STRING(key_, T, m, doc_, ...)                             \
  {                                                                      \
    .key = (key_), .kind = MS_CFG_KIND_STRING, .offset = offsetof(T, m), \
    .size = MS_CFG_MEMBER_SIZE_(T, m), .doc = (doc_), __VA_ARGS__        \
  }
/* m is a char *; the loader allocates it. */
#define MS_CFG_STRDUP(key_, T, m, doc_, ...)                                            \
  {                                                                                     \
    .key = (key_), .kind = MS_CFG_KIND_STRDUP, .offset = offsetof(T, m), .doc = (doc_), \
    __VA_ARGS__                                                                         \
  }
/* m is a char array receiving the resolved path. */
#define MS_CFG_PATH(key_, T, m, doc_, ...)                             \
  {                                                                    \
    .key = (key_), .kind = MS_CFG_KIND_PATH, .offset = offsetof(T, m), \
    .size = MS_CFG_MEMBER_SIZE_(T, m), .doc = (doc_), __VA_ARGS__      \
  }
/* m is an int (or an enum type of int size); names_ a NULL-terminated const char *[]. */
#define MS_CFG_ENUM(key_, T, m, names_, doc_, ...)                                        \
  {                                                                                       \
    .key = (key_), .kind = MS_CFG_KIND_ENUM, .offset = offsetof(T, m), .names = (names_), \
    .size = MS_CFG_MEMBER_SIZE_(T, m), .doc = (doc_), __VA_ARGS__                         \
  }
/* m is a double array; exactly as many numbers as it holds. */
#define MS_CFG_ARRAY(key_, T, m, unit_, doc_, ...)                                          \
  {                                                                                         \
    .key = (key_), .kind = MS_CFG_KIND_ARRAY, .offset = offsetof(T, m),                     \
    .len_min = (int)MS_CFG_MEMBER_COUNT_(T, m), .len_max = (int)MS_CFG_MEMBER_COUNT_(T, m), \
    .unit = (unit_), .doc = (doc_), __VA_ARGS__                                             \
  }
/* m is a double array; between lmin and its capacity numbers, the count in member n. */
#define MS_CFG_VARRAY(key_, T, m, n, lmin, unit_, doc_, ...)                               \
  {                                                                                        \
    .key = (key_), .kind = MS_CFG_KIND_ARRAY, .offset = offsetof(T, m), .len_min = (lmin), \
    .len_max = (int)MS_CFG_MEMBER_COUNT_(T, m), .count_offset = offsetof(T, n),            \
    .unit = (unit_), .doc = (doc_), __VA_ARGS__                                            \
  }
/* m is double[r][c] or double[r*c]. */
#define MS_CFG_MATRIX(key_, T, m, r, c, unit_, doc_, ...)                             \
  {                                                                                   \
    .key = (key_), .kind = MS_CFG_KIND_MATRIX, .offset = offsetof(T, m), .rows = (r), \
    .cols = (c), .size = MS_CFG_MEMBER_SIZE_(T, m), .unit = (unit_), .doc = (doc_),   \
    __VA_ARGS__                                                                       \
  }
/* m is a struct described by the schema sub_ (a pointer). */
#define MS_CFG_OBJECT(key_, T, m, sub_, doc_, ...)                                      \
  {                                                                                     \
    .key = (key_), .kind = MS_CFG_KIND_OBJECT, .offset = offsetof(T, m), .sub = (sub_), \
    .size = MS_CFG_MEMBER_SIZE_(T, m), .doc = (doc_), __VA_ARGS__                       \
  }
/* m is an array of structs described by sub_; between lmin and its capacity items, the
 * count in int member n. */
#define MS_CFG_LIST(key_, T, m, n, lmin, sub_, doc_, ...)                                      \
  {                                                                                            \
    .key = (key_), .kind = MS_CFG_KIND_LIST, .offset = offsetof(T, m), .sub = (sub_),          \
    .size = MS_CFG_MEMBER_SIZE_(T, m[0]), .len_min = (lmin),                                   \
    .len_max = (int)MS_CFG_MEMBER_COUNT_(T, m), .count_offset = offsetof(T, n), .doc = (doc_), \
    __VA_ARGS__                                                                                \
  }

/* A schema from a field table: MS_CFG_SCHEMA("thruster", "doc", ms_thruster_def, fields). */
#define MS_CFG_SCHEMA(name_, doc_, T, fields_)                              \
  {                                                                         \
    .name = (name_), .doc = (doc_), .size = sizeof(T), .fields = (fields_), \
    .n_fields = (int)(sizeof(fields_) / sizeof((fields_)[0]))               \
  }

/* Checks a schema for programmer errors (overlapping or out-of-struct offsets, missing
 * enum names or sub-schemas, list stride != sub->size, duplicate keys, defaults out of
 * range, matrix size mismatch). Tests call it on every shipped schema. */
ms_status ms_config_schema_validate(const ms_config_schema *schema, ms_error *err);

/* Reads the document's root mapping into out (a struct of schema->size bytes).
 * Members whose key is absent take the schema default when there is one, and otherwise
 * keep the value they had in *out (start from ms_x_def_default()); list items start
 * zeroed. On success returns MS_OK and out is filled (free its allocated strings with
 * ms_config_free). On error returns MS_ERR_SCHEMA (or MS_ERR_NOMEM), every diagnostic
 * goes into diags (may be NULL), the first into err (may be NULL), and *out is left
 * untouched: the struct is written only once the whole document is valid. */
ms_status ms_config_read_doc(const ms_config_schema *schema, const ms_yaml_doc *doc, void *out,
                             ms_diags *diags, ms_error *err);
/* Opens path and reads it as ms_config_read_doc does; syntax errors give MS_ERR_PARSE. */
ms_status ms_config_load_file(const ms_config_schema *schema, const char *path, void *out,
                              ms_diags *diags, ms_error *err);
/* As ms_config_load_file from a buffer; name is used in messages and to resolve paths. */
ms_status ms_config_load_buffer(const ms_config_schema *schema, const char *name,
                                const char *buf, size_t len, void *out, ms_diags *diags,
                                ms_error *err);
/* Frees the strings the loader allocated in obj (STRDUP fields, in nested objects and
 * list items too) and sets them to NULL. obj may be NULL. */
void ms_config_free(const ms_config_schema *schema, void *obj);

/* The schema as Markdown documentation: a table with one row per key (nested keys as
 * "mass.inertia", list items as "thrusters[].x") giving type, unit, default, range and
 * description. Returns a malloc'ed string (free()), NULL if out of memory. */
char *ms_config_schema_doc(const ms_config_schema *schema);

/* Name of a kind as shown in documentation: "number", "duration", "list", ... */
const char *ms_config_kind_name(ms_config_kind kind);

#ifdef __cplusplus
}
#endif
#endif /* MOBSHIFT_CONFIG_H */
