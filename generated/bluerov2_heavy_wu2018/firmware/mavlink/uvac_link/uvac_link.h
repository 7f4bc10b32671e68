/** @file
 *  @brief MAVLink comm protocol generated from uvac_link.xml
 *  @see http://mavlink.org
 */
#pragma once
#ifndef MAVLINK_UVAC_LINK_H
#define MAVLINK_UVAC_LINK_H

#ifndef MAVLINK_H
    #error Wrong include order: MAVLINK_UVAC_LINK.H MUST NOT BE DIRECTLY USED. Include mavlink.h from the same directory instead or set ALL AND EVERY defines from MAVLINK.H manually accordingly, including the #define MAVLINK_H call.
#endif

#define MAVLINK_UVAC_LINK_XML_HASH -8234017168682278013

#ifdef __cplusplus
extern "C" {
#endif

// MESSAGE LENGTHS AND CRCS

#ifndef MAVLINK_MESSAGE_LENGTHS
#define MAVLINK_MESSAGE_LENGTHS {}
#endif

#ifndef MAVLINK_MESSAGE_CRCS
#define MAVLINK_MESSAGE_CRCS {{31, 246, 32, 48, 0, 0, 0}, {32, 185, 28, 28, 0, 0, 0}, {36, 222, 21, 37, 0, 0, 0}, {84, 143, 53, 53, 3, 50, 51}, {350, 232, 20, 252, 0, 0, 0}, {375, 251, 140, 140, 0, 0, 0}}
#endif

#include "../protocol.h"

#define MAVLINK_ENABLED_UVAC_LINK

// ENUM DEFINITIONS



// MAVLINK VERSION

#ifndef MAVLINK_VERSION
#define MAVLINK_VERSION 3
#endif

#if (MAVLINK_VERSION == 0)
#undef MAVLINK_VERSION
#define MAVLINK_VERSION 3
#endif

// MESSAGE DEFINITIONS
#include "./mavlink_msg_attitude_quaternion.h"
#include "./mavlink_msg_local_position_ned.h"
#include "./mavlink_msg_servo_output_raw.h"
#include "./mavlink_msg_set_position_target_local_ned.h"
#include "./mavlink_msg_debug_float_array.h"
#include "./mavlink_msg_actuator_output_status.h"

// base include



#if MAVLINK_UVAC_LINK_XML_HASH == MAVLINK_PRIMARY_XML_HASH
# define MAVLINK_MESSAGE_INFO {MAVLINK_MESSAGE_INFO_ATTITUDE_QUATERNION, MAVLINK_MESSAGE_INFO_LOCAL_POSITION_NED, MAVLINK_MESSAGE_INFO_SERVO_OUTPUT_RAW, MAVLINK_MESSAGE_INFO_SET_POSITION_TARGET_LOCAL_NED, MAVLINK_MESSAGE_INFO_DEBUG_FLOAT_ARRAY, MAVLINK_MESSAGE_INFO_ACTUATOR_OUTPUT_STATUS}
# define MAVLINK_MESSAGE_NAMES {{ "ACTUATOR_OUTPUT_STATUS", 375 }, { "ATTITUDE_QUATERNION", 31 }, { "DEBUG_FLOAT_ARRAY", 350 }, { "LOCAL_POSITION_NED", 32 }, { "SERVO_OUTPUT_RAW", 36 }, { "SET_POSITION_TARGET_LOCAL_NED", 84 }}
# if MAVLINK_COMMAND_24BIT
#  include "../mavlink_get_info.h"
# endif
#endif

#ifdef __cplusplus
}
#endif // __cplusplus
#endif // MAVLINK_UVAC_LINK_H
