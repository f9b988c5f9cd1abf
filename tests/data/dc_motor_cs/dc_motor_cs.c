/* DC shunt motor (Eqs. 3.19-3.22 of the dissertation) as a minimal FMI 2.0 Co-Simulation FMU.
 * With L_a = 0 the armature current is algebraic, I_a = (E_s - K_phi w) / R_a; with L_a > 0 it is a
 * state integrated over each communication step by RK4 sub-steps (h_internal, 10 us) with the input held. The FMU can
 * get and set its state (a copy of the instance), so a master can control the step by doubling.
 * Built by the tests (gcc + fmpy's FMI 2 headers); it exists to exercise cosim's CS path. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define NVARS 12
typedef struct {
    double v[NVARS]; /* z, poles, a, phi, R_a, L_a, E_s, w, tau, I_a, P_el, h_internal */
    double time;
    int initialized;
} Model;

enum { Z, POLES, A, PHI, RA, LA, ES, W, TAU, IA, PEL, HI };

static double k_phi(const Model *m) { return m->v[Z] * m->v[POLES] * m->v[PHI] / (2.0 * M_PI * m->v[A]); }

static void outputs(Model *m) {
    double k = k_phi(m);
    if (m->v[LA] <= 0.0) m->v[IA] = (m->v[ES] - k * m->v[W]) / m->v[RA];
    m->v[TAU] = k * m->v[IA];
    m->v[PEL] = m->v[ES] * m->v[IA];
}

static double didt(const Model *m, double i) { return (m->v[ES] - k_phi(m) * m->v[W] - m->v[RA] * i) / m->v[LA]; }

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) { return fmi2OK; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (type != fmi2CoSimulation) return NULL;
    Model *m = calloc(1, sizeof(Model));
    double start[NVARS] = {100, 8, 2, 0.025, 0.2, 0, 48, 0, 0, 0, 0, 1e-5};
    memcpy(m->v, start, sizeof(start));
    return m;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol, fmi2Real t0, fmi2Boolean stopDef, fmi2Real t1) {
    ((Model *)c)->time = t0;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = c;
    if (m->v[RA] <= 0.0 || !(m->v[HI] > 0.0)) return fmi2Error;
    if (m->v[LA] > 0.0) m->v[IA] = 0.0;
    m->initialized = 1;
    outputs(m);
    return fmi2OK;
}
fmi2Status fmi2Terminate(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { return fmi2OK; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = c;
    if (m->initialized) outputs(m);
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= NVARS) return fmi2Error;
        value[i] = m->v[vr[i]];
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= NVARS || (vr[i] >= TAU && vr[i] != HI)) return fmi2Error;
        m->v[vr[i]] = value[i];
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { return n ? fmi2Error : fmi2OK; }

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    Model *copy = malloc(sizeof(Model));
    memcpy(copy, c, sizeof(Model));
    *state = copy;
    return fmi2OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) { memcpy(c, state, sizeof(Model)); return fmi2OK; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) { free(*state); *state = NULL; return fmi2OK; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size) { *size = sizeof(Model); return fmi2OK; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t size) { memcpy(b, s, sizeof(Model)); return fmi2OK; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t size, fmi2FMUstate *s) {
    Model *copy = malloc(sizeof(Model));
    memcpy(copy, b, sizeof(Model));
    *s = copy;
    return fmi2OK;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference z[],
                                        size_t nz, const fmi2Real dz[], fmi2Real dv[]) { return fmi2Error; }

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]) { return fmi2Error; }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) { return fmi2Error; }
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Model *m = c;
    if (m->v[LA] > 0.0) {
        int n = (int)ceil(h / m->v[HI]);
        double dt = h / n, i = m->v[IA];
        for (int k = 0; k < n; k++) {
            double k1 = didt(m, i), k2 = didt(m, i + dt / 2 * k1), k3 = didt(m, i + dt / 2 * k2), k4 = didt(m, i + dt * k3);
            i += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
        m->v[IA] = i;
    }
    m->time = t + h;
    outputs(m);
    return isfinite(m->v[TAU]) ? fmi2OK : fmi2Error;
}
fmi2Status fmi2CancelStep(fmi2Component c) { return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { return fmi2Error; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    if (s == fmi2LastSuccessfulTime) { *v = ((Model *)c)->time; return fmi2OK; }
    return fmi2Error;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { return fmi2Error; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) { return fmi2Error; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { return fmi2Error; }
