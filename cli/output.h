/* The CLI's output: text, JSON and error lines (cli/output.c).
   Every command writes its results to stdout and nothing else; an error is one JSON line on stderr.
   A line is built in one buffer and written only when complete, so a command that fails half-way prints
   nothing on stdout; a number that is not finite is printed as null and makes the line unprintable for a
   result (j_check refuses it). A long output (profile --format json) streams instead (j_stream). */
#ifndef VIBROBED_CLI_OUTPUT_H
#define VIBROBED_CLI_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

#define CLI_JSON_CAP (1 << 16) /* the longest line that is not streamed */

/* ---- text ---- */
/* printf into buf; a message too long for it is cut on a character boundary and ends in "...". */
void msgf(char *buf, size_t size, const char *fmt, ...);
/* A user's text as quoted in a message: at most 60 bytes (then "..."); up to four per message. */
const char *shown(const char *s);

/* ---- the JSON line ---- */
void j_reset(void);           /* start a new line (and stop streaming) */
void j_stream(FILE *f);       /* from now on flush the line to f whenever the buffer fills */
void j_flush(void);           /* write what the buffer holds to the stream */
const char *j_text(size_t *n); /* the line so far and its length (not NUL-terminated) */
void j_put(const char *s, size_t len);
void j_open(const char *key, char bracket); /* key NULL at the top level and inside an array */
void j_close(char bracket);
void j_num(const char *key, double v, const char *fmt); /* null, and the line unprintable, if not finite */
void j_long(const char *key, long v);
void j_bool(const char *key, int v);
void j_null(const char *key);
void j_str(const char *key, const char *s); /* valid UTF-8, control characters escaped */

/* ---- errors and exit codes: 0 ok, 1 a valid bed without a solution (the model's outcome), 2 invalid
   input, 3 an I/O error; the exit code follows from the status, whichever check caught the problem ---- */
int emit_error(const char *status); /* close the error object J holds, write it to stderr: the exit code */
int fail(const char *status, const char *message); /* the error line {"status","error"}: the exit code */
int failf(const char *status, const char *fmt, ...);
int fail_status(int st); /* a library status as its error line */
int j_check(void);       /* 0 if what J holds may be printed, else the error's exit code */
int j_end(void);         /* close the result object and check it */
int emit_result(void);   /* print the finished result line on stdout (or refuse it) */
void note(const char *msg); /* one line {"note":"..."} on stderr: not an error */

#endif
