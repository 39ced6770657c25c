/* Output files (init --out/--lammps-in, scaling --csv/--fit-json). A command's outputs are written all or
   none: every destination is checked before the work (and again before the first rename), every file is
   written and fsync'ed under a temporary name in its destination's directory (.vbXXXXXX: mkstemp, so it
   never follows a planted name, and short, so any legal name fits beside it), and only then are they
   renamed into place; stdout ("-", at most one output) is written last. Two outputs may not name the same
   file. --force replaces a regular file or a symbolic link to one (the link itself, never what it points
   to); nothing else is ever replaced: not a directory, device, FIFO or socket, and not a link to an open
   descriptor (/dev/stdout, /dev/fd/N, /proc/self/fd/N), whose replacement would replace a system file. */
#ifndef VIBROBED_CLI_FILES_H
#define VIBROBED_CLI_FILES_H

#include <stdio.h>

#define CLI_MAX_OUT 2
#define CLI_PATH 4096

typedef struct cli_out {
    const char *opt;  /* the option that named it, for messages */
    const char *path; /* NULL: not written; "-": stdout */
    void (*write)(FILE *f, const void *ctx);
    const void *ctx;
    char tmp[CLI_PATH + 16];
    int made;    /* tmp exists */
    int existed; /* the destination existed at the last check (it is replaced) */
    int placed;
} cli_out;

int out_is_stdout(const cli_out *o); /* o goes to stdout ("-") */
/* Before any work: at most one output on stdout, every destination writable, no two the same file (the
   same directory and name, or the same existing file by any name). 0, or the exit code. */
int outputs_plan(const cli_out *o, int n, int force);
/* Write the outputs planned by outputs_plan: all files or none, then stdout. 0, or the exit code. */
int outputs_write(cli_out *o, int n, int force);

#endif
