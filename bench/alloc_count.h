/* Counts allocations made while `ms_bench_counting` is set. Linked with
 * -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc (bench/CMakeLists.txt). Include in
 * exactly one translation unit of a benchmark. */
#ifndef MS_BENCH_ALLOC_COUNT_H
#define MS_BENCH_ALLOC_COUNT_H
#include <stddef.h>

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *p, size_t n);

static int ms_bench_counting;
static long ms_bench_allocs;

void *__wrap_malloc(size_t n) {
  ms_bench_allocs += ms_bench_counting;
  return __real_malloc(n);
}
void *__wrap_calloc(size_t n, size_t m) {
  ms_bench_allocs += ms_bench_counting;
  return __real_calloc(n, m);
}
void *__wrap_realloc(void *p, size_t n) {
  ms_bench_allocs += ms_bench_counting;
  return __real_realloc(p, n);
}

/* World hooks (ms_hooks before_step, after_step) counting inside steps only. */
typedef struct ms_world ms_world;
static inline int ms_bench_count_on(ms_world *w, void *u) {
  (void)w, (void)u;
  ms_bench_counting = 1;
  return 0;
}
static inline int ms_bench_count_off(ms_world *w, void *u) {
  (void)w, (void)u;
  ms_bench_counting = 0;
  return 0;
}
#endif
