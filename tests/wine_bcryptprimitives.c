/* bcryptprimitives.dll for wine 8 (Debian 12's wine64), which lacks it: Rust's standard library
 * (1.78 and later, x86_64-pc-windows-gnu) draws its HashMap seeds from ProcessPrng, exported by
 * that DLL on every Windows the target supports (Windows 10 and later). Wine 9 has it; real
 * Windows never loads this file. tests/fmu_windows.rs and tests/fmu_unwind.rs compile it with
 * mingw-w64 next to their test programs, where the loader finds it first.
 *
 * ProcessPrng fills the buffer from RtlGenRandom (advapi32's SystemFunction036), as wine 9's
 * own ProcessPrng does, and always succeeds, as documented for ProcessPrng.
 */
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
