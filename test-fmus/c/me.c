/*
 * Model Exchange FMUs for the master's integration of ME instances, as other tools export them:
 * Model Exchange only (no Co-Simulation functions in the binary), the state machine left to the
 * host. Written here from the FMI 2.0 standard (types declared from its text). One source,
 * compiled once per kind with -DKIND_<NAME>:
 *
 *   KIND_BOUNCING  a ball dropped from h (1 m): h' = v, v' = -g; event indicator h; at h <= 0 with
 *                  v < 0 the event sets v = -e v (valuesOfContinuousStatesChanged); outputs the
 *                  number of bounces and the time of the last one (the time of its event mode).
 *   KIND_TIMER     x' = u with u = sign before t_switch and -sign from it on, t_switch announced
 *                  as a time event (nextEventTime) in the event iteration after initialization;
 *                  outputs the time at which it switched. `sign` is a discrete Integer input.
 *   KIND_STIFF     a linear system with eigenvalues -1 and -k (k = 1e5 by default):
 *                  x1' = -x1, x2' = k (x1 - x2), from x1 = x2 = 1; provides directional
 *                  derivatives (the exact Jacobian [[-1, 0], [k, -k]]). With reach > 0 it
 *                  discards (fmi2Discard) fmi2GetDerivatives at a time more than reach past the
 *                  last completed integrator step, as a model does outside its valid range: the
 *                  host must retry with a smaller step.
 *
 * Every kind holds its host to the modes: fmi2SetContinuousStates only in continuous-time mode,
 * a discrete input only outside it (initialization or event mode).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2types.h"

enum { OK = 0, DISCARD = 2, ERROR = 3 };

/* Real value references: the states first, then their derivatives, then the rest. */
#if defined(KIND_BOUNCING)
#define NX 2
#define NZ 1
enum { H, DER_H, V, DER_V, G, E, LAST_BOUNCE, NREAL };
enum { BOUNCES, NINT };
static const int STATE_VR[NX] = {H, V};
#elif defined(KIND_TIMER)
#define NX 1
#define NZ 0
enum { X, DER_X, T_SWITCH, SWITCHED_AT, U, NREAL };
enum { SIGN, NINT };
static const int STATE_VR[NX] = {X};
#elif defined(KIND_STIFF)
#define NX 2
#define NZ 0
enum { X1, DER_X1, X2, DER_X2, K, REACH, NREAL };
enum { NINT = 1 };
static const int STATE_VR[NX] = {X1, X2};
#else
#error "compile with one of -DKIND_BOUNCING, -DKIND_TIMER, -DKIND_STIFF"
#endif

typedef struct {
  fmi2CallbackFunctions cb;
  char name[64];
  double time;
  double r[NREAL];
  int i[NINT];
  int initialized;
  int event_mode; /* after fmi2ExitInitializationMode: event mode (1) or continuous-time mode (0) */
  double accepted; /* the time of the last completed integrator step (or of continuous-time mode) */
} Inst;

static void say(Inst *c, fmi2Status st, const char *fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (c && c->cb.logger)
    c->cb.logger(c->cb.componentEnvironment, c->name, st, st == OK ? "logAll" : "logError", "%s",
                 msg);
}

/* The derivatives at the present time and states. */
static void derivatives(Inst *c) {
#if defined(KIND_BOUNCING)
  c->r[DER_H] = c->r[V];
  c->r[DER_V] = -c->r[G];
#elif defined(KIND_TIMER)
  c->r[U] = (c->r[SWITCHED_AT] < 0 ? 1.0 : -1.0) * c->i[SIGN];
  c->r[DER_X] = c->r[U];
#elif defined(KIND_STIFF)
  c->r[DER_X1] = -c->r[X1];
  c->r[DER_X2] = c->r[K] * (c->r[X1] - c->r[X2]);
#endif
}

static void start_values(Inst *c) {
  memset(c->r, 0, sizeof c->r);
  memset(c->i, 0, sizeof c->i);
#if defined(KIND_BOUNCING)
  c->r[H] = 1.0;
  c->r[G] = 9.81;
  c->r[E] = 0.7;
  c->r[LAST_BOUNCE] = -1.0;
#elif defined(KIND_TIMER)
  c->r[T_SWITCH] = 0.5;
  c->r[SWITCHED_AT] = -1.0;
  c->i[SIGN] = 1;
#elif defined(KIND_STIFF)
  c->r[X1] = 1.0;
  c->r[X2] = 1.0;
  c->r[K] = 1e5;
#endif
}

fmi2String fmi2GetTypesPlatform(void) { return "default"; }
fmi2String fmi2GetVersion(void) { return "2.0"; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible,
                              fmi2Boolean logging) {
  (void)guid; (void)res; (void)visible; (void)logging;
  if (type != 0 || !cb || !name) {
    if (cb && cb->logger)
      cb->logger(cb->componentEnvironment, name ? name : "?", ERROR, "logError",
                 "this FMU supports Model Exchange only (fmuType 0)");
    return NULL;
  }
  Inst *c = calloc(1, sizeof *c);
  if (!c) return NULL;
  c->cb = *cb;
  snprintf(c->name, sizeof c->name, "%s", name);
  start_values(c);
  return c;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
  (void)c; (void)on; (void)n; (void)cat;
  return OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start,
                               fmi2Boolean sd, fmi2Real stop) {
  (void)td; (void)tol; (void)sd; (void)stop;
  ((Inst *)c)->time = start;
  return OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return OK; }

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  Inst *m = c;
  m->initialized = 1;
  m->event_mode = 1;
  derivatives(m);
  return OK;
}

fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return OK; }
fmi2Status fmi2Reset(fmi2Component c) {
  start_values(c);
  ((Inst *)c)->initialized = 0;
  return OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  Inst *m = c;
  derivatives(m);
  for (size_t k = 0; k < n; k++) {
    if (vr[k] >= NREAL) { say(m, ERROR, "no Real with value reference %u", vr[k]); return ERROR; }
    v[k] = m->r[vr[k]];
  }
  return OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real v[]) {
  Inst *m = c;
  for (size_t k = 0; k < n; k++) {
    if (vr[k] >= NREAL) { say(m, ERROR, "no Real with value reference %u", vr[k]); return ERROR; }
    m->r[vr[k]] = v[k];
  }
  return OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          fmi2Integer v[]) {
  Inst *m = c;
  for (size_t k = 0; k < n; k++) {
    if (vr[k] >= NINT) { say(m, ERROR, "no Integer with value reference %u", vr[k]); return ERROR; }
    v[k] = m->i[vr[k]];
  }
  return OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Integer v[]) {
  Inst *m = c;
#if defined(KIND_TIMER)
  for (size_t k = 0; k < n; k++) {
    if (vr[k] != SIGN) { say(m, ERROR, "no Integer input with value reference %u", vr[k]); return ERROR; }
    if (m->initialized && !m->event_mode) {
      say(m, ERROR, "fmi2SetInteger of the discrete input sign in continuous-time mode");
      return ERROR;
    }
    m->i[SIGN] = v[k];
  }
  return OK;
#else
  (void)vr; (void)v;
  if (n) { say(m, ERROR, "no Integer can be set"); return ERROR; }
  return OK;
#endif
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          fmi2Boolean v[]) {
  (void)vr; (void)v;
  if (n) { say(c, ERROR, "this FMU has no Booleans"); return ERROR; }
  return OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Boolean v[]) {
  return fmi2GetBoolean(c, vr, n, (fmi2Boolean *)v);
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
  (void)vr; (void)v;
  if (n) { say(c, ERROR, "this FMU has no Strings"); return ERROR; }
  return OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         const fmi2String v[]) {
  return fmi2GetString(c, vr, n, (fmi2String *)v);
}

static fmi2Status no_state(fmi2Component c) {
  say(c, ERROR, "this FMU cannot get or set its state");
  return ERROR;
}
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return no_state(c); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; return no_state(c); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return no_state(c); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
  (void)s; (void)n; return no_state(c);
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
  (void)s; (void)b; (void)n; return no_state(c);
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
  (void)s; (void)b; (void)n; return no_state(c);
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference k[], size_t nk,
                                        const fmi2Real dk[], fmi2Real du[]) {
#if defined(KIND_STIFF)
  Inst *m = c;
  /* d(der)/d(state) of the linear system, the only pair this FMU declares. */
  for (size_t a = 0; a < nu; a++) {
    double s = 0.0;
    for (size_t b = 0; b < nk; b++) {
      double j;
      if (u[a] == DER_X1 && k[b] == X1) j = -1.0;
      else if (u[a] == DER_X1 && k[b] == X2) j = 0.0;
      else if (u[a] == DER_X2 && k[b] == X1) j = m->r[K];
      else if (u[a] == DER_X2 && k[b] == X2) j = -m->r[K];
      else { say(m, ERROR, "no derivative of %u with respect to %u", u[a], k[b]); return ERROR; }
      s += j * dk[b];
    }
    du[a] = s;
  }
  return OK;
#else
  (void)u; (void)nu; (void)k; (void)nk; (void)dk; (void)du;
  say(c, ERROR, "this FMU provides no directional derivatives");
  return ERROR;
#endif
}

/* Model Exchange. */
fmi2Status fmi2EnterEventMode(fmi2Component c) {
  ((Inst *)c)->event_mode = 1;
  return OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
  Inst *m = c;
  memset(info, 0, sizeof *info);
#if defined(KIND_BOUNCING)
  /* The root finding stops on either side of h = 0, within its tolerance. */
  if (m->r[H] <= 1e-9 && m->r[V] < 0) {
    m->r[H] = 0.0;
    m->r[V] = -m->r[E] * m->r[V];
    m->i[BOUNCES] += 1;
    m->r[LAST_BOUNCE] = m->time;
    info->valuesOfContinuousStatesChanged = 1;
  }
#elif defined(KIND_TIMER)
  if (m->r[SWITCHED_AT] < 0 && m->time >= m->r[T_SWITCH]) {
    m->r[SWITCHED_AT] = m->time;
  }
  if (m->r[SWITCHED_AT] < 0) {
    info->nextEventTimeDefined = 1;
    info->nextEventTime = m->r[T_SWITCH];
  }
#endif
  derivatives(m);
  return OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
  Inst *m = c;
  m->event_mode = 0;
  m->accepted = m->time;
  return OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSet, fmi2Boolean *event,
                                       fmi2Boolean *stop) {
  Inst *m = c;
  (void)noSet;
  m->accepted = m->time;
  *event = 0;
  *stop = 0;
  return OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
  ((Inst *)c)->time = t;
  return OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
  Inst *m = c;
  if (nx != NX) { say(m, ERROR, "%zu states given, the FMU has %d", nx, NX); return ERROR; }
  if (!m->initialized || m->event_mode) {
    say(m, ERROR, "fmi2SetContinuousStates outside continuous-time mode");
    return ERROR;
  }
  for (int k = 0; k < NX; k++) m->r[STATE_VR[k]] = x[k];
  return OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
  Inst *m = c;
  if (nx != NX) { say(m, ERROR, "%zu derivatives asked for, the FMU has %d", nx, NX); return ERROR; }
#if defined(KIND_STIFF)
  if (m->r[REACH] > 0 && m->time > m->accepted + m->r[REACH]) {
    say(m, DISCARD, "t = %g is more than reach = %g past the last completed step (%g)", m->time,
        m->r[REACH], m->accepted);
    return DISCARD;
  }
#endif
  derivatives(m);
  for (int k = 0; k < NX; k++) dx[k] = m->r[STATE_VR[k] + 1];
  return OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
  Inst *m = c;
  if (nz != NZ) { say(m, ERROR, "%zu event indicators asked for, the FMU has %d", nz, NZ); return ERROR; }
#if defined(KIND_BOUNCING)
  z[0] = m->r[H];
#else
  (void)z;
#endif
  return OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
  Inst *m = c;
  if (nx != NX) { say(m, ERROR, "%zu states asked for, the FMU has %d", nx, NX); return ERROR; }
  for (int k = 0; k < NX; k++) x[k] = m->r[STATE_VR[k]];
  return OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
  Inst *m = c;
  if (nx != NX) { say(m, ERROR, "%zu nominals asked for, the FMU has %d", nx, NX); return ERROR; }
  for (int k = 0; k < NX; k++) x[k] = 1.0;
  return OK;
}
