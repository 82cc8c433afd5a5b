/* irobotTypes.h -- basic types of the iRobot Create lab library (SPEC §4).
 *
 * Compatible with the Jensen-Lee-Seshia lab header of the same name: fixed-width integers and a
 * `bool` that is `uint8_t` under MSVC (whose C compiler the lab's Visual Studio template uses),
 * C99's `_Bool` everywhere else. */
#ifndef IROBOT_TYPES_H
#define IROBOT_TYPES_H

#include <stdint.h>

#if defined(_MSC_VER) && !defined(__cplusplus)
typedef uint8_t bool;
#ifndef true
#define true ((bool)1)
#endif
#ifndef false
#define false ((bool)0)
#endif
#elif !defined(__cplusplus)
#include <stdbool.h>
#endif

#endif /* IROBOT_TYPES_H */
