/* model.c: vehicle parameters and the assembled linear model (M, C, K, road-input matrices, damper
 * mounts) of the 1-DoF and 2-DoF quarter car (thesis eqs. 2.1-2.3) and the 4-DoF half cars (roll:
 * eqs. 2.4-2.13 with anti-roll bar; pitch: the same structure with a wheelbase delay) and the 7-DoF
 * full car (bounce, pitch, roll, four wheels; a damper per corner; anti-roll bars per axle).
 * SPDX-License-Identifier: MIT */
#include <dampspec/model.h>

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- parameter table ------------------------------------------------------------------------- */

/* One vehicle parameter: CLI short name, field name (thesis notation), unit, offset in ds_vehicle,
 * and whether zero is allowed (damping and the anti-roll bar may be absent; everything else is a
 * mass, an inertia, a stiffness, a length or a speed and must be positive). */
typedef struct param_info {
    const char *name;
    const char *field;
    const char *unit;
    size_t offset;
    int zero_ok;
} param_info;

#define PARAM(short_name, fld, unit, zero_ok)                                                                          \
    {                                                                                                                  \
        short_name, #fld, unit, offsetof(ds_vehicle, fld), zero_ok                                                     \
    }

/* A field inside an array: its name in messages given explicitly ("k_fl"). */
#define PARAM_AT(short_name, text, fld, unit, zero_ok)                                                                \
    {                                                                                                                  \
        short_name, text, unit, offsetof(ds_vehicle, fld), zero_ok                                                     \
    }

static const param_info params[] = {
    PARAM("ms", m_s, "kg", 0),       PARAM("mu", m_u, "kg", 0),     PARAM("ks", k_s, "N/m", 0),
    PARAM("kt", k_t, "N/m", 0),      PARAM("ct", c_t, "N s/m", 1),  PARAM("m", m, "kg", 0),
    PARAM("ix", i_x, "kg m^2", 0),   PARAM("iy", i_y, "kg m^2", 0), PARAM("m1", m_1, "kg", 0),
    PARAM("m2", m_2, "kg", 0),       PARAM("k", k, "N/m", 0),       PARAM("k1", k_1, "N/m", 0),
    PARAM("k2", k_2, "N/m", 0),      PARAM("b1", b_1, "m", 0),      PARAM("b2", b_2, "m", 0),
    PARAM("kr", k_r, "N m/rad", 1),  PARAM("a1", a_1, "m", 0),      PARAM("a2", a_2, "m", 0),
    PARAM("speed", speed, "m/s", 0),
    PARAM("arb", arb, "N m/rad", 1),
    /* full car */
    PARAM("a", a, "m", 0),           PARAM("b", b, "m", 0),         PARAM("tf", t_f, "m", 0),
    PARAM("tr", t_r, "m", 0),        PARAM("y-cg", y_cg, "m", 2),   PARAM("k-front", k_front, "N/m", 0),
    PARAM("k-rear", k_rear, "N/m", 0), PARAM("mu-front", mu_front, "kg", 0), PARAM("mu-rear", mu_rear, "kg", 0),
    PARAM("arb-front", arb_front, "N m/rad", 1), PARAM("arb-rear", arb_rear, "N m/rad", 1),
    PARAM_AT("k-fl", "k_fl", k_corner[0], "N/m", 1), PARAM_AT("k-fr", "k_fr", k_corner[1], "N/m", 1),
    PARAM_AT("k-rl", "k_rl", k_corner[2], "N/m", 1), PARAM_AT("k-rr", "k_rr", k_corner[3], "N/m", 1),
    PARAM_AT("mu-fl", "mu_fl", mu_corner[0], "kg", 1), PARAM_AT("mu-fr", "mu_fr", mu_corner[1], "kg", 1),
    PARAM_AT("mu-rl", "mu_rl", mu_corner[2], "kg", 1), PARAM_AT("mu-rr", "mu_rr", mu_corner[3], "kg", 1),
};

#define N_PARAMS (sizeof params / sizeof params[0])

/* The parameters each kind reads (CLI short names), in display order. */
static const char *const kind_params[DS_MODEL_COUNT][28] = {
    [DS_MODEL_QUARTER1] = {"ms", "ks", NULL},
    [DS_MODEL_QUARTER2] = {"ms", "mu", "ks", "kt", "ct", NULL},
    [DS_MODEL_HALF_ROLL] = {"m", "ix", "m1", "m2", "k", "kt", "ct", "b1", "b2", "kr", "arb", NULL},
    [DS_MODEL_HALF_PITCH] = {"m", "iy", "m1", "m2", "k1", "k2", "kt", "ct", "a1", "a2", "speed", NULL},
    [DS_MODEL_FULL] = {"m",        "ix",      "iy",        "a",        "b",     "tf",    "tr",
                       "y-cg",     "k-front", "k-rear",    "mu-front", "mu-rear", "kt",  "ct",
                       "arb-front", "arb-rear", "speed",   "k-fl",     "k-fr",  "k-rl",  "k-rr",
                       "mu-fl",    "mu-fr",   "mu-rl",     "mu-rr",    NULL},
};

static const char *const kind_names[DS_MODEL_COUNT] = {
    [DS_MODEL_QUARTER1] = "quarter1",
    [DS_MODEL_QUARTER2] = "quarter2",
    [DS_MODEL_HALF_ROLL] = "half-roll",
    [DS_MODEL_HALF_PITCH] = "half-pitch",
    [DS_MODEL_FULL] = "full",
};

/* Look a parameter up by its short name ("ms") or its field name ("m_s"). */
static const param_info *find_param(const char *name)
{
    if (name == NULL) {
        return NULL;
    }
    for (size_t i = 0; i < N_PARAMS; i++) {
        if (strcmp(name, params[i].name) == 0 || strcmp(name, params[i].field) == 0) {
            return &params[i];
        }
    }
    return NULL;
}

static double *field_of(ds_vehicle *v, const param_info *p)
{
    return (double *)(void *)((char *)v + p->offset);
}

static double field_value(const ds_vehicle *v, const param_info *p)
{
    return *(const double *)(const void *)((const char *)v + p->offset);
}

static int kind_valid(ds_model_kind kind)
{
    return (int)kind >= 0 && kind < DS_MODEL_COUNT;
}

/* The error for a name find_param() does not know. */
static ds_status unknown_param(const char *name, ds_error *err)
{
    return ds_error_set(err, DS_EINVAL, name, NAN,
                        "unknown vehicle parameter '%s': expected one of ms mu ks kt ct m ix iy m1 m2 k k1 k2 "
                        "b1 b2 kr arb a1 a2 speed a b tf tr y-cg k-front k-rear mu-front mu-rear arb-front "
                        "arb-rear k-fl k-fr k-rl k-rr mu-fl mu-fr mu-rl mu-rr",
                        name != NULL ? name : "(null)");
}

/* ---- vehicle parameters ---------------------------------------------------------------------- */

/* Every field is filled, whatever the kind, so switching kind later keeps thesis values. An unknown
 * kind gives the quarter2 reference car (the header's contract has no error path here). */
void ds_vehicle_default(ds_vehicle *v, ds_model_kind kind)
{
    assert(v != NULL);
    memset(v, 0, sizeof *v);
    v->kind = kind_valid(kind) ? kind : DS_MODEL_QUARTER2;

    /* Quarter cars, thesis Table 3.2 (c_s = 2113.62 N s/m is the damper's, not the vehicle's). */
    v->m_s = 439.38;
    v->m_u = 42.27;
    v->k_s = 22589.2;
    v->k_t = 200000.0;
    v->c_t = 352.27;

    /* Half cars, thesis Table A.1. The table is titled "half-car roll model" but lists I_y and a_1
     * (pitch notation); we take its 820 kg m^2 as both the roll inertia I_x and the pitch inertia
     * I_y, and its 0.7 m as b_1 = b_2 (roll) and a_1 = a_2 (pitch): these are the thesis's own
     * numbers, not measured ones. The table gives no tyre damping, so c_t = 0 for the half cars,
     * and no anti-roll bar, so k_R = 0. */
    if (v->kind == DS_MODEL_HALF_ROLL || v->kind == DS_MODEL_HALF_PITCH) {
        v->c_t = 0.0;
    }
    v->m = 878.76;
    v->i_x = 820.0;
    v->i_y = 820.0;
    v->m_1 = 42.27;
    v->m_2 = 42.27;
    v->k = 22589.2;
    v->k_1 = 22589.2;
    v->k_2 = 22589.2;
    v->b_1 = 0.7;
    v->b_2 = 0.7;
    v->k_r = 0.0;
    v->a_1 = 0.7;
    v->a_2 = 0.7;
    /* Forward speed for the wheelbase delay: 20 m/s (72 km/h) is our choice, the thesis states none. */
    v->speed = 20.0;
    v->arb = 0.0;

    /* Full car: the thesis's car on four corners. Twice the half car's mass and inertias on two
     * corners per axle and per side, so that its bounce and pitch are the half-pitch car's and its roll
     * the half-roll car's (same frequencies and damping ratios, with the same damper at every corner);
     * 1.4 m track = b_1 + b_2. Roll and pitch inertia 2 x 820 kg m^2. No tyre damping, no bars. */
    v->a = 0.7;
    v->b = 0.7;
    v->t_f = 1.4;
    v->t_r = 1.4;
    v->y_cg = 0.0;
    v->k_front = 22589.2;
    v->k_rear = 22589.2;
    v->mu_front = 42.27;
    v->mu_rear = 42.27;
    v->arb_front = 0.0;
    v->arb_rear = 0.0;
    if (v->kind == DS_MODEL_FULL) {
        v->c_t = 0.0;
        v->m = 2.0 * 878.76;
        v->i_x = 2.0 * 820.0;
        v->i_y = 2.0 * 820.0;
    }
}

ds_status ds_vehicle_set(ds_vehicle *v, const char *name, double value, ds_error *err)
{
    const param_info *p = find_param(name);
    if (p == NULL) {
        return unknown_param(name, err);
    }
    *field_of(v, p) = value;
    return DS_OK;
}

/* The spring and unsprung mass a full car's corner c (FL FR RL RR) uses: its override, else its axle's. */
static double corner_k(const ds_vehicle *v, size_t c)
{
    return v->k_corner[c] != 0.0 ? v->k_corner[c] : (c < 2 ? v->k_front : v->k_rear);
}

static double corner_mu(const ds_vehicle *v, size_t c)
{
    return v->mu_corner[c] != 0.0 ? v->mu_corner[c] : (c < 2 ? v->mu_front : v->mu_rear);
}

ds_status ds_vehicle_get(const ds_vehicle *v, const char *name, double *value, ds_error *err)
{
    const param_info *p = find_param(name);
    if (p == NULL) {
        return unknown_param(name, err);
    }
    *value = field_value(v, p);
    for (size_t c = 0; c < 4; c++) {
        if (p->offset == offsetof(ds_vehicle, k_corner) + c * sizeof(double)) {
            *value = corner_k(v, c);
        } else if (p->offset == offsetof(ds_vehicle, mu_corner) + c * sizeof(double)) {
            *value = corner_mu(v, c);
        }
    }
    return DS_OK;
}

size_t ds_vehicle_param_names(ds_model_kind kind, const char *names[], size_t cap)
{
    if (!kind_valid(kind)) {
        return 0;
    }
    size_t n = 0;
    while (kind_params[kind][n] != NULL) {
        if (n < cap && names != NULL) {
            names[n] = kind_params[kind][n];
        }
        n++;
    }
    return n;
}

const char *ds_vehicle_param_unit(const char *name)
{
    const param_info *p = find_param(name);
    return p != NULL ? p->unit : "";
}

int ds_vehicle_param_range(const char *name)
{
    const param_info *p = find_param(name);
    return p != NULL ? p->zero_ok : -1;
}

/* Full car geometry beyond each parameter's own range: the CoG inside the track of both axles (a and
 * b > 0, checked per parameter, put it inside the wheelbase). */
static ds_status check_full_geometry(const ds_vehicle *v, ds_error *err)
{
    if (v->kind != DS_MODEL_FULL) {
        return DS_OK;
    }
    const double half = 0.5 * fmin(v->t_f, v->t_r);
    if (!(fabs(v->y_cg) < half)) {
        return ds_error_set(err, DS_EINVAL, "y_cg", v->y_cg,
                            "y_cg = %g m: the CoG must lie inside the track, |y_cg| < min(t_f, t_r) / 2 = %g m",
                            v->y_cg, half);
    }
    return DS_OK;
}

/* Wide but finite physical ranges per unit (issue 9): beyond them the modal solution and the
 * integrator lose every digit (a 1e-300 kg body, a 1e300 N/m spring), so they are refused up front,
 * naming the parameter. Each bound is far outside any road vehicle: a 1 g to 10000 t mass, a spring of
 * 1e-9 to 1e13 N/m (the matcher's search box, 1e-12..1e12 of a reference rate, stays inside it). */
typedef struct param_range {
    const char *unit;
    double lo, hi;
} param_range;

static const param_range ranges[] = {
    {"kg", 1e-3, 1e7},     {"kg m^2", 1e-3, 1e8}, {"N/m", 1e-9, 1e13}, {"N s/m", 0.0, 1e9},
    {"N m/rad", 0.0, 1e13}, {"m", 1e-3, 1e3},      {"m/s", 1e-2, 1e3},
};

ds_status ds_vehicle_param_bounds(const char *name, double *lo, double *hi)
{
    const param_info *p = find_param(name);
    if (p == NULL) {
        return DS_EINVAL;
    }
    for (size_t i = 0; i < sizeof ranges / sizeof ranges[0]; i++) {
        if (strcmp(ranges[i].unit, p->unit) == 0) {
            *lo = p->zero_ok ? 0.0 : ranges[i].lo;
            *hi = ranges[i].hi;
            return DS_OK;
        }
    }
    *lo = 0.0;
    *hi = INFINITY;
    return DS_OK;
}

ds_status ds_vehicle_check(const ds_vehicle *v, ds_error *err)
{
    if (v == NULL) {
        return ds_error_set(err, DS_EINVAL, "vehicle", NAN, "vehicle is NULL");
    }
    if (!kind_valid(v->kind)) {
        return ds_error_set(err, DS_EINVAL, "kind", (double)v->kind,
                            "model kind = %d: must be quarter1, quarter2, half-roll, half-pitch or full", (int)v->kind);
    }
    for (size_t i = 0; kind_params[v->kind][i] != NULL; i++) {
        const param_info *p = find_param(kind_params[v->kind][i]);
        assert(p != NULL);
        double x = field_value(v, p);
        if (p->zero_ok == 2 && isfinite(x)) {
            continue; /* any finite value (y-cg); its range is the geometry's, below */
        }
        const int bad = p->zero_ok ? !(x >= 0.0) : !(x > 0.0);
        if (bad || !isfinite(x)) {
            return ds_error_set(err, DS_EINVAL, p->field, x, "%s = %g %s: must be %s%s", p->field, x, p->unit,
                                isfinite(x) ? "" : "finite and ", p->zero_ok ? ">= 0" : "> 0");
        }
        double lo = 0.0, hi = INFINITY;
        ds_vehicle_param_bounds(p->name, &lo, &hi);
        if (x < lo || x > hi) {
            return ds_error_set(err, DS_EINVAL, p->field, x, "%s = %g %s: outside the physical range [%g, %g] %s",
                                p->field, x, p->unit, lo, hi, p->unit);
        }
    }
    return check_full_geometry(v, err);
}

const char *ds_model_kind_name(ds_model_kind kind)
{
    return kind_valid(kind) ? kind_names[kind] : "unknown";
}

ds_status ds_model_kind_parse(const char *text, ds_model_kind *kind, ds_error *err)
{
    for (int k = 0; k < DS_MODEL_COUNT; k++) {
        if (text != NULL && strcmp(text, kind_names[k]) == 0) {
            *kind = (ds_model_kind)k;
            return DS_OK;
        }
    }
    return ds_error_set(err, DS_EINVAL, "model", NAN,
                        "model = '%s': must be quarter1, quarter2, half-roll, half-pitch or full",
                        text != NULL ? text : "(null)");
}

/* ---- assembly -------------------------------------------------------------------------------- */

/* Add s * a a^T to the dof x dof matrix X: a spring or damper of rate s acting along the kinematic
 * vector a contributes its energy 1/2 s (a . q)^2, whose Hessian is s a a^T. */
static void add_outer(double X[DS_MAX_DOF][DS_MAX_DOF], const double a[DS_MAX_DOF], double s, size_t dof)
{
    for (size_t i = 0; i < dof; i++) {
        for (size_t j = 0; j < dof; j++) {
            X[i][j] += s * a[i] * a[j];
        }
    }
}

/* Tyre w under coordinate d: stiffness and damping on the diagonal, road input into that row. */
static void add_tyre(ds_model *md, size_t w, size_t d, double k_t, double c_t)
{
    md->wheel_dof[w] = d;
    md->k_tyre[w] = k_t;
    md->c_tyre[w] = c_t;
    md->K[d][d] += k_t;
    md->C[d][d] += c_t;
    md->Kt[d][w] = k_t;
    md->Ct[d][w] = c_t;
}

/* The model's sizes: coordinates, road inputs, damper mounts, and whether a tyre carries it. */
static void set_sizes(ds_model *md, size_t dof, size_t n_wheels, size_t n_mounts, int has_tyre)
{
    md->dof = dof;
    md->n_wheels = n_wheels;
    md->n_mounts = n_mounts;
    md->has_tyre = has_tyre;
}

/* Names of a half car's coordinates and of its two sides (mount j stands over wheel j). */
typedef struct half_names {
    const char *coord[DS_MAX_DOF];
    const char *side[DS_MAX_WHEELS];
} half_names;

static const half_names roll_names = {{"bounce", "roll", "left_wheel", "right_wheel"}, {"left", "right"}};
static const half_names pitch_names = {{"bounce", "pitch", "front_wheel", "rear_wheel"}, {"front", "rear"}};

/* The 4-DoF half car q = [x, angle, x_1, x_2] shared by roll and pitch: body mass m and inertia, the
 * wheels m_1, m_2 on their tyres, and suspension j (spring k_j, damper mount j) acting along the
 * kinematic vector g_j, which carries the geometry (where each suspension point sits on the body). */
static void build_half(ds_model *md, const ds_vehicle *v, double inertia, const double g_1[DS_MAX_DOF], double k_1,
                       const double g_2[DS_MAX_DOF], double k_2, const half_names *names)
{
    set_sizes(md, 4, 2, 2, 1);
    md->M[0][0] = v->m;
    md->M[1][1] = inertia;
    md->M[2][2] = v->m_1;
    md->M[3][3] = v->m_2;
    add_outer(md->K, g_1, k_1, md->dof);
    add_outer(md->K, g_2, k_2, md->dof);
    add_tyre(md, 0, 2, v->k_t, v->c_t);
    add_tyre(md, 1, 3, v->k_t, v->c_t);
    memcpy(md->g[0], g_1, sizeof md->g[0]);
    memcpy(md->g[1], g_2, sizeof md->g[1]);
    for (size_t i = 0; i < md->dof; i++) {
        md->coord[i] = names->coord[i];
    }
    for (size_t w = 0; w < md->n_wheels; w++) {
        md->mount[w] = names->side[w];
        md->wheel[w] = names->side[w];
    }
    md->angular[1] = 1;
}

/* The 7-DoF full car q = [x, theta, phi, x_fl, x_fr, x_rl, x_rr]. Corner c sits at (x_c forward of
 * the CoG, y_c left of it): FL (a, t_f/2 - y_cg), FR (a, -t_f/2 - y_cg), RL (-b, t_r/2 - y_cg),
 * RR (-b, -t_r/2 - y_cg). Its body point moves x - x_c theta + y_c phi (theta nose down, phi left
 * side up, as the half cars), so suspension c (spring k_c, damper mount c) acts along
 * g_c = [1, -x_c, y_c, -e_c] and contributes k_c g_c g_c^T. The anti-roll bar of an axle of track t
 * resists body roll relative to the axle's wheel roll: its energy 1/2 k_arb (phi - (x_left -
 * x_right) / t)^2 along [0, 0, 1, -1/t, +1/t, 0, 0] (front). Tyre c stands under wheel c; the rear
 * wheels meet the road (a + b) / speed after the front ones. */
static void build_full(ds_model *md, const ds_vehicle *v)
{
    static const char *const coord[DS_MAX_DOF] = {"bounce", "pitch", "roll", "fl_wheel", "fr_wheel", "rl_wheel",
                                                  "rr_wheel"};
    static const char *const corner[4] = {"fl", "fr", "rl", "rr"};
    const double xc[4] = {v->a, v->a, -v->b, -v->b};
    const double yc[4] = {0.5 * v->t_f - v->y_cg, -0.5 * v->t_f - v->y_cg, 0.5 * v->t_r - v->y_cg,
                          -0.5 * v->t_r - v->y_cg};
    set_sizes(md, 7, 4, 4, 1);
    md->M[0][0] = v->m;
    md->M[1][1] = v->i_y;
    md->M[2][2] = v->i_x;
    for (size_t c = 0; c < 4; c++) {
        double g[DS_MAX_DOF] = {1.0, -xc[c], yc[c], 0.0, 0.0, 0.0, 0.0};
        g[3 + c] = -1.0;
        md->M[3 + c][3 + c] = corner_mu(v, c);
        add_outer(md->K, g, corner_k(v, c), md->dof);
        add_tyre(md, c, 3 + c, v->k_t, v->c_t);
        memcpy(md->g[c], g, sizeof md->g[c]);
        md->mount[c] = corner[c];
        md->wheel[c] = corner[c];
        md->x_pos[c] = xc[c];
        md->y_pos[c] = yc[c];
        md->delay[c] = c < 2 ? 0.0 : (v->a + v->b) / v->speed;
        md->anti_sign[c] = (c % 2 == 0) ? 1.0 : -1.0;
    }
    const double bar_f[DS_MAX_DOF] = {0.0, 0.0, 1.0, -1.0 / v->t_f, 1.0 / v->t_f, 0.0, 0.0};
    const double bar_r[DS_MAX_DOF] = {0.0, 0.0, 1.0, 0.0, 0.0, -1.0 / v->t_r, 1.0 / v->t_r};
    add_outer(md->K, bar_f, v->arb_front, md->dof);
    add_outer(md->K, bar_r, v->arb_rear, md->dof);
    for (size_t i = 0; i < md->dof; i++) {
        md->coord[i] = coord[i];
    }
    md->angular[1] = 1;
    md->angular[2] = 1;
}

ds_status ds_model_build(ds_model *model, const ds_vehicle *v, ds_error *err)
{
    ds_status s = ds_vehicle_check(v, err);
    if (s != DS_OK) {
        return s;
    }
    ds_model md;
    memset(&md, 0, sizeof md);
    md.kind = v->kind;
    md.vehicle = *v;
    for (size_t i = 0; i < DS_MAX_MOUNTS; i++) {
        md.mount[i] = "";
    }
    for (size_t i = 0; i < DS_MAX_WHEELS; i++) {
        md.wheel[i] = "";
        md.sign[i] = 1.0;
        md.anti_sign[i] = i == 1 ? -1.0 : 1.0; /* half cars: the second wheel (full car: below) */
    }

    switch (v->kind) {
    case DS_MODEL_QUARTER1:
        /* Eq. 2.1: m xddot + c (xdot - ydot) + k (x - y) = 0. No wheel: spring and damper stand on
         * the road, so the spring feeds the road height in (Kt = k_s) and the damper sees
         * v = xdot - ydot (g = [1], gy = [-1]). The single "wheel" is the road contact point. */
        set_sizes(&md, 1, 1, 1, 0);
        md.M[0][0] = v->m_s;
        md.K[0][0] = v->k_s;
        md.Kt[0][0] = v->k_s;
        md.g[0][0] = 1.0;
        md.gy[0][0] = -1.0;
        md.wheel_dof[0] = 0;
        md.coord[0] = "body";
        break;

    case DS_MODEL_QUARTER2: {
        /* Eqs. 2.2-2.3 with tyre damping: q = [x_s, x_u], damper across the two masses. */
        const double g[DS_MAX_DOF] = {1.0, -1.0, 0.0, 0.0};
        set_sizes(&md, 2, 1, 1, 1);
        md.M[0][0] = v->m_s;
        md.M[1][1] = v->m_u;
        add_outer(md.K, g, v->k_s, md.dof);
        add_tyre(&md, 0, 1, v->k_t, v->c_t);
        memcpy(md.g[0], g, sizeof g);
        md.coord[0] = "body";
        md.coord[1] = "wheel";
        break;
    }

    case DS_MODEL_HALF_ROLL: {
        /* Eqs. 2.4-2.13: q = [x, phi, x_1, x_2]. The left suspension point moves x + b_1 phi, the
         * right one x - b_2 phi, so the left damper extends at xdot + b_1 phidot - xdot_1 and the
         * right at xdot - b_2 phidot - xdot_2. Summing k g g^T over both sides gives eq. 2.11; the
         * anti-roll bar k_R resists body roll alone (eq. 2.5), as in the thesis. */
        const double gl[DS_MAX_DOF] = {1.0, v->b_1, -1.0, 0.0};
        const double gr[DS_MAX_DOF] = {1.0, -v->b_2, 0.0, -1.0};
        build_half(&md, v, v->i_x, gl, v->k, gr, v->k, &roll_names);
        md.K[1][1] += v->k_r;
        /* The bar in the full car's form: body roll relative to the wheels' roll (x_1 - x_2) / track. */
        const double track = v->b_1 + v->b_2;
        const double bar[DS_MAX_DOF] = {0.0, 1.0, -1.0 / track, 1.0 / track};
        add_outer(md.K, bar, v->arb, md.dof);
        md.y_pos[0] = v->b_1;
        md.y_pos[1] = -v->b_2;
        break;
    }

    case DS_MODEL_HALF_PITCH: {
        /* q = [x, theta, x_1, x_2], theta positive nose down: the front suspension point moves
         * x - a_1 theta, the rear one x + a_2 theta. The rear wheel meets the same road
         * (a_1 + a_2) / speed seconds after the front one. */
        const double gf[DS_MAX_DOF] = {1.0, -v->a_1, -1.0, 0.0};
        const double gb[DS_MAX_DOF] = {1.0, v->a_2, 0.0, -1.0};
        build_half(&md, v, v->i_y, gf, v->k_1, gb, v->k_2, &pitch_names);
        md.delay[0] = 0.0;
        md.delay[1] = (v->a_1 + v->a_2) / v->speed;
        md.x_pos[0] = v->a_1;
        md.x_pos[1] = -v->a_2;
        break;
    }

    case DS_MODEL_FULL:
        build_full(&md, v);
        break;

    default:
        assert(0 && "kind checked above");
        return ds_error_set(err, DS_EINVAL, "kind", (double)v->kind, "unknown model kind %d", (int)v->kind);
    }

    *model = md;
    return DS_OK;
}

/* ---- linear(ised) forms ---------------------------------------------------------------------- */

void ds_model_linear_damping(const ds_model *model, const double c_mount[], double C_lin[DS_MAX_DOF][DS_MAX_DOF],
                             double Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS])
{
    const size_t dof = model->dof;
    assert(c_mount != NULL || model->n_mounts == 0);
    /* A damper of slope c along g with road term gy exerts -g c (g . qdot + gy . ydot): the first
     * part adds c g g^T to the damping matrix, the second moves -c g gy^T to the road-rate side. */
    for (size_t i = 0; i < dof; i++) {
        for (size_t j = 0; j < dof; j++) {
            C_lin[i][j] = model->C[i][j];
        }
        for (size_t w = 0; w < model->n_wheels; w++) {
            Ct_lin[i][w] = model->Ct[i][w];
        }
    }
    for (size_t m = 0; m < model->n_mounts; m++) {
        const double c = c_mount[m];
        for (size_t i = 0; i < dof; i++) {
            for (size_t j = 0; j < dof; j++) {
                C_lin[i][j] += c * model->g[m][i] * model->g[m][j];
            }
            for (size_t w = 0; w < model->n_wheels; w++) {
                Ct_lin[i][w] -= c * model->g[m][i] * model->gy[m][w];
            }
        }
    }
}

/* Right-hand-side columns of the state-space solve: -K, -C_lin, Kt, Ct_lin and the offset. */
#define RHS_COLS (2 * DS_MAX_DOF + 2 * DS_MAX_WHEELS + 1)

/* Solve M X = R in place for ncol <= RHS_COLS right-hand sides (R is dof x ncol) by Gaussian
 * elimination with partial pivoting. M is diagonal for every model we
 * build, but a caller may hand us an edited model, so we do not rely on it. M is positive definite
 * after ds_vehicle_check; a zero pivot is a state our own code must never reach. */
static void solve_mass(const double M[DS_MAX_DOF][DS_MAX_DOF], size_t dof, double R[DS_MAX_DOF][RHS_COLS], size_t ncol)
{
    double a[DS_MAX_DOF][DS_MAX_DOF];
    memcpy(a, M, sizeof a);
    for (size_t k = 0; k < dof; k++) {
        size_t piv = k;
        for (size_t i = k + 1; i < dof; i++) {
            if (fabs(a[i][k]) > fabs(a[piv][k])) {
                piv = i;
            }
        }
        assert(a[piv][k] != 0.0 && "mass matrix singular");
        if (piv != k) {
            for (size_t j = 0; j < dof; j++) {
                double t = a[k][j];
                a[k][j] = a[piv][j];
                a[piv][j] = t;
            }
            for (size_t j = 0; j < ncol; j++) {
                double t = R[k][j];
                R[k][j] = R[piv][j];
                R[piv][j] = t;
            }
        }
        for (size_t i = k + 1; i < dof; i++) {
            double l = a[i][k] / a[k][k];
            if (l == 0.0) {
                continue;
            }
            for (size_t j = k; j < dof; j++) {
                a[i][j] -= l * a[k][j];
            }
            for (size_t j = 0; j < ncol; j++) {
                R[i][j] -= l * R[k][j];
            }
        }
    }
    for (size_t k = dof; k-- > 0;) {
        for (size_t j = 0; j < ncol; j++) {
            double s = R[k][j];
            for (size_t i = k + 1; i < dof; i++) {
                s -= a[k][i] * R[i][j];
            }
            R[k][j] = s / a[k][k];
        }
    }
}

void ds_model_state_space(const ds_model *model, const double c_mount[], const double f_mount[],
                          double A[DS_MAX_STATE][DS_MAX_STATE], double B0[DS_MAX_STATE][DS_MAX_WHEELS],
                          double B1[DS_MAX_STATE][DS_MAX_WHEELS], double b[DS_MAX_STATE])
{
    const size_t dof = model->dof;
    const size_t nw = model->n_wheels;
    double C_lin[DS_MAX_DOF][DS_MAX_DOF];
    double Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
    ds_model_linear_damping(model, c_mount, C_lin, Ct_lin);

    /* Right-hand sides of M qddot = -K q - C_lin qdot + Kt y + Ct_lin ydot - sum_j g_j f_j, side by
     * side: columns [-K | -C_lin | Kt | Ct_lin | -sum g f], solved for M^-1 of each in one go. */
    double Rw[DS_MAX_DOF][RHS_COLS];
    const size_t c_k = 0, c_c = dof, c_kt = 2 * dof, c_ct = 2 * dof + nw, c_b = 2 * dof + 2 * nw;
    const size_t ncol = c_b + 1;
    assert(ncol <= RHS_COLS);
    for (size_t i = 0; i < dof; i++) {
        for (size_t j = 0; j < dof; j++) {
            Rw[i][c_k + j] = -model->K[i][j];
            Rw[i][c_c + j] = -C_lin[i][j];
        }
        for (size_t w = 0; w < nw; w++) {
            Rw[i][c_kt + w] = model->Kt[i][w];
            Rw[i][c_ct + w] = Ct_lin[i][w];
        }
        double fsum = 0.0;
        if (f_mount != NULL) {
            for (size_t m = 0; m < model->n_mounts; m++) {
                fsum += model->g[m][i] * f_mount[m];
            }
        }
        Rw[i][c_b] = -fsum;
    }
    solve_mass(model->M, dof, Rw, ncol);

    /* xdot = [qdot; qddot]: the upper half is the identity on the velocities. */
    for (size_t i = 0; i < 2 * dof; i++) {
        for (size_t j = 0; j < 2 * dof; j++) {
            A[i][j] = 0.0;
        }
        for (size_t w = 0; w < nw; w++) {
            B0[i][w] = 0.0;
            B1[i][w] = 0.0;
        }
        if (b != NULL) {
            b[i] = 0.0;
        }
    }
    for (size_t i = 0; i < dof; i++) {
        A[i][dof + i] = 1.0;
        for (size_t j = 0; j < dof; j++) {
            A[dof + i][j] = Rw[i][c_k + j];
            A[dof + i][dof + j] = Rw[i][c_c + j];
        }
        for (size_t w = 0; w < nw; w++) {
            B0[dof + i][w] = Rw[i][c_kt + w];
            B1[dof + i][w] = Rw[i][c_ct + w];
        }
        if (b != NULL) {
            b[dof + i] = Rw[i][c_b];
        }
    }
}
