/* x' = u as an FMI 2.0 Co-Simulation FMU: over a step of h with the input held, x(t + h) = x(t) + u h,
 * exactly (no solver), so a fixed-step master's result has a closed form. Parameter x0 (the start);
 * output x in mm, input u in m/s (unit conversion of SSP connections). Built by the tests. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_CS_ONLY
#include "fmi2_me_common.h"

enum { X0, U, X, NREALS };
typedef struct { double r[NREALS]; double time; int initialized; } Model;

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2CoSimulation) return NULL;
    Model *m = calloc(1, sizeof(Model));
    m->r[X0] = 1.0;
    return m;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    ((Model *)c)->time = t0;
    return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = c;
    m->r[X] = m->r[X0];
    m->initialized = 1;
    return fmi2OK;
}
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    if (!m->initialized) m->r[X] = m->r[X0];
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NREALS) return fmi2Error; value[k] = vr[k] == X ? 1000.0 * m->r[X] : m->r[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] == X || vr[k] >= NREALS || (vr[k] == X0 && m->initialized)) return fmi2Error;
        m->r[vr[k]] = value[k];
    }
    return fmi2OK;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Model *m = c;
    m->r[X] += m->r[U] * h;
    m->time = t + h;
    return fmi2OK;
}
