/* fuzz_study.c: libFuzzer harness of the study loader (ds_study_parse: YAML, every key and value). Files
 * the study names (tables, profiles) are looked up beside a folder that does not exist.
 * SPDX-License-Identifier: MIT */
#include <dampspec/study.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (fuzz_names_system_file((const char *)data, size)) {
        return 0;
    }
    ds_error err;
    ds_error_clear(&err);
    ds_study *s = ds_study_parse((const char *)data, size, "fuzz.yaml", "/nonexistent-fuzz-dir", &err);
    ds_study_free(s);
    return 0;
}
