/* mobshift shift --dump: the number variables of a running SHIFT world as one CSV
 * table that pandas and Octave read as it is (docs/shift.md, docs/cli.md). */
#ifndef MOBSHIFT_APP_SHIFT_DUMP_H
#define MOBSHIFT_APP_SHIFT_DUMP_H

#include <stdio.h>

#include <mobshift/hybrid.h>

/* The table's layout. Wide: header t[s],type,id,VAR[unit],... and one row per component
 * and time (one type only: the header says each column). Long (tidy): header
 * t[s],type,id,variable,unit,value and one row per component, variable and time, for
 * any number of types. Auto: wide when one type is dumped, else long. */
typedef enum shift_dump_format {
  SHIFT_DUMP_AUTO,
  SHIFT_DUMP_WIDE,
  SHIFT_DUMP_LONG
} shift_dump_format;

typedef struct shift_dump shift_dump;

/* Chooses the variables (spec "TYPE.VAR,..."; NULL: every number variable of every
 * type) and writes the header to out; NULL with a message naming the bad item (a usage
 * error), or when wide is asked for several types. */
shift_dump *shift_dump_open(const ms_model *m, FILE *out, const char *spec,
                            shift_dump_format format);
/* One row per live component (and variable, long) at the world's time; 0 with a message
 * when out of memory (write errors are the stream's, checked by its owner). */
int shift_dump_rows(shift_dump *d, ms_world *w);
/* Frees d (NULL: nothing); out is the caller's. */
void shift_dump_free(shift_dump *d);

#endif
