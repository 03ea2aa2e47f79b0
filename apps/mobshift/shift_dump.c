/* mobshift shift --dump: the chosen number variables as one CSV table, from t = 0, in
 * the wide layout (one type) or the long, tidy one (any number of types). The values
 * are written as the kernel's CSV trace writes them (%.17g), so a wide dump is the
 * kernel's table with the t = 0 rows in front. */
#include "shift_dump.h"

#include <stdlib.h>
#include <string.h>

typedef struct dump_type {
  const ms_type *t;
  int n;
  int vars[256];
} dump_type;

struct shift_dump {
  FILE *out;
  int long_format;
  int n_types;
  dump_type *types;
  ms_cid *cids; /* scratch: the live components of one type */
  size_t cap;
};

/* Adds TYPE.VAR (item, a writable copy) to the types it names; 0 with a message. */
static int add_item(shift_dump *d, const ms_model *m, char *item) {
  char *dot = strchr(item, '.');
  if (!dot) {
    fprintf(stderr, "mobshift shift: --dump-vars wants TYPE.VAR, got '%s'\n", item);
    return 0;
  }
  *dot = '\0';
  const ms_type *t = ms_model_find_type(m, item);
  if (!t) return fprintf(stderr, "mobshift shift: no type '%s' (--dump-vars)\n", item), 0;
  int v = ms_type_find_var(t, dot + 1);
  if (v < 0) {
    fprintf(stderr, "mobshift shift: type %s has no variable '%s'\n", item, dot + 1);
    return 0;
  }
  if (ms_type_var_kind(t, v) != MS_VAR_NUMBER) {
    fprintf(stderr, "mobshift shift: %s.%s is not a number variable (--dump-vars)\n", item,
            dot + 1);
    return 0;
  }
  for (int i = 0; i < d->n_types; i++)
    if (d->types[i].t == t) {
      if (d->types[i].n < 256) d->types[i].vars[d->types[i].n++] = v;
      return 1;
    }
  return fprintf(stderr, "mobshift shift: no type '%s' (--dump-vars)\n", item), 0;
}

/* The variables of spec, in the model's type order and the spec's variable order. */
static int choose_listed(shift_dump *d, const ms_model *m, const char *spec) {
  for (const char *p = spec; *p;) {
    const char *e = strchr(p, ',');
    size_t len = e ? (size_t)(e - p) : strlen(p);
    char item[256];
    if (len >= sizeof item) len = sizeof item - 1;
    memcpy(item, p, len);
    item[len] = '\0';
    if (!add_item(d, m, item)) return 0;
    p = e ? e + 1 : p + len;
  }
  return 1;
}

static void choose_all(shift_dump *d) {
  for (int i = 0; i < d->n_types; i++) {
    dump_type *dt = &d->types[i];
    for (int v = 0; v < ms_type_var_count(dt->t) && dt->n < 256; v++)
      if (ms_type_var_kind(dt->t, v) == MS_VAR_NUMBER) dt->vars[dt->n++] = v;
  }
}

/* Drops the types with nothing to dump; returns how many are left. */
static int keep_dumped(shift_dump *d) {
  int k = 0;
  for (int i = 0; i < d->n_types; i++)
    if (d->types[i].n > 0) d->types[k++] = d->types[i];
  return d->n_types = k;
}

static void write_header(const shift_dump *d) {
  if (d->long_format) {
    fputs("t[s],type,id,variable,unit,value\n", d->out);
    return;
  }
  const dump_type *dt = &d->types[0];
  fputs("t[s],type,id", d->out);
  for (int j = 0; j < dt->n; j++) {
    const char *unit = ms_type_var_unit(dt->t, dt->vars[j]);
    fprintf(d->out, ",%s", ms_type_var_name(dt->t, dt->vars[j]));
    if (unit[0]) fprintf(d->out, "[%s]", unit);
  }
  fputc('\n', d->out);
}

shift_dump *shift_dump_open(const ms_model *m, FILE *out, const char *spec,
                            shift_dump_format format) {
  shift_dump *d = calloc(1, sizeof *d);
  int nt = ms_model_type_count(m);
  if (d) d->types = calloc((size_t)(nt > 0 ? nt : 1), sizeof *d->types);
  if (!d || !d->types) {
    fprintf(stderr, "mobshift shift: out of memory for --dump\n");
    shift_dump_free(d);
    return NULL;
  }
  d->out = out;
  d->n_types = nt;
  for (int i = 0; i < nt; i++) d->types[i].t = ms_model_type_at((ms_model *)m, i);
  if (spec && !choose_listed(d, m, spec)) return shift_dump_free(d), NULL;
  if (!spec) choose_all(d);
  int n = keep_dumped(d);
  if (format == SHIFT_DUMP_WIDE && n > 1) {
    fprintf(stderr,
            "mobshift shift: --dump-format wide holds one type, and %d are dumped (choose one "
            "with --dump-vars, or --dump-format long)\n",
            n);
    return shift_dump_free(d), NULL;
  }
  d->long_format = format == SHIFT_DUMP_LONG || (format == SHIFT_DUMP_AUTO && n != 1);
  write_header(d);
  return d;
}

/* The live components of t into d->cids, their count in *n; 0 when out of memory. */
static int live_components(shift_dump *d, const ms_world *w, const ms_type *t, size_t *n) {
  *n = ms_world_components(w, t, d->cids, d->cap);
  if (*n <= d->cap) return 1;
  ms_cid *c = realloc(d->cids, *n * sizeof *c);
  if (!c) return 0;
  d->cids = c, d->cap = *n;
  *n = ms_world_components(w, t, d->cids, d->cap);
  return 1;
}

int shift_dump_rows(shift_dump *d, ms_world *w) {
  double t = ms_world_time(w);
  for (int i = 0; i < d->n_types; i++) {
    const dump_type *dt = &d->types[i];
    const char *type = ms_type_name(dt->t);
    size_t n;
    if (!live_components(d, w, dt->t, &n)) {
      fprintf(stderr, "mobshift shift: out of memory for --dump at t=%.17g s\n", t);
      return 0;
    }
    for (size_t k = 0; k < n; k++) {
      long id = ms_world_serial(w, d->cids[k]);
      if (!d->long_format) fprintf(d->out, "%.17g,%s,%ld", t, type, id);
      for (int j = 0; j < dt->n; j++) {
        double v = ms_world_get(w, d->cids[k], dt->vars[j]);
        if (d->long_format)
          fprintf(d->out, "%.17g,%s,%ld,%s,%s,%.17g\n", t, type, id,
                  ms_type_var_name(dt->t, dt->vars[j]), ms_type_var_unit(dt->t, dt->vars[j]),
                  v);
        else
          fprintf(d->out, ",%.17g", v);
      }
      if (!d->long_format) fputc('\n', d->out);
    }
  }
  return 1;
}

void shift_dump_free(shift_dump *d) {
  if (!d) return;
  free(d->types);
  free(d->cids);
  free(d);
}
