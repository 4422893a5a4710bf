/* A mass-spring-damper driven by a force F: x' = v, v' = (F - c v - k x) / m. Value
   references: 0 x, 1 der(x), 2 v, 3 der(v), 4 F (input), 5 m, 6 c, 7 k (parameters). */
#define MODEL_GUID "{8c4e810f-3df3-4a00-8276-176fa3c9f002}"
#define N_REALS 8
#define N_STATES 2
static const fmi2ValueReference STATES[N_STATES] = {0, 2};
static const fmi2ValueReference DERIVATIVES[N_STATES] = {1, 3};
static const fmi2Real START[N_REALS] = {0.1, 0.0, 0.0, 0.0, 0.0, 2.0, 0.8, 8.0};

static int derivatives(fmi2Real *r)
{
    r[1] = r[2];
    r[3] = (r[4] - r[6] * r[2] - r[7] * r[0]) / r[5];
    return 0;
}
