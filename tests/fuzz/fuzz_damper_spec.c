/* fuzz_damper_spec.c: libFuzzer harness of the damper SPEC parser (ds_damper_spec_parse: linear,
 * rebound/compression sides, knee triples, table:FILE) and its round trip through ds_damper_spec_format.
 * SPDX-License-Identifier: MIT */
#include <dampspec/damper_spec.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *s = fuzz_string(data, size);
    if (s == NULL || fuzz_names_system_file(s, strlen(s))) {
        free(s);
        return 0;
    }
    ds_damper d;
    ds_error err;
    ds_error_clear(&err);
    if (ds_damper_spec_parse(s, &d, &err) == DS_OK) {
        /* What was accepted prints, and the print reads back. */
        char buf[1024];
        ds_damper_spec_format(&d, buf, sizeof buf);
        ds_damper d2;
        if (strncmp(buf, "table:", 6) != 0 && ds_damper_spec_parse(buf, &d2, &err) != DS_OK) {
            abort();
        }
    }
    free(s);
    return 0;
}
