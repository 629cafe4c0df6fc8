/* atomic_file.c: all-or-nothing file output (include/dampspec/atomic_file.h). A regular target gets
 * "<path>.tmp", every write and the close checked, then rename() over it; rename() within one directory
 * is atomic on POSIX, so readers never see a half-written output. A symbolic link is resolved
 * first so the link survives and its target is replaced; character devices and FIFOs are written in
 * place, since renaming over them would replace the device node itself (as root, `--csv /dev/full` once
 * turned /dev/full into a regular file). No fsync: the guarantee is against our own failures and crashes
 * of this process, not against power loss.
 * SPDX-License-Identifier: MIT */
#define _XOPEN_SOURCE 700 /* realpath() */
#include <dampspec/atomic_file.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The system's text for errno e (status.h: thread-safe, no allocation). */
static const char *reason(int e, char *buf, size_t size)
{
    return ds_strerror(e, buf, size);
}

static void release(ds_atomic_file *af)
{
    free(af->path);
    free(af->tmp_path);
    memset(af, 0, sizeof *af);
}

static const char accepted[] = "accepted: a regular file, a character device, a FIFO, or - for "
                               "standard output";

/* A refusal for what st says path is, or DS_OK with *mode for an acceptable kind. */
static ds_status classify(const char *path, const struct stat *st, ds_atomic_mode *mode, ds_error *err)
{
    const char *what = NULL;
    if (S_ISREG(st->st_mode)) {
        *mode = DS_ATOMIC_RENAME;
    } else if (S_ISCHR(st->st_mode) || S_ISFIFO(st->st_mode)) {
        *mode = DS_ATOMIC_DIRECT;
    } else if (S_ISDIR(st->st_mode)) {
        what = "is a folder";
    } else if (S_ISSOCK(st->st_mode)) {
        what = "is a socket";
    } else if (S_ISBLK(st->st_mode)) {
        what = "is a block device";
    } else {
        what = "is not a regular file";
    }
    if (what != NULL) {
        return ds_error_set(err, DS_EINVAL, "path", NAN, "'%s' %s (%s)", path, what, accepted);
    }
    return DS_OK;
}

/* Resolve path to the file that will be written: *final is malloc'd (path itself, or a symlink's
 * resolved target), *mode says how. *target_mode gets an existing regular file's permission bits
 * (0 for a new file). */
static ds_status resolve(const char *path, char **final, ds_atomic_mode *mode, mode_t *target_mode, ds_error *err)
{
    *final = NULL;
    *target_mode = 0;
    if (path == NULL || path[0] == '\0') {
        return ds_error_set(err, DS_EINVAL, "path", NAN, "output path is %s: must name a file",
                            path == NULL ? "NULL" : "empty");
    }
    if (strcmp(path, "-") == 0) {
        *mode = DS_ATOMIC_STDOUT;
        *final = strdup("-");
        return *final != NULL ? DS_OK : ds_error_set(err, DS_ENOMEM, "path", NAN, "out of memory for the output path");
    }
    struct stat st;
    const char *target = path;
    char *resolved = NULL;
    if (lstat(path, &st) != 0) {
        /* Missing (or unreachable): a new regular file; fopen names the problem if it cannot be made. */
        *mode = DS_ATOMIC_RENAME;
    } else {
        if (S_ISLNK(st.st_mode)) {
            errno = 0;
            resolved = realpath(path, NULL);
            if (resolved == NULL) {
                char why[128];
                const int e = errno;
                if (e == ENOENT) {
                    return ds_error_set(err, DS_EINVAL, "path", NAN,
                                        "'%s' is a symbolic link to a missing file (the link is kept and its "
                                        "target replaced, so the target must exist; %s)",
                                        path, accepted);
                }
                return ds_error_set(err, DS_EIO, "path", NAN, "cannot resolve the symbolic link '%s': %s", path,
                                    reason(e, why, sizeof why));
            }
            if (stat(resolved, &st) != 0) {
                char why[128];
                const int e = errno;
                ds_status s = ds_error_set(err, DS_EIO, "path", NAN, "cannot read '%s' (target of '%s'): %s", resolved,
                                           path, reason(e, why, sizeof why));
                free(resolved);
                return s;
            }
            target = resolved;
        }
        ds_status s = classify(path, &st, mode, err);
        if (s != DS_OK) {
            free(resolved);
            return s;
        }
        if (*mode == DS_ATOMIC_RENAME) {
            *target_mode = st.st_mode & 07777;
        }
    }
    *final = resolved != NULL ? resolved : strdup(target);
    if (*final == NULL) {
        return ds_error_set(err, DS_ENOMEM, "path", NAN, "out of memory for the output path '%s'", path);
    }
    return DS_OK;
}

ds_status ds_atomic_check_target(const char *path, ds_atomic_mode *mode, ds_error *err)
{
    char *final = NULL;
    ds_atomic_mode m = DS_ATOMIC_RENAME;
    mode_t tm = 0;
    ds_status st = resolve(path, &final, &m, &tm, err);
    free(final);
    if (st == DS_OK && mode != NULL) {
        *mode = m;
    }
    return st;
}

ds_status ds_atomic_open(const char *path, ds_atomic_file *af, ds_error *err)
{
    if (af == NULL) {
        return ds_error_set(err, DS_EINVAL, "af", NAN, "atomic file: af is NULL: must point to storage");
    }
    memset(af, 0, sizeof *af);
    char *p = NULL;
    ds_atomic_mode mode = DS_ATOMIC_RENAME;
    mode_t target_mode = 0;
    ds_status st = resolve(path, &p, &mode, &target_mode, err);
    if (st != DS_OK) {
        return st;
    }
    if (mode == DS_ATOMIC_STDOUT) {
        clearerr(stdout);
        af->fp = stdout;
        af->path = p;
        af->mode = mode;
        return DS_OK;
    }
    char *tmp = NULL;
    const char *open_path = p;
    if (mode == DS_ATOMIC_RENAME) {
        const size_t len = strlen(p);
        tmp = malloc(len + sizeof ".tmp");
        if (tmp == NULL) {
            free(p);
            return ds_error_set(err, DS_ENOMEM, "path", NAN, "out of memory for the output path '%s'", path);
        }
        memcpy(tmp, p, len);
        memcpy(tmp + len, ".tmp", sizeof ".tmp");
        open_path = tmp;
    }
    errno = 0;
    /* A FIFO's open waits for its reader, as any writer's does. */
    FILE *fp = fopen(open_path, "w");
    if (fp == NULL) {
        char why[128];
        const int e = errno;
        st = ds_error_set(err, DS_EIO, "path", NAN, "cannot %s '%s': %s", tmp != NULL ? "create" : "open", open_path,
                          reason(e, why, sizeof why));
        free(p);
        free(tmp);
        return st;
    }
    if (target_mode != 0) {
        /* Replacing a file keeps its permission bits (the owner's choice, e.g. group-readable). */
        fchmod(fileno(fp), target_mode);
    }
    af->fp = fp;
    af->path = p;
    af->tmp_path = tmp;
    af->mode = mode;
    return DS_OK;
}

ds_status ds_atomic_commit(ds_atomic_file *af, ds_error *err)
{
    if (af == NULL || af->fp == NULL) {
        if (af != NULL) {
            release(af);
        }
        return ds_error_set(err, DS_EINVAL, "af", NAN, "atomic file is not open: call ds_atomic_open first");
    }
    char why[128];
    ds_status st = DS_OK;
    const char *shown = af->mode == DS_ATOMIC_STDOUT   ? "standard output"
                        : af->mode == DS_ATOMIC_DIRECT ? af->path
                                                       : af->tmp_path;
    /* A failed write sets the stream's error flag (the buffered tail fails only at the flush or close):
     * check both. */
    const int write_failed = ferror(af->fp);
    errno = 0;
    int close_failed;
    if (af->mode == DS_ATOMIC_STDOUT) {
        close_failed = fflush(af->fp) != 0 || ferror(af->fp);
    } else {
        close_failed = fclose(af->fp) != 0;
    }
    const int e_close = errno;
    af->fp = NULL;
    if (write_failed || close_failed) {
        st = ds_error_set(err, DS_EIO, "path", NAN, "cannot write '%s': %s", shown,
                          close_failed && e_close != 0 ? reason(e_close, why, sizeof why) : "write error");
    } else if (af->mode == DS_ATOMIC_RENAME) {
        errno = 0;
        if (rename(af->tmp_path, af->path) != 0) {
            const int e = errno;
            st = ds_error_set(err, DS_EIO, "path", NAN, "cannot rename '%s' to '%s': %s", af->tmp_path, af->path,
                              reason(e, why, sizeof why));
        }
    }
    if (st != DS_OK && af->tmp_path != NULL) {
        remove(af->tmp_path);
    }
    release(af);
    return st;
}

void ds_atomic_abort(ds_atomic_file *af)
{
    if (af == NULL) {
        return;
    }
    if (af->fp != NULL) {
        if (af->mode == DS_ATOMIC_STDOUT) {
            fflush(af->fp);
        } else {
            fclose(af->fp);
        }
        af->fp = NULL;
        if (af->tmp_path != NULL) {
            remove(af->tmp_path);
        }
    }
    release(af);
}

ds_status ds_atomic_write_text(const char *path, const char *text, ds_error *err)
{
    if (text == NULL) {
        return ds_error_set(err, DS_EINVAL, "text", NAN, "text to write to '%s' is NULL", path ? path : "(null)");
    }
    ds_atomic_file af;
    ds_status st = ds_atomic_open(path, &af, err);
    if (st != DS_OK) {
        return st;
    }
    const size_t len = strlen(text);
    if (len > 0 && fwrite(text, 1, len, af.fp) != len) {
        char why[128];
        const int e = errno;
        char shown[PATH_MAX + 8];
        snprintf(shown, sizeof shown, "%s%s", af.path, af.mode == DS_ATOMIC_RENAME ? ".tmp" : "");
        ds_atomic_abort(&af);
        return ds_error_set(err, DS_EIO, "path", NAN, "cannot write '%s': %s", shown, reason(e, why, sizeof why));
    }
    return ds_atomic_commit(&af, err);
}
