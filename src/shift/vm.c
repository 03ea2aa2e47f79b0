/* SHIFT lowering: compiler from the checked AST to register bytecode, and its
 * interpreter (see vm.h). */
#include "shift/vm.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


/* ------------------------------------------------------------ scratch -- */

vm_scratch *vm_scratch_of(ms_eval *ev) {
  ms_world *w = ms_eval_world(ev);
  return ms_world_data(w, ms_world_global(w));
}

static void scratch_free(void *block, void *user) {
  (void)user;
  vm_scratch *s = block;
  for (int i = 0; i < s->nscr; i++) {
    free(s->scr[i].v);
    free(s->scr[i].h);
  }
  free(s->scr);
  free(s->dbuf);
}

/* A copy of a workspace is an empty one (the kernel zeroes the block). */
static int scratch_copy(void *dst, const void *src, void *user) {
  (void)dst;
  (void)src;
  (void)user;
  return 0;
}

static uint64_t scratch_hash(uint64_t h, const void *block, void *user) {
  (void)block;
  (void)user;
  return h;
}

ms_data_def vm_scratch_data_def(void) {
  ms_data_def d = {sizeof(vm_scratch), NULL, scratch_copy, scratch_free, scratch_hash, NULL};
  return d;
}

static int vnew(vm_scratch *rt) {
  if (!rt) return -1;
  if (rt->used == rt->nscr) {
    if (rt->nscr == rt->capscr) {
      int cap = rt->capscr ? 2 * rt->capscr : 16;
      vm_vec *s = realloc(rt->scr, (size_t)cap * sizeof *s);
      if (!s) return -1;
      rt->scr = s;
      rt->capscr = cap;
    }
    rt->scr[rt->nscr++] = (vm_vec){NULL, 0, 0, NULL, 0, 0};
  }
  rt->scr[rt->used].n = 0;
  rt->scr[rt->used].hn = 0;
  return rt->used++;
}

static int vpush(vm_vec *v, vm_val x) {
  if (v->n == v->cap) {
    uint32_t cap = v->cap ? 2 * v->cap : 8;
    vm_val *p = realloc(v->v, cap * sizeof *p);
    if (!p) return -1;
    v->v = p;
    v->cap = cap;
  }
  v->v[v->n++] = x;
  return 0;
}

/* Below this size membership is a scan; above, an index (a set former of N members
 * would otherwise cost N^2 / 2 comparisons). */
#define VM_INDEX_MIN 32u

static uint32_t vslot(uint64_t u, uint32_t mask) {
  u ^= u >> 33; /* splitmix64's finaliser */
  u *= 0xff51afd7ed558ccdULL;
  u ^= u >> 33;
  return (uint32_t)u & mask;
}

/* Brings v's index up to its n elements: 0, or -1 without memory (then scan). */
static int vindex(vm_vec *v) {
  if (v->hn == 0 || v->hn > v->n || 2u * v->n > v->hcap) {
    uint32_t cap = 64;
    while (cap < 4u * v->n && cap < (1u << 31)) cap *= 2;
    /* grown, or shrunk when a reuse of the vector is much smaller (the table is cleared
     * at each rebuild); kept otherwise, so warm evaluations do not allocate */
    if (v->hcap < cap || v->hcap > 16u * cap) {
      uint32_t *h = realloc(v->h, cap * sizeof *h);
      if (!h) return -1;
      v->h = h;
      v->hcap = cap;
    }
    memset(v->h, 0, v->hcap * sizeof *v->h);
    v->hn = 0;
  }
  const uint32_t mask = v->hcap - 1;
  for (; v->hn < v->n; v->hn++) {
    uint32_t i = vslot(v->v[v->hn].u, mask);
    while (v->h[i]) i = (i + 1) & mask;
    v->h[i] = v->hn + 1;
  }
  return 0;
}

static int vhas(vm_vec *v, vm_val x) {
  if (v->n >= VM_INDEX_MIN && vindex(v) == 0) {
    const uint32_t mask = v->hcap - 1;
    for (uint32_t i = vslot(x.u, mask); v->h[i]; i = (i + 1) & mask)
      if (v->v[v->h[i] - 1].u == x.u) return 1;
    return 0;
  }
  for (uint32_t i = 0; i < v->n; i++)
    if (v->v[i].u == x.u) return 1;
  return 0;
}

/* A new scratch vector with the components of t and its subtypes (components(T)), or
 * -1 without memory. */
static int vcomponents(vm_scratch *rt, ms_eval *ev, const ms_type *t) {
  int vi = vnew(rt);
  if (vi < 0) return -1;
  size_t n = ms_components_count(ev, t);
  vm_vec *v = &rt->scr[vi];
  if (n > v->cap) { /* grows while warming up only */
    vm_val *p = realloc(v->v, n * sizeof *p);
    if (!p) return -1;
    v->v = p;
    v->cap = (uint32_t)n;
  }
  /* the cells are 8-byte unions holding an ms_cid: the list is written in place */
  _Static_assert(sizeof(vm_val) == sizeof(ms_cid), "vm_val holds an ms_cid exactly");
  v->n = (uint32_t)ms_components_list(ev, t, (ms_cid *)(void *)v->v, n);
  v->hn = 0;
  return vi;
}

/* ---------------------------------------------------------- interpreter -- */

double vm_builtin1(int b, double a) {
  switch (b) {
    case SH_B_EXP: return exp(a);
    case SH_B_LN: return log(a);
    case SH_B_LOG10: return log10(a);
    case SH_B_SIN: return sin(a);
    case SH_B_COS: return cos(a);
    case SH_B_TAN: return tan(a);
    case SH_B_ASIN: return asin(a);
    case SH_B_ACOS: return acos(a);
    case SH_B_ATAN: return atan(a);
    case SH_B_SQRT: return sqrt(a);
    case SH_B_ABS: return fabs(a);
    case SH_B_FLOOR: return floor(a);
    case SH_B_TRUNC: return trunc(a);
    case SH_B_ROUND: return round(a);
    case SH_B_SIGNUM: return a > 0 ? 1.0 : a < 0 ? -1.0 : 0.0;
    default: return a;
  }
}

double vm_builtin2(int b, double a, double c) {
  switch (b) {
    case SH_B_ATAN2: return atan2(a, c);
    case SH_B_POW: return pow(a, c);
    case SH_B_MAX: return a >= c ? a : c;
    case SH_B_MIN: return a <= c ? a : c;
    default: return a;
  }
}

typedef double (*fn0)(void);
typedef double (*fn1)(double);
typedef double (*fn2)(double, double);
typedef double (*fn3)(double, double, double);
typedef double (*fn4)(double, double, double, double);
typedef double (*fn5)(double, double, double, double, double);
typedef double (*fn6)(double, double, double, double, double, double);

#define CALL(T, ...)              \
  do {                            \
    T g;                          \
    memcpy(&g, &f->fp, sizeof g); \
    return g(__VA_ARGS__);        \
  } while (0)

typedef const double *cdp;
typedef double (*fA)(cdp, size_t);
typedef double (*fAD)(cdp, size_t, double);
typedef double (*fDA)(double, cdp, size_t);
typedef double (*fAA)(cdp, size_t, cdp, size_t);
typedef double (*fADD)(cdp, size_t, double, double);
typedef double (*fDAD)(double, cdp, size_t, double);
typedef double (*fAAD)(cdp, size_t, cdp, size_t, double);
typedef double (*fDDA)(double, double, cdp, size_t);
typedef double (*fADA)(cdp, size_t, double, cdp, size_t);
typedef double (*fDAA)(double, cdp, size_t, cdp, size_t);
typedef double (*fAAA)(cdp, size_t, cdp, size_t, cdp, size_t);

/* Calls an external function: numbers as double, arrays as (const double *, size_t).
 * p[i], n[i]: the array arguments. dlsym gives an object pointer; memcpy turns it into
 * a function pointer without the conversion ISO C does not define. */
static double call_ext(const sh_ext_fn *f, const vm_val *a, cdp *p, const size_t *n) {
  if (!f->shape) switch (f->nparams) {
      case 0: CALL(fn0, );
      case 1: CALL(fn1, a[0].d);
      case 2: CALL(fn2, a[0].d, a[1].d);
      case 3: CALL(fn3, a[0].d, a[1].d, a[2].d);
      case 4: CALL(fn4, a[0].d, a[1].d, a[2].d, a[3].d);
      case 5: CALL(fn5, a[0].d, a[1].d, a[2].d, a[3].d, a[4].d);
      default: CALL(fn6, a[0].d, a[1].d, a[2].d, a[3].d, a[4].d, a[5].d);
    }
  switch (f->nparams * 8 + (int)f->shape) {
    case 8 + 1: CALL(fA, p[0], n[0]);
    case 16 + 1: CALL(fAD, p[0], n[0], a[1].d);
    case 16 + 2: CALL(fDA, a[0].d, p[1], n[1]);
    case 16 + 3: CALL(fAA, p[0], n[0], p[1], n[1]);
    case 24 + 1: CALL(fADD, p[0], n[0], a[1].d, a[2].d);
    case 24 + 2: CALL(fDAD, a[0].d, p[1], n[1], a[2].d);
    case 24 + 3: CALL(fAAD, p[0], n[0], p[1], n[1], a[2].d);
    case 24 + 4: CALL(fDDA, a[0].d, a[1].d, p[2], n[2]);
    case 24 + 5: CALL(fADA, p[0], n[0], a[1].d, p[2], n[2]);
    case 24 + 6: CALL(fDAA, a[0].d, p[1], n[1], p[2], n[2]);
    default: CALL(fAAA, p[0], n[0], p[1], n[1], p[2], n[2]);
  }
}

/* A vector register's storage: the run's scratch (S), taken when it made the vector. */
#define VEC(reg) (&S->scr[(reg).u])
/* The run's scratch, taken at its first use (mark: the vectors to give back on return). */
#define WS (S ? S : (S = scratch_enter(ev, &mark)))

static vm_scratch *scratch_enter(ms_eval *ev, int *mark) {
  vm_scratch *s = vm_scratch_of(ev);
  if (s) *mark = s->used;
  return s;
}

/* Link and set writes shared by the reset ops and the global copies. */
ms_status vm_write_ref(ms_eval *ev, int op, ms_cid cid, int k, vm_val b) {
  ms_status st = MS_OK;
  vm_scratch *S = NULL; /* the vector operands were made by the caller's run */
  switch (op) {
    case OP_WLINK: return ms_set_link(ev, cid, k, b.c);
    case OP_WSADD: return ms_set_add(ev, cid, k, b.c);
    case OP_WSREM: return ms_set_remove(ev, cid, k, b.c);
    case OP_WSETV:
    case OP_WSADDV:
    case OP_WSREMV: {
      if (!S) S = vm_scratch_of(ev);
      const vm_vec *v = VEC(b);
      if (op == OP_WSETV) st = ms_set_clear(ev, cid, k);
      for (uint32_t i = 0; st == MS_OK && i < v->n; i++)
        st = op == OP_WSREMV ? ms_set_remove(ev, cid, k, v->v[i].c)
                             : ms_set_add(ev, cid, k, v->v[i].c);
      return st;
    }
    default: return MS_OK;
  }
}

int vm_fail_at(const vm_code *c, ms_eval *ev, int pc) {
  const vm_ins *I = &c->ins[pc];
  switch (I->op) {
    case OP_GET:
    case OP_GETL:
    case OP_GETSET:
    case OP_GETARR: {
      const sh_var *v = c->p[I->b];
      ms_fail(ev, MS_ERR_NIL, "nil link dereferenced reading '%s' in %s", v->name, c->where);
      break;
    }
    case OP_DIV:
    case OP_RDIVK: ms_fail(ev, MS_ERR_RUNTIME, "division by zero in %s", c->where); break;
    case OP_CHKF: {
      const vm_site *s = &c->sites[I->k];
      ms_fail(ev, MS_ERR_NONFINITE,
              "%s:%d:%d: the value for '%s' is not a finite number (an infinity or NaN) in %s",
              s->file, s->line, s->col, s->var, c->where);
      break;
    }
    default:
      if (I->op >= OP_WNUM && I->op <= OP_WARR1)
        ms_fail(ev, MS_ERR_NIL, "nil link dereferenced in a reset in %s", c->where);
      break;
  }
  return -1;
}

int vm_run(const vm_code *c, ms_eval *ev, ms_cid self, const double *x, double *dxdt,
           vm_val *out, int view) {
  if (c->native) return c->native(c, ev, &self, x, dxdt, out);
  vm_val r[VM_MAX_REGS];
  const ms_shift_model *rt = c->rt;
  vm_scratch *S = NULL; /* the world's scratch, taken at the first vector (WS) */
  int mark = 0, rc = 0;
  if (c->nframe) memset(r, 0, (size_t)c->nframe * sizeof *r);
  for (int i = 0; i < c->ntemps; i++) r[c->temps[i]].c = ms_get_temp(ev, c->temps[i]);
  const vm_ins *ins = c->ins;
  const double *K = c->k;
  /* Reads of self skip the handle check when self is the running component (it is not
   * for the initialisers of a component being created). */
  const int own = ms_cid_eq(self, ms_self(ev));
  for (const vm_ins *I = ins;; I++) {
    switch (I->op) {
      case OP_RET: goto done;
      case OP_K: r[I->d].d = K[I->k]; break;
      case OP_NIL: r[I->d].c = MS_NIL; break;
      case OP_SELF: r[I->d].c = self; break;
      case OP_GLOB:
        r[I->d].c = ms_world_global(ms_eval_world(ev));
        break;
      case OP_MOV: r[I->d] = r[I->a]; break;
      case OP_X: r[I->d].d = x[I->k]; break;
      case OP_GETS: r[I->d].d = own ? ms_get_own(ev, I->k) : ms_get(ev, self, I->k); break;
      case OP_GETSV:
        if (view) r[I->d].d = I->f == 1 ? ms_eval_own_of(ev)->x[I->b] : ms_eval_own_of(ev)->d[I->b];
        else r[I->d].d = own ? ms_get_own(ev, I->k) : ms_get(ev, self, I->k);
        break;
      case OP_GET:
      case OP_GETL:
      case OP_GETSET:
      case OP_GETARR: {
        ms_cid cid = r[I->a].c;
        if (ms_cid_is_nil(cid) || !ms_world_is_alive(ms_eval_world(ev), cid)) {
          rc = vm_fail_at(c, ev, (int)(I - ins));
          goto done;
        }
        if (I->op == OP_GET) {
          r[I->d].d = ms_get(ev, cid, I->k);
        } else if (I->op == OP_GETL) {
          r[I->d].c = ms_get_link(ev, cid, I->k);
        } else {
          int vi = vnew(WS);
          if (vi < 0) goto nomem;
          size_t n = I->op == OP_GETSET ? ms_set_size(ev, cid, I->k) : ms_array_size(ev, cid, I->k);
          for (size_t i = 0; i < n; i++) {
            vm_val e;
            if (I->op == OP_GETSET) e.c = ms_set_member(ev, cid, I->k, i);
            else e.d = ms_array_get(ev, cid, I->k, i);
            if (vpush(&S->scr[vi], e)) goto nomem;
          }
          r[I->d].u = (uint64_t)vi;
        }
        break;
      }
      case OP_ADD: r[I->d].d = r[I->a].d + r[I->b].d; break;
      case OP_SUB: r[I->d].d = r[I->a].d - r[I->b].d; break;
      case OP_MUL: r[I->d].d = r[I->a].d * r[I->b].d; break;
      case OP_DIV:
        if (r[I->b].d == 0.0) {
          rc = vm_fail_at(c, ev, (int)(I - ins));
          goto done;
        }
        r[I->d].d = r[I->a].d / r[I->b].d;
        break;
      case OP_POW: r[I->d].d = pow(r[I->a].d, r[I->b].d); break;
      case OP_ADDK: r[I->d].d = r[I->a].d + K[I->k]; break;
      case OP_SUBK: r[I->d].d = r[I->a].d - K[I->k]; break;
      case OP_MULK: r[I->d].d = r[I->a].d * K[I->k]; break;
      case OP_DIVK: r[I->d].d = r[I->a].d / K[I->k]; break;
      case OP_RSUBK: r[I->d].d = K[I->k] - r[I->a].d; break;
      case OP_RDIVK:
        if (r[I->a].d == 0.0) {
          rc = vm_fail_at(c, ev, (int)(I - ins));
          goto done;
        }
        r[I->d].d = K[I->k] / r[I->a].d;
        break;
      case OP_GETSD: dxdt[I->d] = own ? ms_get_own(ev, I->k) : ms_get(ev, self, I->k); break;
      case OP_XD: dxdt[I->d] = x[I->k]; break;
      case OP_ADDD: dxdt[I->d] = r[I->a].d + r[I->b].d; break;
      case OP_SUBD: dxdt[I->d] = r[I->a].d - r[I->b].d; break;
      case OP_MULD: dxdt[I->d] = r[I->a].d * r[I->b].d; break;
      case OP_ADDKD: dxdt[I->d] = r[I->a].d + K[I->k]; break;
      case OP_SUBKD: dxdt[I->d] = r[I->a].d - K[I->k]; break;
      case OP_MULKD: dxdt[I->d] = r[I->a].d * K[I->k]; break;
      case OP_RSUBKD: dxdt[I->d] = K[I->k] - r[I->a].d; break;
      case OP_NEGD: dxdt[I->d] = -r[I->a].d; break;
      case OP_LTK: r[I->d].d = r[I->a].d < K[I->k]; break;
      case OP_GTK: r[I->d].d = r[I->a].d > K[I->k]; break;
      case OP_LEK: r[I->d].d = r[I->a].d <= K[I->k]; break;
      case OP_GEK: r[I->d].d = r[I->a].d >= K[I->k]; break;
      case OP_EQK: r[I->d].d = r[I->a].d == K[I->k]; break;
      case OP_NEK: r[I->d].d = r[I->a].d != K[I->k]; break;
      case OP_NEG: r[I->d].d = -r[I->a].d; break;
      case OP_NOT: r[I->d].d = r[I->a].d == 0.0; break;
      case OP_XOR: r[I->d].d = (r[I->a].d != 0.0) != (r[I->b].d != 0.0); break;
      case OP_EQ: r[I->d].d = r[I->a].d == r[I->b].d; break;
      case OP_NE: r[I->d].d = r[I->a].d != r[I->b].d; break;
      case OP_LT: r[I->d].d = r[I->a].d < r[I->b].d; break;
      case OP_GT: r[I->d].d = r[I->a].d > r[I->b].d; break;
      case OP_LE: r[I->d].d = r[I->a].d <= r[I->b].d; break;
      case OP_GE: r[I->d].d = r[I->a].d >= r[I->b].d; break;
      case OP_CEQ:
      case OP_CNE: {
        ms_world *w = ms_eval_world(ev);
        ms_cid a = r[I->a].c, b = r[I->b].c;
        /* a dead component reads as nil */
        if (!ms_cid_is_nil(a) && !ms_world_is_alive(w, a)) a = MS_NIL;
        if (!ms_cid_is_nil(b) && !ms_world_is_alive(w, b)) b = MS_NIL;
        int eq = ms_cid_eq(a, b);
        r[I->d].d = I->op == OP_CEQ ? eq : !eq;
        break;
      }
      case OP_SEQ:
      case OP_SNE: {
        vm_vec *a = VEC(r[I->a]), *b = VEC(r[I->b]);
        int eq = 1;
        for (uint32_t i = 0; eq && i < a->n; i++) eq = vhas(b, a->v[i]);
        for (uint32_t i = 0; eq && i < b->n; i++) eq = vhas(a, b->v[i]);
        r[I->d].d = I->op == OP_SEQ ? eq : !eq;
        break;
      }
      case OP_JMP: I = ins + I->k - 1; break;
      case OP_JF:
        if (r[I->a].d == 0.0) I = ins + I->k - 1;
        break;
      case OP_JT:
        if (r[I->a].d != 0.0) I = ins + I->k - 1;
        break;
      case OP_B1: r[I->d].d = vm_builtin1(I->k, r[I->a].d); break;
      case OP_B2: r[I->d].d = vm_builtin2(I->k, r[I->a].d, r[I->b].d); break;
      case OP_RAND: r[I->d].d = ms_random(ev); break;
      case OP_VNEW: {
        int vi = vnew(WS);
        if (vi < 0) goto nomem;
        r[I->d].u = (uint64_t)vi;
        break;
      }
      case OP_VPUSH:
        if (vpush(VEC(r[I->d]), r[I->a])) goto nomem;
        break;
      case OP_VPUSHU:
        if (!vhas(VEC(r[I->d]), r[I->a]) && vpush(VEC(r[I->d]), r[I->a])) goto nomem;
        break;
      case OP_VUNION:
      case OP_VINTER:
      case OP_VDIFF: {
        int vi = vnew(WS);
        if (vi < 0) goto nomem;
        vm_val av = r[I->a], bv = r[I->b];
        for (uint32_t i = 0; i < VEC(av)->n; i++) {
          vm_val e = VEC(av)->v[i];
          int inb = vhas(VEC(bv), e);
          if ((I->op == OP_VINTER && !inb) || (I->op == OP_VDIFF && inb)) continue;
          if (!vhas(&S->scr[vi], e) && vpush(&S->scr[vi], e)) goto nomem;
        }
        if (I->op == OP_VUNION)
          for (uint32_t i = 0; i < VEC(bv)->n; i++) {
            vm_val e = VEC(bv)->v[i];
            if (!vhas(&S->scr[vi], e) && vpush(&S->scr[vi], e)) goto nomem;
          }
        r[I->d].u = (uint64_t)vi;
        break;
      }
      case OP_VIN: r[I->d].d = vhas(VEC(r[I->b]), r[I->a]); break;
      case OP_VSIZE: r[I->d].d = VEC(r[I->a])->n; break;
      case OP_IDX: {
        const vm_vec *v = VEC(r[I->a]);
        double i = r[I->b].d;
        if (!(i >= 0 && i < v->n)) {
          ms_fail(ev, MS_ERR_RUNTIME, "index %g out of range (size %u) in %s", i, v->n, c->where);
          rc = -1;
          goto done;
        }
        r[I->d] = v->v[(uint32_t)i];
        break;
      }
      case OP_VFIRST:
      case OP_VCHOOSE: {
        const vm_vec *v = VEC(r[I->a]);
        if (!v->n) {
          r[I->d] = r[I->b];
        } else if (I->op == OP_VFIRST) {
          r[I->d] = v->v[0];
        } else {
          uint32_t i = (uint32_t)(ms_random(ev) * v->n);
          r[I->d] = v->v[i < v->n ? i : v->n - 1];
        }
        break;
      }
      case OP_VCOMP: {
        int vi = vcomponents(WS, ev, c->p[I->k]);
        if (vi < 0) goto nomem;
        r[I->d].u = (uint64_t)vi;
        break;
      }
      case OP_RANGE: {
        int vi = vnew(WS);
        if (vi < 0) goto nomem;
        double a = r[I->a].d, b = r[I->b].d, s = I->k >= 0 ? fabs(r[I->k].d) : 1.0;
        if (!(s > 0) || fabs(b - a) / s > 1e7) {
          ms_fail(ev, MS_ERR_RUNTIME, "range [%g .. %g : by %g] too large in %s", a, b, s,
                  c->where);
          rc = -1;
          goto done;
        }
        if (I->f) {
          for (double v = b; v >= a; v -= s)
            if (vpush(&S->scr[vi], (vm_val){.d = v})) goto nomem;
        } else {
          for (double v = a; v <= b; v += s)
            if (vpush(&S->scr[vi], (vm_val){.d = v})) goto nomem;
        }
        r[I->d].u = (uint64_t)vi;
        break;
      }
      case OP_ITER: {
        const vm_vec *v = VEC(r[I->a]);
        uint32_t i = (uint32_t)r[I->b].d;
        if (i >= v->n) {
          I = ins + I->k - 1;
        } else {
          r[I->d] = v->v[i];
          r[I->b].d = i + 1;
        }
        break;
      }
      case OP_CALLF: {
        const sh_ext_fn *f = &rt->fns[I->k];
        cdp ap[3] = {NULL, NULL, NULL};
        size_t an[3] = {0, 0, 0}, total = 0;
        for (int i = 0; i < 3 && f->shape; i++)
          if (f->shape & (1u << i)) total += VEC(r[I->a + i])->n;
        /* array arguments are vectors of this run: S is taken when there are any */
        if (total && total > S->dcap) { /* grows while warming up only */
          double *nb = realloc(S->dbuf, total * sizeof *nb);
          if (!nb) goto nomem;
          S->dbuf = nb;
          S->dcap = total;
        }
        for (int i = 0, off = 0; i < 3 && f->shape; i++) {
          if (!(f->shape & (1u << i))) continue;
          const vm_vec *v = VEC(r[I->a + i]);
          for (uint32_t j = 0; j < v->n; j++) S->dbuf[off + (int)j] = v->v[j].d;
          ap[i] = S->dbuf + off;
          an[i] = v->n;
          off += (int)v->n;
        }
        r[I->d].d = call_ext(f, &r[I->a], ap, an);
        for (int i = 0, off = 0; i < 3 && f->shape; i++) {
          if (!(f->shape & (1u << i))) continue;
          vm_vec *v = VEC(r[I->a + i]);
          if (f->outmask & (1u << i)) {
            for (uint32_t j = 0; j < v->n; j++) v->v[j].d = S->dbuf[off + (int)j];
            v->hn = 0; /* changed in place: the index is rebuilt when next needed */
          }
          off += (int)v->n;
        }
        break;
      }
      case OP_STDX: dxdt[I->k] = r[I->a].d; break;
      case OP_NARROW: {
        ms_cid cid = r[I->a].c;
        ms_world *w = ms_eval_world(ev);
        if (!ms_cid_is_nil(cid) && ms_world_is_alive(w, cid) &&
            !ms_type_is_a(ms_world_type_of(w, cid), c->p[I->k])) {
          ms_fail(ev, MS_ERR_TYPE, "narrow: component is a %s, not a %s, in %s",
                  ms_type_name(ms_world_type_of(w, cid)), ms_type_name(c->p[I->k]), c->where);
          rc = -1;
          goto done;
        }
        r[I->d].c = cid;
        break;
      }
      case OP_CREATE: {
        ms_cid cid;
        if (ms_create(ev, c->p[I->k], &cid) != MS_OK) {
          rc = -1;
          goto done;
        }
        r[I->d].c = cid;
        break;
      }
      case OP_RUNINIT:
        if (vm_run_init(c->p[I->k], ev, r[I->a].c) < 0) {
          rc = -1;
          goto done;
        }
        break;
      case OP_CHKF: {
        int bad = 0;
        if (I->f) { /* an array value: every element */
          const vm_vec *v = VEC(r[I->a]);
          for (uint32_t i = 0; i < v->n && !bad; i++) bad = !isfinite(v->v[i].d);
        } else {
          bad = !isfinite(r[I->a].d);
        }
        if (bad) {
          rc = vm_fail_at(c, ev, (int)(I - ins));
          goto done;
        }
        break;
      }
      case OP_WNUM:
      case OP_WLINK:
      case OP_WSETV:
      case OP_WSADD:
      case OP_WSADDV:
      case OP_WSREM:
      case OP_WSREMV:
      case OP_WARR:
      case OP_WARR1: {
        ms_cid cid = r[I->a].c;
        ms_status st = MS_OK;
        if (ms_cid_is_nil(cid) || !ms_world_is_alive(ms_eval_world(ev), cid)) {
          rc = vm_fail_at(c, ev, (int)(I - ins));
          goto done;
        }
        switch (I->op) {
          case OP_WNUM: st = ms_set(ev, cid, I->k, r[I->b].d); break;
          case OP_WLINK:
          case OP_WSETV:
          case OP_WSADDV:
          case OP_WSREMV:
          case OP_WSADD:
          case OP_WSREM: st = vm_write_ref(ev, I->op, cid, I->k, r[I->b]); break;
          case OP_WARR:
          case OP_WARR1: {
            /* copy to plain doubles in a scratch vector used as a buffer */
            int vi = vnew(WS);
            if (vi < 0) goto nomem;
            vm_vec *buf = &S->scr[vi];
            if (I->op == OP_WARR) {
              const vm_vec *v = VEC(r[I->b]);
              for (uint32_t i = 0; i < v->n; i++)
                if (vpush(buf, v->v[i])) goto nomem;
            } else {
              size_t n = ms_array_size(ev, cid, I->k);
              double i = r[I->b].d;
              if (!(i >= 0 && i < (double)n)) {
                ms_fail(ev, MS_ERR_RUNTIME, "index %g out of range (size %zu) in %s", i, n,
                        c->where);
                rc = -1;
                goto done;
              }
              for (size_t j = 0; j < n; j++)
                if (vpush(buf, (vm_val){.d = ms_array_get(ev, cid, I->k, j)})) goto nomem;
              buf->v[(uint32_t)i] = r[I->d];
            }
            double *dv = malloc((buf->n ? buf->n : 1) * sizeof *dv);
            if (!dv) goto nomem;
            for (uint32_t i = 0; i < buf->n; i++) dv[i] = buf->v[i].d;
            st = ms_array_assign(ev, cid, I->k, dv, buf->n);
            free(dv);
            break;
          }
          default: break;
        }
        if (st != MS_OK) {
          rc = -1;
          goto done;
        }
        break;
      }
      case OP_WMIRROR: {
        int vi = vcomponents(WS, ev, c->p[I->a]);
        if (vi < 0) goto nomem;
        for (uint32_t i = 0; i < S->scr[vi].n; i++) {
          ms_cid cid = S->scr[vi].v[i].c;
          if (vm_write_ref(ev, I->d, cid, I->k, r[I->b]) != MS_OK) {
            rc = -1;
            goto done;
          }
        }
        break;
      }
      case OP_CONN:
      case OP_TIE: {
        ms_cid a = r[I->a].c, b = r[I->b].c;
        ms_world *w = ms_eval_world(ev);
        if (ms_cid_is_nil(a) || ms_cid_is_nil(b) || !ms_world_is_alive(w, a) ||
            !ms_world_is_alive(w, b)) {
          /* SHIFT: a connection through a nil link is left dangling */
          break;
        }
        ms_status st = I->op == OP_CONN ? ms_connect(ev, a, I->k, b, I->d)
                                        : ms_tie_events(ev, a, I->k, b, I->d);
        if (st != MS_OK) {
          if (ms_world_status(w) == MS_OK)
            ms_fail(ev, st, "%s failed in %s", I->op == OP_CONN ? "connect" : "event tie",
                    c->where);
          rc = -1;
          goto done;
        }
        break;
      }
      default: break;
    }
  }
done:
  if (rc == 0) {
    for (int i = 0; i < c->nbinds; i++) ms_bind_temp(ev, c->binds[i], r[c->binds[i]].c);
    if (out) *out = r[c->result];
    if (c->result >= 0 && out == NULL) rc = r[c->result].d != 0.0;
  }
  if (S) S->used = mark;
  return rc;
nomem:
  ms_fail(ev, MS_ERR_NOMEM, "out of memory in %s", c->where);
  if (S) S->used = mark;
  return -1;
}

/* ------------------------------------------------------------- compiler -- */

typedef struct ovl {
  const sh_var *v;
  int reg;
} ovl;

typedef struct cc {
  vm_code *c;
  ms_shift_model *rt;
  const sh_typedef *td;
  const sh_mode *md;
  int flow;
  int nreg;
  ovl ov[256]; /* values written earlier in this code, read instead of the variable */
  int nov;
  int global; /* compiling the global setup */
  int last_target; /* highest instruction index a jump lands on */
  ms_error *err;
  int failed;
  int *kh;   /* constants of c by value: index + 1, open addressing (konst); NULL */
  int khcap; /* until the code has many constants; a power of two */
} cc;

static int fail(cc *C, const sh_expr *e, const char *msg) {
  if (!C->failed) {
    if (e)
      ms_error_set_at(C->err, MS_ERR_TYPE, e->loc.file, e->loc.line, e->loc.col, "%s", msg);
    else
      ms_error_set(C->err, MS_ERR_TYPE, "%s", msg);
  }
  C->failed = 1;
  return 0;
}

static int grow(void **p, int *cap, int n, size_t sz) {
  if (n < *cap) return 0;
  int nc = *cap ? 2 * *cap : 16;
  void *q = realloc(*p, (size_t)nc * sz);
  if (!q) return -1;
  *p = q;
  *cap = nc;
  return 0;
}

static int emit(cc *C, int op, int d, int a, int b, int k) {
  vm_code *c = C->c;
  if (grow((void **)&c->ins, &c->cap, c->n, sizeof *c->ins)) {
    C->failed = 1;
    ms_error_set(C->err, MS_ERR_NOMEM, "out of memory");
    return 0;
  }
  c->ins[c->n] = (vm_ins){(uint8_t)op, 0, (uint16_t)d, (uint16_t)a, (uint16_t)b, k};
  return c->n++;
}

/* Points jump j at the next instruction. */
static void patch(cc *C, int j) {
  C->c->ins[j].k = C->c->n;
  if (C->c->n > C->last_target) C->last_target = C->c->n;
}

static int konst(cc *C, double v);

/* Emits d = a op b; when an operand is a constant loaded by the instruction just
 * emitted (and no jump lands on it), that load is dropped and the constant becomes
 * the immediate of a fused op. */
static void emit_bin(cc *C, int op, int d, int a, int b) {
  vm_code *c = C->c;
  static const int fused[][3] = {
      /* op, with constant b, with constant a */
      {OP_ADD, OP_ADDK, OP_ADDK}, {OP_SUB, OP_SUBK, OP_RSUBK}, {OP_MUL, OP_MULK, OP_MULK},
      {OP_DIV, OP_DIVK, OP_RDIVK}, {OP_LT, OP_LTK, OP_GTK},   {OP_GT, OP_GTK, OP_LTK},
      {OP_LE, OP_LEK, OP_GEK},    {OP_GE, OP_GEK, OP_LEK},   {OP_EQ, OP_EQK, OP_EQK},
      {OP_NE, OP_NEK, OP_NEK}};
  if (c->n > 0 && c->n - 1 > C->last_target && c->ins[c->n - 1].op == OP_K) {
    const vm_ins *L = &c->ins[c->n - 1];
    for (size_t i = 0; i < sizeof fused / sizeof fused[0]; i++) {
      if (fused[i][0] != op) continue;
      int kidx = L->k;
      if (L->d == b && b != a) {
        if (op == OP_DIV && c->k[kidx] == 0.0) break; /* keep the run-time error */
        c->n--;
        emit(C, fused[i][1], d, a, 0, kidx);
        return;
      }
      break;
    }
  }
  emit(C, op, d, a, b, 0);
}

/* A check that register r holds a finite number before it is written to variable var;
 * loc is the value's expression. */
static void chkf_op(cc *C, int r, const char *var, sh_loc loc, int vector) {
  vm_code *c = C->c;
  if (grow((void **)&c->sites, &c->capsites, c->nsites, sizeof *c->sites)) {
    C->failed = 1;
    ms_error_set(C->err, MS_ERR_NOMEM, "out of memory");
    return;
  }
  c->sites[c->nsites] = (vm_site){var, loc.file, loc.line, loc.col};
  emit(C, OP_CHKF, 0, r, 0, c->nsites++);
  if (!C->failed) c->ins[c->n - 1].f = (uint8_t)vector;
}

static void chkf(cc *C, int r, const char *var, sh_loc loc) { chkf_op(C, r, var, loc, 0); }

static uint32_t konst_hash(double v) {
  uint64_t u;
  memcpy(&u, &v, sizeof u);
  u ^= u >> 33; /* a 64-bit finaliser (MurmurHash3's fmix64) */
  u *= 0xff51afd7ed558ccdULL;
  u ^= u >> 33;
  return (uint32_t)u;
}

/* Slot of v in C->kh: where it is, or the empty slot where it goes. */
static int konst_slot(const cc *C, double v) {
  const vm_code *c = C->c;
  uint32_t mask = (uint32_t)C->khcap - 1, i = konst_hash(v) & mask;
  while (C->kh[i] && memcmp(&c->k[C->kh[i] - 1], &v, sizeof v) != 0) i = (i + 1) & mask;
  return (int)i;
}

/* Index of constant v in the code's table, added if new. Small tables are searched;
 * from 32 constants on a hash index finds them (a 100 000-element set literal). */
static int konst(cc *C, double v) {
  vm_code *c = C->c;
  int slot = -1;
  if (c->nk < 32) {
    for (int i = 0; i < c->nk; i++)
      if (memcmp(&c->k[i], &v, sizeof v) == 0) return i;
  } else {
    if (!C->kh || 2 * (c->nk + 1) > C->khcap) {
      int cap = 64;
      while (cap < 4 * (c->nk + 1)) cap *= 2;
      free(C->kh);
      C->kh = calloc((size_t)cap, sizeof *C->kh);
      if (!C->kh) {
        C->khcap = 0;
        C->failed = 1;
        ms_error_set(C->err, MS_ERR_NOMEM, "out of memory");
        return 0;
      }
      C->khcap = cap;
      for (int i = 0; i < c->nk; i++) {
        int j = konst_slot(C, c->k[i]);
        if (!C->kh[j]) C->kh[j] = i + 1;
      }
    }
    slot = konst_slot(C, v);
    if (C->kh[slot]) return C->kh[slot] - 1;
  }
  if (grow((void **)&c->k, &c->capk, c->nk, sizeof *c->k)) {
    C->failed = 1;
    return 0;
  }
  c->k[c->nk] = v;
  if (slot >= 0) C->kh[slot] = c->nk + 1;
  return c->nk++;
}

static int ptr(cc *C, const void *p) {
  vm_code *c = C->c;
  for (int i = 0; i < c->np; i++)
    if (c->p[i] == p) return i;
  if (grow((void **)&c->p, &c->capp, c->np, sizeof *c->p)) {
    C->failed = 1;
    return 0;
  }
  c->p[c->np] = p;
  return c->np++;
}

static int R(cc *C) {
  if (C->nreg >= VM_MAX_REGS) {
    fail(C, NULL, "expression too complex (more than 512 registers)");
    return 0;
  }
  int r = C->nreg++;
  if (C->nreg > C->c->nregs) C->c->nregs = C->nreg;
  return r;
}

/* The global component. In the global setup it is self: the kernel gives the global
 * handle (ms_world_global) only once the world's creation, which runs that setup, is
 * complete. */
static void emit_glob(cc *C, int d, int a, int b, int k) {
  (void)a, (void)b, (void)k;
  emit(C, C->global ? OP_SELF : OP_GLOB, d, 0, 0, 0);
}

int sh_mirror_var(const ms_shift_model *rt, const sh_typedef *td, int g) {
  for (; td; td = td->parent)
    for (int i = 0; i < rt->nmir; i++)
      if (rt->mir[i].g == g && rt->mir[i].type == td->index) return rt->mir[i].kvar;
  return -1;
}

int sh_kvar(const ms_shift_model *rt, const sh_var *v) {
  if (v->kind == SH_VAR_GLOBAL || !v->owner) return v->index; /* globals: at their index */
  return rt->kv[v->owner->index][v->index];
}
int sh_kevent(const ms_shift_model *rt, const sh_event *e) {
  return rt->ke[e->owner->index][e->index];
}

static const ms_type *ktype(cc *C, const sh_typedef *td) { return C->rt->kt[td->index]; }

static sh_type_kind tkind(const sh_type *t) { return t ? t->kind : SH_T_ERROR; }

static int expr(cc *C, const sh_expr *e);
static void write_var(cc *C, const sh_expr *at, sh_action_kind kind, const sh_var *v, int comp,
                      int val, const sh_expr *rhs);

/* Reads variable v of the component in register comp (-1: self) into d. */
static void read_comp_var(cc *C, const sh_var *v, int comp, int d) {
  int k = sh_kvar(C->rt, v);
  switch (tkind(v->type)) {
    case SH_T_COMPONENT:
    case SH_T_SET:
    case SH_T_ARRAY: {
      int op = v->type->kind == SH_T_COMPONENT ? OP_GETL
               : v->type->kind == SH_T_SET     ? OP_GETSET
                                               : OP_GETARR;
      if (comp < 0) {
        comp = R(C);
        emit(C, OP_SELF, comp, 0, 0, 0);
      }
      emit(C, op, d, comp, ptr(C, v), k);
      break;
    }
    default:
      if (comp < 0) {
        int i = emit(C, OP_GETS, d, 0, 0, k);
        /* a flow reads its own continuous values from x unless the mode defines them
         * algebraically (decided after finalisation, vm_code_fixup) */
        if (C->flow && v->kind != SH_VAR_INPUT) {
          int alg = 0;
          for (int j = 0; C->md && j < C->md->flat.n; j++) {
            const sh_equation *q = SH_VEC_AT(C->md->flat, sh_equation, j);
            if (q->kind == SH_EQ_ALG && q->var && sh_kvar(C->rt, q->var) == k) alg = 1;
          }
          if (!alg) C->c->ins[i].f = 1;
        }
      } else {
        emit(C, OP_GET, d, comp, ptr(C, v), k);
      }
  }
}

static void read_var(cc *C, const sh_var *v, int d) {
  for (int i = C->nov - 1; i >= 0; i--)
    if (C->ov[i].v == v) {
      emit(C, OP_MOV, d, C->ov[i].reg, 0, 0);
      return;
    }
  switch (v->kind) {
    case SH_VAR_INPUT:
    case SH_VAR_OUTPUT:
    case SH_VAR_STATE: read_comp_var(C, v, -1, d); break;
    case SH_VAR_GLOBAL: {
      int g = R(C);
      emit_glob(C, g, 0, 0, 0);
      read_comp_var(C, v, g, d);
      break;
    }
    default: emit(C, OP_MOV, d, v->index, 0, 0); break;
  }
}

static int is_set(const sh_expr *e) { return tkind(e->type) == SH_T_SET; }
static int is_comp(const sh_expr *e) {
  sh_type_kind k = tkind(e->type);
  return k == SH_T_COMPONENT || k == SH_T_NIL;
}

/* Loops of a former: iterators i.., then the body. */
static void former_loops(cc *C, const sh_expr *e, int i, int d, int unique) {
  if (C->failed) return;
  if (i == e->iters.n) {
    int skip = -1;
    if (e->b) {
      int p = expr(C, e->b);
      skip = emit(C, OP_JF, 0, p, 0, 0);
    }
    int t = expr(C, e->a);
    emit(C, unique ? OP_VPUSHU : OP_VPUSH, d, t, 0, 0);
    if (skip >= 0) patch(C, skip);
    return;
  }
  const sh_iter *it = SH_VEC_AT(e->iters, sh_iter, i);
  int coll = expr(C, it->in);
  C->nreg = coll + 1;
  int ctr = R(C);
  emit(C, OP_K, ctr, 0, 0, konst(C, 0.0));
  int top = emit(C, OP_ITER, it->var->index, coll, ctr, 0);
  int save = C->nreg;
  former_loops(C, e, i + 1, d, unique);
  C->nreg = save;
  emit(C, OP_JMP, 0, 0, 0, top);
  patch(C, top);
}

static int set_operand(cc *C, const sh_expr *e) {
  /* the argument of count/find/choose: a former or any set expression */
  return expr(C, e);
}

static int expr(cc *C, const sh_expr *e) {
  int d = R(C);
  if (C->failed) return d;
  switch (e->kind) {
    case SH_E_NUM:
    case SH_E_BOOL: emit(C, OP_K, d, 0, 0, konst(C, e->num)); break;
    case SH_E_SYMBOL:
      emit(C, OP_K, d, 0, 0, konst(C, ms_model_symbol(C->rt->m, e->str)));
      break;
    case SH_E_NIL: emit(C, OP_NIL, d, 0, 0, 0); break;
    case SH_E_SELF: emit(C, OP_SELF, d, 0, 0, 0); break;
    case SH_E_NAME:
      if (e->ref_kind == SH_REF_VAR && e->var) read_var(C, e->var, d);
      else fail(C, e, "this name has no value here");
      break;
    case SH_E_FIELD: {
      int l = expr(C, SH_VEC_AT(e->args, sh_expr, 0));
      read_comp_var(C, e->var, l, d);
      break;
    }
    case SH_E_FCALL: {
      int idx = -1;
      for (int i = 0; i < C->rt->ast->functions.n; i++)
        if (SH_VEC_AT(C->rt->ast->functions, sh_function, i) == e->fn) idx = i;
      if (idx < 0 || !C->rt->fns || !C->rt->fns[idx].fp) {
        if (!C->failed && idx >= 0 && C->rt->fns) {
          ms_error_set(C->err, MS_ERR_TYPE, "%s (called at %s:%d:%d)", C->rt->fns[idx].why,
                       e->loc.file, e->loc.line, e->loc.col);
          C->failed = 1;
        }
        fail(C, e, "external function not resolved");
        break;
      }
      int base = C->nreg;
      for (int i = 0; i < e->args.n; i++) expr(C, SH_VEC_AT(e->args, sh_expr, i));
      C->nreg = base + e->args.n;
      emit(C, OP_CALLF, d, base, e->args.n, idx);
      /* copy-out: `out` arrays are written back to their argument, like a reset */
      for (int i = 0; i < e->args.n && !C->failed; i++) {
        if (!(C->rt->fns[idx].outmask & (1u << i))) continue;
        const sh_expr *a = SH_VEC_AT(e->args, sh_expr, i);
        if (a->kind == SH_E_NAME && a->ref_kind == SH_REF_VAR && a->var) {
          write_var(C, a, SH_ACT_ASSIGN, a->var, -1, base + i, a);
        } else if (a->kind == SH_E_FIELD) {
          int l = expr(C, SH_VEC_AT(a->args, sh_expr, 0));
          write_var(C, a, SH_ACT_ASSIGN, a->var, l, base + i, a);
        } else {
          fail(C, a, "the argument of an `out` parameter must be a variable");
        }
      }
      break;
    }
    case SH_E_BUILTIN: {
      int n = e->args.n;
      if (e->builtin == SH_B_RANDOM) {
        emit(C, OP_RAND, d, 0, 0, 0);
      } else if (e->builtin == SH_B_SIZE) {
        int a = expr(C, SH_VEC_AT(e->args, sh_expr, 0));
        emit(C, OP_VSIZE, d, a, 0, 0);
      } else if (e->builtin == SH_B_MAX || e->builtin == SH_B_MIN) {
        int a = expr(C, SH_VEC_AT(e->args, sh_expr, 0));
        emit(C, OP_MOV, d, a, 0, 0);
        for (int i = 1; i < n; i++) {
          int b = expr(C, SH_VEC_AT(e->args, sh_expr, i));
          emit(C, OP_B2, d, d, b, e->builtin);
          C->nreg = d + 1;
        }
      } else if (e->builtin == SH_B_ATAN2 || e->builtin == SH_B_POW) {
        int a = expr(C, SH_VEC_AT(e->args, sh_expr, 0));
        int b = expr(C, SH_VEC_AT(e->args, sh_expr, 1));
        emit(C, OP_B2, d, a, b, e->builtin);
      } else if (n == 1) {
        int a = expr(C, SH_VEC_AT(e->args, sh_expr, 0));
        emit(C, OP_B1, d, a, 0, e->builtin);
      } else {
        fail(C, e, "unsupported built-in call");
      }
      break;
    }
    case SH_E_NARROW: {
      int a = expr(C, SH_VEC_AT(e->args, sh_expr, 1));
      emit(C, OP_NARROW, d, a, 0, ptr(C, ktype(C, e->tdef)));
      break;
    }
    case SH_E_INDEX: {
      int a = expr(C, e->a);
      int b = expr(C, e->b);
      emit(C, OP_IDX, d, a, b, 0);
      break;
    }
    case SH_E_UNARY: {
      int a = expr(C, e->a);
      emit(C, e->op == SH_OP_NEG ? OP_NEG : e->op == SH_OP_NOT ? OP_NOT : OP_MOV, d, a, 0, 0);
      break;
    }
    case SH_E_BINARY: {
      if (e->op == SH_OP_AND || e->op == SH_OP_OR) { /* short-circuit */
        int a = expr(C, e->a);
        emit(C, OP_MOV, d, a, 0, 0);
        int j = emit(C, e->op == SH_OP_AND ? OP_JF : OP_JT, 0, d, 0, 0);
        int b = expr(C, e->b);
        emit(C, OP_MOV, d, b, 0, 0);
        patch(C, j);
        break;
      }
      int sets = is_set(e->a) || is_set(e->b);
      double ka;
      if (!sets && vm_const_value(C->rt, e->a, &ka) && !vm_const_value(C->rt, e->b, &ka) &&
          !is_comp(e->a)) {
        /* constant left operand: the fused op with the operands swapped */
        static const int swapped[][2] = {{SH_OP_ADD, OP_ADDK}, {SH_OP_SUB, OP_RSUBK},
                                         {SH_OP_MUL, OP_MULK}, {SH_OP_DIV, OP_RDIVK},
                                         {SH_OP_LT, OP_GTK},   {SH_OP_GT, OP_LTK},
                                         {SH_OP_LE, OP_GEK},   {SH_OP_GE, OP_LEK},
                                         {SH_OP_EQ, OP_EQK},   {SH_OP_NE, OP_NEK}};
        int fop = -1;
        for (size_t i = 0; i < sizeof swapped / sizeof swapped[0]; i++)
          if (swapped[i][0] == (int)e->op) fop = swapped[i][1];
        vm_const_value(C->rt, e->a, &ka);
        if (fop >= 0) {
          int b = expr(C, e->b);
          emit(C, fop, d, b, 0, konst(C, ka));
          break;
        }
      }
      int a = expr(C, e->a);
      int b = expr(C, e->b);
      int op = OP_ADD;
      switch (e->op) {
        case SH_OP_ADD: op = sets ? OP_VUNION : OP_ADD; break;
        case SH_OP_SUB: op = sets ? OP_VDIFF : OP_SUB; break;
        case SH_OP_MUL: op = sets ? OP_VINTER : OP_MUL; break;
        case SH_OP_DIV: op = OP_DIV; break;
        case SH_OP_POW: op = OP_POW; break;
        case SH_OP_XOR: op = OP_XOR; break;
        case SH_OP_EQ:
        case SH_OP_NE:
          if (sets) op = e->op == SH_OP_EQ ? OP_SEQ : OP_SNE;
          else if (is_comp(e->a) || is_comp(e->b)) op = e->op == SH_OP_EQ ? OP_CEQ : OP_CNE;
          else op = e->op == SH_OP_EQ ? OP_EQ : OP_NE;
          break;
        case SH_OP_LT: op = OP_LT; break;
        case SH_OP_GT: op = OP_GT; break;
        case SH_OP_LE: op = OP_LE; break;
        case SH_OP_GE: op = OP_GE; break;
        case SH_OP_IN: op = OP_VIN; break;
        default: fail(C, e, "unsupported operator"); break;
      }
      emit_bin(C, op, d, a, b);
      break;
    }
    case SH_E_IF: {
      int a = expr(C, e->a);
      int j = emit(C, OP_JF, 0, a, 0, 0);
      C->nreg = d + 1;
      int b = expr(C, e->b);
      emit(C, OP_MOV, d, b, 0, 0);
      int j2 = emit(C, OP_JMP, 0, 0, 0, 0);
      patch(C, j);
      C->nreg = d + 1;
      int c2 = expr(C, e->c);
      emit(C, OP_MOV, d, c2, 0, 0);
      patch(C, j2);
      break;
    }
    case SH_E_SET:
      emit(C, OP_VNEW, d, 0, 0, 0);
      /* SHIFT 1998 evaluated set literals from the last element to the first (so the
       * last create runs first, SHIFT-NOTES); members keep that order. */
      for (int i = e->args.n - 1; i >= 0; i--) {
        int t = expr(C, SH_VEC_AT(e->args, sh_expr, i));
        emit(C, OP_VPUSHU, d, t, 0, 0);
        C->nreg = d + 1;
      }
      break;
    case SH_E_ARRAY:
      emit(C, OP_VNEW, d, 0, 0, 0);
      for (int i = 0; i < e->args.n; i++) {
        int t = expr(C, SH_VEC_AT(e->args, sh_expr, i));
        emit(C, OP_VPUSH, d, t, 0, 0);
        C->nreg = d + 1;
      }
      break;
    case SH_E_SET_FORMER:
    case SH_E_ARRAY_FORMER:
      emit(C, OP_VNEW, d, 0, 0, 0);
      former_loops(C, e, 0, d, e->kind == SH_E_SET_FORMER);
      break;
    case SH_E_RANGE: {
      int a = expr(C, e->a);
      int b = expr(C, e->b);
      int s = e->c ? expr(C, e->c) : -1;
      int i = emit(C, OP_RANGE, d, a, b, s);
      C->c->ins[i].f = (uint8_t)(e->descending != 0);
      break;
    }
    case SH_E_EXISTS:
    case SH_E_MINEL:
    case SH_E_MAXEL: {
      int slot = e->bound->index;
      int coll = expr(C, e->a);
      int ctr = R(C);
      emit(C, OP_K, ctr, 0, 0, konst(C, 0.0));
      int best = R(C);
      if (e->kind == SH_E_EXISTS) {
        emit(C, OP_K, d, 0, 0, konst(C, 0.0));
      } else {
        emit(C, OP_NIL, d, 0, 0, 0);
        emit(C, OP_K, best, 0, 0, konst(C, e->kind == SH_E_MINEL ? HUGE_VAL : -HUGE_VAL));
      }
      int top = emit(C, OP_ITER, slot, coll, ctr, 0);
      int t = expr(C, e->b);
      if (e->kind == SH_E_EXISTS) {
        emit(C, OP_JF, 0, t, 0, top);
        emit(C, OP_K, d, 0, 0, konst(C, 1.0));
        patch(C, top);
      } else {
        int cmp = R(C);
        emit(C, e->kind == SH_E_MINEL ? OP_LT : OP_GT, cmp, t, best, 0);
        emit(C, OP_JF, 0, cmp, 0, top);
        emit(C, OP_MOV, best, t, 0, 0);
        emit(C, OP_MOV, d, slot, 0, 0);
        emit(C, OP_JMP, 0, 0, 0, top);
        patch(C, top);
        emit(C, OP_MOV, slot, d, 0, 0); /* the binding is the element found */
      }
      break;
    }
    case SH_E_COUNT: {
      int s = set_operand(C, e->a);
      emit(C, OP_VSIZE, d, s, 0, 0);
      break;
    }
    case SH_E_FIND:
    case SH_E_CHOOSE: {
      int s = set_operand(C, e->a);
      int df;
      if (e->b) {
        df = expr(C, e->b);
      } else {
        df = R(C);
        emit(C, OP_NIL, df, 0, 0, 0);
      }
      emit(C, e->kind == SH_E_FIND ? OP_VFIRST : OP_VCHOOSE, d, s, df, 0);
      break;
    }
    case SH_E_COMPONENTS: emit(C, OP_VCOMP, d, 0, 0, ptr(C, ktype(C, e->tdef))); break;
    case SH_E_CREATE: {
      const ms_type *kt = ktype(C, e->tdef);
      int base = C->nreg;
      for (int i = 0; i < e->inits.n; i++) expr(C, SH_VEC_AT(e->inits, sh_init, i)->value);
      emit(C, OP_CREATE, d, 0, 0, ptr(C, kt));
      if (C->rt->init[e->tdef->index])
        emit(C, OP_RUNINIT, 0, d, 0, ptr(C, C->rt->init[e->tdef->index]));
      for (int i = 0; i < e->inits.n; i++) {
        const sh_init *in = SH_VEC_AT(e->inits, sh_init, i);
        int k = sh_kvar(C->rt, in->field);
        int op;
        switch (tkind(in->field->type)) {
          case SH_T_COMPONENT: op = OP_WLINK; break;
          case SH_T_SET: op = OP_WSETV; break;
          case SH_T_ARRAY: op = OP_WARR; break;
          default: op = OP_WNUM; break;
        }
        if (tkind(in->field->type) == SH_T_NUMBER || op == OP_WARR)
          chkf_op(C, base + i, in->field->name, in->value ? in->value->loc : in->loc,
                  op == OP_WARR);
        emit(C, op, 0, d, base + i, k);
      }
      break;
    }
    default: fail(C, e, "this expression cannot be evaluated here"); break;
  }
  C->nreg = d + 1;
  return d;
}

/* ------------------------------------------------------------ entry points -- */

vm_code *vm_code_new(ms_shift_model *rt, const sh_typedef *td, const char *where) {
  vm_code *c = calloc(1, sizeof *c);
  if (!c) return NULL;
  c->rt = rt;
  c->result = -1;
  c->kt = td ? rt->kt[td->index] : ms_model_global_type(rt->m);
  snprintf(c->where, sizeof c->where, "%s", where);
  c->next = rt->codes;
  rt->codes = c;
  return c;
}

static void cc_init(cc *C, vm_code *c, const sh_typedef *td, const sh_mode *md, int nframe,
                    ms_error *err) {
  memset(C, 0, sizeof *C);
  C->c = c;
  C->rt = c->rt;
  C->td = td;
  C->md = md;
  C->err = err;
  if (nframe > c->nframe) c->nframe = nframe;
  C->nreg = c->nframe;
  if (C->nreg > c->nregs) c->nregs = C->nreg;
}

static int cc_end(cc *C) {
  free(C->kh);
  C->kh = NULL;
  emit(C, OP_RET, 0, 0, 0, 0);
  return C->failed ? -1 : 0;
}

int vm_compile_flow(vm_code *c, const sh_typedef *td, const sh_mode *md, ms_error *err) {
  cc C;
  cc_init(&C, c, td, md, td->n_slots, err);
  C.flow = 1;
  for (int i = 0; i < md->flat.n && !C.failed; i++) {
    const sh_equation *q = SH_VEC_AT(md->flat, sh_equation, i);
    if (q->kind != SH_EQ_DIFF || !q->var) continue;
    int r = expr(&C, q->rhs);
    int kv = sh_kvar(c->rt, q->var);
    static const int to_dx[][2] = {{OP_GETS, OP_GETSD}, {OP_ADD, OP_ADDD},   {OP_SUB, OP_SUBD},
                                   {OP_MUL, OP_MULD},   {OP_ADDK, OP_ADDKD}, {OP_SUBK, OP_SUBKD},
                                   {OP_MULK, OP_MULKD}, {OP_RSUBK, OP_RSUBKD}, {OP_NEG, OP_NEGD}};
    int fused = 0;
    if (c->n > 0 && c->n - 1 > C.last_target && c->ins[c->n - 1].d == r && kv < 65536) {
      vm_ins *L = &c->ins[c->n - 1];
      for (size_t j = 0; j < sizeof to_dx / sizeof to_dx[0] && !fused; j++)
        if (L->op == to_dx[j][0]) {
          L->op = (uint8_t)to_dx[j][1];
          L->d = (uint16_t)kv; /* a variable until vm_code_fixup makes it a slot */
          fused = 1;
        }
    }
    if (!fused) emit(&C, OP_STDX, 0, r, 0, kv);
    C.nreg = c->nframe;
  }
  return cc_end(&C);
}

int vm_compile_value(vm_code *c, const sh_typedef *td, const sh_mode *md, const sh_expr *e,
                     int nframe, ms_error *err) {
  cc C;
  cc_init(&C, c, td, md, nframe, err);
  c->result = expr(&C, e);
  return cc_end(&C);
}

/* Does e read a variable that flows change (declared continuous or defined by an
 * equation)? */
static int mentions_continuous(const sh_expr *e) {
  if (!e) return 0;
  if ((e->kind == SH_E_NAME || e->kind == SH_E_FIELD) && e->var &&
      (e->var->continuous || e->var->algebraic || e->var->differential ||
       (e->var->origin && (e->var->origin->continuous || e->var->origin->algebraic ||
                           e->var->origin->differential))))
    return 1;
  if (mentions_continuous(e->a) || mentions_continuous(e->b) || mentions_continuous(e->c))
    return 1;
  for (int i = 0; i < e->args.n; i++)
    if (mentions_continuous(SH_VEC_AT(e->args, sh_expr, i))) return 1;
  return 0;
}

static int is_cmp(const sh_expr *e) {
  return e && e->kind == SH_E_BINARY &&
         (e->op == SH_OP_LT || e->op == SH_OP_LE || e->op == SH_OP_GT || e->op == SH_OP_GE) &&
         tkind(e->a->type) == SH_T_NUMBER && tkind(e->b->type) == SH_T_NUMBER;
}

/* The first comparison of a conjunction that reads a continuous value, or NULL. */
static const sh_expr *find_crossing(const sh_expr *g) {
  if (!g) return NULL;
  if (g->kind == SH_E_BINARY && g->op == SH_OP_AND) {
    const sh_expr *a = find_crossing(g->a);
    return a ? a : find_crossing(g->b);
  }
  return is_cmp(g) && mentions_continuous(g) ? g : NULL;
}

int vm_compile_indicator(vm_code *c, const sh_typedef *td, const sh_expr *g, int nframe,
                         ms_error *err) {
  g = find_crossing(g);
  if (!g) return 0;
  int dir;
  if (g->op == SH_OP_LT || g->op == SH_OP_LE) dir = MS_CROSS_FALLING;
  else if (g->op == SH_OP_GT || g->op == SH_OP_GE) dir = MS_CROSS_RISING;
  else return 0;
  cc C;
  cc_init(&C, c, td, NULL, nframe, err);
  int d = R(&C);
  int a = expr(&C, g->a);
  int b = expr(&C, g->b);
  emit(&C, OP_SUB, d, a, b, 0);
  c->result = d;
  if (cc_end(&C)) return -1;
  return dir + 1;
}

static int *dup_ints(const int *s, int n) {
  int *p = malloc((size_t)(n ? n : 1) * sizeof *p);
  if (p && n) memcpy(p, s, (size_t)n * sizeof *p);
  return p;
}

void vm_code_set_binds(vm_code *c, const int *slots, int n) {
  free(c->binds);
  c->binds = dup_ints(slots, n);
  c->nbinds = c->binds ? n : 0;
}

void vm_code_set_temps(vm_code *c, const int *slots, int n) {
  free(c->temps);
  c->temps = dup_ints(slots, n);
  c->ntemps = c->temps ? n : 0;
}

/* Writes value register val to variable v of component register comp (-1: self). */
static void write_var(cc *C, const sh_expr *at, sh_action_kind kind, const sh_var *v, int comp,
                      int val, const sh_expr *rhs) {
  if (v->kind == SH_VAR_LOCAL || v->kind == SH_VAR_BOUND) {
    if (kind != SH_ACT_ASSIGN) {
      fail(C, at, "+:= and -:= on a local variable are not supported");
      return;
    }
    emit(C, OP_MOV, v->index, val, 0, 0);
    return;
  }
  if (comp < 0) {
    comp = R(C);
    if (v->kind == SH_VAR_GLOBAL) emit_glob(C, comp, 0, 0, 0);
    else emit(C, OP_SELF, comp, 0, 0, 0);
  }
  int k = sh_kvar(C->rt, v);
  int op;
  switch (tkind(v->type)) {
    case SH_T_COMPONENT: op = OP_WLINK; break;
    case SH_T_SET:
      if (kind == SH_ACT_ASSIGN) op = OP_WSETV;
      else if (kind == SH_ACT_INSERT) op = is_set(rhs) ? OP_WSADDV : OP_WSADD;
      else op = is_set(rhs) ? OP_WSREMV : OP_WSREM;
      break;
    case SH_T_ARRAY: op = OP_WARR; break;
    default: op = OP_WNUM; break;
  }
  if (kind != SH_ACT_ASSIGN && tkind(v->type) != SH_T_SET) {
    fail(C, at, "+:= and -:= need a set variable");
    return;
  }
  if ((op == OP_WNUM && tkind(v->type) == SH_T_NUMBER) || op == OP_WARR)
    chkf_op(C, val, v->name, rhs ? rhs->loc : at->loc, op == OP_WARR);
  emit(C, op, 0, comp, val, k);
  if (v->kind == SH_VAR_GLOBAL)
    for (int i = 0; i < C->rt->nmir; i++) {
      const sh_mirror *m = &C->rt->mir[i];
      if (m->g != v->index) continue;
      emit(C, OP_WMIRROR, op, ptr(C, C->rt->kt[m->type]), val, m->kvar);
    }
}

typedef struct pend {
  const sh_action *a;
  const sh_var *v;
  int comp, val, idx;
} pend;

static void compile_block(cc *C, const sh_block *b) {
  for (int i = 0; i < b->defines.n && !C->failed; i++) {
    const sh_var *v = SH_VEC_AT(b->defines, sh_var, i);
    if (!v->init) continue;
    int t = expr(C, v->init);
    emit(C, OP_MOV, v->index, t, 0, 0);
    C->nreg = t;
  }
  int base = C->nreg;
  pend *ps = calloc((size_t)(b->actions.n ? b->actions.n : 1), sizeof *ps);
  if (!ps) {
    fail(C, NULL, "out of memory");
    return;
  }
  /* every right-hand side and target on the old values first */
  for (int i = 0; i < b->actions.n && !C->failed; i++) {
    const sh_action *a = SH_VEC_AT(b->actions, sh_action, i);
    pend *p = &ps[i];
    p->a = a;
    p->comp = p->idx = -1;
    const sh_expr *l = a->lhs;
    if (l->kind == SH_E_INDEX) {
      p->idx = expr(C, l->b);
      C->nreg = p->idx + 1;
      l = l->a;
    }
    if (l->kind == SH_E_NAME && l->ref_kind == SH_REF_VAR && l->var) {
      p->v = l->var;
    } else if (l->kind == SH_E_FIELD) {
      p->v = l->var;
      p->comp = expr(C, SH_VEC_AT(l->args, sh_expr, 0));
      C->nreg = p->comp + 1;
    } else {
      fail(C, l, "this left-hand side cannot be assigned");
      break;
    }
    p->val = expr(C, a->rhs);
    C->nreg = p->val + 1;
  }
  /* then the writes (buffered by the kernel; locals at once) */
  for (int i = 0; i < b->actions.n && !C->failed; i++) {
    pend *p = &ps[i];
    if (p->idx >= 0) {
      int comp = p->comp;
      if (comp < 0) {
        comp = R(C);
        if (p->v->kind == SH_VAR_GLOBAL) emit_glob(C, comp, 0, 0, 0);
        else emit(C, OP_SELF, comp, 0, 0, 0);
      }
      chkf(C, p->val, p->v->name, p->a->rhs ? p->a->rhs->loc : p->a->loc);
      emit(C, OP_WARR1, p->val, comp, p->idx, sh_kvar(C->rt, p->v));
      continue;
    }
    write_var(C, p->a->lhs, p->a->kind, p->v, p->comp, p->val, p->a->rhs);
    /* later connects of this setup see the value just assigned */
    if (p->comp < 0 && p->a->kind == SH_ACT_ASSIGN && C->nov < 256)
      C->ov[C->nov++] = (ovl){p->v, p->val};
  }
  free(ps);
  (void)base;
  /* setup connects: input connections and event ties */
  for (int i = 0; i < b->connects.n && !C->failed; i++) {
    const sh_connect *cn = SH_VEC_AT(b->connects, sh_connect, i);
    if (cn->kind == SH_CONN_INPUT) {
      const sh_expr *l = cn->lhs, *r = cn->rhs;
      int dst, src;
      const sh_var *dv, *sv;
      if (l->kind == SH_E_FIELD) {
        dv = l->var;
        dst = expr(C, SH_VEC_AT(l->args, sh_expr, 0));
      } else if (l->kind == SH_E_NAME && l->var) {
        dv = l->var;
        dst = R(C);
        emit(C, OP_SELF, dst, 0, 0, 0);
      } else {
        fail(C, l, "connect: the left-hand side must be an input of a component");
        break;
      }
      if (r->kind == SH_E_FIELD) {
        sv = r->var;
        src = expr(C, SH_VEC_AT(r->args, sh_expr, 0));
      } else if (r->kind == SH_E_NAME && r->var &&
                 (r->var->kind == SH_VAR_OUTPUT || r->var->kind == SH_VAR_STATE ||
                  r->var->kind == SH_VAR_INPUT)) {
        sv = r->var;
        src = R(C);
        emit(C, OP_SELF, src, 0, 0, 0);
      } else if (r->kind == SH_E_NAME && r->var && r->var->kind == SH_VAR_GLOBAL) {
        sv = r->var;
        src = R(C);
        emit_glob(C, src, 0, 0, 0);
      } else {
        fail(C, r, "connect: mobshift connects an input to a variable of a component "
                   "(v(link) or an own variable); other expressions are not supported");
        break;
      }
      emit(C, OP_CONN, sh_kvar(C->rt, sv), dst, src, sh_kvar(C->rt, dv));
    } else {
      const sh_label *l0 = cn->labels.n ? SH_VEC_AT(cn->labels, sh_label, 0) : NULL;
      for (int k = 1; l0 && k < cn->labels.n && !C->failed; k++) {
        const sh_label *lk = SH_VEC_AT(cn->labels, sh_label, k);
        if (l0->kind != SH_LABEL_LINK || lk->kind != SH_LABEL_LINK || !l0->link || !lk->link ||
            !l0->event || !lk->event) {
          fail(C, NULL, "connect: event ties are supported between links (a:e <-> b:f)");
          break;
        }
        int a = R(C), bb = R(C);
        read_var(C, l0->link, a);
        read_var(C, lk->link, bb);
        emit(C, OP_TIE, sh_kevent(C->rt, lk->event), a, bb, sh_kevent(C->rt, l0->event));
      }
    }
    C->nreg = C->c->nframe;
  }
}

int vm_compile_block(vm_code *c, const sh_typedef *td, const sh_block *b, int nframe,
                     ms_error *err) {
  cc C;
  cc_init(&C, c, td, NULL, nframe, err);
  compile_block(&C, b);
  return cc_end(&C);
}

int vm_const_value(ms_shift_model *rt, const sh_expr *e, double *v) {
  if (!e) return 0;
  if (e->kind == SH_E_NUM || e->kind == SH_E_BOOL) {
    *v = e->num;
    return 1;
  }
  if (e->kind == SH_E_SYMBOL) {
    *v = ms_model_symbol(rt->m, e->str);
    return 1;
  }
  if (e->kind == SH_E_UNARY && e->op == SH_OP_NEG && vm_const_value(rt, e->a, v)) {
    *v = -*v;
    return 1;
  }
  if (e->kind == SH_E_UNARY && e->op == SH_OP_PLUS) return vm_const_value(rt, e->a, v);
  return 0;
}

/* An initial value the kernel's defaults cannot hold: anything but a constant, nil or
 * the empty set. */
static int needs_code(ms_shift_model *rt, const sh_var *v) {
  double x;
  const sh_expr *e = v->init;
  if (!e) return 0;
  if (vm_const_value(rt, e, &x)) return 0;
  if (e->kind == SH_E_NIL) return 0;
  if ((e->kind == SH_E_SET || e->kind == SH_E_ARRAY) && e->args.n == 0) return 0;
  return 1;
}

int vm_compile_inits(vm_code *c, const sh_typedef *td, ms_error *err) {
  cc C;
  cc_init(&C, c, td, NULL, td->n_slots, err);
  int any = 0;
  /* last declared first: the 1998 run-time did so (ljoin's Init creates v3 first, so
   * it is Supervisor 0), as for set literals */
  for (int i = td->vars.n - 1; i >= 0 && !C.failed; i--) {
    const sh_var *v = SH_VEC_AT(td->vars, sh_var, i);
    if (!needs_code(c->rt, v)) continue;
    any = 1;
    int t = expr(&C, v->init);
    write_var(&C, v->init, SH_ACT_ASSIGN, v, -1, t, v->init);
    C.nreg = c->nframe;
  }
  /* copies of globals used in labels start as the global's value */
  for (const sh_typedef *a = td; a && !C.failed; a = a->parent)
    for (int i = 0; i < c->rt->nmir; i++) {
      const sh_mirror *m = &c->rt->mir[i];
      if (m->type != a->index) continue;
      const sh_var *gv = SH_VEC_AT(c->rt->ast->globals, sh_var, m->g);
      int t = R(&C);
      read_var(&C, gv, t);
      int self = R(&C);
      emit(&C, OP_SELF, self, 0, 0, 0);
      emit(&C, gv->type->kind == SH_T_SET ? OP_WSETV : OP_WLINK, 0, self, t, m->kvar);
      C.nreg = c->nframe;
      any = 1;
    }
  if (cc_end(&C)) return -1;
  return any;
}

int vm_compile_global_setup(vm_code *c, const sh_ast *ast, ms_error *err) {
  int nf = ast->n_global_slots;
  for (int i = 0; i < ast->setups.n; i++) {
    const sh_block *b = SH_VEC_AT(ast->setups, sh_block, i);
    if (b->n_slots > nf) nf = b->n_slots;
  }
  cc C;
  cc_init(&C, c, NULL, NULL, nf, err);
  C.global = 1;
  /* global initialisers in order; later ones and the setup read the values given */
  for (int i = 0; i < ast->globals.n && !C.failed; i++) {
    const sh_var *v = SH_VEC_AT(ast->globals, sh_var, i);
    if (!v->init) continue;
    double x;
    if (vm_const_value(c->rt, v->init, &x)) continue; /* a kernel default */
    int t = expr(&C, v->init);
    write_var(&C, v->init, SH_ACT_ASSIGN, v, -1, t, v->init);
    C.nreg = t + 1; /* keep the value for the overlay */
    if (C.nov < 256) C.ov[C.nov++] = (ovl){v, t};
  }
  int keep = C.nreg;
  for (int i = 0; i < ast->setups.n && !C.failed; i++) {
    const sh_block *b = SH_VEC_AT(ast->setups, sh_block, i);
    C.nreg = keep;
    compile_block(&C, b);
  }
  return cc_end(&C);
}

void vm_code_fixup(vm_code *c) {
  for (int i = 0; i < c->n; i++) {
    vm_ins *I = &c->ins[i];
    if (I->op == OP_GETS && I->f) {
      int s = ms_type_var_slot(c->kt, I->k);
      if (s >= 0) {
        I->op = OP_X;
        I->k = s;
      }
    }
    int slot = 0, cat = I->op == OP_GETS ? ms_type_var_direct(c->kt, I->k, &slot) : 0;
    if (cat && slot < 65536) { /* read straight from storage where the caller allows */
      I->op = OP_GETSV;
      I->f = (uint8_t)cat;
      I->b = (uint16_t)slot;
    } else if (I->op == OP_STDX) {
      I->k = ms_type_var_slot(c->kt, I->k);
    } else if (I->op >= OP_GETSD && I->op <= OP_NEGD) {
      I->d = (uint16_t)ms_type_var_slot(c->kt, I->d);
      if (I->op == OP_GETSD && I->f) {
        int sl = ms_type_var_slot(c->kt, I->k);
        if (sl >= 0) {
          I->op = OP_XD;
          I->k = sl;
        }
      }
    }
  }
}

void vm_code_free(vm_code *c) {
  if (!c) return;
  free(c->ins);
  free(c->k);
  free(c->p);
  free(c->temps);
  free(c->binds);
  free(c->sites);
  free(c);
}
