/* json_memory.c: jansson reports a failed allocation only through the return value of the call that
 * made it (json_object_set_new returns -1 and drops the key), so a document built by many calls can
 * come out silently incomplete. The command installs this allocator once; any failed jansson
 * allocation in the process is remembered, and the outputs (cli_print_json, cli_write_text, the exit
 * status in main) turn it into "out of memory" (exit 1) instead of printing the incomplete document.
 * SPDX-License-Identifier: MIT */
#include "args.h"

#include <stdatomic.h>
#include <stdlib.h>

static atomic_int json_failed;

static void *tracked_malloc(size_t n)
{
    void *p = malloc(n);
    if (p == NULL) {
        atomic_store(&json_failed, 1);
    }
    return p;
}

void cli_json_track_memory(void)
{
    json_set_alloc_funcs(tracked_malloc, free);
}

int cli_json_out_of_memory(void)
{
    return atomic_load(&json_failed);
}
