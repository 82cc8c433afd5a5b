/* oi_replay.c -- drive a Windows libstatechart.dll the way CyberSim does: load it with LoadLibrary,
 * look up irobotNavigationStatechartSimulation with GetProcAddress, and call it once per recorded tick.
 *
 *   oi_replay.exe DLL IN1 OUT1 [IN2 OUT2 ...]
 *
 * Each IN is a stream recording written by generator/oi_recording.py ("HCOIREC1", then 104-byte
 * little-endian ticks: 3 doubles accel, int32 netDistance, netAngle, sensorStreamSize, accelAxesSize,
 * uint32 null mask, uint32 reserved, 56 frame bytes). Each OUT gets "HCOIOUT1" and per tick the return
 * code (int32) and the right and left wheel speeds (int16) as the DLL left them. The controller's static
 * instance is reset (hc_static_reset) before each recording, so one Wine process replays many missions.
 * Exit status: 0 done, 2 usage, 3 DLL not loadable, 4 entry point missing, 5 bad or unwritable file. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <windows.h>

#define FRAME_SIZE 56
#define TICK_SIZE 104
#define MAGIC_IN "HCOIREC1"
#define MAGIC_OUT "HCOIOUT1"
#define MAGIC_SIZE 8
/* what the wheel-speed outputs hold before each call: a value the entry never writes shows as this */
#define UNTOUCHED_RIGHT ((int16_t)0x1234)
#define UNTOUCHED_LEFT ((int16_t)-0x1234)

/* the null mask: which pointer of the call is NULL (malformed-input ticks) */
#define NULL_STREAM 1u
#define NULL_ACCEL 2u
#define NULL_RIGHT 4u
#define NULL_LEFT 8u

typedef char double_is_8_bytes[sizeof(double) == 8 ? 1 : -1];

/* SPEC §4: __cdecl; a 32-bit caller that assumed another convention would corrupt its stack here */
typedef int32_t(__cdecl *entry_fn)(const int32_t, const int32_t, const uint8_t *const, const int32_t,
                                    const double *const, const int32_t, int16_t *const, int16_t *const);
typedef void(__cdecl *reset_fn)(void);

static int32_t le_i32(const unsigned char *p)
{
    uint32_t u = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
    return u >= 0x80000000u ? (int32_t)(u - 0x80000000u) - (int32_t)0x7FFFFFFF - 1 : (int32_t)u;
}

static void put_le(unsigned char *p, uint32_t u, int bytes)
{
    int k;
    for (k = 0; k < bytes; ++k) {
        p[k] = (unsigned char)((u >> (8 * k)) & 0xFFu);
    }
}

static int replay(entry_fn entry, reset_fn reset, const char *in_path, const char *out_path)
{
    unsigned char tick[TICK_SIZE];
    char magic[MAGIC_SIZE];
    long count = 0;
    FILE *in = fopen(in_path, "rb");
    FILE *out;
    if (in == NULL) {
        fprintf(stderr, "oi_replay: cannot open recording %s\n", in_path);
        return 5;
    }
    if (fread(magic, 1, MAGIC_SIZE, in) != MAGIC_SIZE || memcmp(magic, MAGIC_IN, MAGIC_SIZE) != 0) {
        fprintf(stderr, "oi_replay: %s is not a stream recording (expected magic %s)\n", in_path, MAGIC_IN);
        fclose(in);
        return 5;
    }
    out = fopen(out_path, "wb");
    if (out == NULL) {
        fprintf(stderr, "oi_replay: cannot write %s\n", out_path);
        fclose(in);
        return 5;
    }
    fwrite(MAGIC_OUT, 1, MAGIC_SIZE, out);
    reset();
    for (;;) {
        double accel[3];
        unsigned char row[8];
        size_t got = fread(tick, 1, TICK_SIZE, in);
        int16_t right = UNTOUCHED_RIGHT;
        int16_t left = UNTOUCHED_LEFT;
        uint32_t nulls;
        int32_t code;
        if (got == 0 && feof(in)) {
            break;
        }
        if (got != TICK_SIZE) {
            fprintf(stderr, "oi_replay: %s: tick %ld is truncated (%u of %d bytes)\n", in_path, count,
                    (unsigned)got, TICK_SIZE);
            fclose(in);
            fclose(out);
            return 5;
        }
        memcpy(accel, tick, sizeof accel); /* x86 and x86-64 Windows are little-endian IEEE 754 */
        nulls = (uint32_t)le_i32(tick + 40);
        code = entry(le_i32(tick + 24), le_i32(tick + 28), (nulls & NULL_STREAM) ? NULL : tick + 48,
                     le_i32(tick + 32), (nulls & NULL_ACCEL) ? NULL : accel, le_i32(tick + 36),
                     (nulls & NULL_RIGHT) ? NULL : &right, (nulls & NULL_LEFT) ? NULL : &left);
        put_le(row, (uint32_t)code, 4);
        put_le(row + 4, (uint32_t)(uint16_t)right, 2);
        put_le(row + 6, (uint32_t)(uint16_t)left, 2);
        if (fwrite(row, 1, sizeof row, out) != sizeof row) {
            fprintf(stderr, "oi_replay: cannot write %s\n", out_path);
            fclose(in);
            fclose(out);
            return 5;
        }
        ++count;
    }
    fclose(in);
    if (fclose(out) != 0) {
        fprintf(stderr, "oi_replay: cannot write %s\n", out_path);
        return 5;
    }
    return 0;
}

int main(int argc, char **argv)
{
    HMODULE dll;
    entry_fn entry;
    reset_fn reset;
    int i;
    if (argc < 4 || argc % 2 != 0) {
        fprintf(stderr, "usage: oi_replay.exe DLL IN1 OUT1 [IN2 OUT2 ...]\n");
        return 2;
    }
    dll = LoadLibraryA(argv[1]);
    if (dll == NULL) {
        fprintf(stderr, "oi_replay: LoadLibrary(%s) failed, error %lu\n", argv[1], (unsigned long)GetLastError());
        return 3;
    }
    /* the undecorated names: what LabVIEW's Call Library Function Node and CyberSim look up */
    entry = (entry_fn)(void (*)(void))GetProcAddress(dll, "irobotNavigationStatechartSimulation");
    reset = (reset_fn)(void (*)(void))GetProcAddress(dll, "hc_static_reset");
    if (entry == NULL || reset == NULL) {
        fprintf(stderr, "oi_replay: %s does not export %s\n", argv[1],
                entry == NULL ? "irobotNavigationStatechartSimulation" : "hc_static_reset");
        FreeLibrary(dll);
        return 4;
    }
    for (i = 2; i + 1 < argc; i += 2) {
        int status = replay(entry, reset, argv[i], argv[i + 1]);
        if (status != 0) {
            FreeLibrary(dll);
            return status;
        }
    }
    FreeLibrary(dll);
    return 0;
}
