/* A feed-through as an FMI 2.0 Co-Simulation FMU: the output y is the input u, at once (direct
 * feed-through), whatever the step. Built by the tests: a Co-Simulation output that jumps (a bouncing
 * ball's velocity) passed on one way is exact and never a coupling that fails to converge. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_CS_ONLY
#include "fmi2_me_common.h"

enum { U, Y, NREALS };
typedef struct { double r[NREALS]; double time; } Model;

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2CoSimulation) return NULL;
    return calloc(1, sizeof(Model));
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    ((Model *)c)->time = t0;
    return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    m->r[Y] = m->r[U];
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NREALS) return fmi2Error; value[k] = m->r[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] != U) return fmi2Error; ((Model *)c)->r[U] = value[k]; }
    return fmi2OK;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) { ((Model *)c)->time = t + h; return fmi2OK; }
