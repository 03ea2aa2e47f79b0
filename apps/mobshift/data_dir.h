/* mobshift CLI: where the shipped data (models/) is, and input files given by a name
 * that is not in the current directory found there (docs/install.md, "Relocation"). */
#ifndef MOBSHIFT_APP_DATA_DIR_H
#define MOBSHIFT_APP_DATA_DIR_H

#include <stddef.h>

/* The folder holding the shipped models/ for this binary, found once:
 *   1. $MOBSHIFT_DATA_DIR when set and not empty (taken as it is);
 *   2. the installed data beside the binary: dirname(/proc/self/exe)/MS_DATA_REL
 *      (../share/mobshift for the default layout), when it holds models/, so an
 *      installed tree works wherever it is moved;
 *   3. the source tree the binary was built from (MS_SOURCE_DIR), when it holds
 *      models/: the binary in build/bin/.
 * NULL when none holds models/. The string lives as long as the process. */
const char *ms_cli_data_dir(void);

/* An input file named on the command line, found: `path` itself when it exists, is
 * absolute or is not a configuration or SHIFT file (.yaml, .yml, .hs); else DATA/path
 * (models/mob/module.yaml from any directory); else, for a bare name, the first of
 * DATA/models/mob/, DATA/models/plans/, DATA/models/shift/ that holds it (module.yaml).
 * Returns path itself when nothing is found (the reader then names what was typed), or
 * buf holding the found path (n bytes; a path that does not fit is not found). */
const char *ms_cli_find_input(const char *path, char *buf, size_t n);

/* Rewrites the command's arguments in place: every positional argument and every
 * option value (`--opt VALUE` or `--opt=VALUE`) naming an input file is replaced by
 * what ms_cli_find_input finds. Option values that are output paths never end in
 * .yaml, .yml or .hs, so they are left alone. The replacement strings live as long as
 * the process. */
void ms_cli_find_inputs(int argc, char **argv);

#endif
