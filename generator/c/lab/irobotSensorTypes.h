/* irobotSensorTypes.h -- the Open Interface sensor group 6 as the lab's controllers see it (SPEC §4).
 *
 * Field names and types follow the lab's `irobotSensorGroup6_t`, with the nested
 * `bumps_wheelDrops` and `buttons` structs. One member per Open Interface packet 7-42 (15 and 16 are
 * unused by the robot and have no member). Booleans are 0/1 after parsing. */
#ifndef IROBOT_SENSOR_TYPES_H
#define IROBOT_SENSOR_TYPES_H

#include "irobotTypes.h"

/* packet 7 */
typedef struct {
    bool bumpRight;       /* bit 0 */
    bool bumpLeft;        /* bit 1 */
    bool wheeldropRight;  /* bit 2 */
    bool wheeldropLeft;   /* bit 3 */
    bool wheeldropCaster; /* bit 4 */
} irobotBumpsWheelDrops_t;

/* packet 18 */
typedef struct {
    bool play;    /* bit 0 */
    bool advance; /* bit 2 */
} irobotButtons_t;

typedef struct {
    irobotBumpsWheelDrops_t bumps_wheelDrops; /*  7 */
    bool wall;                                /*  8 */
    bool cliffLeft;                           /*  9 */
    bool cliffFrontLeft;                      /* 10 */
    bool cliffFrontRight;                     /* 11 */
    bool cliffRight;                          /* 12 */
    bool virtualWall;                         /* 13 */
    uint8_t overcurrents;                     /* 14 */
    uint8_t infrared;                         /* 17 */
    irobotButtons_t buttons;                  /* 18 */
    int16_t distance;                         /* 19: mm since the last read, forward positive */
    int16_t angle;                            /* 20: deg since the last read, CCW positive */
    uint8_t chargingState;                    /* 21 */
    uint16_t voltage;                         /* 22: mV */
    int16_t current;                          /* 23: mA */
    int8_t batteryTemperature;                /* 24: deg C */
    uint16_t batteryCharge;                   /* 25: mAh */
    uint16_t batteryCapacity;                 /* 26: mAh */
    uint16_t wallSignal;                      /* 27: 0-4095, higher = closer */
    uint16_t cliffLeftSignal;                 /* 28 */
    uint16_t cliffFrontLeftSignal;            /* 29 */
    uint16_t cliffFrontRightSignal;           /* 30 */
    uint16_t cliffRightSignal;                /* 31 */
    uint8_t cargoBayDigitalInputs;            /* 32 */
    uint16_t cargoBayAnalogSignal;            /* 33 */
    uint8_t chargingSourcesAvailable;         /* 34 */
    uint8_t oiMode;                           /* 35 */
    uint8_t songNumber;                       /* 36 */
    uint8_t songPlaying;                      /* 37 */
    uint8_t numberOfStreamPackets;            /* 38 */
    int16_t requestedVelocity;                /* 39: mm/s */
    int16_t requestedRadius;                  /* 40: mm */
    int16_t requestedRightVelocity;           /* 41: mm/s */
    int16_t requestedLeftVelocity;            /* 42: mm/s */
} irobotSensorGroup6_t;

#endif /* IROBOT_SENSOR_TYPES_H */
