/* mobshift — SHIFT language front end (SHIFT 1998, reference manual in the public
 * repository marcoxa/SHIFT, reference/language.tex).
 *
 * A program object holds the checked syntax tree of one specification and the
 * diagnostics found while reading it. Reading never prints and never stops at the first
 * error: it collects up to max_errors diagnostics "file:line:col: message".
 * ms_shift_lower turns a checked program into a finalised kernel model (hybrid.h) whose
 * flows, guards and actions run compiled bytecode. */
#ifndef MOBSHIFT_SHIFT_H
#define MOBSHIFT_SHIFT_H

#include <stddef.h>

#include <mobshift/hybrid.h>
#include <mobshift/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ms_shift_program ms_shift_program;

typedef enum ms_shift_severity { MS_SHIFT_ERROR = 0, MS_SHIFT_WARNING = 1 } ms_shift_severity;

/* One diagnostic. Strings are owned by the program. */
typedef struct ms_shift_diag {
  ms_shift_severity severity;
  const char *file;    /* original file (after #include and line markers) */
  int line;            /* 1-based; 0 when unknown (e.g. a preprocessor failure) */
  int col;             /* 1-based byte column; 0 when unknown */
  const char *message; /* without location, e.g. "undeclared identifier 'x'" */
  const char *text;    /* "file:line:col: message" ("...: warning: message") */
} ms_shift_diag;

typedef struct ms_shift_options {
  int preprocess;                  /* 1: run the C preprocessor first (files only) */
  const char *cpp;                 /* preprocessor program, default "cpp" (PATH) */
  const char *const *include_dirs; /* -I directories, n_include_dirs of them */
  int n_include_dirs;
  const char *const *defines;      /* -D arguments ("N=3"), n_defines of them */
  int n_defines;
  int max_errors;                  /* stop after this many errors, default 50 */
  /* Native types (NULL: none): every type of this kernel model (its global type
   * excepted) is visible to the source by name, as if declared there, with the
   * variables and exported events C code gave it: inputs and outputs readable as
   * `x(link)`, inputs settable and connectable, events usable in `l:e`, `S:e(one)`,
   * `S:e(all)`, `create(T, x := e)` allowed. Roles map to input/output/state, kinds to
   * number/symbol/logical/array(number), links and sets to the native type they target
   * (variables of other kinds or targets are not visible). The source may declare
   * `type T;` for a native T (a reference to it), but not define a type of that name.
   * The model must outlive the program; lower it with the same model in
   * ms_shift_lower_options.natives. */
  const ms_model *natives;
} ms_shift_options;

/* preprocess = 1, cpp = "cpp", no include dirs or defines, max_errors = 50, no natives. */
ms_shift_options ms_shift_options_default(void);

/* Reads, preprocesses (if opt->preprocess), parses and checks the file at path.
 * opt may be NULL (defaults). On return *out holds a program (also when the source has
 * errors, so its diagnostics can be listed) unless memory ran out (*out = NULL).
 * Returns MS_OK for a clean program, MS_ERR_IO when the file cannot be read or the
 * preprocessor cannot be started, MS_ERR_PARSE when the source has preprocessor, lexical
 * or syntax errors, MS_ERR_TYPE when it parsed but has semantic errors, MS_ERR_NOMEM.
 * err gets the first diagnostic. */
ms_status ms_shift_parse_file(const char *path, const ms_shift_options *opt,
                              ms_shift_program **out, ms_error *err);

/* As ms_shift_parse_file on len bytes of text held in memory, never preprocessed (a
 * `#` line other than a line marker is an error). name is used in locations. */
ms_status ms_shift_parse_buffer(const char *name, const char *text, size_t len,
                                const ms_shift_options *opt, ms_shift_program **out,
                                ms_error *err);

/* Diagnostics in the order found (lexical and syntax first, then semantic). */
int ms_shift_program_diag_count(const ms_shift_program *p);
const ms_shift_diag *ms_shift_program_diag(const ms_shift_program *p, int i);
/* Number of errors (diagnostics with MS_SHIFT_ERROR). */
int ms_shift_program_error_count(const ms_shift_program *p);

/* Summary of the checked program: numbers of component types (external and native
 * types included; natives not declared in the source come last), global variables,
 * external functions. */
int ms_shift_program_type_count(const ms_shift_program *p);
int ms_shift_program_global_count(const ms_shift_program *p);
int ms_shift_program_function_count(const ms_shift_program *p);
/* Name of type i (declaration order), or NULL. */
const char *ms_shift_program_type_name(const ms_shift_program *p, int i);

/* Frees the program; p may be NULL. */
void ms_shift_program_free(ms_shift_program *p);

/* ------------------------------------------------------------- lowering -- */

/* A checked program lowered to kernel types (one kernel type per SHIFT type, globals in
 * the model's global type). The model is finalised and owned by the lowered program,
 * which must outlive every world made from it. Its evaluations share one scratch pool:
 * run one world of a lowered program at a time (or one lowered program per thread). */
typedef struct ms_shift_model ms_shift_model;

typedef struct ms_shift_lower_options {
  const char *const *libs;   /* shared objects holding external functions (dlopen) */
  int n_libs;
  ms_semantics semantics;    /* MS_SEM_LOCATED: guards get indicators (event location) */
  /* The model holding the program's native types (the one given to the parse in
   * ms_shift_options.natives), or NULL. It must not be finalised yet and its global type
   * must have no variables or setup: the program's types and globals are added to it
   * and the lowering finalises it (kernel links and synchronisations then refer to the
   * C-built types themselves). It stays owned by the caller, who frees it after the
   * lowered program; one model serves one lowering, and after a failed lowering it
   * holds a part of the program and is only fit to be freed. */
  ms_model *natives;
  /* MS_SHIFT_NATIVE_ON: translate flows, guards and actions to C, build them with the
   * system C compiler and run the machine code (as the 1998 SHIFT compiler did); the
   * results are the same bits as the bytecode's. Code using temporary sets or arrays,
   * external calls or connections stays in the bytecode. A missing or failing compiler
   * fails the lowering with its first message. MS_SHIFT_NATIVE_AUTO: the same, but
   * without a working compiler the program runs as bytecode
   * (ms_shift_model_native_error says why). MS_SHIFT_NATIVE_OFF (0): bytecode. */
  int native;
  const char *cc; /* the compiler command; NULL: $MS_SHIFT_CC, else "cc" */
  const char *emit_c; /* with native code: also write the generated C file here */
} ms_shift_lower_options;

enum { MS_SHIFT_NATIVE_OFF = 0, MS_SHIFT_NATIVE_ON = 1, MS_SHIFT_NATIVE_AUTO = 2 };

/* No libraries, MS_SEM_SHIFT, no natives, bytecode. */
ms_shift_lower_options ms_shift_lower_options_default(void);

/* Lowers the checked program p (it must have no errors and must outlive the result).
 * opt may be NULL. Errors (an external function not found, a construct the lowering
 * does not support) come as "file:line:col: message" in err. */
ms_status ms_shift_lower(const ms_shift_program *p, const ms_shift_lower_options *opt,
                         ms_shift_model **out, ms_error *err);
/* The finalised kernel model (opt->natives when one was given). */
const ms_model *ms_shift_model_kernel(const ms_shift_model *sm);
/* Code objects (flows, guards, actions, ...) of the lowered program, and how many of
 * them run as native code; *build_s (may be NULL) the compiler's wall time. */
int ms_shift_model_code_count(const ms_shift_model *sm, int *native, double *build_s);
/* Why native code was asked for (MS_SHIFT_NATIVE_AUTO) and not built, or "". */
const char *ms_shift_model_native_error(const ms_shift_model *sm);
/* Kernel type of SHIFT type `name`, or NULL. */
const ms_type *ms_shift_model_type(const ms_shift_model *sm, const char *name);
void ms_shift_model_free(ms_shift_model *sm);

#ifdef __cplusplus
}
#endif
#endif /* MOBSHIFT_SHIFT_H */
