/* Test-only stand-in for Windows' bcryptprimitives.dll, which Wine 8.0 lacks (Wine added it in
 * 8.13). Rust's standard library takes its random bytes (HashMap keys) from ProcessPrng there.
 * This forwards to RtlGenRandom (advapi32 SystemFunction036), which Wine 8.0 has. Built with
 * mingw by scripts/cross_tests.sh and placed beside the Windows test programs; never shipped in
 * the FMU. ProcessPrng: BOOL WINAPI ProcessPrng(PBYTE pbData, SIZE_T cbData), always TRUE. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
