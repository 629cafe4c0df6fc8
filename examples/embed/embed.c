/* embed.c: a program of its own on an installed libdampspec: the modes of the thesis's reference quarter
 * car (Table 3.2: m_s 439.38 kg, k_s 22589.2 N/m, c_s 2113.62 N s/m, m_u 42.27 kg, k_t 200000 N/m,
 * c_t 352.27 N s/m), printed as `dampspec modes` prints its table. Build it by pkg-config
 *     cc embed.c $(pkg-config --cflags --libs dampspec) -o embed
 * or with CMake (CMakeLists.txt here: find_package(dampspec)).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>

#include <dampspec/dampspec.h>

/* "%.6f" or "-" where there is no number, as the command's table. */
static void cell(char *buf, size_t n, double x)
{
    if (isfinite(x)) {
        snprintf(buf, n, "%.6f", x);
    } else {
        snprintf(buf, n, "-");
    }
}

int main(void)
{
    ds_error err;
    ds_init(&err); /* GSL's aborting error handler off: the library reports GSL failures as statuses */
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2); /* the reference car */
    ds_model model;
    ds_damper damper;
    ds_modes modes;
    if (ds_model_build(&model, &v, &err) != DS_OK || ds_damper_linear(&damper, 2113.62, &err) != DS_OK ||
        ds_modes_compute(&model, &damper, 1, &modes, &err) != DS_OK) {
        fprintf(stderr, "embed: error: %s\n", err.msg);
        return 1;
    }
    printf("libdampspec %s (headers %s)\n", ds_version(NULL, NULL, NULL), DS_VERSION_STRING);
    printf("%-24s %12s %16s %10s %14s %14s\n", "mode", "f_n [Hz]", "omega_n [rad/s]", "zeta [-]", "Re p [rad/s]",
           "Im p [rad/s]");
    for (size_t i = 0; i < modes.n; i++) {
        const ds_mode *m = &modes.mode[i];
        char f[32], w[32], z[32], re[32], im[32];
        cell(f, sizeof f, m->f_n);
        cell(w, sizeof w, m->omega_n);
        cell(z, sizeof z, m->zeta);
        cell(re, sizeof re, m->re);
        cell(im, sizeof im, m->im);
        printf("%-24s %12s %16s %10s %14s %14s\n", m->label ? m->label : "?", f, w, z, re, im);
    }
    return 0;
}
