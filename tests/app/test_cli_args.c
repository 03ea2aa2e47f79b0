/* The one option grammar of the CLI (apps/mobshift/cli_util.c, docs/cli.md): --opt value
 * and --opt=value alike, -xVALUE, "--" and "-" as arguments, and each usage error. The
 * helpers are compiled into this program from the CLI's own source. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../apps/mobshift/cli_util.c"

enum { OPT_ENV, OPT_OUT, OPT_QUIET, OPT_JOBS };

static const ms_cli_opt opts[] = {{"--env", NULL, 1, OPT_ENV},
                                  {"--out", "-o", 1, OPT_OUT},
                                  {"--quiet", NULL, 0, OPT_QUIET},
                                  {"-j", NULL, 1, OPT_JOBS},
                                  {NULL, NULL, 0, 0}};

/* Walks argv (argv[0] the command) and returns the ids in order, values joined. */
static int walk(int argc, char **argv, int *ids, const char **values) {
  ms_cli_args a;
  ms_cli_args_init(&a, "test", argc, argv, opts);
  int n = 0;
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END && n < 16; n++) {
    ids[n] = id, values[n] = a.value;
    if (id == MS_CLI_ARG_ERROR) return n + 1;
  }
  return n;
}

static void equals_and_space_are_one(void **state) {
  (void)state;
  char *v1[] = {"cmd", "--env", "e.yaml", "--out=dir", "m.yaml", "--quiet"};
  char *v2[] = {"cmd", "--env=e.yaml", "--out", "dir", "m.yaml", "--quiet"};
  int i1[16], i2[16];
  const char *s1[16], *s2[16];
  assert_int_equal(walk(6, v1, i1, s1), 4);
  assert_int_equal(walk(6, v2, i2, s2), 4);
  for (int k = 0; k < 4; k++) {
    assert_int_equal(i1[k], i2[k]);
    if (s1[k])
      assert_string_equal(s1[k], s2[k]);
    else
      assert_null(s2[k]);
  }
  assert_int_equal(i1[0], OPT_ENV);
  assert_string_equal(s1[0], "e.yaml");
  assert_int_equal(i1[2], MS_CLI_ARG_POSITIONAL);
  assert_string_equal(s1[2], "m.yaml");
  assert_int_equal(i1[3], OPT_QUIET);
}

static void short_forms_dash_and_double_dash(void **state) {
  (void)state;
  char *v[] = {"cmd", "-j4", "-j", "2", "-o", "-", "--env=", "-", "--", "--quiet"};
  int ids[16];
  const char *vals[16];
  assert_int_equal(walk(10, v, ids, vals), 6);
  assert_int_equal(ids[0], OPT_JOBS), assert_string_equal(vals[0], "4");
  assert_int_equal(ids[1], OPT_JOBS), assert_string_equal(vals[1], "2");
  assert_int_equal(ids[2], OPT_OUT), assert_string_equal(vals[2], "-");
  assert_int_equal(ids[3], OPT_ENV), assert_string_equal(vals[3], ""); /* empty, not missing */
  assert_int_equal(ids[4], MS_CLI_ARG_POSITIONAL), assert_string_equal(vals[4], "-");
  assert_int_equal(ids[5], MS_CLI_ARG_POSITIONAL), assert_string_equal(vals[5], "--quiet");
}

static void help_is_known_everywhere(void **state) {
  (void)state;
  char *v[] = {"cmd", "-h", "--help"};
  int ids[16];
  const char *vals[16];
  assert_int_equal(walk(3, v, ids, vals), 2);
  assert_int_equal(ids[0], MS_CLI_ARG_HELP);
  assert_int_equal(ids[1], MS_CLI_ARG_HELP);
}

/* Each usage error ends the walk with MS_CLI_ARG_ERROR. */
static void usage_errors(void **state) {
  (void)state;
  char *bad[][2] = {{"cmd", "--bogus"},   {"cmd", "--env"},
                    {"cmd", "--quiet=1"}, {"cmd", "--en=x"},
                    {"cmd", "-x"},        {"cmd", "-j"},
                    {"cmd", "--qui"},     /* never abbreviated */ {"cmd", "--help=1"}};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    int ids[16];
    const char *vals[16];
    int n = walk(2, bad[k], ids, vals);
    assert_int_equal(n, 1);
    assert_int_equal(ids[0], MS_CLI_ARG_ERROR);
  }
}

static void folders_refuse_standard_output(void **state) {
  (void)state;
  assert_int_equal(ms_cli_out_dir_ok("test", "--out", "-"), 0);
  assert_int_equal(ms_cli_out_dir_ok("test", "--out", ""), 0);
  assert_int_equal(ms_cli_out_dir_ok("test", "--out", "out"), 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(equals_and_space_are_one),
      cmocka_unit_test(short_forms_dash_and_double_dash),
      cmocka_unit_test(help_is_known_everywhere),
      cmocka_unit_test(usage_errors),
      cmocka_unit_test(folders_refuse_standard_output),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
