/* SHIFT lowering: the register bytecode that flows, algebraic definitions, guards,
 * invariants, indicators, actions and setups run (private to src/shift).
 *
 * Values are unboxed 8-byte cells (vm_val): numbers, logicals and symbols as double,
 * component handles as ms_cid, temporary sets and arrays as the index of a vector in
 * the model's scratch. Every expression is compiled once (vm.c); a code object is the
 * user pointer of one kernel callback. Registers 0 .. nframe-1 hold the frame (define
 * locals, quantifier variables, `one:x` bindings), the rest are temporaries allocated
 * as a stack by the compiler. The scratch vectors are taken from a pool that is reset,
 * not freed, when the evaluation that took them returns, so flows and guards do not
 * allocate once the pool has grown to their needs. */
#ifndef MS_SHIFT_VM_H
#define MS_SHIFT_VM_H

#include <stdint.h>

#include <mobshift/hybrid.h>
#include <mobshift/shift.h>

#include "shift/ast.h"

#define VM_MAX_REGS 512 /* registers (frame + temporaries) of one code object */

typedef union vm_val {
  double d;
  ms_cid c;
  uint64_t u; /* bit pattern (set membership compares it) */
} vm_val;

typedef struct vm_vec {
  vm_val *v;
  uint32_t n, cap;
  /* membership index of a large vector (vhas): open addressing, slot = 1 + position,
   * the first hn elements indexed; reset when the vector is reused or changed in place */
  uint32_t *h;
  uint32_t hcap, hn;
} vm_vec;

typedef struct vm_ins {
  uint8_t op;
  uint8_t f; /* flag: descending range, ... */
  uint16_t d, a, b;
  int32_t k; /* immediate: kernel variable, constant, jump target, table index */
} vm_ins;

typedef struct sh_ext_fn {
  const char *name;
  void *fp;      /* from dlsym */
  int nparams;
  unsigned shape; /* bit i set: parameter i is an array (const double *, size_t) */
  unsigned outmask; /* bit i set: parameter i is `out` (an array, copied back) */
  char why[256];  /* fp NULL: why it cannot be called ("file:line:col: message") */
} sh_ext_fn;

/* Instructions (vm_ins.op). */
enum {
  OP_RET,
  OP_K,      /* d = k[k] */
  OP_NIL,    /* d = nil */
  OP_SELF,   /* d = self */
  OP_GLOB,   /* d = the global component */
  OP_MOV,    /* d = a */
  OP_X,      /* d = x[k] (flow: own continuous value at this stage) */
  OP_GETS,   /* d = own number k (f = 1: may become OP_X) */
  OP_GETSV,  /* as OP_GETS; with a view, d = own x[b] (f = 1) or d[b] (f = 2) */
  OP_GET,    /* d = number k of component a (p[b] names the variable) */
  OP_GETL,   /* d = link k of a */
  OP_GETSET, /* d = new vector with the members of set k of a */
  OP_GETARR, /* d = new vector with the elements of array k of a */
  OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_POW, OP_NEG, OP_NOT, OP_XOR,
  OP_EQ, OP_NE, OP_LT, OP_GT, OP_LE, OP_GE,
  OP_CEQ, OP_CNE, /* component handles */
  OP_SEQ, OP_SNE, /* sets */
  OP_JMP,    /* pc = k */
  OP_JF,     /* if !a: pc = k */
  OP_JT,     /* if a: pc = k */
  OP_B1,     /* d = builtin k (a) */
  OP_B2,     /* d = builtin k (a, b) */
  OP_RAND,
  OP_VNEW,   /* d = new empty vector */
  OP_VPUSH,  /* append a to vector d */
  OP_VPUSHU, /* append a to vector d unless present */
  OP_VUNION, OP_VINTER, OP_VDIFF, /* d = a op b (new vector) */
  OP_VIN,    /* d = a in b */
  OP_VSIZE,  /* d = size of vector a */
  OP_IDX,    /* d = a[b] */
  OP_VFIRST, /* d = a[0], or b when a is empty */
  OP_VCHOOSE,/* d = a random member of a, or b */
  OP_VCOMP,  /* d = components(p[k]) */
  OP_RANGE,  /* d = [a .. b : by r[k] (k < 0: 1)], f = descending */
  OP_ITER,   /* if r[b] >= size(a): pc = k; else d = a[r[b]++] */
  OP_CALLF,  /* d = external function k (a .. a+b-1) */
  OP_STDX,   /* dxdt[k] = a */
  OP_NARROW, /* d = a when a is a p[k] or nil; else error */
  OP_CREATE, /* d = create(p[k]) */
  OP_RUNINIT,/* run code p[k] with self = a */
  OP_WNUM,   /* ms_set(a, k, b) */
  OP_WLINK,  /* ms_set_link(a, k, b) */
  OP_WSETV,  /* set k of a := vector b */
  OP_WSADD,  /* set k of a +:= b (element) */
  OP_WSADDV, /* set k of a +:= vector b */
  OP_WSREM,
  OP_WSREMV,
  OP_WARR,   /* array k of a := vector b */
  OP_WARR1,  /* array k of a, element r[b] := r[d] */
  OP_CONN,   /* ms_connect(a, k, b, d) */
  OP_TIE,    /* ms_tie_events(a, k, b, d) */
  OP_WMIRROR,/* write op d of value b to variable k of every component of p[a] */
  /* b a constant k[k] (fused at emission): */
  OP_ADDK, OP_SUBK, OP_MULK, OP_DIVK, OP_RSUBK, OP_RDIVK,
  OP_LTK, OP_GTK, OP_LEK, OP_GEK, OP_EQK, OP_NEK,
  /* flows: the last op of an equation writes dxdt[d] (d fixed up to the slot) */
  OP_GETSD, OP_XD, OP_ADDD, OP_SUBD, OP_MULD, OP_ADDKD, OP_SUBKD, OP_MULKD, OP_RSUBKD,
  OP_NEGD,
  OP_CHKF    /* a is not finite: stop with the message of site k */
};

/* Where a number written by an action, an initial value or a create argument comes
 * from, for the message when it is not finite (OP_CHKF). */
typedef struct vm_site {
  const char *var;  /* the variable written */
  const char *file; /* the value's expression */
  int line, col;
} vm_site;

typedef struct vm_code vm_code;

/* A kernel callback running a code object (lower.c), which native code replaces. */
enum { VM_BIND_FLOW, VM_BIND_ALG, VM_BIND_INV, VM_BIND_GUARD, VM_BIND_IND, VM_BIND_ACTION };
typedef struct vm_bind {
  int kind;    /* VM_BIND_... */
  ms_type *kt;
  int index;   /* mode or transition */
  int var;     /* algebraic: the variable; indicator: the direction */
  struct vm_code *code;
} vm_bind;

/* A code object translated to machine code (native.c): the same contract as vm_exec,
 * but selfp NULL means self is the running component (the kernel's callbacks). */
typedef int (*vm_native_fn)(const vm_code *c, ms_eval *ev, const ms_cid *selfp,
                            const double *x, double *dxdt, vm_val *out);

struct vm_code {
  struct ms_shift_model *rt;
  vm_ins *ins;
  int n, cap;
  double *k; /* constants */
  int nk, capk;
  const void **p; /* pointers: sh_var* (messages), ms_type*, vm_code* */
  int np, capp;
  int nframe, nregs;
  int result;         /* register holding the value (guards, algebraic, indicators) */
  int *temps;         /* frame slots loaded from ms_get_temp at entry */
  int ntemps;
  int *binds;         /* frame slots bound with ms_bind_temp at the end (guards) */
  int nbinds;
  const ms_type *kt;  /* the kernel type (X/STDX fix-up after finalisation) */
  char where[160];    /* "transition a -> b (file:line)" for messages */
  vm_site *sites;     /* OP_CHKF's sources */
  int nsites, capsites;
  vm_code *next;      /* list of all codes of the model */
  vm_native_fn native; /* set by sh_native_build: vm_exec runs it instead */
  int nid;             /* 1 + its number in the generated source, 0: not translated */
};

/* A global link or set used in a synchronisation label: the kernel synchronises through
 * variables of the component, so the type gets a hidden copy ("global NAME") that
 * every write of the global updates, in every component of the type. */
typedef struct sh_mirror {
  int g;     /* global index */
  int type;  /* sh_typedef index */
  int kvar;  /* kernel variable of the copy */
} sh_mirror;

/* A world's scratch: vectors taken by evaluations, reset (not freed) when the evaluation
 * that took them returns, and the array arguments of external calls. It is the data
 * block of the global component (lower.c), so a lowered program is never written while
 * worlds run: each world has its own (a workspace: copied as empty, hashed as nothing). */
typedef struct vm_scratch {
  vm_vec *scr;
  int nscr, capscr, used;
  double *dbuf; /* array arguments of external calls, reset after each call */
  size_t dcap;
} vm_scratch;

/* The scratch of the world ev runs in (NULL if it has none). */
vm_scratch *vm_scratch_of(ms_eval *ev);
/* The global type's data block definition for the scratch. */
ms_data_def vm_scratch_data_def(void);

struct ms_shift_model {
  ms_model *m;
  int owns_m;         /* 0: m is the caller's natives model (ms_shift_lower_options) */
  const sh_ast *ast;
  ms_type **kt;       /* per sh_typedef index (NULL for external types; the C-built
                         type for native ones) */
  int **kv;           /* kernel variable index per [type index][sh var index] */
  int **ke;           /* kernel event index per [type index][sh event index] */
  vm_code **init;     /* per type: non-constant initial values (run at create), or NULL */
  vm_code *codes;     /* every code object */
  sh_ext_fn *fns;     /* per sh_function, in declaration order */
  int nfns;
  void **libs;
  int nlibs;
  ms_semantics sem;
  void *setups;       /* lower.c: the setup lists of the types and the global type */
  sh_mirror *mir;
  int nmir, capmir;
  vm_bind *kbinds;    /* every kernel callback running a code object */
  int nkbinds, capkbinds;
  /* native code (native.c) */
  void *native_lib;
  int native_count, native_total; /* code objects translated, code objects in all */
  double native_build_s;          /* wall seconds the C compiler took */
  char native_error[MS_ERROR_MESSAGE_SIZE]; /* AUTO: why the bytecode runs */
};

/* Runs code c; self is the component it runs for; x/dxdt as given to flows (may be
 * NULL); *out gets register c->result when out is not NULL. 0 or 1 (guards), or < 0
 * after ms_fail. view: 1 when the code runs as the kernel's flow, guard, invariant or
 * indicator of self, whose own values it may then read from ms_eval_own_of (OP_GETSV). */
int vm_run(const vm_code *c, ms_eval *ev, ms_cid self, const double *x, double *dxdt,
           vm_val *out, int view);
static inline int vm_exec(const vm_code *c, ms_eval *ev, ms_cid self, const double *x,
                          double *dxdt, vm_val *out) {
  return vm_run(c, ev, self, x, dxdt, out, 0);
}

/* Runs the initial values code c of the component self just created; the components
 * it creates count as created by self (ms_create_scope_begin: the 1998 order sweeps
 * them before self). */
static inline int vm_run_init(const vm_code *c, ms_eval *ev, ms_cid self) {
  const uint64_t mark = ms_create_scope_begin(ev);
  int r = vm_exec(c, ev, self, NULL, NULL, NULL);
  ms_create_scope_end(ev, self, mark);
  return r;
}

/* Reports the run-time error of instruction pc of c (nil link dereferenced, division by
 * zero) through ms_fail; returns -1. Shared by the interpreter and native code. */
int vm_fail_at(const vm_code *c, ms_eval *ev, int pc);
/* SHIFT's built-in functions of one and two arguments (b: SH_B_...). */
double vm_builtin1(int b, double a);
double vm_builtin2(int b, double a, double c);
/* The scratch-free write of a link or a set element (OP_WLINK, OP_WSADD, OP_WSREM). */
ms_status vm_write_ref(ms_eval *ev, int op, ms_cid cid, int k, vm_val b);

/* Compilation (vm.c). Contexts: */
typedef enum vm_ctx_kind {
  VM_CTX_FLOW,   /* one mode's differential equations */
  VM_CTX_ALG,    /* one algebraic definition */
  VM_CTX_GUARD,  /* guard, invariant */
  VM_CTX_NUM,    /* indicator */
  VM_CTX_ACTION, /* define + do of a transition, setup clauses, initial values */
} vm_ctx_kind;

vm_code *vm_code_new(struct ms_shift_model *rt, const sh_typedef *td, const char *where);
/* Compiles the equations of mode md (flow). */
int vm_compile_flow(vm_code *c, const sh_typedef *td, const sh_mode *md, ms_error *err);
/* Compiles expression e as the code's value (algebraic, guard, indicator). md: the
 * mode when known (own variables defined algebraically there are read through the
 * kernel), else NULL. */
int vm_compile_value(vm_code *c, const sh_typedef *td, const sh_mode *md, const sh_expr *e,
                     int nframe, ms_error *err);
/* Appends the ms_bind_temp of a guard's quantifier variables (transition frames). */
void vm_code_set_binds(vm_code *c, const int *slots, int n);
void vm_code_set_temps(vm_code *c, const int *slots, int n);
/* Compiles a block (defines in order, then every right-hand side with old values,
 * then the writes; setup connects last). */
int vm_compile_block(vm_code *c, const sh_typedef *td, const sh_block *b, int nframe,
                     ms_error *err);
/* Compiles the non-constant initial values of td's variables (self = the new one). */
int vm_compile_inits(vm_code *c, const sh_typedef *td, ms_error *err);
/* Compiles the global initialisers and global setup clauses. */
int vm_compile_global_setup(vm_code *c, const sh_ast *ast, ms_error *err);
/* Emits the indicator a - b of the first comparison of guard g's conjunction; returns
 * 0 (none found), else the crossing direction + 1. */
int vm_compile_indicator(vm_code *c, const sh_typedef *td, const sh_expr *g, int nframe,
                         ms_error *err);
/* After ms_model_finalize: kernel variable indices -> continuous slots. */
void vm_code_fixup(vm_code *c);
void vm_code_free(vm_code *c);
/* 1 when e is a constant number/logical/symbol; *v its value. */
int vm_const_value(struct ms_shift_model *rt, const sh_expr *e, double *v);

/* The copy of global g in type td (or an ancestor), or -1. */
int sh_mirror_var(const struct ms_shift_model *rt, const sh_typedef *td, int g);
int sh_kvar(const struct ms_shift_model *rt, const sh_var *v);
int sh_kevent(const struct ms_shift_model *rt, const sh_event *e);

#endif /* MS_SHIFT_VM_H */
