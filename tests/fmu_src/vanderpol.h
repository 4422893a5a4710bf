/* The forced Van der Pol oscillator, mu = 1: y' = v, v' = mu (1 - y^2) v - y + u, as the
   built-in problem vanderpol writes it. Value references: 0 y, 1 der(y), 2 v, 3 der(v),
   4 u (input), 5 mu (parameter). y beyond its declared range, |y| > 5, is an error. */
#define MODEL_GUID "{8c4e810f-3df3-4a00-8276-176fa3c9f001}"
#define N_REALS 6
#define N_STATES 2
static const fmi2ValueReference STATES[N_STATES] = {0, 2};
static const fmi2ValueReference DERIVATIVES[N_STATES] = {1, 3};
static const fmi2Real START[N_REALS] = {2.0, 0.0, 0.0, 0.0, 0.0, 1.0};

static int derivatives(fmi2Real *r)
{
    r[1] = r[2];
    r[3] = r[5] * (1.0 - r[0] * r[0]) * r[2] - r[0] + r[4];
    return r[0] < -5.0 || r[0] > 5.0;
}
