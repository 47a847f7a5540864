/*
 * FMUs that behave like the exports of other tools, for the master's tests. Written here
 * from the FMI 2.0 standard (the types below are declared from its text, not copied from its
 * headers). One source, compiled once per kind with -DKIND_<NAME>:
 *
 *   KIND_COUNTER      ends its own simulation: the step that passes `end_time` returns fmi2Discard,
 *                     with fmi2LastSuccessfulTime = end_time and fmi2Terminated = `terminate`
 *                     (as a Modelica model's terminate() does in a Dymola or OpenModelica export).
 *   KIND_ALLOC        refuses to instantiate without allocateMemory and freeMemory (like the
 *                     OpenModelica and 20-sim exports), allocates its instance through them and
 *                     checks calloc semantics; calls fmax from libm without linking libm (like some
 *                     exports that rely on the host having it); reports the tolerance it was given;
 *                     its DefaultExperiment step is 1/30 s (as Simulink exports write it).
 *   KIND_FEEDTHROUGH  direct feedthrough of every type (Real, Integer, Boolean, String), a Real
 *                     gain with declared limits and an Enumeration it does not check itself.
 *
 * With -DWITH_HELPER (the win64 build of Counter), the count comes from a function of a second
 * DLL shipped beside the FMU's own (counterhelper.dll), as exporters ship their runtime DLLs: a
 * master must let Windows find DLLs in the FMU's binaries folder.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "fmi2types.h"

enum { OK = 0, WARNING = 1, DISCARD = 2, ERROR = 3 };
enum { NREAL = 8, NINT = 4, NBOOL = 4, NSTR = 2, STRLEN = 256 };

#if defined(KIND_ALLOC)
double fmax(double, double); /* from libm, which this library does not link */
#endif
#if defined(WITH_HELPER)
__declspec(dllimport) int counter_increment(void);
#define INCREMENT counter_increment()
#else
#define INCREMENT 1
#endif

typedef struct {
  fmi2CallbackFunctions cb;
  char name[64];
  double time, tolerance, last_successful;
  int terminated, initialized;
  double r[NREAL];
  int i[NINT];
  int b[NBOOL];
  char s[NSTR][STRLEN];
  double *scratch; /* KIND_ALLOC: a block allocated through the host's allocateMemory */
} Inst;

static void say(Inst *c, fmi2Status st, const char *cat, const char *fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (c->cb.logger) c->cb.logger(c->cb.componentEnvironment, c->name, st, cat, "%s", msg);
}

/* Variables. Value references are per type, from 0. */
#if defined(KIND_COUNTER)
enum { R_TIME = 0, R_END = 1, I_COUNT = 0, B_TERMINATE = 0 };
static void defaults(Inst *c) {
  c->r[R_END] = 0.35;
  c->b[B_TERMINATE] = 1;
}
#elif defined(KIND_ALLOC)
enum { R_U = 0, R_X = 1, R_Y = 2, R_FLOOR = 3, R_TOL = 4 };
static void defaults(Inst *c) {
  c->r[R_FLOOR] = 0.1;
  c->r[R_TOL] = -1.0;
}
#elif defined(KIND_FEEDTHROUGH)
enum { R_IN = 0, R_OUT = 1, R_GAIN = 2, I_IN = 0, I_OUT = 1, I_MODE = 2, B_IN = 0, B_OUT = 1,
       S_IN = 0, S_OUT = 1 };
static void defaults(Inst *c) {
  c->r[R_GAIN] = 1.0;
  c->i[I_MODE] = 1;
  strcpy(c->s[S_IN], "a");
}
#else
#error "compile with -DKIND_COUNTER, -DKIND_ALLOC or -DKIND_FEEDTHROUGH"
#endif

/* Outputs computed from the current inputs and state (the feedthrough happens here). */
static void outputs(Inst *c) {
#if defined(KIND_COUNTER)
  c->r[R_TIME] = c->time;
#elif defined(KIND_ALLOC)
  c->r[R_Y] = fmax(c->r[R_X], c->r[R_FLOOR]);
#elif defined(KIND_FEEDTHROUGH)
  /* mode 2 negates; the Enumeration's items are 1..3, which this FMU does not check. */
  c->r[R_OUT] = (c->i[I_MODE] == 2 ? -1.0 : 1.0) * c->r[R_GAIN] * c->r[R_IN];
  c->i[I_OUT] = c->i[I_IN];
  c->b[B_OUT] = c->b[B_IN];
  memcpy(c->s[S_OUT], c->s[S_IN], STRLEN);
#endif
}

static fmi2Status step(Inst *c, double t, double h) {
#if defined(KIND_COUNTER)
  double end = c->r[R_END];
  if (t + h > end + 1e-12) {
    /* As an FMU that keeps its own time would, it reports end_time itself when that is within
       round-off before t (a master must accept it), else the step's start. */
    c->last_successful = end > t - 1e-9 ? end : t;
    c->time = c->last_successful;
    c->terminated = c->b[B_TERMINATE];
    say(c, DISCARD, "logStatusDiscard", "end_time %g reached: the simulation ends at %g%s", end,
        c->time, c->terminated ? "" : " (fmi2Terminated is false)");
    return DISCARD;
  }
  c->i[I_COUNT] += INCREMENT;
  c->time = t + h;
#elif defined(KIND_ALLOC)
  c->r[R_X] += c->r[R_U] * h;
  c->scratch[c->i[0] % 1000] = c->r[R_X];
  c->i[0] += 1;
  c->time = t + h;
#else
  c->time = t + h;
#endif
  c->last_successful = c->time;
  return OK;
}

#if !defined(KIND_ALLOC)
enum { POOL = 64 };
static Inst pool[POOL];
static int pool_used[POOL];
#endif

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible,
                              fmi2Boolean logging) {
  (void)guid; (void)res; (void)visible; (void)logging;
  if (!cb || !cb->logger || !name || type != 1) return NULL;
  Inst *c;
#if defined(KIND_ALLOC)
  if (!cb->allocateMemory || !cb->freeMemory) {
    cb->logger(cb->componentEnvironment, name, ERROR, "logError",
               "fmi2Instantiate: Missing memory callback functions");
    return NULL;
  }
  c = cb->allocateMemory(1, sizeof(Inst));
  if (!c) return NULL;
  /* calloc semantics: the block must be zeroed. */
  for (size_t k = 0; k < sizeof(Inst); k++) {
    if (((unsigned char *)c)[k] != 0) {
      cb->logger(cb->componentEnvironment, name, ERROR, "logError",
                 "fmi2Instantiate: allocateMemory returned memory that is not zeroed");
      cb->freeMemory(c);
      return NULL;
    }
  }
  c->scratch = cb->allocateMemory(1000, sizeof(double));
  if (!c->scratch) {
    cb->freeMemory(c);
    return NULL;
  }
#else
  /* Without memory callbacks: instances from a static pool, as small C exports do. */
  c = NULL;
  for (int k = 0; k < POOL; k++)
    if (!pool_used[k]) { pool_used[k] = 1; c = &pool[k]; memset(c, 0, sizeof *c); break; }
  if (!c) return NULL;
#endif
  c->cb = *cb;
  snprintf(c->name, sizeof c->name, "%s", name);
  defaults(c);
  outputs(c);
  return c;
}

void fmi2FreeInstance(fmi2Component comp) {
  Inst *c = comp;
  if (!c) return;
#if defined(KIND_ALLOC)
  fmi2CallbackFreeMemory fr = c->cb.freeMemory;
  fr(c->scratch);
  fr(c);
#else
  pool_used[c - pool] = 0;
#endif
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
  (void)c; (void)on; (void)n; (void)cat;
  return OK;
}
fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tol_defined, fmi2Real tol,
                               fmi2Real start, fmi2Boolean stop_defined, fmi2Real stop) {
  Inst *c = comp;
  (void)stop_defined; (void)stop;
  c->tolerance = tol_defined ? tol : -1.0;
  c->time = start;
#if defined(KIND_ALLOC)
  c->r[R_TOL] = c->tolerance;
#endif
  return OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
  Inst *c = comp;
  c->initialized = 1;
  outputs(c);
  return OK;
}
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2Reset(fmi2Component comp) {
  Inst *c = comp;
  memset(c->r, 0, sizeof c->r); memset(c->i, 0, sizeof c->i);
  memset(c->b, 0, sizeof c->b); memset(c->s, 0, sizeof c->s);
  c->terminated = 0;
  defaults(c);
  return OK;
}

#define CHECK_VR(limit)                                                                 \
  for (size_t k = 0; k < n; k++)                                                        \
    if (vr[k] >= (limit)) {                                                             \
      say(c, ERROR, "logError", "%s: unknown value reference %u", __func__, vr[k]);     \
      return ERROR;                                                                     \
    }

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  Inst *c = comp;
  CHECK_VR(NREAL);
  outputs(c);
  for (size_t k = 0; k < n; k++) v[k] = c->r[vr[k]];
  return OK;
}
fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                          fmi2Integer v[]) {
  Inst *c = comp;
  CHECK_VR(NINT);
  outputs(c);
  for (size_t k = 0; k < n; k++) v[k] = c->i[vr[k]];
  return OK;
}
fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                          fmi2Boolean v[]) {
  Inst *c = comp;
  CHECK_VR(NBOOL);
  outputs(c);
  for (size_t k = 0; k < n; k++) v[k] = c->b[vr[k]];
  return OK;
}
fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                         fmi2String v[]) {
  Inst *c = comp;
  CHECK_VR(NSTR);
  outputs(c);
  for (size_t k = 0; k < n; k++) v[k] = c->s[vr[k]];
  return OK;
}
fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real v[]) {
  Inst *c = comp;
  CHECK_VR(NREAL);
  for (size_t k = 0; k < n; k++) c->r[vr[k]] = v[k];
  return OK;
}
fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                          const fmi2Integer v[]) {
  Inst *c = comp;
  CHECK_VR(NINT);
  for (size_t k = 0; k < n; k++) c->i[vr[k]] = v[k];
  return OK;
}
fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                          const fmi2Boolean v[]) {
  Inst *c = comp;
  CHECK_VR(NBOOL);
  for (size_t k = 0; k < n; k++) c->b[vr[k]] = v[k] != 0;
  return OK;
}
fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                         const fmi2String v[]) {
  Inst *c = comp;
  CHECK_VR(NSTR);
  for (size_t k = 0; k < n; k++) snprintf(c->s[vr[k]], STRLEN, "%s", v[k] ? v[k] : "");
  return OK;
}

static fmi2Status unsupported(fmi2Component comp, const char *f) {
  say(comp, ERROR, "logError", "%s is not supported", f);
  return ERROR;
}
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return unsupported(c, __func__); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; return unsupported(c, __func__); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return unsupported(c, __func__); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
  (void)s; (void)n; return unsupported(c, __func__);
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
  (void)s; (void)b; (void)n; return unsupported(c, __func__);
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
  (void)s; (void)b; (void)n; return unsupported(c, __func__);
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real du[], fmi2Real dz[]) {
  (void)u; (void)nu; (void)z; (void)nz; (void)du; (void)dz; return unsupported(c, __func__);
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer o[], const fmi2Real v[]) {
  (void)vr; (void)n; (void)o; (void)v; return unsupported(c, __func__);
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer o[], fmi2Real v[]) {
  (void)vr; (void)n; (void)o; (void)v; return unsupported(c, __func__);
}
fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
  Inst *c = comp;
  (void)no_prior;
  if (c->terminated) {
    say(c, ERROR, "logError", "fmi2DoStep after the simulation ended");
    return ERROR;
  }
  return step(c, t, h);
}
fmi2Status fmi2CancelStep(fmi2Component c) { return unsupported(c, __func__); }
fmi2Status fmi2GetStatus(fmi2Component c, fmi2StatusKind k, fmi2Status *v) {
  (void)k; (void)v; return unsupported(c, __func__);
}
fmi2Status fmi2GetRealStatus(fmi2Component comp, fmi2StatusKind k, fmi2Real *v) {
  Inst *c = comp;
  if (k != 2) return DISCARD;
  *v = c->last_successful;
  return OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, fmi2StatusKind k, fmi2Integer *v) {
  (void)c; (void)k; (void)v; return DISCARD;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component comp, fmi2StatusKind k, fmi2Boolean *v) {
  Inst *c = comp;
  if (k != 3) return DISCARD;
  *v = c->terminated;
  return OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, fmi2StatusKind k, fmi2String *v) {
  (void)c; (void)k; (void)v; return DISCARD;
}
