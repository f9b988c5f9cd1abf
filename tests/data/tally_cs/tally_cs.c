/* A tally of typed inputs as an FMI 2.0 Co-Simulation FMU: every step adds the Integer input `n` to the
 * Integer output `total` (from the Integer parameter `offset`) and, while the Boolean input `gate` is true
 * (false if the Boolean parameter `invert` is set), the Real input `r` times the step to the Real output
 * `area`; the Boolean output `open` is the gate's state at once (feed-through); the String output `echo` is
 * the String input `label` as it was when the last step began. Inputs are held over a step.
 * Built by the tests: Integer, Boolean and String connections and parameters of an SSP, against libcosim. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
#define COSIM_FMU_TYPED
#define COSIM_FMU_CS_ONLY
#include "fmi2_me_common.h"

enum { R, AREA, NREALS };           /* Real value references */
enum { N, OFFSET, TOTAL, NINTS };   /* Integer value references */
enum { GATE, INVERT, OPEN, NBOOLS };  /* Boolean value references */
enum { LABEL, ECHO, NSTRINGS };       /* String value references */
#define MAX_TEXT 256
typedef struct { double r[NREALS]; int i[NINTS]; int b[NBOOLS]; char s[NSTRINGS][MAX_TEXT]; int initialised; } Model;

static int is_open(const Model *m) { return m->b[GATE] != m->b[INVERT]; }
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2CoSimulation) return NULL;
    return calloc(1, sizeof(Model));
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) { return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = c;
    m->i[TOTAL] = m->i[OFFSET];
    strcpy(m->s[ECHO], m->s[LABEL]);
    m->initialised = 1;
    return fmi2OK;
}
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NREALS) return fmi2Error; value[k] = ((Model *)c)->r[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] != R) return fmi2Error; ((Model *)c)->r[R] = value[k]; }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= NINTS) return fmi2Error;
        v[k] = (vr[k] == TOTAL && !m->initialised) ? m->i[OFFSET] : m->i[vr[k]];
    }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] == N || (vr[k] == OFFSET && !m->initialised)) m->i[vr[k]] = v[k];
        else return fmi2Error;
    }
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Model *m = c;
    m->b[OPEN] = is_open(m);
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NBOOLS) return fmi2Error; v[k] = m->b[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Model *m = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] == GATE || (vr[k] == INVERT && !m->initialised)) m->b[vr[k]] = v[k] != fmi2False;
        else return fmi2Error;
    }
    return fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NSTRINGS) return fmi2Error; v[k] = ((Model *)c)->s[vr[k]]; }
    return fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != LABEL || v[k] == NULL || strlen(v[k]) >= MAX_TEXT) return fmi2Error;
        strcpy(((Model *)c)->s[LABEL], v[k]);
    }
    return fmi2OK;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Model *m = c;
    if (is_open(m)) m->r[AREA] += m->r[R] * h;
    m->i[TOTAL] += m->i[N];
    strcpy(m->s[ECHO], m->s[LABEL]);
    return fmi2OK;
}
