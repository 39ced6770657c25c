/* The output files (cli/files.h): checked before the work, written all or none, stdout last. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#include "files.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "output.h"

int out_is_stdout(const cli_out *o)
{
    return o->path && strcmp(o->path, "-") == 0;
}

/* The directory part of path ("." without a slash), in dir; 0, or 1 when it does not fit. */
static int out_dirname(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path) : 0;
    if (!slash) return snprintf(dir, size, ".") >= (int)size;
    if (n == 0) n = 1; /* "/name" */
    if (n >= size) return 1;
    memcpy(dir, path, n);
    dir[n] = '\0';
    return 0;
}

static const char *file_kind(mode_t m)
{
    if (S_ISDIR(m)) return "a directory";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

/* Does path, or any link on its way, live in /proc (Linux's /proc/self/fd/N, reached from /dev/stdout or
   /dev/fd/N)? Such a link names an open descriptor of this process, not a file of the user's. */
static int out_fd_link(const char *path)
{
    char cur[CLI_PATH], dir[CLI_PATH], link[CLI_PATH];
    struct stat st;
    int hop;
    if (strlen(path) >= sizeof cur) return 0;
    strcpy(cur, path);
    for (hop = 0; hop < 40 && lstat(cur, &st) == 0 && S_ISLNK(st.st_mode); ++hop) {
        char *real;
        ssize_t n;
        int in_proc;
        if (out_dirname(cur, dir, sizeof dir) || (real = realpath(dir, NULL)) == NULL) return 0;
        in_proc = strcmp(real, "/proc") == 0 || strncmp(real, "/proc/", 6) == 0;
        free(real);
        if (in_proc) return 1;
        if ((n = readlink(cur, link, sizeof link - 1)) < 0) return 0;
        link[n] = '\0';
        if (link[0] == '/') strcpy(cur, link);
        else if ((size_t)snprintf(cur, sizeof cur, "%s/%s", dir, link) >= sizeof cur) return 0;
    }
    return 0;
}

/* May o's destination be written (force: replaced)? 0 and *existed, or the exit code. */
static int out_check(const cli_out *o, int force, int *existed)
{
    struct stat ls, ts;
    const char *p = o->path;
    size_t len = strlen(p);
    *existed = 0;
    if (!len) return failf("invalid_argument", "%s needs a file name (or - for stdout)", o->opt);
    if (p[len - 1] == '/') return failf("invalid_argument", "%s '%s' names a directory", o->opt, shown(p));
    if (len >= CLI_PATH) return failf("invalid_argument", "%s: the file name '%s' is too long", o->opt, shown(p));
    if (lstat(p, &ls) != 0) {
        if (errno == ENOENT) return 0; /* a new file (a missing directory is found by out_canon) */
        return failf("io_error", "%s: cannot use '%s': %s", o->opt, shown(p), strerror(errno));
    }
    if (S_ISLNK(ls.st_mode)) {
        if (out_fd_link(p))
            return failf("invalid_argument", "%s '%s' is a link to an open file descriptor, not a file: it is never "
                         "replaced (give - for stdout)", o->opt, shown(p));
        if (stat(p, &ts) != 0)
            return failf("invalid_argument", "%s '%s' is a symbolic link to nothing: --force replaces only a file or a "
                         "link to one; remove it first", o->opt, shown(p));
        if (!S_ISREG(ts.st_mode))
            return failf("invalid_argument", "%s '%s' is a symbolic link to %s: it is never replaced, even with --force",
                         o->opt, shown(p), file_kind(ts.st_mode));
    } else if (!S_ISREG(ls.st_mode)) {
        return failf("invalid_argument", "%s '%s' is %s: it is never replaced, even with --force%s", o->opt, shown(p),
                     file_kind(ls.st_mode), S_ISDIR(ls.st_mode) ? "" : " (give - for stdout)");
    }
    if (!force) return failf("invalid_argument", "'%s' exists: give --force to replace it", shown(p));
    *existed = 1;
    return 0;
}

/* The destination's canonical name: realpath of its directory, then its own name (malloc'ed; NULL and
   errno when the directory cannot be resolved). */
static char *out_canon(const char *path)
{
    char dir[CLI_PATH], *real, *out;
    const char *slash = strrchr(path, '/'), *base = slash ? slash + 1 : path;
    size_t n;
    if (out_dirname(path, dir, sizeof dir)) {
        errno = ENAMETOOLONG;
        return NULL;
    }
    if ((real = realpath(dir, NULL)) == NULL) return NULL;
    n = strlen(real) + strlen(base) + 2;
    if ((out = (char *)malloc(n)) != NULL) snprintf(out, n, "%s/%s", real, base);
    free(real);
    if (!out) errno = ENOMEM;
    return out;
}

/* Before any work: at most one output on stdout, every destination writable, no two the same file (the
   same directory and name, or the same existing file by any name: a hard link, a symbolic link). */
int outputs_plan(const cli_out *o, int n, int force)
{
    char *canon[CLI_MAX_OUT] = {NULL};
    struct stat s[CLI_MAX_OUT][2];
    int have[CLI_MAX_OUT][2], i, j, k, st = 0, ex, nstd = 0;
    for (i = 0; i < n; ++i) nstd += out_is_stdout(&o[i]);
    if (nstd > 1) return fail("invalid_argument", "at most one output can go to stdout (-)");
    for (i = 0; i < n && !st; ++i) {
        have[i][0] = have[i][1] = 0;
        if (!o[i].path || out_is_stdout(&o[i])) continue;
        if ((st = out_check(&o[i], force, &ex)) != 0) break;
        if ((canon[i] = out_canon(o[i].path)) == NULL) {
            st = failf("io_error", "%s: cannot write '%s': its directory: %s", o[i].opt, shown(o[i].path), strerror(errno));
            break;
        }
        have[i][0] = lstat(o[i].path, &s[i][0]) == 0;
        have[i][1] = stat(o[i].path, &s[i][1]) == 0;
        for (j = 0; j < i && !st; ++j) {
            int same = canon[j] && strcmp(canon[i], canon[j]) == 0;
            for (k = 0; k < 4 && !same; ++k) /* each name's entry and its target against the other's */
                same = have[i][k / 2] && have[j][k % 2] && s[i][k / 2].st_dev == s[j][k % 2].st_dev &&
                       s[i][k / 2].st_ino == s[j][k % 2].st_ino;
            if (same)
                st = failf("invalid_argument", "%s '%s' and %s '%s' are the same file: each output needs its own",
                           o[j].opt, shown(o[j].path), o[i].opt, shown(o[i].path));
        }
    }
    for (i = 0; i < n; ++i) free(canon[i]);
    return st;
}

/* o's content under a fresh temporary name beside its destination, flushed to the disk; 0 or the exit code
   (nothing left behind). */
static int out_temp(cli_out *o)
{
    char dir[CLI_PATH];
    mode_t mask;
    FILE *f;
    int fd, werr, e;
    if (out_dirname(o->path, dir, sizeof dir))
        return failf("invalid_argument", "%s: the file name '%s' is too long", o->opt, shown(o->path));
    snprintf(o->tmp, sizeof o->tmp, "%s/.vbXXXXXX", dir);
    if ((fd = mkstemp(o->tmp)) < 0)
        return failf("io_error", "cannot create a file beside '%s': %s", shown(o->path), strerror(errno));
    o->made = 1;
    mask = umask(0); /* mkstemp makes the file 0600; give it the permissions fopen would */
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0 || (f = fdopen(fd, "w")) == NULL) {
        e = errno;
        close(fd);
        return failf("io_error", "cannot write beside '%s': %s", shown(o->path), strerror(e));
    }
    o->write(f, o->ctx);
    werr = fflush(f) != 0 || ferror(f) || fsync(fileno(f)) != 0;
    e = errno;
    if (fclose(f) != 0 && !werr) werr = 1, e = errno;
    if (werr)
        return failf("io_error", "error writing '%s': %s (the old file, if any, is untouched)", shown(o->path),
                     strerror(e ? e : EIO));
    return 0;
}

/* Put o in place: link() where nothing may be replaced (it fails if a file appeared meanwhile), rename()
   over a checked file with --force (it replaces a file or a link, not what a link points to). 0 or errno. */
static int out_place(cli_out *o, int force)
{
    if (!(force && o->existed)) {
        if (link(o->tmp, o->path) == 0) {
            unlink(o->tmp);
            o->made = 0;
            o->placed = 1;
            return 0;
        }
        if (errno == EEXIST) return EEXIST;
        /* a file system without hard links: rename, which may replace only what appeared since the check */
    }
    if (rename(o->tmp, o->path) != 0) return errno;
    o->made = 0;
    o->placed = 1;
    return 0;
}

static void outputs_drop(cli_out *o, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (o[i].made) {
            unlink(o[i].tmp);
            o[i].made = 0;
        }
}

/* Write the outputs planned by outputs_plan: all files or none, then stdout. 0 or the exit code. */
int outputs_write(cli_out *o, int n, int force)
{
    char done[512];
    int i, j, st = 0, e;
    size_t k;
    for (i = 0; i < n; ++i) o[i].made = o[i].placed = o[i].existed = 0;
    for (i = 0; i < n && !st; ++i)
        if (o[i].path && !out_is_stdout(&o[i])) st = out_temp(&o[i]);
    for (i = 0; i < n && !st; ++i) /* again: the work took time, and a destination may have changed */
        if (o[i].path && !out_is_stdout(&o[i])) st = out_check(&o[i], force, &o[i].existed);
    if (st) {
        outputs_drop(o, n);
        return st;
    }
    for (i = 0; i < n; ++i) {
        if (!o[i].path || out_is_stdout(&o[i]) || (e = out_place(&o[i], force)) == 0) continue;
        /* undo what can be undone: a new file is removed again; a replaced one cannot be brought back */
        outputs_drop(o, n);
        done[0] = '\0';
        for (j = 0, k = 0; j < i && k < sizeof done; ++j)
            if (o[j].placed) {
                int removed = !o[j].existed && unlink(o[j].path) == 0;
                k += (size_t)snprintf(done + k, sizeof done - k, "; '%s' %s", shown(o[j].path),
                                      removed ? "was removed again" : "was already replaced");
            }
        if (e == EEXIST && !force)
            return failf("invalid_argument", "'%s' exists: give --force to replace it%s", shown(o[i].path), done);
        return failf("io_error", "cannot move the new file to '%s': %s%s", shown(o[i].path), strerror(e), done);
    }
    for (i = 0; i < n; ++i)
        if (out_is_stdout(&o[i])) o[i].write(stdout, o[i].ctx);
    return 0;
}
