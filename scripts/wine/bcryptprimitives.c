/*
 * A stand-in for Windows' bcryptprimitives.dll in the wine prefix of the tests only. Rust's
 * standard library (1.78 and later) imports ProcessPrng from it, a system DLL of Windows 10 and
 * later; Debian 12's wine 8.0 does not have it. ProcessPrng fills a buffer with random bytes; here
 * it asks wine's advapi32 (RtlGenRandom, exported as SystemFunction036). Never shipped in an FMU.
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
  while (length > 0) {
    ULONG n = length > 0x10000000 ? 0x10000000 : (ULONG)length;
    if (!SystemFunction036(data, n)) return FALSE;
    data += n;
    length -= n;
  }
  return TRUE;
}
