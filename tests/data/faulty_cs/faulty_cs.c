/* A misbehaving FMI 2.0 Co-Simulation FMU for the tests of cosim's process isolation: the output `y` is
 * the FMU's own time (y(t_k) = t_k at every communication point, exact), `steps` counts its steps. With
 * `mode` 1 its fmi2DoStep from a time t >= `fault_time` writes through a null pointer (a segmentation
 * fault), with `mode` 2 it never returns (an endless loop), with `mode` 3 it returns fmi2Error; `mode` 0
 * is a normal FMU. */
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_CS_ONLY
#include "fmi2_me_common.h"

enum { Y, STEPS, MODE, FAULT_TIME, NVARS };  /* Real value references */
typedef struct { double v[NVARS]; } Model;

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2CoSimulation) return NULL;
    return calloc(1, sizeof(Model));
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    ((Model *)c)->v[Y] = t0;
    return fmi2OK;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    for (size_t i = 0; i < n; i++) { if (vr[i] >= NVARS) return fmi2Error; value[i] = ((Model *)c)->v[vr[i]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    for (size_t i = 0; i < n; i++) { if (vr[i] != MODE && vr[i] != FAULT_TIME) return fmi2Error; ((Model *)c)->v[vr[i]] = value[i]; }
    return fmi2OK;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Model *m = c;
    if (t >= m->v[FAULT_TIME] - 1e-9) {
        if (m->v[MODE] == 1) { volatile int *null = NULL; *null = 1; }  /* a segmentation fault */
        if (m->v[MODE] == 2) { for (volatile int forever = 1; forever;) {} }  /* a call that never returns */
        if (m->v[MODE] == 3) return fmi2Error;                                 /* a step that fails */
    }
    m->v[Y] = t + h;
    m->v[STEPS] += 1;
    return fmi2OK;
}
