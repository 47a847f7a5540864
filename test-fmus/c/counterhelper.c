/* The second DLL of the win64 Counter (see fmu.c, WITH_HELPER). */
__declspec(dllexport) int counter_increment(void) { return 1; }
