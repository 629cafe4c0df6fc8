/* fuzz_load.c: libFuzzer harness of the load-case grammar of `dampspec compare --load NAME=SPEC`
 * (cli_parse_load: step:, sweep:, profile: and their options) on the default quarter car and on a half
 * car (first byte), after the common flags are finished.
 * SPDX-License-Identifier: MIT */
#include "../../cli/args.h"

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) {
        return 0;
    }
    char *s = fuzz_string(data + 1, size - 1);
    if (s == NULL || fuzz_names_system_file(s, strlen(s))) {
        free(s);
        return 0;
    }
    cli_common c;
    cli_common_init(&c);
    char model[] = "--model", half[] = "half-roll", cmd[] = "compare";
    char *argv[] = {cmd, model, half, NULL};
    int i = 1;
    if ((data[0] & 1) && cli_take_common_or_fail(&c, "compare", 3, argv, &i) != 0) {
        abort(); /* the fixed flags must parse */
    }
    if (cli_common_finish(&c) == 0) {
        cli_load l;
        if (cli_parse_load(&c, s, &l) == 0) {
            cli_load_free(&l);
        }
    }
    cli_common_free(&c);
    free(s);
    return 0;
}
