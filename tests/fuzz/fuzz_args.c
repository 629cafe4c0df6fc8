/* fuzz_args.c: libFuzzer harness of the command line's common option parser (cli/args.c): the input is
 * split at newlines into argv, every token offered to cli_take_common_or_fail, then cli_common_finish
 * validates and builds the model (the CLI's messages go to stderr; the runs use -close_fd_mask).
 * Inputs naming device or kernel files are skipped (fuzz_common.h).
 * SPDX-License-Identifier: MIT */
#include "../../cli/args.h"

#include "fuzz_common.h"

#define MAX_ARGS 64

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *s = fuzz_string(data, size);
    if (s == NULL || fuzz_names_system_file(s, strlen(s))) {
        free(s);
        return 0;
    }
    char *argv[MAX_ARGS + 1];
    int argc = 0;
    argv[argc++] = "simulate";
    for (char *tok = s; argc < MAX_ARGS;) {
        char *nl = strchr(tok, '\n');
        if (nl != NULL) {
            *nl = '\0';
        }
        argv[argc++] = tok;
        if (nl == NULL) {
            break;
        }
        tok = nl + 1;
    }
    argv[argc] = NULL;
    cli_common c;
    cli_common_init(&c);
    int rc = 0;
    for (int i = 1; i < argc && rc == 0;) {
        rc = cli_take_common_or_fail(&c, "simulate", argc, argv, &i);
    }
    if (rc == 0) {
        (void)cli_common_finish(&c);
    }
    cli_common_free(&c);
    free(s);
    return 0;
}
