/* Test shim for Wine 8 only (Debian 12's wine), never shipped in an FMU.
 *
 * Rust's standard library (1.78 and later) gets random bytes from ProcessPrng in
 * bcryptprimitives.dll, which every Windows 10 and later has but Wine implements only from
 * Wine 9. tests/wine/run.py builds this stand-in next to master.exe when the Wine prefix has
 * no bcryptprimitives.dll; it forwards to BCryptGenRandom, which Wine 8 has. */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    while (len > 0) {
        ULONG chunk = len > 0x7fffffff ? 0x7fffffff : (ULONG)len;
        if (BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG) != 0) return FALSE;
        data += chunk;
        len -= chunk;
    }
    return TRUE;
}
