/* fuzz_common.h: helpers shared by the libFuzzer harnesses of tests/fuzz (see CMakeLists.txt there for
 * how to add one): the input as a NUL-terminated string, or written to a file for the readers that take
 * a path, and a filter for inputs that name device or system files (reading /dev/zero without a size
 * cap is a known defect handled elsewhere, not a parser bug).
 * SPDX-License-Identifier: MIT */
#ifndef DS_FUZZ_COMMON_H
#define DS_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A malloc'd NUL-terminated copy of data (embedded NULs end the string early, as in C). */
static inline char *fuzz_string(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1);
    if (s != NULL) {
        memcpy(s, data, size);
        s[size] = '\0';
    }
    return s;
}

/* 1 when the text names a path the parsers must not be sent to by a fuzzer (device and kernel files). */
static inline int fuzz_names_system_file(const char *s, size_t n)
{
    static const char *const bad[] = {"/dev", "/proc", "/sys", NULL};
    for (size_t i = 0; bad[i] != NULL; i++) {
        size_t k = strlen(bad[i]);
        for (size_t j = 0; j + k <= n; j++) {
            if (memcmp(s + j, bad[i], k) == 0) {
                return 1;
            }
        }
    }
    return 0;
}

/* Write data to a per-process file and return its path (static storage), or NULL. */
static inline const char *fuzz_file(const uint8_t *data, size_t size)
{
    static char path[64];
    if (path[0] == '\0') {
        snprintf(path, sizeof path, "/tmp/ds-fuzz-%ld.csv", (long)getpid());
    }
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        return NULL;
    }
    if (size > 0 && fwrite(data, 1, size, f) != size) {
        fclose(f);
        return NULL;
    }
    if (fclose(f) != 0) {
        return NULL;
    }
    return path;
}

#endif
