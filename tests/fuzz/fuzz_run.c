/* libFuzzer target: the readers of a run's outputs (include/mobshift/eval_plot.h) on
 * arbitrary bytes. Each input is written to one temporary file and read as a CSV table
 * (ms_run_table_read) and as a transition log (ms_run_events_read); a table that reads
 * has its columns looked up and its second column estimated (ms_psd_welch). Errors are
 * expected, crashes, leaks and undefined behaviour are not. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include <mobshift/eval_plot.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The one temporary file, made at the first input and reused. */
static const char *input_path(void) {
  static char path[64] = "";
  if (!path[0]) {
    snprintf(path, sizeof path, "/tmp/ms-fuzz-run-XXXXXX");
    int fd = mkstemp(path);
    if (fd < 0) return NULL;
    close(fd);
  }
  return path;
}

static void read_table(const char *path) {
  ms_run_table t;
  ms_error err;
  if (ms_run_table_read(path, &t, &err) != MS_OK) return;
  (void)ms_run_table_col(&t, "t");
  char unit[16];
  for (int c = 0; c < t.n_cols; c++) ms_run_table_unit(&t, c, unit, sizeof unit);
  if (t.n_cols >= 2 && t.n_rows >= 8) {
    double *x = malloc((size_t)t.n_rows * sizeof *x), w[5], s[5];
    for (long r = 0; x && r < t.n_rows; r++) x[r] = ms_run_table_at(&t, r, 1);
    if (x) (void)ms_psd_welch(x, t.n_rows, 0.5, 8, w, s, &err);
    free(x);
  }
  ms_run_table_free(&t);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = input_path();
  FILE *f = path ? fopen(path, "wb") : NULL;
  if (!f) return 0;
  int ok = fwrite(data, 1, size, f) == size;
  if (fclose(f) != 0 || !ok) return 0;
  read_table(path);
  ms_run_event *ev = NULL;
  int n = 0;
  ms_error err;
  if (ms_run_events_read(path, &ev, &n, &err) == MS_OK) free(ev);
  return 0;
}
