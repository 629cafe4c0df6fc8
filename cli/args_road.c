/* args_road.c: the command-line flags of random roads (ISO 8608 or a power-law PSD), (1 - cos) bumps and
 * potholes, and the car's optional limits (gravity, tyre lift-off, bump and rebound stops): parsed after
 * the model is built so that --speed and --rate can be checked against the road's band.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"

#define DEFAULT_SPEED 20.0      /* m/s */
#define DEFAULT_N_LO 0.011      /* cycles/m */
#define DEFAULT_N_HI 2.83       /* cycles/m */
#define DEFAULT_LINES 64        /* lines per octave */
#define DEFAULT_FADE 2.0        /* s */

void cli_help_road(FILE *out)
{
    fprintf(out,
            "  --road iso8608:CLASS | psd:GD0[,W]   random road: ISO 8608 class A-H (geometric-mean Gd(n0) at\n"
            "                                       n0 = 0.1 cycles/m, w = 2) or Gd(n0) = GD0 m^3 with waviness W\n"
            "                                       (default 2), harmonic superposition with random phases\n"
            "    --speed V (m/s, default 20)  --length L (m; sets --duration L/V)  --seed N (default 1)\n"
            "    --band N_LO,N_HI (cycles/m, default 0.011,2.83)  --lines N (per octave, default 64)\n"
            "    --fade T (s, raised-cosine fade-in, default 2)  --tracks identical|independent|coherent\n"
            "    (half-roll: left and right wheel paths; coherent = isotropic surface, Dodds and Robson 1973)\n"
            "  --bump H,L[,T0]                      (1 - cos) bump of height H m (negative: a dip) and length L m\n"
            "                                       at --speed, starting at T0 s (default 0)\n"
            "  --pothole D,L[,T0]                   rectangular pothole D m deep and L m long at --speed\n"
            "CAR LIMITS (off by default, so the thesis's linear tyre and free travel stay as they are):\n"
            "  --gravity                            static loads: tyre force also as total load (N)\n"
            "  --lift-off                           tyres only push: contact is lost at zero load (implies --gravity)\n"
            "  --bump-stop GAP,K  --rebound-stop GAP,K\n"
            "                                       linear stop springs K N/m engaged past GAP m of travel from\n"
            "                                       static (compression / extension; imply --gravity)\n");
}

static const char **slot_of(cli_common *c, const char *name)
{
    struct cli_road_pending *r = &c->roadp;
    static const char *const names[] = {"road", "bump", "pothole", "band",      "tracks",       "seed",
                                        "length", "lines", "fade", "bump-stop", "rebound-stop"};
    const char **slots[] = {&r->road, &r->bump, &r->pothole, &r->band, &r->tracks, &r->seed,
                            &r->length, &r->lines, &r->fade, &r->bump_stop, &r->rebound_stop};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        if (strcmp(name, names[k]) == 0) {
            return slots[k];
        }
    }
    return NULL;
}

int cli_take_road(cli_common *c, const char *name, const char *flag, const char *value, int inline_value, int *i)
{
    if (strcmp(name, "gravity") == 0 || strcmp(name, "lift-off") == 0) {
        if (inline_value) {
            fprintf(stderr, "dampspec: error: %s takes no value\n", flag);
            return -1;
        }
        *(name[0] == 'g' ? &c->roadp.gravity : &c->roadp.lift_off) = 1;
        *i += 1;
        return 1;
    }
    const char **slot = slot_of(c, name);
    if (slot == NULL) {
        return 0;
    }
    if (value == NULL || (!inline_value && strncmp(value, "--", 2) == 0)) {
        fprintf(stderr, "dampspec: error: %s needs a value (see --help)\n", flag);
        return -1;
    }
    if (*slot != NULL) {
        fprintf(stderr, "dampspec: error: %s given twice (%s, then %s): give each option once\n", flag, *slot, value);
        return -1;
    }
    int is_input = strcmp(name, "road") == 0 || strcmp(name, "bump") == 0 || strcmp(name, "pothole") == 0;
    if (is_input) {
        static const char *const stable[] = {"--road", "--bump", "--pothole"};
        const char *st = name[0] == 'r' ? stable[0] : (name[0] == 'b' ? stable[1] : stable[2]);
        if (c->pending.input_flag != NULL && strcmp(c->pending.input_flag, st) != 0) {
            fprintf(stderr, "dampspec: error: %s and %s are alternatives: give one road input\n", c->pending.input_flag,
                    st);
            return -1;
        }
        c->pending.input_flag = st;
    }
    *slot = value;
    *i += inline_value ? 1 : 2;
    return 1;
}

int cli_road_uses_speed(const cli_common *c)
{
    return c->roadp.road != NULL || c->roadp.bump != NULL || c->roadp.pothole != NULL;
}

/* Comma-separated numbers: how many (at most cap) or -1 if one is not a finite number. */
static int numbers(const char *text, double v[], int cap)
{
    int k = 0;
    const char *p = text;
    for (;;) {
        char *end = NULL;
        errno = 0;
        double x = strtod(p, &end);
        if (end == p || errno != 0 || !isfinite(x) || k >= cap) {
            return -1;
        }
        v[k++] = x;
        if (*end == '\0') {
            return k;
        }
        if (*end != ',') {
            return -1;
        }
        p = end + 1;
    }
}

static int road_speed(const cli_common *c, double *v)
{
    *v = DEFAULT_SPEED;
    for (size_t k = 0; k < c->pending.n_params; k++) {
        if (strcmp(c->pending.params[k].name, "speed") == 0) {
            *v = c->pending.params[k].value;
        }
    }
    return 0;
}

static int parse_seed(const char *text, unsigned long *seed)
{
    char *end = NULL;
    errno = 0;
    if (text[0] == '-' || text[0] == '+' || text[0] == '\0') {
        end = (char *)text;
    }
    unsigned long long v = end == text ? 0 : strtoull(text, &end, 10);
    if (end == text || *end != '\0' || errno != 0 || v > 4294967295ULL) {
        fprintf(stderr, "dampspec: error: --seed = %s: must be a whole number from 0 to 4294967295\n", text);
        return 2;
    }
    *seed = (unsigned long)v;
    return 0;
}

static int finish_random(cli_common *c, double speed)
{
    struct cli_road_pending *r = &c->roadp;
    ds_error err;
    ds_error_clear(&err);
    double gd0 = 0.0, w = 2.0;
    if (strncmp(r->road, "iso8608:", 8) == 0) {
        if (ds_iso8608_class_gd0(r->road + 8, &gd0, &err) != DS_OK) {
            fprintf(stderr, "dampspec: error: --road %s: unknown ISO 8608 class '%s' (accepted A, B, C, D, E, F, G, H)\n",
                    r->road, r->road + 8);
            return 2;
        }
    } else if (strncmp(r->road, "psd:", 4) == 0) {
        double v[2];
        int k = numbers(r->road + 4, v, 2);
        if (k < 1 || !(v[0] > 0.0) || (k == 2 && !(v[1] > 0.0 && v[1] < 10.0))) {
            fprintf(stderr, "dampspec: error: --road %s: must be psd:GD0[,W] with Gd(n0) GD0 > 0 (m^3) and "
                            "waviness 0 < W < 10\n",
                    r->road);
            return 2;
        }
        gd0 = v[0];
        w = k == 2 ? v[1] : 2.0;
    } else {
        fprintf(stderr, "dampspec: error: --road %s: accepted iso8608:CLASS (A-H) or psd:GD0[,W]\n", r->road);
        return 2;
    }
    double n_lo = DEFAULT_N_LO, n_hi = DEFAULT_N_HI;
    if (r->band != NULL) {
        double v[2];
        if (numbers(r->band, v, 2) != 2 || !(v[0] > 0.0) || !(v[1] > v[0])) {
            fprintf(stderr, "dampspec: error: --band %s: must be N_LO,N_HI with 0 < N_LO < N_HI (cycles/m)\n", r->band);
            return 2;
        }
        n_lo = v[0];
        n_hi = v[1];
    }
    double nyquist = 0.5 * c->sim.rate;
    if (!(n_hi * speed < nyquist)) {
        fprintf(stderr,
                "dampspec: error: --band %g,%g cycles/m at --speed %g m/s reaches %g Hz: must stay inside (0, %g Hz), "
                "the Nyquist frequency of --rate %g (raise --rate or lower the band)\n",
                n_lo, n_hi, speed, n_hi * speed, nyquist, c->sim.rate);
        return 2;
    }
    unsigned long seed = 1;
    if (r->seed != NULL && parse_seed(r->seed, &seed) != 0) {
        return 2;
    }
    size_t lines = DEFAULT_LINES;
    if (r->lines != NULL) {
        if (cli_parse_size("--lines", r->lines, &lines) != 0) {
            return 2;
        }
        if (lines < 1 || lines > 4096) {
            fprintf(stderr, "dampspec: error: --lines = %s: must be a whole number from 1 to 4096 (per octave)\n",
                    r->lines);
            return 2;
        }
    }
    double fade = DEFAULT_FADE;
    if (r->fade != NULL) {
        if (cli_parse_double("--fade", r->fade, &fade) != 0) {
            return 2;
        }
        if (!(fade >= 0.0)) {
            fprintf(stderr, "dampspec: error: --fade = %s: must be a number >= 0 (s)\n", r->fade);
            return 2;
        }
    }
    ds_track_mode tracks = DS_TRACKS_IDENTICAL;
    if (r->tracks != NULL) {
        if (strcmp(r->tracks, "identical") == 0) {
            tracks = DS_TRACKS_IDENTICAL;
        } else if (strcmp(r->tracks, "independent") == 0) {
            tracks = DS_TRACKS_INDEPENDENT;
        } else if (strcmp(r->tracks, "coherent") == 0) {
            tracks = DS_TRACKS_COHERENT;
        } else {
            fprintf(stderr, "dampspec: error: --tracks = %s: must be identical, independent or coherent\n", r->tracks);
            return 2;
        }
        if (c->model.kind != DS_MODEL_HALF_ROLL) {
            fprintf(stderr, "dampspec: error: --tracks applies to --model half-roll (two wheel paths), not to --model %s\n",
                    ds_model_kind_name(c->model.kind));
            return 2;
        }
    }
    double width = c->model.kind == DS_MODEL_HALF_ROLL ? c->vehicle.b_1 + c->vehicle.b_2 : 1.5;
    if (ds_road_lines_alloc(gd0, w, n_lo, n_hi, speed, fade, (unsigned)lines, seed, tracks, width, &c->road_lines,
                            &err) != DS_OK ||
        ds_road_random(&c->road, c->road_lines, &err) != DS_OK) {
        ds_error_prefix(&err, "--road");
        return cli_error(&err, 2);
    }
    return 0;
}

static int finish_event(cli_common *c, double speed, int pothole)
{
    const char *flag = pothole ? "--pothole" : "--bump";
    const char *text = pothole ? c->roadp.pothole : c->roadp.bump;
    double v[3];
    int k = numbers(text, v, 3);
    if (k < 2) {
        fprintf(stderr, "dampspec: error: %s %s: must be %s,L[,T0] (m, m, s)\n", flag, text, pothole ? "D" : "H");
        return 2;
    }
    ds_error err;
    ds_error_clear(&err);
    double t0 = k == 3 ? v[2] : 0.0;
    ds_status st = pothole ? ds_road_pothole(&c->road, v[0], v[1], speed, t0, &err)
                           : ds_road_bump(&c->road, v[0], v[1], speed, t0, &err);
    if (st != DS_OK) {
        ds_error_prefix(&err, flag);
        return cli_error(&err, 2);
    }
    return 0;
}

static int parse_stop(const char *flag, const char *text, double *gap, double *k)
{
    double v[2];
    if (numbers(text, v, 2) != 2) {
        fprintf(stderr, "dampspec: error: %s %s: must be GAP,K (travel gap m > 0, stop rate N/m > 0)\n", flag, text);
        return 2;
    }
    if (!(v[0] > 0.0)) {
        fprintf(stderr, "dampspec: error: %s %s: gap GAP = %g m: must be > 0 (travel from static before the stop)\n",
                flag, text, v[0]);
        return 2;
    }
    if (!(v[1] > 0.0)) {
        fprintf(stderr, "dampspec: error: %s %s: rate K = %g N/m: must be > 0\n", flag, text, v[1]);
        return 2;
    }
    *gap = v[0];
    *k = v[1];
    return 0;
}

int cli_finish_road_extra(cli_common *c)
{
    struct cli_road_pending *r = &c->roadp;
    int uses = cli_road_uses_speed(c);
    double speed;
    road_speed(c, &speed);
    if (!uses) {
        const char *stray = r->band     ? "--band"
                            : r->seed   ? "--seed"
                            : r->lines  ? "--lines"
                            : r->fade   ? "--fade"
                            : r->tracks ? "--tracks"
                            : r->length ? "--length"
                                        : NULL;
        if (stray != NULL) {
            fprintf(stderr, "dampspec: error: %s applies to a road input (--road, --bump or --pothole)\n", stray);
            return 2;
        }
    } else if (r->road == NULL) {
        const char *stray = r->band ? "--band" : r->seed ? "--seed" : r->lines ? "--lines" : r->fade ? "--fade"
                                                                    : r->tracks ? "--tracks" : NULL;
        if (stray != NULL) {
            fprintf(stderr, "dampspec: error: %s applies to --road only\n", stray);
            return 2;
        }
    }
    if (uses && c->pending.phase_given) {
        fprintf(stderr, "dampspec: error: --phase applies to --step, --sweep or --profile (a road has its tracks: "
                        "--tracks)\n");
        return 2;
    }
    int rc = 0;
    if (r->road != NULL) {
        rc = finish_random(c, speed);
    } else if (r->bump != NULL) {
        rc = finish_event(c, speed, 0);
    } else if (r->pothole != NULL) {
        rc = finish_event(c, speed, 1);
    }
    if (rc != 0) {
        return rc;
    }
    if (uses) {
        c->road_given = 1;
    }
    if (r->length != NULL) {
        double L;
        if (cli_parse_double("--length", r->length, &L) != 0) {
            return 2;
        }
        if (!(L > 0.0)) {
            fprintf(stderr, "dampspec: error: --length = %s: must be a number > 0 (m)\n", r->length);
            return 2;
        }
        for (size_t k = 0; k < c->pending.n_seen; k++) {
            if (strcmp(c->pending.seen[k].name, "duration") == 0) {
                fprintf(stderr, "dampspec: error: --length and --duration are alternatives: give one\n");
                return 2;
            }
        }
        c->sim.duration = L / speed;
    }
    /* The car's limits. */
    if (r->bump_stop != NULL && parse_stop("--bump-stop", r->bump_stop, &c->sim.bump_gap, &c->sim.bump_k) != 0) {
        return 2;
    }
    if (r->rebound_stop != NULL &&
        parse_stop("--rebound-stop", r->rebound_stop, &c->sim.rebound_gap, &c->sim.rebound_k) != 0) {
        return 2;
    }
    c->sim.lift_off = r->lift_off;
    c->sim.gravity = r->gravity || r->lift_off || r->bump_stop != NULL || r->rebound_stop != NULL;
    if (r->lift_off && !c->model.has_tyre) {
        fprintf(stderr, "dampspec: error: --lift-off needs a tyre: --model %s has none (quarter2, half-roll, "
                        "half-pitch or full)\n",
                ds_model_kind_name(c->model.kind));
        return 2;
    }
    return 0;
}
