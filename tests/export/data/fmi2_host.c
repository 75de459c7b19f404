/* A minimal FMI 2.0 co-simulation master in C, for tests/export/test_fmu_c_host.py: it loads
   an FMU binary, drives x = X sin(2 pi f t) and prints t, F_T, p1 after each step. */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env; (void)category;
    fprintf(stderr, "[%s %d] %s\n", name, (int)status, message);
}

#define LOAD(T, name) T name = (T)dlsym(lib, #name); if (!name) { fprintf(stderr, "no %s\n", #name); return 3; }

int main(int argc, char **argv) {
    if (argc != 8) { fprintf(stderr, "usage: host BINARY RESOURCE_URI GUID F_HZ X_M STEPS_PER_CYCLE CYCLES\n"); return 2; }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 3; }
    LOAD(fmi2InstantiateTYPE *, fmi2Instantiate)
    LOAD(fmi2SetupExperimentTYPE *, fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationModeTYPE *, fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationModeTYPE *, fmi2ExitInitializationMode)
    LOAD(fmi2SetRealTYPE *, fmi2SetReal)
    LOAD(fmi2GetRealTYPE *, fmi2GetReal)
    LOAD(fmi2DoStepTYPE *, fmi2DoStep)
    LOAD(fmi2TerminateTYPE *, fmi2Terminate)
    LOAD(fmi2FreeInstanceTYPE *, fmi2FreeInstance)
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("mount", fmi2CoSimulation, argv[3], argv[2], &cb, fmi2False, fmi2False);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 4; }
    double f = atof(argv[4]), X = atof(argv[5]);
    int n = atoi(argv[6]), cycles = atoi(argv[7]);
    double h = 1.0 / (f * n);
    const fmi2ValueReference vx = 0, vout[2] = {1, 2};
    double x = 0.0, out[2];
    if (fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) > fmi2Warning) return 5;
    if (fmi2EnterInitializationMode(c) > fmi2Warning) return 5;
    fmi2SetReal(c, &vx, 1, &x);
    if (fmi2ExitInitializationMode(c) > fmi2Warning) return 5;
    for (int k = 0; k < n * cycles; k++) {
        double t = k * h;
        x = X * sin(2 * M_PI * f * t);
        fmi2SetReal(c, &vx, 1, &x);
        if (fmi2DoStep(c, t, h, fmi2True) != fmi2OK) { fprintf(stderr, "fmi2DoStep failed at %g\n", t); return 6; }
        fmi2GetReal(c, vout, 2, out);
        printf("%.9g,%.12g,%.12g\n", t + h, out[0], out[1]);
    }
    fmi2Terminate(c);
    fmi2FreeInstance(c);
    return 0;
}
