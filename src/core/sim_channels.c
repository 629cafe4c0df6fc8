/* sim_channels.c: what each model's simulation records: the channel tables (name, unit, quantity and
 * coordinate, mount or wheel index) in the order of ds_sim_run's columns (sim.h lists them).
 * SPDX-License-Identifier: MIT */
#include "sim_impl.h"

static const ch_desc channels_quarter1[] = {
    {"time", "s", CH_TIME, 0},
    {"road", "m", CH_ROAD, 0},
    {"road_velocity", "m/s", CH_ROAD_RATE, 0},
    {"body_displacement", "m", CH_Q, 0},
    {"body_velocity", "m/s", CH_QDOT, 0},
    {"body_acceleration", "m/s^2", CH_QDDOT, 0},
    {"body_jerk", "m/s^3", CH_JERK, 0},
    {"travel", "m", CH_TRAVEL, 0},
    {"damper_velocity", "m/s", CH_DAMPER_VELOCITY, 0},
    {"damper_force", "N", CH_DAMPER_FORCE, 0},
    {"damper_region", "", CH_DAMPER_REGION, 0},
};

static const ch_desc channels_quarter2[] = {
    {"time", "s", CH_TIME, 0},
    {"road", "m", CH_ROAD, 0},
    {"road_velocity", "m/s", CH_ROAD_RATE, 0},
    {"body_displacement", "m", CH_Q, 0},
    {"body_velocity", "m/s", CH_QDOT, 0},
    {"body_acceleration", "m/s^2", CH_QDDOT, 0},
    {"body_jerk", "m/s^3", CH_JERK, 0},
    {"wheel_displacement", "m", CH_Q, 1},
    {"wheel_velocity", "m/s", CH_QDOT, 1},
    {"wheel_acceleration", "m/s^2", CH_QDDOT, 1},
    {"travel", "m", CH_TRAVEL, 0},
    {"damper_velocity", "m/s", CH_DAMPER_VELOCITY, 0},
    {"damper_force", "N", CH_DAMPER_FORCE, 0},
    {"damper_region", "", CH_DAMPER_REGION, 0},
    {"tyre_force", "N", CH_TYRE_FORCE, 0},
};

#define HALF_CAR_CHANNELS(ANGLE, ANGLE_RATE, ANGLE_ACC, W0, W1)                                                  \
    {                                                                                                         \
        {"time", "s", CH_TIME, 0}, {W0 "_road", "m", CH_ROAD, 0}, {W0 "_road_velocity", "m/s", CH_ROAD_RATE, 0}, \
            {W1 "_road", "m", CH_ROAD, 1}, {W1 "_road_velocity", "m/s", CH_ROAD_RATE, 1},                        \
            {"bounce_displacement", "m", CH_Q, 0}, {"bounce_velocity", "m/s", CH_QDOT, 0},                      \
            {"bounce_acceleration", "m/s^2", CH_QDDOT, 0}, {"bounce_jerk", "m/s^3", CH_JERK, 0},                \
            {ANGLE, "rad", CH_Q, 1}, {ANGLE_RATE, "rad/s", CH_QDOT, 1}, {ANGLE_ACC, "rad/s^2", CH_QDDOT, 1},    \
            {W0 "_wheel_displacement", "m", CH_Q, 2}, {W0 "_wheel_velocity", "m/s", CH_QDOT, 2},                \
            {W0 "_wheel_acceleration", "m/s^2", CH_QDDOT, 2}, {W1 "_wheel_displacement", "m", CH_Q, 3},         \
            {W1 "_wheel_velocity", "m/s", CH_QDOT, 3}, {W1 "_wheel_acceleration", "m/s^2", CH_QDDOT, 3},        \
            {W0 "_travel", "m", CH_TRAVEL, 0}, {W0 "_damper_velocity", "m/s", CH_DAMPER_VELOCITY, 0},           \
            {W0 "_damper_force", "N", CH_DAMPER_FORCE, 0}, {W0 "_damper_region", "", CH_DAMPER_REGION, 0},      \
            {W1 "_travel", "m", CH_TRAVEL, 1}, {W1 "_damper_velocity", "m/s", CH_DAMPER_VELOCITY, 1},           \
            {W1 "_damper_force", "N", CH_DAMPER_FORCE, 1}, {W1 "_damper_region", "", CH_DAMPER_REGION, 1},      \
            {W0 "_tyre_force", "N", CH_TYRE_FORCE, 0}, {W1 "_tyre_force", "N", CH_TYRE_FORCE, 1},               \
    }

/* Full car: the body's bounce, pitch and roll, then per wheel (FL FR RL RR) its road, wheel and tyre,
 * per mount its travel and damper. */
#define FULL_WHEEL(W, I)                                                                                        \
    {W "_road", "m", CH_ROAD, I}, {W "_road_velocity", "m/s", CH_ROAD_RATE, I},                                \
        {W "_wheel_displacement", "m", CH_Q, 3 + I}, {W "_wheel_velocity", "m/s", CH_QDOT, 3 + I},             \
        {W "_wheel_acceleration", "m/s^2", CH_QDDOT, 3 + I}, {W "_travel", "m", CH_TRAVEL, I},                 \
        {W "_damper_velocity", "m/s", CH_DAMPER_VELOCITY, I}, {W "_damper_force", "N", CH_DAMPER_FORCE, I},    \
        {W "_damper_region", "", CH_DAMPER_REGION, I}, {W "_tyre_force", "N", CH_TYRE_FORCE, I}

static const ch_desc channels_full[] = {
    {"time", "s", CH_TIME, 0},
    {"bounce_displacement", "m", CH_Q, 0},
    {"bounce_velocity", "m/s", CH_QDOT, 0},
    {"bounce_acceleration", "m/s^2", CH_QDDOT, 0},
    {"bounce_jerk", "m/s^3", CH_JERK, 0},
    {"pitch", "rad", CH_Q, 1},
    {"pitch_rate", "rad/s", CH_QDOT, 1},
    {"pitch_acceleration", "rad/s^2", CH_QDDOT, 1},
    {"roll", "rad", CH_Q, 2},
    {"roll_rate", "rad/s", CH_QDOT, 2},
    {"roll_acceleration", "rad/s^2", CH_QDDOT, 2},
    FULL_WHEEL("fl", 0),
    FULL_WHEEL("fr", 1),
    FULL_WHEEL("rl", 2),
    FULL_WHEEL("rr", 3),
};

static const ch_desc channels_half_roll[] = HALF_CAR_CHANNELS("roll", "roll_rate", "roll_acceleration", "left", "right");
static const ch_desc channels_half_pitch[] =
    HALF_CAR_CHANNELS("pitch", "pitch_rate", "pitch_acceleration", "front", "rear");

const ch_desc *ds_sim_channel_table(ds_model_kind kind, size_t *n_ch)
{
    switch (kind) {
    case DS_MODEL_QUARTER1:
        *n_ch = sizeof channels_quarter1 / sizeof channels_quarter1[0];
        return channels_quarter1;
    case DS_MODEL_QUARTER2:
        *n_ch = sizeof channels_quarter2 / sizeof channels_quarter2[0];
        return channels_quarter2;
    case DS_MODEL_HALF_ROLL:
        *n_ch = sizeof channels_half_roll / sizeof channels_half_roll[0];
        return channels_half_roll;
    case DS_MODEL_FULL:
        *n_ch = sizeof channels_full / sizeof channels_full[0];
        return channels_full;
    default:
        *n_ch = sizeof channels_half_pitch / sizeof channels_half_pitch[0];
        return channels_half_pitch;
    }
}
