/* A minimal FMI 2.0 model-exchange implementation over one model header.

   The model header (MODEL, a quoted file name given with -D) defines MODEL_GUID, N_REALS (the
   Real variables, value references 0 .. N_REALS-1), N_STATES, the value references STATES[]
   and DERIVATIVES[], the start values START[] and derivatives(r), which writes the
   derivatives into r from the other entries of r and returns 0, or 1 where the model is
   not valid (fmi2GetDerivatives then logs it and returns fmi2Error, as a failed assert
   would). Everything that is not a Real is refused: these models have none. Written for
   the tests of arso_bench.fmu, after the FMI 2.0 standard (Modelica Association, FMI
   2.0.4, sections 2.1 and 3.2). */
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#include MODEL

typedef struct {
    fmi2Real r[N_REALS];
    fmi2Real time;
    const fmi2CallbackFunctions *functions;
    char name[64];
} Instance;

static const char *TYPES_PLATFORM = fmi2TypesPlatform;
static const char *VERSION = fmi2Version;

const char *fmi2GetTypesPlatform(void) { return TYPES_PLATFORM; }
const char *fmi2GetVersion(void) { return VERSION; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[])
{ return fmi2OK; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String resources, const fmi2CallbackFunctions *f,
                              fmi2Boolean visible, fmi2Boolean logging)
{
    Instance *m;
    if (type != fmi2ModelExchange || guid == NULL || strcmp(guid, MODEL_GUID) != 0) return NULL;
    m = calloc(1, sizeof(Instance));
    if (m == NULL) return NULL;
    memcpy(m->r, START, sizeof(m->r));
    m->functions = f;
    strncpy(m->name, name != NULL ? name : "", sizeof(m->name) - 1);
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol,
                               fmi2Real start, fmi2Boolean stopDefined, fmi2Real stop)
{ ((Instance *)c)->time = start; return fmi2OK; }

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { return fmi2OK; }

fmi2Status fmi2Reset(fmi2Component c)
{ memcpy(((Instance *)c)->r, START, sizeof(START)); return fmi2OK; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    Instance *m = c;
    size_t i;
    derivatives(m->r);
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_REALS) return fmi2Error;
        v[i] = m->r[vr[i]];
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real v[])
{
    Instance *m = c;
    size_t i;
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_REALS) return fmi2Error;
        m->r[vr[i]] = v[i];
    }
    return fmi2OK;
}

#define REFUSE_GET(name, T) \
    fmi2Status name(fmi2Component c, const fmi2ValueReference vr[], size_t n, T v[]) \
    { return n == 0 ? fmi2OK : fmi2Error; }
#define REFUSE_SET(name, T) \
    fmi2Status name(fmi2Component c, const fmi2ValueReference vr[], size_t n, const T v[]) \
    { return n == 0 ? fmi2OK : fmi2Error; }
REFUSE_GET(fmi2GetInteger, fmi2Integer)
REFUSE_GET(fmi2GetBoolean, fmi2Boolean)
REFUSE_GET(fmi2GetString, fmi2String)
REFUSE_SET(fmi2SetInteger, fmi2Integer)
REFUSE_SET(fmi2SetBoolean, fmi2Boolean)
REFUSE_SET(fmi2SetString, fmi2String)

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size)
{ return fmi2Error; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t size)
{ return fmi2Error; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t size,
                                   fmi2FMUstate *s)
{ return fmi2Error; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[],
                                        size_t nu, const fmi2ValueReference k[], size_t nk,
                                        const fmi2Real dk[], fmi2Real du[])
{ return fmi2Error; }

fmi2Status fmi2EnterEventMode(fmi2Component c) { return fmi2OK; }

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    memset(info, 0, sizeof(*info));
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { return fmi2OK; }

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSet,
                                       fmi2Boolean *event, fmi2Boolean *terminate)
{ *event = fmi2False; *terminate = fmi2False; return fmi2OK; }

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((Instance *)c)->time = t; return fmi2OK; }

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n)
{
    Instance *m = c;
    size_t i;
    if (n != N_STATES) return fmi2Error;
    for (i = 0; i < n; i++) m->r[STATES[i]] = x[i];
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t n)
{
    Instance *m = c;
    size_t i;
    if (n != N_STATES) return fmi2Error;
    if (derivatives(m->r) != 0) {
        m->functions->logger(m->functions->componentEnvironment, m->name, fmi2Error,
                             "logStatusError", "the model is not valid at x[0] = %g",
                             m->r[STATES[0]]);
        return fmi2Error;
    }
    for (i = 0; i < n; i++) dx[i] = m->r[DERIVATIVES[i]];
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t n)
{ return n == 0 ? fmi2OK : fmi2Error; }

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n)
{
    Instance *m = c;
    size_t i;
    if (n != N_STATES) return fmi2Error;
    for (i = 0; i < n; i++) x[i] = m->r[STATES[i]];
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) x[i] = 1.0;
    return fmi2OK;
}
