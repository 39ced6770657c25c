/* The CLI's output (cli/output.h): messages cut on UTF-8 boundaries, the JSON line builder, and the error
   lines with their exit codes. The line being built is this unit's only state. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#include "output.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "vibrobed.h"

/* ================================================================================================
   TEXT: messages are cut on UTF-8 boundaries; JSON strings are valid UTF-8 with control bytes escaped.
   ================================================================================================ */

/* Length of the valid UTF-8 sequence at s (1-4), or 0 when s does not start one (overlong forms,
   surrogates and code points above U+10FFFF are invalid too). */
static int utf8_len(const unsigned char *s)
{
    int n, k;
    if (s[0] < 0x80) return 1;
    if (s[0] >= 0xC2 && s[0] <= 0xDF) n = 2;
    else if (s[0] >= 0xE0 && s[0] <= 0xEF) n = 3;
    else if (s[0] >= 0xF0 && s[0] <= 0xF4) n = 4;
    else return 0;
    for (k = 1; k < n; ++k)
        if ((s[k] & 0xC0) != 0x80) return 0; /* also stops at the terminating NUL */
    if (n == 3 && s[0] == 0xE0 && s[1] < 0xA0) return 0; /* overlong */
    if (n == 3 && s[0] == 0xED && s[1] >= 0xA0) return 0; /* UTF-16 surrogates */
    if (n == 4 && s[0] == 0xF0 && s[1] < 0x90) return 0; /* overlong */
    if (n == 4 && s[0] == 0xF4 && s[1] >= 0x90) return 0; /* above U+10FFFF */
    return n;
}

/* The largest length <= n at which s can be cut without splitting a multi-byte character. */
static size_t utf8_cut(const char *s, size_t n)
{
    size_t k = n;
    while (k > 0 && ((unsigned char)s[k - 1] & 0xC0) == 0x80 && n - k < 3) --k; /* back to a lead byte */
    if (k > 0 && ((unsigned char)s[k - 1] & 0xC0) == 0xC0) {
        unsigned char lead = (unsigned char)s[k - 1];
        size_t len = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : 2;
        if (k - 1 + len > n) return k - 1; /* the last character is incomplete: drop it */
    }
    return n;
}

/* printf into buf; a message too long for it is cut on a character boundary and ends in "...". */
void msgf(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(buf, size, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n >= size && size > 4) strcpy(buf + utf8_cut(buf, size - 4), "...");
}

/* A user's text as quoted in a message: at most 60 bytes (cut on a character boundary, then "..."), so that
   the message's own words survive. Four rotating buffers: one message can quote up to four texts. */
const char *shown(const char *s)
{
    static char buf[4][72];
    static int next;
    char *b = buf[next++ % 4];
    size_t n = strlen(s);
    if (n <= 60) return s;
    n = utf8_cut(s, 60);
    memcpy(b, s, n);
    strcpy(b + n, "...");
    return b;
}

/* ================================================================================================
   JSON OUTPUT. A line is built in a buffer and written only when complete, so a command that fails
   half-way prints nothing on stdout; a number that is not finite is printed as null and makes the line
   unprintable for a result (j_check refuses it). A long output (profile --format json) streams instead.
   ================================================================================================ */
static struct {
    char buf[CLI_JSON_CAP];
    size_t n;
    FILE *stream;          /* non-NULL: flush there whenever the buffer fills */
    int overflow;          /* the buffer filled without a stream (a bug: reported, never printed cut) */
    int depth;
    int used[16];          /* an element was written at this depth: the next needs a comma */
    const char *nonfinite; /* the first key whose value was not finite */
} J;

void j_reset(void)
{
    J.n = 0;
    J.stream = NULL;
    J.overflow = 0;
    J.depth = 0;
    memset(J.used, 0, sizeof J.used);
    J.nonfinite = NULL;
}

void j_flush(void)
{
    if (J.stream && J.n) fwrite(J.buf, 1, J.n, J.stream);
    J.n = 0;
}

void j_stream(FILE *f)
{
    J.stream = f;
}

const char *j_text(size_t *n)
{
    *n = J.n;
    return J.buf;
}

void j_put(const char *s, size_t len)
{
    if (J.n + len > sizeof J.buf && J.stream) j_flush();
    if (J.n + len > sizeof J.buf) {
        J.overflow = 1;
        return;
    }
    memcpy(J.buf + J.n, s, len);
    J.n += len;
}

static void j_fmt(const char *fmt, ...)
{
    char tmp[512];
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    j_put(tmp, (size_t)n < sizeof tmp ? (size_t)n : sizeof tmp - 1);
}

/* A JSON string: valid UTF-8 copied, invalid bytes replaced by U+FFFD, control characters (C0, DEL, C1)
   escaped, so that an argument holding a newline or a terminal escape stays one harmless line. */
static void j_string(const char *s)
{
    const unsigned char *u = (const unsigned char *)s;
    j_put("\"", 1);
    while (*u) {
        int n = utf8_len(u);
        unsigned cp = n == 2 ? ((u[0] & 0x1Fu) << 6) | (u[1] & 0x3Fu) : *u;
        if (n == 0) {
            j_put("\\ufffd", 6);
            n = 1;
        } else if (*u == '"' || *u == '\\') {
            j_put("\\", 1);
            j_put((const char *)u, 1);
        } else if (*u < 0x20 || *u == 0x7F || (n == 2 && cp >= 0x80 && cp < 0xA0)) {
            j_fmt("\\u%04x", cp);
        } else {
            j_put((const char *)u, (size_t)n);
        }
        u += n;
    }
    j_put("\"", 1);
}

/* The separator and key of the next element (key NULL inside an array). */
static void j_key(const char *key)
{
    if (J.used[J.depth]) j_put(",", 1);
    J.used[J.depth] = 1;
    if (key) {
        j_string(key);
        j_put(":", 1);
    }
}

void j_open(const char *key, char bracket)
{
    if (J.depth > 0) j_key(key);
    j_put(&bracket, 1);
    if (J.depth < 15) ++J.depth;
    J.used[J.depth] = 0;
}

void j_close(char bracket)
{
    j_put(&bracket, 1);
    if (J.depth > 0) --J.depth;
}

void j_num(const char *key, double v, const char *fmt)
{
    j_key(key);
    if (isfinite(v)) {
        j_fmt(fmt, v);
    } else {
        j_put("null", 4);
        if (!J.nonfinite) J.nonfinite = key ? key : "an array element";
    }
}

void j_long(const char *key, long v)
{
    j_key(key);
    j_fmt("%ld", v);
}

void j_bool(const char *key, int v)
{
    j_key(key);
    j_fmt("%s", v ? "true" : "false");
}

void j_null(const char *key)
{
    j_key(key);
    j_put("null", 4);
}

void j_str(const char *key, const char *s)
{
    j_key(key);
    j_string(s);
}

/* ================================================================================================
   ERRORS AND EXIT CODES. The exit code follows from the status, whichever check caught the problem:
   0 ok, 1 a valid bed without a solution (the model's outcome), 2 invalid input, 3 an I/O error.
   ================================================================================================ */
static int exit_code(const char *status)
{
    if (strcmp(status, "ok") == 0) return 0;
    if (strcmp(status, "usage") == 0 || strcmp(status, "unknown_option") == 0 ||
        strcmp(status, "invalid_argument") == 0)
        return 2;
    if (strcmp(status, "io_error") == 0 || strcmp(status, "out_of_memory") == 0) return 3;
    return 1;
}

/* Write the finished error object to stderr; returns the exit code. */
int emit_error(const char *status)
{
    j_close('}');
    j_put("\n", 1);
    J.stream = NULL;
    fwrite(J.buf, 1, J.n, stderr);
    j_reset();
    return exit_code(status);
}

int fail(const char *status, const char *message)
{
    j_reset();
    j_open(NULL, '{');
    j_str("status", status);
    j_str("error", message);
    return emit_error(status);
}

/* fail() with a formatted message */
int failf(const char *status, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n >= sizeof msg) strcpy(msg + utf8_cut(msg, sizeof msg - 4), "...");
    return fail(status, msg);
}

int fail_status(int st)
{
    return fail(vb_status_name(st), vb_status_string(st));
}

/* A failed solve: its status line, with the capacity and the fold when the solve found them (too_dense). */
/* 0 if what J holds may be printed; else the error (exit 2): a number that is not finite means the inputs
   were beyond what the output can state. */
int j_check(void)
{
    char key[64];
    if (J.overflow) return fail("io_error", "internal error: the output line is too long");
    if (!J.nonfinite) return 0;
    msgf(key, sizeof key, "%s", J.nonfinite);
    return failf("invalid_argument", "the inputs give a non-finite result (%s overflows): they are out of range", key);
}

/* Close the result object and check it; 0 when J holds a printable line. */
int j_end(void)
{
    j_close('}');
    j_put("\n", 1);
    return j_check();
}

/* Print the finished result line on stdout (or refuse it, see j_check). */
int emit_result(void)
{
    int st = j_end();
    if (st) return st;
    fwrite(J.buf, 1, J.n, stdout);
    j_reset();
    return 0;
}

/* One line on stderr, {"note":"..."}: not an error (the result on stdout is complete and right). */
void note(const char *msg)
{
    j_reset();
    j_open(NULL, '{');
    j_str("note", msg);
    j_close('}');
    j_put("\n", 1);
    fwrite(J.buf, 1, J.n, stderr);
    j_reset();
}

