/* Traces: transitions as JSON lines, continuous values as CSV (docs/kernel.md gives
 * both formats). Numbers are printed with 17 significant digits so a trace read back
 * gives the same doubles. A write that fails (a full disk, a closed pipe) fails the
 * world with MS_ERR_IO, so the run stops at that step with a message instead of
 * going on with a truncated trace. */
#include "hybrid/kernel.h"

#include <stdlib.h>
#include <string.h>

void ms_world_trace_transitions(ms_world *w, FILE *out) {
  if (w) w->trace = out;
}

/* Writes s as a JSON string (names are identifiers, but be safe). */
static void json_string(FILE *out, const char *s) {
  fputc('"', out);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(out, "\\%c", c);
    else if (c < 0x20)
      fprintf(out, "\\u%04x", c);
    else
      fputc(c, out);
  }
  fputc('"', out);
}

void hy_trace_transition(ms_world *w, const hy_entry *e, int from, int to) {
  const hy_comp *p = &w->comps[e->slot];
  const ms_type *t = p->type;
  const hy_trans *tr = &t->trans[e->tr];
  FILE *out = w->trace;
  fprintf(out, "{\"t\":%.17g,\"type\":", w->t);
  json_string(out, t->name);
  fprintf(out, ",\"id\":%ld,\"from\":", p->serial);
  json_string(out, ms_type_mode_name(t, from));
  fputs(",\"to\":", out);
  json_string(out, ms_type_mode_name(t, to));
  fputs(",\"events\":[", out);
  int n = 0;
  for (int i = 0; i < tr->nevents; i++, n++) {
    if (n) fputc(',', out);
    json_string(out, t->events[tr->events[i]].name);
  }
  for (int i = 0; i < tr->nsync; i++, n++) {
    const hy_sync *sy = &tr->sync[i];
    const ms_type *target = t->vars[sy->var].target;
    char buf[256];
    const char *ev = target ? target->events[sy->event].name : "?";
    if (sy->kind == HY_SYNC_LINK)
      snprintf(buf, sizeof buf, "%s:%s", t->vars[sy->var].name, ev);
    else
      snprintf(buf, sizeof buf, "%s:%s(%s)", t->vars[sy->var].name, ev,
               sy->rule == MS_SYNC_ALL ? "all" : "one");
    if (n) fputc(',', out);
    json_string(out, buf);
  }
  fprintf(out, "],\"c\":%ld}\n", w->ncollective);
  if (ferror(out)) hy_fail(w, MS_ERR_IO, "cannot write the transition trace at t=%.17g", w->t);
}

ms_status ms_world_trace_csv(ms_world *w, FILE *out, const ms_type *t, const int *vars, int n) {
  if (!w || !out || !t || t->model != w->model || n < 0) return MS_ERR_ARG;
  int count = n;
  if (n == 0)
    for (int i = 0; i < t->nvars; i++) count += t->vars[i].kind == MS_VAR_NUMBER;
  int *list = malloc(sizeof(int) * (size_t)(count + 1));
  if (!list) return MS_ERR_NOMEM;
  if (n == 0) {
    int k = 0;
    for (int i = 0; i < t->nvars; i++)
      if (t->vars[i].kind == MS_VAR_NUMBER) list[k++] = i;
  } else {
    for (int i = 0; i < n; i++) {
      const hy_var *v = hy_var_of(t, vars[i]);
      if (!v || (v->cat != HY_CAT_X && v->cat != HY_CAT_D)) {
        free(list);
        return MS_ERR_TYPE;
      }
      list[i] = vars[i];
    }
  }
  hy_csv *c = realloc(w->csv, (size_t)(w->ncsv + 1) * sizeof *c);
  if (!c) {
    free(list);
    return MS_ERR_NOMEM;
  }
  w->csv = c;
  w->csv[w->ncsv++] = (hy_csv){out, t, list, count};
  fputs("t[s],type,id", out);
  for (int i = 0; i < count; i++) {
    const hy_var *v = &t->vars[list[i]];
    fprintf(out, ",%s", v->name);
    if (v->unit && v->unit[0]) fprintf(out, "[%s]", v->unit);
  }
  fputc('\n', out);
  return ferror(out) ? MS_ERR_IO : MS_OK;
}

void hy_trace_csv_rows(ms_world *w) {
  for (int k = 0; k < w->ncsv; k++) {
    const hy_csv *c = &w->csv[k];
    const hy_list *l = &w->by_type[c->type->id];
    for (size_t i = 0; i < l->n; i++) {
      const hy_comp *p = &w->comps[l->v[i]];
      if (!p->alive) continue;
      fprintf(c->out, "%.17g,%s,%ld", w->t, c->type->name, p->serial);
      for (int j = 0; j < c->nvars; j++)
        fprintf(c->out, ",%.17g", ms_world_get(w, hy_cid_of(w, l->v[i]), c->vars[j]));
      fputc('\n', c->out);
    }
    if (ferror(c->out))
      hy_fail(w, MS_ERR_IO, "cannot write the CSV trace of %s at t=%.17g", c->type->name, w->t);
  }
}
