/* A stand-in bcryptprimitives.dll for the wine test only; never shipped.
 *
 * Rust's standard library imports ProcessPrng from bcryptprimitives.dll on Windows (its
 * HashMap seeds and random numbers). Every Windows 10 and later has that DLL; Debian's
 * wine 8 does not, so tests/python/test_platforms.py puts this one beside the importer.
 * It fills the buffer from RtlGenRandom (advapi32's SystemFunction036), as ProcessPrng does
 * from the system's generator, and like it never fails. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        SystemFunction036(data, chunk);
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
