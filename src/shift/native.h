/* SHIFT lowering, optional stage: code objects translated to C and built into machine
 * code by the system C compiler (private to src/shift; see native.c). */
#ifndef MS_SHIFT_NATIVE_H
#define MS_SHIFT_NATIVE_H

#include "shift/vm.h"

typedef struct sh_native_options {
  const char *cc;  /* compiler command ("cc", "gcc -m64"); NULL: $MS_SHIFT_CC, else "cc" */
  const char *emit; /* also write the generated C here (NULL: no) */
} sh_native_options;

/* Translates every translatable code object of rt (after vm_code_fixup), compiles them
 * into one shared object, loads it and sets each code's `native`. On failure no code
 * is changed and err says why (compiler missing or failing, with its first line). */
ms_status sh_native_build(ms_shift_model *rt, const sh_native_options *opt, ms_error *err);
/* Clears every code's `native` and unloads the library. */
void sh_native_unload(ms_shift_model *rt);

#endif /* MS_SHIFT_NATIVE_H */
