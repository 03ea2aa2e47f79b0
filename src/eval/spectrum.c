/* Motion spectra of a run: Welch's estimate from a time series, and the prediction of
 * the wave-frequency motion from the hull's RAOs and the sea spectrum, so a plot shows
 * the physics of the run against the theory it implements. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/eval_plot.h>
#include <mobshift/hydro.h>

static const double PI = 3.14159265358979323846;

ms_status ms_psd_welch(const double *x, long n, double dt, int seg, double *omega, double *s,
                       ms_error *err) {
  if (seg < 8 || seg % 2 || seg > n || !(dt > 0))
    return ms_error_set(err, MS_ERR_ARG, "welch: segment %d of %ld samples (even, >= 8, <= n)",
                        seg, n);
  double *buf = malloc((size_t)seg * sizeof *buf);
  double *win = malloc((size_t)seg * sizeof *win);
  double *tw = malloc(2 * (size_t)seg * sizeof *tw); /* cos, then sin of 2 pi m / seg */
  if (!buf || !win || !tw) {
    free(buf), free(win), free(tw);
    return ms_error_set(err, MS_ERR_NOMEM, "welch: out of memory");
  }
  double w2 = 0; /* sum of the window's squares: the periodogram's normalisation */
  for (int j = 0; j < seg; j++) {
    double sj = sin(PI * j / seg);
    win[j] = sj * sj;
    w2 += win[j] * win[j];
    tw[j] = cos(2.0 * PI * j / seg), tw[seg + j] = sin(2.0 * PI * j / seg);
  }
  int nb = seg / 2 + 1;
  for (int k = 0; k < nb; k++) omega[k] = 2.0 * PI * k / (seg * dt), s[k] = 0.0;
  long step = seg / 2, n_seg = 0;
  for (long start = 0; start + seg <= n; start += step, n_seg++) {
    double mean = 0;
    for (int j = 0; j < seg; j++) mean += x[start + j];
    mean /= seg;
    for (int j = 0; j < seg; j++) buf[j] = (x[start + j] - mean) * win[j];
    /* a direct DFT on a table of cos/sin (segments are at most a few thousand samples) */
    for (int k = 0; k < nb; k++) {
      double re = 0, im = 0;
      for (int j = 0, kj = 0; j < seg; j++, kj = (kj + k) % seg)
        re += buf[j] * tw[kj], im -= buf[j] * tw[seg + kj];
      s[k] += re * re + im * im;
    }
  }
  /* one-sided, per rad/s: |X_k|^2 dt / (2 pi sum w^2), doubled except at 0 and Nyquist */
  for (int k = 0; k < nb; k++) {
    double one_sided = (k == 0 || k == nb - 1) ? 1.0 : 2.0;
    s[k] *= one_sided * dt / (2.0 * PI * w2 * (double)n_seg);
  }
  free(buf), free(win), free(tw);
  return MS_OK;
}

/* ------------------------------------------------------------ prediction -- */

struct ms_wf_prediction {
  ms_hydro hydro;
  ms_wave_spectrum spectrum;
  ms_seaway_def sea; /* spreading, mean direction, band */
  double band[2];    /* [rad/s] the seaway's band, cut at the last RAO frequency */
};

void ms_wf_prediction_free(ms_wf_prediction *p) {
  if (!p) return;
  ms_hydro_free(&p->hydro);
  free(p);
}

ms_status ms_wf_prediction_create(const ms_mob_module_def *md, const ms_mob_env_def *ed,
                                  ms_wf_prediction **out, ms_error *err) {
  *out = NULL;
  if (!md->hull[0]) return ms_error_set(err, MS_ERR_ARG, "prediction: the module has no hull");
  ms_wf_prediction *p = calloc(1, sizeof *p);
  if (!p) return ms_error_set(err, MS_ERR_NOMEM, "prediction: out of memory");
  ms_mob_env *env = NULL;
  /* the hull as ms_mob_module_create loads it, the sea as ms_mob_env_create builds it */
  ms_status st = ms_hydro_load(&p->hydro, md->hull, 1025.0, 9.81, 0.0, err);
  if (st == MS_OK && md->scale != 1.0) st = ms_hydro_scale(&p->hydro, md->scale, err);
  if (st == MS_OK && !p->hydro.rao.present)
    st = ms_error_set(err, MS_ERR_ARG, "prediction: the hull %s has no motion RAOs", md->hull);
  if (st == MS_OK) st = ms_mob_env_create(ed, &env, err);
  if (st == MS_OK && !env->has_waves)
    st = ms_error_set(err, MS_ERR_ARG, "prediction: the environment has no waves");
  if (st != MS_OK) {
    ms_mob_env_free(env);
    ms_wf_prediction_free(p);
    return st;
  }
  p->spectrum = env->spectrum;
  p->sea = env->seaway_def;
  p->band[0] = p->sea.omega_min > 0 ? p->sea.omega_min : 0.4 * p->spectrum.wp;
  p->band[1] = p->sea.omega_max > 0 ? p->sea.omega_max : 5.0 * p->spectrum.wp;
  double w_rao = p->hydro.omega[p->hydro.n_freq - 1];
  if (p->band[1] > w_rao) p->band[1] = w_rao;
  ms_mob_env_free(env);
  *out = p;
  return MS_OK;
}

/* |Z|^2 of the point's vertical motion at omega for the WAMIT heading beta. */
static double vertical_gain(const ms_wf_prediction *p, double omega, double beta,
                            const double r[3]) {
  double re[6], im[6], fr[6], fi[6];
  ms_hydro_response_at(&p->hydro, &p->hydro.rao, omega, beta, re, im);
  ms_platform_wamit_to_fossen_vec6(re, fr);
  ms_platform_wamit_to_fossen_vec6(im, fi);
  /* z = heave + roll y - pitch x (small rotations, z down) */
  double zr = fr[2] + fr[3] * r[1] - fr[4] * r[0];
  double zi = fi[2] + fi[3] * r[1] - fi[4] * r[0];
  return zr * zr + zi * zi;
}

void ms_wf_prediction_vertical(const ms_wf_prediction *p, double psi, const double r_p[3],
                               const double *omega, int n, double *s) {
  const int n_dir = 91; /* directions of the spreading integral (Simpson) */
  double half = ms_spreading_half_width(p->sea.spreading);
  for (int i = 0; i < n; i++) {
    double w = omega[i];
    s[i] = 0.0;
    if (w < p->band[0] || w > p->band[1]) continue;
    double gain;
    if (half <= 0) {
      gain = vertical_gain(p, w, psi - p->sea.dir_mean, r_p);
    } else {
      double h = 2.0 * half / (n_dir - 1), sum = 0;
      for (int j = 0; j < n_dir; j++) {
        double d = -half + j * h;
        double c = (j == 0 || j == n_dir - 1) ? 1.0 : (j % 2 ? 4.0 : 2.0);
        double dens = ms_spreading_eval(p->sea.spreading, p->sea.spreading_s, d);
        sum += c * dens * vertical_gain(p, w, psi - (p->sea.dir_mean + d), r_p);
      }
      gain = sum * h / 3.0;
    }
    s[i] = gain * ms_wave_spectrum_eval(&p->spectrum, w);
  }
}

/* --------------------------------------------------------- spectra file -- */

/* The points to show: runway_centre and bridge_fore first, then the others. */
static int pick_points(const ms_run_table *t, const ms_mob_module_def *md, int *pick) {
  static const char *const first[] = {"runway_centre", "bridge_fore"};
  int n = 0;
  for (int pass = 0; pass < 2; pass++)
    for (int q = 0; q < md->n_points && n < 4; q++) {
      int is_first =
          !strcmp(md->points[q].name, first[0]) || !strcmp(md->points[q].name, first[1]);
      char col[48];
      snprintf(col, sizeof col, "%s_z", md->points[q].name);
      if (is_first == (pass == 0) && ms_run_table_col(t, col) >= 0) pick[n++] = q;
    }
  return n;
}

/* The samples of column c from the warm-up on into x; their count. */
static long column_after(const ms_run_table *t, int c, double warmup, double *x) {
  int ct = ms_run_table_col(t, "t");
  long k = 0;
  for (long r = 0; r < t->n_rows; r++)
    if (ms_run_table_at(t, r, ct) >= warmup) x[k++] = ms_run_table_at(t, r, c);
  return k;
}

/* Segments of a power of 2 samples, 64 to 1024, at least some 7 of them half
 * overlapping: resolution against variance of the estimate. */
static int segment_for(long n) {
  int seg = 64;
  while ((long)seg * 8 <= n && seg < 1024) seg *= 2;
  return seg;
}

ms_status ms_plot_spectra_write(const ms_run_table *t, const ms_mob_module_def *md,
                                const ms_wf_prediction *pred, double warmup,
                                ms_report_text *out, ms_plot_module *mod, ms_error *err) {
  int ct = ms_run_table_col(t, "t"), cpsi = ms_run_table_col(t, "psi");
  mod->n_spectra = 0;
  mod->has_prediction = pred != NULL;
  if (ct < 0 || t->n_rows < 2) return ms_error_set(err, MS_ERR_ARG, "spectra: no time column");
  double dt = ms_run_table_at(t, 1, ct) - ms_run_table_at(t, 0, ct);
  int pick[4], n_pick = pick_points(t, md, pick);
  double *x = malloc((size_t)t->n_rows * sizeof *x);
  if (!x) return ms_error_set(err, MS_ERR_NOMEM, "spectra: out of memory");
  long n = cpsi >= 0 ? column_after(t, cpsi, warmup, x) : 0;
  double psi = 0;
  for (long i = 0; i < n; i++) psi += x[i] / (double)n; /* mean heading after the warm-up */
  ms_status st = MS_OK;
  for (int i = 0; i < n_pick && st == MS_OK; i++) {
    const ms_mob_point_def *pt = &md->points[pick[i]];
    char col[48];
    snprintf(col, sizeof col, "%s_z", pt->name);
    n = column_after(t, ms_run_table_col(t, col), warmup, x);
    if (n < 64) {
      st = ms_error_set(err, MS_ERR_ARG, "spectra: %ld samples after the warm-up (64 at least)",
                        n);
      break;
    }
    int seg = segment_for(n), nb = seg / 2 + 1;
    double *w = malloc(3 * (size_t)nb * sizeof *w);
    if (!w) {
      st = ms_error_set(err, MS_ERR_NOMEM, "spectra: out of memory");
      break;
    }
    double *s = w + nb, *sp = s + nb;
    st = ms_psd_welch(x, n, dt, seg, w, s, err);
    if (st == MS_OK && pred) ms_wf_prediction_vertical(pred, psi, pt->position, w, nb, sp);
    if (i > 0) ms_report_text_printf(out, "\n\n");
    ms_report_text_printf(out, "# %s_z: omega[rad/s] welch[m^2 s/rad] predicted[m^2 s/rad]\n",
                          pt->name);
    for (int k = 1; st == MS_OK && k < nb; k++) /* omega 0 (the mean) left out */
      ms_report_text_printf(out, "%.8g %.8g %.8g\n", w[k], s[k], pred ? sp[k] : NAN);
    snprintf(mod->spectra_names[mod->n_spectra++], sizeof mod->spectra_names[0], "%s",
             pt->name);
    free(w);
  }
  free(x);
  if (st == MS_OK && out->failed)
    st = ms_error_set(err, MS_ERR_NOMEM, "spectra: out of memory");
  return st;
}
