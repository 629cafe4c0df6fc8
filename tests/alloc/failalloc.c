/* failalloc.c: an LD_PRELOAD allocation-failure injector for the alloc tests (tests/alloc/run.sh).
 * It counts the allocations made by dampspec's own code and by the libraries whose allocation failures
 * dampspec must survive (GSL, jansson, libyaml), and makes the N-th of them fail once.
 *   DS_FAILALLOC_AT=N      fail the N-th counted allocation (1-based); 0 or unset: fail none
 *   DS_FAILALLOC_COUNT=F   at exit, write the number of counted allocations to file F
 *   DS_FAILALLOC_PROG=P    only in a program of that name (default "dampspec"), so timeout(1) and
 *                          the shell that start it are left alone
 * An allocation is counted when its caller's return address lies in the executable or in one of those
 * libraries. Allocations made inside FFTW's planner, PLplot, cairo, fontconfig and libc are not: FFTW
 * aborts by design when its planner cannot allocate, and the font stack does not survive a failed
 * malloc, so failing those would test third-party code, not ours. Interposed: malloc, calloc, realloc,
 * posix_memalign, aligned_alloc, strdup, strndup, getline (its buffer), fftw_malloc.
 * GSL 2.7's gsl_multiroot_fsolver_alloc and gsl_multimin_fminimizer_alloc crash when an allocation
 * inside them fails (their free path frees the uninitialised pointers of a malloc'd state), so each
 * counts as one allocation that fails as a whole (returns NULL), with no failure injected inside.
 * A test tool, never linked into dampspec.
 * SPDX-License-Identifier: MIT */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <link.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);

#define MAX_RANGES 64

static struct {
    uintptr_t lo, hi;
} ranges[MAX_RANGES];
static size_t n_ranges;
static long fail_at;
static atomic_long counted;
static int ready;
static const char *count_file;
static _Thread_local int suspended; /* inside an allocator that fails only as a whole */

static int counted_object(const char *name)
{
    if (name == NULL || name[0] == '\0') {
        return 1; /* the executable */
    }
    static const char *const libs[] = {"/libgsl.so", "/libjansson.so", "/libyaml-0.so", NULL};
    for (size_t i = 0; libs[i] != NULL; i++) {
        if (strstr(name, libs[i]) != NULL) {
            return 1;
        }
    }
    return 0;
}

static int add_object(struct dl_phdr_info *info, size_t size, void *data)
{
    (void)size;
    (void)data;
    if (!counted_object(info->dlpi_name)) {
        return 0;
    }
    for (size_t i = 0; i < info->dlpi_phnum && n_ranges < MAX_RANGES; i++) {
        const ElfW(Phdr) *ph = &info->dlpi_phdr[i];
        if (ph->p_type == PT_LOAD && (ph->p_flags & PF_X)) {
            ranges[n_ranges].lo = info->dlpi_addr + ph->p_vaddr;
            ranges[n_ranges].hi = info->dlpi_addr + ph->p_vaddr + ph->p_memsz;
            n_ranges++;
        }
    }
    return 0;
}

static void write_count(void)
{
    if (count_file == NULL) {
        return;
    }
    FILE *f = fopen(count_file, "w");
    if (f != NULL) {
        fprintf(f, "%ld\n", atomic_load(&counted));
        fclose(f);
    }
}

__attribute__((constructor)) static void init(void)
{
    const char *prog = getenv("DS_FAILALLOC_PROG");
    if (strcmp(program_invocation_short_name, prog ? prog : "dampspec") != 0) {
        return;
    }
    const char *at = getenv("DS_FAILALLOC_AT");
    fail_at = at ? strtol(at, NULL, 10) : 0;
    count_file = getenv("DS_FAILALLOC_COUNT");
    dl_iterate_phdr(add_object, NULL);
    ready = 1;
}

__attribute__((destructor)) static void fini(void)
{
    if (ready) {
        ready = 0;
        write_count();
    }
}

/* 1 when this allocation, requested from address caller, is the one to fail. */
static int should_fail(const void *caller)
{
    if (!ready || suspended) {
        return 0;
    }
    uintptr_t a = (uintptr_t)caller;
    int ours = 0;
    for (size_t i = 0; i < n_ranges; i++) {
        if (a >= ranges[i].lo && a < ranges[i].hi) {
            ours = 1;
            break;
        }
    }
    if (!ours) {
        return 0;
    }
    long k = atomic_fetch_add(&counted, 1) + 1;
    return fail_at > 0 && k == fail_at;
}

void *malloc(size_t n)
{
    if (should_fail(__builtin_return_address(0))) {
        errno = ENOMEM;
        return NULL;
    }
    return __libc_malloc(n);
}

void *calloc(size_t m, size_t n)
{
    if (should_fail(__builtin_return_address(0))) {
        errno = ENOMEM;
        return NULL;
    }
    return __libc_calloc(m, n);
}

void *realloc(void *p, size_t n)
{
    if (should_fail(__builtin_return_address(0))) {
        errno = ENOMEM;
        return NULL;
    }
    return __libc_realloc(p, n);
}

int posix_memalign(void **out, size_t align, size_t n)
{
    if (should_fail(__builtin_return_address(0))) {
        return ENOMEM;
    }
    void *p = __libc_memalign(align, n);
    if (p == NULL) {
        return ENOMEM;
    }
    *out = p;
    return 0;
}

void *aligned_alloc(size_t align, size_t n)
{
    if (should_fail(__builtin_return_address(0))) {
        errno = ENOMEM;
        return NULL;
    }
    return __libc_memalign(align, n);
}

char *strdup(const char *s)
{
    if (should_fail(__builtin_return_address(0))) {
        errno = ENOMEM;
        return NULL;
    }
    size_t n = strlen(s) + 1;
    char *d = __libc_malloc(n);
    if (d != NULL) {
        memcpy(d, s, n);
    }
    return d;
}

char *strndup(const char *s, size_t max)
{
    if (should_fail(__builtin_return_address(0))) {
        errno = ENOMEM;
        return NULL;
    }
    size_t n = strnlen(s, max);
    char *d = __libc_malloc(n + 1);
    if (d != NULL) {
        memcpy(d, s, n);
        d[n] = '\0';
    }
    return d;
}

ssize_t getline(char **line, size_t *cap, FILE *f)
{
    if (should_fail(__builtin_return_address(0))) {
        errno = ENOMEM;
        return -1;
    }
    static ssize_t (*real)(char **, size_t *, FILE *);
    if (real == NULL) {
        real = (ssize_t(*)(char **, size_t *, FILE *))dlsym(RTLD_NEXT, "getline");
    }
    return real(line, cap, f);
}

void *fftw_malloc(size_t n)
{
    if (should_fail(__builtin_return_address(0))) {
        errno = ENOMEM;
        return NULL;
    }
    static void *(*real)(size_t);
    if (real == NULL) {
        real = (void *(*)(size_t))dlsym(RTLD_NEXT, "fftw_malloc");
    }
    return real(n);
}

/* Allocators that fail only as a whole (see the head of this file). */
#define WHOLE_ALLOCATOR(NAME, ...)                                                  \
    void *NAME(__VA_ARGS__);                                                        \
    void *NAME(const void *type, size_t n)                                          \
    {                                                                               \
        if (should_fail(__builtin_return_address(0))) {                             \
            return NULL;                                                            \
        }                                                                           \
        static void *(*real)(const void *, size_t);                                 \
        if (real == NULL) {                                                         \
            real = (void *(*)(const void *, size_t))dlsym(RTLD_NEXT, #NAME);        \
        }                                                                           \
        suspended++;                                                                \
        void *r = real(type, n);                                                    \
        suspended--;                                                                \
        return r;                                                                   \
    }
WHOLE_ALLOCATOR(gsl_multiroot_fsolver_alloc, const void *type, size_t n)
WHOLE_ALLOCATOR(gsl_multimin_fminimizer_alloc, const void *type, size_t n)
