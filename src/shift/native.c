/* SHIFT lowering, optional stage: the bytecode of code objects translated to C, built
 * by the system C compiler into a shared object and loaded, as the 1998 SHIFT compiler
 * turned programs into C (see native.h).
 *
 * The translation is instruction by instruction: each register becomes a local
 * variable, each jump a goto, each instruction the C statement that vm_exec executes
 * for it, with the same operations in the same order on the same doubles. Built with
 * -ffp-contract=off and without -ffast-math, the machine code then computes the same
 * bits as the interpreter (tests/shift/test_native.c checks state hashes). Everything
 * that touches the world goes through a table of the kernel's functions (sh_napi), so
 * the shared object needs no symbol of the program that loads it. Code objects using
 * temporary vectors (set formers, quantifiers, array writes, external calls) and
 * setup-only instructions stay in the interpreter. */
#include "shift/native.h"

#include "shift/child.h"

#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* --------------------------------------------------- the kernel's table -- */

/* Functions the generated code calls. The generated source declares the same
 * structure (napi_decl below); keep the two in the same order. */
typedef struct sh_napi {
  int (*own)(ms_eval *ev, ms_cid self);
  ms_cid (*self)(const ms_eval *ev);
  double (*get_own)(ms_eval *ev, int var);
  double (*get)(ms_eval *ev, ms_cid c, int var);
  ms_cid (*get_link)(ms_eval *ev, ms_cid c, int var);
  int (*live)(ms_eval *ev, ms_cid c);
  ms_cid (*glob)(ms_eval *ev, const vm_code *c);
  ms_cid (*get_temp)(ms_eval *ev, int slot);
  void (*bind_temp)(ms_eval *ev, int slot, ms_cid c);
  double (*rand)(ms_eval *ev);
  double (*b1)(int b, double a);
  double (*b2)(int b, double a, double c);
  int (*wnum)(ms_eval *ev, ms_cid c, int var, double v);
  int (*wref)(ms_eval *ev, const vm_code *c, int op, ms_cid cid, int var, vm_val v);
  int (*create)(ms_eval *ev, const vm_code *c, int k, ms_cid *out);
  int (*runinit)(ms_eval *ev, const vm_code *c, int k, ms_cid self);
  int (*fail)(const vm_code *c, ms_eval *ev, int pc);
} sh_napi;

static int n_own(ms_eval *ev, ms_cid self) { return ms_cid_eq(self, ms_self(ev)); }

static int n_live(ms_eval *ev, ms_cid c) {
  return !ms_cid_is_nil(c) && ms_world_is_alive(ms_eval_world(ev), c);
}

static ms_cid n_glob(ms_eval *ev, const vm_code *c) {
  (void)c;
  return ms_world_global(ms_eval_world(ev));
}

static void n_bind_temp(ms_eval *ev, int slot, ms_cid c) { (void)ms_bind_temp(ev, slot, c); }

static int n_wnum(ms_eval *ev, ms_cid c, int var, double v) {
  return ms_set(ev, c, var, v) == MS_OK ? 0 : -1;
}

static int n_wref(ms_eval *ev, const vm_code *c, int op, ms_cid cid, int var, vm_val v) {
  (void)c;
  return vm_write_ref(ev, op, cid, var, v) == MS_OK ? 0 : -1;
}

static int n_create(ms_eval *ev, const vm_code *c, int k, ms_cid *out) {
  return ms_create(ev, c->p[k], out) == MS_OK ? 0 : -1;
}

static int n_runinit(ms_eval *ev, const vm_code *c, int k, ms_cid self) {
  return vm_run_init(c->p[k], ev, self) < 0 ? -1 : 0;
}

static const sh_napi napi = {
    n_own,       ms_self,     ms_get_own,  ms_get,  ms_get_link, n_live,       n_glob,
    ms_get_temp, n_bind_temp, ms_random, vm_builtin1, vm_builtin2, n_wnum,
    n_wref,      n_create,    n_runinit, vm_fail_at,
};

/* The generated file's own declarations of the types it shares with the kernel. */
static const char napi_decl[] =
    "#include <stdint.h>\n"
    "double pow(double, double);\n"
    "typedef struct ms_cid { uint32_t index; uint32_t gen; } ms_cid;\n"
    "typedef union vm_val { double d; ms_cid c; uint64_t u; } vm_val;\n"
    "typedef struct ms_eval ms_eval;\n"
    "typedef struct ms_eval_own { const double *x; const double *d; } ms_eval_own;\n"
    "#define OWN ((const ms_eval_own *)(const void *)ev)\n"
    "typedef struct vm_code vm_code;\n"
    "typedef struct sh_napi {\n"
    "  int (*own)(ms_eval *, ms_cid);\n"
    "  ms_cid (*self)(const ms_eval *);\n"
    "  double (*get_own)(ms_eval *, int);\n"
    "  double (*get)(ms_eval *, ms_cid, int);\n"
    "  ms_cid (*get_link)(ms_eval *, ms_cid, int);\n"
    "  int (*live)(ms_eval *, ms_cid);\n"
    "  ms_cid (*glob)(ms_eval *, const vm_code *);\n"
    "  ms_cid (*get_temp)(ms_eval *, int);\n"
    "  void (*bind_temp)(ms_eval *, int, ms_cid);\n"
    "  double (*rand)(ms_eval *);\n"
    "  double (*b1)(int, double);\n"
    "  double (*b2)(int, double, double);\n"
    "  int (*wnum)(ms_eval *, ms_cid, int, double);\n"
    "  int (*wref)(ms_eval *, const vm_code *, int, ms_cid, int, vm_val);\n"
    "  int (*create)(ms_eval *, const vm_code *, int, ms_cid *);\n"
    "  int (*runinit)(ms_eval *, const vm_code *, int, ms_cid);\n"
    "  int (*fail)(const vm_code *, ms_eval *, int);\n"
    "} sh_napi;\n"
    "const sh_napi *shn_api;\n"
    "#define A shn_api\n"
    "#define NIL ((ms_cid){0u, 0u})\n\n";

/* ------------------------------------------------------------ the source -- */

typedef struct sbuf {
  char *s;
  size_t n, cap;
  int oom;
} sbuf;

static void put(sbuf *b, const char *fmt, ...) {
  if (b->oom) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int need = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
    va_end(ap);
    if (need < 0) {
      b->oom = 1;
      return;
    }
    if (b->s && b->n + (size_t)need < b->cap) {
      b->n += (size_t)need;
      return;
    }
    size_t cap = b->cap ? b->cap * 2 : 65536;
    while (cap < b->n + (size_t)need + 1) cap *= 2;
    char *ns = realloc(b->s, cap);
    if (!ns) {
      b->oom = 1;
      return;
    }
    b->s = ns;
    b->cap = cap;
  }
}

/* 1 when every instruction of c has a translation. */
static int translatable(const vm_code *c) {
  for (int i = 0; i < c->n; i++) {
    switch (c->ins[i].op) {
      case OP_RET: case OP_K: case OP_NIL: case OP_SELF: case OP_GLOB: case OP_MOV:
      case OP_X: case OP_GETS: case OP_GETSV: case OP_GET: case OP_GETL:
      case OP_ADD: case OP_SUB: case OP_MUL: case OP_DIV: case OP_POW: case OP_NEG:
      case OP_NOT: case OP_XOR: case OP_EQ: case OP_NE: case OP_LT: case OP_GT:
      case OP_LE: case OP_GE: case OP_CEQ: case OP_CNE: case OP_JMP: case OP_JF:
      case OP_JT: case OP_B1: case OP_B2: case OP_RAND: case OP_STDX: case OP_CREATE:
      case OP_RUNINIT: case OP_WNUM: case OP_WLINK: case OP_WSADD: case OP_WSREM:
      case OP_ADDK: case OP_SUBK: case OP_MULK: case OP_DIVK: case OP_RSUBK:
      case OP_RDIVK: case OP_LTK: case OP_GTK: case OP_LEK: case OP_GEK: case OP_EQK:
      case OP_NEK: case OP_GETSD: case OP_XD: case OP_ADDD: case OP_SUBD: case OP_MULD:
      case OP_ADDKD: case OP_SUBKD: case OP_MULKD: case OP_RSUBKD: case OP_NEGD: break;
      case OP_CHKF:
        if (c->ins[i].f) return 0; /* an array value: the interpreter checks it */
        break;
      default: return 0;
    }
  }
  return c->n > 0;
}

/* Constant k of c as C text: an exact hexadecimal literal, or a load for non-finite
 * values (whose bits a literal may not keep). */
static void lit(sbuf *b, const vm_code *c, int k) {
  double v = c->k[k];
  if (isfinite(v)) put(b, "(%a)", v);
  else put(b, "c->k[%d]", k);
}

/* A read of own variable k: from the kernel's view of the running component where the
 * kernel keeps the variable plainly and the entry allows it (flows, guards, invariants,
 * indicators: `view`), else through the kernel's read functions. */
static void own_read(sbuf *b, const vm_code *c, int k) {
  int slot = 0, cat = ms_type_var_direct(c->kt, k, &slot);
  if (cat)
    put(b, "view ? OWN->%s[%d] : ", cat == 1 ? "x" : "d", slot);
  put(b, "(own ? A->get_own(ev, %d) : A->get(ev, self, %d))", k, k);
}

/* The statement of instruction pc. */
static void emit_ins(sbuf *b, const vm_code *c, int pc) {
  const vm_ins *I = &c->ins[pc];
  int d = I->d, a = I->a, r = I->b, k = I->k;
  static const char *bin[] = {"+", "-", "*"};
  static const char *cmp[] = {"==", "!=", "<", ">", "<=", ">="};
  switch (I->op) {
    case OP_RET: put(b, "goto done;"); break;
    case OP_K: put(b, "r%d.d = ", d), lit(b, c, k), put(b, ";"); break;
    case OP_NIL: put(b, "r%d.c = NIL;", d); break;
    case OP_SELF: put(b, "r%d.c = selfp ? self : A->self(ev);", d); break;
    case OP_GLOB: put(b, "r%d.c = A->glob(ev, c);", d); break;
    case OP_MOV: put(b, "r%d = r%d;", d, a); break;
    case OP_X: put(b, "r%d.d = x[%d];", d, k); break;
    case OP_GETS:
    case OP_GETSV: put(b, "r%d.d = ", d), own_read(b, c, k), put(b, ";"); break;
    case OP_GET:
    case OP_GETL:
      put(b, "if (!A->live(ev, r%d.c)) return A->fail(c, ev, %d); ", a, pc);
      if (I->op == OP_GET) put(b, "r%d.d = A->get(ev, r%d.c, %d);", d, a, k);
      else put(b, "r%d.c = A->get_link(ev, r%d.c, %d);", d, a, k);
      break;
    case OP_ADD: case OP_SUB: case OP_MUL:
      put(b, "r%d.d = r%d.d %s r%d.d;", d, a, bin[I->op - OP_ADD], r);
      break;
    case OP_DIV:
      put(b, "if (r%d.d == 0.0) return A->fail(c, ev, %d); r%d.d = r%d.d / r%d.d;", r, pc, d, a, r);
      break;
    case OP_POW: put(b, "r%d.d = pow(r%d.d, r%d.d);", d, a, r); break;
    case OP_ADDK: case OP_SUBK: case OP_MULK: case OP_DIVK:
      put(b, "r%d.d = r%d.d %s ", d, a, I->op == OP_DIVK ? "/" : bin[I->op - OP_ADDK]);
      lit(b, c, k), put(b, ";");
      break;
    case OP_RSUBK: put(b, "r%d.d = ", d), lit(b, c, k), put(b, " - r%d.d;", a); break;
    case OP_RDIVK:
      put(b, "if (r%d.d == 0.0) return A->fail(c, ev, %d); r%d.d = ", a, pc, d);
      lit(b, c, k), put(b, " / r%d.d;", a);
      break;
    case OP_GETSD: put(b, "dxdt[%d] = ", d), own_read(b, c, k), put(b, ";"); break;
    case OP_XD: put(b, "dxdt[%d] = x[%d];", d, k); break;
    case OP_ADDD: case OP_SUBD: case OP_MULD:
      put(b, "dxdt[%d] = r%d.d %s r%d.d;", d, a, bin[I->op - OP_ADDD], r);
      break;
    case OP_ADDKD: case OP_SUBKD: case OP_MULKD:
      put(b, "dxdt[%d] = r%d.d %s ", d, a, bin[I->op - OP_ADDKD]), lit(b, c, k), put(b, ";");
      break;
    case OP_RSUBKD: put(b, "dxdt[%d] = ", d), lit(b, c, k), put(b, " - r%d.d;", a); break;
    case OP_NEGD: put(b, "dxdt[%d] = -r%d.d;", d, a); break;
    case OP_CHKF: /* x - x is 0 exactly for every finite x, NaN for infinities and NaN */
      put(b, "if (!(r%d.d - r%d.d == 0.0)) return A->fail(c, ev, %d);", a, a, pc);
      break;
    case OP_LTK: case OP_GTK: case OP_LEK: case OP_GEK: case OP_EQK: case OP_NEK: {
      static const char *ck[] = {"<", ">", "<=", ">=", "==", "!="};
      put(b, "r%d.d = r%d.d %s ", d, a, ck[I->op - OP_LTK]), lit(b, c, k), put(b, ";");
      break;
    }
    case OP_NEG: put(b, "r%d.d = -r%d.d;", d, a); break;
    case OP_NOT: put(b, "r%d.d = r%d.d == 0.0;", d, a); break;
    case OP_XOR: put(b, "r%d.d = (r%d.d != 0.0) != (r%d.d != 0.0);", d, a, r); break;
    case OP_EQ: case OP_NE: case OP_LT: case OP_GT: case OP_LE: case OP_GE:
      put(b, "r%d.d = r%d.d %s r%d.d;", d, a, cmp[I->op - OP_EQ], r);
      break;
    case OP_CEQ:
    case OP_CNE: /* a dead component reads as nil */
      put(b, "{ ms_cid p = r%d.c, q = r%d.c; if (p.gen && !A->live(ev, p)) p = NIL; "
             "if (q.gen && !A->live(ev, q)) q = NIL; "
             "r%d.d = %s(p.index == q.index && p.gen == q.gen); }",
          a, r, d, I->op == OP_CEQ ? "" : "!");
      break;
    case OP_JMP: put(b, "goto L%d;", k); break;
    case OP_JF: put(b, "if (r%d.d == 0.0) goto L%d;", a, k); break;
    case OP_JT: put(b, "if (r%d.d != 0.0) goto L%d;", a, k); break;
    case OP_B1: put(b, "r%d.d = A->b1(%d, r%d.d);", d, k, a); break;
    case OP_B2: put(b, "r%d.d = A->b2(%d, r%d.d, r%d.d);", d, k, a, r); break;
    case OP_RAND: put(b, "r%d.d = A->rand(ev);", d); break;
    case OP_STDX: put(b, "dxdt[%d] = r%d.d;", k, a); break;
    case OP_CREATE:
      put(b, "{ ms_cid n; if (A->create(ev, c, %d, &n)) return -1; r%d.c = n; }", k, d);
      break;
    case OP_RUNINIT: put(b, "if (A->runinit(ev, c, %d, r%d.c)) return -1;", k, a); break;
    case OP_WNUM:
      put(b, "if (!A->live(ev, r%d.c)) return A->fail(c, ev, %d); "
             "if (A->wnum(ev, r%d.c, %d, r%d.d)) return -1;", a, pc, a, k, r);
      break;
    case OP_WLINK: case OP_WSADD: case OP_WSREM:
      put(b, "if (!A->live(ev, r%d.c)) return A->fail(c, ev, %d); "
             "if (A->wref(ev, c, %d, r%d.c, %d, r%d)) return -1;", a, pc, I->op, a, k, r);
      break;
    default: put(b, "return A->fail(c, ev, %d);", pc); break; /* not reached */
  }
}

/* Registers instruction i reads or writes, as a bit per register in used[]. */
static void mark_regs(const vm_code *c, unsigned char *used) {
  for (int i = 0; i < c->n; i++) {
    const vm_ins *I = &c->ins[i];
    used[I->d] = used[I->a] = used[I->b] = 1;
  }
  for (int i = 0; i < c->ntemps; i++) used[c->temps[i]] = 1;
  for (int i = 0; i < c->nbinds; i++) used[c->binds[i]] = 1;
  if (c->result >= 0) used[c->result] = 1;
  for (int i = 0; i < c->nframe; i++) used[i] = 1;
}

/* Kernel-signature entries of the code: what lower.c's cb_* do around vm_exec, with self
 * the running component. */
static void emit_entries(sbuf *b, int id, unsigned kinds) {
  for (int k = 0; k <= VM_BIND_ACTION; k++) {
    if (!(kinds & (1u << k))) continue;
    switch (k) {
      case VM_BIND_FLOW:
        put(b, "int shk_%d_%d(ms_eval *ev, const double *x, double *dxdt, void *u) {\n"
               "  return body_%d(u, ev, 0, x, dxdt, 0, 1) < 0 ? -1 : 0;\n}\n", id, k, id);
        break;
      case VM_BIND_ALG:
      case VM_BIND_IND:
        put(b, "int shk_%d_%d(ms_eval *ev, double *value, void *u) {\n"
               "  vm_val o; o.u = 0;\n  int rc = body_%d(u, ev, 0, 0, 0, &o, %d);\n"
               "  *value = o.d;\n  return rc < 0 ? -1 : 0;\n}\n", id, k, id, k == VM_BIND_IND);
        break;
      case VM_BIND_INV:
      case VM_BIND_GUARD:
        put(b, "int shk_%d_%d(ms_eval *ev, void *u) { return body_%d(u, ev, 0, 0, 0, 0, 1); }\n", id,
            k, id);
        break;
      default:
        put(b, "int shk_%d_%d(ms_eval *ev, void *u) {\n"
               "  return body_%d(u, ev, 0, 0, 0, 0, 0) < 0 ? -1 : 0;\n}\n", id, k, id);
        break;
    }
  }
  put(b, "\n");
}

static void emit_fn(sbuf *b, const vm_code *c, int id, unsigned kinds) {
  /* registers are 16-bit fields: a byte per possible register, off the stack */
  unsigned char *used = calloc((size_t)1 << 16, 1), *target = calloc((size_t)c->n + 1, 1);
  if (!used || !target) {
    free(used);
    free(target);
    b->oom = 1;
    return;
  }
  mark_regs(c, used);
  int uses_self = 0;
  for (int i = 0; i < c->n; i++) {
    const vm_ins *I = &c->ins[i];
    if (I->op == OP_JMP || I->op == OP_JF || I->op == OP_JT) target[I->k] = 1;
    if (I->op == OP_GETS || I->op == OP_GETSV || I->op == OP_GETSD || I->op == OP_SELF)
      uses_self = 1;
  }
  put(b, "static inline int body_%d(const vm_code *c, ms_eval *ev, const ms_cid *selfp, "
         "const double *x, double *dxdt, vm_val *out, const int view) {\n", id);
  for (int i = 0; i < (1 << 16); i++)
    if (used[i]) put(b, "  vm_val r%d; r%d.u = 0;\n", i, i);
  /* selfp NULL: self is the running component, looked up only if needed */
  if (uses_self)
    put(b, "  const int own = !selfp || A->own(ev, *selfp);\n"
           "  ms_cid self = NIL;\n"
           "  if (selfp) self = *selfp;\n");
  for (int i = 0; i < c->ntemps; i++)
    put(b, "  r%d.c = A->get_temp(ev, %d);\n", c->temps[i], c->temps[i]);
  for (int i = 0; i < c->n; i++) {
    if (target[i]) put(b, "L%d:;\n", i);
    put(b, "  "), emit_ins(b, c, i), put(b, "\n");
  }
  put(b, "done:\n");
  for (int i = 0; i < c->nbinds; i++) put(b, "  A->bind_temp(ev, %d, r%d.c);\n", c->binds[i], c->binds[i]);
  if (c->result >= 0)
    put(b, "  if (out) { *out = r%d; return 0; }\n  return r%d.d != 0.0;\n}\n\n", c->result,
        c->result);
  else
    put(b, "  return 0;\n}\n\n");
  put(b, "int shn_%d(const vm_code *c, ms_eval *ev, const ms_cid *selfp, const double *x, "
         "double *dxdt, vm_val *out) {\n  return body_%d(c, ev, selfp, x, dxdt, out, 0);\n}\n", id,
      id);
  emit_entries(b, id, kinds);
  free(used);
  free(target);
}

/* The kinds of kernel callback running c, a bit per VM_BIND_. */
static unsigned kinds_of(const ms_shift_model *rt, const vm_code *c) {
  unsigned m = 0;
  for (int i = 0; i < rt->nkbinds; i++)
    if (rt->kbinds[i].code == c) m |= 1u << rt->kbinds[i].kind;
  return m;
}

/* Points each kernel callback running a translated code at its entry in lib. */
static void rebind(ms_shift_model *rt, void *lib) {
  for (int i = 0; i < rt->nkbinds; i++) {
    const vm_bind *k = &rt->kbinds[i];
    if (!k->code->native) continue;
    char name[48];
    snprintf(name, sizeof name, "shk_%d_%d", k->code->nid - 1, k->kind);
    void *f = dlsym(lib, name);
    if (!f) continue; /* the code still runs natively, through vm_exec */
    ms_flow_fn ff;
    ms_alg_fn fa;
    ms_guard_fn fg;
    ms_indicator_fn fi;
    ms_action_fn fx;
    void *u = k->code;
    switch (k->kind) {
      case VM_BIND_FLOW: memcpy(&ff, &f, sizeof f), ms_mode_set_flow(k->kt, k->index, ff, u); break;
      case VM_BIND_ALG:
        memcpy(&fa, &f, sizeof f), ms_mode_add_algebraic(k->kt, k->index, k->var, fa, u);
        break;
      case VM_BIND_INV:
        memcpy(&fg, &f, sizeof f), ms_mode_set_invariant(k->kt, k->index, fg, u);
        break;
      case VM_BIND_GUARD: memcpy(&fg, &f, sizeof f), ms_trans_set_guard(k->kt, k->index, fg, u); break;
      case VM_BIND_IND:
        memcpy(&fi, &f, sizeof f);
        ms_trans_set_indicator(k->kt, k->index, fi, u, (ms_crossing)k->var);
        break;
      default: memcpy(&fx, &f, sizeof f), ms_trans_set_action(k->kt, k->index, fx, u); break;
    }
  }
}

/* --------------------------------------------------------- the compiler -- */

#define SH_CC_MAX_WALL 120.0 /* [s] the compiler's default wall-clock limit */

/* Runs argv (stdout to /dev/null, stderr to errpath) in its own process group under
 * the wall-clock limit wall_s: *res says how it ended. */
static ms_status run(char *const argv[], const char *errpath, double wall_s,
                     sh_child_result *res, ms_error *err) {
  int fd = open(errpath, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) return ms_error_set(err, MS_ERR_IO, "cannot write %s: %s", errpath, strerror(errno));
  sh_child_spec spec = {argv, -1, fd, 0, 0, wall_s, 0, 0};
  ms_status st = sh_child_run(&spec, res, err);
  close(fd);
  return st;
}

/* The first line of file path, for messages. */
static void first_line(const char *path, char *out, size_t n) {
  out[0] = '\0';
  FILE *f = fopen(path, "r");
  if (!f) return;
  if (fgets(out, (int)n, f)) out[strcspn(out, "\n")] = '\0';
  fclose(f);
}

static int write_file(const char *path, const sbuf *b) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  int ok = fwrite(b->s, 1, b->n, f) == b->n;
  return (fclose(f) == 0 && ok) ? 0 : -1;
}

ms_status sh_native_build(ms_shift_model *rt, const sh_native_options *opt, ms_error *err) {
  sh_native_options o = opt ? *opt : (sh_native_options){0};
  double wall = SH_CC_MAX_WALL;
  ms_status tst = sh_child_timeout(SH_CC_MAX_WALL, &wall, err);
  if (tst) return tst;
  const char *ccname = o.cc && *o.cc ? o.cc : getenv("MS_SHIFT_CC");
  if (!ccname || !*ccname) ccname = "cc";
  sbuf b = {0};
  put(&b, "%s", napi_decl);
  int n = 0, total = 0;
  for (vm_code *c = rt->codes; c; c = c->next, total++)
    if (translatable(c)) {
      c->nid = n + 1;
      emit_fn(&b, c, n++, kinds_of(rt, c));
    }
  rt->native_total = total;
  rt->native_count = 0;
  if (b.oom) {
    free(b.s);
    return ms_error_set(err, MS_ERR_NOMEM, "native code: out of memory");
  }
  if (o.emit && write_file(o.emit, &b)) {
    free(b.s);
    return ms_error_set(err, MS_ERR_IO, "native code: cannot write %s: %s", o.emit,
                        strerror(errno));
  }
  if (n == 0) {
    free(b.s);
    return MS_OK;
  }
  const char *tmp = getenv("TMPDIR");
  char dir[512], src[600], so[600], log[600];
  snprintf(dir, sizeof dir, "%s/mobshift-native-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(dir)) {
    free(b.s);
    return ms_error_set(err, MS_ERR_IO, "native code: cannot make a directory in %s: %s",
                        tmp && *tmp ? tmp : "/tmp", strerror(errno));
  }
  snprintf(src, sizeof src, "%s/shift.c", dir);
  snprintf(so, sizeof so, "%s/shift.so", dir);
  snprintf(log, sizeof log, "%s/cc.log", dir);
  ms_status st = MS_OK;
  if (write_file(src, &b)) {
    st = ms_error_set(err, MS_ERR_IO, "native code: cannot write %s", src);
    goto out;
  }
  /* the compiler word may carry options ("gcc -m64"): split on spaces */
  char ccbuf[256];
  snprintf(ccbuf, sizeof ccbuf, "%s", ccname);
  char *argv[40];
  int ac = 0;
  for (char *t = strtok(ccbuf, " "); t && ac < 24; t = strtok(NULL, " ")) argv[ac++] = t;
  static char f1[] = "-O2", f2[] = "-std=c11", f3[] = "-fPIC", f4[] = "-shared",
              f5[] = "-ffp-contract=off", f6[] = "-fno-fast-math", f7[] = "-w", f8[] = "-o",
              f9[] = "-lm";
  char *fl[] = {f1, f2, f3, f4, f5, f6, f7, f8, so, src, f9};
  for (size_t i = 0; i < sizeof fl / sizeof *fl; i++) argv[ac++] = fl[i];
  argv[ac] = NULL;
  sh_child_result res;
  ms_error rerr;
  if (run(argv, log, wall, &res, &rerr) != MS_OK) {
    st = ms_error_set(err, MS_ERR_IO, "native code: '%s' could not be run: %s", ccname,
                      rerr.message);
    goto out;
  }
  rt->native_build_s = res.wall_s;
  if (res.end == SH_CHILD_TIMED_OUT) {
    st = ms_error_set(err, MS_ERR_LIMIT,
                      "native code: '%s' did not finish in %.3g s (its process group was "
                      "killed; %s sets the limit)",
                      ccname, wall, SH_CHILD_TIMEOUT_ENV);
    goto out;
  }
  if (res.end != SH_CHILD_EXITED || res.exit_code != 0) {
    char line[256];
    first_line(log, line, sizeof line);
    const char *how = res.end == SH_CHILD_NOT_RUN ? "could not be run" : "failed";
    if (res.end == SH_CHILD_SIGNALLED) how = "was killed by a signal";
    st = ms_error_set(err, MS_ERR_IO, "native code: '%s' %s%s%s", ccname, how,
                      line[0] && res.end != SH_CHILD_NOT_RUN ? ": " : "",
                      res.end != SH_CHILD_NOT_RUN ? line : "");
    goto out;
  }
  void *lib = dlopen(so, RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    st = ms_error_set(err, MS_ERR_IO, "native code: %s", dlerror());
    goto out;
  }
  const sh_napi **api = (const sh_napi **)dlsym(lib, "shn_api");
  if (!api) {
    dlclose(lib);
    st = ms_error_set(err, MS_ERR_IO, "native code: no table in %s", so);
    goto out;
  }
  *api = &napi;
  for (vm_code *c = rt->codes; c; c = c->next) {
    if (!c->nid) continue; /* not translated */
    char name[32];
    snprintf(name, sizeof name, "shn_%d", c->nid - 1);
    void *f = dlsym(lib, name);
    /* a function pointer from dlsym (POSIX guarantees the conversion) */
    memcpy(&c->native, &f, sizeof f);
    if (c->native) rt->native_count++;
  }
  rt->native_lib = lib;
  rebind(rt, lib);
out:
  free(b.s);
  unlink(src);
  unlink(so); /* mapped: the library stays loaded */
  unlink(log);
  rmdir(dir);
  return st;
}

void sh_native_unload(ms_shift_model *rt) {
  for (vm_code *c = rt->codes; c; c = c->next) c->native = NULL;
  if (rt->native_lib) dlclose(rt->native_lib);
  rt->native_lib = NULL;
}
